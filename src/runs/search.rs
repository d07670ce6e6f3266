//! Automated evolution beside the blind watchmaker (SPEC 10): a (mu + lambda) search whose
//! every evaluation is the robot alone in its own world with its lineage's controller, the
//! evaluations of a generation in parallel on a pool of its own; every draw comes from the
//! run's seed, so the result does not depend on the number of threads.

use crate::breeding::CurvePoint;
use crate::breeding::{Outsider, SearchPlan, SearchRecord, Settings};
use crate::model::{Genotype, Individual, Morphology, Taken, draw_until_viable, slot_rng};
use crate::sim::monitor::measured_robots;
use crate::sim::physics::steps_in;
use crate::sim::solver::SolverEffort;
use crate::sim::{Dropping, alone_app, run_steps};
use rand::RngExt;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};

/// Neighbours a robot's novelty is measured against.
pub const NOVELTY_NEIGHBOURS: usize = 15;

pub use crate::breeding::{Fitness, UnknownFitness};

/// One search.
#[derive(Clone, Debug)]
pub struct Search {
    /// Rate, limits, viability and controller of every draw; its seed is the run's.
    pub settings: Settings,
    pub plan: SearchPlan,
    /// Generation 0 is mutants of this genome, else random genomes.
    pub from: Option<Genotype>,
    pub threads: usize,
    /// How each evaluation's world is solved (the rule, or one candidate for every robot).
    pub effort: SolverEffort,
    /// Whether a child's drops stop once it cannot survive.
    pub prune: Prune,
}

/// Whether a search stops a child's drops once it can no longer survive ([`survival_bar`]):
/// the survivors, the lines and every file are the same either way, bit for bit.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Prune {
    /// Stop them: the default.
    #[default]
    Hopeless,
    /// Run every drop of every robot.
    Never,
}

/// A robot of the search with what it scored.
#[derive(Clone, Debug)]
pub struct Evaluated {
    pub individual: Individual,
    /// Horizontal distance since t = 5 s, metres: of the ball under the push fitness, of the
    /// robot's centre of mass under the others.
    pub distance_m: f64,
    /// The joints gave way or the robot was unstable.
    pub flagged: bool,
    pub fitness: f64,
    /// It led a distance search, so its drops were measured again at four times the effort:
    /// `distance_m` and `flagged` are that measure's.
    pub confirmed: bool,
    /// The generation it was born in and its place among that generation's births.
    pub born: u32,
    pub slot: usize,
    /// Its drops stopped once one scored at or below the survival bar ([`survival_bar`]):
    /// `distance_m` is the smallest of those run, at or above that of all its drops, and the
    /// selection runs the rest before it could keep it ([`select`]).
    pub cut_short: bool,
}

/// One line of `evolution.csv`: the survivors after a generation's selection.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GenerationLine {
    pub generation: u32,
    pub evaluations: u64,
    pub best: f64,
    pub median: f64,
    pub mean: f64,
    pub p25: f64,
    pub p75: f64,
    pub best_size: usize,
    pub archive: usize,
}

impl From<&GenerationLine> for CurvePoint {
    fn from(l: &GenerationLine) -> Self {
        CurvePoint {
            evaluations: l.evaluations,
            best: l.best,
            median: l.median,
        }
    }
}

/// A search after its latest generation (all of it once finished): a line per generation,
/// the survivors best first, the novelty archive. Every draw of the next generation comes
/// from the run's seed and that generation's number, so this is all a run needs to go on.
#[derive(Clone, Debug)]
pub struct SearchState {
    pub lines: Vec<GenerationLine>,
    pub survivors: Vec<Evaluated>,
    pub archive: Vec<Behaviour>,
}

/// How far a run has got, and whether it is asked to stop: shared with whoever watches it
/// from another thread.
#[derive(Debug, Default)]
pub struct Watch {
    /// Evaluations finished so far.
    pub evaluated: AtomicU64,
    /// Drops run so far, a leader's confirmation included.
    pub drops: AtomicU64,
    /// Set to stop the run before its next evaluation.
    pub cancel: AtomicBool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("the automated run was cancelled")]
pub struct Cancelled;

/// Runs `search`, from generation 0 or on from `resumed`, counting its evaluations in
/// `watch` and telling `each` the state after every generation as it is done; stops (with
/// [`Cancelled`]) as soon as `watch.cancel` is set.
pub fn run(
    search: &Search,
    watch: &Watch,
    resumed: Option<SearchState>,
    mut each: impl FnMut(&SearchState),
) -> Result<SearchState, Cancelled> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(search.threads.max(1))
        .build();
    let evaluate_all = |robots, bar| on_pool(&pool, || evaluate_each(search, watch, robots, bar));
    let mut state = match resumed {
        Some(state) => state,
        None => {
            let survivors = evaluate_all(first_generation(search), None)?;
            let born = survivors.len() as u64;
            let mut state = SearchState {
                lines: Vec::new(),
                survivors,
                archive: Vec::new(),
            };
            state.select_and_log(search, watch, &pool, 0, born)?;
            each(&state);
            state
        }
    };
    let next = state.lines.last().map_or(1, |l| l.generation + 1);
    for generation in next..=search.plan.generations {
        let bar = match search.prune {
            Prune::Hopeless => survival_bar(search, &state.survivors),
            Prune::Never => None,
        };
        let children = evaluate_all(children(search, &state.survivors, generation), bar)?;
        let born = children.len() as u64;
        state.survivors.extend(children);
        state.select_and_log(search, watch, &pool, generation, born)?;
        each(&state);
    }
    Ok(state)
}

impl SearchState {
    /// The evaluations made so far.
    pub fn evaluations(&self) -> u64 {
        self.lines.last().map_or(0, |l| l.evaluations)
    }

    /// Generation `generation`'s selection, after its `born` evaluations, and its line.
    fn select_and_log(
        &mut self,
        search: &Search,
        watch: &Watch,
        pool: &Result<rayon::ThreadPool, rayon::ThreadPoolBuildError>,
        generation: u32,
        born: u64,
    ) -> Result<(), Cancelled> {
        let evaluations = self.evaluations() + born;
        on_pool(pool, || {
            select(search, watch, &mut self.survivors, &mut self.archive)
        })?;
        let line = line(generation, evaluations, &self.survivors, self.archive.len());
        self.lines.push(line);
        Ok(())
    }
}

/// `work` on the search's own pool, or on the caller's thread if it could not be built.
pub(super) fn on_pool<R: Send>(
    pool: &Result<rayon::ThreadPool, rayon::ThreadPoolBuildError>,
    work: impl FnOnce() -> R + Send,
) -> R {
    match pool {
        Ok(pool) => pool.install(work),
        Err(_) => work(),
    }
}

/// What a child must score above to survive, as far as the search knows before the child
/// is run: the mu-th parent's distance fitness. A tie goes to the older, so a child at or
/// below it is kept only if a parent's confirmation takes it below too, and then the
/// selection runs the child's remaining drops first. Novelty is scored against the children
/// themselves, so it has no bar.
fn survival_bar(search: &Search, parents: &[Evaluated]) -> Option<f64> {
    match search.plan.fitness.is_run() {
        true => parents
            .get(search.plan.population.checked_sub(1)?)
            .map(|r| r.fitness),
        false => None,
    }
}

/// A robot drawn for a generation and not yet evaluated: the generation it was born in and
/// its slot there.
struct Newborn {
    individual: Individual,
    born: u32,
    slot: usize,
}

/// Every robot evaluated, in parallel, each counted in `watch` as it is done; with a `bar`
/// ([`survival_bar`]), a robot's drops stop once one scores at or below it ([`measure`]).
fn evaluate_each(
    search: &Search,
    watch: &Watch,
    robots: Vec<Newborn>,
    bar: Option<f64>,
) -> Result<Vec<Evaluated>, Cancelled> {
    robots
        .into_par_iter()
        .map(|n| {
            if watch.cancel.load(Ordering::Relaxed) {
                return None;
            }
            let done = evaluate_counted(Scoring { search, watch }, n, bar);
            watch.evaluated.fetch_add(1, Ordering::Relaxed);
            Some(done)
        })
        .collect::<Option<Vec<_>>>()
        .ok_or(Cancelled)
}

/// Parents and children scored and ranked, a distance search's leader confirmed, the best
/// `population` kept.
fn select(
    search: &Search,
    watch: &Watch,
    robots: &mut Vec<Evaluated>,
    archive: &mut Vec<Behaviour>,
) -> Result<(), Cancelled> {
    score(search.plan.fitness, robots, archive);
    robots.sort_by(ranking);
    if search.plan.fitness.is_run() {
        loop {
            confirm_leader(search, watch, robots)?;
            let kept = &robots[..search.plan.population.min(robots.len())];
            if !kept.iter().any(|r| r.cut_short) {
                break;
            }
            finish_cut_short(search, watch, robots)?;
        }
    }
    robots.truncate(search.plan.population);
    Ok(())
}

/// Every robot whose drops were cut short run on its remaining drops, scored and ranked
/// again: the selection then sees what it would have, had every drop been run. Its distance
/// can only fall, so the robots ranked above it stay where they were.
fn finish_cut_short(search: &Search, watch: &Watch, robots: &mut [Evaluated]) -> Result<(), Cancelled> {
    for r in robots.iter_mut().filter(|r| r.cut_short) {
        if watch.cancel.load(Ordering::Relaxed) {
            return Err(Cancelled);
        }
        let measured = measure(Scoring { search, watch }, search.effort, &r.individual, None);
        r.measured_again(measured);
        r.cut_short = false;
    }
    robots.sort_by(ranking);
    Ok(())
}

/// Until the best of the ranked `robots` is one whose distance was confirmed (or one kept
/// non-viable, which scores 0 unrun and so leads only robots that all score 0, or one cut
/// short, which the selection runs on first): the best measured again on the same drops at
/// four times the effort ([`SolverEffort::fourfold`]), that measure its distance from then
/// on, and the robots ranked again. A gait that only an
/// unconverged solve gives loses its lead here instead of winning the run; the choice
/// depends only on the robots, so the run stays the same on any number of threads.
fn confirm_leader(search: &Search, watch: &Watch, robots: &mut [Evaluated]) -> Result<(), Cancelled> {
    let unconfirmed = |r: &&mut Evaluated| !r.confirmed && !r.cut_short && r.individual.viable;
    while let Some(leader) = robots.first_mut().filter(unconfirmed) {
        if watch.cancel.load(Ordering::Relaxed) {
            return Err(Cancelled);
        }
        let body = crate::sim::assembly::Assembly::of(&leader.individual.body_plan);
        let scoring = Scoring { search, watch };
        let measured = measure(scoring, search.effort.fourfold(&body), &leader.individual, None);
        leader.measured_again(measured);
        leader.confirmed = true;
        robots.sort_by(ranking);
    }
    Ok(())
}

/// The seed of generation `generation`'s draws.
fn generation_seed(search: &Search, generation: u32) -> u64 {
    crate::breeding::generation_seed(search.settings.seed, generation)
}

/// mu viable robots: random genomes, or mutants of `from`, each from its own stream.
fn first_generation(search: &Search) -> Vec<Newborn> {
    let seed = generation_seed(search, 0);
    let nursery = search.settings.nursery();
    let mut taken = Taken::default();
    (0..search.plan.population)
        .map(|slot| {
            let mut rng = slot_rng(seed, slot);
            let (rate, params, encoding) = (search.settings.rate, nursery.params, nursery.encoding);
            let individual = match &search.from {
                Some(g) => draw_until_viable(|| g.mutate(rate, params, &mut rng), nursery, &mut taken),
                None => draw_until_viable(|| Genotype::random(encoding, &mut rng), nursery, &mut taken),
            };
            Newborn {
                individual,
                born: 0,
                slot,
            }
        })
        .collect()
}

/// lambda children, each a viable mutant of the winner of a binary tournament among the
/// parents (ranked best first, so the lower index wins a tie).
fn children(search: &Search, parents: &[Evaluated], generation: u32) -> Vec<Newborn> {
    let seed = generation_seed(search, generation);
    (0..search.plan.population)
        .map(|slot| {
            let mut rng = slot_rng(seed, slot);
            let (a, b) = (
                rng.random_range(0..parents.len()),
                rng.random_range(0..parents.len()),
            );
            let parent = &parents[a.min(b)].individual;
            let mut taken = Taken::with_parent(&parent.body_plan);
            let params = search.settings.params;
            let draw = || parent.genome.mutate(search.settings.rate, params, &mut rng);
            Newborn {
                individual: draw_until_viable(draw, search.settings.nursery(), &mut taken),
                born: generation,
                slot,
            }
        })
        .collect()
}

/// Best first; ties go to the older, then to the lower slot.
fn ranking(a: &Evaluated, b: &Evaluated) -> std::cmp::Ordering {
    b.fitness
        .total_cmp(&a.fitness)
        .then(a.born.cmp(&b.born))
        .then(a.slot.cmp(&b.slot))
}

/// The robot alone in its own world for the search's seconds, once per drop of the plan
/// ([`Dropping`]: turned, every second one solved harder; the same app, plugins and pad as
/// `effort` runs a robot alone): its distance the smallest of them, flagged if any drop was.
/// A robot kept after every draw failed the viability filter is not run and goes nowhere, so
/// the filter's limits (such as `--max-body-modules`) hold for every robot that can lead.
pub fn evaluate(search: &Search, individual: Individual, born: u32, slot: usize) -> Evaluated {
    let watch = Watch::default();
    evaluate_counted(
        Scoring {
            search,
            watch: &watch,
        },
        Newborn {
            individual,
            born,
            slot,
        },
        None,
    )
}

/// What a robot's drops measured: the smallest distance, and whether any drop was flagged.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Score {
    pub distance_m: f64,
    pub flagged: bool,
}

impl Score {
    /// A run's fitness: the distance, 0 when flagged.
    pub fn fitness(&self) -> f64 {
        if self.flagged { 0.0 } else { self.distance_m }
    }
}

/// The plan's drops of `individual` solved at `effort` (as a search measures a robot, but
/// never cut short), counted in `watch`.
pub fn scored(search: &Search, effort: SolverEffort, individual: &Individual, watch: &Watch) -> Score {
    let measured = measure(Scoring { search, watch }, effort, individual, None);
    Score {
        distance_m: measured.distance_m,
        flagged: measured.flagged,
    }
}

/// [`evaluate`], its drops counted in the scoring's watch and cut short at `bar` ([`measure`]).
fn evaluate_counted(scoring: Scoring, newborn: Newborn, bar: Option<f64>) -> Evaluated {
    let Newborn {
        individual,
        born,
        slot,
    } = newborn;
    let measured = if individual.viable {
        measure(scoring, scoring.search.effort, &individual, bar)
    } else {
        Measured::NOT_RUN
    };
    Evaluated::new(individual, measured, born, slot)
}

impl Evaluated {
    /// A robot as its drops measured it, not yet scored.
    fn new(individual: Individual, measured: Measured, born: u32, slot: usize) -> Evaluated {
        Evaluated {
            individual,
            distance_m: measured.distance_m,
            flagged: measured.flagged,
            fitness: 0.0,
            confirmed: false,
            born,
            slot,
            cut_short: measured.cut_short,
        }
    }

    /// Its distance as a new measure gives it, and its distance fitness from that.
    fn measured_again(&mut self, measured: Measured) {
        self.distance_m = measured.distance_m;
        self.flagged = measured.flagged;
        self.fitness = distance_fitness(self);
    }
}

/// The plan's drops of `individual` solved at `effort`, in parallel, the even (cheaper) ones
/// first: the smallest distance, flagged if any drop was. With a `bar`, the drops not yet
/// begun are skipped once one scores at or below it or is flagged: the robot's fitness, the
/// smallest of all its drops, is then at or below the bar whatever the others give.
fn measure(scoring: Scoring, effort: SolverEffort, individual: &Individual, bar: Option<f64>) -> Measured {
    let n = scoring.search.plan.drops_run();
    let hopeless = AtomicBool::new(false);
    let order: Vec<u32> = (0..n).step_by(2).chain((1..n).step_by(2)).collect();
    let drops: Vec<Measured> = order
        .into_par_iter()
        .filter_map(|k| {
            if hopeless.load(Ordering::Relaxed) {
                return None;
            }
            let drop = drop_run(scoring, effort, individual, k);
            if bar.is_some_and(|bar| drop.flagged || drop.distance_m <= bar) {
                hopeless.store(true, Ordering::Relaxed);
            }
            Some(drop)
        })
        .collect();
    Measured {
        cut_short: drops.len() < n as usize,
        ..Measured::worst(&drops)
    }
}

/// Drop `k` of the plan's drops of `individual`, solved at `effort`, counted in the watch.
fn drop_run(scoring: Scoring, effort: SolverEffort, individual: &Individual, k: u32) -> Measured {
    let Scoring { search, watch } = scoring;
    watch.drops.fetch_add(1, Ordering::Relaxed);
    let dropping = Dropping::nth(effort, individual, k, search.plan.drops_run());
    let mut app = alone_app(search.settings, individual.clone(), dropping);
    run_steps(&mut app, steps_in(search.plan.seconds));
    let (_, m) = measured_robots(app.world_mut())[0];
    let went = match search.plan.fitness {
        Fitness::Push => m.ball.map_or(0.0, |b| b.displacement_m),
        Fitness::Distance | Fitness::Novelty => m.displacement_m,
    };
    Measured {
        distance_m: f64::from(went),
        flagged: m.unstable() || m.joints_gave_way(),
        cut_short: false,
    }
}

/// A search and its watch, as an evaluation needs them.
#[derive(Clone, Copy)]
struct Scoring<'a> {
    search: &'a Search,
    watch: &'a Watch,
}

/// What the drops of an evaluation measured: each one's, or the smallest distance of all
/// (of those run, if it was cut short).
struct Measured {
    distance_m: f64,
    flagged: bool,
    cut_short: bool,
}

impl Measured {
    /// A robot kept after every draw failed the viability filter: not run, it goes nowhere.
    const NOT_RUN: Measured = Measured {
        distance_m: 0.0,
        flagged: false,
        cut_short: false,
    };

    /// The smallest distance of `drops`, flagged if any was.
    fn worst(drops: &[Measured]) -> Measured {
        Measured {
            distance_m: drops.iter().map(|d| d.distance_m).fold(f64::INFINITY, f64::min),
            flagged: drops.iter().any(|d| d.flagged),
            cut_short: false,
        }
    }
}

/// A distance search's fitness: the distance, 0 when flagged.
fn distance_fitness(r: &Evaluated) -> f64 {
    if r.flagged { 0.0 } else { r.distance_m }
}

/// Every robot's fitness: its distance (0 when flagged), or its novelty against the other
/// viable robots and the archive, the most novel viable one of the newest generation joining
/// the archive; a robot kept non-viable scores 0 either way.
fn score(fitness: Fitness, robots: &mut [Evaluated], archive: &mut Vec<Behaviour>) {
    match fitness {
        Fitness::Distance | Fitness::Push => {
            for r in robots.iter_mut() {
                r.fitness = distance_fitness(r);
            }
        }
        Fitness::Novelty => {
            // A robot kept non-viable has no place in the space: it is nobody's neighbour.
            let points: Vec<Option<Behaviour>> = robots
                .iter()
                .map(|r| r.individual.viable.then(|| behaviour(&r.individual)))
                .collect();
            for (k, r) in robots.iter_mut().enumerate() {
                let others = points
                    .iter()
                    .enumerate()
                    .filter(|&(j, _)| j != k)
                    .filter_map(|(_, p)| p.as_ref());
                r.fitness = match &points[k] {
                    Some(p) => novelty(p, others.chain(archive.iter())),
                    None => 0.0,
                };
            }
            let newest = robots.iter().map(|r| r.born).max().unwrap_or(0);
            let most_novel = robots
                .iter()
                .zip(&points)
                .filter(|(r, _)| r.born == newest)
                .filter_map(|(r, p)| p.map(|p| (r, p)))
                .max_by(|(a, _), (b, _)| a.fitness.total_cmp(&b.fitness).then(b.slot.cmp(&a.slot)));
            if let Some((_, p)) = most_novel {
                archive.push(p);
            }
        }
    }
}

/// A robot's place in SPEC 10's morphology space, where novelty is measured: size / 100,
/// symmetry, regularity, limbs / size, limb length, branching, coverage and proportion.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Behaviour(pub [f64; 8]);

/// Where `individual`'s body is in that space.
fn behaviour(individual: &Individual) -> Behaviour {
    let m = Morphology::of(&individual.body_plan);
    let size = m.size.max(1) as f64;
    Behaviour([
        m.size as f64 / 100.0,
        m.symmetry,
        m.regularity,
        m.limbs as f64 / size,
        m.limb_length,
        m.branching,
        m.coverage,
        m.proportion,
    ])
}

/// Mean Euclidean distance from `p` to its [`NOVELTY_NEIGHBOURS`] nearest among `others`.
fn novelty<'a>(p: &Behaviour, others: impl Iterator<Item = &'a Behaviour>) -> f64 {
    let mut d: Vec<f64> = others
        .map(|q| {
            p.0.iter()
                .zip(&q.0)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .collect();
    d.sort_by(f64::total_cmp);
    d.truncate(NOVELTY_NEIGHBOURS);
    if d.is_empty() {
        0.0
    } else {
        d.iter().sum::<f64>() / d.len() as f64
    }
}

/// The survivors' statistics (quantiles by linear interpolation, as NumPy's default).
fn line(generation: u32, evaluations: u64, survivors: &[Evaluated], archive: usize) -> GenerationLine {
    let mut f: Vec<f64> = survivors.iter().map(|r| r.fitness).collect();
    f.sort_by(f64::total_cmp);
    GenerationLine {
        generation,
        evaluations,
        best: f.last().copied().unwrap_or(0.0),
        median: quantile(&f, 0.5),
        mean: f.iter().sum::<f64>() / f.len().max(1) as f64,
        p25: quantile(&f, 0.25),
        p75: quantile(&f, 0.75),
        best_size: survivors
            .first()
            .map_or(0, |r| r.individual.body_plan.blocks.len()),
        archive,
    }
}

impl SearchState {
    /// What a session keeps of the run: its curve and its best nine distinct bodies, whole,
    /// named "`name` best k".
    pub fn record(&self, search: &Search, name: &str) -> SearchRecord {
        let s = &search.settings;
        let genomes = best_distinct(&self.survivors, crate::model::GENERATION_SIZE)
            .iter()
            .enumerate()
            .map(|(k, r)| Outsider {
                source: format!("{name} best {}", k + 1),
                genome: r.individual.genome.genotype(),
                params: r.individual.genome.params(),
                controller: s.controller,
                task: s.task,
                gait: None,
            })
            .collect();
        let curve = self.lines.iter().map(CurvePoint::from).collect();
        SearchRecord {
            plan: search.plan,
            seed: s.seed,
            curve,
            genomes,
        }
    }
}

/// The `q` quantile of sorted `v`, linearly interpolated (NumPy's default); 0 when empty.
pub fn quantile(v: &[f64], q: f64) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let at = q * (v.len() - 1) as f64;
    let (lo, hi) = (at.floor() as usize, at.ceil() as usize);
    v[lo] + (v[hi] - v[lo]) * (at - lo as f64)
}

/// The best `n` robots of distinct bodies, best first.
pub fn best_distinct(survivors: &[Evaluated], n: usize) -> Vec<&Evaluated> {
    let mut kept: Vec<&Evaluated> = Vec::new();
    for r in survivors {
        if kept.len() < n
            && kept
                .iter()
                .all(|k| k.individual.body_plan != r.individual.body_plan)
        {
            kept.push(r);
        }
    }
    kept
}

/// The seed of run `run` of a search seeded `seed` (SplitMix64 of both), so `--runs 12` and
/// twelve single runs with `--first-run 0..11` draw alike.
pub fn run_seed(seed: u64, run: u64) -> u64 {
    let mut z = seed ^ run.wrapping_add(1).wrapping_mul(0xD1B5_4A32_D192_ED03);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A distance search of `population` survivors on 2 drops of 6 s.
    fn short_search(population: usize) -> Search {
        Search {
            settings: Settings {
                seed: 2,
                ..Settings::default()
            },
            plan: SearchPlan {
                population,
                generations: 1,
                seconds: 6.0,
                fitness: Fitness::Distance,
                drops: 2,
            },
            from: None,
            threads: 1,
            effort: SolverEffort::Rule,
            prune: Prune::Hopeless,
        }
    }

    /// A parent whose confirmation falls below a child cut short: the selection runs the
    /// child's remaining drops before it could keep it, and keeps it, if at all, as all its
    /// drops measure it.
    #[test]
    fn a_child_cut_short_is_run_on_before_the_selection_can_keep_it() {
        let search = short_search(2);
        let drawn = first_generation(&short_search(3));
        let full: Vec<Evaluated> = drawn
            .into_iter()
            .map(|n| evaluate(&search, n.individual, u32::from(n.slot == 2), n.slot % 2))
            .collect();
        let mut robots = full.clone();
        // The leader's distance was lucky and is unconfirmed; the second parent's confirmed.
        (robots[0].distance_m, robots[0].confirmed) = (100.0, false);
        (robots[1].distance_m, robots[1].confirmed) = (10.0, true);
        // The child stopped after a drop at or below the second parent's 10 m.
        (robots[2].distance_m, robots[2].cut_short) = (5.0, true);
        let watch = Watch::default();
        select(&search, &watch, &mut robots, &mut Vec::new()).unwrap();
        assert_eq!(robots.len(), 2);
        assert!(robots.iter().all(|r| !r.cut_short));
        assert_eq!(robots[0].distance_m, 10.0, "the confirmed parent leads");
        // The leader's confirmation and the child's two drops.
        assert_eq!(watch.drops.into_inner(), 4);
        if robots[1].born == 1 {
            assert_eq!(robots[1].distance_m.to_bits(), full[2].distance_m.to_bits());
        }
    }
}
