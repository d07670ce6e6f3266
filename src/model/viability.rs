//! The blind watchmaker's draws (SPEC 7): generation 0 from a seed, offspring of a chosen
//! parent, and the viability filter that redraws trivial robots and, with distinct bodies
//! on, robots whose body plan repeats their parent's or an earlier sibling's. Each of the
//! nine slots has its own ChaCha stream of the generation's seed, so one slot's redraws never
//! shift another's draws (though they decide which bodies a later slot must differ from).

use super::body::{BodyPlan, Shape};
use super::control::{Controller, Gait, HingeDrive, moving};
use super::genotype::{Developed, Encoding, Genotype};
use super::params::{DevParams, MutationRate};
use super::rng::slot_rng;
use serde::{Deserialize, Serialize};

/// Robots in one generation: the 3 x 3 grid of the paper.
pub const GENERATION_SIZE: usize = 9;
/// Draws per slot before the last one is kept and marked non-viable.
pub const MAX_DRAWS: u32 = 200;
/// The largest minimum a setting may ask for: the most blocks the largest parameters can
/// grow (each of at most 200 stem cells adds at most two cells in each of at most 200 steps).
pub const MAX_MINIMUM: usize = 1 + 2 * 200 * 200;

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ViabilityError {
    #[error("{field} = {value} is outside 0..={MAX_MINIMUM}")]
    Range { field: &'static str, value: usize },
    #[error("max_lines = {0} is outside 0..={GENERATION_SIZE}")]
    Lines(usize),
}

/// Minimums a robot must reach to be kept (0 turns a check off), and whether its body must
/// differ from its parent's and its earlier siblings'.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(from = "ViabilityFields")]
pub struct Viability {
    pub min_blocks: usize,
    /// Counted over actuated hinges (a hinge that touches at least one motor).
    pub min_hinges: usize,
    pub distinct_bodies: bool,
    /// Counted over actuated hinges whose target moves (SPEC 9.2).
    pub min_moving_hinges: usize,
    /// A maximum, not a minimum (0: none): the body's modules as SPEC 11 counts them, a noop
    /// block or a hinge, so that GRN bodies can be held to a direct genome's size.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub max_modules: usize,
    /// At most this many of a generation's nine may be lines (bodies one block wide);
    /// [`GENERATION_SIZE`], the default, is no limit.
    #[serde(default = "no_line_limit", skip_serializing_if = "is_no_line_limit")]
    pub max_lines: usize,
}

fn no_line_limit() -> usize {
    GENERATION_SIZE
}

fn is_no_line_limit(k: &usize) -> bool {
    *k == GENERATION_SIZE
}

pub(crate) fn is_zero(n: &usize) -> bool {
    *n == 0
}

/// A viability as files spell it; fields added later may be missing.
#[derive(Deserialize)]
struct ViabilityFields {
    min_blocks: usize,
    min_hinges: usize,
    #[serde(default = "distinct_by_default")]
    distinct_bodies: bool,
    #[serde(default, deserialize_with = "present")]
    min_moving_hinges: Option<usize>,
    #[serde(default)]
    max_modules: usize,
    #[serde(default = "no_line_limit")]
    max_lines: usize,
}

/// A number that is there (RON would otherwise want `Some(1)` for an option).
fn present<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<usize>, D::Error> {
    usize::deserialize(d).map(Some)
}

fn distinct_by_default() -> bool {
    true
}

impl From<ViabilityFields> for Viability {
    fn from(f: ViabilityFields) -> Viability {
        Viability {
            min_blocks: f.min_blocks,
            min_hinges: f.min_hinges,
            distinct_bodies: f.distinct_bodies,
            min_moving_hinges: f
                .min_moving_hinges
                .unwrap_or(Viability::moving_by_default(f.min_hinges)),
            max_modules: f.max_modules,
            max_lines: f.max_lines,
        }
    }
}

impl Default for Viability {
    fn default() -> Self {
        Viability {
            min_blocks: 4,
            min_hinges: 1,
            distinct_bodies: true,
            min_moving_hinges: 1,
            max_modules: 0,
            max_lines: GENERATION_SIZE,
        }
    }
}

impl Viability {
    pub const OFF: Viability = Viability {
        min_blocks: 0,
        min_hinges: 0,
        distinct_bodies: false,
        min_moving_hinges: 0,
        max_modules: 0,
        max_lines: GENERATION_SIZE,
    };

    /// The moving-hinge minimum when none is given: 1, or 0 when actuated hinges are not
    /// asked for either, so that under the oscillator (where every actuated hinge moves) a
    /// lineage draws exactly as before the minimum existed.
    pub fn moving_by_default(min_hinges: usize) -> usize {
        min_hinges.min(1)
    }

    /// Every minimum within what a body can reach.
    pub fn validate(&self) -> Result<(), ViabilityError> {
        let minimums = [
            ("min_blocks", self.min_blocks),
            ("min_hinges", self.min_hinges),
            ("min_moving_hinges", self.min_moving_hinges),
            ("max_modules", self.max_modules),
        ];
        if let Some((field, value)) = minimums.into_iter().find(|&(_, v)| v > MAX_MINIMUM) {
            return Err(ViabilityError::Range { field, value });
        }
        if self.max_lines > GENERATION_SIZE {
            return Err(ViabilityError::Lines(self.max_lines));
        }
        Ok(())
    }

    /// The body's own minimums (blocks, actuated hinges) and its maximum of modules.
    pub fn accepts(&self, plan: &BodyPlan) -> bool {
        plan.blocks.len() >= self.min_blocks
            && plan.actuated_hinges() >= self.min_hinges
            && (self.max_modules == 0 || plan.modules() <= self.max_modules)
    }

    /// The body's minimums and the moving hinges under `controller` (worked out from the
    /// targets alone, and only when a minimum asks for them).
    pub fn accepts_robot(&self, robot: &Individual, controller: Controller) -> bool {
        self.accepts(&robot.body_plan)
            && (self.min_moving_hinges == 0 || robot.moving_hinges(controller) >= self.min_moving_hinges)
    }
}

/// How the robots of a generation are grown, driven and judged.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Nursery {
    pub params: DevParams,
    pub viability: Viability,
    pub controller: Controller,
    /// What generation 0 is drawn as; mutants keep their parent's.
    pub encoding: Encoding,
}

/// One robot of a generation: its genome with its development, and what it grew into.
#[derive(Clone, Debug, PartialEq)]
pub struct Individual {
    pub genome: Developed,
    pub body_plan: BodyPlan,
    /// How many genomes were drawn for this slot (1 when the first one was viable).
    pub draws: u32,
    /// False when all [`MAX_DRAWS`] draws failed the filter and the last was kept.
    pub viable: bool,
    /// Set when the draw that was kept has the body of its parent or of an earlier robot.
    pub same_body_as: Option<SameBodyAs>,
    /// A gait learned for this body (SPEC 14): it drives the hinges whatever the lineage's
    /// controller. Mutants are drawn from the genome alone, so they have none.
    pub gait: Option<Gait>,
}

/// Whose body plan a robot repeats.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SameBodyAs {
    Parent,
    /// Robot `slot` (0-based) of the same generation.
    Robot(usize),
}

impl Individual {
    /// Develops a genome as it is, with no filter (a loaded genome, say).
    pub fn grow(genome: Genotype, params: DevParams) -> Self {
        let (genome, body_plan) = genome.develop(params);
        Individual {
            body_plan,
            genome,
            draws: 1,
            viable: true,
            same_body_as: None,
            gait: None,
        }
    }

    /// The same robot driven by `gait`.
    pub fn with_gait(self, gait: Option<Gait>) -> Self {
        Individual { gait, ..self }
    }

    /// Its actuated hinges (those a motor touches), by number in birth order: the hinges a
    /// gait drives.
    pub fn actuated(&self) -> Vec<usize> {
        let motors = self.body_plan.motors_per_hinge();
        motors
            .iter()
            .enumerate()
            .filter(|(_, m)| **m > 0)
            .map(|(h, _)| h)
            .collect()
    }

    /// Actuated hinges whose target moves under `controller` (SPEC 9.2); under the oscillator
    /// every actuated hinge moves.
    pub fn moving_hinges(&self, controller: Controller) -> usize {
        let actuated = self.body_plan.motors_per_hinge().into_iter().map(|m| m > 0);
        if self.gait.is_none() && self.genome.controller(controller) == Controller::Oscillator {
            return actuated.filter(|&a| a).count();
        }
        actuated
            .zip(moving(self.drives(controller)))
            .filter(|&(a, m)| a && m)
            .count()
    }

    /// The drive of each of its hinges (body-plan order) when `controller` is chosen: its
    /// gait's, if it has one.
    pub fn drives(&self, controller: Controller) -> Vec<HingeDrive> {
        self.genome
            .drives_with(controller, &self.body_plan, self.gait.as_ref())
    }
}

/// The bodies a new robot must not repeat: its parent's, then its earlier siblings'.
#[derive(Clone, Debug, Default)]
pub struct Taken {
    parent: Option<BodyPlan>,
    siblings: Vec<BodyPlan>,
}

impl Taken {
    pub fn with_parent(parent: &BodyPlan) -> Taken {
        Taken {
            parent: Some(parent.clone()),
            siblings: Vec::new(),
        }
    }

    /// Whose body `plan` repeats, if anyone's.
    pub fn find(&self, plan: &BodyPlan) -> Option<SameBodyAs> {
        if self.parent.as_ref() == Some(plan) {
            return Some(SameBodyAs::Parent);
        }
        self.siblings
            .iter()
            .position(|p| p == plan)
            .map(SameBodyAs::Robot)
    }

    /// The next robot of the generation, in slot order (so `SameBodyAs::Robot(k)` is slot k).
    pub fn push(&mut self, plan: &BodyPlan) {
        self.siblings.push(plan.clone());
    }

    /// How many of the generation's robots so far are lines.
    pub fn lines(&self) -> usize {
        self.siblings
            .iter()
            .filter(|p| Shape::of(p) == Shape::Line)
            .count()
    }
}

/// Draws genomes until one passes `viability` (and, with distinct bodies, repeats nobody in
/// `taken`) or [`MAX_DRAWS`] are spent; the kept robot's body joins `taken`.
pub fn draw_until_viable(
    mut draw: impl FnMut() -> Genotype,
    nursery: Nursery,
    taken: &mut Taken,
) -> Individual {
    let Nursery {
        params,
        viability,
        controller,
        ..
    } = nursery;
    let mut draws = 0;
    // Lines are refused once the generation holds as many as it may.
    let lines_full = viability.max_lines < GENERATION_SIZE && taken.lines() >= viability.max_lines;
    loop {
        draws += 1;
        let mut individual = Individual::grow(draw(), params);
        individual.draws = draws;
        individual.same_body_as = taken
            .find(&individual.body_plan)
            .filter(|_| viability.distinct_bodies);
        let line_refused = lines_full && Shape::of(&individual.body_plan) == Shape::Line;
        individual.viable = individual.same_body_as.is_none()
            && !line_refused
            && viability.accepts_robot(&individual, controller);
        if individual.viable || draws == MAX_DRAWS {
            taken.push(&individual.body_plan);
            return individual;
        }
    }
}

/// Generation 0: nine random genomes, slot k drawn from stream k of `seed`.
pub fn random_generation(seed: u64, nursery: Nursery) -> Vec<Individual> {
    let mut taken = Taken::default();
    (0..GENERATION_SIZE)
        .map(|slot| {
            let mut rng = slot_rng(seed, slot);
            let encoding = nursery.encoding;
            draw_until_viable(|| Genotype::random(encoding, &mut rng), nursery, &mut taken)
        })
        .collect()
}

/// Nine viable mutants of `parent`, slot k drawn from stream k of `seed`.
pub fn offspring(parent: &Individual, rate: MutationRate, seed: u64, nursery: Nursery) -> Vec<Individual> {
    let mut taken = Taken::with_parent(&parent.body_plan);
    mutants(&parent.genome.genotype(), (rate, seed), nursery, &mut taken, 0)
}

/// Viable mutants of `parent` for slots `first..9`, slot k drawn from stream k of `seed`,
/// each differing (with distinct bodies on) from what `taken` holds and from each other.
pub fn mutants(
    parent: &Genotype,
    (rate, seed): (MutationRate, u64),
    nursery: Nursery,
    taken: &mut Taken,
    first: usize,
) -> Vec<Individual> {
    (first..GENERATION_SIZE)
        .map(|slot| {
            let mut rng = slot_rng(seed, slot);
            draw_until_viable(|| parent.mutate(rate, nursery.params, &mut rng), nursery, taken)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::params::MutationRate;

    fn with(viability: Viability) -> Nursery {
        Nursery {
            viability,
            ..Nursery::default()
        }
    }

    fn off() -> Nursery {
        with(Viability::OFF)
    }

    #[test]
    fn a_file_without_the_moving_minimum_draws_as_before_it() {
        let read = |json: &str| serde_json::from_str::<Viability>(json).unwrap();
        let v = read(r#"{"min_blocks": 4, "min_hinges": 0}"#);
        assert_eq!(
            (v.min_moving_hinges, v.distinct_bodies),
            (0, true),
            "hingeless robots stay allowed"
        );
        assert_eq!(read(r#"{"min_blocks": 4, "min_hinges": 3}"#).min_moving_hinges, 1);
        assert_eq!(
            read(r#"{"min_blocks": 4, "min_hinges": 0, "min_moving_hinges": 2}"#).min_moving_hinges,
            2
        );
        let before = Viability {
            min_hinges: 0,
            min_moving_hinges: 0,
            ..Viability::default()
        };
        assert_eq!(v, before);
    }

    #[test]
    fn a_grn_generation_has_a_moving_hinge_in_every_robot_and_the_oscillator_draws_as_before() {
        let grn = Nursery {
            controller: Controller::Grn,
            ..Nursery::default()
        };
        let g = random_generation(1, grn);
        assert!(
            g.iter()
                .all(|r| r.viable && r.moving_hinges(Controller::Grn) >= 1)
        );
        let oscillator = random_generation(1, Nursery::default());
        let no_moving_minimum = Nursery {
            viability: Viability {
                min_moving_hinges: 0,
                ..Viability::default()
            },
            ..Nursery::default()
        };
        assert_eq!(oscillator, random_generation(1, no_moving_minimum));
        assert!(g.iter().map(|r| r.draws).sum::<u32>() > oscillator.iter().map(|r| r.draws).sum::<u32>());
    }

    #[test]
    fn generation_zero_is_viable_and_reproducible() {
        let params = DevParams::default();
        let a = random_generation(
            1,
            Nursery {
                params,
                ..Nursery::default()
            },
        );
        assert_eq!(a.len(), GENERATION_SIZE);
        for r in &a {
            assert!(r.viable);
            assert!(r.body_plan.blocks.len() >= 4 && r.body_plan.actuated_hinges() >= 1);
            assert!((1..=MAX_DRAWS).contains(&r.draws));
        }
        assert_eq!(
            a,
            random_generation(
                1,
                Nursery {
                    params,
                    ..Nursery::default()
                }
            )
        );
        assert_ne!(a[0].genome, a[1].genome, "slots draw from different streams");
    }

    #[test]
    fn with_the_filter_off_every_slot_takes_one_draw() {
        let g = random_generation(3, off());
        assert!(g.iter().all(|r| r.draws == 1 && r.viable));
    }

    #[test]
    fn an_impossible_filter_keeps_the_last_draw_and_marks_it() {
        let impossible = Viability {
            min_blocks: 100_000,
            ..Viability::OFF
        };
        let r = draw_until_viable(
            || Genotype::random(Encoding::Grn, &mut crate::model::rng::seeded_rng(5)),
            with(impossible),
            &mut Taken::default(),
        );
        assert_eq!(r.draws, MAX_DRAWS);
        assert!(!r.viable);
    }

    #[test]
    fn offspring_are_viable_mutants_of_the_parent() {
        let parent = random_generation(2, Nursery::default()).remove(4);
        let kids = offspring(&parent, MutationRate::default(), 77, Nursery::default());
        assert_eq!(kids.len(), GENERATION_SIZE);
        assert!(kids.iter().all(|k| k.genome != parent.genome && k.viable));
        assert!(
            kids.iter().all(|k| k.body_plan != parent.body_plan),
            "distinct from the parent"
        );
    }

    #[test]
    fn generation_zero_of_seeds_1_to_4_has_nine_distinct_bodies() {
        for seed in 1..=4 {
            let g = random_generation(seed, Nursery::default());
            for (i, a) in g.iter().enumerate() {
                assert!(
                    a.viable && a.same_body_as.is_none(),
                    "seed {seed} robot {}",
                    i + 1
                );
                assert!(
                    g[..i].iter().all(|b| b.body_plan != a.body_plan),
                    "seed {seed} robot {}",
                    i + 1
                );
            }
        }
    }

    #[test]
    fn repeats_are_named_by_slot_and_the_parent_first() {
        let g = random_generation(1, Nursery::default());
        let mut taken = Taken::with_parent(&g[0].body_plan);
        // An adopted generation: slot 0 is the parent itself, then slot 1.
        taken.push(&g[0].body_plan);
        taken.push(&g[1].body_plan);
        assert_eq!(taken.find(&g[0].body_plan), Some(SameBodyAs::Parent));
        assert_eq!(taken.find(&g[1].body_plan), Some(SameBodyAs::Robot(1)));
        assert_eq!(taken.find(&g[2].body_plan), None);
    }

    #[test]
    fn a_repeat_kept_when_the_draws_run_out_says_whose_body_it_has() {
        // A genome that cannot change: every draw is the parent's body again.
        let parent = random_generation(1, Nursery::default()).remove(0);
        let mut taken = Taken::with_parent(&parent.body_plan);
        let viability = Viability::default();
        let draw = |viability, taken: &mut Taken| {
            draw_until_viable(|| parent.genome.genotype(), with(viability), taken)
        };
        let r = draw(viability, &mut taken);
        assert_eq!(
            (r.draws, r.viable, r.same_body_as),
            (MAX_DRAWS, false, Some(SameBodyAs::Parent))
        );
        let again = draw(viability, &mut taken);
        assert_eq!(
            again.same_body_as,
            Some(SameBodyAs::Parent),
            "the parent is named first"
        );
        let off = Viability {
            distinct_bodies: false,
            ..viability
        };
        let r = draw(off, &mut taken);
        assert_eq!(
            (r.draws, r.viable, r.same_body_as),
            (1, true, None),
            "off: as before"
        );
    }
}
