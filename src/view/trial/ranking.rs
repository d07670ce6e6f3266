//! The last trial's ranking window (`mod.rs` runs the trials).

use super::Trials;
use crate::breeding::Session;
use crate::sim::breed::Current;
use crate::view::PanelSet;
use crate::view::actions::{TrialAction, UiAction, ViewAction};
use crate::view::theme::{ERROR_COLOUR, action_button};
use bevy::prelude::*;
use bevy_egui::{EguiContexts, EguiPrimaryContextPass, egui};

pub(super) fn plugin(app: &mut App) {
    app.add_systems(EguiPrimaryContextPass, ranking_window.after(PanelSet::Side));
}

/// The last trial's ranking, best first, each row a button that selects its robot while
/// its generation is the live one.
fn ranking_window(
    mut contexts: EguiContexts,
    trials: Res<Trials>,
    session: Res<Current<Session>>,
    mut actions: MessageWriter<UiAction>,
) -> Result {
    let Some((node, result)) = &trials.shown else {
        return Ok(());
    };
    let ctx = contexts.ctx_mut()?.clone();
    let live = *node == session.current;
    let mut open = true;
    egui::Window::new(format!(
        "Trial: generation {}, {:.0} s, {}",
        result.generation, result.seconds, result.side
    ))
    .open(&mut open)
    .default_width(300.0)
    .show(&ctx, |ui| {
        let pushed = result
            .ranking
            .iter()
            .any(|row| row.run.ball_displacement_m.is_some());
        ui.label(match pushed {
            true => "How far each robot pushed its ball since t = 5 s, farthest first",
            false => "Displacement of the centre of mass since t = 5 s, farthest first",
        });
        for (rank, row) in result.ranking.iter().enumerate() {
            let moved = 100.0 * row.run.displacement_m;
            let went = match row.run.ball_displacement_m {
                Some(ball) => format!("ball {:.1} cm (itself {moved:.1} cm)", 100.0 * ball),
                None => format!("{moved:.1} cm"),
            };
            let text = format!("{}. robot {}: {went}", rank + 1, row.slot + 1);
            ui.horizontal(|ui| {
                let select = UiAction::View(ViewAction::Select(row.slot));
                action_button(ui, live, &text, select, &mut actions);
                if row.run.unstable {
                    ui.colored_label(ERROR_COLOUR, "unstable");
                } else if row.run.joints_gave_way() {
                    ui.colored_label(ERROR_COLOUR, "joints gave way");
                }
            });
        }
        if !live {
            ui.label("(another generation is live: its robots cannot be selected here)");
        }
    });
    if !open {
        actions.write(UiAction::Trial(TrialAction::Close));
    }
    Ok(())
}
