//! The genome: three chromosomes (SPEC 1). Proteins for the GRN, `beta`/`delta` for its
//! dynamics, and the Bézier checkpoints of the hormonal system. Validation lives here so that
//! every way a genome enters the program (a file, a mutation, a test) meets the same rules.

use crate::model::fingerprint::fnv1a;
use rand::{Rng, RngExt, seq::SliceRandom};
use serde::{Deserialize, Serialize};
use std::ops::RangeInclusive;

/// Precision `p` of the GRN: every tag is in `0..PRECISION`.
pub const PRECISION: u8 = 64;
/// The nine output proteins always head the chromosome, in [`Output`] order.
pub const OUTPUT_COUNT: usize = 9;
/// Checkpoints of one 11 x 11 Bézier control grid (order (10, 10)).
pub const CHECKPOINTS_PER_SURFACE: usize = 121;
/// Length of chromosome 3: one surface per protein identifier.
pub const HORMONE_LEN: usize = PRECISION as usize * CHECKPOINTS_PER_SURFACE;
/// Range of `beta` and `delta` (chromosome 2).
pub const DYNAMICS_RANGE: RangeInclusive<f64> = 0.5..=2.0;
/// Range of every checkpoint (chromosome 3).
pub const CHECKPOINT_RANGE: RangeInclusive<f64> = -1.0..=1.0;
/// Non-output proteins of a random genome: 4 inputs and 12 regulatory (25% / 75%).
pub const RANDOM_INPUTS: usize = 4;
pub const RANDOM_REGULATORY: usize = 12;
/// Upper bound on chromosome 1. The GRN keeps two N x N matrices, so a hostile file with a
/// million proteins must be refused, and mutation stops inserting at this size.
pub const MAX_PROTEINS: usize = 1024;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ProteinKind {
    Input,
    Output,
    Regulatory,
}

/// The output proteins, in their fixed chromosome order (SPEC 1.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Output {
    SymmetricDivision = 0,
    AsymmetricDivision = 1,
    Differentiation = 2,
    Rotation = 3,
    SpecialDivision = 4,
    TurnRight = 5,
    TurnLeft = 6,
    TurnTop = 7,
    TurnBottom = 8,
}

impl Output {
    pub const ALL: [Output; OUTPUT_COUNT] = [
        Output::SymmetricDivision,
        Output::AsymmetricDivision,
        Output::Differentiation,
        Output::Rotation,
        Output::SpecialDivision,
        Output::TurnRight,
        Output::TurnLeft,
        Output::TurnTop,
        Output::TurnBottom,
    ];
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Protein {
    pub id: u8,
    pub enhancer: u8,
    pub inhibitor: u8,
    pub kind: ProteinKind,
}

impl Protein {
    pub fn random(rng: &mut impl Rng, kind: ProteinKind) -> Self {
        Protein {
            id: rng.random_range(0..PRECISION),
            enhancer: rng.random_range(0..PRECISION),
            inhibitor: rng.random_range(0..PRECISION),
            kind,
        }
    }

    /// A new non-output protein: Input with probability 0.25, else Regulatory (SPEC 7).
    pub fn random_non_output(rng: &mut impl Rng) -> Self {
        let kind = if rng.random_bool(0.25) {
            ProteinKind::Input
        } else {
            ProteinKind::Regulatory
        };
        Protein::random(rng, kind)
    }
}

/// A whole genome. Deserialising goes through [`GrnGenome::validate`], so a `GrnGenome` read from a
/// file is always one the model can develop.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "GenomeRepr")]
pub struct GrnGenome {
    /// Chromosome 1: the nine outputs first, then inputs and regulatory proteins.
    pub proteins: Vec<Protein>,
    /// Chromosome 2.
    pub beta: f64,
    pub delta: f64,
    /// Chromosome 3: checkpoint `(k, i, j)` at `k*121 + i*11 + j`.
    pub hormones: Vec<f64>,
}

/// The unchecked shape of a genome on disk.
#[derive(Deserialize)]
struct GenomeRepr {
    proteins: Vec<Protein>,
    beta: f64,
    delta: f64,
    hormones: Vec<f64>,
}

impl TryFrom<GenomeRepr> for GrnGenome {
    type Error = GenomeError;
    fn try_from(r: GenomeRepr) -> Result<Self, GenomeError> {
        let g = GrnGenome {
            proteins: r.proteins,
            beta: r.beta,
            delta: r.delta,
            hormones: r.hormones,
        };
        g.validate()?;
        Ok(g)
    }
}

/// What is wrong with a genome, naming the field and the allowed range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GenomeError {
    #[error("proteins[{index}].{field} = {value} is outside 0..={max}", max = PRECISION - 1)]
    TagOutOfRange {
        index: usize,
        field: &'static str,
        value: u64,
    },
    #[error(
        "proteins has {0} entries; a genome needs the {OUTPUT_COUNT} outputs and at most {MAX_PROTEINS} in all"
    )]
    ProteinCount(usize),
    #[error(
        "proteins[{index}] is {found:?}, but the {OUTPUT_COUNT} output proteins must come first and only there"
    )]
    OutputsNotFirst { index: usize, found: ProteinKind },
    #[error("{field} = {value:?} is outside [{lo:?}, {hi:?}]", lo = *DYNAMICS_RANGE.start(), hi = *DYNAMICS_RANGE.end())]
    DynamicsOutOfRange { field: &'static str, value: f64 },
    #[error("hormones has {0} checkpoints, expected exactly {HORMONE_LEN} (64 surfaces x 121)")]
    HormoneCount(usize),
    #[error("hormones[{index}] = {value:?} is not a finite number in [-1, 1]")]
    CheckpointOutOfRange { index: usize, value: f64 },
}

impl GrnGenome {
    /// A random genome (SPEC 1): 9 outputs, 4 inputs and 12 regulatory proteins in random
    /// order, tags, dynamics and checkpoints uniform in their ranges.
    pub fn random(rng: &mut impl Rng) -> Self {
        let mut proteins: Vec<Protein> = (0..OUTPUT_COUNT)
            .map(|_| Protein::random(rng, ProteinKind::Output))
            .collect();
        let kinds = [ProteinKind::Input; RANDOM_INPUTS]
            .into_iter()
            .chain([ProteinKind::Regulatory; RANDOM_REGULATORY]);
        let mut rest: Vec<Protein> = kinds.map(|kind| Protein::random(rng, kind)).collect();
        rest.shuffle(rng);
        proteins.extend(rest);
        GrnGenome {
            proteins,
            beta: random_dynamics(rng),
            delta: random_dynamics(rng),
            hormones: (0..HORMONE_LEN).map(|_| random_checkpoint(rng)).collect(),
        }
    }

    /// Checks every field against SPEC 1 and 8; the first problem found is returned.
    pub fn validate(&self) -> Result<(), GenomeError> {
        let n = self.proteins.len();
        if !(OUTPUT_COUNT..=MAX_PROTEINS).contains(&n) {
            return Err(GenomeError::ProteinCount(n));
        }
        for (index, p) in self.proteins.iter().enumerate() {
            for (field, value) in [("id", p.id), ("enhancer", p.enhancer), ("inhibitor", p.inhibitor)] {
                if value >= PRECISION {
                    return Err(GenomeError::TagOutOfRange {
                        index,
                        field,
                        value: value.into(),
                    });
                }
            }
            if (index < OUTPUT_COUNT) != (p.kind == ProteinKind::Output) {
                return Err(GenomeError::OutputsNotFirst { index, found: p.kind });
            }
        }
        for (field, value) in [("beta", self.beta), ("delta", self.delta)] {
            if !DYNAMICS_RANGE.contains(&value) {
                return Err(GenomeError::DynamicsOutOfRange { field, value });
            }
        }
        if self.hormones.len() != HORMONE_LEN {
            return Err(GenomeError::HormoneCount(self.hormones.len()));
        }
        if let Some((index, &value)) = self
            .hormones
            .iter()
            .enumerate()
            .find(|(_, v)| !CHECKPOINT_RANGE.contains(*v))
        {
            return Err(GenomeError::CheckpointOutOfRange { index, value });
        }
        Ok(())
    }

    /// The 11 x 11 control grid of identifier `k`, row-major (i = time axis, j = cell axis).
    pub fn surface(&self, k: u8) -> &[f64] {
        let start = usize::from(k) * CHECKPOINTS_PER_SURFACE;
        &self.hormones[start..start + CHECKPOINTS_PER_SURFACE]
    }

    pub fn count(&self, kind: ProteinKind) -> usize {
        self.proteins.iter().filter(|p| p.kind == kind).count()
    }

    /// FNV-1a over every gene's bits: equal for bit-identical genomes on every platform and
    /// version (unlike `std`'s hasher), so a file can record it and a reader check it.
    pub fn fingerprint(&self) -> u64 {
        let kinds = |k: ProteinKind| match k {
            ProteinKind::Input => 0u8,
            ProteinKind::Output => 1,
            ProteinKind::Regulatory => 2,
        };
        let proteins = self
            .proteins
            .iter()
            .flat_map(|p| [p.id, p.enhancer, p.inhibitor, kinds(p.kind)]);
        let floats = [self.beta, self.delta]
            .into_iter()
            .chain(self.hormones.iter().copied())
            .flat_map(|x| x.to_bits().to_le_bytes());
        fnv1a(proteins.chain(floats))
    }
}

pub(crate) fn random_dynamics(rng: &mut impl Rng) -> f64 {
    rng.random_range(DYNAMICS_RANGE)
}

pub(crate) fn random_checkpoint(rng: &mut impl Rng) -> f64 {
    rng.random_range(CHECKPOINT_RANGE)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::rng::seeded_rng;

    #[test]
    fn random_genome_has_the_spec_shape() {
        let g = GrnGenome::random(&mut seeded_rng(7));
        assert_eq!(g.proteins.len(), 25);
        assert_eq!(g.count(ProteinKind::Output), 9);
        assert_eq!(g.count(ProteinKind::Input), 4);
        assert_eq!(g.count(ProteinKind::Regulatory), 12);
        assert_eq!(g.hormones.len(), 7744);
        g.validate().unwrap();
    }

    #[test]
    fn same_seed_same_genome_other_seed_other_genome() {
        assert_eq!(
            GrnGenome::random(&mut seeded_rng(3)),
            GrnGenome::random(&mut seeded_rng(3))
        );
        assert_ne!(
            GrnGenome::random(&mut seeded_rng(3)),
            GrnGenome::random(&mut seeded_rng(4))
        );
    }

    #[test]
    fn validate_names_each_problem() {
        let good = GrnGenome::random(&mut seeded_rng(1));
        let mut g = good.clone();
        g.proteins[12].enhancer = 64;
        assert_eq!(
            g.validate().unwrap_err().to_string(),
            "proteins[12].enhancer = 64 is outside 0..=63"
        );
        let mut g = good.clone();
        g.beta = 7.0;
        assert_eq!(
            g.validate().unwrap_err().to_string(),
            "beta = 7.0 is outside [0.5, 2.0]"
        );
        let mut g = good.clone();
        g.hormones.pop();
        assert!(matches!(g.validate(), Err(GenomeError::HormoneCount(7743))));
        let mut g = good.clone();
        g.hormones[5] = f64::NAN;
        assert!(matches!(
            g.validate(),
            Err(GenomeError::CheckpointOutOfRange { index: 5, .. })
        ));
        let mut g = good.clone();
        g.proteins.swap(2, 10);
        assert!(matches!(
            g.validate(),
            Err(GenomeError::OutputsNotFirst { index: 2, .. })
        ));
        let mut g = good;
        g.proteins.truncate(8);
        assert!(matches!(g.validate(), Err(GenomeError::ProteinCount(8))));
    }
}
