//! The model of the paper, as plain Rust: no Bevy types, no I/O, no global state. Everything
//! is deterministic given its inputs; randomness enters only through a seeded RNG argument.

pub mod body_plan;
pub mod controller;
pub mod diff;
pub mod direct;
pub mod direct_diff;
pub mod genome;
pub mod genotype;
pub mod grid;
pub mod grn;
pub mod growth;
pub mod hormones;
pub mod measures;
pub mod mobility;
pub mod mutation;
pub mod segments;
pub mod viability;

pub use body_plan::{Block, BlockCounts, BlockKind, BodyPlan};
pub use controller::Controller;
pub use genome::{Genome, GenomeError, Protein, ProteinKind};
pub use genotype::{Encoding, Genotype, GrowthLog};
pub use grid::Voxel;
pub use growth::{Action, DevParams, Growth, Organism, Orientation, Turn, develop};
pub use mutation::{MutationRate, mutate};
pub use viability::{Individual, SameBodyAs, Viability};

use rand::SeedableRng;

/// The one generator behind everything that must replay: ChaCha8, named explicitly so a
/// seed means the same genome on every platform and every version of this app.
pub type SeededRng = rand_chacha::ChaCha8Rng;

pub fn seeded_rng(seed: u64) -> SeededRng {
    SeededRng::seed_from_u64(seed)
}

/// An independent stream of `seed` for slot `slot` of a generation.
pub fn slot_rng(seed: u64, slot: usize) -> SeededRng {
    let mut rng = seeded_rng(seed);
    rng.set_stream(slot as u64);
    rng
}
