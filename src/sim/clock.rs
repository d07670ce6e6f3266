//! The clock the controllers read: physics steps since the drop, paused and sped up through
//! Bevy's virtual time, restarted with every drop.

use super::SimSet;
use super::breed::GenerationStarted;
use super::physics::PHYSICS_HZ;
use bevy::prelude::*;

pub use crate::model::{CYCLE_S, SETTLE_S};
pub const MIN_SPEED: f32 = 0.25;
pub const MAX_SPEED: f32 = 8.0;

/// Simulated time since the robots were dropped, counted in physics steps so it never drifts.
#[derive(Resource, Debug, Clone, PartialEq)]
pub struct SimClock {
    steps: u64,
    paused: bool,
    speed: f32,
}

impl Default for SimClock {
    fn default() -> Self {
        SimClock {
            steps: 0,
            paused: false,
            speed: 1.0,
        }
    }
}

/// What the controller is doing at a given time.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Phase {
    Settling,
    /// `first_half` drives normal hinges towards -pi/3, the second half towards +pi/3.
    Oscillating {
        first_half: bool,
    },
}

impl SimClock {
    pub fn steps(&self) -> u64 {
        self.steps
    }

    pub fn seconds(&self) -> f64 {
        self.steps as f64 / PHYSICS_HZ
    }

    pub fn phase(&self) -> Phase {
        phase_at(self.seconds())
    }

    pub fn paused(&self) -> bool {
        self.paused
    }

    pub fn set_paused(&mut self, paused: bool) {
        self.paused = paused;
    }

    /// Simulated seconds per real second in the window, clamped to x0.25..x8.
    pub fn speed(&self) -> f32 {
        self.speed
    }

    pub fn set_speed(&mut self, speed: f32) {
        self.speed = if speed.is_finite() {
            speed.clamp(MIN_SPEED, MAX_SPEED)
        } else {
            1.0
        };
    }

    /// Back to the drop; pause and speed stay as the user set them.
    pub fn restart(&mut self) {
        self.steps = 0;
    }

    /// `steps` more physics steps have been taken.
    pub(super) fn advance(&mut self, steps: u64) {
        self.steps += steps;
    }
}

pub fn phase_at(t: f64) -> Phase {
    if t < SETTLE_S {
        Phase::Settling
    } else {
        Phase::Oscillating {
            first_half: (t - SETTLE_S).rem_euclid(CYCLE_S) < CYCLE_S / 2.0,
        }
    }
}

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<SimClock>()
        .add_systems(PreUpdate, follow_clock_settings)
        .add_systems(PreUpdate, restart_with_the_drop.in_set(SimSet::Reset));
}

/// The fixed loop runs on virtual time, so pausing and speeding up the clock is done there.
fn follow_clock_settings(clock: Res<SimClock>, mut time: ResMut<Time<Virtual>>) {
    if !clock.is_changed() {
        return;
    }
    if clock.paused != time.is_paused() {
        if clock.paused {
            time.pause();
        } else {
            time.unpause();
        }
    }
    if clock.speed != time.relative_speed() {
        time.set_relative_speed(clock.speed);
    }
}

/// Every drop, a new generation or a restart, starts the clock at 0.
fn restart_with_the_drop(mut started: MessageReader<GenerationStarted>, mut clock: ResMut<SimClock>) {
    if started.read().count() > 0 {
        clock.restart();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_phases_of_the_clock() {
        let at = |steps| {
            SimClock {
                steps,
                ..SimClock::default()
            }
            .phase()
        };
        assert_eq!(at(299), Phase::Settling);
        assert_eq!(
            at(300),
            Phase::Oscillating { first_half: true },
            "5 s is 300 steps exactly"
        );
        assert_eq!(at(479), Phase::Oscillating { first_half: true });
        assert_eq!(at(480), Phase::Oscillating { first_half: false });
    }
}
