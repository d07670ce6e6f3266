//! What changed from a parent GRN genome to a child: the proteins added, removed and changed,
//! beta and delta, the hormone checkpoints by surface (and which of those surfaces feed the
//! child's inputs, since only those can change its growth). Proteins are aligned by a longest
//! common subsequence, so an insertion or a deletion reads as one, not as every later protein
//! changed.

use super::genome::{CHECKPOINTS_PER_SURFACE, GrnGenome, Protein, ProteinKind};
use serde::Serialize;
use std::collections::HashSet;

/// One attribute of a protein that differs, old and new.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ProteinChange {
    /// Position in the child's chromosome 1.
    pub index: usize,
    pub attribute: &'static str,
    pub old: String,
    pub new: String,
}

/// A protein and its position in its chromosome 1.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Placed {
    pub index: usize,
    pub protein: Protein,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct GenomeDiff {
    /// The child's new proteins, at their positions in its chromosome 1.
    pub added: Vec<Placed>,
    /// The parent's proteins the child lost, at their positions in the parent's.
    pub removed: Vec<Placed>,
    pub changed: Vec<ProteinChange>,
    pub beta: Option<(f64, f64)>,
    pub delta: Option<(f64, f64)>,
    pub checkpoints_changed: usize,
    /// Surfaces (protein identifiers 0..=63) with at least one changed checkpoint.
    pub surfaces_changed: Vec<u8>,
    /// Those of them that belong to one of the child's input proteins.
    pub input_surfaces_changed: Vec<u8>,
}

impl GenomeDiff {
    /// A line per protein added, removed and changed, beta, delta and the checkpoints.
    pub fn details(&self) -> Vec<String> {
        let protein = |p: &Protein| {
            format!(
                "{:?} id {} enhancer {} inhibitor {}",
                p.kind, p.id, p.enhancer, p.inhibitor
            )
        };
        let mut lines: Vec<String> = Vec::new();
        lines.extend(
            self.added
                .iter()
                .map(|p| format!("+ protein {}: {}", p.index, protein(&p.protein))),
        );
        lines.extend(
            self.removed
                .iter()
                .map(|p| format!("- protein {}: {}", p.index, protein(&p.protein))),
        );
        lines.extend(
            self.changed
                .iter()
                .map(|c| format!("~ protein {} {}: {} -> {}", c.index, c.attribute, c.old, c.new)),
        );
        for (name, value) in [("beta", self.beta), ("delta", self.delta)] {
            lines.extend(value.map(|(old, new)| format!("~ {name}: {old} -> {new}")));
        }
        let inputs: Vec<String> = self.input_surfaces_changed.iter().map(u8::to_string).collect();
        lines.push(format!(
            "checkpoints: {} changed on {} surfaces; surfaces of the child's inputs among them: [{}]",
            self.checkpoints_changed,
            self.surfaces_changed.len(),
            inputs.join(" ")
        ));
        lines
    }

    /// "+1 -0 ~2 proteins, beta, 812 checkpoints on 64 surfaces (3 feed inputs)".
    pub fn summary(&self) -> String {
        let mut parts = vec![format!(
            "+{} -{} ~{} proteins",
            self.added.len(),
            self.removed.len(),
            self.changed.len()
        )];
        parts.extend(self.beta.map(|_| "beta".to_string()));
        parts.extend(self.delta.map(|_| "delta".to_string()));
        if self.checkpoints_changed > 0 {
            parts.push(format!(
                "{} checkpoints on {} surfaces ({} feed inputs)",
                self.checkpoints_changed,
                self.surfaces_changed.len(),
                self.input_surfaces_changed.len()
            ));
        }
        parts.join(", ")
    }
}

/// Proteins, dynamics and hormones from `parent` to `child`.
pub fn genome_diff(parent: &GrnGenome, child: &GrnGenome) -> GenomeDiff {
    let (added, removed, changed) = protein_diff(&parent.proteins, &child.proteins);
    let moved = |a: f64, b: f64| (a != b).then_some((a, b));
    let mut surfaces = Vec::new();
    let mut checkpoints_changed = 0;
    for (k, (a, b)) in parent
        .hormones
        .chunks(CHECKPOINTS_PER_SURFACE)
        .zip(child.hormones.chunks(CHECKPOINTS_PER_SURFACE))
        .enumerate()
    {
        let n = a.iter().zip(b).filter(|(x, y)| x != y).count();
        checkpoints_changed += n;
        if n > 0 {
            surfaces.push(k as u8);
        }
    }
    let inputs: HashSet<u8> = child
        .proteins
        .iter()
        .filter(|p| p.kind == ProteinKind::Input)
        .map(|p| p.id)
        .collect();
    GenomeDiff {
        added,
        removed,
        changed,
        beta: moved(parent.beta, child.beta),
        delta: moved(parent.delta, child.delta),
        checkpoints_changed,
        input_surfaces_changed: surfaces.iter().copied().filter(|k| inputs.contains(k)).collect(),
        surfaces_changed: surfaces,
    }
}

type ProteinDiff = (Vec<Placed>, Vec<Placed>, Vec<ProteinChange>);

/// Equal proteins matched in order (a longest common subsequence); between two matches the
/// unmatched ones pair up as changes, and what is left over was added or removed.
fn protein_diff(parent: &[Protein], child: &[Protein]) -> ProteinDiff {
    let (mut added, mut removed, mut changed) = (Vec::new(), Vec::new(), Vec::new());
    let mut gap = |p: std::ops::Range<usize>, c: std::ops::Range<usize>| {
        let paired = p.len().min(c.len());
        for (i, j) in p.clone().zip(c.clone()).take(paired) {
            changed.extend(attribute_changes(j, &parent[i], &child[j]));
        }
        let placed = |index, protein| Placed { index, protein };
        removed.extend(p.skip(paired).map(|i| placed(i, parent[i])));
        added.extend(c.skip(paired).map(|j| placed(j, child[j])));
    };
    let (mut i, mut j) = (0, 0);
    for (mi, mj) in common_subsequence(parent, child) {
        gap(i..mi, j..mj);
        (i, j) = (mi + 1, mj + 1);
    }
    gap(i..parent.len(), j..child.len());
    (added, removed, changed)
}

fn attribute_changes(index: usize, old: &Protein, new: &Protein) -> Vec<ProteinChange> {
    let change = |attribute, old: String, new: String| {
        (old != new).then_some(ProteinChange {
            index,
            attribute,
            old,
            new,
        })
    };
    [
        change("id", old.id.to_string(), new.id.to_string()),
        change("enhancer", old.enhancer.to_string(), new.enhancer.to_string()),
        change("inhibitor", old.inhibitor.to_string(), new.inhibitor.to_string()),
        change("kind", format!("{:?}", old.kind), format!("{:?}", new.kind)),
    ]
    .into_iter()
    .flatten()
    .collect()
}

/// Index pairs of a longest common subsequence of `a` and `b`, in order.
fn common_subsequence(a: &[Protein], b: &[Protein]) -> Vec<(usize, usize)> {
    let (n, m) = (a.len(), b.len());
    // lcs[i][j]: the longest common subsequence of a[i..] and b[j..].
    let mut lcs = vec![0u16; (n + 1) * (m + 1)];
    let at = |i: usize, j: usize| i * (m + 1) + j;
    for i in (0..n).rev() {
        for j in (0..m).rev() {
            lcs[at(i, j)] = if a[i] == b[j] {
                lcs[at(i + 1, j + 1)] + 1
            } else {
                lcs[at(i + 1, j)].max(lcs[at(i, j + 1)])
            };
        }
    }
    let (mut i, mut j, mut pairs) = (0, 0, Vec::new());
    while i < n && j < m {
        if a[i] == b[j] {
            pairs.push((i, j));
            (i, j) = (i + 1, j + 1);
        } else if lcs[at(i + 1, j)] >= lcs[at(i, j + 1)] {
            i += 1;
        } else {
            j += 1;
        }
    }
    pairs
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::rng::seeded_rng;

    #[test]
    fn a_genome_differs_from_itself_in_nothing() {
        let g = GrnGenome::random(&mut seeded_rng(3));
        let d = genome_diff(&g, &g);
        assert!(d.added.is_empty() && d.removed.is_empty() && d.changed.is_empty());
        assert_eq!((d.beta, d.delta, d.checkpoints_changed), (None, None, 0));
    }

    #[test]
    fn an_insertion_and_a_deletion_read_as_one_each() {
        let parent = GrnGenome::random(&mut seeded_rng(4));
        let mut child = parent.clone();
        let extra = Protein {
            id: 7,
            enhancer: 8,
            inhibitor: 9,
            kind: ProteinKind::Regulatory,
        };
        child.proteins.insert(10, extra);
        let gone = child.proteins.remove(14);
        child.proteins[3].enhancer = (child.proteins[3].enhancer + 1) % 64;
        child.beta = if parent.beta == 1.0 { 1.5 } else { 1.0 };
        child.hormones[5 * CHECKPOINTS_PER_SURFACE + 2] = 0.123;
        let d = genome_diff(&parent, &child);
        assert_eq!(
            d.added,
            vec![Placed {
                index: 10,
                protein: extra
            }]
        );
        assert_eq!(
            d.removed,
            vec![Placed {
                index: 13,
                protein: gone
            }]
        );
        assert_eq!(d.changed.len(), 1);
        assert_eq!((d.changed[0].index, d.changed[0].attribute), (3, "enhancer"));
        assert_eq!(d.beta, Some((parent.beta, child.beta)));
        assert_eq!((d.checkpoints_changed, d.surfaces_changed.clone()), (1, vec![5]));
        let feeds_an_input = child
            .proteins
            .iter()
            .any(|p| p.kind == ProteinKind::Input && p.id == 5);
        assert_eq!(d.input_surfaces_changed == vec![5], feeds_an_input);
    }
}
