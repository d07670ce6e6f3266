//! The history window (H): the session's tree of generations, one row each, with the robot
//! it came from, the robot picked in it and that robot's size. A generation's first child
//! continues its line; every later one starts an indented branch. Clicking a row shows that
//! generation again.

use super::HistoryWindow;
use crate::breeding::{Row, Session, row_text, rows};
use crate::sim::breed::Current;
use crate::view::Mode;
use crate::view::PanelSet;
use crate::view::actions::{HistoryAction, UiAction};
use crate::view::theme::SELECTED_MARK;
use bevy::prelude::*;
use bevy_egui::{EguiContexts, EguiPrimaryContextPass, egui};
use egui::RichText;

const INDENT: f32 = 14.0;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(
        EguiPrimaryContextPass,
        history_window
            .run_if(in_state(Mode::Live))
            .after(PanelSet::Side)
            .before(PanelSet::Labels),
    );
}

fn history_window(
    mut contexts: EguiContexts,
    session: Res<Current<Session>>,
    window: Res<HistoryWindow>,
    mut actions: MessageWriter<UiAction>,
) -> Result {
    if !window.open {
        return Ok(());
    }
    let ctx = contexts.ctx_mut()?.clone();
    let mut open = true;
    egui::Window::new("History (H)")
        .open(&mut open)
        .default_pos([12.0, 12.0])
        .default_width(380.0)
        .show(&ctx, |ui| {
            ui.label(RichText::new("Click a generation to see its robots again.").small());
            egui::ScrollArea::vertical().max_height(420.0).show(ui, |ui| {
                for row in rows(&session) {
                    history_row(ui, &session, row, &mut actions);
                }
            });
        });
    if !open {
        actions.write(UiAction::History(HistoryAction::Toggle));
    }
    Ok(())
}

fn history_row(ui: &mut egui::Ui, session: &Session, row: Row, actions: &mut MessageWriter<UiAction>) {
    let current = row.node == session.current;
    ui.horizontal(|ui| {
        ui.add_space(INDENT * row.depth as f32);
        let text = RichText::new(row_text(session, row.node));
        let text = if current {
            text.color(SELECTED_MARK).strong()
        } else {
            text
        };
        if ui.add(egui::Button::selectable(current, text)).clicked() && !current {
            actions.write(UiAction::History(HistoryAction::Revisit(row.node)));
        }
    });
}
