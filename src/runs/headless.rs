//! The headless mode: the same sim plugins on `MinimalPlugins`, run generation after
//! generation with a robot picked by `--pick` instead of by eye, as fast as the CPU allows.

use super::headless_folder::{self, HeadlessArguments, HeadlessFolderError, RunSoFar};
pub use super::rows::{GenerationRun, HeadlessRun};
use super::rows::{RobotRow, RunRow};
use super::run_folder::{self, RunFolderError};
use crate::breeding::pick;
use crate::breeding::{Outsider, Pick, Population, Session, Settings};
use crate::files::saved_genomes;
use crate::files::{self, FileError};
use crate::model::GENERATION_SIZE;
use crate::sim::breed::{Breed, BreedRefused, Current};
use crate::sim::monitor::measured_robots;
use crate::sim::physics::{PHYSICS_HZ, steps_in};
use crate::sim::solver::SolverEffort;
use crate::sim::{headless_app_on, run_steps_with};
use bevy::prelude::*;
use indicatif::{ProgressBar, ProgressStyle};
use std::cmp::Ordering;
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

/// Upper bounds that keep a typo from running for days.
pub const MAX_GENERATIONS: u32 = 100_000;
pub const MAX_SECONDS: f64 = 3_600.0;
pub const MAX_THREADS: usize = 256;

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
    File(#[from] FileError),
    #[error(transparent)]
    Folder(#[from] HeadlessFolderError),
    #[error(transparent)]
    Lock(#[from] RunFolderError),
    #[error(transparent)]
    Refused(#[from] BreedRefused),
    #[error("{folder}: holds {done} generations, more than --generations {asked}")]
    Longer { folder: String, done: u32, asked: u32 },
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

/// What the run is asked for, its genome files read (each on the run's task, which may not
/// be the one it was bred on) before anything is written.
fn arguments(options: &Options) -> Result<HeadlessArguments, HeadlessError> {
    let genomes = options
        .genomes
        .iter()
        .map(|path| {
            let outsider = saved_genomes::outsider(files::load(path)?, path);
            Ok(Outsider {
                task: options.settings.task,
                ..outsider
            })
        })
        .collect::<Result<Vec<_>, HeadlessError>>()?;
    Ok(HeadlessArguments {
        settings: options.settings,
        seconds: options.seconds,
        pick: options.pick.to_string(),
        genomes,
        solver: options.effort,
    })
}

/// Runs every generation not yet in `options.out`, writing each into it (so a run stopped
/// half-way goes on from where it was), and returns the whole run; `note` hears whether it
/// goes on from a folder's run or finds it finished.
pub fn run(options: &Options, note: impl Fn(&str)) -> Result<HeadlessRun, HeadlessError> {
    validate(options)?;
    let arguments = arguments(options)?;
    let lock = run_folder::lock(&options.out)?;
    let so_far = headless_folder::open(&options.out, &arguments)?;
    let run = match start(options, so_far, note)? {
        Start::Finished(run) => run,
        Start::From { run, session } => breed_on(options, &arguments, run, session)?,
    };
    lock.release();
    Ok(run)
}

/// Where a run starts from.
enum Start {
    /// The folder's run has every generation asked for.
    Finished(HeadlessRun),
    /// The generations so far, and the lineage to breed on from (none for a new run).
    From {
        run: HeadlessRun,
        session: Option<Session>,
    },
}

fn start(options: &Options, so_far: Option<RunSoFar>, note: impl Fn(&str)) -> Result<Start, HeadlessError> {
    let Some(s) = so_far else {
        let run = new_run(options, steps_in(options.seconds));
        return Ok(Start::From { run, session: None });
    };
    let (done, folder) = (s.run.generations.len() as u32, options.out.display());
    match done.cmp(&options.generations) {
        Ordering::Greater => Err(HeadlessError::Longer {
            folder: folder.to_string(),
            done,
            asked: options.generations,
        }),
        Ordering::Equal => {
            note(&format!("{folder}: finished, left alone"));
            Ok(Start::Finished(s.run))
        }
        Ordering::Less => {
            note(&format!("resuming after generation {} from {folder}", done - 1));
            let session = Some(s.session);
            Ok(Start::From { run: s.run, session })
        }
    }
}

/// Runs the generations after `run`'s, the first made from `session`'s last pick (or, with
/// no session, from the seed), each written into the folder as it ends.
fn breed_on(
    options: &Options,
    arguments: &HeadlessArguments,
    mut run: HeadlessRun,
    session: Option<Session>,
) -> Result<HeadlessRun, HeadlessError> {
    let done = run.generations.len() as u32;
    let steps = steps_in(options.seconds);
    let bar = progress_bar(options, steps, done);
    let last_pick = run.generations.last().map(|g| g.picked - 1);
    let mut app = app_going_on(options, arguments, session.zip(last_pick));
    for g in done..options.generations {
        app.update(); // spawns the generation; the clock restarts at 0
        if let Some(e) = refused(app.world()) {
            return Err(e.into());
        }
        run_steps_with(&mut app, steps, |step| {
            let at = u64::from(g) * steps + step;
            if at.is_multiple_of(30) {
                bar.set_position(at);
            }
        });
        let generation = generation_run(app.world_mut(), options)?;
        let picked = generation.picked - 1;
        run.generations.push(generation);
        let world = app.world_mut();
        world.resource_mut::<Current<Session>>().pick(picked);
        let (session, population) = (
            world.resource::<Current<Session>>(),
            world.resource::<Current<Population>>(),
        );
        headless_folder::write(&options.out, arguments, population, session, &run)?;
        if g + 1 < options.generations {
            bar.set_message(format!("generation {}", g + 1));
            app.world_mut().write_message(Breed::Mutants(picked));
        }
    }
    bar.finish_and_clear();
    Ok(run)
}

/// What the breeding refused in the update just run (a lineage that does not regrow as it
/// grew, say): the generation asked for was not made, so the run cannot go on.
fn refused(world: &World) -> Option<BreedRefused> {
    let refusals = world.resource::<Messages<BreedRefused>>();
    refusals.iter_current_update_messages().next().cloned()
}

/// A run with no generation yet.
fn new_run(options: &Options, steps: u64) -> HeadlessRun {
    HeadlessRun {
        seed: options.settings.seed,
        seconds: steps as f64 / PHYSICS_HZ,
        pick: options.pick.to_string(),
        settings: options.settings,
        generations: Vec::new(),
    }
}

/// The app whose next update spawns the run's next generation: generation 0 of the seed (or
/// the genome files, adopted as Load adopts them: generation 1, on top of it), or the mutants
/// of a lineage's last pick (0-based).
fn app_going_on(options: &Options, arguments: &HeadlessArguments, lineage: Option<(Session, usize)>) -> App {
    let mut app = headless_app_on(Population::random(options.settings), options.threads);
    app.insert_resource(options.effort);
    let world = app.world_mut();
    match lineage {
        Some((session, last_pick)) => {
            world.write_message(Breed::Resume(Box::new(session)));
            world.write_message(Breed::Mutants(last_pick));
        }
        None if !arguments.genomes.is_empty() => {
            world.write_message(Breed::Adopt(arguments.genomes.clone()));
        }
        None => {}
    }
    app
}

/// The generation that has just run: its rows and the robot the pick chooses.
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
    Ok(GenerationRun {
        generation: population.generation(),
        seed: population.current().seed,
        parent: population.current().parent.map(|p| p.slot + 1),
        adopted: population.current().source.clone(),
        robots,
        picked: picked + 1,
        saved: headless_folder::pick_path(&options.out, population.generation(), picked),
    })
}

fn progress_bar(options: &Options, steps: u64, done: u32) -> ProgressBar {
    if !options.progress {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(u64::from(options.generations) * steps);
    bar.set_style(
        ProgressStyle::with_template("{msg} [{wide_bar}] {pos}/{len} steps, {eta} left")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    bar.set_position(u64::from(done) * steps);
    bar.set_message(format!("generation {done}"));
    bar
}
