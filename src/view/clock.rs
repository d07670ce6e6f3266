//! Pause, resume and the speed of the sim clock, from the window (Live only: a replay keeps
//! the clock paused and gives it back as it was), and the speed the simulation really runs
//! at, which falls below the chosen one when physics cannot keep up.

use super::Mode;
use super::actions::{ActionSet, ClockAction, UiAction};
use crate::sim::oscillator::SimClock;
use bevy::prelude::*;

/// Simulated seconds per real second over the last [`SPEED_WINDOW_S`] of real time; None
/// while paused or not yet measured.
#[derive(Resource, Debug, Default)]
pub struct RunningSpeed {
    pub factor: Option<f32>,
    /// Real and simulated seconds when the current window began.
    window_start: Option<(f64, f64)>,
}

const SPEED_WINDOW_S: f64 = 1.0;

impl RunningSpeed {
    /// The speed actually reached, when it is clearly below `chosen` (10% or more).
    pub fn falling_behind(&self, chosen: f32) -> Option<f32> {
        self.factor.filter(|&f| f < 0.9 * chosen)
    }
}

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<RunningSpeed>().add_systems(
        Update,
        (
            control.run_if(in_state(Mode::Live)).in_set(ActionSet::CarryOut),
            measure_speed,
        ),
    );
}

fn measure_speed(real: Res<Time<Real>>, clock: Res<SimClock>, mut speed: ResMut<RunningSpeed>) {
    let now = (real.elapsed_secs_f64(), clock.seconds());
    if clock.paused() {
        *speed = RunningSpeed::default();
        return;
    }
    match speed.window_start {
        // A restart (the clock went back) starts a new window.
        Some(start) if now.1 >= start.1 => {
            if now.0 - start.0 >= SPEED_WINDOW_S {
                speed.factor = Some(((now.1 - start.1) / (now.0 - start.0)) as f32);
                speed.window_start = Some(now);
            }
        }
        _ => speed.window_start = Some(now),
    }
}

fn control(mut actions: MessageReader<UiAction>, mut clock: ResMut<SimClock>) {
    for action in actions.read().filter_map(UiAction::clock) {
        match *action {
            ClockAction::TogglePause => {
                let paused = !clock.paused();
                clock.set_paused(paused);
            }
            ClockAction::SetSpeed(speed) => clock.set_speed(speed),
        }
    }
}
