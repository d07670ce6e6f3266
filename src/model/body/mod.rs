//! A robot's body on the grid (SPEC 1, 5): the blocks and their voxels, the rigid segments
//! and joints they make, the hinges a loop holds still, the morphology measures and what
//! changed between two bodies. Neither encoding is known here: both grow a [`BodyPlan`].

mod diff;
mod forest;
mod grid;
mod measures;
mod mobility;
mod plan;
mod segments;
mod union_find;

pub use diff::{BodyDiff, body_diff};
pub use forest::spanning_tree;
pub use grid::{FACES, Voxel, axis_of, face_neighbours, to_f32};
pub use measures::{Morphology, Shape, regularity, symmetry};
pub use mobility::{HingeLink, held_by_loops};
pub use plan::{
    BLOCK_EDGE_M, Block, BlockCounts, BlockKind, BodyPlan, HINGE_MASS_KG, MOTOR_MASS_KG, NOOP_MASS_KG,
};
pub use segments::{HingeJoint, Segmentation};
