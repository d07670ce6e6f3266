//! The headless mode: the same sim plugins on `MinimalPlugins`, run generation after
//! generation with a robot picked by `--pick` instead of by eye, as fast as the CPU allows.

use super::rows::{RobotRow, RunRow};
use crate::breeding::pick;
use crate::breeding::{Outsider, Pick, Population, Session, Settings};
use crate::files::saved_genomes::{self, SavedGenomesError};
use crate::files::{self, FileError};
use crate::model::GENERATION_SIZE;
use crate::sim::breed::{Breed, Current};
use crate::sim::monitor::measured_robots;
use crate::sim::physics::{PHYSICS_HZ, steps_in};
use crate::sim::solver::SolverEffort;
use crate::sim::{headless_app_on, run_steps_with};
use bevy::prelude::*;
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::path::PathBuf;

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
    /// How the worlds are solved: the solver rule, or one solver for every robot (to breed with a
    /// candidate, as `effort` measures one).
    pub effort: SolverEffort,
    pub progress: bool,
}

/// The lineage of a run, as a session file in `--out` (what `gui --session` will open).
pub const SESSION_FILE: &str = "session.ron";

/// Upper bounds that keep a typo from running for days.
pub const MAX_GENERATIONS: u32 = 100_000;
pub const MAX_SECONDS: f64 = 3_600.0;
pub const MAX_THREADS: usize = 256;

/// A whole run: what `headless --json` prints.
#[derive(Debug, Serialize)]
pub struct HeadlessRun {
    pub seed: u64,
    pub seconds: f64,
    pub pick: String,
    pub settings: Settings,
    pub generations: Vec<GenerationRun>,
}

/// One generation of a run: its robots' rows and the one picked.
#[derive(Debug, Serialize)]
pub struct GenerationRun {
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
    File(#[from] FileError),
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
/// The genome files, each on the run's task (which may not be the one it was bred on).
fn outsiders(options: &Options) -> Result<Vec<Outsider>, HeadlessError> {
    options
        .genomes
        .iter()
        .map(|path| {
            let outsider = saved_genomes::outsider(files::load(path)?, path);
            Ok(Outsider {
                task: options.settings.task,
                ..outsider
            })
        })
        .collect()
}

/// Runs every generation, saving each picked genome into `options.out`.
pub fn run(options: &Options) -> Result<HeadlessRun, HeadlessError> {
    validate(options)?;
    let outsiders = outsiders(options)?;
    saved_genomes::create_dir(&options.out)?;
    let steps = steps_in(options.seconds);
    let bar = progress_bar(options, steps);
    let session_file = options.out.join(SESSION_FILE);
    let mut app = headless_app_on(Population::random(options.settings), options.threads);
    app.insert_resource(options.effort);
    if !outsiders.is_empty() {
        // Adopted as Load adopts: generation 1, on top of the seed's generation 0.
        app.world_mut().write_message(Breed::Adopt(outsiders));
    }
    let mut generations: Vec<GenerationRun> = Vec::new();
    for g in 0..options.generations {
        app.update(); // spawns the generation; the clock restarts at 0
        run_steps_with(&mut app, steps, |step| {
            let done = u64::from(g) * steps + step;
            if done.is_multiple_of(30) {
                bar.set_position(done);
            }
        });
        let run = generation_run(app.world_mut(), options)?;
        let mut session = app.world_mut().resource_mut::<Current<Session>>();
        session.pick(run.picked - 1);
        // After every generation, so a run stopped half-way still opens where it was.
        files::save_session(&session_file, &session)?;
        if g + 1 < options.generations {
            bar.set_message(format!("generation {}", g + 1));
            app.world_mut().write_message(Breed::Mutants(run.picked - 1));
        }
        generations.push(run);
    }
    bar.finish_and_clear();
    Ok(HeadlessRun {
        seed: options.settings.seed,
        seconds: steps as f64 / PHYSICS_HZ,
        pick: options.pick.to_string(),
        settings: options.settings,
        generations,
    })
}

/// The generation that has just run: its rows, the robot the pick chooses, saved.
fn generation_run(world: &mut World, options: &Options) -> Result<GenerationRun, HeadlessError> {
    world.resource_scope(|world, population: Mut<Current<Population>>| rows_of(world, &population, options))
}

fn rows_of(
    world: &mut World,
    population: &Population,
    options: &Options,
) -> Result<GenerationRun, HeadlessError> {
    let robots: Vec<RobotRow> = measured_robots(world)
        .into_iter()
        .map(|(robot, m)| RobotRow::of(robot.slot, &population.robots()[robot.slot]).with_run(robot, m))
        .collect();
    let runs: Vec<RunRow> = robots.iter().filter_map(|r| r.run.clone()).collect();
    let picked = pick(options.pick, &runs, population.current().seed);
    let saved = saved_genomes::save_robot(&options.out, population, picked)?;
    Ok(GenerationRun {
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
