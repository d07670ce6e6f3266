//! Breeding as plain data, under the sim and without Bevy: the population of nine and its
//! lineage, the session's tree of generations, and the rules that pick a parent without a
//! person.

mod learning;
mod pick;
mod population;
mod search;
mod session;
mod tree;

pub use learning::{LEARN_EVALUATIONS_MAX, LearnPlan, LearnPlanError, LearnRecord};
pub use pick::{Performance, Pick, farthest_first, pick};
pub use population::{Outsider, Population, PopulationError, Settings, generation_seed};
pub use search::{
    CurvePoint, DROPS_DEFAULT, DROPS_RANGE, Fitness, POPULATION_RANGE, PlanError, SearchPlan, SearchRecord,
    UnknownFitness,
};
pub use session::{Grown, Origin, Session, SessionError, fingerprint};
pub use tree::{Row, row_text, rows};
