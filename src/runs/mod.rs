//! Batch work on top of the sim, without a window: generations run by rule (`headless`),
//! locomotion trials, the solver effort each robot needs, statistics of random genomes, the
//! hinges' targets without physics, and the rows they report.

pub mod control;
pub mod effort;
pub mod headless;
pub mod rows;
pub mod stats;
pub mod trial;
