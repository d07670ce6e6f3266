//! The blind watchmaker's draws (SPEC 7): generation 0 from a seed, offspring of a chosen
//! parent, and the viability filter that redraws trivial robots. Each of the nine slots has
//! its own ChaCha stream of the generation's seed, so one slot's redraws never shift another's.

use super::body_plan::BodyPlan;
use super::genome::Genome;
use super::growth::{DevParams, Growth, develop};
use super::mutation::{MutationRate, mutate};
use super::slot_rng;
use serde::{Deserialize, Serialize};

/// Robots in one generation: the 3 x 3 grid of the paper.
pub const GENERATION_SIZE: usize = 9;
/// Draws per slot before the last one is kept and marked non-viable.
pub const MAX_DRAWS: u32 = 200;

/// Minimums a robot must reach to be kept; 0 turns a check off.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Viability {
    pub min_blocks: usize,
    /// Counted over actuated hinges (a hinge that touches at least one motor).
    pub min_hinges: usize,
}

impl Default for Viability {
    fn default() -> Self {
        Viability {
            min_blocks: 4,
            min_hinges: 1,
        }
    }
}

impl Viability {
    pub const OFF: Viability = Viability {
        min_blocks: 0,
        min_hinges: 0,
    };

    pub fn accepts(&self, plan: &BodyPlan) -> bool {
        plan.blocks.len() >= self.min_blocks && plan.actuated_hinges() >= self.min_hinges
    }
}

/// One robot of a generation: its genome, its growth and what it grew into.
#[derive(Clone, Debug, PartialEq)]
pub struct Individual {
    pub genome: Genome,
    pub growth: Growth,
    pub body_plan: BodyPlan,
    /// How many genomes were drawn for this slot (1 when the first one was viable).
    pub draws: u32,
    /// False when all [`MAX_DRAWS`] draws failed the filter and the last was kept.
    pub viable: bool,
}

impl Individual {
    /// Develops a genome as it is, with no filter (a loaded genome, say).
    pub fn grow(genome: Genome, params: DevParams) -> Self {
        let (growth, organism) = develop(&genome, params);
        Individual {
            body_plan: organism.body_plan(),
            genome,
            growth,
            draws: 1,
            viable: true,
        }
    }
}

/// Draws genomes until one passes `viability` or [`MAX_DRAWS`] are spent.
pub fn draw_until_viable(
    mut draw: impl FnMut() -> Genome,
    params: DevParams,
    viability: Viability,
) -> Individual {
    let mut draws = 0;
    loop {
        draws += 1;
        let mut individual = Individual::grow(draw(), params);
        individual.draws = draws;
        individual.viable = viability.accepts(&individual.body_plan);
        if individual.viable || draws == MAX_DRAWS {
            return individual;
        }
    }
}

/// Generation 0: nine random genomes, slot k drawn from stream k of `seed`.
pub fn random_generation(seed: u64, params: DevParams, viability: Viability) -> Vec<Individual> {
    (0..GENERATION_SIZE)
        .map(|slot| {
            let mut rng = slot_rng(seed, slot);
            draw_until_viable(|| Genome::random(&mut rng), params, viability)
        })
        .collect()
}

/// Nine viable mutants of `parent`, slot k drawn from stream k of `seed`.
pub fn offspring(
    parent: &Genome,
    rate: MutationRate,
    seed: u64,
    params: DevParams,
    viability: Viability,
) -> Vec<Individual> {
    (0..GENERATION_SIZE)
        .map(|slot| {
            let mut rng = slot_rng(seed, slot);
            draw_until_viable(|| mutate(parent, rate, &mut rng), params, viability)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::mutation::MutationRate;

    #[test]
    fn generation_zero_is_viable_and_reproducible() {
        let params = DevParams::default();
        let a = random_generation(1, params, Viability::default());
        assert_eq!(a.len(), GENERATION_SIZE);
        for r in &a {
            assert!(r.viable);
            assert!(r.body_plan.blocks.len() >= 4 && r.body_plan.actuated_hinges() >= 1);
            assert!((1..=MAX_DRAWS).contains(&r.draws));
        }
        assert_eq!(a, random_generation(1, params, Viability::default()));
        assert_ne!(a[0].genome, a[1].genome, "slots draw from different streams");
    }

    #[test]
    fn with_the_filter_off_every_slot_takes_one_draw() {
        let g = random_generation(3, DevParams::default(), Viability::OFF);
        assert!(g.iter().all(|r| r.draws == 1 && r.viable));
    }

    #[test]
    fn an_impossible_filter_keeps_the_last_draw_and_marks_it() {
        let impossible = Viability {
            min_blocks: 100_000,
            min_hinges: 0,
        };
        let r = draw_until_viable(
            || Genome::random(&mut crate::model::seeded_rng(5)),
            DevParams::default(),
            impossible,
        );
        assert_eq!(r.draws, MAX_DRAWS);
        assert!(!r.viable);
    }

    #[test]
    fn offspring_are_viable_mutants_of_the_parent() {
        let params = DevParams::default();
        let parent = random_generation(2, params, Viability::default())
            .remove(4)
            .genome;
        let kids = offspring(&parent, MutationRate::default(), 77, params, Viability::default());
        assert_eq!(kids.len(), GENERATION_SIZE);
        assert!(kids.iter().all(|k| k.genome != parent && k.viable));
    }
}
