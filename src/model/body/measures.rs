//! Numbers for what the paper judged by eye ("regularity and symmetry"), and the
//! modular-robot measures of Miras et al. 2018 (Revolve2's `MorphologicalMeasures`) adapted
//! to this 3-D grid of cubes, all from the body plan alone. Each is defined in its doc
//! comment; docs/measures.md gives the worked examples.

use super::grid::{Voxel, face_neighbours};
use super::plan::{BlockCounts, BlockKind, BodyPlan};
use super::segments::Segmentation;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// The body's shape by its bounding box: how many grid axes it is more than one block wide.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    /// At most one axis (a single block is a line).
    Line,
    /// Exactly two.
    Flat,
    /// All three.
    ThreeD,
}

/// Every measure of one body plan.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Morphology {
    /// Blocks in all.
    pub size: usize,
    pub counts: BlockCounts,
    /// Size of the bounding box in blocks along x, y, z.
    pub extent: [i32; 3],
    pub shape: Shape,
    /// Rigid bodies, joints and locked hinges, as the simulation builds them
    /// (`body/segments.rs`).
    pub segments: usize,
    pub joints: usize,
    pub locked_hinges: usize,
    /// Hinges a motor block touches, locked ones included (SPEC 5).
    pub actuated_hinges: usize,
    pub symmetry: f64,
    pub regularity: f64,
    /// Blocks with exactly one face neighbour: the ends of limbs (Miras' limbs).
    pub limbs: usize,
    /// Fraction of blocks with exactly two face neighbours: how much of the body is limb
    /// length (Miras' length of limbs, "extensiveness").
    pub limb_length: f64,
    /// Fraction of blocks with three or more face neighbours (Miras' branching).
    pub branching: f64,
    /// Blocks over the bounding box's volume in blocks: how much of its box the body fills
    /// (Miras' coverage, in 3-D).
    pub coverage: f64,
    /// Shortest over longest side of the bounding box (Miras' proportion, in 3-D).
    pub proportion: f64,
}

impl Shape {
    /// The shape of `plan`'s bounding box alone (what [`Morphology::of`] says, for less).
    pub fn of(plan: &BodyPlan) -> Shape {
        let e = plan.extent();
        shape([e.x, e.y, e.z])
    }
}

impl Morphology {
    pub fn of(plan: &BodyPlan) -> Morphology {
        let cut = Segmentation::of(plan);
        let extent = plan.extent();
        let extent = [extent.x, extent.y, extent.z];
        let size = plan.blocks.len();
        let degrees = face_degrees(plan);
        let fraction = |n: usize| if size == 0 { 0.0 } else { n as f64 / size as f64 };
        let volume: i64 = extent.iter().map(|&e| i64::from(e)).product();
        let (shortest, longest) = (extent.iter().min(), extent.iter().max());
        Morphology {
            size,
            counts: plan.counts(),
            extent,
            shape: shape(extent),
            segments: cut.segments,
            joints: cut.joints.len(),
            locked_hinges: cut.locked_hinges.len(),
            actuated_hinges: plan.actuated_hinges(),
            symmetry: symmetry(plan),
            regularity: regularity(plan),
            limbs: degrees.iter().filter(|&&d| d == 1).count(),
            limb_length: fraction(degrees.iter().filter(|&&d| d == 2).count()),
            branching: fraction(degrees.iter().filter(|&&d| d >= 3).count()),
            coverage: if size == 0 {
                0.0
            } else {
                size as f64 / volume as f64
            },
            proportion: match (shortest, longest) {
                (Some(&s), Some(&l)) if size > 0 => f64::from(s) / f64::from(l),
                _ => 0.0,
            },
        }
    }
}

fn shape(extent: [i32; 3]) -> Shape {
    match extent.iter().filter(|&&e| e > 1).count() {
        0 | 1 => Shape::Line,
        2 => Shape::Flat,
        _ => Shape::ThreeD,
    }
}

/// Face neighbours of each block.
fn face_degrees(plan: &BodyPlan) -> Vec<usize> {
    let index = plan.index();
    plan.blocks
        .iter()
        .map(|b| face_neighbours(&index, b.pos).count())
        .collect()
}

/// The largest, over the grid axes `a` along which the body is more than one block wide and
/// every mirror plane `x_a = c` with `2c` an integer, of the fraction of blocks whose mirror
/// image (`p_a -> 2c - p_a`, the other coordinates unchanged) is a block of the same kind
/// (hinge axes ignored). 1 for a single block, 0 for none. Axes along which the body is one
/// block thick are left out: mirroring a flat body through its own plane is trivially
/// perfect.
pub fn symmetry(plan: &BodyPlan) -> f64 {
    match plan.blocks.len() {
        0 => return 0.0,
        1 => return 1.0,
        _ => {}
    }
    let kinds = kinds(plan);
    let (lo, hi) = plan.bounding_box();
    let mut best = 0;
    for a in (0..3).filter(|&a| hi[a] > lo[a]) {
        // A plane outside [lo, hi] mirrors every block out of the box.
        for twice_c in 2 * lo[a]..=2 * hi[a] {
            let matched = plan
                .blocks
                .iter()
                .filter(|b| {
                    let mut m = b.pos;
                    m[a] = twice_c - m[a];
                    kinds.get(&m) == Some(&b.kind)
                })
                .count();
            best = best.max(matched);
        }
    }
    best as f64 / plan.blocks.len() as f64
}

/// The fraction of blocks whose 3 x 3 x 3 neighbourhood (the kind, or empty, at each of the
/// 27 offsets in {-1, 0, 1}^3 around the block, itself included) equals, up to one of the 24
/// rotations of the cube, the neighbourhood of at least one other block. 0 for a single
/// block or none.
pub fn regularity(plan: &BodyPlan) -> f64 {
    if plan.blocks.len() < 2 {
        return 0.0;
    }
    let kinds = kinds(plan);
    let rotations = cube_rotations();
    let mut seen: HashMap<[u8; 27], usize> = HashMap::new();
    let forms: Vec<[u8; 27]> = plan
        .blocks
        .iter()
        .map(|b| {
            let form = rotations
                .iter()
                .map(|r| neighbourhood(&kinds, b.pos, r))
                .min()
                .unwrap_or([0; 27]);
            *seen.entry(form).or_default() += 1;
            form
        })
        .collect();
    let alike = forms.iter().filter(|f| seen[*f] > 1).count();
    alike as f64 / plan.blocks.len() as f64
}

/// The kind of block at each occupied place.
fn kinds(plan: &BodyPlan) -> HashMap<Voxel, BlockKind> {
    plan.blocks.iter().map(|b| (b.pos, b.kind)).collect()
}

/// The kinds around `centre` (0 empty, 1 noop, 2 hinge, 3 motor), read at offsets rotated
/// by `r`, in a fixed order of the offsets.
fn neighbourhood(kinds: &HashMap<Voxel, BlockKind>, centre: Voxel, r: &Rotation) -> [u8; 27] {
    let mut out = [0; 27];
    let mut k = 0;
    for x in -1..=1 {
        for y in -1..=1 {
            for z in -1..=1 {
                let o = [x, y, z];
                let turned = Voxel::from(std::array::from_fn(|i| {
                    (0..3).map(|j| r[i][j] * o[j]).sum::<i32>()
                }));
                out[k] = match kinds.get(&(centre + turned)) {
                    None => 0,
                    Some(BlockKind::Noop) => 1,
                    Some(BlockKind::Hinge) => 2,
                    Some(BlockKind::Motor) => 3,
                };
                k += 1;
            }
        }
    }
    out
}

type Rotation = [[i32; 3]; 3];

/// The 24 rotations of the cube: the signed permutation matrices of determinant +1.
fn cube_rotations() -> Vec<Rotation> {
    const PERMUTATIONS: [[usize; 3]; 6] = [[0, 1, 2], [0, 2, 1], [1, 0, 2], [1, 2, 0], [2, 0, 1], [2, 1, 0]];
    let mut out = Vec::new();
    for p in PERMUTATIONS {
        for signs in 0..8 {
            let mut r = [[0; 3]; 3];
            for (i, &j) in p.iter().enumerate() {
                r[i][j] = if signs & (1 << i) == 0 { 1 } else { -1 };
            }
            if determinant(&r) == 1 {
                out.push(r);
            }
        }
    }
    out
}

fn determinant(r: &Rotation) -> i32 {
    r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1]) - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
        + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::body::Block;

    fn plan(blocks: &[([i32; 3], BlockKind)]) -> BodyPlan {
        BodyPlan {
            blocks: blocks
                .iter()
                .map(|&(p, k)| Block::new(Voxel::from(p), k))
                .collect(),
        }
    }

    fn noops(cells: &[[i32; 3]]) -> BodyPlan {
        plan(&cells.iter().map(|&c| (c, BlockKind::Noop)).collect::<Vec<_>>())
    }

    #[test]
    fn there_are_24_rotations() {
        let r = cube_rotations();
        assert_eq!(r.len(), 24);
        let mut distinct = r.clone();
        distinct.sort();
        distinct.dedup();
        assert_eq!(distinct.len(), 24);
    }

    #[test]
    fn a_single_block_is_symmetric_and_not_regular() {
        let m = Morphology::of(&noops(&[[0, 0, 0]]));
        assert_eq!((m.symmetry, m.regularity), (1.0, 0.0));
        assert_eq!(
            (m.shape, m.limbs, m.coverage, m.proportion),
            (Shape::Line, 0, 1.0, 1.0)
        );
    }

    #[test]
    fn an_l_scores_three_quarters() {
        // Mirrored through x = 1: (0,0,0) <-> (2,0,0) and (1,0,0) itself; (0,1,0) has no twin.
        let l = noops(&[[0, 0, 0], [1, 0, 0], [2, 0, 0], [0, 1, 0]]);
        assert_eq!(symmetry(&l), 0.75);
        let m = Morphology::of(&l);
        assert_eq!(m.shape, Shape::Flat);
        assert_eq!(m.extent, [3, 2, 1]);
        // Ends (2,0,0) and (0,1,0); (1,0,0) a link; the corner (0,0,0) has two neighbours too.
        assert_eq!((m.limbs, m.limb_length, m.branching), (2, 0.5, 0.0));
        assert_eq!((m.coverage, m.proportion), (4.0 / 6.0, 1.0 / 3.0));
    }

    #[test]
    fn a_noop_hinge_motor_line_scores_a_third() {
        let line = plan(&[
            ([0, 0, 0], BlockKind::Noop),
            ([1, 0, 0], BlockKind::Hinge),
            ([2, 0, 0], BlockKind::Motor),
        ]);
        assert!((symmetry(&line) - 1.0 / 3.0).abs() < 1e-12);
        assert_eq!(regularity(&line), 0.0, "no two blocks have the same kind");
    }

    #[test]
    fn a_line_of_five_is_regular() {
        // The three inner blocks are alike, and so are the two ends, by a half turn.
        let line = noops(&[[0, 0, 0], [1, 0, 0], [2, 0, 0], [3, 0, 0], [4, 0, 0]]);
        assert_eq!(regularity(&line), 1.0);
        assert_eq!(symmetry(&line), 1.0);
        assert_eq!(Morphology::of(&line).limbs, 2);
    }

    #[test]
    fn a_t_is_symmetric_and_two_fifths_regular() {
        let t = noops(&[[-1, 0, 0], [0, 0, 0], [1, 0, 0], [0, -1, 0], [0, -2, 0]]);
        // The two arms' ends are alike by a half turn about y; the rest differ.
        assert_eq!(regularity(&t), 0.4);
        assert_eq!(symmetry(&t), 1.0, "mirrored through x = 0");
        let m = Morphology::of(&t);
        assert_eq!((m.limbs, m.branching), (3, 0.2));
    }

    #[test]
    fn two_identical_legs_make_a_regular_symmetric_body() {
        // A bar of three with a leg of two hanging from each end.
        let legs = noops(&[
            [0, 0, 0],
            [1, 0, 0],
            [2, 0, 0],
            [0, -1, 0],
            [0, -2, 0],
            [2, -1, 0],
            [2, -2, 0],
        ]);
        assert_eq!(symmetry(&legs), 1.0);
        // The feet alike, the shins alike, the hips alike; only the middle block is alone.
        assert!((regularity(&legs) - 6.0 / 7.0).abs() < 1e-12);
        // Moving one foot breaks the mirror for it alone.
        let mut limp = legs.clone();
        limp.blocks[6].pos = Voxel::new(3, -1, 0);
        assert!((symmetry(&limp) - 5.0 / 7.0).abs() < 1e-12);
    }

    #[test]
    fn kinds_count_for_symmetry_and_regularity() {
        let mixed = plan(&[([0, 0, 0], BlockKind::Motor), ([1, 0, 0], BlockKind::Noop)]);
        // Only a plane through one block's centre keeps it (x = 0 or x = 1).
        assert_eq!(symmetry(&mixed), 0.5);
        assert_eq!(regularity(&mixed), 0.0);
        let same = noops(&[[0, 0, 0], [1, 0, 0]]);
        assert_eq!((symmetry(&same), regularity(&same)), (1.0, 1.0));
    }
}
