//! `watchmaker effort`: what each robot needs from the solver. Every robot runs alone in its
//! world (as in the arena) once per candidate solver (passes x sweeps, impulse joints or a
//! multibody, warm-started joints, substeps), and the table gives the wall time of its world
//! and how well its joints held: the evidence behind `SolverEffort::ByRobot`. The robots are
//! generation 0 of a seed, a genome adopted as Load adopts it, or every generation of a
//! session (a bred lineage, robots that move and hit the ground).

use crate::breeding::{Population, Session, Settings};
use crate::files::{self, FileError};
use crate::model::Individual;
use crate::model::segments::Segmentation;
use crate::sim::arena::Robot;
use crate::sim::monitor::{RobotMeasure, measured_robots};
use crate::sim::physics::{Solver, SolverEffort, steps_in};
use crate::sim::{headless_app_on, run_steps};
use rayon::prelude::*;
use serde::Serialize;
use std::fmt;
use std::path::Path;
use std::str::FromStr;
use std::time::Instant;

/// The candidates tried unless others are named: passes x sweeps with impulse joints,
/// cheapest first, then with the joints as a multibody.
pub const CANDIDATES: [Candidate; 13] = [
    Candidate::Fixed(Solver::impulse(4, 1)),
    Candidate::Fixed(Solver::impulse(8, 1)),
    Candidate::Fixed(Solver::impulse(8, 2)),
    Candidate::Fixed(Solver::impulse(8, 4)),
    Candidate::Fixed(Solver::impulse(16, 2)),
    Candidate::Fixed(Solver::impulse(8, 8)),
    Candidate::Fixed(Solver::impulse(16, 8)),
    Candidate::Fixed(Solver::impulse(12, 12)),
    Candidate::Fixed(Solver::impulse(16, 16)),
    Candidate::Fixed(Solver::impulse(32, 8)),
    Candidate::Fixed(Solver::multibody(4, 1)),
    Candidate::Fixed(Solver::multibody(8, 1)),
    Candidate::Fixed(Solver::multibody(8, 4)),
];

/// One way to solve a robot's world: a given solver, or the rule's choice for the robot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Candidate {
    Fixed(Solver),
    Rule,
}

impl Candidate {
    fn effort(self) -> SolverEffort {
        match self {
            Candidate::Fixed(solver) => SolverEffort::Fixed(solver),
            Candidate::Rule => SolverEffort::ByRobot,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "'{0}' is not a solver: PxS with optional mb before, w (warm start) and sN (substeps) after, as 8x4, mb8x1, 12x12w or 8x4s2; or rule"
)]
pub struct CandidateError(String);

/// `rule`, or `[mb]PxS[w][sN]`: `8x4`, `mb8x1`, `12x12w`, `8x4ws2`.
impl FromStr for Candidate {
    type Err = CandidateError;

    fn from_str(text: &str) -> Result<Candidate, CandidateError> {
        if text == "rule" {
            return Ok(Candidate::Rule);
        }
        let bad = || CandidateError(text.to_string());
        let (multibody, rest) = match text.strip_prefix("mb") {
            Some(rest) => (true, rest),
            None => (false, text),
        };
        let (rest, substeps) = match rest.split_once('s') {
            Some((rest, n)) => (rest, n.parse::<usize>().map_err(|_| bad())?),
            None => (rest, 1),
        };
        let (rest, warmstart) = match rest.strip_suffix('w') {
            Some(rest) => (rest, true),
            None => (rest, false),
        };
        let (p, s) = rest.split_once('x').ok_or_else(bad)?;
        let count = |n: &str| n.parse::<usize>().ok().filter(|n| (1..=64).contains(n));
        let (passes, sweeps) = count(p).zip(count(s)).ok_or_else(bad)?;
        if !(1..=16).contains(&substeps) {
            return Err(bad());
        }
        Ok(Candidate::Fixed(Solver {
            passes,
            sweeps,
            multibody,
            warmstart,
            substeps,
        }))
    }
}

impl fmt::Display for Candidate {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let Candidate::Fixed(s) = self else {
            return f.write_str("rule");
        };
        let mb = if s.multibody { "mb" } else { "" };
        let w = if s.warmstart { "w" } else { "" };
        write!(f, "{mb}{}x{}{w}", s.passes, s.sweeps)?;
        if s.substeps > 1 {
            write!(f, "s{}", s.substeps)?;
        }
        Ok(())
    }
}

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
    /// The candidate as `--solver` names it; for `rule`, the solver the rule chose.
    pub solver: String,
    pub rule: bool,
    pub passes: usize,
    pub sweeps: usize,
    pub multibody: bool,
    pub warmstart: bool,
    pub substeps: usize,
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
    Regrow(String, crate::breeding::session::SessionError),
}

/// Runs every subject alone for `seconds` with each candidate, `jobs` runs at a time (each
/// run's wall time is its own; with more than one job they share the machine).
pub fn measure(subjects: &[Subject], seconds: f64, candidates: &[Candidate], jobs: usize) -> Vec<EffortRow> {
    let runs: Vec<(&Subject, Candidate)> = subjects
        .iter()
        .flat_map(|s| candidates.iter().map(move |&c| (s, c)))
        .collect();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs.max(1)).build();
    let run_all = || runs.par_iter().map(|&(s, c)| run(s, c, seconds)).collect();
    match pool {
        Ok(pool) => pool.install(run_all),
        Err(_) => runs.iter().map(|&(s, c)| run(s, c, seconds)).collect(),
    }
}

/// One subject alone in its world with one candidate.
fn run(subject: &Subject, candidate: Candidate, seconds: f64) -> EffortRow {
    let alone = Population::from_individuals(subject.settings, vec![subject.individual.clone()]);
    let mut app = headless_app_on(alone, 1);
    app.insert_resource(candidate.effort());
    let start = Instant::now();
    run_steps(&mut app, steps_in(seconds));
    let wall_ms = start.elapsed().as_secs_f64() * 1e3;
    let measured = measured_robots(app.world_mut());
    let (r, m): (&Robot, &RobotMeasure) = measured[0];
    let solver = candidate.effort().solver(&r.assembly);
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
        solver: Candidate::Fixed(solver).to_string(),
        rule: candidate == Candidate::Rule,
        passes: solver.passes,
        sweeps: solver.sweeps,
        multibody: solver.multibody,
        warmstart: solver.warmstart,
        substeps: solver.substeps,
        wall_ms,
        worst_stop_excess_rad: m.worst_stop_excess_rad(),
        widest_anchor_gap_m: m.widest_anchor_gap_m,
        unstable: m.unstable(),
    }
}
