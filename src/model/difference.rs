//! What changed from a parent to a child, in the genome of either encoding and in the body it
//! grows: what `watchmaker diff` prints, a card shows and an export writes next to each mutant.

use super::body::{BlockCounts, BodyDiff, BodyPlan, body_diff};
use super::control::Controller;
use super::direct::DirectDiff;
use super::genotype::{Encoding, Genotype};
use super::grn::{GenomeDiff, genome_diff};
use serde::Serialize;

/// What changed from the genome named `parent` to the one named `child`, and in the bodies
/// they grow: what `watchmaker diff` prints and an export writes next to each mutant.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Difference {
    pub parent: String,
    pub child: String,
    pub genome: GenotypeDiff,
    pub body: BodyDiff,
    /// (parent's, child's) controller, when they differ.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub controller: Option<(Controller, Controller)>,
}

/// One side of a [`Difference`]: what it is called, its genome and the body it grew.
pub struct Compared<'a> {
    pub name: String,
    pub genome: &'a Genotype,
    pub plan: &'a BodyPlan,
}

impl Difference {
    /// From `parent` to `child`.
    pub fn of(parent: Compared, child: Compared) -> Difference {
        Difference {
            genome: GenotypeDiff::of(parent.genome, child.genome),
            body: body_diff(parent.plan, child.plan),
            parent: parent.name,
            child: child.name,
            controller: None,
        }
    }

    /// The parent ran `parent`'s controller and the child runs `child`'s.
    pub fn with_controllers(mut self, parent: Controller, child: Controller) -> Difference {
        self.controller = (parent != child).then_some((parent, child));
        self
    }

    /// One line: "+0 -0 ~2 proteins, 769 checkpoints on 64 surfaces (4 feed inputs); same body".
    pub fn summary(&self) -> String {
        let controller = self
            .controller
            .map(|(a, b)| format!("; controller {a} -> {b}"))
            .unwrap_or_default();
        format!("{}; {}{controller}", self.genome.summary(), self.body.summary())
    }

    /// Every change, a line each, as `watchmaker diff` prints them under its summary line
    /// and a card shows them.
    pub fn details(&self) -> Vec<String> {
        let b = &self.body;
        let mut lines: Vec<String> = Vec::new();
        lines.extend(self.controller.map(|(a, b)| format!("~ controller: {a} -> {b}")));
        lines.extend(self.genome.details());
        let kinds = |c: &BlockCounts| format!("{} noop, {} hinge, {} motor", c.noop, c.hinge, c.motor);
        let size = |[x, y, z]: [i32; 3]| format!("{x}x{y}x{z}");
        lines.push(format!(
            "body: {} -> {} blocks, size {} -> {}; gained {}; lost {}",
            b.blocks_before,
            b.blocks_after,
            size(b.size_before),
            size(b.size_after),
            kinds(&b.gained),
            kinds(&b.lost)
        ));
        lines
    }
}

/// What changed in the genome, for either encoding.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(untagged)]
pub enum GenotypeDiff {
    Grn(GenomeDiff),
    Direct(DirectDiff),
    /// Genomes of two encodings have nothing to align.
    Encoding {
        parent: Encoding,
        child: Encoding,
    },
}

impl GenotypeDiff {
    pub fn of(parent: &Genotype, child: &Genotype) -> GenotypeDiff {
        match (parent, child) {
            (Genotype::Grn(a), Genotype::Grn(b)) => GenotypeDiff::Grn(genome_diff(a, b)),
            (Genotype::Direct(a), Genotype::Direct(b)) => GenotypeDiff::Direct(DirectDiff::of(a, b)),
            (a, b) => GenotypeDiff::Encoding {
                parent: a.encoding(),
                child: b.encoding(),
            },
        }
    }

    pub fn summary(&self) -> String {
        match self {
            GenotypeDiff::Grn(g) => g.summary(),
            GenotypeDiff::Direct(d) => d.summary(),
            GenotypeDiff::Encoding { parent, child } => format!("encoding {parent} -> {child}"),
        }
    }

    pub fn details(&self) -> Vec<String> {
        match self {
            GenotypeDiff::Grn(g) => g.details(),
            GenotypeDiff::Direct(d) => d.details(),
            GenotypeDiff::Encoding { .. } => vec![format!("~ {}", self.summary())],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{DevParams, GrnGenome, MutationRate, develop, mutate, seeded_rng};

    #[test]
    fn a_mutant_body_counts_what_it_gained_and_lost() {
        let params = DevParams::default();
        let parent = GrnGenome::random(&mut seeded_rng(1));
        let plan = |g: &GrnGenome| develop(g, params).1.body_plan();
        let same = body_diff(&plan(&parent), &plan(&parent));
        assert!(same.same_body());
        let mut rng = seeded_rng(2);
        let child = (0..50)
            .map(|_| mutate(&parent, MutationRate::default(), &mut rng))
            .find(|c| plan(c) != plan(&parent))
            .expect("some mutant grows another body");
        let (a, b) = (plan(&parent), plan(&child));
        let d = body_diff(&a, &b);
        assert!(!d.same_body());
        let net = d.gained.total() as i64 - d.lost.total() as i64;
        assert_eq!(net, b.blocks.len() as i64 - a.blocks.len() as i64);
        assert_eq!(
            (d.blocks_before, d.blocks_after),
            (a.blocks.len(), b.blocks.len())
        );
    }
}
