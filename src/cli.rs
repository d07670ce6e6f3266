//! The command line: parses with clap and dispatches, one function per subcommand. Every
//! failure becomes one line on stderr and a non-zero exit; nothing here panics on user input.

use crate::headless::{self, HeadlessError};
use crate::model::diff::Difference;
use crate::model::growth::{DEFAULT_MAX_STEM_CELLS, DEFAULT_MAX_STEPS, ParamsError};
use crate::model::mutation::{DEFAULT_RATE, RateError};
use crate::model::{DevParams, Genome, MutationRate, Viability, develop, mutate, seeded_rng};
use crate::report::{self, RobotRow};
use crate::saved_genomes::{self, SavedGenomesError};
use crate::sim::population::{Population, Settings};
use crate::storage::{self, DevelopmentReport, FileError, Format, Provenance, SavedGenome};
use crate::view::{GuiError, GuiRequest};
use clap::{Args, Parser, Subcommand};
use serde::Serialize;
use std::io::{self, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::SystemTime;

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
    RandomGenome {
        #[arg(long)]
        seed: u64,
        #[command(flatten)]
        output: OutputArgs,
        #[command(flatten)]
        dev: DevArgs,
    },
    /// Grow a genome and print its body plan and growth log (FILE or - for stdin).
    Develop {
        file: PathBuf,
        /// Print the body plan and the growth log as JSON.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        dev: DevArgs,
    },
    /// Write a mutant of a genome (never a clone of it).
    Mutate {
        file: PathBuf,
        #[arg(long)]
        seed: u64,
        #[command(flatten)]
        rate: RateArgs,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// Convert a genome file between RON and JSON, by the extensions of IN and OUT.
    Convert { input: PathBuf, output: PathBuf },
    /// What changed from a parent genome to a child: proteins, beta and delta, hormone
    /// checkpoints by surface, and the body plan (each grown with its own file's parameters).
    Diff {
        parent: PathBuf,
        child: PathBuf,
        /// Print the difference as JSON.
        #[arg(long)]
        json: bool,
    },
    /// The nine robots of generation 0, with the viability filter.
    Population(PopulationArgs),
    /// Open the window (also what `watchmaker` alone does).
    Gui(GuiArgs),
    /// Run generations without a window: simulate, pick a parent by rule, evolve, repeat.
    Headless(HeadlessArgs),
    /// What each robot needs from the physics solver: every robot of generation 0 (or of a
    /// genome adopted as Load does) run alone with each candidate of passes x sweeps, with
    /// the wall time and how well its joints held.
    Effort {
        /// Adopt this genome (robot 1, and eight mutants) instead of generation 0.
        genome: Option<PathBuf>,
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Simulated seconds per run.
        #[arg(long, default_value_t = 11.0)]
        seconds: f64,
        #[arg(long)]
        json: bool,
    },
    /// Everything to build a robot from real blocks: its blueprint (JSON, and CSV tables of
    /// blocks, hinges and latches), parts list, assembly steps, glTF and STL meshes, and
    /// the genome itself (RON and JSON), into a folder (created if missing).
    Export {
        genome: PathBuf,
        #[arg(long)]
        out: PathBuf,
    },
    /// Pictures of genomes' body plans without simulating them, rendered offscreen (a GPU
    /// or software Vulkan is needed, no window), one PNG each into a folder; `--sheet`
    /// also tiles them into `sheet.png`.
    Render {
        #[arg(required = true)]
        genomes: Vec<PathBuf>,
        #[arg(long)]
        out: PathBuf,
        /// Picture size in pixels, WxH.
        #[arg(long, default_value = "480x360", value_parser = parse_size)]
        size: (u32, u32),
        #[arg(long)]
        sheet: bool,
    },
    /// What random genomes grow into: the distribution of sizes, hinges, shape classes,
    /// symmetry and regularity, over every genome and over those the viability filter keeps,
    /// developed on every core.
    Stats {
        #[arg(long, default_value_t = 1)]
        seed: u64,
        #[arg(long, default_value_t = 1000, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
        genomes: u64,
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        dev: DevArgs,
    },
}

#[derive(Args, Debug)]
pub struct PopulationArgs {
    #[arg(long)]
    seed: u64,
    /// Print the generation as JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    viability: ViabilityArgs,
    /// Also save the nine genomes into this folder (created if missing).
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    dev: DevArgs,
}

#[derive(Args, Debug)]
pub struct HeadlessArgs {
    /// Seed of generation 0 (later generations derive theirs from it).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    #[arg(long, default_value_t = 1)]
    generations: u32,
    /// Simulated seconds per generation (5 s settling, then the 6 s cycle).
    #[arg(long, default_value_t = 11.0, allow_negative_numbers = true)]
    seconds: f64,
    /// Parent of the next generation: a robot 1..=9, farthest or random.
    #[arg(long, default_value = "farthest")]
    pick: headless::Pick,
    /// Print the results as JSON instead of tables.
    #[arg(long)]
    json: bool,
    /// Folder for the picked genomes (default saved_genomes/headless-<UTC timestamp>).
    #[arg(long)]
    out: Option<PathBuf>,
    /// Start from this genome file (robot 1, unchanged; its mutants fill the other slots).
    /// Repeat for up to nine: each further file takes the next slot unchanged.
    #[arg(long = "genome", value_name = "FILE")]
    genomes: Vec<PathBuf>,
    /// Threads that step the nine robots' worlds (default: every core); the results are
    /// the same for any count.
    #[arg(long)]
    threads: Option<usize>,
    #[command(flatten)]
    rate: RateArgs,
    #[command(flatten)]
    viability: ViabilityArgs,
    #[command(flatten)]
    dev: DevArgs,
}

#[derive(Args, Debug)]
pub struct GuiArgs {
    /// A genome file to start from (as Load does) or a session file to reopen.
    #[arg(conflicts_with = "session")]
    file: Option<PathBuf>,
    /// Reopen this session file where it was left, and keep autosaving into it.
    #[arg(long, conflicts_with = "seed")]
    session: Option<PathBuf>,
    /// Seed of generation 0.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Save the window as this PNG after --after-frames frames, then exit.
    #[arg(long)]
    screenshot: Option<PathBuf>,
    /// Frames to render before the screenshot; each frame is one 1/60 s physics step then.
    #[arg(long, requires = "screenshot", default_value_t = 400)]
    after_frames: u32,
    /// Select robot K (1..=9) and follow it with the camera.
    #[arg(long)]
    select: Option<usize>,
    /// Open the growth replay of the selected robot at step S.
    #[arg(long, requires = "select")]
    replay_step: Option<usize>,
    /// Folder for Save, Load and Export.
    #[arg(long, default_value = storage::SAVED_GENOMES_DIR)]
    saved_genomes: PathBuf,
}

#[derive(Args, Debug)]
pub struct OutputArgs {
    /// Write to this file instead of stdout; an existing file is never replaced (a free
    /// name like FILE-1.ron is chosen and reported).
    #[arg(short = 'o', long = "output")]
    out: Option<PathBuf>,
    /// Write JSON instead of RON.
    #[arg(long)]
    json: bool,
}

#[derive(Args, Debug)]
pub struct DevArgs {
    /// Development steps T (default: the file's, else 20).
    #[arg(long)]
    steps: Option<usize>,
    /// Stem cells S, the zygote included (default: the file's, else 10).
    #[arg(long)]
    stems: Option<usize>,
}

#[derive(Args, Debug)]
pub struct RateArgs {
    /// Probability that each gene is hit when mutating.
    #[arg(long, default_value_t = DEFAULT_RATE)]
    rate: f64,
}

#[derive(Args, Debug)]
pub struct ViabilityArgs {
    /// Redraw robots with fewer blocks than this (0: no minimum).
    #[arg(long, default_value_t = Viability::default().min_blocks)]
    min_blocks: usize,
    /// Redraw robots with fewer actuated hinges than this (0: no minimum).
    #[arg(long, default_value_t = Viability::default().min_hinges)]
    min_hinges: usize,
    /// Keep robots whose body repeats their parent's or an earlier robot's (distinct bodies
    /// off; by default such a draw is redrawn like a non-viable one).
    #[arg(long)]
    allow_same_bodies: bool,
}

impl DevArgs {
    fn params(&self, base: DevParams) -> Result<DevParams, ParamsError> {
        DevParams::new(
            self.steps.unwrap_or(base.max_steps),
            self.stems.unwrap_or(base.max_stem_cells),
        )
    }
}

impl RateArgs {
    fn rate(&self) -> Result<MutationRate, RateError> {
        MutationRate::new(self.rate)
    }
}

impl ViabilityArgs {
    fn viability(&self) -> Viability {
        Viability {
            min_blocks: self.min_blocks,
            min_hinges: self.min_hinges,
            distinct_bodies: !self.allow_same_bodies,
        }
    }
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
    Gui(#[from] GuiError),
    #[error(transparent)]
    Build(#[from] crate::build::BuildError),
    #[error(transparent)]
    Picture(#[from] crate::picture::PictureError),
    #[error(transparent)]
    Params(#[from] ParamsError),
    #[error(transparent)]
    Rate(#[from] RateError),
    #[error("--json conflicts with an output file ending in .ron")]
    JsonToRon,
    #[error("{0}: the output needs a .ron or .json extension")]
    NoFormat(String),
    #[error("writing output: {0}")]
    Io(#[from] io::Error),
}

/// Runs the command line; the binary's `main` is just this.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let mut out = io::stdout().lock();
    match run(cli, &mut out) {
        Ok(()) => ExitCode::SUCCESS,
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
        Command::RandomGenome { seed, output, dev } => random_genome(seed, &output, &dev, out),
        Command::Develop { file, json, dev } => develop_file(&file, json, &dev, out),
        Command::Mutate {
            file,
            seed,
            rate,
            output,
        } => mutate_file(&file, seed, &rate, &output, out),
        Command::Convert { input, output } => convert(&input, &output),
        Command::Diff { parent, child, json } => diff(&parent, &child, json, out),
        Command::Population(args) => population(&args, out),
        Command::Headless(args) => headless(args, out),
        Command::Effort {
            genome,
            seed,
            seconds,
            json,
        } => effort(genome.as_deref(), seed, seconds, json, out),
        Command::Export { genome, out: dir } => export(&genome, &dir, out),
        Command::Render {
            genomes,
            out: dir,
            size,
            sheet,
        } => render(&genomes, &dir, size, sheet, out),
        Command::Stats {
            seed,
            genomes,
            json,
            dev,
        } => stats(seed, genomes as usize, json, &dev, out),
    }
}

fn gui(args: GuiArgs, out: &mut impl Write) -> Result<(), CliError> {
    out.flush()?;
    let request = GuiRequest {
        open: args.file,
        session: args.session,
        seed: args.seed,
        select: args.select,
        replay_step: args.replay_step,
        screenshot: args.screenshot,
        after_frames: args.after_frames,
        saved_genomes: args.saved_genomes,
    };
    Ok(crate::view::run(request.check()?)?)
}

fn random_genome(
    seed: u64,
    output: &OutputArgs,
    dev: &DevArgs,
    out: &mut impl Write,
) -> Result<(), CliError> {
    let params = dev.params(DevParams::default())?;
    let genome = Genome::random(&mut seeded_rng(seed));
    let provenance = Provenance {
        seed: Some(seed),
        ..Provenance::new()
    };
    emit(out, &SavedGenome::new(genome, params, provenance), output)
}

fn develop_file(file: &Path, json: bool, dev: &DevArgs, out: &mut impl Write) -> Result<(), CliError> {
    let saved = storage::load(file)?;
    let params = dev.params(saved.params())?;
    let (growth, organism) = develop(&saved.genome, params);
    let plan = organism.body_plan();
    if json {
        let report = DevelopmentReport::new(&growth, &plan);
        out.write_all(storage::to_text(&report, Format::Json).as_bytes())?;
    } else {
        write_summary(out, file, &saved.genome, &growth, &plan)?;
    }
    Ok(())
}

fn mutate_file(
    file: &Path,
    seed: u64,
    rate: &RateArgs,
    output: &OutputArgs,
    out: &mut impl Write,
) -> Result<(), CliError> {
    let rate = rate.rate()?;
    let parent = storage::load(file)?;
    let child = mutate(&parent.genome, rate, &mut seeded_rng(seed));
    let provenance = Provenance {
        seed: Some(seed),
        generation: Some(parent.provenance.generation.unwrap_or(0) + 1),
        parent: Some(file.display().to_string()),
        mutation_rate: Some(rate.get()),
        ..Provenance::new()
    };
    emit(out, &SavedGenome::new(child, parent.params(), provenance), output)
}

fn convert(input: &Path, output: &Path) -> Result<(), CliError> {
    let format = Format::from_path(output).ok_or_else(|| CliError::NoFormat(output.display().to_string()))?;
    let saved = storage::load(input)?;
    let written = storage::save_new(output, &saved, format)?;
    report_written(output, &written);
    Ok(())
}

fn diff(parent: &Path, child: &Path, json: bool, out: &mut impl Write) -> Result<(), CliError> {
    let (a, b) = (storage::load(parent)?, storage::load(child)?);
    let report = Difference::of(
        (parent.display().to_string(), &a.genome, &a.body_plan()),
        (child.display().to_string(), &b.genome, &b.body_plan()),
    );
    if json {
        out.write_all(storage::to_text(&report, Format::Json).as_bytes())?;
    } else {
        report::write_difference(out, &report)?;
    }
    Ok(())
}

/// The `population --json` document.
#[derive(Serialize)]
struct PopulationReport {
    seed: u64,
    generation: u32,
    max_steps: usize,
    max_stem_cells: usize,
    viability: Viability,
    robots: Vec<RobotRow>,
}

fn population(args: &PopulationArgs, out: &mut impl Write) -> Result<(), CliError> {
    let params = args.dev.params(DevParams::default())?;
    let viability = args.viability.viability();
    let population = Population::random(Settings {
        seed: args.seed,
        params,
        viability,
        ..Settings::default()
    });
    if let Some(dir) = &args.out {
        for slot in 0..population.robots().len() {
            let written = saved_genomes::save_robot(dir, &population, slot)?;
            report_written(&dir.join(saved_genomes::robot_file_name(0, slot)), &written);
        }
    }
    let report = PopulationReport {
        seed: args.seed,
        generation: 0,
        max_steps: params.max_steps,
        max_stem_cells: params.max_stem_cells,
        viability,
        robots: population
            .robots()
            .iter()
            .enumerate()
            .map(|(slot, r)| RobotRow::of(slot, r))
            .collect(),
    };
    if args.json {
        out.write_all(storage::to_text(&report, Format::Json).as_bytes())?;
        return Ok(());
    }
    writeln!(
        out,
        "generation 0, seed {}: {} steps, {} stem cells; redraw below {} blocks or {} actuated hinges{}",
        report.seed,
        report.max_steps,
        report.max_stem_cells,
        viability.min_blocks,
        viability.min_hinges,
        if viability.distinct_bodies {
            ", or a body seen before"
        } else {
            ""
        }
    )?;
    Ok(report::write_bodies(out, &report.robots)?)
}

fn headless(args: HeadlessArgs, out: &mut impl Write) -> Result<(), CliError> {
    let settings = Settings {
        rate: args.rate.rate()?,
        params: args.dev.params(DevParams::default())?,
        viability: args.viability.viability(),
        seed: args.seed,
    };
    let out_dir = args.out.unwrap_or_else(|| {
        Path::new(storage::SAVED_GENOMES_DIR)
            .join(format!("headless-{}", storage::utc_timestamp(SystemTime::now())))
    });
    let options = headless::Options {
        settings,
        generations: args.generations,
        seconds: args.seconds,
        pick: args.pick,
        out: out_dir,
        genomes: args.genomes,
        threads: args.threads.unwrap_or_else(crate::sim::cores),
        progress: true,
    };
    let report = headless::run(&options)?;
    for g in &report.generations {
        let _ = writeln!(io::stderr(), "saved {}", g.saved.display());
    }
    if args.json {
        out.write_all(storage::to_text(&report, Format::Json).as_bytes())?;
    } else {
        headless::write_tables(out, &report)?;
    }
    Ok(())
}

fn effort(
    genome: Option<&Path>,
    seed: u64,
    seconds: f64,
    json: bool,
    out: &mut impl Write,
) -> Result<(), CliError> {
    headless::check_seconds(seconds)?;
    let population = crate::effort::population(seed, genome)?;
    let rows = crate::effort::measure(&population, seconds);
    if json {
        out.write_all(storage::to_text(&rows, Format::Json).as_bytes())?;
    } else {
        crate::effort::write_table(out, &rows, seconds)?;
    }
    Ok(())
}

fn export(genome: &Path, dir: &Path, out: &mut impl Write) -> Result<(), CliError> {
    let saved = storage::load(genome)?;
    saved_genomes::create_dir(dir)?;
    let name = genome.file_stem().and_then(|s| s.to_str()).unwrap_or("robot");
    for path in crate::build::write_bundle(dir, name, &saved, &saved.body_plan())? {
        writeln!(out, "{}", path.display())?;
    }
    Ok(())
}

/// "480x360" as (480, 360), each side 16..=4096.
fn parse_size(text: &str) -> Result<(u32, u32), String> {
    let side = |s: &str| s.parse::<u32>().ok().filter(|n| (16..=4096).contains(n));
    match text.split_once('x') {
        Some((w, h)) => side(w).zip(side(h)),
        None => None,
    }
    .ok_or_else(|| format!("'{text}' is not WxH with each side 16..=4096"))
}

fn render(
    genomes: &[PathBuf],
    dir: &Path,
    size: (u32, u32),
    sheet: bool,
    out: &mut impl Write,
) -> Result<(), CliError> {
    let subjects: Vec<crate::picture::Subject> = genomes
        .iter()
        .map(|g| {
            let saved = storage::load(g)?;
            Ok(crate::picture::Subject {
                file: g.clone(),
                plan: saved.body_plan(),
            })
        })
        .collect::<Result<_, FileError>>()?;
    saved_genomes::create_dir(dir)?;
    let start = std::time::Instant::now();
    let size = bevy::math::UVec2::new(size.0, size.1);
    for path in crate::picture::render(&subjects, dir, size, sheet)? {
        writeln!(out, "{}", path.display())?;
    }
    eprintln!(
        "{} pictures in {:.1} s",
        subjects.len(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

fn stats(seed: u64, genomes: usize, json: bool, dev: &DevArgs, out: &mut impl Write) -> Result<(), CliError> {
    let params = dev.params(DevParams::default())?;
    let start = std::time::Instant::now();
    let report = crate::stats::StatsReport::new(seed, params, &crate::stats::sample(seed, genomes, params));
    let wall = start.elapsed().as_secs_f64();
    if json {
        out.write_all(storage::to_text(&report, Format::Json).as_bytes())?;
    } else {
        crate::stats::write_text(out, &report)?;
    }
    // On stderr, so the same command prints the same stdout.
    eprintln!(
        "{genomes} genomes in {wall:.2} s on {} threads",
        rayon::current_num_threads()
    );
    Ok(())
}

/// Writes a genome document to `-o FILE` or stdout.
fn emit(out: &mut impl Write, saved: &SavedGenome, args: &OutputArgs) -> Result<(), CliError> {
    let by_extension = args.out.as_deref().and_then(Format::from_path);
    let format = match (args.json, by_extension) {
        (true, Some(Format::Ron)) => return Err(CliError::JsonToRon),
        (true, _) => Format::Json,
        (false, Some(f)) => f,
        (false, None) => Format::Ron,
    };
    match &args.out {
        Some(path) => {
            let written = storage::save_new(path, saved, format)?;
            report_written(path, &written);
        }
        None => out.write_all(storage::to_text(saved, format).as_bytes())?,
    }
    Ok(())
}

fn report_written(asked: &Path, written: &Path) {
    let note = if asked == written {
        format!("wrote {}", written.display())
    } else {
        format!("{} exists; wrote {} instead", asked.display(), written.display())
    };
    let _ = writeln!(io::stderr(), "{note}");
}

fn write_summary(
    out: &mut impl Write,
    file: &Path,
    genome: &Genome,
    growth: &crate::model::Growth,
    plan: &crate::model::BodyPlan,
) -> io::Result<()> {
    use crate::model::ProteinKind::*;
    let counts = plan.counts();
    let (lo, hi) = plan.bounding_box();
    let extent = plan.extent();
    let table = growth.action_table();
    let stems = table.rows.first().map_or(0, Vec::len);
    writeln!(
        out,
        "genome {}: {} proteins ({} outputs, {} inputs, {} regulatory), beta {:.4}, delta {:.4}",
        file.display(),
        genome.proteins.len(),
        genome.count(Output),
        genome.count(Input),
        genome.count(Regulatory),
        genome.beta,
        genome.delta
    )?;
    writeln!(
        out,
        "growth: {} of at most {} steps, {} of at most {} stem cells",
        growth.steps.len(),
        growth.params.max_steps,
        stems,
        growth.params.max_stem_cells
    )?;
    writeln!(
        out,
        "blocks: {} (noop {}, hinge {}, motor {}); actuated hinges: {}",
        counts.total(),
        counts.noop,
        counts.hinge,
        counts.motor,
        plan.actuated_hinges()
    )?;
    writeln!(
        out,
        "bounding box: x {}..{}, y {}..{}, z {}..{} ({} x {} x {} blocks)",
        lo.x, hi.x, lo.y, hi.y, lo.z, hi.z, extent.x, extent.y, extent.z
    )?;
    writeln!(
        out,
        "\nactions per step and stem cell (Figure 6: SyDn = symmetric division creating stem n, AsD, Diff, Turn R/L/T/B, SpD):"
    )?;
    write!(out, "{table}")
}

/// Defaults shown in `--help` come from the model; these keep the doc strings honest.
const _: () = assert!(DEFAULT_MAX_STEPS == 20 && DEFAULT_MAX_STEM_CELLS == 10);
