//! `watchmaker evolve` (automated runs, SPEC 10) and `watchmaker compare` (two groups of runs
//! by the Mann-Whitney U test), with the lines they print.

use super::CliError;
use super::args::{CompareArgs, EvolveArgs};
use super::progress::Progress;
use crate::breeding::Settings;
use crate::breeding::{Fitness, SearchPlan};
use crate::export::picture::figure::{self, Axes, Band};
use crate::export::picture::write_png;
use crate::files::{self, Format, SAVED_GENOMES_DIR, SavedGenome, to_text, utc_timestamp};
use crate::model::DevParams;
use crate::runs::compare::{self, Checkpoint};
use crate::runs::run_folder::{self, RunFolder};
use crate::runs::search::{self, Cancelled, GenerationLine, Search, SearchState, Watch};
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::Ordering;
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
    let settings = settings_of(args, from.as_ref())?;
    let plan = SearchPlan {
        population: args.population as usize,
        generations: 0,
        seconds: args.seconds,
        fitness: args.fitness.unwrap_or(Fitness::default_for(settings.task)),
        drops: args.drops,
    };
    plan.validate_to_run()?;
    plan.validate_on(settings.task)?;
    let generations = match (args.generations, args.evaluations) {
        (_, Some(e)) => SearchPlan::generations_for(plan.population, e)?,
        (Some(g), None) => g,
        (None, None) => 10,
    };
    let plan = SearchPlan { generations, ..plan };
    plan.validate_to_run()?;
    let dir = args.out.clone().unwrap_or_else(|| {
        Path::new(SAVED_GENOMES_DIR).join(format!("evolve-{}", utc_timestamp(SystemTime::now())))
    });
    let searches: Vec<(u64, Search)> = (args.first_run..args.first_run + args.runs)
        .map(|run| {
            let search = Search {
                settings: Settings {
                    seed: search::run_seed(args.seed, run),
                    ..settings
                },
                plan,
                from: from.as_ref().map(|f| f.genome.clone()),
                threads: args.threads.map_or_else(crate::sim::cores, |t| t as usize),
                effort: args.solver,
                prune: search::Prune::Hopeless,
            };
            (run, search)
        })
        .collect();
    let progress = Progress::new(plan.evaluations() * args.runs, args.json);
    let mut document = EvolveDocument { runs: Vec::new() };
    for (run, search) in &searches {
        let folder = dir.join(format!("run-{run}"));
        let job = OneRun {
            run: *run,
            search,
            folder: &folder,
            json: args.json,
            progress: &progress,
        };
        document.runs.push(job.carry_out(out)?);
    }
    progress.finish();
    if args.json {
        out.write_all(to_text(&document, Format::Json).as_bytes())?;
    }
    Ok(())
}

/// What every run draws with (mutants of a file keep its encoding, and a direct genome its
/// sine controller); each run's seed is its own.
fn settings_of(args: &EvolveArgs, from: Option<&SavedGenome>) -> Result<Settings, CliError> {
    let params = args
        .dev
        .params(from.map_or(DevParams::default(), |f| f.params()))?;
    let (controller, encoding) = args.control.chosen()?;
    let (controller, encoding) = match from {
        Some(f) => (f.genome.controller(controller), f.genome.encoding()),
        None => (controller, encoding),
    };
    Ok(Settings {
        rate: args.rate.rate()?,
        params,
        viability: args.viability.viability()?,
        seed: args.seed,
        controller,
        encoding,
        task: args.control.task.or_file(from.map(|f| f.task)),
    })
}

/// Run `run` of `evolve`, in `folder`.
struct OneRun<'a> {
    run: u64,
    search: &'a Search,
    folder: &'a Path,
    json: bool,
    progress: &'a Progress,
}

impl OneRun<'_> {
    /// Left alone when finished, resumed from its state when unfinished, else started; its
    /// state written after every generation, its lines printed as they come (a resumed run's
    /// earlier ones first) and its results written at the end.
    fn carry_out(&self, out: &mut impl Write) -> Result<RunDocument, CliError> {
        let OneRun {
            run,
            search,
            folder,
            progress,
            ..
        } = *self;
        let document = |generations| RunDocument {
            run,
            seed: search.settings.seed,
            folder: folder.to_path_buf(),
            generations,
        };
        let evaluations = search.plan.evaluations();
        let lock = run_folder::lock(folder)?;
        if let crate::files::Lock::Unsupported { path } = &lock {
            progress.note(&format!(
                "run {run}: {} cannot be locked on this file system; make sure no other evolve writes into {}",
                path.display(),
                folder.display()
            ));
        }
        let resumed = match run_folder::open(folder, search)? {
            RunFolder::Finished(lines) => {
                lock.release();
                progress.run_begins(run, evaluations);
                progress.run_ends(evaluations);
                progress.note(&format!(
                    "run {run}: finished in {}, left alone",
                    folder.display()
                ));
                return Ok(document(lines));
            }
            RunFolder::Unfinished(state) => {
                let after = state.lines.last().map_or(0, |l| l.generation);
                progress.note(&format!(
                    "run {run}: resuming after generation {after} from {}",
                    folder.display()
                ));
                Some(state)
            }
            RunFolder::Fresh => None,
        };
        progress.run_begins(run, resumed.as_ref().map_or(0, |s| s.evaluations()));
        let state = self.go(resumed, out)?;
        for path in run_folder::finish(folder, &format!("run-{run}"), search, &state)? {
            progress.note(&format!("wrote {}", path.display()));
        }
        lock.release();
        progress.run_ends(evaluations);
        Ok(document(state.lines))
    }

    /// The search from `resumed` (or from the start) to its end, its state written after
    /// every generation and its lines printed; a signal stops it with its state kept.
    fn go(&self, resumed: Option<SearchState>, out: &mut impl Write) -> Result<SearchState, CliError> {
        let OneRun {
            run,
            search,
            folder,
            json,
            progress,
        } = *self;
        if !json {
            for line in resumed.iter().flat_map(|s| &s.lines) {
                progress.above(|| writeln!(out, "{}", line_text(run, line)))?;
            }
        }
        let mut done = resumed
            .as_ref()
            .and_then(|s| s.lines.last())
            .map(|l| l.generation);
        let (mut failed, watch) = (None, Watch::default());
        let result = progress.follow(&watch, || {
            search::run(search, &watch, resumed, |state| {
                let line = state.lines.last().expect("a state has a line per generation");
                match run_folder::write_state(folder, search, state) {
                    Ok(()) => done = Some(line.generation),
                    Err(e) => {
                        failed.get_or_insert(e);
                        watch.cancel.store(true, Ordering::Relaxed);
                    }
                }
                if !json {
                    let _ = progress.above(|| writeln!(out, "{}", line_text(run, line)));
                }
                progress.generation(run, line, search.plan.evaluations(), &watch);
            })
        });
        if let Some(e) = failed {
            return Err(e.into());
        }
        result.map_err(|Cancelled| CliError::Interrupted {
            run,
            done,
            folder: folder.display().to_string(),
        })
    }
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

/// The y axis of the figure: the fitness both groups selected for, with its unit.
fn fitness_axis(a: Option<Fitness>, b: Option<Fitness>) -> String {
    let name = |f: Fitness| match f {
        Fitness::Distance => "best distance so far (m)",
        Fitness::Novelty => "best novelty so far (morphology space, no unit)",
        Fitness::Push => "best push so far (m the ball went)",
    };
    match (a, b) {
        (Some(a), Some(b)) if a == b => name(a).into(),
        (Some(a), Some(b)) => format!("best fitness so far (A {}, B {})", a.name(), b.name()),
        (Some(f), None) | (None, Some(f)) => name(f).into(),
        (None, None) => "best fitness so far".into(),
    }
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
    let on = match (compare::task_of(&args.a), compare::task_of(&args.b)) {
        (Some(a), Some(b)) if a == b => format!(" on {a}"),
        (Some(a), Some(b)) => format!(" (A on {a}, B on {b})"),
        _ => String::new(),
    };
    let axes = Axes {
        title: format!(
            "{} vs {}{on}: median and interquartile range over the runs",
            args.a.display(),
            args.b.display()
        ),
        x: "evaluations".into(),
        y: fitness_axis(compare::fitness_of(&args.a), compare::fitness_of(&args.b)),
    };
    let picture = figure::bands(&bands, &axes)?;
    Ok(write_png(&picture.into(), path)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_figure_names_the_fitness_its_groups_selected_for_with_its_unit() {
        let (d, n) = (Some(Fitness::Distance), Some(Fitness::Novelty));
        assert_eq!(fitness_axis(d, d), "best distance so far (m)");
        assert_eq!(
            fitness_axis(None, n),
            "best novelty so far (morphology space, no unit)"
        );
        assert_eq!(fitness_axis(d, n), "best fitness so far (A distance, B novelty)");
        assert_eq!(fitness_axis(None, None), "best fitness so far");
    }
}
