//! Learning a gait for one body (SPEC 14): CMA-ES over the gait's numbers, each sample the
//! robot alone in its own world driven by that gait and scored as a search scores a robot
//! (its task's fitness, its drops), the best confirmed at four times the effort as a
//! search's leader is. Samples come from the learning's seed and the generation's number and
//! are scored in parallel in order, so the result does not depend on the number of threads.

use super::search::{Cancelled, Score, Search, Watch, on_pool, scored};
use crate::breeding::{CurvePoint, LearnPlan, LearnPlanError, Settings};
use crate::model::{CmaEs, CmaState, Gait, HingeDrive, Individual};
use crate::sim::assembly::Assembly;
use crate::sim::solver::SolverEffort;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::Ordering;

/// SPEC 14's first step size.
pub const SIGMA_0: f64 = 0.25;

/// One learning.
#[derive(Clone, Debug)]
pub struct Learning {
    /// The lineage's controller, task and development; its seed is not used.
    pub settings: Settings,
    pub plan: LearnPlan,
    /// The body, with the gait it has if it has one.
    pub robot: Individual,
    pub threads: usize,
    /// How each sample's world is solved.
    pub effort: SolverEffort,
}

/// A gait with what its drops scored.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ScoredGait {
    pub gait: Gait,
    pub score: Score,
    /// Measured at four times the effort ([`SolverEffort::fourfold`]).
    pub confirmed: bool,
}

/// One line of `learning.csv`: after a CMA-ES generation, the best confirmed fitness so far,
/// the median of the generation's samples and the step size it leaves.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LearnLine {
    pub evaluations: u64,
    pub best: f64,
    pub median: f64,
    pub sigma: f64,
}

impl From<&LearnLine> for CurvePoint {
    fn from(l: &LearnLine) -> Self {
        CurvePoint {
            evaluations: l.evaluations,
            best: l.best,
            median: l.median,
        }
    }
}

/// A learning after its latest generation: the body as it was before, the distribution, a
/// line per generation and the best gait so far. Every draw of the next generation comes from
/// the seed and that generation's number, so this is all a learning needs to go on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LearnState {
    /// The body driven as it came (its controller, or its gait), at the confirming effort.
    pub before: Score,
    pub cma: CmaState,
    pub lines: Vec<LearnLine>,
    pub best: Option<ScoredGait>,
}

impl LearnState {
    pub fn evaluations(&self) -> u64 {
        self.lines.last().map_or(0, |l| l.evaluations)
    }
}

impl Learning {
    /// The robot's actuated hinges, the numbers a gait learns for; none is refused.
    pub fn actuated(&self) -> Result<Vec<usize>, LearnPlanError> {
        let actuated = self.robot.actuated();
        match actuated.is_empty() {
            true => Err(LearnPlanError::NoHinges),
            false => Ok(actuated),
        }
    }

    /// Where CMA-ES starts (SPEC 14): the robot's gait; the sinusoids it runs (a sine robot,
    /// a direct genome) at 6 s; else 6 s, pi/6 and pi per hinge.
    pub fn start(&self) -> Gait {
        let actuated = self.robot.actuated();
        if let Some(gait) = &self.robot.gait {
            return gait.clone();
        }
        let drives = self.robot.drives(self.settings.controller);
        let sinusoids: Option<Vec<_>> = actuated
            .iter()
            .map(|&h| match drives.get(h) {
                Some(HingeDrive::Sine(s)) => Some((h, *s)),
                _ => None,
            })
            .collect();
        match sinusoids {
            Some(s) => Gait::of_sinusoids(s),
            None => Gait::start(&actuated),
        }
    }

    /// Samples a generation: Hansen's default for the gait's dimension.
    fn lambda(&self) -> usize {
        crate::model::Strategy::new(2 * self.robot.actuated().len() + 1).lambda
    }

    /// CMA-ES generations the plan asks for.
    pub fn generations(&self) -> u64 {
        self.plan.generations(self.lambda())
    }

    /// Evaluations the plan makes in all (whole generations).
    pub fn evaluations(&self) -> u64 {
        self.generations() * self.lambda() as u64
    }

    /// How one sample is scored: a search of the plan's drops and seconds for the task's
    /// fitness.
    fn search(&self) -> Search {
        Search {
            settings: self.settings,
            plan: self.plan.scoring(self.settings.task),
            from: None,
            threads: self.threads,
            effort: self.effort,
            prune: super::search::Prune::Never,
        }
    }

    fn fourfold(&self) -> SolverEffort {
        self.effort.fourfold(&Assembly::of(&self.robot.body_plan))
    }
}

/// Runs `learning` from its start or on from `resumed`, counting its evaluations in `watch`
/// and telling `each` the state after every generation; stops with [`Cancelled`] as soon as
/// `watch.cancel` is set.
pub fn learn(
    learning: &Learning,
    watch: &Watch,
    resumed: Option<LearnState>,
    mut each: impl FnMut(&LearnState),
) -> Result<LearnState, Cancelled> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(learning.threads.max(1))
        .build();
    let search = learning.search();
    let mut state = match resumed {
        Some(state) => state,
        None => on_pool(&pool, || fresh(learning, &search, watch)),
    };
    let actuated = learning.robot.actuated();
    while (state.lines.len() as u64) < learning.generations() {
        if watch.cancel.load(Ordering::Relaxed) {
            return Err(Cancelled);
        }
        state = on_pool(&pool, || generation(learning, &search, watch, &actuated, state))?;
        each(&state);
    }
    Ok(state)
}

/// The state before the first generation: the body as it came, measured at the confirming
/// effort, and CMA-ES at its start.
fn fresh(learning: &Learning, search: &Search, watch: &Watch) -> LearnState {
    let before = scored(search, learning.fourfold(), &learning.robot, watch);
    let x0 = learning.start().vector(&learning.robot.actuated());
    LearnState {
        before,
        cma: CmaEs::new(x0, SIGMA_0, learning.plan.seed).state,
        lines: Vec::new(),
        best: None,
    }
}

/// One CMA-ES generation: its samples scored in parallel, the distribution told, the best
/// of the samples and the best so far confirmed, and its line.
fn generation(
    learning: &Learning,
    search: &Search,
    watch: &Watch,
    actuated: &[usize],
    state: LearnState,
) -> Result<LearnState, Cancelled> {
    let mut cma = CmaEs::resumed(state.cma, learning.plan.seed).expect("the state's own dimension");
    let samples = cma.ask();
    let gaits: Vec<Gait> = samples
        .points
        .iter()
        .map(|x| Gait::of_vector(x, actuated))
        .collect();
    let scores = gaits
        .par_iter()
        .map(|gait| {
            if watch.cancel.load(Ordering::Relaxed) {
                return None;
            }
            let robot = learning.robot.clone().with_gait(Some(gait.clone()));
            let score = scored(search, learning.effort, &robot, watch);
            watch.evaluated.fetch_add(1, Ordering::Relaxed);
            Some(score)
        })
        .collect::<Option<Vec<Score>>>()
        .ok_or(Cancelled)?;
    let costs: Vec<f64> = scores.iter().map(|s| -s.fitness()).collect();
    cma.tell(&samples, &costs).expect("a cost for every sample");
    let candidates = state
        .best
        .into_iter()
        .chain(gaits.into_iter().zip(&scores).map(|(gait, score)| ScoredGait {
            gait,
            score: *score,
            confirmed: false,
        }));
    let best = confirmed_best(learning, search, watch, candidates.collect())?;
    let mut lines = state.lines;
    lines.push(LearnLine {
        evaluations: lines.last().map_or(0, |l| l.evaluations) + scores.len() as u64,
        best: best.score.fitness(),
        median: median(scores.iter().map(Score::fitness).collect()),
        sigma: cma.state.sigma,
    });
    Ok(LearnState {
        before: state.before,
        cma: cma.state,
        lines,
        best: Some(best),
    })
}

/// Until the best of `candidates` (the best so far first, so it wins a tie) was measured at
/// four times the effort: the best measured so, that measure its score, and all ranked
/// again. A gait only an unconverged solve gives loses its lead here; the best so far was
/// confirmed before, so the best never falls.
fn confirmed_best(
    learning: &Learning,
    search: &Search,
    watch: &Watch,
    mut candidates: Vec<ScoredGait>,
) -> Result<ScoredGait, Cancelled> {
    let rank = |c: &mut Vec<ScoredGait>| c.sort_by(|a, b| b.score.fitness().total_cmp(&a.score.fitness()));
    rank(&mut candidates);
    while let Some(leader) = candidates.first_mut().filter(|c| !c.confirmed) {
        if watch.cancel.load(Ordering::Relaxed) {
            return Err(Cancelled);
        }
        let robot = learning.robot.clone().with_gait(Some(leader.gait.clone()));
        leader.score = scored(search, learning.fourfold(), &robot, watch);
        leader.confirmed = true;
        rank(&mut candidates);
    }
    Ok(candidates.swap_remove(0))
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    match v.len() {
        0 => 0.0,
        n if n % 2 == 1 => v[n / 2],
        n => 0.5 * (v[n / 2 - 1] + v[n / 2]),
    }
}
