//! The replay's own panel, at the bottom of the window: the step slider, step and play
//! buttons, the playback speed, and the paper's Figure-6 action table with the current row
//! highlighted. Every control writes a [`ReplayControl`].

use super::{Replay, STEPS_PER_S_RANGE};
use crate::view::Mode;
use crate::view::PanelSet;
use crate::view::actions::{ReplayControl, UiAction};
use crate::view::input::PanelArea;
use bevy::prelude::*;
use bevy_egui::{EguiContexts, EguiPrimaryContextPass, egui};
use egui::RichText;

const REPLAY_PANEL_HEIGHT: f32 = 250.0;
/// Every column of the action table is this wide: "SyD10" fits in monospace.
const TABLE_COLUMN_PX: f32 = 46.0;

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<ScrolledTo>()
        .add_systems(
            EguiPrimaryContextPass,
            replay_panel
                .in_set(PanelSet::Bottom)
                .run_if(in_state(Mode::Replay).and_then(resource_exists::<Replay>)),
        )
        .add_systems(OnExit(Mode::Replay), |mut scrolled: ResMut<ScrolledTo>| {
            scrolled.0 = None
        });
}

/// The table row last scrolled into view, so the table scrolls once per step.
#[derive(Resource, Default)]
struct ScrolledTo(Option<usize>);

fn replay_panel(
    mut contexts: EguiContexts,
    replay: Res<Replay>,
    mut area: ResMut<PanelArea>,
    mut actions: MessageWriter<UiAction>,
    mut scrolled_to: ResMut<ScrolledTo>,
) -> Result {
    let ctx = contexts.ctx_mut()?.clone();
    // What the side panel left: the window less its strip on the right.
    let mut rect = ctx.viewport_rect();
    rect.max.x -= area.right;
    let mut root = egui::Ui::new(
        ctx.clone(),
        "replay-root".into(),
        egui::UiBuilder::new()
            .layer_id(egui::LayerId::background())
            .max_rect(rect),
    );
    area.bottom = egui::Panel::bottom("replay")
        .exact_size(REPLAY_PANEL_HEIGHT)
        .resizable(false)
        .show(&mut root, |ui| {
            controls(ui, &replay, &mut actions);
            ui.separator();
            action_table(ui, &replay, &mut scrolled_to.0);
        })
        .response
        .rect
        .height();
    Ok(())
}

fn controls(ui: &mut egui::Ui, replay: &Replay, actions: &mut MessageWriter<UiAction>) {
    let last = replay.last_step();
    let mut send = |control| {
        actions.write(UiAction::Replay(control));
    };
    ui.horizontal(|ui| {
        ui.label(RichText::new(format!("Growth of robot {}", replay.slot + 1)).strong());
        ui.label(format!("step {} of {last}", replay.step));
        let buttons = [
            ("⏮", "first step (Home)", ReplayControl::First),
            ("◀", "step back (Left arrow)", ReplayControl::Back),
            (
                if replay.playing { "Pause" } else { "Play" },
                "Space",
                ReplayControl::TogglePlay,
            ),
            ("▶", "step forward (Right arrow)", ReplayControl::Forward),
            ("⏭", "last step (End)", ReplayControl::Last),
        ];
        for (text, hover, control) in buttons {
            if ui.button(text).on_hover_text(hover).clicked() {
                send(control);
            }
        }
        let mut step = replay.step;
        if ui
            .add(egui::Slider::new(&mut step, 0..=last).text("step"))
            .changed()
        {
            send(ReplayControl::Seek(step));
        }
        let mut rate = replay.steps_per_s;
        let speed = egui::DragValue::new(&mut rate)
            .range(STEPS_PER_S_RANGE)
            .speed(0.1)
            .suffix(" steps/s");
        if ui.add(speed).changed() {
            send(ReplayControl::SetRate(rate));
        }
        if ui.button("Leave replay (Esc)").clicked() {
            send(ReplayControl::Leave);
        }
    });
    ui.label(RichText::new(replay.legend()).small());
}

fn action_table(ui: &mut egui::Ui, replay: &Replay, scrolled_to: &mut Option<usize>) {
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
            for name in replay.table_header() {
                ui.label(RichText::new(name).strong());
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
