//! The model of the paper, as plain Rust: no Bevy types, no I/O, no global state. Everything
//! is deterministic given its inputs; randomness enters only through a seeded RNG argument.
//!
//! The folders are the model's parts, each importing only those before it: the clock, the
//! RNG and the parameters both encodings take; `body` (the grid and what a body plan is made
//! of); the two encodings side by side, `grn` (the paper's) and `direct` (SPEC 11's), neither
//! importing the other; `control` (what drives grown hinges); then `genotype`, which joins
//! the encodings, `difference` and `viability` (the nursery that draws a generation); `task`, the ground a
//! robot is dropped on, and `cmaes`, the learning of SPEC 14, stand apart. Every
//! name other layers use is re-exported here, so their paths survive moves inside.

mod body;
mod cmaes;
mod control;
mod difference;
mod direct;
mod fingerprint;
mod genotype;
mod grn;
mod params;
mod rng;
mod task;
mod timing;
mod viability;

pub use body::*;
pub use cmaes::{CmaError, CmaEs, CmaState, Samples, Strategy};
pub use control::*;
pub use difference::{Compared, Difference, GenotypeDiff};
pub use direct::*;
pub use genotype::{Developed, Encoding, Genotype, UnknownEncoding};
pub use grn::*;
pub use params::*;
pub use rng::{SeededRng, seeded_rng, slot_rng};
pub use task::{
    ARENA_REACH_M, Arena, BALL_RADIUS_M, Ball, Cuboid, DEFAULT_ROUGH_SEED, FIELD_SPACING_M, Footprint,
    HeightField, START_MARGIN_M, TERRACE_RISE_M, TERRACE_WIDTH_M, TERRACES, Task, UnknownTask,
};
pub use timing::{CYCLE_S, PHYSICS_HZ, SETTLE_S, SETTLE_STEPS, STEPS_PER_TICK, TICK_HZ, seconds};
pub(crate) use viability::is_zero;
pub use viability::{
    GENERATION_SIZE, Individual, MAX_DRAWS, MAX_MINIMUM, Nursery, SameBodyAs, Taken, Viability,
    ViabilityError, draw_until_viable, mutants, offspring, random_generation,
};
