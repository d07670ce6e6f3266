//! The history window (H): the session's tree of generations, one row each, with the robot
//! it came from, the robot picked in it and that robot's size. A generation's first child
//! continues its line; every later one starts an indented branch. Clicking a row shows that
//! generation again.

use super::HistoryWindow;
use crate::breeding::{Origin, Session};
use crate::sim::breed::Current;
use crate::view::Mode;
use crate::view::actions::{HistoryAction, UiAction};
use crate::view::side_panel::PanelSet;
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

/// One line of the tree.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Row {
    pub node: usize,
    /// How many branches deep it is.
    pub depth: usize,
}

/// The session's nodes in the order the window lists them: each root, then depth first,
/// the first child on its parent's line and later ones a level deeper.
pub fn rows(session: &Session) -> Vec<Row> {
    let mut rows = Vec::with_capacity(session.nodes.len());
    let roots = (0..session.nodes.len()).filter(|&n| session.nodes[n].parent().is_none());
    let mut stack: Vec<Row> = roots.map(|node| Row { node, depth: 0 }).collect();
    stack.reverse();
    while let Some(row) = stack.pop() {
        rows.push(row);
        let children: Vec<usize> = session.children(row.node).collect();
        for (k, &node) in children.iter().enumerate().rev() {
            let depth = row.depth + usize::from(k > 0);
            stack.push(Row { node, depth });
        }
    }
    rows
}

/// "gen 3 · robot 5 of gen 2 · picked 4 (31 blocks)".
pub fn row_text(session: &Session, node: usize) -> String {
    let n = &session.nodes[node];
    let origin = match &n.origin {
        Origin::Random => format!("random, seed {}", n.settings.seed),
        Origin::Evolved { from, robot } => {
            format!("robot {} of gen {}", robot + 1, session.nodes[*from].generation)
        }
        Origin::Loaded { genomes, .. } => match genomes.as_slice() {
            [one] => format!("loaded {}", one.source),
            [first, rest @ ..] => format!("loaded {} and {} more", first.source, rest.len()),
            [] => "loaded nothing".into(),
        },
        Origin::Searched { from, robot, run } => match robot {
            Some(r) => format!(
                "automated from robot {} of gen {} ({})",
                r + 1,
                session.nodes[*from].generation,
                run.summary()
            ),
            None => format!("automated run ({})", run.summary()),
        },
    };
    let picked = match n.picked {
        Some(k) => format!(
            " · picked {} ({} blocks)",
            k + 1,
            n.sizes.get(k).copied().unwrap_or(0)
        ),
        None => String::new(),
    };
    let branches = session.children(node).count();
    let fork = if branches > 1 {
        format!(" · {branches} branches")
    } else {
        String::new()
    };
    format!("gen {} · {origin}{picked}{fork}", n.generation)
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
