//! Which hinges a loop of hinges holds still. SPEC 5 locks a hinge whose two halves are
//! rigidly joined; the same holds for a hinge that closes a loop through other hinges whose
//! axes do not let the loop turn (two hinges on crossed axes between the same two segments,
//! say). Left as joints, such a loop can only move by tearing them apart, which is how a
//! constraint solver "moves" it; a built robot would simply not move there.
//!
//! The test is first-order kinematics on the grid's integer coordinates: going round a loop,
//! the hinges' twists `θ̇ (ω, p × ω)` (axis `ω`, anchor `p`) must sum to zero. A hinge is held
//! when every joint velocity that closes every loop gives it none.

use super::forest::Forest;
use super::grid::Voxel;

/// A hinge between two rigid segments, in grid units of the robot's frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HingeLink {
    pub base: usize,
    pub moving: usize,
    pub anchor: Voxel,
    pub axis: Voxel,
}

const EPS: f64 = 1e-9;

/// For each link, whether the loops it lies on hold it still. Links on no loop are free.
pub fn held_by_loops(links: &[HingeLink], segments: usize) -> Vec<bool> {
    let rows = loop_equations(links, segments);
    let (pivots, reduced) = row_reduce(rows, links.len());
    let free: Vec<usize> = (0..links.len())
        .filter(|c| !pivots.iter().any(|&(_, pc)| pc == *c))
        .collect();
    let mut held = vec![false; links.len()];
    for &(row, col) in &pivots {
        held[col] = free.iter().all(|&f| reduced[row][f].abs() < EPS);
    }
    held
}

/// Six equations per independent loop: the loop's links are the one not in a spanning
/// forest and the forest's path back between its ends.
fn loop_equations(links: &[HingeLink], segments: usize) -> Vec<Vec<f64>> {
    let ends: Vec<(usize, usize)> = links.iter().map(|l| (l.base, l.moving)).collect();
    let forest = Forest::spanning(&ends, segments);
    let twists: Vec<[f64; 6]> = links.iter().map(twist).collect();
    let mut rows = Vec::new();
    for (l, link) in links.iter().enumerate() {
        if forest.child[l].is_some() {
            continue;
        }
        let mut coefficients = vec![0.0; links.len()];
        coefficients[l] += 1.0;
        for (t, sign) in forest.path(link.moving, link.base, &ends) {
            coefficients[t] += sign;
        }
        for axis in 0..6 {
            rows.push(
                coefficients
                    .iter()
                    .zip(&twists)
                    .map(|(c, twist)| c * twist[axis])
                    .collect(),
            );
        }
    }
    rows
}

/// The unit twist of a hinge: its axis and the moment of the axis about the origin.
fn twist(link: &HingeLink) -> [f64; 6] {
    let (w, p) = (link.axis, link.anchor);
    let m = p.cross(&w);
    [w.x, w.y, w.z, m.x, m.y, m.z].map(f64::from)
}

/// Gauss-Jordan elimination with partial pivoting: the (row, column) of each pivot and the
/// reduced rows. The entries are small integers, so `EPS` separates zero from not.
fn row_reduce(mut rows: Vec<Vec<f64>>, columns: usize) -> (Vec<(usize, usize)>, Vec<Vec<f64>>) {
    let mut pivots = Vec::new();
    let mut next = 0;
    for col in 0..columns {
        let Some(best) = (next..rows.len())
            .max_by(|&a, &b| rows[a][col].abs().total_cmp(&rows[b][col].abs()))
            .filter(|&r| rows[r][col].abs() > EPS)
        else {
            continue;
        };
        rows.swap(next, best);
        let lead = rows[next][col];
        rows[next].iter_mut().for_each(|v| *v /= lead);
        let pivot_row = rows[next].clone();
        for (r, row) in rows.iter_mut().enumerate() {
            let factor = row[col];
            if r != next && factor.abs() > EPS {
                row.iter_mut().zip(&pivot_row).for_each(|(v, p)| *v -= factor * p);
            }
        }
        pivots.push((next, col));
        next += 1;
    }
    (pivots, rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn link(base: usize, moving: usize, anchor: [i32; 3], axis: [i32; 3]) -> HingeLink {
        HingeLink {
            base,
            moving,
            anchor: Voxel::from(anchor),
            axis: Voxel::from(axis),
        }
    }

    #[test]
    fn a_chain_has_no_loop_and_turns() {
        let links = [link(0, 1, [1, 0, 0], [0, 0, 1]), link(1, 2, [3, 0, 0], [0, 1, 0])];
        assert_eq!(held_by_loops(&links, 3), vec![false, false]);
    }

    #[test]
    fn two_hinges_on_one_line_turn_together() {
        let links = [
            link(0, 1, [0, 0, 0], [0, 0, 1]),
            link(0, 1, [0, 0, 2], [0, 0, -1]),
        ];
        assert_eq!(held_by_loops(&links, 2), vec![false, false]);
    }

    #[test]
    fn two_hinges_on_crossed_or_parallel_lines_hold_each_other() {
        let crossed = [link(0, 1, [0, 0, 0], [0, 0, 1]), link(0, 1, [2, 0, 0], [1, 0, 0])];
        assert_eq!(held_by_loops(&crossed, 2), vec![true, true]);
        let parallel = [link(0, 1, [0, 0, 0], [0, 0, 1]), link(1, 0, [2, 0, 0], [0, 0, 1])];
        assert_eq!(held_by_loops(&parallel, 2), vec![true, true]);
    }

    #[test]
    fn a_planar_four_bar_moves_and_a_triangle_does_not() {
        let z = [0, 0, 1];
        let four_bar = [
            link(0, 1, [0, 0, 0], z),
            link(1, 2, [4, 0, 0], z),
            link(2, 3, [4, 4, 0], z),
            link(3, 0, [0, 4, 0], z),
        ];
        assert_eq!(held_by_loops(&four_bar, 4), vec![false; 4]);
        let triangle = [
            link(0, 1, [0, 0, 0], z),
            link(1, 2, [4, 0, 0], z),
            link(2, 0, [0, 4, 0], z),
        ];
        assert_eq!(held_by_loops(&triangle, 3), vec![true; 3]);
    }

    #[test]
    fn a_held_loop_leaves_the_chain_beyond_it_free() {
        let links = [
            link(0, 1, [0, 0, 0], [0, 0, 1]),
            link(1, 0, [2, 0, 0], [1, 0, 0]),
            link(1, 2, [4, 0, 0], [0, 1, 0]),
        ];
        assert_eq!(held_by_loops(&links, 3), vec![true, true, false]);
    }
}
