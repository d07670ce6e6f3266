//! What changed from one direct genome to another (SPEC 11): modules added, removed and
//! moved, and servos' parameters changed. Node numbers shift when a leaf is removed, so
//! modules are matched by the voxel their first block lands on, with no module limit (the
//! genome's own differences; the body diff beside it shows what the limit lets grow).

use super::tree::{DirectGenome, Module};
use crate::model::body::Voxel;
use crate::model::params::MAX_NODES;
use serde::Serialize;

/// A module where it landed: its first block's voxel and what it is.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Site {
    pub at: [i32; 3],
    pub module: Module,
}

/// One parameter of a servo that differs, old and new.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ServoChange {
    pub at: [i32; 3],
    pub attribute: &'static str,
    pub old: String,
    pub new: String,
}

#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct DirectDiff {
    pub added: Vec<Site>,
    pub removed: Vec<Site>,
    /// The same module (kind and parameters) from one voxel to another.
    pub moved: Vec<(Site, Site)>,
    pub changed: Vec<ServoChange>,
    /// Nodes that lay nothing (their voxels taken), parent's and child's.
    pub unexpressed: (usize, usize),
}

/// Every expressed module's site, and how many nodes laid nothing.
fn sites(genome: &DirectGenome) -> (Vec<Site>, usize) {
    let (plan, laid) = genome.develop(MAX_NODES);
    let sites: Vec<Site> = laid
        .blocks
        .iter()
        .enumerate()
        .filter_map(|(node, blocks)| {
            let first = *blocks.first()?;
            let at: Voxel = plan.blocks[first].pos;
            Some(Site {
                at: at.into(),
                module: genome.module(node),
            })
        })
        .collect();
    let unexpressed = laid.blocks.len() - sites.len();
    (sites, unexpressed)
}

fn servo_changes(a: &Site, b: &Site) -> Vec<ServoChange> {
    let (
        Module::Servo {
            axis: a_axis,
            amplitude: a_amp,
            phase: a_phase,
        },
        Module::Servo {
            axis: b_axis,
            amplitude: b_amp,
            phase: b_phase,
        },
    ) = (a.module, b.module)
    else {
        return Vec::new();
    };
    let change = |attribute, old: String, new: String| {
        (old != new).then_some(ServoChange {
            at: b.at,
            attribute,
            old,
            new,
        })
    };
    [
        change("axis", format!("{a_axis:?}"), format!("{b_axis:?}")),
        change("amplitude", a_amp.to_string(), b_amp.to_string()),
        change("phase", a_phase.to_string(), b_phase.to_string()),
    ]
    .into_iter()
    .flatten()
    .collect()
}

fn same_kind(a: &Module, b: &Module) -> bool {
    matches!(
        (a, b),
        (Module::Cube, Module::Cube) | (Module::Servo { .. }, Module::Servo { .. })
    )
}

impl DirectDiff {
    pub fn of(parent: &DirectGenome, child: &DirectGenome) -> DirectDiff {
        let ((before, u0), (after, u1)) = (sites(parent), sites(child));
        let mut diff = DirectDiff {
            unexpressed: (u0, u1),
            ..DirectDiff::default()
        };
        // What is left of the child's modules once each of the parent's found its own.
        let mut added = after;
        let mut removed: Vec<Site> = Vec::new();
        for a in &before {
            let same = |b: &Site| b.at == a.at && same_kind(&a.module, &b.module);
            match added.iter().position(same) {
                Some(k) => diff.changed.extend(servo_changes(a, &added.remove(k))),
                None => removed.push(*a),
            }
        }
        for r in removed {
            match added.iter().position(|a| a.module == r.module) {
                Some(k) => diff.moved.push((r, added.remove(k))),
                None => diff.removed.push(r),
            }
        }
        diff.added = added;
        diff
    }

    /// "+1 -0 moved 0 modules, ~2 servo parameters".
    pub fn summary(&self) -> String {
        let mut parts = vec![format!(
            "+{} -{} moved {} modules",
            self.added.len(),
            self.removed.len(),
            self.moved.len()
        )];
        if !self.changed.is_empty() {
            parts.push(format!("~{} servo parameters", self.changed.len()));
        }
        parts.join(", ")
    }

    pub fn details(&self) -> Vec<String> {
        let name = |s: &Site| match s.module {
            Module::Cube => format!("cube at {:?}", s.at),
            Module::Servo { axis, .. } => format!("servo at {:?} about {axis:?}", s.at),
        };
        let mut lines: Vec<String> = Vec::new();
        lines.extend(self.added.iter().map(|s| format!("+ {}", name(s))));
        lines.extend(self.removed.iter().map(|s| format!("- {}", name(s))));
        lines.extend(
            self.moved
                .iter()
                .map(|(a, b)| format!("> {} to {:?}", name(a), b.at)),
        );
        lines.extend(
            self.changed
                .iter()
                .map(|c| format!("~ servo at {:?} {}: {} -> {}", c.at, c.attribute, c.old, c.new)),
        );
        let (a, b) = self.unexpressed;
        lines.push(format!("nodes that lay nothing: {a} -> {b}"));
        lines
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::direct::mutate_direct;
    use crate::model::params::MutationRate;
    use crate::model::rng::seeded_rng;

    #[test]
    fn a_genome_differs_from_itself_in_nothing() {
        let g = DirectGenome::random(&mut seeded_rng(2));
        let d = DirectDiff::of(&g, &g);
        assert_eq!(d.summary(), "+0 -0 moved 0 modules");
    }

    #[test]
    fn an_added_module_reads_as_one_and_its_removal_as_one() {
        let mut rng = seeded_rng(5);
        let parent = DirectGenome::random(&mut rng);
        let mut child = parent.clone();
        child.nodes.push(crate::model::direct::DirectNode {
            parent: 0,
            block: 0,
            face: 0,
            module: Module::Cube,
        });
        let (sites_before, _) = sites(&parent);
        let d = DirectDiff::of(&parent, &child);
        let free = !sites_before.iter().any(|s| s.at == [1, 0, 0]);
        assert_eq!(d.added.len(), usize::from(free), "{d:?}");
        assert_eq!(DirectDiff::of(&child, &parent).removed.len(), usize::from(free));
        // A mutant always differs in something its diff can name, or in what lays nothing.
        for seed in 0..50 {
            let m = mutate_direct(&parent, MutationRate::default(), 20, &mut seeded_rng(seed));
            let d = DirectDiff::of(&parent, &m);
            let named = d.added.len() + d.removed.len() + d.moved.len() + d.changed.len();
            assert!(named > 0 || d.unexpressed.0 != d.unexpressed.1 || sites(&m) == sites(&parent));
        }
    }
}
