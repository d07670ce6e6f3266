//! An automated run (SPEC 10) as plain data: what it is asked for (its plan) and what the
//! session keeps of it (the curve and the best nine distinct genomes, whole). The runs layer
//! carries a plan out; the session records the result as a generation.

use super::population::Outsider;
use crate::model::Task;
use serde::{Deserialize, Serialize};
use std::ops::RangeInclusive;

/// What a search selects for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Fitness {
    /// Horizontal distance of the centre of mass from t = 5 s to the end, the smallest of
    /// the plan's drops (each turned about the vertical, every second one solved twice as
    /// hard); 0 when the robot was unstable or its joints gave way in any of them. The
    /// leader's drops are measured again at four times the effort, and that measure stands.
    Distance,
    /// Mean distance to the 15 nearest in the space of the morphology measures.
    Novelty,
    /// As `Distance`, of the push arena's ball (SPEC 13): how far the robot pushed it.
    Push,
}

impl Fitness {
    pub const ALL: [Fitness; 3] = [Fitness::Distance, Fitness::Novelty, Fitness::Push];

    pub fn name(self) -> &'static str {
        match self {
            Fitness::Distance => "distance",
            Fitness::Novelty => "novelty",
            Fitness::Push => "push",
        }
    }

    /// What a search on `task` selects for unless told: the ball's distance on the push
    /// arena, the robot's everywhere else.
    pub fn default_for(task: Task) -> Fitness {
        match task.has_ball() {
            true => Fitness::Push,
            false => Fitness::Distance,
        }
    }

    /// Scored by running the robot and measuring how far something went (so its drops, its
    /// survival bar and its leader's confirmation apply), not by its body alone.
    pub fn is_run(self) -> bool {
        match self {
            Fitness::Distance | Fitness::Push => true,
            Fitness::Novelty => false,
        }
    }

    /// The fitnesses that `task` can score: push only where there is a ball.
    pub fn for_task(task: Task) -> impl Iterator<Item = Fitness> {
        Fitness::ALL
            .into_iter()
            .filter(move |f| *f != Fitness::Push || task.has_ball())
    }
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown fitness {0:?} (distance, novelty or push)")]
pub struct UnknownFitness(pub String);

impl std::str::FromStr for Fitness {
    type Err = UnknownFitness;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Fitness::ALL
            .into_iter()
            .find(|f| f.name() == s)
            .ok_or_else(|| UnknownFitness(s.to_string()))
    }
}

/// The shape of a search: mu = lambda = `population`, `generations` generations of children
/// after generation 0, `seconds` simulated per evaluation, a distance measured on `drops`
/// drops of the robot turned by a `drops`-th of a turn each (how they are solved is the
/// sim's business: `sim::Dropping`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SearchPlan {
    pub population: usize,
    pub generations: u32,
    pub seconds: f64,
    pub fitness: Fitness,
    /// Files written before drops were counted were scored on one.
    #[serde(default = "one_drop")]
    pub drops: u32,
}

fn one_drop() -> u32 {
    1
}

/// Drops a distance is measured on unless told: two turned, one of them solved twice as hard.
pub const DROPS_DEFAULT: u32 = 3;

/// The ranges a plan is held to (the command line's and the window's).
pub const POPULATION_RANGE: RangeInclusive<usize> = 2..=10_000;
pub const GENERATIONS_MAX: u32 = 100_000;
/// Seconds a recorded evaluation lasted; a new run's must also outlast the settle
/// ([`SearchPlan::validate_to_run`]).
pub const SECONDS_RANGE: RangeInclusive<f64> = 0.1..=3600.0;
pub const DROPS_RANGE: RangeInclusive<u32> = 1..=16;

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PlanError {
    #[error("a search's population must be {lo}..={hi}, not {0}", lo = *POPULATION_RANGE.start(), hi = *POPULATION_RANGE.end())]
    Population(usize),
    #[error("a search makes at most {GENERATIONS_MAX} generations, not {0}")]
    Generations(u32),
    #[error("a search's evaluations last {lo}..={hi} s, not {0}", lo = *SECONDS_RANGE.start(), hi = *SECONDS_RANGE.end())]
    /// The seconds as given (a float is not `Eq`, and this error is).
    Seconds(String),
    #[error("a search's evaluations must last more than the {settle} s settle, when the controller starts (every robot would score 0), not {0} s", settle = crate::model::SETTLE_S)]
    WithinSettle(String),
    #[error("a search's distance is measured on {lo}..={hi} drops, not {0}", lo = *DROPS_RANGE.start(), hi = *DROPS_RANGE.end())]
    Drops(u32),
    #[error("the push fitness scores the push task's ball, and the task is {0}")]
    PushWithoutBall(Task),
    #[error(
        "a search of population {population} makes {population} evaluations in its first generation alone, so {evaluations} evaluations cannot be run"
    )]
    Evaluations { evaluations: u64, population: usize },
}

impl SearchPlan {
    /// Drops each robot is run on: the plan's for a distance, one for a novelty (which
    /// needs no physics; its one drop gives the distance shown beside it).
    pub fn drops_run(&self) -> u32 {
        match self.fitness.is_run() {
            true => self.drops,
            false => 1,
        }
    }

    /// The generations of children that make about `evaluations` in all with generation 0
    /// (rounded up to whole generations); fewer than one generation is refused.
    pub fn generations_for(population: usize, evaluations: u64) -> Result<u32, PlanError> {
        let mu = population.max(1) as u64;
        if evaluations < mu {
            return Err(PlanError::Evaluations {
                evaluations,
                population,
            });
        }
        let children = (evaluations - mu).div_ceil(mu);
        u32::try_from(children).map_err(|_| PlanError::Generations(u32::MAX))
    }

    /// Evaluations in all, generation 0 included.
    pub fn evaluations(&self) -> u64 {
        self.population as u64 * (u64::from(self.generations) + 1)
    }

    pub fn validate(&self) -> Result<(), PlanError> {
        if !POPULATION_RANGE.contains(&self.population) {
            return Err(PlanError::Population(self.population));
        }
        if self.generations > GENERATIONS_MAX {
            return Err(PlanError::Generations(self.generations));
        }
        if !SECONDS_RANGE.contains(&self.seconds) {
            return Err(PlanError::Seconds(self.seconds.to_string()));
        }
        if !DROPS_RANGE.contains(&self.drops) {
            return Err(PlanError::Drops(self.drops));
        }
        Ok(())
    }

    /// The plan's fitness can be scored on `task`.
    pub fn validate_on(&self, task: Task) -> Result<(), PlanError> {
        match Fitness::for_task(task).any(|f| f == self.fitness) {
            true => Ok(()),
            false => Err(PlanError::PushWithoutBall(task)),
        }
    }

    /// As [`SearchPlan::validate`] (what a file may record), for a run about to start: its
    /// evaluations must also outlast the settle.
    pub fn validate_to_run(&self) -> Result<(), PlanError> {
        self.validate()?;
        if self.seconds <= crate::model::SETTLE_S {
            return Err(PlanError::WithinSettle(self.seconds.to_string()));
        }
        Ok(())
    }
}

/// The window's first plan: a few minutes in a dev build on two cores.
impl Default for SearchPlan {
    fn default() -> Self {
        SearchPlan {
            population: 9,
            generations: 10,
            seconds: 20.0,
            fitness: Fitness::Distance,
            drops: DROPS_DEFAULT,
        }
    }
}

/// The survivors' best and median fitness after a generation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CurvePoint {
    pub evaluations: u64,
    pub best: f64,
    pub median: f64,
}

/// A finished automated run as a session keeps it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SearchRecord {
    pub plan: SearchPlan,
    /// The run's seed (every draw of the run comes from it).
    pub seed: u64,
    pub curve: Vec<CurvePoint>,
    /// The best nine distinct bodies, best first.
    pub genomes: Vec<Outsider>,
}

impl SearchRecord {
    /// The best fitness found.
    pub fn best(&self) -> f64 {
        self.curve.last().map_or(0.0, |p| p.best)
    }

    /// "distance (smallest of 3 drops), 10 generations of 9, 20 s: best 0.412".
    pub fn summary(&self) -> String {
        let p = &self.plan;
        let unit = match p.fitness.is_run() {
            true => " m",
            false => "",
        };
        let drops = match p.drops_run() {
            1 => String::new(),
            n => format!(" (smallest of {n} drops)"),
        };
        format!(
            "{}{drops}, {} generations of {}, {} s: best {:.3}{unit}",
            p.fitness.name(),
            p.generations,
            p.population,
            p.seconds,
            self.best()
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plan_written_before_drops_were_counted_reads_as_one_drop() {
        let old = "(population: 9, generations: 10, seconds: 20.0, fitness: Distance)";
        let plan: SearchPlan = ron::from_str(old).unwrap();
        assert_eq!(plan.drops, 1);
        assert_eq!(plan.drops_run(), 1);
        let now = SearchPlan::default();
        assert_eq!(now.drops, DROPS_DEFAULT);
        let back: SearchPlan = ron::from_str(&ron::to_string(&now).unwrap()).unwrap();
        assert_eq!(back, now);
    }

    #[test]
    fn the_push_fitness_is_only_for_the_arena_with_a_ball_and_its_default_there() {
        let push = SearchPlan {
            fitness: Fitness::Push,
            ..SearchPlan::default()
        };
        assert_eq!(
            push.drops_run(),
            DROPS_DEFAULT,
            "a ball's distance is run on every drop"
        );
        assert_eq!(push.validate_on(Task::Push), Ok(()));
        for task in [Task::Flat, Task::Steps, Task::Rough { seed: 3 }] {
            assert_eq!(push.validate_on(task), Err(PlanError::PushWithoutBall(task)));
            assert_eq!(Fitness::default_for(task), Fitness::Distance);
            assert!(!Fitness::for_task(task).any(|f| f == Fitness::Push));
        }
        assert_eq!(Fitness::default_for(Task::Push), Fitness::Push);
        assert_eq!("push".parse::<Fitness>(), Ok(Fitness::Push));
        assert_eq!(
            SearchPlan::default().validate_on(Task::Push),
            Ok(()),
            "a walker may be bred there too"
        );
    }

    #[test]
    fn a_novelty_runs_one_drop_and_drops_out_of_range_are_refused() {
        let novelty = SearchPlan {
            fitness: Fitness::Novelty,
            ..SearchPlan::default()
        };
        assert_eq!(novelty.drops_run(), 1);
        for drops in [0, *DROPS_RANGE.end() + 1] {
            let plan = SearchPlan {
                drops,
                ..SearchPlan::default()
            };
            assert_eq!(plan.validate(), Err(PlanError::Drops(drops)));
        }
    }
}
