//! Batch work on top of the sim, without a window: generations run by rule (`headless`) and
//! its folder, locomotion trials, the solver effort each robot needs, statistics of random genomes, the
//! hinges' targets without physics, automated evolution, its runs' folders and the comparison of its runs, and
//! the rows they report.

pub mod compare;
pub mod control;
pub mod effort;
pub mod headless;
pub mod headless_folder;
pub mod learn_folder;
pub mod learning;
pub mod rows;
pub mod run_folder;
pub mod search;
pub mod stats;
pub mod trial;
