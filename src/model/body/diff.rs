//! The blocks a child's body plan gained and lost against its parent's, voxel by voxel.

use super::plan::{BlockCounts, BlockKind, BodyPlan};
use serde::Serialize;
use std::collections::HashSet;

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BodyDiff {
    /// Blocks at a voxel the parent had empty (or held a block of another kind), by kind.
    pub gained: BlockCounts,
    /// Blocks of the parent's the child no longer has at that voxel, by kind.
    pub lost: BlockCounts,
    pub blocks_before: usize,
    pub blocks_after: usize,
    /// Bounding box in blocks, x y z.
    pub size_before: [i32; 3],
    pub size_after: [i32; 3],
}

impl BodyDiff {
    pub fn same_body(&self) -> bool {
        self.gained.total() == 0 && self.lost.total() == 0
    }

    /// "body 41 -> 38 blocks, +2 -5" or "same body".
    pub fn summary(&self) -> String {
        if self.same_body() {
            return "same body".into();
        }
        format!(
            "body {} -> {} blocks, +{} -{}",
            self.blocks_before,
            self.blocks_after,
            self.gained.total(),
            self.lost.total()
        )
    }
}

/// Blocks gained and lost, voxel by voxel (both plans grow from the zygote at the origin).
pub fn body_diff(parent: &BodyPlan, child: &BodyPlan) -> BodyDiff {
    let cells = |plan: &BodyPlan| -> HashSet<([i32; 3], BlockKind)> {
        plan.blocks.iter().map(|b| (b.pos.into(), b.kind)).collect()
    };
    let (before, after) = (cells(parent), cells(child));
    BodyDiff {
        gained: counts(after.difference(&before)),
        lost: counts(before.difference(&after)),
        blocks_before: parent.blocks.len(),
        blocks_after: child.blocks.len(),
        size_before: extent(parent),
        size_after: extent(child),
    }
}

fn counts<'a>(cells: impl Iterator<Item = &'a ([i32; 3], BlockKind)>) -> BlockCounts {
    let mut c = BlockCounts::default();
    for (_, kind) in cells {
        match kind {
            BlockKind::Noop => c.noop += 1,
            BlockKind::Hinge => c.hinge += 1,
            BlockKind::Motor => c.motor += 1,
        }
    }
    c
}

fn extent(plan: &BodyPlan) -> [i32; 3] {
    if plan.blocks.is_empty() {
        [0, 0, 0]
    } else {
        plan.extent().into()
    }
}
