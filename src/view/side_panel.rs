//! The right-hand panel: generation and lineage, the clock, the actions, one card per robot,
//! the Load list and the settings for the next generation, with the last message at its
//! foot. Every widget writes a [`UiAction`]; the panel changes nothing itself.

use super::actions::{
    BreedAction, CardAction, ClockAction, FileAction, HistoryAction, PlotAction, Status, TrialAction,
    UiAction, ViewAction,
};
use super::breeding::NextSeed;
use super::camera::PanelArea;
use super::cards::{self, Cards, SortBy};
use super::clock::RunningSpeed;
use super::files::{ExportChoice, SavedList};
use super::trial::Trials;
use super::{Mode, SavedGenomesDir, Selection};
use crate::model::diff::Difference;
use crate::model::growth::{MAX_STEM_CELLS_LIMIT, MAX_STEPS_LIMIT};
use crate::model::measures::{Morphology, Shape};
use crate::model::mutation::RATE_RANGE;
use crate::model::{DevParams, MutationRate, SameBodyAs};
use crate::report;
use crate::sim::arena::Robot;
use crate::sim::measure::RobotMeasure;
use crate::sim::oscillator::{CYCLE_S, MAX_SPEED, MIN_SPEED, Phase, SETTLE_S, SimClock};
use crate::sim::population::{GenerationStarted, Population, Settings};
use crate::sim::session::Session;
use crate::trial::TRIAL_RANGE_S;
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use bevy_egui::{EguiContexts, EguiPrimaryContextPass, egui};
use egui::{Color32, RichText};

/// The right panel's width in logical pixels: wide enough for a card, narrow enough to leave
/// most of a 1280-pixel window to the robots.
const PANEL_WIDTH: f32 = 350.0;
const SPEEDS: [f32; 6] = [0.25, 0.5, 1.0, 2.0, 4.0, 8.0];
const _: () = assert!(SPEEDS[0] >= MIN_SPEED && SPEEDS[5] <= MAX_SPEED);
pub const ERROR_COLOUR: Color32 = Color32::from_rgb(220, 60, 50);
pub const SELECTED_MARK: Color32 = Color32::from_rgb(240, 190, 40);

/// The panels are drawn in this order each pass: the side panel takes its strip first, the
/// replay panel the bottom of what is left, and the labels go over the rest.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PanelSet {
    Side,
    Bottom,
    Labels,
}

pub(super) fn plugin(app: &mut App) {
    app.configure_sets(
        EguiPrimaryContextPass,
        (PanelSet::Side, PanelSet::Bottom, PanelSet::Labels).chain(),
    )
    .init_resource::<Mutations>()
    .add_systems(Update, remember_mutations)
    .add_systems(EguiPrimaryContextPass, side_panel.in_set(PanelSet::Side));
}

/// What the panel reads.
#[derive(SystemParam)]
struct View<'w, 's> {
    population: Res<'w, Population>,
    robots: Query<'w, 's, (&'static Robot, &'static RobotMeasure)>,
    clock: Res<'w, SimClock>,
    selection: Res<'w, Selection>,
    status: Res<'w, Status>,
    list: Res<'w, SavedList>,
    dir: Res<'w, SavedGenomesDir>,
    mode: Res<'w, State<Mode>>,
    choice: Res<'w, ExportChoice>,
    next_seed: Res<'w, NextSeed>,
    mutations: Res<'w, Mutations>,
    session: Res<'w, Session>,
    running: Res<'w, RunningSpeed>,
    cards: Res<'w, Cards>,
    trials: Res<'w, Trials>,
}

impl View<'_, '_> {
    fn live(&self) -> bool {
        *self.mode.get() == Mode::Live
    }
}

fn side_panel(
    mut contexts: EguiContexts,
    view: View,
    mut area: ResMut<PanelArea>,
    mut actions: MessageWriter<UiAction>,
) -> Result {
    let ctx = contexts.ctx_mut()?.clone();
    let mut root = egui::Ui::new(
        ctx.clone(),
        "root".into(),
        egui::UiBuilder::new()
            .layer_id(egui::LayerId::background())
            .max_rect(ctx.viewport_rect()),
    );
    let right = egui::Panel::right("panel")
        .exact_size(PANEL_WIDTH)
        .resizable(false)
        .show(&mut root, |ui| {
            // The last message sits at the panel's foot, so it never moves a button.
            egui::Panel::bottom("status").show(ui, |ui| status_line(ui, &view.status));
            egui::ScrollArea::vertical().show(ui, |ui| {
                header(ui, &view, &mut actions);
                ui.separator();
                robot_cards(ui, &view, &mut actions);
                ui.separator();
                load_list(ui, &view, &mut actions);
                settings_ui(ui, &view, &mut actions);
            });
        })
        .response
        .rect
        .width();
    *area = PanelArea { right, bottom: 0.0 };
    Ok(())
}

fn header(ui: &mut egui::Ui, view: &View, actions: &mut MessageWriter<UiAction>) {
    ui.heading(format!("Generation {}", view.population.generation()));
    ui.label(RichText::new(lineage(&view.population)).small());
    ui.add_space(4.0);
    ui.label(clock_line(&view.clock));
    if let Some(actual) = view.running.falling_behind(view.clock.speed()) {
        let text = format!(
            "×{} chosen, running at ×{actual:.2}: physics cannot keep up",
            view.clock.speed()
        );
        ui.colored_label(ERROR_COLOUR, RichText::new(text).small());
    }
    ui.add_enabled_ui(view.live(), |ui| {
        clock_buttons(ui, &view.clock, actions);
        ui.add_space(4.0);
        action_buttons(ui, view, actions);
    });
}

fn clock_line(clock: &SimClock) -> String {
    let t = clock.seconds();
    let phase = match clock.phase() {
        Phase::Settling => format!("settling ({:.1} of {SETTLE_S:.0} s)", t),
        Phase::Oscillating { first_half } => format!(
            "oscillating, {} half ({:.1} of {CYCLE_S:.0} s)",
            if first_half { "first" } else { "second" },
            (t - SETTLE_S).rem_euclid(CYCLE_S)
        ),
    };
    let paused = if clock.paused() { " · paused" } else { "" };
    format!("t = {t:.1} s · {phase}{paused}")
}

fn clock_buttons(ui: &mut egui::Ui, clock: &SimClock, actions: &mut MessageWriter<UiAction>) {
    ui.horizontal(|ui| {
        let pause = if clock.paused() { "Resume (P)" } else { "Pause (P)" };
        if ui.button(pause).clicked() {
            actions.write(UiAction::Clock(ClockAction::TogglePause));
        }
        if ui.button("Restart (Space)").clicked() {
            actions.write(UiAction::Breed(BreedAction::Restart));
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
            if ui.selectable_label(clock.speed() == s, label).clicked() {
                actions.write(UiAction::Clock(ClockAction::SetSpeed(s)));
            }
        }
    });
}

fn action_buttons(ui: &mut egui::Ui, view: &View, actions: &mut MessageWriter<UiAction>) {
    let chosen = view.selection.selected.is_some();
    let mut button = |ui: &mut egui::Ui, enabled: bool, text: &str, action: UiAction| {
        if ui.add_enabled(enabled, egui::Button::new(text)).clicked() {
            actions.write(action);
        }
    };
    ui.horizontal(|ui| {
        button(
            ui,
            chosen,
            "Evolve from selected (E)",
            UiAction::Breed(BreedAction::Evolve),
        );
        button(
            ui,
            true,
            "New random (R)",
            UiAction::Breed(BreedAction::NewRandom),
        );
    });
    ui.horizontal(|ui| {
        button(ui, chosen, "Replay growth (G)", UiAction::EnterReplay);
        button(ui, true, "Overview (Home)", UiAction::View(ViewAction::Overview));
    });
    ui.horizontal(|ui| {
        button(ui, chosen, "Save selected (S)", UiAction::File(FileAction::Save));
        let ticked = view.choice.chosen.iter().filter(|&&c| c).count();
        let export = format!("Export chosen ({ticked})");
        button(ui, ticked > 0, &export, UiAction::File(FileAction::Export));
    });
    ui.horizontal(|ui| {
        let (back, forward) = (view.session.before().is_some(), view.session.after().is_some());
        button(ui, back, "Back (Ctrl+Z)", UiAction::History(HistoryAction::Back));
        let forward_text = "Forward (Ctrl+Shift+Z)";
        button(
            ui,
            forward,
            forward_text,
            UiAction::History(HistoryAction::Forward),
        );
        button(ui, true, "History (H)", UiAction::History(HistoryAction::Toggle));
    });
    let mut seconds = view.trials.seconds;
    ui.horizontal(|ui| {
        let idle = view.trials.running.is_none();
        button(ui, idle, "Run trial (T)", UiAction::Trial(TrialAction::Run));
        let field = egui::DragValue::new(&mut seconds)
            .range(TRIAL_RANGE_S.0..=TRIAL_RANGE_S.1)
            .speed(1.0)
            .suffix(" s");
        ui.add_enabled(idle, field);
        button(ui, true, "Plots (L)", UiAction::Plots(PlotAction::Toggle));
    });
    if seconds != view.trials.seconds {
        actions.write(UiAction::Trial(TrialAction::SetSeconds(seconds)));
    }
    if let Some(running) = &view.trials.running {
        let text = format!("trial of generation {}", running.generation);
        ui.add(
            egui::ProgressBar::new(running.fraction())
                .text(text)
                .animate(true),
        );
    }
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

fn robot_cards(ui: &mut egui::Ui, view: &View, actions: &mut MessageWriter<UiAction>) {
    ui.label(RichText::new("Robots — click one in the scene, or press 1-9").strong());
    sort_choice(ui, view, actions);
    let runs = cards::runs_by_slot(view.population.robots().len(), view.robots.iter());
    for slot in view.cards.order(&runs) {
        let selected = view.selection.selected == Some(slot);
        let stroke = if selected {
            egui::Stroke::new(2.0, SELECTED_MARK)
        } else {
            ui.visuals().widgets.noninteractive.bg_stroke
        };
        egui::Frame::group(ui.style()).stroke(stroke).show(ui, |ui| {
            ui.set_width(ui.available_width());
            robot_card(ui, view, slot, actions);
        });
    }
}

fn robot_card(ui: &mut egui::Ui, view: &View, slot: usize, actions: &mut MessageWriter<UiAction>) {
    let robot = &view.population.robots()[slot];
    let selected = view.selection.selected == Some(slot);
    let spawned = view.robots.iter().find(|(r, _)| r.slot == slot);
    let counts = robot.body_plan.counts();
    ui.horizontal(|ui| {
        let title =
            RichText::new(format!("{} Robot {}", if selected { "★" } else { " " }, slot + 1)).strong();
        let title = if selected {
            title.color(SELECTED_MARK)
        } else {
            title
        };
        let pick = ui.add_enabled(view.live(), egui::Button::selectable(selected, title));
        if pick.clicked() {
            actions.write(UiAction::View(ViewAction::Select(slot)));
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
        let locked = spawned.map_or(0, |(r, _)| r.assembly.locked_hinges.len());
        ui.label(format!("{locked} locked ·"));
        match spawned.map(|(_, m)| m) {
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
            let mut chosen = view.choice.chosen[slot];
            if ui.checkbox(&mut chosen, "export").changed() {
                actions.write(UiAction::File(FileAction::Choose { slot, chosen }));
            }
        });
    });
    if let Some(m) = view.cards.morphologies.get(slot) {
        measures_line(ui, m);
    }
    if let Some((_, m)) = spawned.filter(|(_, m)| m.joints_gave_way()) {
        let text = if m.past_stops() {
            format!("a hinge passed its stop by {:.2} rad", m.worst_stop_excess_rad())
        } else {
            format!("a hinge came {:.0} mm apart", m.widest_anchor_gap_m * 1e3)
        };
        let text = format!("{text}: this run is not to be trusted");
        ui.colored_label(ERROR_COLOUR, RichText::new(text).small());
    }
    if let Some(same) = robot.same_body_as {
        same_body(ui, same);
    }
    if let Some(mutation) = view.mutations.0.get(slot).and_then(Option::as_ref) {
        mutated(ui, slot, mutation);
    }
}

fn sort_choice(ui: &mut egui::Ui, view: &View, actions: &mut MessageWriter<UiAction>) {
    ui.horizontal(|ui| {
        ui.label("Sort by");
        let mut by = view.cards.sort_by;
        egui::ComboBox::from_id_salt("sort by")
            .selected_text(by.label())
            .show_ui(ui, |ui| {
                for choice in SortBy::ALL {
                    ui.selectable_value(&mut by, choice, choice.label());
                }
            });
        if by != view.cards.sort_by {
            actions.write(UiAction::Cards(CardAction::SortBy(by)));
        }
    });
}

/// Size, symmetry and regularity on the card; every measure on hover.
fn measures_line(ui: &mut egui::Ui, m: &Morphology) {
    let shape = match m.shape {
        Shape::Line => "line",
        Shape::Flat => "flat",
        Shape::ThreeD => "3-D",
    };
    let line = format!(
        "size {} · symmetry {:.2} · regularity {:.2} · {shape}",
        m.size, m.symmetry, m.regularity
    );
    let [x, y, z] = m.extent;
    let details = format!(
        "box {x} x {y} x {z} blocks\n{} segments, {} joints, {} locked hinges, {} actuated\n\
         {} limbs · limb length {:.2} · branching {:.2}\ncoverage {:.2} · proportion {:.2}",
        m.segments,
        m.joints,
        m.locked_hinges,
        m.actuated_hinges,
        m.limbs,
        m.limb_length,
        m.branching,
        m.coverage,
        m.proportion
    );
    ui.label(RichText::new(line).small()).on_hover_text(details);
}

/// Distinct bodies could not be had within the draws: whose body this robot repeats.
fn same_body(ui: &mut egui::Ui, same: SameBodyAs) {
    let text = match same {
        SameBodyAs::Parent => "same body as its parent".to_string(),
        SameBodyAs::Robot(k) => format!("same body as robot {}", k + 1),
    };
    ui.colored_label(ERROR_COLOUR, RichText::new(text).small());
}

/// What mutated in each robot from its parent: a line and the lines `watchmaker diff`
/// prints, worked out once per generation (the cards are drawn every frame).
#[derive(Resource, Debug, Default)]
struct Mutations(Vec<Option<Mutation>>);

#[derive(Debug)]
struct Mutation {
    summary: String,
    detail: Vec<String>,
}

impl Mutation {
    fn of(difference: &Difference) -> Mutation {
        let mut text = Vec::new();
        // Writing into memory cannot fail.
        let _ = report::write_difference(&mut text, difference);
        Mutation {
            summary: format!("mutated: {}", difference.summary()),
            detail: String::from_utf8_lossy(&text)
                .lines()
                .skip(1)
                .map(|l| l.trim().to_string())
                .collect(),
        }
    }
}

fn remember_mutations(
    mut started: MessageReader<GenerationStarted>,
    population: Res<Population>,
    mut mutations: ResMut<Mutations>,
) {
    if !started.read().any(GenerationStarted::is_new) {
        return;
    }
    let of = |slot| population.difference(slot).as_ref().map(Mutation::of);
    mutations.0 = (0..population.robots().len()).map(of).collect();
}

/// A mutant's line, opening to the detail.
fn mutated(ui: &mut egui::Ui, slot: usize, mutation: &Mutation) {
    let wrapped = |ui: &mut egui::Ui, text: &str| {
        ui.add(egui::Label::new(RichText::new(text).small()).wrap());
    };
    wrapped(ui, &mutation.summary);
    egui::CollapsingHeader::new(RichText::new("what mutated").small())
        .id_salt(("mutated", slot))
        .show_unindented(ui, |ui| {
            for line in &mutation.detail {
                wrapped(ui, line);
            }
        });
}

fn load_list(ui: &mut egui::Ui, view: &View, actions: &mut MessageWriter<UiAction>) {
    let dir = view.dir.0.display().to_string();
    let count = if view.list.current {
        let count = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
        let (files, sessions) = (view.list.files.len(), view.list.sessions.len());
        format!(" ({}, {})", count(files, "genome"), count(sessions, "session"))
    } else {
        String::new()
    };
    egui::CollapsingHeader::new(format!("Load from {dir}/{count}"))
        .id_salt("load")
        .show(ui, |ui| {
            // Opening the list reads the folder if it is not current.
            let clicked = ui.small_button("Refresh").clicked();
            if clicked || !view.list.current {
                actions.write(UiAction::File(FileAction::RefreshList));
            }
            if let Some(e) = &view.list.error {
                ui.colored_label(ERROR_COLOUR, e);
            }
            if view.list.files.is_empty() && view.list.sessions.is_empty() && view.list.error.is_none() {
                ui.label("nothing saved yet");
            }
            if !view.list.sessions.is_empty() {
                // The autosaved sessions, the last written first, then the genomes.
                ui.label(RichText::new("Sessions").strong());
                for file in &view.list.sessions {
                    let entry = (file.name(), file.summary(), file.session.is_ok());
                    file_entry(ui, view, "Open", &file.path, entry, actions);
                }
                ui.label(RichText::new("Genomes").strong());
            }
            for file in &view.list.files {
                let entry = (file.name(), file.summary(), file.genome.is_ok());
                file_entry(ui, view, "Load", &file.path, entry, actions);
            }
        });
}

/// A file of the list: its button and name, then its summary (in red when unreadable).
fn file_entry(
    ui: &mut egui::Ui,
    view: &View,
    verb: &str,
    path: &std::path::Path,
    (name, summary, readable): (String, String, bool),
    actions: &mut MessageWriter<UiAction>,
) {
    ui.horizontal(|ui| {
        if ui
            .add_enabled(view.live(), egui::Button::new(verb).small())
            .clicked()
        {
            actions.write(UiAction::Breed(BreedAction::Load(path.to_path_buf())));
        }
        ui.label(name);
    });
    let summary = RichText::new(summary).small();
    if readable {
        ui.label(summary);
    } else {
        ui.colored_label(ERROR_COLOUR, summary);
    }
}

fn settings_ui(ui: &mut egui::Ui, view: &View, actions: &mut MessageWriter<UiAction>) {
    let mut settings = view.population.settings;
    let mut next_seed = view.next_seed.0;
    egui::CollapsingHeader::new("Settings (for the next generation)")
        .id_salt("settings")
        .show(ui, |ui| {
            ui.add_enabled_ui(view.live(), |ui| {
                egui::Grid::new("settings-grid")
                    .num_columns(2)
                    .show(ui, |ui| settings_grid(ui, &mut settings, &mut next_seed));
            });
        });
    if settings != view.population.settings || next_seed != view.next_seed.0 {
        actions.write(UiAction::Breed(BreedAction::Configure { settings, next_seed }));
    }
}

fn settings_grid(ui: &mut egui::Ui, settings: &mut Settings, next_seed: &mut u64) {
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
    ui.label("distinct bodies");
    ui.checkbox(&mut settings.viability.distinct_bodies, "")
        .on_hover_text("redraw a robot whose body repeats its parent's or an earlier robot's");
    ui.end_row();
    ui.label("seed of New random");
    ui.add(egui::DragValue::new(next_seed));
    ui.end_row();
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
