//! The paper's controller (SPEC 6) and the clock it reads: 5 s holding every actuated hinge at
//! 0, then a 6 s square wave between -pi/3 and +pi/3, every third hinge inverted.

use super::SimSet;
use super::arena::{Frozen, Hinge};
use super::breed::GenerationStarted;
use super::physics::{HINGE_LIMIT_RAD, PHYSICS_HZ, drive};
use bevy::prelude::*;
use bevy_rapier3d::prelude::*;

/// Seconds after the drop during which the robots settle with their hinges held straight.
pub const SETTLE_S: f64 = 5.0;
/// Period of the oscillation; the first half drives towards -pi/3.
pub const CYCLE_S: f64 = 6.0;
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

/// The angle hinge number `hinge` (birth order) is driven towards at time `t`.
pub fn target_angle(t: f64, hinge: usize) -> f32 {
    let target = match phase_at(t) {
        Phase::Settling => return 0.0,
        Phase::Oscillating { first_half: true } => -HINGE_LIMIT_RAD,
        Phase::Oscillating { first_half: false } => HINGE_LIMIT_RAD,
    };
    if hinge % 3 == 2 { -target } else { target }
}

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<SimClock>()
        .add_systems(PreUpdate, follow_clock_settings)
        .add_systems(PreUpdate, restart_with_the_drop.in_set(SimSet::Reset))
        .add_systems(FixedUpdate, drive_hinges.in_set(SimSet::Control))
        .add_systems(FixedUpdate, tick.in_set(SimSet::Tick));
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

fn tick(mut clock: ResMut<SimClock>) {
    clock.steps += 1;
}

/// Sets each actuated hinge's servo target for the coming step; a joint is marked changed
/// only when its target moves, so Rapier's copy is not rebuilt every step.
fn drive_hinges(
    clock: Res<SimClock>,
    hinges: Query<&Hinge, Without<Frozen>>,
    mut impulse: Query<&mut ImpulseJoint>,
    mut multibody: Query<&mut MultibodyJoint>,
) {
    let t = clock.seconds();
    for hinge in hinges.iter().filter(|h| h.actuated) {
        let target = target_angle(t, hinge.hinge);
        let target = if hinge.reversed { -target } else { target };
        if let Ok(mut joint) = impulse.get_mut(hinge.joint) {
            if drive(&mut joint.bypass_change_detection().data.as_mut().raw, target) {
                joint.set_changed();
            }
        } else if let Ok(mut joint) = multibody.get_mut(hinge.joint)
            && drive(&mut joint.bypass_change_detection().data.as_mut().raw, target)
        {
            joint.set_changed();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_square_wave_of_spec_6() {
        let l = HINGE_LIMIT_RAD;
        for (t, normal) in [
            (0.0, 0.0),
            (4.99, 0.0),
            (5.0, -l),
            (7.99, -l),
            (8.0, l),
            (10.99, l),
            (11.0, -l),
            (14.0, l),
        ] {
            assert_eq!(target_angle(t, 0), normal, "t = {t}");
            assert_eq!(target_angle(t, 2), -normal, "hinge 2 is inverted at t = {t}");
            assert_eq!(target_angle(t, 4), normal);
            assert_eq!(target_angle(t, 5), -normal, "hinge 5 is inverted");
        }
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
