//! The headless mode: the same sim plugins on `MinimalPlugins`, run generation after
//! generation with a robot picked by rule instead of by eye, as fast as the CPU allows.

use crate::model::slot_rng;
use crate::model::viability::GENERATION_SIZE;
use crate::report::{self, RobotRow, RunRow};
use crate::saved_genomes::{self, SavedGenomesError};
use crate::sim::measure::measured_robots;
use crate::sim::physics::{PHYSICS_HZ, steps_in};
use crate::sim::population::{Breed, Outsider, Population, Settings};
use crate::sim::session::Session;
use crate::sim::{headless_app_on, run_steps_with};
use crate::storage;
use bevy::prelude::*;
use indicatif::{ProgressBar, ProgressStyle};
use rand::RngExt;
use serde::Serialize;
use std::fmt;
use std::io::{self, Write};
use std::path::PathBuf;
use std::str::FromStr;

/// How the parent of the next generation is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pick {
    /// Robot 1..=9 (stored 0-based).
    Slot(usize),
    /// The largest displacement since the oscillation began; unstable robots never win, and
    /// one whose joints gave way (past a stop, or apart) wins only when every robot's did.
    Farthest,
    /// Uniformly, from a stream of the generation's seed.
    Random,
}

#[derive(Debug, thiserror::Error, PartialEq, Eq)]
#[error("'{0}' is not a robot 1..=9, 'farthest' or 'random'")]
pub struct PickError(String);

impl FromStr for Pick {
    type Err = PickError;

    fn from_str(s: &str) -> Result<Self, PickError> {
        match s {
            "farthest" => Ok(Pick::Farthest),
            "random" => Ok(Pick::Random),
            _ => match s.parse::<usize>() {
                Ok(k @ 1..=GENERATION_SIZE) => Ok(Pick::Slot(k - 1)),
                _ => Err(PickError(s.to_string())),
            },
        }
    }
}

impl fmt::Display for Pick {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Pick::Slot(k) => write!(f, "{}", k + 1),
            Pick::Farthest => f.write_str("farthest"),
            Pick::Random => f.write_str("random"),
        }
    }
}

#[derive(Clone, Debug)]
pub struct Options {
    pub settings: Settings,
    pub generations: u32,
    pub seconds: f64,
    pub pick: Pick,
    /// Where the picked genomes go; created if missing.
    pub out: PathBuf,
    /// Genome files to start from instead of a random generation (at most nine).
    pub genomes: Vec<PathBuf>,
    /// Threads that step the robots' worlds; the results do not depend on it.
    pub threads: usize,
    pub progress: bool,
}

/// The lineage of a run, as a session file in `--out` (what `gui --session` will open).
pub const SESSION_FILE: &str = "session.ron";

/// Upper bounds that keep a typo from running for days.
pub const MAX_GENERATIONS: u32 = 100_000;
pub const MAX_SECONDS: f64 = 3_600.0;
pub const MAX_THREADS: usize = 256;

#[derive(Debug, Serialize)]
pub struct Report {
    pub seed: u64,
    pub seconds: f64,
    pub pick: String,
    pub settings: Settings,
    pub generations: Vec<GenerationReport>,
}

#[derive(Debug, Serialize)]
pub struct GenerationReport {
    pub generation: u32,
    pub seed: u64,
    /// The robot (1..=9) of the previous generation these are mutants of.
    pub parent: Option<usize>,
    /// The genome file an adopted generation starts from.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub adopted: Option<String>,
    pub robots: Vec<RobotRow>,
    /// 1..=9.
    pub picked: usize,
    /// The picked genome's file.
    pub saved: PathBuf,
}

#[derive(Debug, thiserror::Error)]
pub enum HeadlessError {
    #[error("--generations {0} is outside 1..={MAX_GENERATIONS}")]
    Generations(u32),
    #[error("--seconds {0} is outside (0, {MAX_SECONDS}]")]
    Seconds(f64),
    #[error("--threads {0} is outside 1..={MAX_THREADS}")]
    Threads(usize),
    #[error("--genome given {0} times: a generation holds at most {GENERATION_SIZE}")]
    Genomes(usize),
    #[error(transparent)]
    Save(#[from] SavedGenomesError),
    #[error(transparent)]
    File(#[from] storage::FileError),
}

pub fn validate(options: &Options) -> Result<(), HeadlessError> {
    if !(1..=MAX_GENERATIONS).contains(&options.generations) {
        return Err(HeadlessError::Generations(options.generations));
    }
    check_seconds(options.seconds)?;
    if options.genomes.len() > GENERATION_SIZE {
        return Err(HeadlessError::Genomes(options.genomes.len()));
    }
    if !(1..=MAX_THREADS).contains(&options.threads) {
        return Err(HeadlessError::Threads(options.threads));
    }
    Ok(())
}

/// A run's simulated seconds are in (0, [`MAX_SECONDS`]].
pub fn check_seconds(seconds: f64) -> Result<(), HeadlessError> {
    if seconds > 0.0 && seconds <= MAX_SECONDS {
        Ok(())
    } else {
        Err(HeadlessError::Seconds(seconds))
    }
}

/// The genome files to start from, read before anything is written.
fn outsiders(options: &Options) -> Result<Vec<Outsider>, HeadlessError> {
    options
        .genomes
        .iter()
        .map(|path| Ok(saved_genomes::outsider(storage::load(path)?, path)))
        .collect()
}

/// Runs every generation, saving each picked genome into `options.out`.
pub fn run(options: &Options) -> Result<Report, HeadlessError> {
    validate(options)?;
    let outsiders = outsiders(options)?;
    saved_genomes::create_dir(&options.out)?;
    let steps = steps_in(options.seconds);
    let bar = progress_bar(options, steps);
    let session_file = options.out.join(SESSION_FILE);
    let mut app = headless_app_on(Population::random(options.settings), options.threads);
    if !outsiders.is_empty() {
        // Adopted as Load adopts: generation 1, on top of the seed's generation 0.
        app.world_mut().write_message(Breed::Adopt(outsiders));
    }
    let mut generations: Vec<GenerationReport> = Vec::new();
    for g in 0..options.generations {
        app.update(); // spawns the generation; the clock restarts at 0
        run_steps_with(&mut app, steps, |step| {
            let done = u64::from(g) * steps + step;
            if done.is_multiple_of(30) {
                bar.set_position(done);
            }
        });
        let report = generation_report(app.world_mut(), options)?;
        let mut session = app.world_mut().resource_mut::<Session>();
        session.pick(report.picked - 1);
        // After every generation, so a run stopped half-way still opens where it was.
        storage::save_session(&session_file, &session)?;
        if g + 1 < options.generations {
            bar.set_message(format!("generation {}", g + 1));
            app.world_mut().write_message(Breed::Evolve(report.picked - 1));
        }
        generations.push(report);
    }
    bar.finish_and_clear();
    Ok(Report {
        seed: options.settings.seed,
        seconds: steps as f64 / PHYSICS_HZ,
        pick: options.pick.to_string(),
        settings: options.settings,
        generations,
    })
}

/// The generation that has just run: its rows, the robot the rule picks, saved.
fn generation_report(world: &mut World, options: &Options) -> Result<GenerationReport, HeadlessError> {
    world.resource_scope(|world, population: Mut<Population>| report_on(world, &population, options))
}

fn report_on(
    world: &mut World,
    population: &Population,
    options: &Options,
) -> Result<GenerationReport, HeadlessError> {
    let robots: Vec<RobotRow> = measured_robots(world)
        .into_iter()
        .map(|(robot, m)| RobotRow::of(robot.slot, &population.robots()[robot.slot]).with_run(robot, m))
        .collect();
    let runs: Vec<RunRow> = robots.iter().filter_map(|r| r.run.clone()).collect();
    let picked = pick(options.pick, &runs, population.current().seed);
    let saved = saved_genomes::save_robot(&options.out, population, picked)?;
    Ok(GenerationReport {
        generation: population.generation(),
        seed: population.current().seed,
        parent: population.current().parent.map(|p| p.slot + 1),
        adopted: population.current().source.clone(),
        robots,
        picked: picked + 1,
        saved,
    })
}

fn progress_bar(options: &Options, steps: u64) -> ProgressBar {
    if !options.progress {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(u64::from(options.generations) * steps);
    bar.set_style(
        ProgressStyle::with_template("{msg} [{wide_bar}] {pos}/{len} steps, {eta} left")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    bar.set_message("generation 0");
    bar
}

/// The 0-based slot `rule` picks; `seed` is the generation's.
pub fn pick(rule: Pick, robots: &[RunRow], seed: u64) -> usize {
    match rule {
        Pick::Slot(k) => k.min(robots.len().saturating_sub(1)),
        Pick::Farthest => farthest_first(robots)
            .into_iter()
            .find(|&k| !robots[k].unstable)
            .unwrap_or(0),
        // Stream 9 of the generation's seed: slots 0..9 use streams 0..9 for their draws.
        Pick::Random => slot_rng(seed, GENERATION_SIZE).random_range(0..robots.len().max(1)),
    }
}

/// Slots best first by the farthest rule: stable robots before unstable ones, those whose
/// joints held before those whose did not, then the larger displacement, and ties to the
/// lower number, so the order is reproducible.
pub fn farthest_first(robots: &[RunRow]) -> Vec<usize> {
    let key = |k: usize| (!robots[k].unstable, !robots[k].joints_gave_way());
    let mut slots: Vec<usize> = (0..robots.len()).collect();
    slots.sort_by(|&a, &b| {
        key(b)
            .cmp(&key(a))
            .then(robots[b].displacement_m.total_cmp(&robots[a].displacement_m))
            .then(a.cmp(&b))
    });
    slots
}

/// The per-generation tables; the same rows `--json` prints. Saved paths are left out, so
/// two runs of one command print identical text (the paths go to stderr).
pub fn write_tables(out: &mut impl Write, report: &Report) -> io::Result<()> {
    let s = &report.settings;
    writeln!(
        out,
        "headless: seed {}, {:.2} s per generation, pick {}, mutation rate {}, {} steps, {} stem cells",
        report.seed,
        report.seconds,
        report.pick,
        s.rate.get(),
        s.params.max_steps,
        s.params.max_stem_cells
    )?;
    for g in &report.generations {
        let origin = match (g.parent, &g.adopted) {
            (Some(p), _) => format!("mutants of robot {p} of generation {}", g.generation - 1),
            (None, Some(file)) => format!("adopted {file}, unchanged as robot 1, and its mutants"),
            (None, None) => "random".to_string(),
        };
        writeln!(out, "\ngeneration {} (seed {}, {origin})", g.generation, g.seed)?;
        report::write_runs(out, &g.robots, g.picked)?;
        writeln!(out, "picked robot {} ({})", g.picked, report.pick)?;
    }
    Ok(())
}
