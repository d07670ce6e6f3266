//! The command line: parses with clap and dispatches to the model and storage. Every failure
//! becomes one line on stderr and a non-zero exit; nothing here panics on user input.

use crate::headless;
use crate::model::growth::{DEFAULT_MAX_STEM_CELLS, DEFAULT_MAX_STEPS};
use crate::model::viability::Individual;
use crate::model::{DevParams, Genome, MutationRate, Viability, develop, mutate, seeded_rng};
use crate::saved_genomes;
use crate::sim::population::{Population, Settings};
use crate::storage::{self, DevelopmentReport, Format, Provenance, SavedGenome};
use crate::view::GuiOptions;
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
        /// Probability that each gene is hit.
        #[arg(long, default_value_t = crate::model::mutation::DEFAULT_RATE)]
        rate: f64,
        #[command(flatten)]
        output: OutputArgs,
    },
    /// Convert a genome file between RON and JSON, by the extensions of IN and OUT.
    Convert { input: PathBuf, output: PathBuf },
    /// The nine robots of generation 0, with the viability filter.
    Population {
        #[arg(long)]
        seed: u64,
        /// Print the generation as JSON.
        #[arg(long)]
        json: bool,
        /// Redraw robots with fewer blocks than this (0: no minimum).
        #[arg(long, default_value_t = Viability::default().min_blocks)]
        min_blocks: usize,
        /// Redraw robots with fewer actuated hinges than this (0: no minimum).
        #[arg(long, default_value_t = Viability::default().min_hinges)]
        min_hinges: usize,
        /// Also save the nine genomes into this folder (created if missing).
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        dev: DevArgs,
    },
    /// Open the window (also what `watchmaker` alone does).
    Gui(GuiArgs),
    /// Run generations without a window: simulate, pick a parent by rule, evolve, repeat.
    Headless {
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
        /// Probability that each gene is hit when mutating.
        #[arg(long, default_value_t = crate::model::mutation::DEFAULT_RATE)]
        rate: f64,
        /// Redraw robots with fewer blocks than this (0: no minimum).
        #[arg(long, default_value_t = Viability::default().min_blocks)]
        min_blocks: usize,
        /// Redraw robots with fewer actuated hinges than this (0: no minimum).
        #[arg(long, default_value_t = Viability::default().min_hinges)]
        min_hinges: usize,
        #[command(flatten)]
        dev: DevArgs,
    },
}

#[derive(Args, Debug)]
pub struct GuiArgs {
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

impl GuiArgs {
    /// Checks everything that can be checked before a window opens.
    pub fn options(self) -> Result<GuiOptions, String> {
        let population = Population::random(Settings {
            seed: self.seed,
            ..Settings::default()
        });
        let select = match self.select {
            None => None,
            Some(k) if (1..=population.robots().len()).contains(&k) => Some(k - 1),
            Some(k) => {
                return Err(format!(
                    "--select {k}: robots are 1..={}",
                    population.robots().len()
                ));
            }
        };
        if let (Some(slot), Some(step)) = (select, self.replay_step) {
            let last = population.robots()[slot].growth.steps.len();
            if step > last {
                return Err(format!(
                    "--replay-step {step}: robot {} of seed {} grew in {last} steps, so steps are 0..={last}",
                    slot + 1,
                    self.seed
                ));
            }
        }
        let screenshot = match self.screenshot {
            None => None,
            Some(path) => {
                if !path.extension().is_some_and(|e| e.eq_ignore_ascii_case("png")) {
                    return Err(format!(
                        "--screenshot {}: the file must end in .png",
                        path.display()
                    ));
                }
                let parent = path.parent().filter(|p| !p.as_os_str().is_empty());
                if let Some(dir) = parent
                    && !dir.is_dir()
                {
                    return Err(format!(
                        "--screenshot {}: no folder {}",
                        path.display(),
                        dir.display()
                    ));
                }
                if self.after_frames == 0 {
                    return Err("--after-frames 0: at least one frame must be rendered".into());
                }
                Some(crate::view::screenshot::Request {
                    path,
                    after_frames: self.after_frames,
                })
            }
        };
        if self.saved_genomes.exists() && !self.saved_genomes.is_dir() {
            return Err(format!(
                "--saved-genomes {}: not a folder",
                self.saved_genomes.display()
            ));
        }
        Ok(GuiOptions {
            population,
            saved_genomes: self.saved_genomes,
            screenshot,
            select,
            replay_step: self.replay_step,
        })
    }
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

impl DevArgs {
    fn params(&self, base: DevParams) -> Result<DevParams, String> {
        DevParams::new(
            self.steps.unwrap_or(base.max_steps),
            self.stems.unwrap_or(base.max_stem_cells),
        )
        .map_err(|e| e.to_string())
    }
}

/// Runs the command line; the binary's `main` is just this.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    let mut out = io::stdout().lock();
    match run(cli, &mut out) {
        Ok(()) => ExitCode::SUCCESS,
        // `watchmaker develop g.ron | head` closes the pipe early: not an error.
        Err(Failure::Io(e)) if e.kind() == io::ErrorKind::BrokenPipe => ExitCode::SUCCESS,
        Err(e) => {
            let _ = writeln!(io::stderr(), "watchmaker: error: {e}");
            ExitCode::FAILURE
        }
    }
}

#[derive(Debug)]
pub enum Failure {
    Message(String),
    Io(io::Error),
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Message(m) => f.write_str(m),
            Failure::Io(e) => write!(f, "writing output: {e}"),
        }
    }
}

impl From<String> for Failure {
    fn from(m: String) -> Self {
        Failure::Message(m)
    }
}

impl From<storage::FileError> for Failure {
    fn from(e: storage::FileError) -> Self {
        Failure::Message(e.to_string())
    }
}

impl From<io::Error> for Failure {
    fn from(e: io::Error) -> Self {
        Failure::Io(e)
    }
}

pub fn run(cli: Cli, out: &mut impl Write) -> Result<(), Failure> {
    // No subcommand is `watchmaker gui` with its defaults.
    let command = match cli.command {
        Some(command) => command,
        None => Cli::parse_from(["watchmaker", "gui"])
            .command
            .ok_or_else(|| "the gui command has no defaults".to_string())?,
    };
    match command {
        Command::Gui(args) => {
            out.flush()?;
            crate::view::run(args.options()?)?;
            Ok(())
        }
        Command::RandomGenome { seed, output, dev } => {
            let params = dev.params(DevParams::default())?;
            let genome = Genome::random(&mut seeded_rng(seed));
            let provenance = Provenance {
                seed: Some(seed),
                ..Provenance::new()
            };
            emit(out, &SavedGenome::new(genome, params, provenance), &output)
        }
        Command::Develop { file, json, dev } => {
            let saved = storage::load(&file)?;
            let params = dev.params(saved.params())?;
            let (growth, organism) = develop(&saved.genome, params);
            let plan = organism.body_plan();
            if json {
                out.write_all(
                    storage::to_text(&DevelopmentReport::new(&growth, &plan), Format::Json).as_bytes(),
                )?;
            } else {
                write_summary(out, &file, &saved.genome, &growth, &plan)?;
            }
            Ok(())
        }
        Command::Mutate {
            file,
            seed,
            rate,
            output,
        } => {
            let rate = MutationRate::new(rate).map_err(|e| e.to_string())?;
            let parent = storage::load(&file)?;
            let child = mutate(&parent.genome, rate, &mut seeded_rng(seed));
            let provenance = Provenance {
                seed: Some(seed),
                generation: Some(parent.provenance.generation.unwrap_or(0) + 1),
                parent: Some(file.display().to_string()),
                mutation_rate: Some(rate.get()),
                ..Provenance::new()
            };
            emit(
                out,
                &SavedGenome::new(child, parent.params(), provenance),
                &output,
            )
        }
        Command::Convert { input, output } => {
            let format = Format::from_path(&output)
                .ok_or_else(|| format!("{}: the output needs a .ron or .json extension", output.display()))?;
            let saved = storage::load(&input)?;
            let written = storage::save_new(&output, &saved, format)?;
            report_written(&output, &written);
            Ok(())
        }
        Command::Population {
            seed,
            json,
            min_blocks,
            min_hinges,
            out: dir,
            dev,
        } => {
            let params = dev.params(DevParams::default())?;
            let viability = Viability {
                min_blocks,
                min_hinges,
            };
            let population = Population::random(Settings {
                seed,
                params,
                viability,
                ..Settings::default()
            });
            if let Some(dir) = &dir {
                for slot in 0..population.robots().len() {
                    let written = saved_genomes::save_robot(dir, &population, slot)?;
                    report_written(&dir.join(saved_genomes::robot_file_name(0, slot)), &written);
                }
            }
            let report = PopulationReport::new(seed, params, viability, population.robots());
            if json {
                out.write_all(storage::to_text(&report, Format::Json).as_bytes())?;
            } else {
                write_population(out, &report)?;
            }
            Ok(())
        }
        Command::Headless {
            seed,
            generations,
            seconds,
            pick,
            json,
            out: dir,
            rate,
            min_blocks,
            min_hinges,
            dev,
        } => {
            let settings = Settings {
                rate: MutationRate::new(rate).map_err(|e| e.to_string())?,
                params: dev.params(DevParams::default())?,
                viability: Viability {
                    min_blocks,
                    min_hinges,
                },
                seed,
            };
            let out_dir = dir.unwrap_or_else(|| {
                Path::new(storage::SAVED_GENOMES_DIR)
                    .join(format!("headless-{}", storage::utc_timestamp(SystemTime::now())))
            });
            let options = headless::Options {
                settings,
                generations,
                seconds,
                pick,
                out: out_dir,
                progress: true,
            };
            let report = headless::run(&options)?;
            for g in &report.generations {
                let _ = writeln!(io::stderr(), "saved {}", g.saved.display());
            }
            if json {
                out.write_all(storage::to_text(&report, Format::Json).as_bytes())?;
            } else {
                headless::write_tables(out, &report)?;
            }
            Ok(())
        }
    }
}

/// Writes a genome document to `-o FILE` or stdout.
fn emit(out: &mut impl Write, saved: &SavedGenome, args: &OutputArgs) -> Result<(), Failure> {
    let by_extension = args.out.as_deref().and_then(Format::from_path);
    let format = match (args.json, by_extension) {
        (true, Some(Format::Ron)) => {
            return Err("--json conflicts with an output file ending in .ron"
                .to_string()
                .into());
        }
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

#[derive(Serialize)]
struct PopulationReport {
    seed: u64,
    generation: u32,
    max_steps: usize,
    max_stem_cells: usize,
    viability: Viability,
    robots: Vec<RobotSummary>,
}

#[derive(Serialize)]
struct RobotSummary {
    /// 1..=9, as the window numbers the pads.
    robot: usize,
    counts: crate::model::BlockCounts,
    actuated_hinges: usize,
    extent: [i32; 3],
    draws: u32,
    viable: bool,
}

impl PopulationReport {
    fn new(seed: u64, params: DevParams, viability: Viability, robots: &[Individual]) -> Self {
        PopulationReport {
            seed,
            generation: 0,
            max_steps: params.max_steps,
            max_stem_cells: params.max_stem_cells,
            viability,
            robots: robots
                .iter()
                .enumerate()
                .map(|(i, r)| RobotSummary {
                    robot: i + 1,
                    counts: r.body_plan.counts(),
                    actuated_hinges: r.body_plan.actuated_hinges(),
                    extent: r.body_plan.extent().into(),
                    draws: r.draws,
                    viable: r.viable,
                })
                .collect(),
        }
    }
}

/// The text form of the same rows `--json` prints.
fn write_population(out: &mut impl Write, report: &PopulationReport) -> io::Result<()> {
    let v = report.viability;
    writeln!(
        out,
        "generation 0, seed {}: {} steps, {} stem cells; redraw below {} blocks or {} actuated hinges",
        report.seed, report.max_steps, report.max_stem_cells, v.min_blocks, v.min_hinges
    )?;
    writeln!(
        out,
        "robot  blocks  noop  hinge  motor  actuated  size      draws  viable"
    )?;
    for r in &report.robots {
        let (c, [x, y, z]) = (r.counts, r.extent);
        writeln!(
            out,
            "{:>5}  {:>6}  {:>4}  {:>5}  {:>5}  {:>8}  {:<8}  {:>5}  {}",
            r.robot,
            c.total(),
            c.noop,
            c.hinge,
            c.motor,
            r.actuated_hinges,
            format!("{x}x{y}x{z}"),
            r.draws,
            if r.viable { "yes" } else { "no" }
        )?;
    }
    Ok(())
}

/// Defaults shown in `--help` come from the model; these keep the doc strings honest.
const _: () = assert!(DEFAULT_MAX_STEPS == 20 && DEFAULT_MAX_STEM_CELLS == 10);
