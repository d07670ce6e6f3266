//! The body plan: the blocks a grown organism becomes (noop, hinge, motor) on the grid, in
//! birth order, so that hinge indices are the birth order the oscillator needs (SPEC 6).

use super::grid::{Voxel, face_neighbours};
use serde::{Deserialize, Serialize};
use std::collections::{HashMap, VecDeque};

/// Edge of every block, in metres (SPEC 4).
pub const BLOCK_EDGE_M: f64 = 0.05;
/// Each kind's mass (SPEC 5): what the simulation weighs and the parts list sums.
pub const NOOP_MASS_KG: f32 = 0.040;
pub const HINGE_MASS_KG: f32 = 0.050;
pub const MOTOR_MASS_KG: f32 = 0.080;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum BlockKind {
    Noop,
    Hinge,
    Motor,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Block {
    pub pos: Voxel,
    pub kind: BlockKind,
    /// Hinges only: the rotation axis (the mother's up at the special division).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axis: Option<Voxel>,
    /// Hinges only: towards the half that carries the motor born with it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub forward: Option<Voxel>,
}

impl BlockKind {
    pub fn mass_kg(self) -> f32 {
        match self {
            BlockKind::Noop => NOOP_MASS_KG,
            BlockKind::Hinge => HINGE_MASS_KG,
            BlockKind::Motor => MOTOR_MASS_KG,
        }
    }
}

impl Block {
    pub fn new(pos: Voxel, kind: BlockKind) -> Self {
        Block {
            pos,
            kind,
            axis: None,
            forward: None,
        }
    }
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct BlockCounts {
    pub noop: usize,
    pub hinge: usize,
    pub motor: usize,
}

impl BlockCounts {
    pub fn total(&self) -> usize {
        self.noop + self.hinge + self.motor
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BodyPlan {
    /// Birth order; block 0 is the zygote's own cell.
    pub blocks: Vec<Block>,
}

impl BodyPlan {
    pub fn counts(&self) -> BlockCounts {
        let mut c = BlockCounts::default();
        for b in &self.blocks {
            match b.kind {
                BlockKind::Noop => c.noop += 1,
                BlockKind::Hinge => c.hinge += 1,
                BlockKind::Motor => c.motor += 1,
            }
        }
        c
    }

    /// Modules as SPEC 11 counts them: a noop block is a cube, a hinge (with its motor) a
    /// servo.
    pub fn modules(&self) -> usize {
        let c = self.counts();
        c.noop + c.hinge
    }

    /// Smallest and largest voxel coordinate on each axis.
    pub fn bounding_box(&self) -> (Voxel, Voxel) {
        let first = self.blocks.first().map_or(Voxel::zeros(), |b| b.pos);
        self.blocks
            .iter()
            .fold((first, first), |(lo, hi), b| (lo.inf(&b.pos), hi.sup(&b.pos)))
    }

    /// Size in blocks along x, y, z.
    pub fn extent(&self) -> Voxel {
        let (lo, hi) = self.bounding_box();
        hi - lo + Voxel::repeat(1)
    }

    /// Block index by voxel.
    pub fn index(&self) -> HashMap<Voxel, usize> {
        self.blocks.iter().enumerate().map(|(i, b)| (b.pos, i)).collect()
    }

    /// Hinge block indices in birth order: position k in this list is hinge number k.
    pub fn hinges(&self) -> Vec<usize> {
        (0..self.blocks.len())
            .filter(|&i| self.blocks[i].kind == BlockKind::Hinge)
            .collect()
    }

    /// Hinge number of each hinge block, by block index.
    pub fn hinge_numbers(&self) -> HashMap<usize, usize> {
        self.hinges()
            .into_iter()
            .enumerate()
            .map(|(k, i)| (i, k))
            .collect()
    }

    /// For each hinge (in [`BodyPlan::hinges`] order), how many motor blocks touch its faces.
    pub fn motors_per_hinge(&self) -> Vec<usize> {
        let index = self.index();
        self.hinges()
            .into_iter()
            .map(|h| {
                face_neighbours(&index, self.blocks[h].pos)
                    .filter(|&(n, _)| self.blocks[n].kind == BlockKind::Motor)
                    .count()
            })
            .collect()
    }

    /// Hinges with at least one motor touching them (SPEC 5).
    pub fn actuated_hinges(&self) -> usize {
        self.motors_per_hinge().into_iter().filter(|&m| m > 0).count()
    }

    /// True when every block can be reached from block 0 through shared faces.
    pub fn is_face_connected(&self) -> bool {
        if self.blocks.is_empty() {
            return true;
        }
        let index = self.index();
        let mut seen = vec![false; self.blocks.len()];
        let mut queue = VecDeque::from([0]);
        seen[0] = true;
        while let Some(i) = queue.pop_front() {
            for (n, _) in face_neighbours(&index, self.blocks[i].pos) {
                if !seen[n] {
                    seen[n] = true;
                    queue.push_back(n);
                }
            }
        }
        seen.into_iter().all(|s| s)
    }
}
