//! SPEC 11's direct encoding, the baseline seeds/003 compares a generative encoding with: a
//! tree of modules (cubes, and servos of a hinge and its motor, each with its own sinusoid),
//! laid on the grid in node order, its random draw, its mutation and what changed between two
//! trees.

mod diff;
mod laying;
mod mutation;
mod tree;

pub use diff::{DirectDiff, ServoChange, Site};
pub use laying::Laid;
pub use mutation::mutate_direct;
pub use tree::{DirectError, DirectGenome, DirectNode, Module};
