//! Which blocks move together (SPEC 5, and the loops of `mobility`), on the grid alone: the
//! one place the rigid segments, the joints between them and the locked hinges of a body
//! plan are worked out, for the simulation and for the morphology measures alike.
//!
//! A block is one part; a hinge with a forward axis is two, its base half (part `2i`) and its
//! moving half (part `2i + 1`, the `+forward` side). Parts touching across a face are rigidly
//! joined; a hinge whose halves end in different segments is a joint, the others are locked.

use super::grid::{Voxel, face_neighbours};
use super::mobility::{self, HingeLink};
use super::plan::{BlockKind, BodyPlan};
use super::union_find::UnionFind;
use std::collections::HashMap;

/// A hinge whose halves are in different segments.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HingeJoint {
    /// Hinge number in birth order (SPEC 6), counted over all hinges.
    pub hinge: usize,
    /// Block index of the hinge.
    pub block: usize,
    /// Segment of the base half and of the moving half.
    pub base: usize,
    pub moving: usize,
}

/// The body plan cut into rigid segments.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Segmentation {
    /// Segment of each part (`None` for the moving half of a block that is not split), in
    /// order of first part, so block 0's segment is 0.
    pub segment_of_part: Vec<Option<usize>>,
    pub segments: usize,
    pub joints: Vec<HingeJoint>,
    /// Hinge numbers whose halves are rigidly joined, directly or by a loop of hinges that
    /// holds them still.
    pub locked_hinges: Vec<usize>,
}

impl Segmentation {
    pub fn of(plan: &BodyPlan) -> Segmentation {
        let mut sets = face_contacts(plan);
        let first = Segmentation::grouped(plan, &mut sets);
        let held = first.held_by_loops(plan);
        if held.is_empty() {
            return first;
        }
        for i in held {
            sets.union(2 * i, 2 * i + 1);
        }
        Segmentation::grouped(plan, &mut sets)
    }

    /// Whether block `i` is split into two halves (a hinge with a forward axis).
    pub fn is_split(plan: &BodyPlan, i: usize) -> bool {
        let b = &plan.blocks[i];
        b.kind == BlockKind::Hinge && b.forward.is_some()
    }

    fn grouped(plan: &BodyPlan, sets: &mut UnionFind) -> Segmentation {
        let mut segment_of_root: HashMap<usize, usize> = HashMap::new();
        let mut segment_of_part = vec![None; 2 * plan.blocks.len()];
        for (part, slot) in segment_of_part.iter_mut().enumerate() {
            let i = part / 2;
            if part % 2 == 1 && !Segmentation::is_split(plan, i) {
                continue;
            }
            let next = segment_of_root.len();
            *slot = Some(*segment_of_root.entry(sets.find(part)).or_insert(next));
        }
        let segments = segment_of_root.len();
        let (joints, locked_hinges) = joints_between(plan, &segment_of_part);
        Segmentation {
            segment_of_part,
            segments,
            joints,
            locked_hinges,
        }
    }

    /// Block numbers of the hinges that the loops through the joints hold still.
    fn held_by_loops(&self, plan: &BodyPlan) -> Vec<usize> {
        let links: Vec<HingeLink> = self
            .joints
            .iter()
            .map(|j| {
                let block = &plan.blocks[j.block];
                HingeLink {
                    base: j.base,
                    moving: j.moving,
                    anchor: block.pos - plan.blocks[0].pos,
                    // A joint's hinge has an axis (`joints_between`).
                    axis: block.axis.unwrap_or_default(),
                }
            })
            .collect();
        mobility::held_by_loops(&links, self.segments)
            .into_iter()
            .zip(&self.joints)
            .filter(|(held, _)| *held)
            .map(|(_, j)| j.block)
            .collect()
    }
}

/// Parts touching across a face are one set.
fn face_contacts(plan: &BodyPlan) -> UnionFind {
    let blocks = &plan.blocks;
    let index = plan.index();
    let mut sets = UnionFind::new(2 * blocks.len());
    let face_part = |i: usize, dir: Voxel| -> usize {
        if Segmentation::is_split(plan, i) && blocks[i].forward == Some(dir) {
            2 * i + 1
        } else {
            2 * i
        }
    };
    for (i, b) in blocks.iter().enumerate() {
        for (j, dir) in face_neighbours(&index, b.pos).filter(|&(j, _)| i < j) {
            sets.union(face_part(i, dir), face_part(j, -dir));
        }
    }
    sets
}

/// A joint for every hinge with an axis whose halves are in different segments; the other
/// hinges' numbers.
fn joints_between(plan: &BodyPlan, segment_of_part: &[Option<usize>]) -> (Vec<HingeJoint>, Vec<usize>) {
    let mut joints = Vec::new();
    let mut locked_hinges = Vec::new();
    for (hinge, &i) in plan.hinges().iter().enumerate() {
        match (segment_of_part[2 * i], segment_of_part[2 * i + 1]) {
            (Some(base), Some(moving)) if base != moving && plan.blocks[i].axis.is_some() => {
                joints.push(HingeJoint {
                    hinge,
                    block: i,
                    base,
                    moving,
                })
            }
            _ => locked_hinges.push(hinge),
        }
    }
    (joints, locked_hinges)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::body::Block;

    fn hinge(x: i32, axis: Option<Voxel>) -> Block {
        Block {
            axis,
            forward: Some(Voxel::new(1, 0, 0)),
            ..Block::new(Voxel::new(x, 0, 0), BlockKind::Hinge)
        }
    }

    #[test]
    fn a_hinge_splits_a_line_into_two_segments_and_one_without_an_axis_is_locked() {
        let noop = |x| Block::new(Voxel::new(x, 0, 0), BlockKind::Noop);
        let line = BodyPlan {
            blocks: vec![noop(0), hinge(1, Some(Voxel::new(0, 0, 1))), noop(2)],
        };
        let cut = Segmentation::of(&line);
        assert_eq!((cut.segments, cut.locked_hinges.len()), (2, 0));
        let joint = HingeJoint {
            hinge: 0,
            block: 1,
            base: 0,
            moving: 1,
        };
        assert_eq!(cut.joints, vec![joint]);
        // The base half joins block 0, the moving half (+forward) block 2.
        assert_eq!(
            &cut.segment_of_part[..],
            &[Some(0), None, Some(0), Some(1), Some(1), None]
        );
        let stiff = BodyPlan {
            blocks: vec![noop(0), hinge(1, None), noop(2)],
        };
        let cut = Segmentation::of(&stiff);
        assert_eq!((cut.joints.len(), cut.locked_hinges.clone()), (0, vec![0]));
    }
}
