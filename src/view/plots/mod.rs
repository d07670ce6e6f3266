//! The plots window (L, drawn by `window.rs`): whether it is open, and each robot's
//! displacement over time, sampled as the robots run into its card's trace.

pub mod window;

use crate::sim::arena::Robot;
use crate::sim::monitor::RobotMeasure;
use crate::sim::oscillator::{SETTLE_S, SimClock};
use crate::view::actions::{PlotAction, UiAction};
use crate::view::cards::Cards;
use bevy::prelude::*;

/// Physics steps between two samples of the displacement trace (10 a second).
const TRACE_EVERY_STEPS: u64 = 6;

/// Whether the window is open, and when the traces were last sampled.
#[derive(Resource, Debug, Default)]
pub struct Plots {
    pub open: bool,
    /// The sim clock's step at the last sample.
    sampled_at: Option<u64>,
}

pub(in crate::view) fn plugin(app: &mut App) {
    app.init_resource::<Plots>().add_systems(Update, (toggle, trace));
}

fn toggle(mut actions: MessageReader<UiAction>, mut plots: ResMut<Plots>) {
    for action in actions.read().filter_map(UiAction::plots) {
        match action {
            PlotAction::Toggle => plots.open = !plots.open,
        }
    }
}

/// Samples each robot's displacement; a clock back at the drop starts the traces again.
fn trace(
    clock: Res<SimClock>,
    robots: Query<(&Robot, &RobotMeasure)>,
    mut plots: ResMut<Plots>,
    mut cards: ResMut<Cards>,
) {
    let step = clock.steps();
    if plots.sampled_at.is_some_and(|last| step < last) {
        for card in cards.robots.values_mut() {
            card.trace.clear();
        }
        plots.sampled_at = None;
    }
    let due = plots
        .sampled_at
        .is_none_or(|last| step >= last + TRACE_EVERY_STEPS);
    if clock.seconds() < SETTLE_S || !due {
        return;
    }
    plots.sampled_at = Some(step);
    for (robot, m) in &robots {
        if let Some(card) = cards.robots.get_mut(&robot.slot) {
            card.trace.push([clock.seconds(), f64::from(m.displacement_m)]);
        }
    }
}
