//! The command line: clap parses, [`run`] dispatches to one function per subcommand, grouped
//! by concern in the files beside this one, each with the text it prints. Every failure
//! becomes one line on stderr and a non-zero exit; nothing here panics on user input.

pub mod args;
pub mod control;
pub mod export;
pub mod genomes;
pub mod headless;
mod learn;
mod notes;
pub mod population;
mod progress;
pub mod search;
mod sessions;
pub mod surveys;

pub use args::*;

use crate::export::ExportError;
use crate::export::picture::PictureError;
use crate::files::FileError;
use crate::files::saved_genomes::SavedGenomesError;
use crate::model::{DEFAULT_MAX_STEM_CELLS, DEFAULT_MAX_STEPS, ParamsError, RateError};
use crate::runs::headless::HeadlessError;
use crate::view::{GuiError, GuiRequest};
use clap::{Parser, Subcommand};
use std::io::{self, Write};
use std::path::Path;
use std::process::ExitCode;

#[derive(Parser, Debug)]
#[command(
    name = "watchmaker",
    version,
    about = "Breed modular robots grown by a gene regulatory network"
)]
pub struct Cli {
    #[command(subcommand)]
    pub command: Option<Command>,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Draw a random genome from a seed (RON on stdout unless --json or -o FILE.json).
    RandomGenome(RandomGenomeArgs),
    /// Grow a genome and print its body plan and growth log (FILE or - for stdin).
    Develop(DevelopArgs),
    /// Write a mutant of a genome (never a clone of it).
    Mutate(MutateArgs),
    /// Convert a genome file between RON and JSON, by the extensions of IN and OUT.
    Convert(ConvertArgs),
    /// What changed from a parent genome to a child: proteins, beta and delta, hormone
    /// checkpoints by surface, and the body plan (each grown with its own file's parameters).
    Diff(DiffArgs),
    /// The nine robots of generation 0, with the viability filter.
    Population(PopulationArgs),
    /// Open the window (also what `watchmaker` alone does).
    Gui(GuiArgs),
    /// Run generations without a window: simulate, pick a parent by rule, evolve, repeat.
    Headless(HeadlessArgs),
    /// What each robot needs from the physics solver: every robot of generation 0 (or of a
    /// genome adopted as Load does) run alone with each candidate of passes x sweeps, with
    /// the wall time and how well its joints held.
    Effort(EffortArgs),
    /// Everything to build a robot from real blocks: its blueprint (JSON, and CSV tables of
    /// blocks, hinges and latches), parts list, assembly steps, glTF and STL meshes, and
    /// the genome itself (RON and JSON), into a folder (created if missing).
    Export(ExportArgs),
    /// Pictures of genomes' body plans without simulating them, rendered offscreen (a GPU
    /// or software Vulkan is needed, no window), one PNG each into a folder; `--sheet`
    /// also tiles them into `sheet.png`.
    Render(RenderArgs),
    /// What random genomes grow into: the distribution of sizes, hinges, shape classes,
    /// symmetry and regularity, over every genome and over those the viability filter keeps,
    /// developed on every core.
    Stats(StatsArgs),
    /// What a robot is dropped into alone on a task, as `evolve` drops it: its drop point,
    /// the level square about it, the terraces' boxes, the height field and the ball, as
    /// JSON.
    Arena(ArenaCommandArgs),
    /// Every hinge's target at every 20 Hz tick from t = 5 s, from the genome alone (no
    /// physics): the controller's schedule, as rows of bars or as JSON.
    Control(ControlCommandArgs),
    /// Automated evolution: a (mu + lambda) search for distance or novelty, every
    /// evaluation the robot alone in its world, on every core; one folder per run with its
    /// curve (evolution.csv), its best genome and a session of its best nine bodies.
    Evolve(EvolveArgs),
    /// Learn a gait for one body with CMA-ES: a period and an amplitude and phase per
    /// actuated hinge, tried in the robot's own world; writes learned.ron (the genome with its
    /// gait) and learning.csv, and resumes where it was stopped.
    Learn(LearnArgs),
    /// Two folders of runs compared at checkpoints of evaluations: medians, quartiles, the
    /// Mann-Whitney U test and the Vargha-Delaney A12.
    Compare(CompareArgs),
    /// A session's tree of generations (picks, automated runs and their best fitness), and
    /// with --export G.K one of its robots written as a genome file.
    Session(SessionArgs),
}

/// Everything a command can fail with; each prints as one line.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    #[error(transparent)]
    File(#[from] FileError),
    #[error(transparent)]
    SavedGenomes(#[from] SavedGenomesError),
    #[error(transparent)]
    Headless(#[from] HeadlessError),
    #[error(transparent)]
    Effort(#[from] crate::runs::effort::EffortError),
    #[error(transparent)]
    Gui(#[from] GuiError),
    #[error(transparent)]
    Export(#[from] ExportError),
    #[error(transparent)]
    Picture(#[from] PictureError),
    #[error(transparent)]
    Params(#[from] ParamsError),
    #[error(transparent)]
    Rate(#[from] RateError),
    #[error(transparent)]
    Viability(#[from] crate::model::ViabilityError),
    #[error(transparent)]
    RunFolder(#[from] crate::runs::run_folder::RunFolderError),
    #[error(transparent)]
    Plan(#[from] crate::breeding::PlanError),
    #[error(transparent)]
    Compare(#[from] crate::runs::compare::CompareError),
    #[error("--plot {0}: the figure is a PNG, its name must end in .png")]
    NotPng(String),
    #[error(transparent)]
    DirectController(#[from] args::DirectController),
    #[error(transparent)]
    Session(#[from] crate::breeding::SessionError),
    #[error("{0}")]
    NoSuchGeneration(String),
    #[error("--drop {drop}: a robot dropped {drops} times has drops 0..{drops}")]
    NoSuchDrop { drop: u32, drops: u32 },
    #[error("--json conflicts with an output file ending in .ron")]
    JsonToRon,
    #[error("{0}: the output needs a .ron or .json extension")]
    NoFormat(String),
    #[error("{}", interrupted(.run, .done, .folder))]
    Interrupted {
        run: u64,
        /// The last generation whose state was written.
        done: Option<u32>,
        folder: String,
    },
    #[error("{}", learning_interrupted(.done, .folder))]
    LearningInterrupted {
        /// CMA-ES generations whose state was written.
        done: usize,
        folder: String,
    },
    #[error(transparent)]
    Learn(#[from] crate::breeding::LearnPlanError),
    #[error(transparent)]
    LearnFolder(#[from] crate::runs::learn_folder::LearnFolderError),
    #[error("writing output: {0}")]
    Io(#[from] io::Error),
}

fn interrupted(run: &u64, done: &Option<u32>, folder: &str) -> String {
    match done {
        Some(g) => format!(
            "interrupted: run {run} stopped; its state after generation {g} is in {folder}: give the same command again to resume it"
        ),
        None => format!(
            "interrupted: run {run} stopped before its first generation was done; the same command starts it again"
        ),
    }
}

fn learning_interrupted(done: &usize, folder: &str) -> String {
    match done {
        0 => "interrupted: the learning stopped before its first generation was done; the same command starts it again".into(),
        g => format!(
            "interrupted: the learning stopped; its state after generation {g} is in {folder}: give the same command again to resume it"
        ),
    }
}

/// Runs the command line; the binary's `main` is just this.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    // The window keeps Bevy's own Ctrl-C handler; a process has one.
    if matches!(cli.command, Some(Command::Evolve(_) | Command::Learn(_))) {
        progress::stop_on_signals();
    }
    let mut out = io::stdout().lock();
    match run(cli, &mut out) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e @ (CliError::Interrupted { .. } | CliError::LearningInterrupted { .. })) => {
            let _ = writeln!(io::stderr(), "watchmaker: {e}");
            // The shell's code for a process ended by SIGINT.
            ExitCode::from(130)
        }
        // `watchmaker develop g.ron | head` closes the pipe early: not an error.
        Err(CliError::Io(e)) if e.kind() == io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            let _ = writeln!(io::stderr(), "watchmaker: error: {e}");
            ExitCode::FAILURE
        }
    }
}

pub fn run(cli: Cli, out: &mut impl Write) -> Result<(), CliError> {
    // No subcommand is `watchmaker gui` with its defaults.
    let command = cli
        .command
        .unwrap_or_else(|| match Cli::parse_from(["watchmaker", "gui"]).command {
            Some(gui) => gui,
            None => unreachable!("`gui` parses as the gui command"),
        });
    match command {
        Command::Gui(args) => gui(args, out),
        Command::RandomGenome(args) => genomes::random_genome(&args, out),
        Command::Develop(args) => genomes::develop(&args, out),
        Command::Mutate(args) => genomes::mutate(&args, out),
        Command::Convert(args) => genomes::convert(&args),
        Command::Diff(args) => genomes::diff(&args, out),
        Command::Population(args) => population::population(&args, out),
        Command::Headless(args) => headless::headless(args, out),
        Command::Effort(args) => surveys::effort(&args, out),
        Command::Export(args) => export::export(&args, out),
        Command::Render(args) => export::render(&args, out),
        Command::Stats(args) => surveys::stats(&args, out),
        Command::Control(args) => control::control(&args, out),
        Command::Arena(args) => control::arena(&args, out),
        Command::Evolve(args) => search::evolve(&args, out),
        Command::Compare(args) => search::compare(&args, out),
        Command::Learn(args) => learn::learn(&args, out),
        Command::Session(args) => sessions::session(&args, out),
    }
}

fn gui(args: GuiArgs, out: &mut impl Write) -> Result<(), CliError> {
    out.flush()?;
    let (controller, encoding) = args.control.chosen()?;
    let task = args.control.task.or_file(None);
    let request = GuiRequest {
        open: args.file,
        session: args.session,
        seed: args.seed,
        select: args.select,
        replay_step: args.replay_step,
        screenshot: args.screenshot,
        after_frames: args.after_frames,
        saved_genomes: args.saved_genomes,
        controller,
        encoding,
        task,
        min_moving_hinges: args.min_moving_hinges,
        max_lines: args.max_lines,
        search_plan: crate::breeding::SearchPlan {
            population: args.auto_population as usize,
            generations: args.auto_generations,
            seconds: args.auto_seconds,
            fitness: args
                .auto_fitness
                .unwrap_or(crate::breeding::Fitness::default_for(task)),
            drops: args.auto_drops,
        },
        learn_plan: crate::breeding::LearnPlan {
            evaluations: args.learn_tries,
            seconds: args.learn_seconds,
            drops: args.learn_drops,
            ..crate::breeding::LearnPlan::default()
        },
    };
    Ok(crate::view::run(request.check()?)?)
}

/// Says on stderr which file was written, and that it is not the one asked for when that
/// name was taken.
fn note_written(asked: &Path, written: &Path) {
    let note = if asked == written {
        format!("wrote {}", written.display())
    } else {
        format!("{} exists; wrote {} instead", asked.display(), written.display())
    };
    let _ = writeln!(io::stderr(), "{note}");
}

/// Defaults shown in `--help` come from the model; these keep the doc strings honest.
const _: () = assert!(DEFAULT_MAX_STEPS == 20 && DEFAULT_MAX_STEM_CELLS == 10);
