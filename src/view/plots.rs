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
    let restarted = plots
        .traces
        .iter()
        .flat_map(|t| t.last())
        .any(|p| p[0] > clock.seconds());
    if restarted {
        plots.traces.clear();
    }
    let last = plots
        .traces
        .iter()
        .flat_map(|t| t.last())
        .map(|p| p[0])
        .fold(-1.0, f64::max);
    if clock.seconds() < SETTLE_S || clock.seconds() - last < TRACE_EVERY_STEPS as f64 / 60.0 - 1e-9 {
        return;
    }
    for (robot, m) in &robots {
        if plots.traces.len() <= robot.slot {
            plots.traces.resize(robot.slot + 1, Vec::new());
        }
        plots.traces[robot.slot].push([clock.seconds(), f64::from(m.displacement_m)]);
    }
}
