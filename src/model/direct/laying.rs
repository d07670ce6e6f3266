//! How a direct genome lays its body (SPEC 11): nodes in order, each against the block its
//! parent laid, a node whose voxels are taken not expressed and neither its children.

use super::tree::{DirectGenome, DirectNode, Module};
use crate::model::body::{Block, BlockKind, BodyPlan, FACES, Voxel};
use std::collections::HashSet;

/// What a laid node became: its blocks' indices in the body plan.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Laid {
    /// By node; empty for a node not expressed.
    pub blocks: Vec<Vec<usize>>,
}

impl DirectGenome {
    /// The body plan: nodes laid in order, a node whose blocks would land on a taken voxel
    /// not expressed and neither its children, at most `max_modules` nodes expressed.
    pub fn develop(&self, max_modules: usize) -> (BodyPlan, Laid) {
        let mut plan = BodyPlan {
            blocks: vec![Block::new(Voxel::zeros(), BlockKind::Noop)],
        };
        let mut laid = Laid {
            blocks: vec![vec![0]],
        };
        let mut taken: HashSet<Voxel> = HashSet::from([Voxel::zeros()]);
        for n in &self.nodes {
            let at = laid.blocks.get(n.parent).and_then(|b| b.get(n.block)).copied();
            let room = laid.blocks.iter().filter(|b| !b.is_empty()).count() < max_modules;
            let placed = at
                .filter(|_| room)
                .and_then(|i| place(plan.blocks[i].pos, n, &taken));
            let Some(blocks) = placed else {
                laid.blocks.push(Vec::new());
                continue;
            };
            let first = plan.blocks.len();
            for b in &blocks {
                taken.insert(b.pos);
            }
            plan.blocks.extend(blocks.iter().copied());
            laid.blocks.push((first..plan.blocks.len()).collect());
        }
        (plan, laid)
    }

    /// The expressed servos' (amplitude, phase), in node order, of the body `laid` records
    /// (from [`DirectGenome::develop`]): hinge k's sinusoid.
    pub fn sinusoids(&self, laid: &Laid) -> Vec<(f64, f64)> {
        self.nodes
            .iter()
            .zip(&laid.blocks[1..])
            .filter(|(_, b)| !b.is_empty())
            .filter_map(|(n, _)| match n.module {
                Module::Servo { amplitude, phase, .. } => Some((amplitude, phase)),
                Module::Cube => None,
            })
            .collect()
    }
}

/// The blocks node `n` lays against the block at `from`, if their voxels are free.
fn place(from: Voxel, n: &DirectNode, taken: &HashSet<Voxel>) -> Option<Vec<Block>> {
    let d = Voxel::from(FACES[n.face]);
    let blocks = match n.module {
        Module::Cube => vec![Block::new(from + d, BlockKind::Noop)],
        Module::Servo { axis, .. } => vec![
            Block {
                pos: from + d,
                kind: BlockKind::Hinge,
                axis: Some(Voxel::from(axis)),
                forward: Some(d),
            },
            Block::new(from + d * 2, BlockKind::Motor),
        ],
    };
    blocks.iter().all(|b| !taken.contains(&b.pos)).then_some(blocks)
}
