//! `watchmaker learn`: a gait learned for one body (SPEC 14), from a genome file or one robot
//! of a session, into a folder that a killed learning resumes from.

use super::CliError;
use super::args::LearnArgs;
use super::progress::Progress;
use crate::breeding::{LearnPlan, Settings};
use crate::files::{self, SAVED_GENOMES_DIR, utc_timestamp};
use crate::model::Individual;
use crate::runs::learn_folder::{self, LearnFolder};
use crate::runs::learning::{LearnLine, LearnState, Learning, learn as run_learning};
use crate::runs::run_folder;
use crate::runs::search::{Cancelled, Watch};
use crate::sim::solver::SolverEffort;
use std::io::Write;
use std::path::Path;
use std::sync::atomic::Ordering;
use std::time::SystemTime;

pub fn learn(args: &LearnArgs, out: &mut impl Write) -> Result<(), CliError> {
    let (robot, settings, source) = robot_of(args)?;
    let settings = Settings {
        task: args.task.or_file(Some(settings.task)),
        ..settings
    };
    let plan = LearnPlan {
        evaluations: args.evaluations,
        seconds: args.seconds,
        drops: args.drops,
        seed: args.seed,
    };
    plan.validate_to_run()?;
    let learning = Learning {
        settings,
        plan,
        robot,
        threads: args.threads.map_or_else(crate::sim::cores, |t| t as usize),
        effort: SolverEffort::Rule,
    };
    learning.actuated()?;
    let folder = args.out.clone().unwrap_or_else(|| {
        Path::new(SAVED_GENOMES_DIR).join(format!("learn-{}", utc_timestamp(SystemTime::now())))
    });
    let progress = Progress::learning(learning.evaluations());
    let lock = run_folder::lock(&folder)?;
    let resumed = match learn_folder::open(&folder, &learning)? {
        LearnFolder::Finished(_) => {
            lock.release();
            progress.finish();
            writeln!(out, "{}: finished, left alone", folder.display())?;
            return Ok(());
        }
        LearnFolder::Unfinished(state) => {
            progress.note(&format!(
                "resuming after generation {} from {}",
                state.lines.len(),
                folder.display()
            ));
            Some(state)
        }
        LearnFolder::Fresh => None,
    };
    progress.run_begins(0, resumed.as_ref().map_or(0, LearnState::evaluations));
    let state = go(&learning, &folder, resumed, (&progress, out))?;
    for path in learn_folder::finish(&folder, &learning, &state, &source)? {
        progress.note(&format!("wrote {}", path.display()));
    }
    lock.release();
    progress.finish();
    let after = state.best.as_ref().map_or(0.0, |b| b.score.fitness());
    writeln!(
        out,
        "learned gait: {:.2} -> {:.2} m ({} tries)",
        state.before.fitness(),
        after,
        state.evaluations()
    )?;
    Ok(())
}

/// The robot asked for, the settings it was bred with and a name for it.
fn robot_of(args: &LearnArgs) -> Result<(Individual, Settings, String), CliError> {
    let name = args.file.display().to_string();
    match args.robot {
        Some(address) => {
            let session = files::load_session(&args.file)?;
            let node = super::sessions::node_of(&session, address.generation, args.node)?;
            let population = session.regrow(node)?;
            let robot = population.robots().get(address.slot()).cloned().ok_or_else(|| {
                CliError::NoSuchGeneration(format!(
                    "generation {} has no robot {}",
                    address.generation, address.robot
                ))
            })?;
            let source = format!(
                "{name}: generation {} robot {}",
                address.generation, address.robot
            );
            Ok((robot, population.settings, source))
        }
        None => {
            let saved = files::load(&args.file)?;
            let robot = Individual::grow(saved.genome.clone(), saved.params()).with_gait(saved.gait.clone());
            let settings = Settings {
                params: saved.params(),
                controller: saved.controller,
                encoding: saved.genome.encoding(),
                task: saved.task,
                ..Settings::default()
            };
            Ok((robot, settings, name))
        }
    }
}

/// The learning from `resumed` (or its start) to its end, its state written after every
/// generation and its lines printed; a signal stops it with its state kept.
fn go(
    learning: &Learning,
    folder: &Path,
    resumed: Option<LearnState>,
    (progress, out): (&Progress, &mut impl Write),
) -> Result<LearnState, CliError> {
    for (g, line) in resumed.iter().flat_map(|s| s.lines.iter().enumerate()) {
        progress.above(|| writeln!(out, "{}", line_text(g + 1, line)))?;
    }
    let mut done = resumed.as_ref().map_or(0, |s| s.lines.len());
    let (mut failed, watch) = (None, Watch::default());
    let result = progress.follow(&watch, || {
        run_learning(learning, &watch, resumed, |state| {
            match learn_folder::write_state(folder, learning, state) {
                Ok(()) => done = state.lines.len(),
                Err(e) => {
                    failed.get_or_insert(e);
                    watch.cancel.store(true, Ordering::Relaxed);
                }
            }
            if let Some(line) = state.lines.last() {
                let _ = progress.above(|| writeln!(out, "{}", line_text(state.lines.len(), line)));
            }
        })
    });
    if let Some(e) = failed {
        return Err(e.into());
    }
    result.map_err(|Cancelled| CliError::LearningInterrupted {
        done,
        folder: folder.display().to_string(),
    })
}

fn line_text(generation: usize, l: &LearnLine) -> String {
    format!(
        "generation {generation:>3}: {:>5} tries, best {:.4}, median {:.4}, sigma {:.4}",
        l.evaluations, l.best, l.median, l.sigma
    )
}
