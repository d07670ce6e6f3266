//! The command line's arguments as clap parses them: each command's own, and the groups
//! several commands share (development parameters, mutation rate, viability, output file).

use crate::breeding::{LearnPlan, Pick, SearchPlan};
use crate::files::SAVED_GENOMES_DIR;
use crate::model::{
    Controller, DEFAULT_RATE, DevParams, Encoding, MutationRate, ParamsError, RateError, Task, Viability,
    ViabilityError,
};
use crate::sim::arena::DropSide;
use crate::sim::solver::SolverEffort;
use clap::Args;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct RandomGenomeArgs {
    #[arg(long)]
    pub seed: u64,
    /// grn (the paper's genome) or direct (a tree of cubes and servos, one gene per module).
    #[arg(long, default_value_t = Encoding::Grn)]
    pub encoding: Encoding,
    #[command(flatten)]
    pub output: OutputArgs,
    #[command(flatten)]
    pub dev: DevArgs,
}

#[derive(Args, Debug)]
pub struct DevelopArgs {
    pub file: PathBuf,
    /// Print the body plan and the growth log as JSON.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub dev: DevArgs,
}

#[derive(Args, Debug)]
pub struct MutateArgs {
    pub file: PathBuf,
    #[arg(long)]
    pub seed: u64,
    #[command(flatten)]
    pub rate: RateArgs,
    #[command(flatten)]
    pub output: OutputArgs,
}

#[derive(Args, Debug)]
pub struct ConvertArgs {
    pub input: PathBuf,
    pub output: PathBuf,
}

#[derive(Args, Debug)]
pub struct DiffArgs {
    pub parent: PathBuf,
    pub child: PathBuf,
    /// Print the difference as JSON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct PopulationArgs {
    #[arg(long)]
    pub seed: u64,
    /// Print the generation as JSON.
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub viability: ViabilityArgs,
    #[command(flatten)]
    pub control: ControlArgs,
    /// Also save the nine genomes into this folder (created if missing).
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub dev: DevArgs,
}

#[derive(Args, Debug)]
pub struct HeadlessArgs {
    /// Seed of generation 0 (later generations derive theirs from it).
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[arg(long, default_value_t = 1)]
    pub generations: u32,
    /// Simulated seconds per generation (5 s settling, then the 6 s cycle).
    #[arg(long, default_value_t = 11.0, allow_negative_numbers = true)]
    pub seconds: f64,
    /// Parent of the next generation: a robot 1..=9, farthest or random.
    #[arg(long, default_value = "farthest")]
    pub pick: Pick,
    /// Print the results as JSON instead of tables.
    #[arg(long)]
    pub json: bool,
    /// Folder for the picked genomes, the lineage and the run so far (default
    /// saved_genomes/headless-<UTC timestamp>); a killed run goes on in it.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Start from this genome file (robot 1, unchanged; its mutants fill the other slots).
    /// Repeat for up to nine: each further file takes the next slot unchanged.
    #[arg(long = "genome", value_name = "FILE")]
    pub genomes: Vec<PathBuf>,
    /// Threads that step the nine robots' worlds (default: every core); the results are
    /// the same for any count.
    #[arg(long)]
    pub threads: Option<usize>,
    /// How every world is solved, as `effort --solver` names it (default: rule).
    #[arg(long, value_name = "SOLVER", default_value = "rule")]
    pub solver: SolverEffort,
    #[command(flatten)]
    pub rate: RateArgs,
    #[command(flatten)]
    pub viability: ViabilityArgs,
    #[command(flatten)]
    pub control: ControlArgs,
    #[command(flatten)]
    pub dev: DevArgs,
}

#[derive(Args, Debug)]
pub struct EffortArgs {
    /// Adopt this genome (robot 1, and eight mutants) instead of generation 0.
    #[arg(conflicts_with = "session")]
    pub genome: Option<PathBuf>,
    /// Every robot of every generation of this session file (a bred lineage).
    #[arg(long)]
    pub session: Option<PathBuf>,
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Simulated seconds per run.
    #[arg(long, default_value_t = 11.0)]
    pub seconds: f64,
    /// Runs of each robot and candidate, run k turned by k/N of a turn about the vertical
    /// and every odd one solved with twice the candidate's passes (as `evolve --drops` scores
    /// a robot: its smallest displacement).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=16))]
    pub drops: u32,
    /// A candidate to try, repeatable (default: the standard list): PxS passes x sweeps,
    /// mb before for a multibody; after it, in this order, w for warm-started joints, p for
    /// speculative limits, f for fast rotation, cN for a corrective speed of N rad/s, sN for
    /// N substeps (8x4, mb8x1, 12x12w, 8x8pfc30, 8x4s2); or rule for the rule's choice.
    #[arg(long = "solver", value_name = "SOLVER")]
    pub solvers: Vec<SolverEffort>,
    /// Only the robots of at least this many joints.
    #[arg(long)]
    pub min_joints: Option<usize>,
    /// Only the robots of at most this many joints.
    #[arg(long)]
    pub max_joints: Option<usize>,
    /// Only robot K of generation G, as G.K (repeatable).
    #[arg(long = "robot", value_name = "G.K")]
    pub robots: Vec<RobotAddress>,
    /// Runs at a time (their wall times then share the machine).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=256))]
    pub jobs: u64,
    #[command(flatten)]
    pub task: TaskArgs,
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct ArenaCommandArgs {
    pub genome: PathBuf,
    #[command(flatten)]
    pub task: TaskArgs,
    /// Drop K of N (`--drops N`, default 1): turned by K/N of a turn about the vertical, as
    /// `evolve` drops a robot (K from 0).
    #[arg(long, default_value_t = 0)]
    pub drop: u32,
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=16))]
    pub drops: u32,
    /// Print the arena whole, as JSON (else a summary).
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct ExportArgs {
    pub genome: PathBuf,
    #[arg(long)]
    pub out: PathBuf,
    /// Write only the robot as a MuJoCo model (MJCF), `<name>-mujoco.xml`.
    #[arg(long)]
    pub mjcf: bool,
}

#[derive(Args, Debug)]
pub struct RenderArgs {
    #[arg(required = true)]
    pub genomes: Vec<PathBuf>,
    #[arg(long)]
    pub out: PathBuf,
    /// Picture size in pixels, WxH.
    #[arg(long, default_value = "480x360", value_parser = parse_size)]
    pub size: (u32, u32),
    #[arg(long)]
    pub sheet: bool,
}

#[derive(Args, Debug)]
pub struct StatsArgs {
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    pub genomes: u64,
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub dev: DevArgs,
}

#[derive(Args, Debug)]
pub struct GuiArgs {
    /// A genome file to start from (as Load does) or a session file to reopen.
    #[arg(conflicts_with = "session")]
    pub file: Option<PathBuf>,
    /// Reopen this session file where it was left, and keep autosaving into it.
    #[arg(long, conflicts_with = "seed")]
    pub session: Option<PathBuf>,
    /// Seed of generation 0.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Save the window as this PNG after --after-frames frames, then exit.
    #[arg(long)]
    pub screenshot: Option<PathBuf>,
    /// Frames to render before the screenshot; each frame is one 1/60 s physics step then.
    #[arg(long, requires = "screenshot", default_value_t = 400)]
    pub after_frames: u32,
    /// Select robot K (1..=9) and follow it with the camera.
    #[arg(long)]
    pub select: Option<usize>,
    /// Open the growth replay of the selected robot at step S.
    #[arg(long, requires = "select")]
    pub replay_step: Option<usize>,
    /// Folder for Save, Load and Export.
    #[arg(long, default_value = SAVED_GENOMES_DIR)]
    pub saved_genomes: PathBuf,
    /// The controller of generation 0 and of New random (a loaded genome or session keeps
    /// its own).
    #[command(flatten)]
    pub control: ControlArgs,
    /// Redraw robots with fewer moving hinges than this in New random and Breed (0: no
    /// minimum).
    #[arg(long, default_value_t = Viability::default().min_moving_hinges)]
    pub min_moving_hinges: usize,
    /// At most K of the nine of generation 0 and of New random may be lines, bodies one
    /// block wide (0..=9; 9 is no limit). Mutants are drawn with the same limit.
    #[arg(long, value_name = "K", default_value_t = crate::view::WINDOW_MAX_LINES)]
    pub max_lines: usize,
    /// Evolve automatically (A): generations of children after the first, each of
    /// --auto-population (all can be changed in the panel).
    #[arg(long, default_value_t = SearchPlan::default().generations, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub auto_generations: u32,
    /// Evolve automatically (A): mu = lambda.
    #[arg(long, default_value_t = SearchPlan::default().population as u64, value_parser = clap::value_parser!(u64).range(2..=200))]
    pub auto_population: u64,
    /// Evolve automatically (A): simulated seconds per evaluation.
    #[arg(long, default_value_t = SearchPlan::default().seconds, value_parser = parse_evaluation_seconds)]
    pub auto_seconds: f64,
    /// Evolve automatically (A): distance, novelty or push (the push task only; its
    /// default there).
    #[arg(long)]
    pub auto_fitness: Option<crate::breeding::Fitness>,
    /// Evolve automatically (A): drops a distance is measured on, each turned about the
    /// vertical, every second one solved twice as hard, the smallest scored.
    #[arg(long, default_value_t = SearchPlan::default().drops, value_parser = clap::value_parser!(u32).range(1..=16))]
    pub auto_drops: u32,
    /// Learn a gait (W): gaits tried (rounded up to whole generations of CMA-ES).
    #[arg(long, default_value_t = LearnPlan::default().evaluations, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    pub learn_tries: u64,
    /// Learn a gait (W): simulated seconds per try.
    #[arg(long, default_value_t = LearnPlan::default().seconds, value_parser = parse_evaluation_seconds)]
    pub learn_seconds: f64,
    /// Learn a gait (W): drops each try is scored on.
    #[arg(long, default_value_t = LearnPlan::default().drops, value_parser = clap::value_parser!(u32).range(1..=16))]
    pub learn_drops: u32,
}

#[derive(Args, Debug)]
pub struct EvolveArgs {
    /// Generation 0 is mutants of this genome (else random genomes of the run's seed).
    #[arg(long)]
    pub from: Option<PathBuf>,
    /// Seed of the search; run k draws from a seed derived from it and k.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    #[command(flatten)]
    pub control: ControlArgs,
    /// mu = lambda: parents kept and children made each generation (2..=10000).
    #[arg(long, default_value_t = 36)]
    pub population: u64,
    /// Generations of children after generation 0 (default 10).
    #[arg(long, conflicts_with = "evaluations")]
    pub generations: Option<u32>,
    /// Evaluations in all, generation 0 included (rounded up to whole generations).
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=100_000_000))]
    pub evaluations: Option<u64>,
    /// Simulated seconds per evaluation (5 s settling, then the controller: more than 5).
    #[arg(long, default_value_t = 20.0, value_parser = parse_evaluation_seconds)]
    pub seconds: f64,
    /// distance (from t = 5 s to the end, 0 when the joints gave way), novelty, or push (how
    /// far the ball went; the push task only). Default: push on the push task, else distance.
    #[arg(long)]
    pub fitness: Option<crate::runs::search::Fitness>,
    /// Drops a distance is measured on, drop k turned by k/N of a turn about the vertical and
    /// every odd one solved with twice the passes: a robot scores its smallest distance (the
    /// same experiment on isotropic ground, so a gait that wins by a solver error does not).
    #[arg(long, default_value_t = SearchPlan::default().drops, value_parser = clap::value_parser!(u32).range(1..=16))]
    pub drops: u32,
    /// Runs, each into DIR/run-<k>/.
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=1000))]
    pub runs: u64,
    /// The number of the first run (so twelve single runs equal one of twelve).
    #[arg(long, default_value_t = 0)]
    pub first_run: u64,
    /// Threads the evaluations run on (default: every core); the results are the same.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=256))]
    pub threads: Option<u64>,
    /// How every evaluation's world is solved, as `effort --solver` names it (default: rule).
    #[arg(long, value_name = "SOLVER", default_value = "rule")]
    pub solver: SolverEffort,
    /// Folder of the runs (default saved_genomes/evolve-<UTC timestamp>).
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub rate: RateArgs,
    #[command(flatten)]
    pub viability: ViabilityArgs,
    #[command(flatten)]
    pub dev: DevArgs,
}

#[derive(Args, Debug)]
pub struct LearnArgs {
    /// A genome file, or with --robot a session file.
    pub file: PathBuf,
    /// Learn for robot K (from 1) of generation G of the session FILE.
    #[arg(long, value_name = "G.K")]
    pub robot: Option<RobotAddress>,
    /// The generation's node when generation G is in several branches (the tree's numbers).
    #[arg(long, requires = "robot")]
    pub node: Option<usize>,
    /// Gaits tried in all (rounded up to whole generations of CMA-ES).
    #[arg(long, default_value_t = LearnPlan::default().evaluations, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
    pub evaluations: u64,
    /// Simulated seconds per try (5 s settling, then the gait: more than 5).
    #[arg(long, default_value_t = LearnPlan::default().seconds, value_parser = parse_evaluation_seconds)]
    pub seconds: f64,
    /// Drops each try is scored on, as `evolve --drops`: the smallest distance counts.
    #[arg(long, default_value_t = LearnPlan::default().drops, value_parser = clap::value_parser!(u32).range(1..=16))]
    pub drops: u32,
    #[command(flatten)]
    pub task: TaskArgs,
    /// Seed of the learning's draws.
    #[arg(long, default_value_t = LearnPlan::default().seed)]
    pub seed: u64,
    /// Threads the tries run on (default: every core); the results are the same.
    #[arg(long, value_parser = clap::value_parser!(u64).range(1..=256))]
    pub threads: Option<u64>,
    /// Folder of the learning (default saved_genomes/learn-<UTC timestamp>).
    #[arg(long)]
    pub out: Option<PathBuf>,
}

#[derive(Args, Debug)]
pub struct SessionArgs {
    /// A session file (RON or JSON): the window's autosave, or `evolve`'s run-<k>/session.ron.
    pub file: PathBuf,
    /// Write robot K (from 1) of generation G as a genome file, as the window's Save does.
    #[arg(long, value_name = "G.K")]
    pub export: Option<RobotAddress>,
    /// The generation's node when generation G is in several branches (the tree's numbers).
    #[arg(long, requires = "export")]
    pub node: Option<usize>,
    /// Folder the genome is written into (created if missing; default saved_genomes).
    #[arg(long, requires = "export")]
    pub out: Option<PathBuf>,
    #[arg(long)]
    pub json: bool,
}

/// Robot `robot` (from 1) of generation `generation`, written `G.K` ("7.3": generation 7,
/// robot 3).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RobotAddress {
    pub generation: u32,
    pub robot: usize,
}

impl RobotAddress {
    /// Its place in the generation, from 0.
    pub fn slot(self) -> usize {
        self.robot - 1
    }
}

#[derive(Debug, thiserror::Error)]
#[error("'{0}' is not G.K: a generation and a robot 1..=9, as 3.5")]
pub struct RobotAddressError(String);

impl std::str::FromStr for RobotAddress {
    type Err = RobotAddressError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        let bad = || RobotAddressError(s.to_string());
        let (g, k) = s.split_once('.').ok_or_else(bad)?;
        let generation = g.parse().map_err(|_| bad())?;
        let robot: usize = k.parse().map_err(|_| bad())?;
        if !(1..=crate::model::GENERATION_SIZE).contains(&robot) {
            return Err(bad());
        }
        Ok(RobotAddress { generation, robot })
    }
}

#[derive(Args, Debug)]
pub struct CompareArgs {
    /// A folder of runs (`run-<k>/evolution.csv`), as `evolve --out` writes it.
    pub a: PathBuf,
    pub b: PathBuf,
    /// Checkpoints in evaluations (default 25%, 50% and 100% of the shortest run's).
    #[arg(long = "at", value_name = "E")]
    pub at: Vec<u64>,
    #[arg(long)]
    pub json: bool,
    /// Also draw both groups' median best-so-far over evaluations with their interquartile
    /// bands into this PNG (never replacing a file).
    #[arg(long, value_name = "FILE.png")]
    pub plot: Option<PathBuf>,
}

#[derive(Args, Debug)]
pub struct ControlArgs {
    /// What drives the hinges: oscillator (the paper's square wave, the default), grn (the
    /// robot's own GRN in each hinge), sine (a sinusoid per hinge from its birth state) or
    /// sensing (the GRN reading its hinge's angle, touch and neighbours).
    #[arg(long)]
    pub controller: Option<Controller>,
    /// The genomes: grn (the paper's, grown by development) or direct (a tree of cubes and
    /// servos, one gene per module, whose servos are always sine-driven by their own parameters).
    #[arg(long, default_value_t = Encoding::Grn)]
    pub encoding: Encoding,
    #[command(flatten)]
    pub task: TaskArgs,
}

/// The task the robots run on.
#[derive(Args, Debug, Clone, Copy)]
pub struct TaskArgs {
    /// What the robots are dropped on and scored for: flat (the default), steps (terraces
    /// rising 2 cm every 20 cm), rough[:SEED] (bumps up to 3 cm) or push (a ball to push).
    /// A genome or session file keeps its own unless this is given.
    #[arg(long, value_name = "TASK")]
    pub task: Option<Task>,
}

impl TaskArgs {
    /// The task asked for, else `file`'s (a genome or session read), else flat ground.
    pub fn or_file(self, file: Option<Task>) -> Task {
        self.task.or(file).unwrap_or_default()
    }
}

/// A direct genome's servos run their own sinusoids: no other controller drives them.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("--controller {0}: a direct genome's servos run the sine controller with their own parameters")]
pub struct DirectController(pub Controller);

impl ControlArgs {
    /// The controller and the encoding asked for.
    pub fn chosen(&self) -> Result<(Controller, Encoding), DirectController> {
        match (self.encoding, self.controller) {
            (Encoding::Direct, Some(c)) if c != Controller::Sine => Err(DirectController(c)),
            (Encoding::Direct, _) => Ok((Controller::Sine, Encoding::Direct)),
            (Encoding::Grn, c) => Ok((c.unwrap_or(Controller::Oscillator), Encoding::Grn)),
        }
    }
}

#[derive(Args, Debug)]
pub struct ControlCommandArgs {
    pub genome: PathBuf,
    /// Seconds of targets, from t = 5 s.
    #[arg(long, default_value_t = 12.0, value_parser = parse_control_seconds)]
    pub seconds: f64,
    /// Drive the hinges by this controller instead of the file's.
    #[arg(long)]
    pub controller: Option<Controller>,
    /// Run the robot alone in its world, as `evolve` scores it, and report what its jointed
    /// hinges sensed there (without it: the ideal servo on flat ground).
    #[arg(long)]
    pub sim: bool,
    /// How the robot lands in its world with --sim: upright, or upside-down (turned over
    /// about the horizontal x axis before it drops).
    #[arg(long, default_value_t = DropSide::Upright, requires = "sim")]
    pub drop: DropSide,
    /// What the robot runs on with --sim (default: the file's task).
    #[command(flatten)]
    pub task: TaskArgs,
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct OutputArgs {
    /// Write to this file instead of stdout; an existing file is never replaced (a free
    /// name like FILE-1.ron is chosen and reported).
    #[arg(short = 'o', long = "output")]
    pub out: Option<PathBuf>,
    /// Write JSON instead of RON.
    #[arg(long)]
    pub json: bool,
}

#[derive(Args, Debug)]
pub struct DevArgs {
    /// Development steps T (default: the file's, else 20).
    #[arg(long)]
    pub steps: Option<usize>,
    /// Stem cells S, the zygote included (default: the file's, else 10).
    #[arg(long)]
    pub stems: Option<usize>,
    /// Modules a direct genome expresses at most (default: the file's, else 20).
    #[arg(long)]
    pub max_modules: Option<usize>,
}

#[derive(Args, Debug)]
pub struct RateArgs {
    /// Probability that each gene is hit when mutating.
    #[arg(long, default_value_t = DEFAULT_RATE)]
    pub rate: f64,
}

#[derive(Args, Debug)]
pub struct ViabilityArgs {
    /// Redraw robots with fewer blocks than this (0: no minimum).
    #[arg(long, default_value_t = Viability::default().min_blocks)]
    pub min_blocks: usize,
    /// Redraw robots with fewer actuated hinges than this (0: no minimum).
    #[arg(long, default_value_t = Viability::default().min_hinges)]
    pub min_hinges: usize,
    /// Redraw robots with fewer moving hinges than this: actuated hinges whose target spans
    /// more than 0.3 rad in the second cycle, 11 to 17 s (0: no minimum; default 1, or 0
    /// with --min-hinges 0).
    #[arg(long)]
    pub min_moving_hinges: Option<usize>,
    /// Keep robots whose body repeats their parent's or an earlier robot's (distinct bodies
    /// off; by default such a draw is redrawn like a non-viable one).
    #[arg(long)]
    pub allow_same_bodies: bool,
    /// Redraw robots of more modules than this, a module being a noop block or a hinge (0: no
    /// maximum): GRN bodies held to a direct genome's size.
    #[arg(long, default_value_t = 0)]
    pub max_body_modules: usize,
    /// At most K of a generation's nine may be lines, bodies one block wide (0..=9; 9, the
    /// default, is no limit): a line drawn past K is redrawn like a non-viable robot.
    #[arg(long, value_name = "K", default_value_t = crate::model::GENERATION_SIZE)]
    pub max_lines: usize,
}

impl DevArgs {
    pub fn params(&self, base: DevParams) -> Result<DevParams, ParamsError> {
        let params = DevParams {
            max_steps: self.steps.unwrap_or(base.max_steps),
            max_stem_cells: self.stems.unwrap_or(base.max_stem_cells),
            max_modules: self.max_modules.unwrap_or(base.max_modules),
        };
        params.validate()?;
        Ok(params)
    }
}

impl RateArgs {
    pub fn rate(&self) -> Result<MutationRate, RateError> {
        MutationRate::new(self.rate)
    }
}

impl ViabilityArgs {
    pub fn viability(&self) -> Result<Viability, ViabilityError> {
        let v = Viability {
            min_blocks: self.min_blocks,
            min_hinges: self.min_hinges,
            distinct_bodies: !self.allow_same_bodies,
            min_moving_hinges: self
                .min_moving_hinges
                .unwrap_or(Viability::moving_by_default(self.min_hinges)),
            max_modules: self.max_body_modules,
            max_lines: self.max_lines,
        };
        v.validate()?;
        Ok(v)
    }
}

#[derive(Debug, thiserror::Error)]
#[error("'{0}' is not a number of seconds in 0..=3600")]
pub struct SecondsError(String);

/// Any number: the plan refuses one outside its range in one line ([`SearchPlan::validate`]).
fn parse_evaluation_seconds(text: &str) -> Result<f64, SecondsError> {
    text.parse::<f64>()
        .ok()
        .filter(|s| s.is_finite())
        .ok_or_else(|| SecondsError(text.to_string()))
}

fn parse_control_seconds(text: &str) -> Result<f64, SecondsError> {
    text.parse::<f64>()
        .ok()
        .filter(|s| (0.0..=3600.0).contains(s))
        .ok_or_else(|| SecondsError(text.to_string()))
}

#[derive(Debug, thiserror::Error)]
#[error("'{0}' is not WxH with each side 16..=4096")]
pub struct SizeError(String);

/// "480x360" as (480, 360), each side 16..=4096.
fn parse_size(text: &str) -> Result<(u32, u32), SizeError> {
    let side = |s: &str| s.parse::<u32>().ok().filter(|n| (16..=4096).contains(n));
    match text.split_once('x') {
        Some((w, h)) => side(w).zip(side(h)),
        None => None,
    }
    .ok_or_else(|| SizeError(text.to_string()))
}
