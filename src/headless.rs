//! The headless mode: the same sim plugins on `MinimalPlugins`, run generation after
//! generation with a robot picked by rule instead of by eye, as fast as the CPU allows.

use crate::model::viability::GENERATION_SIZE;
use crate::model::{BlockCounts, slot_rng};
use crate::sim::measure::Measurements;
use crate::sim::physics::PHYSICS_HZ;
use crate::sim::population::{Population, Settings};
use crate::sim::world::Arena;
use crate::sim::{headless_app, oscillator::SimClock};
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
    /// The largest displacement since the oscillation began; unstable robots never win.
    Farthest,
    /// Uniformly, from a stream of the generation's seed.
    Random,
}

impl FromStr for Pick {
    type Err = String;

    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "farthest" => Ok(Pick::Farthest),
            "random" => Ok(Pick::Random),
            _ => match s.parse::<usize>() {
                Ok(k @ 1..=GENERATION_SIZE) => Ok(Pick::Slot(k - 1)),
                _ => Err(format!("'{s}' is not a robot 1..=9, 'farthest' or 'random'")),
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
    pub progress: bool,
}

/// Upper bounds that keep a typo from running for days.
pub const MAX_GENERATIONS: u32 = 100_000;
pub const MAX_SECONDS: f64 = 3_600.0;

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
    pub robots: Vec<RobotReport>,
    /// 1..=9.
    pub picked: usize,
    /// The picked genome's file.
    pub saved: PathBuf,
}

#[derive(Debug, Serialize)]
pub struct RobotReport {
    /// 1..=9, as the window numbers the pads.
    pub robot: usize,
    pub counts: BlockCounts,
    pub hinges: usize,
    pub actuated_hinges: usize,
    /// Hinge numbers (birth order) welded shut by a loop.
    pub locked_hinges: Vec<usize>,
    pub segments: usize,
    /// Horizontal travel of the centre of mass since t = 5 s, metres.
    pub displacement_m: f32,
    /// Block 0's centre at the end of the run, metres.
    pub core: [f32; 3],
    pub centre_of_mass: [f32; 3],
    /// Largest |angle| per hinge (radians), null for a locked hinge.
    pub max_abs_angle_rad: Vec<Option<f32>>,
    pub unstable: bool,
    pub unstable_at_s: Option<f64>,
    pub draws: u32,
    pub viable: bool,
}

pub fn validate(options: &Options) -> Result<(), String> {
    if !(1..=MAX_GENERATIONS).contains(&options.generations) {
        return Err(format!(
            "--generations {} is outside 1..={MAX_GENERATIONS}",
            options.generations
        ));
    }
    if !(options.seconds > 0.0 && options.seconds <= MAX_SECONDS) {
        return Err(format!(
            "--seconds {} is outside (0, {MAX_SECONDS}]",
            options.seconds
        ));
    }
    Ok(())
}

/// Runs every generation, saving each picked genome into `options.out`.
pub fn run(options: &Options) -> Result<Report, String> {
    validate(options)?;
    std::fs::create_dir_all(&options.out)
        .map_err(|e| format!("{}: cannot create the folder: {e}", options.out.display()))?;
    let steps = (options.seconds * PHYSICS_HZ).round().max(1.0) as u64;
    let bar = progress_bar(options, steps);
    let mut app = headless_app(Population::random(options.settings));
    let mut generations = Vec::new();
    for g in 0..options.generations {
        app.update(); // spawns the generation; the clock restarts at 0
        while app.world().resource::<SimClock>().steps() < steps {
            app.update();
            let done = u64::from(g) * steps + app.world().resource::<SimClock>().steps();
            if done.is_multiple_of(30) {
                bar.set_position(done);
            }
        }
        let world = app.world();
        let population = world.resource::<Population>();
        let robots = robot_reports(
            population,
            world.resource::<Arena>(),
            world.resource::<Measurements>(),
        );
        let picked = pick(options.pick, &robots, population.current().seed);
        let saved = crate::saved_genomes::save_robot(&options.out, population, picked)?;
        generations.push(GenerationReport {
            generation: population.generation(),
            seed: population.current().seed,
            parent: population.current().parent.map(|p| p.slot + 1),
            robots,
            picked: picked + 1,
            saved,
        });
        if g + 1 < options.generations {
            bar.set_message(format!("generation {}", g + 1));
            app.world_mut()
                .resource_mut::<Population>()
                .evolve(picked)
                .map_err(|e| e.to_string())?;
        }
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

fn robot_reports(population: &Population, arena: &Arena, measurements: &Measurements) -> Vec<RobotReport> {
    population
        .robots()
        .iter()
        .zip(&arena.robots)
        .zip(&measurements.robots)
        .enumerate()
        .map(|(slot, ((individual, spawned), m))| RobotReport {
            robot: slot + 1,
            counts: individual.body_plan.counts(),
            hinges: individual.body_plan.hinges().len(),
            actuated_hinges: individual.body_plan.actuated_hinges(),
            locked_hinges: spawned.assembly.locked_hinges.clone(),
            segments: spawned.assembly.segments.len(),
            displacement_m: m.displacement_m,
            core: m.core.to_array(),
            centre_of_mass: m.centre_of_mass.to_array(),
            max_abs_angle_rad: m.max_abs_angle.clone(),
            unstable: m.unstable(),
            unstable_at_s: m.unstable_at_s,
            draws: individual.draws,
            viable: individual.viable,
        })
        .collect()
}

/// The 0-based slot `rule` picks; `seed` is the generation's.
pub fn pick(rule: Pick, robots: &[RobotReport], seed: u64) -> usize {
    match rule {
        Pick::Slot(k) => k.min(robots.len().saturating_sub(1)),
        // Ties go to the lower robot number, so the pick is reproducible.
        Pick::Farthest => robots
            .iter()
            .enumerate()
            .filter(|(_, r)| !r.unstable)
            .fold(None, |best: Option<(usize, f32)>, (k, r)| match best {
                Some((_, d)) if d >= r.displacement_m => best,
                _ => Some((k, r.displacement_m)),
            })
            .map_or(0, |(k, _)| k),
        // Stream 9 of the generation's seed: slots 0..9 use streams 0..9 for their draws.
        Pick::Random => slot_rng(seed, GENERATION_SIZE).random_range(0..robots.len().max(1)),
    }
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
        let origin = match g.parent {
            Some(p) => format!("mutants of robot {p} of generation {}", g.generation - 1),
            None => "random".to_string(),
        };
        writeln!(out, "\ngeneration {} (seed {}, {origin})", g.generation, g.seed)?;
        writeln!(
            out,
            "robot  blocks  noop  hinge  motor  hinges  actuated  locked  displacement  unstable"
        )?;
        for r in &g.robots {
            let c = r.counts;
            writeln!(
                out,
                "{:>4}{} {:>6}  {:>4}  {:>5}  {:>5}  {:>6}  {:>8}  {:>6}  {:>10.4} m  {}",
                r.robot,
                if r.robot == g.picked { '*' } else { ' ' },
                c.total(),
                c.noop,
                c.hinge,
                c.motor,
                r.hinges,
                r.actuated_hinges,
                r.locked_hinges.len(),
                r.displacement_m,
                match r.unstable_at_s {
                    Some(t) => format!("yes (at {t:.2} s)"),
                    None => "no".to_string(),
                }
            )?;
        }
        writeln!(out, "picked robot {} ({})", g.picked, report.pick)?;
    }
    Ok(())
}
