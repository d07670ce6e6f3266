//! `watchmaker effort`: what each robot needs from the solver. Every robot runs alone in its
//! world (as in the arena) once per candidate solver (passes x sweeps, impulse joints or a
//! multibody, warm-started joints, substeps), and the table gives the wall time of its world
//! and how well its joints held: the evidence behind the solver rule (`Solver::by_rule`). The robots are
//! generation 0 of a seed, a genome adopted as Load adopts it, or every generation of a
//! session (a bred lineage, robots that move and hit the ground).

use crate::breeding::{Population, Session, Settings};
use crate::files::{self, FileError, saved_genomes};
use crate::model::{Individual, Segmentation};
use crate::sim::arena::Robot;
use crate::sim::monitor::{RobotMeasure, measured_robots};
use crate::sim::physics::steps_in;
use crate::sim::solver::{Solver, SolverEffort};
use crate::sim::stepper::Escalated;
use crate::sim::{Dropping, alone_app, run_steps};
use rayon::prelude::*;
use serde::Serialize;
use std::path::Path;
use std::time::Instant;

/// The candidates tried unless others are named: passes x sweeps with impulse joints,
/// cheapest first, then with the joints as a multibody, then with the levers that hold the
/// stops, and the rule.
pub const CANDIDATES: [SolverEffort; 16] = [
    SolverEffort::Fixed(Solver::impulse(4, 1)),
    SolverEffort::Fixed(Solver::impulse(8, 1)),
    SolverEffort::Fixed(Solver::impulse(8, 2)),
    SolverEffort::Fixed(Solver::impulse(8, 4)),
    SolverEffort::Fixed(Solver::impulse(16, 2)),
    SolverEffort::Fixed(Solver::impulse(8, 8)),
    SolverEffort::Fixed(Solver::impulse(16, 8)),
    SolverEffort::Fixed(Solver::impulse(12, 12)),
    SolverEffort::Fixed(Solver::impulse(16, 16)),
    SolverEffort::Fixed(Solver::impulse(32, 8)),
    SolverEffort::Fixed(Solver::multibody(4, 1)),
    SolverEffort::Fixed(Solver::multibody(8, 1)),
    SolverEffort::Fixed(Solver::multibody(8, 4)),
    SolverEffort::Fixed(Solver::impulse(8, 8).speculative().correcting_at(30)),
    SolverEffort::Fixed(
        Solver::impulse(8, 6)
            .speculative()
            .correcting_at(30)
            .escalating_to(16, 16),
    ),
    SolverEffort::Rule,
];

/// A robot to measure: where it comes from, and the genome it grew from.
#[derive(Clone, Debug)]
pub struct Subject {
    /// Its generation's number (the session's node for a session).
    pub generation: u32,
    /// 0-based.
    pub slot: usize,
    pub individual: Individual,
    pub settings: Settings,
}

impl Subject {
    /// The joints its assembly has.
    pub fn joints(&self) -> usize {
        Segmentation::of(&self.individual.body_plan).joints.len()
    }
}

#[derive(Clone, Debug, Serialize)]
pub struct EffortRow {
    pub generation: u32,
    /// 1..=9.
    pub robot: usize,
    pub blocks: usize,
    pub segments: usize,
    /// Merged collision boxes.
    pub boxes: usize,
    pub joints: usize,
    /// How far the robot was turned about the vertical at its drop, degrees.
    pub turn_deg: f32,
    /// The candidate as `--solver` names it; for `rule`, the solver the rule chose.
    pub solver: String,
    pub rule: bool,
    pub passes: usize,
    pub sweeps: usize,
    pub multibody: bool,
    pub warmstart: bool,
    pub substeps: usize,
    pub speculative: bool,
    pub corrective_rad_s: u16,
    pub fast_rotation: bool,
    /// The escalation's passes x sweeps, if any, and the shares of steps taken at it and at
    /// twice it.
    pub escalation: Option<String>,
    pub escalated_share: f64,
    pub doubled_share: f64,
    /// Whether a step in which a joint gave way is taken again ([`Solver::redo`]), and the
    /// share of steps that were.
    pub redo: bool,
    pub redone_share: f64,
    /// Wall time of the run, milliseconds (this build, this machine).
    pub wall_ms: f64,
    pub worst_stop_excess_rad: f32,
    pub widest_anchor_gap_m: f32,
    pub widest_axis_error_rad: f32,
    pub unstable: bool,
    /// Horizontal distance of the centre of mass from t = 5 s to the end: a distance run's
    /// fitness, as `evolve` scores it.
    pub displacement_m: f32,
    /// The same of the push arena's ball: a push run's fitness (the push task only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ball_displacement_m: Option<f32>,
}

/// Generation 0 of `seed`, or with `genome` adopted as Load adopts it.
pub fn population(seed: u64, genome: Option<&Path>) -> Result<Population, FileError> {
    let mut population = Population::random(Settings {
        seed,
        ..Settings::default()
    });
    if let Some(path) = genome {
        // With the file's own parameters and controller, as Load adopts it.
        let outsider = saved_genomes::outsider(files::load(path)?, path);
        population.adopt_outsider(outsider);
    }
    Ok(population)
}

/// The robots of `population`'s current generation.
pub fn subjects(population: &Population) -> Vec<Subject> {
    population
        .robots()
        .iter()
        .enumerate()
        .map(|(slot, individual)| Subject {
            generation: population.generation(),
            slot,
            individual: individual.clone(),
            settings: population.settings,
        })
        .collect()
}

/// Every robot of every generation of the session in `path`, regrown.
pub fn session_subjects(path: &Path) -> Result<Vec<Subject>, EffortError> {
    let session: Session = files::load_session(path)?;
    let mut all = Vec::new();
    for node in 0..session.nodes.len() {
        let population = session
            .regrow(node)
            .map_err(|e| EffortError::Regrow(path.display().to_string(), e))?;
        all.extend(subjects(&population));
    }
    Ok(all)
}

#[derive(Debug, thiserror::Error)]
pub enum EffortError {
    #[error(transparent)]
    File(#[from] FileError),
    #[error("{0}: {1}")]
    Regrow(String, crate::breeding::SessionError),
}

/// How long and how often each subject runs: `seconds` a run, on `drops` drops turned by
/// a `drops`-th of a turn each (as `evolve --drops` scores a robot).
#[derive(Clone, Copy, Debug)]
pub struct Runs {
    pub seconds: f64,
    pub drops: u32,
}

/// Runs every subject alone with each candidate on each drop, `jobs` runs at a time (each
/// run's wall time is its own; with more than one job they share the machine).
pub fn measure(subjects: &[Subject], runs: Runs, candidates: &[SolverEffort], jobs: usize) -> Vec<EffortRow> {
    let all: Vec<(&Subject, SolverEffort, Dropping)> = subjects
        .iter()
        .flat_map(|s| candidates.iter().map(move |&c| (s, c)))
        .flat_map(|(s, c)| {
            (0..runs.drops).map(move |k| (s, c, Dropping::nth(c, &s.individual, k, runs.drops)))
        })
        .collect();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs.max(1)).build();
    let run_all = || {
        all.par_iter()
            .map(|&(s, c, t)| run(s, c, t, runs.seconds))
            .collect()
    };
    match pool {
        Ok(pool) => pool.install(run_all),
        Err(_) => all.iter().map(|&(s, c, t)| run(s, c, t, runs.seconds)).collect(),
    }
}

/// One subject alone in its world with one candidate, dropped as `dropping` says (an odd
/// drop solved harder than the candidate: the row names the solver it ran).
fn run(subject: &Subject, candidate: SolverEffort, dropping: Dropping, seconds: f64) -> EffortRow {
    let mut app = alone_app(subject.settings, subject.individual.clone(), dropping);
    let start = Instant::now();
    run_steps(&mut app, steps_in(seconds));
    let wall_ms = start.elapsed().as_secs_f64() * 1e3;
    let escalated = app
        .world_mut()
        .query::<&Escalated>()
        .iter(app.world())
        .next()
        .copied()
        .unwrap_or_default();
    let share = |n: u64| n as f64 / steps_in(seconds) as f64;
    let measured = measured_robots(app.world_mut());
    let (r, m): (&Robot, &RobotMeasure) = measured[0];
    let solver = dropping.effort.solver(&r.assembly);
    EffortRow {
        generation: subject.generation,
        robot: subject.slot + 1,
        blocks: subject.individual.body_plan.blocks.len(),
        segments: r.assembly.segments.len(),
        boxes: r
            .assembly
            .segments
            .iter()
            .map(|s| s.collision_boxes().len())
            .sum(),
        joints: r.assembly.joints.len(),
        turn_deg: dropping.turn.0.to_degrees(),
        solver: SolverEffort::Fixed(solver).to_string(),
        rule: candidate == SolverEffort::Rule,
        passes: solver.passes,
        sweeps: solver.sweeps,
        multibody: solver.multibody,
        warmstart: solver.warmstart,
        substeps: solver.substeps,
        speculative: solver.speculative,
        corrective_rad_s: solver.corrective_rad_s,
        fast_rotation: solver.fast_rotation,
        escalation: solver.escalation.map(|e| format!("{}x{}", e.passes, e.sweeps)),
        escalated_share: share(escalated.escalated_steps),
        doubled_share: share(escalated.doubled_steps),
        redo: solver.redo,
        redone_share: share(escalated.redone_steps),
        wall_ms,
        worst_stop_excess_rad: m.worst_stop_excess_rad(),
        widest_anchor_gap_m: m.widest_anchor_gap_m,
        widest_axis_error_rad: m.widest_axis_error_rad,
        unstable: m.unstable(),
        displacement_m: m.displacement_m,
        ball_displacement_m: m.ball.map(|b| b.displacement_m),
    }
}
