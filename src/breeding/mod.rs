//! Breeding as plain data, under the sim and without Bevy: the population of nine and its
//! lineage, the session's tree of generations, and the rules that pick a parent without a
//! person.

pub mod pick;
pub mod population;
pub mod search;
pub mod session;

pub use pick::{Performance, Pick};
pub use population::{Outsider, Population, Settings};
pub use search::{Fitness, SearchPlan, SearchRecord};
pub use session::{Grown, Origin, Session};
