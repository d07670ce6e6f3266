//! What the plots window (L, plots_panel.rs) shows: whether it is open, and the live
//! generation's displacement over time, sampled as the robots run.

use super::actions::{PlotAction, UiAction};
use crate::sim::arena::Robot;
use crate::sim::measure::RobotMeasure;
use crate::sim::oscillator::{SETTLE_S, SimClock};
use bevy::prelude::*;

/// Physics steps between two samples of the displacement trace (10 a second).
const TRACE_EVERY_STEPS: u64 = 6;

/// Whether the window is open, and the live generation's displacement traces by slot.
#[derive(Resource, Debug, Default)]
pub struct Plots {
    pub open: bool,
    /// (seconds, metres) per robot slot, since the drop.
    pub traces: Vec<Vec<[f64; 2]>>,
    /// The sim clock's step at the last sample.
    sampled_at: Option<u64>,
}

pub(super) fn plugin(app: &mut App) {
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
fn trace(clock: Res<SimClock>, robots: Query<(&Robot, &RobotMeasure)>, mut plots: ResMut<Plots>) {
    let step = clock.steps();
    if plots.sampled_at.is_some_and(|last| step < last) {
        plots.traces.clear();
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
        if plots.traces.len() <= robot.slot {
            plots.traces.resize(robot.slot + 1, Vec::new());
        }
        plots.traces[robot.slot].push([clock.seconds(), f64::from(m.displacement_m)]);
    }
}
