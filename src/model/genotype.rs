//! A genome of either encoding (SPEC 11): the paper's GRN, which grows a body, or the direct
//! tree of modules seeds/003 compares it with. The files hold a [`Genotype`]; grown, it is a
//! [`Developed`], the genome with its own development, which drives its hinges and replays
//! its growth.

use super::body::BodyPlan;
use super::control::{Controller, Gait, HingeDrive, Neighbours, Sinusoid};
use super::direct::{DirectGenome, Laid, mutate_direct};
use super::grn::{ActionTable, GrnGenome, Growth, GrowthError, Organism, develop, mutate};
use super::params::{DevParams, MutationRate};
use rand::Rng;
use serde::{Deserialize, Serialize};

/// Which kind of genome a robot has.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Encoding {
    /// The paper's gene regulatory network and hormones.
    #[default]
    Grn,
    /// SPEC 11's tree of cubes and servos.
    Direct,
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown encoding {0:?} (grn or direct)")]
pub struct UnknownEncoding(pub String);

impl Encoding {
    pub const ALL: [Encoding; 2] = [Encoding::Grn, Encoding::Direct];

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Encoding::Grn => "grn",
            Encoding::Direct => "direct",
        }
    }

    pub fn is_grn(&self) -> bool {
        *self == Encoding::Grn
    }
}

impl std::fmt::Display for Encoding {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Encoding {
    type Err = UnknownEncoding;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Encoding::ALL
            .into_iter()
            .find(|e| e.name().eq_ignore_ascii_case(s) || format!("{e:?}") == s)
            .ok_or_else(|| UnknownEncoding(s.to_string()))
    }
}

/// A genome of either encoding (tagged by encoding on disk: a run's state file keeps it so).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Genotype {
    Grn(GrnGenome),
    Direct(DirectGenome),
}

/// A genome of either encoding with the record of its own development: the GRN's growth
/// log, or the blocks each node of a direct genome laid. One variant per encoding, so a genome
/// never sits with another encoding's growth. Growth replay steps through either.
#[derive(Clone, Debug, PartialEq)]
pub enum Developed {
    Grn {
        genome: GrnGenome,
        growth: Growth,
    },
    Direct {
        genome: DirectGenome,
        params: DevParams,
        laid: Laid,
    },
}

impl Genotype {
    /// A random genome of `encoding` (SPEC 3 or SPEC 11).
    pub fn random(encoding: Encoding, rng: &mut impl Rng) -> Genotype {
        match encoding {
            Encoding::Grn => Genotype::Grn(GrnGenome::random(rng)),
            Encoding::Direct => Genotype::Direct(DirectGenome::random(rng)),
        }
    }

    pub fn encoding(&self) -> Encoding {
        match self {
            Genotype::Grn(_) => Encoding::Grn,
            Genotype::Direct(_) => Encoding::Direct,
        }
    }

    /// The GRN genome, if that is what this is.
    pub fn grn(&self) -> Option<&GrnGenome> {
        match self {
            Genotype::Grn(g) => Some(g),
            Genotype::Direct(_) => None,
        }
    }

    /// Its development with `params`, and the body it grows.
    pub fn develop(self, params: DevParams) -> (Developed, BodyPlan) {
        match self {
            Genotype::Grn(genome) => {
                let (growth, organism) = develop(&genome, params);
                (Developed::Grn { genome, growth }, organism.body_plan())
            }
            Genotype::Direct(genome) => {
                let (plan, laid) = genome.develop(params.max_modules);
                (Developed::Direct { genome, params, laid }, plan)
            }
        }
    }

    /// [`Genotype::develop`] of a copy.
    pub fn grow(&self, params: DevParams) -> (Developed, BodyPlan) {
        self.clone().develop(params)
    }

    /// The body plan alone.
    pub fn body_plan(&self, params: DevParams) -> BodyPlan {
        match self {
            Genotype::Grn(g) => develop(g, params).1.body_plan(),
            Genotype::Direct(d) => d.develop(params.max_modules).0,
        }
    }

    /// A mutant at `rate`, never identical to it (SPEC 5 or SPEC 11).
    pub fn mutate(&self, rate: MutationRate, params: DevParams, rng: &mut impl Rng) -> Genotype {
        match self {
            Genotype::Grn(g) => Genotype::Grn(mutate(g, rate, rng)),
            Genotype::Direct(d) => Genotype::Direct(mutate_direct(d, rate, params.max_modules, rng)),
        }
    }

    /// The controller its hinges run when `chosen` is asked for: a direct robot's is always the
    /// sine controller, with its parameters in the genome.
    pub fn controller(&self, chosen: Controller) -> Controller {
        self.encoding().controller(chosen)
    }

    /// FNV-1a over every gene's bits (see [`GrnGenome::fingerprint`]).
    pub fn fingerprint(&self) -> u64 {
        match self {
            Genotype::Grn(g) => g.fingerprint(),
            Genotype::Direct(d) => d.fingerprint(),
        }
    }
}

impl Encoding {
    /// The controller a robot of this encoding runs when `chosen` is asked for.
    pub fn controller(self, chosen: Controller) -> Controller {
        match self {
            Encoding::Grn => chosen,
            Encoding::Direct => Controller::Sine,
        }
    }
}

/// A developed genome equals the genome it grew from.
impl PartialEq<Genotype> for Developed {
    fn eq(&self, other: &Genotype) -> bool {
        match (self, other) {
            (Developed::Grn { genome, .. }, Genotype::Grn(g)) => genome == g,
            (Developed::Direct { genome, .. }, Genotype::Direct(d)) => genome == d,
            (Developed::Grn { .. } | Developed::Direct { .. }, Genotype::Grn(_) | Genotype::Direct(_)) => {
                false
            }
        }
    }
}

impl PartialEq<Developed> for Genotype {
    fn eq(&self, other: &Developed) -> bool {
        other == self
    }
}

impl Developed {
    pub fn encoding(&self) -> Encoding {
        match self {
            Developed::Grn { .. } => Encoding::Grn,
            Developed::Direct { .. } => Encoding::Direct,
        }
    }

    /// A copy of the genome alone.
    pub fn genotype(&self) -> Genotype {
        match self {
            Developed::Grn { genome, .. } => Genotype::Grn(genome.clone()),
            Developed::Direct { genome, .. } => Genotype::Direct(genome.clone()),
        }
    }

    pub fn into_genotype(self) -> Genotype {
        match self {
            Developed::Grn { genome, .. } => Genotype::Grn(genome),
            Developed::Direct { genome, .. } => Genotype::Direct(genome),
        }
    }

    /// See [`Genotype::controller`].
    pub fn controller(&self, chosen: Controller) -> Controller {
        self.encoding().controller(chosen)
    }

    /// See [`Genotype::fingerprint`].
    pub fn fingerprint(&self) -> u64 {
        match self {
            Developed::Grn { genome, .. } => genome.fingerprint(),
            Developed::Direct { genome, .. } => genome.fingerprint(),
        }
    }

    /// A mutant of its genome (see [`Genotype::mutate`]).
    pub fn mutate(&self, rate: MutationRate, params: DevParams, rng: &mut impl Rng) -> Genotype {
        match self {
            Developed::Grn { genome, .. } => Genotype::Grn(mutate(genome, rate, rng)),
            Developed::Direct { genome, .. } => {
                Genotype::Direct(mutate_direct(genome, rate, params.max_modules, rng))
            }
        }
    }

    /// The drive of every hinge of its body `plan`, in body-plan order: a learned `gait`'s if
    /// there is one (it drives whatever the lineage's controller), else `chosen`'s.
    pub fn drives_with(&self, chosen: Controller, plan: &BodyPlan, gait: Option<&Gait>) -> Vec<HingeDrive> {
        match gait {
            Some(gait) => HingeDrive::of_gait(gait, plan.motors_per_hinge().len()),
            None => self.drives(chosen, plan),
        }
    }

    /// The drive of every hinge of its body `plan`, in body-plan order.
    pub fn drives(&self, chosen: Controller, plan: &BodyPlan) -> Vec<HingeDrive> {
        match self {
            Developed::Grn { genome, growth } => {
                let neighbours = match chosen {
                    Controller::Sensing => Neighbours::of(plan),
                    Controller::Oscillator | Controller::Grn | Controller::Sine => Neighbours::default(),
                };
                HingeDrive::grown(chosen, genome, growth, &neighbours)
            }
            Developed::Direct { genome, laid, .. } => genome
                .sinusoids(laid)
                .into_iter()
                .map(|(amplitude_rad, phase_rad)| {
                    HingeDrive::Sine(Sinusoid {
                        amplitude_rad,
                        phase_rad,
                    })
                })
                .collect(),
        }
    }

    pub fn params(&self) -> DevParams {
        match self {
            Developed::Grn { growth, .. } => growth.params,
            Developed::Direct { params, .. } => *params,
        }
    }

    /// How many steps growth replay has: development steps, or expressed modules after the
    /// root.
    pub fn steps(&self) -> usize {
        match self {
            Developed::Grn { growth, .. } => growth.steps.len(),
            Developed::Direct { laid, .. } => laid.blocks.iter().skip(1).filter(|b| !b.is_empty()).count(),
        }
    }

    /// The organism after `k` replay steps of the body `plan` this grew: the GRN's log
    /// replayed, or the root and the first `k` expressed modules.
    pub fn organism_at(&self, plan: &BodyPlan, k: usize) -> Result<Organism, GrowthError> {
        match self {
            Developed::Grn { growth, .. } => growth.organism_at(k),
            Developed::Direct { laid, .. } => {
                let modules = laid.blocks.iter().filter(|b| !b.is_empty()).take(k + 1);
                let blocks = modules.flatten().filter_map(|&i| plan.blocks.get(i).copied());
                Ok(Organism::laid(blocks))
            }
        }
    }

    /// The replay's table: the GRN's Figure 6 (a column per stem cell), or a row per module
    /// laid (row 0 the root) of its node and its kind.
    pub fn action_table(&self) -> ActionTable {
        match self {
            Developed::Grn { growth, .. } => growth.action_table(),
            Developed::Direct { laid, .. } => {
                let expressed = laid.blocks.iter().enumerate().filter(|(_, b)| !b.is_empty());
                let rows = expressed
                    .map(|(node, b)| {
                        let kind = if b.len() == 2 { "servo" } else { "cube" };
                        vec![node.to_string(), kind.to_string()]
                    })
                    .collect();
                ActionTable { rows }
            }
        }
    }

    /// The replay table's column names.
    pub fn table_header(&self, columns: usize) -> Vec<String> {
        match self {
            Developed::Grn { .. } => (0..columns).map(|s| format!("s{s}")).collect(),
            Developed::Direct { .. } => vec!["node".into(), "module".into()],
        }
    }

    /// The GRN's growth log, if that is what this is.
    pub fn growth(&self) -> Option<&Growth> {
        match self {
            Developed::Grn { growth, .. } => Some(growth),
            Developed::Direct { .. } => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::rng::seeded_rng;

    #[test]
    fn a_direct_robot_drives_each_expressed_servo_with_its_own_sinusoid() {
        let g = Genotype::random(Encoding::Direct, &mut seeded_rng(3));
        let (grown, plan) = g.grow(DevParams::default());
        let drives = grown.drives(Controller::Oscillator, &plan);
        assert_eq!(drives.len(), plan.hinges().len());
        assert!(drives.iter().all(|d| matches!(d, HingeDrive::Sine(_))));
        assert_eq!(g.controller(Controller::Grn), Controller::Sine);
    }

    #[test]
    fn a_direct_replay_lays_one_module_a_step() {
        let d = DirectGenome::random(&mut seeded_rng(8));
        let (grown, plan) = Genotype::Direct(d.clone()).develop(DevParams::default());
        assert_eq!(
            grown.steps(),
            d.nodes.len(),
            "every node of a small random genome lays"
        );
        let sizes: Vec<usize> = (0..=grown.steps())
            .map(|k| grown.organism_at(&plan, k).unwrap().cells().len())
            .collect();
        assert_eq!(sizes[0], 1, "the root cube alone");
        assert_eq!(*sizes.last().unwrap(), plan.blocks.len());
        let modules = d.nodes.iter().map(|n| n.module.blocks());
        for (k, laid) in modules.enumerate() {
            assert_eq!(sizes[k + 1] - sizes[k], laid, "step {}", k + 1);
        }
        assert_eq!(grown.organism_at(&plan, grown.steps()).unwrap().body_plan(), plan);
        assert_eq!(grown.action_table().rows.len(), grown.steps() + 1);
    }

    #[test]
    fn encodings_read_their_names() {
        for e in Encoding::ALL {
            assert_eq!(e.name().parse::<Encoding>(), Ok(e));
        }
        assert!("lsystem".parse::<Encoding>().is_err());
    }
}
