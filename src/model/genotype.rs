//! A genome of either encoding (SPEC 11): the paper's GRN, which grows a body, or the direct
//! tree of modules seeds/003 compares it with. Breeding, the sim and the files hold a
//! [`Genotype`] and ask it to grow, mutate and drive its hinges.

use super::body_plan::BodyPlan;
use super::controller::{Controller, HingeDrive, Sinusoid};
use super::direct::{DirectGenome, Laid, mutate_direct};
use super::genome::Genome;
use super::growth::{ActionTable, DevParams, Growth, GrowthError, Organism, develop};
use super::mutation::{MutationRate, mutate};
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

/// A genome of either encoding.
#[derive(Clone, Debug, PartialEq)]
pub enum Genotype {
    Grn(Genome),
    Direct(DirectGenome),
}

/// What a genotype's development recorded: the GRN's growth log, or the blocks each node of a
/// direct genome laid. Growth replay steps through either.
#[derive(Clone, Debug, PartialEq)]
pub enum GrowthLog {
    Grn(Growth),
    Direct { params: DevParams, laid: Laid },
}

impl Genotype {
    /// A random genome of `encoding` (SPEC 3 or SPEC 11).
    pub fn random(encoding: Encoding, rng: &mut impl Rng) -> Genotype {
        match encoding {
            Encoding::Grn => Genotype::Grn(Genome::random(rng)),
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
    pub fn grn(&self) -> Option<&Genome> {
        match self {
            Genotype::Grn(g) => Some(g),
            Genotype::Direct(_) => None,
        }
    }

    /// Its development with `params` and the body it grows.
    pub fn grow(&self, params: DevParams) -> (GrowthLog, BodyPlan) {
        match self {
            Genotype::Grn(g) => {
                let (growth, organism) = develop(g, params);
                (GrowthLog::Grn(growth), organism.body_plan())
            }
            Genotype::Direct(d) => {
                let (plan, laid) = d.develop(params.max_modules);
                (GrowthLog::Direct { params, laid }, plan)
            }
        }
    }

    /// The body plan alone.
    pub fn body_plan(&self, params: DevParams) -> BodyPlan {
        self.grow(params).1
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
        match self {
            Genotype::Grn(_) => chosen,
            Genotype::Direct(_) => Controller::Sine,
        }
    }

    /// FNV-1a over every gene's bits (see [`Genome::fingerprint`]).
    pub fn fingerprint(&self) -> u64 {
        match self {
            Genotype::Grn(g) => g.fingerprint(),
            Genotype::Direct(d) => d.fingerprint(),
        }
    }

    /// The drive of every hinge, in body-plan order, of the robot grown as `grown`.
    pub fn drives(&self, chosen: Controller, grown: &GrowthLog) -> Vec<HingeDrive> {
        match (self, grown) {
            (Genotype::Grn(g), GrowthLog::Grn(growth)) => HingeDrive::grown(chosen, g, growth),
            (Genotype::Direct(d), GrowthLog::Direct { laid, .. }) => d
                .sinusoids(laid)
                .into_iter()
                .map(|(amplitude_rad, phase_rad)| {
                    HingeDrive::Sine(Sinusoid {
                        amplitude_rad,
                        phase_rad,
                    })
                })
                .collect(),
            _ => panic!("a growth of another genotype"),
        }
    }
}

impl GrowthLog {
    pub fn params(&self) -> DevParams {
        match self {
            GrowthLog::Grn(g) => g.params,
            GrowthLog::Direct { params, .. } => *params,
        }
    }

    /// How many steps growth replay has: development steps, or expressed modules after the
    /// root.
    pub fn steps(&self) -> usize {
        match self {
            GrowthLog::Grn(g) => g.steps.len(),
            GrowthLog::Direct { laid, .. } => laid.blocks.iter().skip(1).filter(|b| !b.is_empty()).count(),
        }
    }

    /// The organism after `k` replay steps of the body `plan` this grew: the GRN's log
    /// replayed, or the root and the first `k` expressed modules.
    pub fn organism_at(&self, plan: &BodyPlan, k: usize) -> Result<Organism, GrowthError> {
        match self {
            GrowthLog::Grn(g) => g.organism_at(k),
            GrowthLog::Direct { laid, .. } => {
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
            GrowthLog::Grn(g) => g.action_table(),
            GrowthLog::Direct { laid, .. } => {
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
            GrowthLog::Grn(_) => (0..columns).map(|s| format!("s{s}")).collect(),
            GrowthLog::Direct { .. } => vec!["node".into(), "module".into()],
        }
    }

    /// The GRN's growth log, if that is what this is.
    pub fn growth(&self) -> Option<&Growth> {
        match self {
            GrowthLog::Grn(g) => Some(g),
            GrowthLog::Direct { .. } => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::seeded_rng;

    #[test]
    fn a_direct_robot_drives_each_expressed_servo_with_its_own_sinusoid() {
        let g = Genotype::random(Encoding::Direct, &mut seeded_rng(3));
        let (grown, plan) = g.grow(DevParams::default());
        let drives = g.drives(Controller::Oscillator, &grown);
        assert_eq!(drives.len(), plan.hinges().len());
        assert!(drives.iter().all(|d| matches!(d, HingeDrive::Sine(_))));
        assert_eq!(g.controller(Controller::Grn), Controller::Sine);
    }

    #[test]
    fn a_direct_replay_lays_one_module_a_step() {
        let g = Genotype::random(Encoding::Direct, &mut seeded_rng(8));
        let Genotype::Direct(d) = &g else { unreachable!() };
        let (grown, plan) = g.grow(DevParams::default());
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
