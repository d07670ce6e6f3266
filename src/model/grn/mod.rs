//! The paper's generative encoding (SPEC 2 to 5, 7): a genome of proteins and hormone
//! surfaces, the regulatory network it defines, development in the grid with its growth log
//! and the hinge births it records, mutation, and what changed between two genomes.

mod development;
mod diff;
mod genome;
pub mod hormones;
mod mutation;
mod network;

pub use development::{
    Action, ActionTable, Cell, CellKind, Enabled, Growth, GrowthError, GrowthStep, HingeBirth, Organism,
    Orientation, StemAction, Turn, choose_action, develop,
};
pub use diff::{GenomeDiff, Placed, ProteinChange, genome_diff};
pub use genome::{
    CHECKPOINT_RANGE, CHECKPOINTS_PER_SURFACE, DYNAMICS_RANGE, GenomeError, GrnGenome, HORMONE_LEN,
    MAX_PROTEINS, OUTPUT_COUNT, Output, PRECISION, Protein, ProteinKind, RANDOM_INPUTS, RANDOM_REGULATORY,
};
pub use mutation::mutate;
pub use network::{Grn, STEPS_PER_ACTION, Scratch};
