//! `watchmaker evolve` (automated runs, SPEC 10) and `watchmaker compare` (two groups of runs
//! by the Mann-Whitney U test), with the lines they print.

use super::CliError;
use super::args::{CompareArgs, EvolveArgs};
use crate::breeding::SearchPlan;
use crate::breeding::Settings;
use crate::export::picture::figure::{self, Axes, Band};
use crate::export::picture::write_png;
use crate::files::{self, Format, SAVED_GENOMES_DIR, to_text, utc_timestamp};
use crate::model::DevParams;
use crate::runs::compare::{self, Checkpoint};
use crate::runs::search::{self, GenerationLine, Search, SearchError, Watch};
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

/// The `evolve --json` document: every run's lines.
#[derive(Serialize)]
struct EvolveDocument {
    runs: Vec<RunDocument>,
}

#[derive(Serialize)]
struct RunDocument {
    run: u64,
    seed: u64,
    folder: PathBuf,
    generations: Vec<GenerationLine>,
}

pub fn evolve(args: &EvolveArgs, out: &mut impl Write) -> Result<(), CliError> {
    let from = args.from.as_deref().map(files::load).transpose()?;
    let params = args
        .dev
        .params(from.as_ref().map_or(DevParams::default(), |f| f.params()))?;
    let (controller, encoding) = args.control.chosen()?;
    // Mutants of a file keep its encoding, and a direct genome its sine controller.
    let (controller, encoding) = match &from {
        Some(f) => (f.genome.controller(controller), f.genome.encoding()),
        None => (controller, encoding),
    };
    let settings = Settings {
        rate: args.rate.rate()?,
        params,
        viability: args.viability.viability()?,
        seed: args.seed,
        controller,
        encoding,
    };
    let mu = args.population as usize;
    let generations = match (args.generations, args.evaluations) {
        (_, Some(e)) => e.saturating_sub(mu as u64).div_ceil(mu as u64) as u32,
        (Some(g), None) => g,
        (None, None) => 10,
    };
    let dir = args.out.clone().unwrap_or_else(|| {
        Path::new(SAVED_GENOMES_DIR).join(format!("evolve-{}", utc_timestamp(SystemTime::now())))
    });
    let mut document = EvolveDocument { runs: Vec::new() };
    for run in args.first_run..args.first_run + args.runs {
        let search = Search {
            settings: Settings {
                seed: search::run_seed(args.seed, run),
                ..settings
            },
            plan: SearchPlan {
                population: mu,
                generations,
                seconds: args.seconds,
                fitness: args.fitness,
                drops: args.drops,
            },
            from: from.as_ref().map(|f| f.genome.clone()),
            threads: args.threads.map_or_else(crate::sim::cores, |t| t as usize),
            effort: args.solver.effort(),
        };
        document.runs.push(one_run(args, run, &search, &dir, out)?);
    }
    if args.json {
        out.write_all(to_text(&document, Format::Json).as_bytes())?;
    }
    Ok(())
}

/// Run `run` of `evolve`, its lines printed as they come and its folder written.
fn one_run(
    args: &EvolveArgs,
    run: u64,
    search: &Search,
    dir: &Path,
    out: &mut impl Write,
) -> Result<RunDocument, CliError> {
    let bar = progress(run, search.plan.evaluations());
    let mut lines = Vec::new();
    let result = search::run(search, &Watch::default(), |line| {
        bar.set_position(line.evaluations);
        if !args.json {
            let _ = writeln!(out, "{}", line_text(run, line));
        }
        lines.push(line.clone());
    })
    .map_err(SearchError::from)?;
    bar.finish_and_clear();
    let folder = dir.join(format!("run-{run}"));
    for path in search::save(&folder, &format!("run-{run}"), search, &result)? {
        let _ = writeln!(std::io::stderr(), "wrote {}", path.display());
    }
    Ok(RunDocument {
        run,
        seed: search.settings.seed,
        folder,
        generations: lines,
    })
}

fn progress(run: u64, evaluations: u64) -> ProgressBar {
    let bar = ProgressBar::new(evaluations);
    bar.set_style(
        ProgressStyle::with_template("run {msg} [{wide_bar}] {pos}/{len} evaluations, {eta} left")
            .expect("a valid template")
            .progress_chars("=> "),
    );
    bar.set_message(run.to_string());
    bar
}

fn line_text(run: u64, l: &GenerationLine) -> String {
    format!(
        "run {run} generation {:>3}: {:>6} evaluations, best {:.4}, median {:.4}, mean {:.4}, p25 {:.4}, p75 {:.4}, best size {}, archive {}",
        l.generation, l.evaluations, l.best, l.median, l.mean, l.p25, l.p75, l.best_size, l.archive
    )
}

/// The `compare --json` document.
#[derive(Serialize)]
struct CompareDocument {
    a: PathBuf,
    b: PathBuf,
    checkpoints: Vec<Checkpoint>,
}

pub fn compare(args: &CompareArgs, out: &mut impl Write) -> Result<(), CliError> {
    let a = compare::read_group(&args.a)?;
    let b = compare::read_group(&args.b)?;
    let last = a
        .iter()
        .chain(&b)
        .filter_map(|c| c.last())
        .map(|(e, _)| *e)
        .min()
        .unwrap_or(0);
    let mut at = if args.at.is_empty() {
        vec![last / 4, last / 2, last]
    } else {
        args.at.clone()
    };
    at.sort_unstable();
    at.dedup();
    let document = CompareDocument {
        a: args.a.clone(),
        b: args.b.clone(),
        checkpoints: compare::checkpoints(&a, &b, &at),
    };
    if let Some(path) = &args.plot {
        let written = plot(args, (&a, &b), path)?;
        super::note_written(path, &written);
    }
    if args.json {
        out.write_all(to_text(&document, Format::Json).as_bytes())?;
        return Ok(());
    }
    writeln!(
        out,
        "A = {} ({} runs), B = {} ({} runs): best fitness so far",
        args.a.display(),
        a.len(),
        args.b.display(),
        b.len()
    )?;
    writeln!(
        out,
        "evaluations   A median [p25, p75]        B median [p25, p75]            U        p    A12"
    )?;
    for c in &document.checkpoints {
        writeln!(
            out,
            "{:>11}   {:.4} [{:.4}, {:.4}]   {:.4} [{:.4}, {:.4}]   {:>6.1}   {:.4}   {:.3}",
            c.evaluations, c.a.median, c.a.p25, c.a.p75, c.b.median, c.b.p25, c.b.p75, c.u, c.p, c.a12
        )?;
    }
    Ok(())
}

/// The figure of both groups: median best-so-far and interquartile band over evaluations.
fn plot(
    args: &CompareArgs,
    (a, b): (&[compare::Curve], &[compare::Curve]),
    path: &Path,
) -> Result<PathBuf, CliError> {
    if !path.extension().is_some_and(|e| e.eq_ignore_ascii_case("png")) {
        return Err(CliError::NotPng(path.display().to_string()));
    }
    let group = |dir: &Path, curves: &[compare::Curve], colour| Band {
        name: format!("{} ({} runs)", dir.display(), curves.len()),
        colour,
        points: compare::band(curves),
    };
    let bands = [
        group(&args.a, a, [31, 119, 180]),
        group(&args.b, b, [230, 120, 20]),
    ];
    let axes = Axes {
        title: "best fitness so far: median and interquartile range".into(),
        x: "evaluations".into(),
        y: "fitness".into(),
    };
    let picture = figure::bands(&bands, &axes)?;
    Ok(write_png(&picture.into(), path)?)
}
