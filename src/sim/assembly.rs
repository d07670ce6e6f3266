//! From a body plan to rigid segments and hinges (SPEC 5), as plain data: which blocks and
//! half-blocks move together, where each revolute joint sits and what torque it may apply.
//! The Bevy spawning in `arena.rs` and the bare-Rapier benchmark both build from this.

use crate::model::{
    BLOCK_EDGE_M, BlockKind, BodyPlan, HINGE_MASS_KG, Segmentation, Voxel, spanning_tree, to_f32,
};
use bevy::math::Vec3;
use std::collections::BTreeSet;

/// Torque one motor block adds to a hinge it touches.
pub const MOTOR_TORQUE_NM: f32 = 0.4;

/// One collider: a whole block, or one half of a hinge block.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Part {
    pub block: usize,
    pub kind: BlockKind,
    /// Centre in the robot's frame, metres (block 0's centre is the origin).
    pub centre: Vec3,
    /// Cuboid half-extents, metres.
    pub half_extents: Vec3,
    pub mass_kg: f32,
    /// For a hinge block's part: its hinge, in the robot's frame.
    pub hinge: Option<HingeAt>,
}

/// Where a hinge block's hinge is: its axis, and its block's centre (the joint's anchor).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HingeAt {
    pub axis: Vec3,
    pub block_centre: Vec3,
}

/// Blocks joined rigidly: one dynamic rigid body.
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentPlan {
    pub parts: Vec<Part>,
}

/// One collider of a segment: a cuboid covering whole blocks (or one hinge half), in the
/// robot's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollisionBox {
    pub centre: Vec3,
    pub half_extents: Vec3,
}

impl SegmentPlan {
    /// The body's origin: its first part's centre, so segment 0's origin is the core block.
    pub fn origin(&self) -> Vec3 {
        self.parts[0].centre
    }

    /// Cuboids that together cover exactly the segment's parts, merged: a greedy box cover
    /// on a grid of half-block cells (a block is 2 x 2 x 2 cells, a hinge half 2 x 2 x 1),
    /// from the lowest uncovered cell, growing along x, then y, then z while every cell is
    /// there and uncovered. So a hinge half merges with the blocks beside it, and fewer boxes
    /// touching the ground mean fewer contact manifolds to solve.
    pub fn collision_boxes(&self) -> Vec<CollisionBox> {
        let cell = BLOCK_EDGE_M as f32 / 2.0;
        let origin = self.origin();
        let index = |v: Vec3| {
            let v = ((v - origin) / cell).round();
            Voxel::new(v.x as i32, v.y as i32, v.z as i32)
        };
        let mut free: BTreeSet<(i32, i32, i32)> = BTreeSet::new();
        for p in &self.parts {
            let (lo, hi) = (index(p.centre - p.half_extents), index(p.centre + p.half_extents));
            for z in lo.z..hi.z {
                for y in lo.y..hi.y {
                    for x in lo.x..hi.x {
                        free.insert((z, y, x));
                    }
                }
            }
        }
        let mut boxes = Vec::new();
        while let Some(&(z, y, x)) = free.iter().next() {
            let (lo, hi) = grow_box(&free, Voxel::new(x, y, z));
            for bz in lo.z..=hi.z {
                for by in lo.y..=hi.y {
                    for bx in lo.x..=hi.x {
                        free.remove(&(bz, by, bx));
                    }
                }
            }
            let (lo, hi) = (to_vec3(lo) * cell, (to_vec3(hi) + Vec3::ONE) * cell);
            boxes.push(CollisionBox {
                centre: origin + (lo + hi) / 2.0,
                half_extents: (hi - lo) / 2.0,
            });
        }
        boxes
    }
}

/// The largest box from `start` growing along x, then y, then z, with every cell in `free`.
fn grow_box(free: &BTreeSet<(i32, i32, i32)>, start: Voxel) -> (Voxel, Voxel) {
    let has = |x: i32, y: i32, z: i32| free.contains(&(z, y, x));
    let mut x1 = start.x;
    while has(x1 + 1, start.y, start.z) {
        x1 += 1;
    }
    let row = |y: i32, z: i32| (start.x..=x1).all(|x| has(x, y, z));
    let mut y1 = start.y;
    while row(y1 + 1, start.z) {
        y1 += 1;
    }
    let mut z1 = start.z;
    while (start.y..=y1).all(|y| row(y, z1 + 1)) {
        z1 += 1;
    }
    (start, Voxel::new(x1, y1, z1))
}

/// A hinge whose halves fell into different segments: a revolute joint between them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint {
    /// Hinge number in birth order (SPEC 6), counted over all hinges, locked ones included.
    pub hinge: usize,
    /// Segment of the base half (the joint's first body) and of the moving half.
    pub base: usize,
    pub moving: usize,
    /// Joint anchor, the hinge block's centre, in the robot's frame.
    pub anchor: Vec3,
    /// Unit hinge axis in the robot's frame.
    pub axis: Vec3,
    /// Motor blocks touching the hinge; 0 means it swings freely.
    pub motors: usize,
}

impl Joint {
    pub fn actuated(&self) -> bool {
        self.motors > 0
    }

    /// The most torque its motors may apply together (SPEC 5).
    pub fn max_torque_nm(&self) -> f32 {
        self.motors as f32 * MOTOR_TORQUE_NM
    }

    /// The segments the joint is built from and to: base to moving, or the other way round
    /// when `reversed` (a multibody link whose child is the base).
    pub fn ends(&self, reversed: bool) -> (usize, usize) {
        if reversed {
            (self.moving, self.base)
        } else {
            (self.base, self.moving)
        }
    }
}

/// A joint's place in the robot's multibody tree.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Linkage {
    /// A tree link; its child is the base segment when `child_is_base`, so the joint is
    /// built the other way round and its angle is the negative of the hinge's.
    Link { child_is_base: bool },
    /// Closes a loop: a joint between two segments already in the tree.
    ClosesLoop,
}

/// A body plan cut into rigid segments and the joints between them.
#[derive(Clone, Debug, PartialEq)]
pub struct Assembly {
    /// Segment 0 holds block 0, the core.
    pub segments: Vec<SegmentPlan>,
    pub joints: Vec<Joint>,
    /// Hinge numbers whose two halves ended up in one segment (a closed loop).
    pub locked_hinges: Vec<usize>,
}

impl Assembly {
    /// The segments, joints and locked hinges of `model/body/segments.rs`, with the parts' sizes,
    /// masses and places in metres.
    pub fn of(plan: &BodyPlan) -> Assembly {
        let cut = Segmentation::of(plan);
        let mut segments = vec![SegmentPlan { parts: Vec::new() }; cut.segments];
        for (id, part) in block_parts(plan) {
            if let Some(s) = cut.segment_of_part[id] {
                segments[s].parts.push(part);
            }
        }
        let motors = plan.motors_per_hinge();
        let joints = cut
            .joints
            .iter()
            .map(|j| Joint {
                hinge: j.hinge,
                base: j.base,
                moving: j.moving,
                anchor: centre_of(plan, j.block),
                axis: to_vec3(plan.blocks[j.block].axis.unwrap_or_default()),
                motors: motors[j.hinge],
            })
            .collect();
        Assembly {
            segments,
            joints,
            locked_hinges: cut.locked_hinges,
        }
    }

    /// How each joint joins its segments into a multibody: the joints of a breadth-first
    /// spanning tree from the core are its links, each with the segment farther from the
    /// core as its child; the rest close loops.
    pub fn linkages(&self) -> Vec<Linkage> {
        let ends: Vec<(usize, usize)> = self.joints.iter().map(|j| (j.base, j.moving)).collect();
        spanning_tree(&ends, self.segments.len())
            .into_iter()
            .zip(&self.joints)
            .map(|(child, j)| match child {
                Some(child) => Linkage::Link {
                    child_is_base: child == j.base,
                },
                None => Linkage::ClosesLoop,
            })
            .collect()
    }

    /// All parts, whatever segment they are in.
    pub fn parts(&self) -> impl Iterator<Item = &Part> {
        self.segments.iter().flat_map(|s| s.parts.iter())
    }

    pub fn mass_kg(&self) -> f32 {
        self.parts().map(|p| p.mass_kg).sum()
    }

    /// The lowest point of any part, relative to the robot's origin (metres).
    pub fn lowest_point(&self) -> f32 {
        self.bounds().0.y
    }

    /// The highest point of any part, relative to the robot's origin (metres).
    pub fn highest_point(&self) -> f32 {
        self.bounds().1.y
    }

    /// Horizontal centre of the parts' bounding box, relative to the robot's origin.
    pub fn footprint_centre(&self) -> Vec3 {
        let (lo, hi) = self.bounds();
        Vec3::new((lo.x + hi.x) / 2.0, 0.0, (lo.z + hi.z) / 2.0)
    }

    /// The radius of a sphere about the bounding box's centre that holds the robot in any
    /// pose it can take by rotating rigidly: half the box's diagonal.
    pub fn reach(&self) -> f32 {
        let (lo, hi) = self.bounds();
        (hi - lo).length() / 2.0
    }

    /// The parts' bounding box; a point at the origin for an empty body plan.
    fn bounds(&self) -> (Vec3, Vec3) {
        let mut parts = self.parts();
        let Some(first) = parts.next() else {
            return (Vec3::ZERO, Vec3::ZERO);
        };
        let start = (
            first.centre - first.half_extents,
            first.centre + first.half_extents,
        );
        parts.fold(start, |(lo, hi), p| {
            (
                lo.min(p.centre - p.half_extents),
                hi.max(p.centre + p.half_extents),
            )
        })
    }
}

impl Part {
    fn new(block: usize, kind: BlockKind, centre: Vec3, half_extents: Vec3, mass_kg: f32) -> Self {
        Part {
            block,
            kind,
            centre,
            half_extents,
            mass_kg,
            hinge: None,
        }
    }
}

/// Block `i`'s centre in the robot's frame (block 0's centre is the origin).
fn centre_of(plan: &BodyPlan, i: usize) -> Vec3 {
    grid_offset_m(plan.blocks[i].pos - plan.blocks[0].pos)
}

/// Every collider with its part number, in block order.
fn block_parts(plan: &BodyPlan) -> Vec<(usize, Part)> {
    let edge = BLOCK_EDGE_M as f32;
    let mut parts = Vec::new();
    for (i, b) in plan.blocks.iter().enumerate() {
        let centre = centre_of(plan, i);
        let hinge = b.axis.filter(|_| b.kind == BlockKind::Hinge).map(|a| HingeAt {
            axis: to_vec3(a),
            block_centre: centre,
        });
        match (b.kind, b.forward) {
            (BlockKind::Hinge, Some(forward)) => {
                // Split across the forward axis: two slabs half a block thick.
                let f = to_vec3(forward);
                let half = (Vec3::splat(edge) - f.abs() * edge / 2.0) / 2.0;
                for (part, side) in [(2 * i, -1.0), (2 * i + 1, 1.0)] {
                    let part_centre = centre + f * side * edge / 4.0;
                    let half_block = Part::new(i, BlockKind::Hinge, part_centre, half, HINGE_MASS_KG / 2.0);
                    parts.push((part, Part { hinge, ..half_block }));
                }
            }
            (kind, _) => {
                // A hinge without a forward axis cannot be split; it stays whole (and locked).
                let part = Part::new(i, kind, centre, Vec3::splat(edge / 2.0), kind.mass_kg());
                parts.push((2 * i, Part { hinge, ..part }));
            }
        }
    }
    parts
}

/// A grid vector as a Bevy vector (the same axes, y up).
pub fn to_vec3(v: Voxel) -> Vec3 {
    Vec3::from_array(to_f32(v))
}

/// How far apart, in metres, the centres of two blocks `v` voxels apart are.
pub fn grid_offset_m(v: Voxel) -> Vec3 {
    to_vec3(v) * BLOCK_EDGE_M as f32
}
