//! A locomotion trial: the current nine robots dropped afresh in a headless app of their
//! own and run for a set time as fast as the machine allows, then ranked by the measure
//! `headless --pick farthest` uses, landing upright or turned over. The window runs it on a
//! thread of its own, so its frames go on meanwhile.

use super::rows::RunRow;
use crate::breeding::Population;
use crate::breeding::farthest_first;
use crate::sim::arena::DropSide;
use crate::sim::monitor::measured_robots;
use crate::sim::physics::{PHYSICS_HZ, steps_in};
use crate::sim::{headless_app, run_steps_with};
use std::ops::RangeInclusive;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

/// Simulated seconds a trial runs unless told otherwise.
pub const DEFAULT_TRIAL_S: f64 = 30.0;
/// Shortest and longest trial the window offers.
pub const TRIAL_RANGE_S: RangeInclusive<f64> = 6.0..=600.0;

/// What one robot did in the trial.
#[derive(Clone, Debug)]
pub struct TrialRow {
    /// 0-based slot.
    pub slot: usize,
    pub run: RunRow,
}

/// A finished trial: the rows in ranking order, best first (`pick::farthest_first`).
#[derive(Clone, Debug)]
pub struct TrialResult {
    pub generation: u32,
    pub seconds: f64,
    pub side: DropSide,
    pub ranking: Vec<TrialRow>,
}

/// Runs `population`'s current generation from a fresh drop, landing `side` up, for
/// `seconds`, counting the steps done in `progress`.
pub fn run(population: Population, seconds: f64, side: DropSide, progress: Arc<AtomicU64>) -> TrialResult {
    let generation = population.generation();
    let steps = steps_in(seconds);
    let mut app = headless_app(population);
    app.insert_resource(side);
    run_steps_with(&mut app, steps, |step| progress.store(step, Ordering::Relaxed));
    // In slot order, so an index into `runs` is a slot.
    let runs: Vec<RunRow> = measured_robots(app.world_mut())
        .into_iter()
        .map(|(robot, m)| RunRow::of(robot, m))
        .collect();
    let ranking = farthest_first(&runs)
        .into_iter()
        .map(|slot| TrialRow {
            slot,
            run: runs[slot].clone(),
        })
        .collect();
    TrialResult {
        generation,
        seconds: steps as f64 / PHYSICS_HZ,
        side,
        ranking,
    }
}
