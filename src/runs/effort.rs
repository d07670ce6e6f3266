//! `watchmaker effort`: what each robot of a generation needs from the solver. Every robot
//! runs alone in its world (as in the arena) once per candidate of solver passes x sweeps,
//! with impulse joints and as a multibody, and the table gives the wall time of its world and
//! how well its joints held: the evidence behind `SolverEffort::ByRobot`.

use crate::breeding::{Population, Settings};
use crate::files::{self, FileError};
use crate::sim::arena::Robot;
use crate::sim::monitor::{RobotMeasure, measured_robots};
use crate::sim::physics::{Solver, SolverEffort, steps_in};
use crate::sim::{headless_app_on, run_steps};
use serde::Serialize;
use std::path::Path;
use std::time::Instant;

/// Solver passes x Gauss-Seidel sweeps tried with impulse joints, cheapest first, then with
/// the joints as a multibody.
pub const CANDIDATES: [Solver; 13] = [
    Solver::impulse(4, 1),
    Solver::impulse(8, 1),
    Solver::impulse(8, 2),
    Solver::impulse(8, 4),
    Solver::impulse(16, 2),
    Solver::impulse(8, 8),
    Solver::impulse(16, 8),
    Solver::impulse(12, 12),
    Solver::impulse(16, 16),
    Solver::impulse(32, 8),
    Solver::multibody(4, 1),
    Solver::multibody(8, 1),
    Solver::multibody(8, 4),
];

#[derive(Clone, Debug, Serialize)]
pub struct EffortRow {
    /// 1..=9.
    pub robot: usize,
    pub blocks: usize,
    pub segments: usize,
    /// Merged collision boxes (against one collider per block or half-block before).
    pub boxes: usize,
    pub joints: usize,
    pub passes: usize,
    pub sweeps: usize,
    pub multibody: bool,
    /// Wall time of the run, milliseconds (this build, this machine).
    pub wall_ms: f64,
    pub worst_stop_excess_rad: f32,
    pub widest_anchor_gap_m: f32,
    pub unstable: bool,
}

/// Generation 0 of `seed`, or with `genome` adopted as Load adopts it.
pub fn population(seed: u64, genome: Option<&Path>) -> Result<Population, FileError> {
    let mut population = Population::random(Settings {
        seed,
        ..Settings::default()
    });
    if let Some(path) = genome {
        let saved = files::load(path)?;
        let params = saved.params();
        population.adopt(saved.genome, params, path.display().to_string());
    }
    Ok(population)
}

/// Runs every robot of `population` alone for `seconds` with each candidate.
pub fn measure(population: &Population, seconds: f64) -> Vec<EffortRow> {
    let steps = steps_in(seconds);
    let mut rows = Vec::new();
    for (slot, robot) in population.robots().iter().enumerate() {
        for solver in CANDIDATES {
            let alone = Population::from_individuals(population.settings, vec![robot.clone()]);
            let mut app = headless_app_on(alone, 1);
            app.insert_resource(SolverEffort::Fixed(solver));
            let start = Instant::now();
            run_steps(&mut app, steps);
            let wall_ms = start.elapsed().as_secs_f64() * 1e3;
            let measured = measured_robots(app.world_mut());
            let (r, m): (&Robot, &RobotMeasure) = measured[0];
            rows.push(EffortRow {
                robot: slot + 1,
                blocks: robot.body_plan.blocks.len(),
                segments: r.assembly.segments.len(),
                boxes: r
                    .assembly
                    .segments
                    .iter()
                    .map(|s| s.collision_boxes().len())
                    .sum(),
                joints: r.assembly.joints.len(),
                passes: solver.passes,
                sweeps: solver.sweeps,
                multibody: solver.multibody,
                wall_ms,
                worst_stop_excess_rad: m.worst_stop_excess_rad(),
                widest_anchor_gap_m: m.widest_anchor_gap_m,
                unstable: m.unstable(),
            });
        }
    }
    rows
}
