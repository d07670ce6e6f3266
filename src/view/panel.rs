//! The egui side: the right-hand panel (generation, lineage, clock, actions, one card per
//! robot, files, settings), the replay's bottom panel with the Figure-6 action table, and the
//! labels drawn over the scene (pad numbers, stem-cell ids). Every button writes a
//! [`UiAction`]; the panel itself changes only the settings for the next generation.

use super::actions::{ExportChoice, NextSeed, SavedList, Status, UiAction};
use super::camera::PanelArea;
use super::replay::{Replay, toggle_play};
use super::scene::PAD_FRACTION;
use super::{Mode, SavedGenomesDir, Selection};
use crate::model::growth::{MAX_STEM_CELLS_LIMIT, MAX_STEPS_LIMIT};
use crate::model::mutation::RATE_RANGE;
use crate::model::{DevParams, MutationRate};
use crate::sim::measure::Measurements;
use crate::sim::oscillator::{CYCLE_S, MAX_SPEED, MIN_SPEED, Phase, SETTLE_S, SimClock};
use crate::sim::population::{Population, Settings};
use crate::sim::world::Arena;
use bevy::prelude::*;
use bevy_egui::{EguiContexts, EguiPrimaryContextPass, egui};
use bevy_panorbit_camera::PanOrbitCamera;
use egui::{Align2, Color32, FontId, RichText};

/// The right panel's width in logical pixels: wide enough for a card, narrow enough to leave
/// most of a 1280-pixel window to the robots.
const PANEL_WIDTH: f32 = 350.0;
const REPLAY_PANEL_HEIGHT: f32 = 250.0;
/// Every column of the action table is this wide: "SyD10" fits in monospace.
const TABLE_COLUMN_PX: f32 = 46.0;
const SPEEDS: [f32; 6] = [0.25, 0.5, 1.0, 2.0, 4.0, 8.0];
const _: () = assert!(SPEEDS[0] >= MIN_SPEED && SPEEDS[5] <= MAX_SPEED);
const ERROR_COLOUR: Color32 = Color32::from_rgb(220, 60, 50);
const SELECTED_MARK: Color32 = Color32::from_rgb(240, 190, 40);

pub(super) fn plugin(app: &mut App) {
    app.add_systems(EguiPrimaryContextPass, ui);
}

/// What the panel reads, bundled so the system stays readable.
#[derive(bevy::ecs::system::SystemParam)]
struct View<'w> {
    measurements: Res<'w, Measurements>,
    arena: Res<'w, Arena>,
    clock: Res<'w, SimClock>,
    selection: Res<'w, Selection>,
    status: Res<'w, Status>,
    list: Res<'w, SavedList>,
    dir: Res<'w, SavedGenomesDir>,
    mode: Res<'w, State<Mode>>,
}

#[allow(clippy::too_many_arguments)]
fn ui(
    mut contexts: EguiContexts,
    view: View,
    mut population: ResMut<Population>,
    mut choice: ResMut<ExportChoice>,
    mut next_seed: ResMut<NextSeed>,
    mut replay: Option<ResMut<Replay>>,
    mut area: ResMut<PanelArea>,
    mut actions: MessageWriter<UiAction>,
    cameras: Query<(&Camera, &GlobalTransform), With<PanOrbitCamera>>,
    mut scrolled_to: Local<Option<usize>>,
) -> Result {
    let ctx = contexts.ctx_mut()?.clone();
    let mut root = egui::Ui::new(
        ctx.clone(),
        "root".into(),
        egui::UiBuilder::new()
            .layer_id(egui::LayerId::background())
            .max_rect(ctx.viewport_rect()),
    );
    let mut settings = population.settings;
    let right = egui::Panel::right("panel")
        .exact_size(PANEL_WIDTH)
        .resizable(false)
        .show(&mut root, |ui| {
            // The last message sits at the panel's foot, so it never moves a button.
            egui::Panel::bottom("status").show(ui, |ui| status_line(ui, &view.status));
            egui::ScrollArea::vertical().show(ui, |ui| {
                header(ui, &view, &population, &choice, &mut actions);
                ui.separator();
                robot_cards(ui, &view, &population, &mut choice, &mut actions);
                ui.separator();
                load_list(ui, &view, &mut actions);
                settings_ui(ui, &mut settings, &mut next_seed.0);
            });
        })
        .response
        .rect
        .width();
    if settings != population.settings {
        population.settings = settings;
    }
    let mut bottom = 0.0;
    if let Some(replay) = replay.as_deref_mut()
        && *view.mode.get() == Mode::Replay
    {
        bottom = egui::Panel::bottom("replay")
            .exact_size(REPLAY_PANEL_HEIGHT)
            .resizable(false)
            .show(&mut root, |ui| {
                replay_panel(ui, replay, &mut actions, &mut scrolled_to)
            })
            .response
            .rect
            .height();
    } else {
        *scrolled_to = None;
    }
    *area = PanelArea { right, bottom };
    let scene = egui::Rect::from_min_max(
        ctx.viewport_rect().min,
        ctx.viewport_rect().max - egui::vec2(right, bottom),
    );
    if let Ok((camera, transform)) = cameras.single() {
        labels(&ctx, scene, camera, transform, &view, replay.as_deref());
    }
    Ok(())
}

fn header(
    ui: &mut egui::Ui,
    view: &View,
    population: &Population,
    choice: &ExportChoice,
    actions: &mut MessageWriter<UiAction>,
) {
    ui.heading(format!("Generation {}", population.generation()));
    ui.label(RichText::new(lineage(population)).small());
    ui.add_space(4.0);
    let t = view.clock.seconds();
    let phase = match view.clock.phase() {
        Phase::Settling => format!("settling ({:.1} of {SETTLE_S:.0} s)", t),
        Phase::Oscillating { first_half } => format!(
            "oscillating, {} half ({:.1} of {CYCLE_S:.0} s)",
            if first_half { "first" } else { "second" },
            (t - SETTLE_S).rem_euclid(CYCLE_S)
        ),
    };
    let paused = if view.clock.paused() { " · paused" } else { "" };
    ui.label(format!("t = {t:.1} s · {phase}{paused}"));
    let live = *view.mode.get() == Mode::Live;
    ui.add_enabled_ui(live, |ui| {
        ui.horizontal(|ui| {
            let pause = if view.clock.paused() {
                "Resume (P)"
            } else {
                "Pause (P)"
            };
            if ui.button(pause).clicked() {
                actions.write(UiAction::TogglePause);
            }
            if ui.button("Restart (Space)").clicked() {
                actions.write(UiAction::Restart);
            }
        });
        ui.horizontal(|ui| {
            ui.label("speed");
            for s in SPEEDS {
                let label = if s < 1.0 {
                    format!("×{s}")
                } else {
                    format!("×{s:.0}")
                };
                if ui.selectable_label(view.clock.speed() == s, label).clicked() {
                    actions.write(UiAction::SetSpeed(s));
                }
            }
        });
        ui.add_space(4.0);
        let chosen = view.selection.selected;
        ui.horizontal(|ui| {
            let evolve = ui.add_enabled(chosen.is_some(), egui::Button::new("Evolve from selected (E)"));
            if evolve.clicked() {
                actions.write(UiAction::Evolve);
            }
            if ui.button("New random (R)").clicked() {
                actions.write(UiAction::NewRandom);
            }
        });
        ui.horizontal(|ui| {
            if ui
                .add_enabled(chosen.is_some(), egui::Button::new("Replay growth (G)"))
                .clicked()
            {
                actions.write(UiAction::EnterReplay);
            }
            if ui.button("Overview (Home)").clicked() {
                actions.write(UiAction::Overview);
            }
        });
        ui.horizontal(|ui| {
            if ui
                .add_enabled(chosen.is_some(), egui::Button::new("Save selected (S)"))
                .clicked()
            {
                actions.write(UiAction::Save);
            }
            let ticked = choice.chosen.iter().filter(|&&c| c).count();
            let export = egui::Button::new(format!("Export chosen ({ticked})"));
            if ui.add_enabled(ticked > 0, export).clicked() {
                actions.write(UiAction::Export);
            }
        });
    });
}

/// "gen 0 (seed 1) > robot 6 > gen 1 > loaded a.ron > gen 2" (egui's fonts have no arrow).
fn lineage(population: &Population) -> String {
    let mut text = String::new();
    for record in population.lineage() {
        if record.generation == 0 || record.parent.is_none() && record.source.is_none() {
            text = format!("gen {} (seed {})", record.generation, record.seed);
            continue;
        }
        match (&record.parent, &record.source) {
            (Some(p), _) => text += &format!(" > robot {}", p.slot + 1),
            (None, Some(source)) => text += &format!(" > loaded {source}"),
            (None, None) => {}
        }
        text += &format!(" > gen {}", record.generation);
    }
    text
}

fn robot_cards(
    ui: &mut egui::Ui,
    view: &View,
    population: &Population,
    choice: &mut ExportChoice,
    actions: &mut MessageWriter<UiAction>,
) {
    ui.label(RichText::new("Robots — click one in the scene, or press 1-9").strong());
    for (slot, robot) in population.robots().iter().enumerate() {
        let selected = view.selection.selected == Some(slot);
        let stroke = if selected {
            egui::Stroke::new(2.0, SELECTED_MARK)
        } else {
            ui.visuals().widgets.noninteractive.bg_stroke
        };
        egui::Frame::group(ui.style()).stroke(stroke).show(ui, |ui| {
            ui.set_width(ui.available_width());
            let counts = robot.body_plan.counts();
            let locked = view
                .arena
                .robots
                .get(slot)
                .map_or(0, |r| r.assembly.locked_hinges.len());
            ui.horizontal(|ui| {
                let title = RichText::new(format!("{} Robot {}", if selected { "★" } else { " " }, slot + 1))
                    .strong();
                let title = if selected {
                    title.color(SELECTED_MARK)
                } else {
                    title
                };
                if ui.selectable_label(selected, title).clicked() {
                    actions.write(UiAction::Select(slot));
                }
                ui.label(format!(
                    "{} blocks: {} noop · {} hinge · {} motor",
                    counts.total(),
                    counts.noop,
                    counts.hinge,
                    counts.motor
                ));
            });
            ui.horizontal(|ui| {
                ui.label(format!("{locked} locked ·"));
                match view.measurements.robots.get(slot) {
                    Some(m) if m.unstable() => {
                        ui.colored_label(ERROR_COLOUR, "unstable, frozen");
                    }
                    Some(m) if view.clock.seconds() > SETTLE_S => {
                        ui.label(format!("moved {:.1} cm", 100.0 * m.displacement_m));
                    }
                    _ => {
                        ui.label("moved –");
                    }
                }
                let draws = if robot.draws == 1 { "draw" } else { "draws" };
                ui.label(format!("· {} {draws}", robot.draws));
                ui.with_layout(egui::Layout::right_to_left(egui::Align::Center), |ui| {
                    ui.checkbox(&mut choice.chosen[slot], "export");
                });
            });
        });
    }
}

fn load_list(ui: &mut egui::Ui, view: &View, actions: &mut MessageWriter<UiAction>) {
    let dir = view.dir.0.display().to_string();
    let live = *view.mode.get() == Mode::Live;
    let count = if view.list.current {
        format!(" ({} files)", view.list.files.len())
    } else {
        String::new()
    };
    egui::CollapsingHeader::new(format!("Load from {dir}/{count}"))
        .id_salt("load")
        .show(ui, |ui| {
            // Opening the list reads the folder if it is not current.
            let clicked = ui.small_button("Refresh").clicked();
            if clicked || !view.list.current {
                actions.write(UiAction::RefreshList);
            }
            if let Some(e) = &view.list.error {
                ui.colored_label(ERROR_COLOUR, e);
            }
            if view.list.files.is_empty() && view.list.error.is_none() {
                ui.label("nothing saved yet");
            }
            for file in &view.list.files {
                ui.horizontal(|ui| {
                    if ui.add_enabled(live, egui::Button::new("Load").small()).clicked() {
                        actions.write(UiAction::Load(file.path.clone()));
                    }
                    ui.label(file.name());
                });
                let summary = RichText::new(file.summary()).small();
                if file.genome.is_err() {
                    ui.colored_label(ERROR_COLOUR, summary);
                } else {
                    ui.label(summary);
                }
            }
        });
}

fn settings_ui(ui: &mut egui::Ui, settings: &mut Settings, next_seed: &mut u64) {
    egui::CollapsingHeader::new("Settings (for the next generation)")
        .id_salt("settings")
        .show(ui, |ui| {
            egui::Grid::new("settings-grid").num_columns(2).show(ui, |ui| {
                let mut rate = settings.rate.get();
                ui.label("mutation rate");
                ui.add(
                    egui::DragValue::new(&mut rate)
                        .range(RATE_RANGE.0..=RATE_RANGE.1)
                        .speed(0.005)
                        .max_decimals(4),
                );
                ui.end_row();
                if let Ok(rate) = MutationRate::new(rate) {
                    settings.rate = rate;
                }
                let (mut steps, mut stems) = (settings.params.max_steps, settings.params.max_stem_cells);
                ui.label("max steps");
                ui.add(egui::DragValue::new(&mut steps).range(1..=MAX_STEPS_LIMIT));
                ui.end_row();
                ui.label("max stem cells");
                ui.add(egui::DragValue::new(&mut stems).range(1..=MAX_STEM_CELLS_LIMIT));
                ui.end_row();
                if let Ok(params) = DevParams::new(steps, stems) {
                    settings.params = params;
                }
                ui.label("min blocks");
                ui.add(egui::DragValue::new(&mut settings.viability.min_blocks).range(0..=10_000));
                ui.end_row();
                ui.label("min hinges");
                ui.add(egui::DragValue::new(&mut settings.viability.min_hinges).range(0..=1_000));
                ui.end_row();
                ui.label("seed of New random");
                ui.add(egui::DragValue::new(next_seed));
                ui.end_row();
            });
        });
}

fn status_line(ui: &mut egui::Ui, status: &Status) {
    if status.text.is_empty() {
        ui.label(RichText::new("Click a robot you like, then Evolve.").small());
        return;
    }
    let text = RichText::new(&status.text).small();
    if status.error {
        ui.colored_label(ERROR_COLOUR, text);
    } else {
        ui.label(text);
    }
}

fn replay_panel(
    ui: &mut egui::Ui,
    replay: &mut Replay,
    actions: &mut MessageWriter<UiAction>,
    scrolled_to: &mut Option<usize>,
) {
    let last = replay.last_step();
    ui.horizontal(|ui| {
        ui.label(RichText::new(format!("Growth of robot {}", replay.slot + 1)).strong());
        ui.label(format!("step {} of {last}", replay.step));
        if ui.button("⏮").on_hover_text("first step (Home)").clicked() {
            replay.set_step(0);
        }
        if ui.button("◀").on_hover_text("step back (Left arrow)").clicked() {
            replay.playing = false;
            let step = replay.step.saturating_sub(1);
            replay.set_step(step);
        }
        let play = if replay.playing { "Pause" } else { "Play" };
        if ui.button(play).on_hover_text("Space").clicked() {
            toggle_play(replay);
        }
        if ui
            .button("▶")
            .on_hover_text("step forward (Right arrow)")
            .clicked()
        {
            replay.playing = false;
            let step = replay.step + 1;
            replay.set_step(step);
        }
        if ui.button("⏭").on_hover_text("last step (End)").clicked() {
            replay.set_step(last);
        }
        let mut step = replay.step;
        if ui
            .add(egui::Slider::new(&mut step, 0..=last).text("step"))
            .changed()
        {
            replay.playing = false;
            replay.set_step(step);
        }
        ui.add(
            egui::DragValue::new(&mut replay.steps_per_s)
                .range(0.25..=20.0)
                .speed(0.1)
                .suffix(" steps/s"),
        );
        if ui.button("Leave replay (Esc)").clicked() {
            actions.write(UiAction::LeaveReplay);
        }
    });
    ui.label(
        RichText::new(
            "green: stem cells, arrow: division plan d, tick: u · grey noop, orange hinge, blue motor",
        )
        .small(),
    );
    ui.separator();
    let table = &replay.table;
    let current = replay.step;
    let columns = table.rows.first().map_or(0, Vec::len);
    // The header sits outside the vertical scroll, so it stays while the rows move; equal
    // column widths keep the two grids aligned.
    egui::ScrollArea::horizontal().show(ui, |ui| {
        let grid = |id: &str| {
            egui::Grid::new(id.to_string())
                .num_columns(columns + 1)
                .min_col_width(TABLE_COLUMN_PX)
                .max_col_width(TABLE_COLUMN_PX)
        };
        grid("action-table-header").show(ui, |ui| {
            ui.label(RichText::new("step").strong());
            for s in 0..columns {
                ui.label(RichText::new(format!("s{s}")).strong());
            }
            ui.end_row();
        });
        let highlight = ui.visuals().selection.bg_fill.linear_multiply(0.6);
        egui::ScrollArea::vertical()
            .auto_shrink([false, false])
            .show(ui, |ui| {
                grid("action-table")
                    .with_row_color(move |row, _| (row == current).then_some(highlight))
                    .show(ui, |ui| {
                        for (k, row) in table.rows.iter().enumerate() {
                            let label = ui.label(RichText::new(k.to_string()).strong());
                            if k == current && *scrolled_to != Some(current) {
                                label.scroll_to_me(Some(egui::Align::Center));
                                *scrolled_to = Some(current);
                            }
                            for cell in row {
                                ui.label(RichText::new(cell).monospace());
                            }
                            ui.end_row();
                        }
                    });
            });
    });
}

/// Pad numbers (and, in replay, stem-cell ids) painted over the scene.
fn labels(
    ctx: &egui::Context,
    scene: egui::Rect,
    camera: &Camera,
    transform: &GlobalTransform,
    view: &View,
    replay: Option<&Replay>,
) {
    let painter = ctx
        .layer_painter(egui::LayerId::new(
            egui::Order::Background,
            egui::Id::new("scene-labels"),
        ))
        .with_clip_rect(scene);
    let project = |world: Vec3| {
        camera
            .world_to_viewport(transform, world)
            .ok()
            .map(|p| egui::pos2(p.x, p.y) + scene.min.to_vec2())
    };
    let font = FontId::proportional(15.0);
    match replay {
        Some(replay) if *view.mode.get() == Mode::Replay => {
            for (world, text) in replay.stem_labels() {
                if let Some(p) = project(world) {
                    painter.text(
                        p,
                        Align2::CENTER_BOTTOM,
                        text,
                        font.clone(),
                        Color32::from_rgb(20, 90, 30),
                    );
                }
            }
        }
        _ => {
            let half = 0.5 * PAD_FRACTION * view.arena.spacing;
            for (slot, pad) in view.arena.pads.iter().enumerate() {
                let Some(p) = project(*pad + Vec3::new(-half, 0.0, half)) else {
                    continue;
                };
                let selected = view.selection.selected == Some(slot);
                let fill = if selected {
                    SELECTED_MARK
                } else {
                    Color32::from_rgba_unmultiplied(30, 34, 40, 210)
                };
                painter.circle_filled(p, 11.0, fill);
                let ink = if selected { Color32::BLACK } else { Color32::WHITE };
                painter.text(
                    p,
                    Align2::CENTER_CENTER,
                    (slot + 1).to_string(),
                    font.clone(),
                    ink,
                );
            }
        }
    }
}
