//! The clock every controller shares (SPEC 6, 9): physics steps at 60 Hz from the drop, a
//! 5 s settle with every hinge held at 0, then cycles of 6 s, the GRN ticking at 20 Hz.

/// Physics steps per second: every controller is evaluated at these.
pub const PHYSICS_HZ: f64 = 60.0;
/// Seconds after the drop during which every controller holds its hinges at 0.
pub const SETTLE_S: f64 = 5.0;
/// The physics step at which the controllers start.
pub const SETTLE_STEPS: u64 = 300;
/// The oscillator's period, the GRN clock's and the sinusoids'.
pub const CYCLE_S: f64 = 6.0;
/// The GRN controller's tick rate, and the rate `control` samples every controller at.
pub const TICK_HZ: u64 = 20;
/// Physics steps per GRN tick.
pub const STEPS_PER_TICK: u64 = 3;

/// Seconds since the drop at physics step `step`.
pub fn seconds(step: u64) -> f64 {
    step as f64 / PHYSICS_HZ
}
