//! A locomotion trial: the current nine robots dropped afresh in a headless app of their
//! own and run for a set time as fast as the machine allows, then ranked by the measure
//! `headless --pick farthest` uses. The window runs it on a thread of its own, so its
//! frames go on meanwhile.

use crate::headless;
use crate::report::RunRow;
use crate::sim::measure::measured_robots;
use crate::sim::physics::PHYSICS_HZ;
use crate::sim::population::Population;
use crate::sim::{headless_app, oscillator::SimClock};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

/// Simulated seconds a trial runs unless told otherwise.
pub const DEFAULT_TRIAL_S: f64 = 30.0;
/// Shortest and longest trial the window offers.
pub const TRIAL_RANGE_S: (f64, f64) = (6.0, 600.0);

/// What one robot did in the trial.
#[derive(Clone, Debug)]
pub struct TrialRow {
    /// 0-based slot.
    pub slot: usize,
    pub run: RunRow,
}

/// A finished trial: the rows in ranking order, best first (`headless::farthest_first`).
#[derive(Clone, Debug)]
pub struct TrialResult {
    pub generation: u32,
    pub seconds: f64,
    pub ranking: Vec<TrialRow>,
}

/// Steps a trial of `seconds` takes.
pub fn steps(seconds: f64) -> u64 {
    (seconds * PHYSICS_HZ).round().max(1.0) as u64
}

/// Runs `population`'s current generation from a fresh drop for `seconds`, counting the
/// steps done in `progress`.
pub fn run(population: Population, seconds: f64, progress: Arc<AtomicU64>) -> TrialResult {
    let generation = population.generation();
    let steps = steps(seconds);
    let mut app = headless_app(population);
    app.update(); // spawns the generation
    while app.world().resource::<SimClock>().steps() < steps {
        app.update();
        progress.store(app.world().resource::<SimClock>().steps(), Ordering::Relaxed);
    }
    // In slot order, so an index into `runs` is a slot.
    let runs: Vec<RunRow> = measured_robots(app.world_mut())
        .into_iter()
        .map(|(robot, m)| RunRow::of(robot, m))
        .collect();
    let ranking = headless::farthest_first(&runs)
        .into_iter()
        .map(|slot| TrialRow {
            slot,
            run: runs[slot].clone(),
        })
        .collect();
    TrialResult {
        generation,
        seconds: steps as f64 / PHYSICS_HZ,
        ranking,
    }
}
