//! The direct encoding's genome (SPEC 11): a tree of modules (cubes, and servos of a hinge and
//! its motor, each with its own sinusoid), its check on load and its fingerprint.

use crate::model::body::{FACES, Voxel};
use crate::model::fingerprint::fnv1a;
use crate::model::params::MAX_NODES;
use serde::{Deserialize, Serialize};
use std::f64::consts::{FRAC_PI_3, TAU};

/// What a node lays.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Module {
    /// One noop block.
    Cube,
    /// A hinge at the attachment site and its motor one further along; the hinge turns
    /// about `axis` (perpendicular to the attachment direction) to
    /// `amplitude * sin(2 pi (t - 5) / 6 + phase)`.
    Servo {
        axis: [i32; 3],
        amplitude: f64,
        phase: f64,
    },
}

/// A module attached to face `face` (an index into [`FACES`]) of block `block` (0 for a cube;
/// 0 the hinge, 1 the motor of a servo) of node `parent`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DirectNode {
    pub parent: usize,
    pub block: usize,
    pub face: usize,
    pub module: Module,
}

/// Node 0, the root cube at the origin, is implicit: `nodes[k]` is node k + 1. Deserialising
/// goes through [`DirectGenome::validate`].
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "DirectRepr")]
pub struct DirectGenome {
    pub nodes: Vec<DirectNode>,
}

/// The unchecked shape of a direct genome on disk.
#[derive(Deserialize)]
struct DirectRepr {
    nodes: Vec<DirectNode>,
}

impl TryFrom<DirectRepr> for DirectGenome {
    type Error = DirectError;
    fn try_from(r: DirectRepr) -> Result<Self, DirectError> {
        let g = DirectGenome { nodes: r.nodes };
        g.validate()?;
        Ok(g)
    }
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum DirectError {
    #[error("node {node} names parent {parent}, which does not come before it")]
    ParentAfterChild { node: usize, parent: usize },
    #[error("node {node} attaches to block {block} of node {parent}, which has only {blocks}")]
    NoSuchBlock {
        node: usize,
        parent: usize,
        block: usize,
        blocks: usize,
    },
    #[error("node {node} names face {face}; faces are 0..=5")]
    NoSuchFace { node: usize, face: usize },
    #[error("node {node}'s servo axis {axis:?} is not a unit grid axis perpendicular to its face")]
    BadAxis { node: usize, axis: [i32; 3] },
    #[error("node {node}'s amplitude {value} is outside 0..=pi/3 or its phase outside 0..2 pi")]
    BadSinusoid { node: usize, value: String },
    #[error("{0} nodes are more than a direct genome may hold ({MAX_NODES})")]
    TooManyNodes(usize),
}

impl Module {
    pub fn blocks(&self) -> usize {
        match self {
            Module::Cube => 1,
            Module::Servo { .. } => 2,
        }
    }
}

impl DirectGenome {
    /// Every node's parent comes before it and names a block, a face, an axis and a sinusoid
    /// that exist.
    pub fn validate(&self) -> Result<(), DirectError> {
        if self.nodes.len() > MAX_NODES {
            return Err(DirectError::TooManyNodes(self.nodes.len()));
        }
        for (k, n) in self.nodes.iter().enumerate() {
            let node = k + 1;
            if n.parent >= node {
                return Err(DirectError::ParentAfterChild {
                    node,
                    parent: n.parent,
                });
            }
            let blocks = self.module(n.parent).blocks();
            if n.block >= blocks {
                return Err(DirectError::NoSuchBlock {
                    node,
                    parent: n.parent,
                    block: n.block,
                    blocks,
                });
            }
            if n.face >= FACES.len() {
                return Err(DirectError::NoSuchFace { node, face: n.face });
            }
            check_servo(node, n)?;
        }
        Ok(())
    }

    /// Node `node`'s module (node 0 is the root cube).
    pub fn module(&self, node: usize) -> Module {
        match node {
            0 => Module::Cube,
            k => self.nodes[k - 1].module,
        }
    }

    /// FNV-1a over every node's fields, as [`crate::model::GrnGenome::fingerprint`] does for a GRN.
    pub fn fingerprint(&self) -> u64 {
        let words = self.nodes.iter().flat_map(|n| {
            let (kind, axis, a, p) = match n.module {
                Module::Cube => (0, [0; 3], 0.0, 0.0),
                Module::Servo {
                    axis,
                    amplitude,
                    phase,
                } => (1, axis, amplitude, phase),
            };
            let ints = [n.parent, n.block, n.face, kind].map(|x| x as u64);
            let axis = axis.map(|x| x as u64);
            ints.into_iter().chain(axis).chain([a.to_bits(), p.to_bits()])
        });
        fnv1a(words.flat_map(u64::to_le_bytes))
    }
}

fn check_servo(node: usize, n: &DirectNode) -> Result<(), DirectError> {
    let Module::Servo {
        axis,
        amplitude,
        phase,
    } = n.module
    else {
        return Ok(());
    };
    let a = Voxel::from(axis);
    let d = Voxel::from(FACES[n.face]);
    if a.abs().sum() != 1 || a.dot(&d) != 0 {
        return Err(DirectError::BadAxis { node, axis });
    }
    if !(0.0..=FRAC_PI_3).contains(&amplitude) || !(0.0..TAU).contains(&phase) {
        let value = format!("{amplitude}, {phase}");
        return Err(DirectError::BadSinusoid { node, value });
    }
    Ok(())
}
