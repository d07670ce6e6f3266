//! What drives a grown robot's hinges (SPEC 6, 9): the controller chosen by name, the paper's
//! square wave, a sinusoid per hinge, a learned gait (SPEC 14), the robot's own GRN in each hinge, that GRN reading its
//! body, and the drive of every hinge with the targets it gives.

mod controller;
mod drives;
mod gait;
mod grn_hinge;
mod oscillator;
mod report;
mod sensing;
mod sine;

pub use controller::{
    Controller, MOVING_RANGE_RAD, MOVING_WINDOW_STEPS, TARGET_LIMIT_RAD, UnknownController,
};
pub use drives::{HingeDrive, moving, sense_and_tick, targets, tick_targets};
pub use gait::{GAIT_PERIOD_S, Gait, GaitError, GaitHinge, GaitWave};
pub use grn_hinge::{GRN_STEPS_PER_TICK, GrnHinge, Network, clock_x};
pub use oscillator::square_wave;
pub use report::{TickRecord, Wiring, reported_tick, reported_ticks};
pub use sensing::{BodyReading, BodySenses, Neighbours, Sense, Senses, SensingHinge};
pub use sine::Sinusoid;
