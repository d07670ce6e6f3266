//! The plots window (L, drawn by `window.rs`): whether it is open, and each robot's
//! displacement and each of its actuated hinges' target and angle over time (and, under the
//! sensing controller, what it sensed), sampled as the robots run into its card.

mod window;

use crate::sim::arena::{Hinge, Robot};
use crate::sim::clock::{SETTLE_S, SimClock};
use crate::sim::controller::HingeControl;
use crate::sim::monitor::RobotMeasure;
use crate::view::actions::{PlotAction, UiAction};
use crate::view::cards::Cards;
use bevy::prelude::*;
use bevy_rapier3d::prelude::RapierContextEntityLink;

/// Physics steps between two samples of the displacement trace (10 a second).
const TRACE_EVERY_STEPS: u64 = 6;

/// Whether the window is open, and when the traces were last sampled.
#[derive(Resource, Debug, Default)]
pub struct Plots {
    pub open: bool,
    /// The sim clock's step at the last sample.
    sampled_at: Option<u64>,
}

/// The plots window, drawn in the window only.
pub(in crate::view) fn window_plugin(app: &mut App) {
    app.add_plugins(window::plugin);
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

/// Samples each robot's displacement and hinges; a clock back at the drop starts the traces
/// again.
fn trace(
    clock: Res<SimClock>,
    robots: Query<(&Robot, &RobotMeasure)>,
    hinges: Query<(&Hinge, &HingeControl, &RapierContextEntityLink)>,
    mut plots: ResMut<Plots>,
    mut cards: ResMut<Cards>,
) {
    let step = clock.steps();
    if plots.sampled_at.is_some_and(|last| step < last) {
        for card in cards.robots.values_mut() {
            card.trace.clear();
            card.hinges.clear();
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
    let t = clock.seconds();
    for (robot, m) in &robots {
        if let Some(card) = cards.robots.get_mut(&robot.slot) {
            // What the task scores: the robot's distance, or on the push arena its ball's.
            let scored = m.ball.map_or(m.displacement_m, |b| b.displacement_m);
            card.trace.push([t, f64::from(scored)]);
        }
    }
    for (hinge, control, link) in hinges.iter().filter(|(h, ..)| h.actuated) {
        let Ok((robot, m)) = robots.get(link.0) else {
            continue;
        };
        let Some(card) = cards.robots.get_mut(&robot.slot) else {
            continue;
        };
        let trace = card.hinges.entry(hinge.hinge).or_default();
        trace.targets.push([t, f64::from(control.target_rad)]);
        let angle = m.angle_rad.get(hinge.hinge).copied().unwrap_or_default();
        trace.angles.push([t, f64::from(angle)]);
        if let Some(senses) = control.drive.sensing().and_then(|s| s.senses()) {
            trace.senses.angle.push([t, senses.body.angle]);
            trace.senses.touch.push([t, senses.body.touch]);
            trace.senses.neighbours.push([t, senses.body.neighbours]);
        }
    }
}
