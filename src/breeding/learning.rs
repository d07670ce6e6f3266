//! Learning a gait for one body (SPEC 14) as plain data: what it is asked for (its plan) and
//! what a session keeps of it. The runs layer carries a plan out.

use super::search::{DROPS_DEFAULT, Fitness, POPULATION_RANGE, PlanError, SearchPlan};
use crate::model::{Gait, Task};
use serde::{Deserialize, Serialize};

/// The most evaluations one learning may be asked for.
pub const LEARN_EVALUATIONS_MAX: u64 = 1_000_000;

/// What a learning is asked for: about `evaluations` samples (whole CMA-ES generations), each
/// run `seconds` on `drops` drops, its draws from `seed`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LearnPlan {
    pub evaluations: u64,
    pub seconds: f64,
    pub drops: u32,
    pub seed: u64,
}

impl Default for LearnPlan {
    /// The study's: 300 evaluations of 20 s on the default drops.
    fn default() -> Self {
        LearnPlan {
            evaluations: 300,
            seconds: 20.0,
            drops: DROPS_DEFAULT,
            seed: 1,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LearnPlanError {
    #[error("a learning makes 1..={LEARN_EVALUATIONS_MAX} evaluations, not {0}")]
    Evaluations(u64),
    #[error(transparent)]
    Plan(#[from] PlanError),
    #[error("the robot has no actuated hinge, so there is no gait to learn")]
    NoHinges,
}

impl LearnPlan {
    /// How each sample is scored on `task`: a search's evaluation of one robot, for the
    /// task's own fitness.
    pub fn scoring(&self, task: Task) -> SearchPlan {
        SearchPlan {
            // Never read: each sample is one robot measured on its own.
            population: *POPULATION_RANGE.start(),
            generations: 0,
            seconds: self.seconds,
            fitness: Fitness::default_for(task),
            drops: self.drops,
        }
    }

    /// Within the ranges the command line and the window take, for a run about to start.
    pub fn validate_to_run(&self) -> Result<(), LearnPlanError> {
        if !(1..=LEARN_EVALUATIONS_MAX).contains(&self.evaluations) {
            return Err(LearnPlanError::Evaluations(self.evaluations));
        }
        self.scoring(Task::Flat).validate_to_run()?;
        Ok(())
    }

    /// CMA-ES generations of `lambda` samples that make at least its evaluations.
    pub fn generations(&self, lambda: usize) -> u64 {
        self.evaluations.div_ceil(lambda.max(1) as u64)
    }
}

/// A learning's result as the session and the cards keep it: the gait, and the distance of
/// the body before (as its controller drove it) and after, both measured at the confirming
/// effort.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LearnRecord {
    pub plan: LearnPlan,
    pub gait: Gait,
    pub before_m: f64,
    pub after_m: f64,
    pub evaluations: u64,
}

impl LearnRecord {
    /// "0.42 -> 1.31 m, 300 tries of 20 s on 3 drops" (the window's font has no arrow).
    pub fn summary(&self) -> String {
        let drops = if self.plan.drops == 1 { "drop" } else { "drops" };
        format!(
            "{:.2} -> {:.2} m, {} tries of {} s on {} {drops}",
            self.before_m, self.after_m, self.evaluations, self.plan.seconds, self.plan.drops
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plan_out_of_range_is_refused_naming_what() {
        let ok = LearnPlan::default();
        assert_eq!(ok.validate_to_run(), Ok(()));
        let none = LearnPlan { evaluations: 0, ..ok };
        assert_eq!(none.validate_to_run(), Err(LearnPlanError::Evaluations(0)));
        let short = LearnPlan { seconds: 4.0, ..ok };
        assert!(
            short
                .validate_to_run()
                .unwrap_err()
                .to_string()
                .contains("settle")
        );
        let drops = LearnPlan { drops: 0, ..ok };
        assert!(drops.validate_to_run().unwrap_err().to_string().contains("drops"));
        assert_eq!(ok.generations(10), 30);
        assert_eq!(
            LearnPlan {
                evaluations: 61,
                ..ok
            }
            .generations(9),
            7
        );
    }
}
