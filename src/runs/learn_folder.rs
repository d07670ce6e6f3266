//! A learning's folder: while it runs, its state after every generation (`state.ron`,
//! replaced atomically), so a learning killed at any moment goes on from its last generation
//! and writes the bytes an uninterrupted one writes; once finished, `learning.csv` and
//! `learned.ron` and no state.

use super::learning::{LearnLine, LearnState, Learning};
use super::run_folder::STATE_FILE;
use crate::breeding::{LearnPlan, Settings};
use crate::files::{self, FileError, Format, Provenance, SavedGenome, to_text};
use crate::model::{DevParams, Gait, Genotype, Individual};
use crate::sim::solver::SolverEffort;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// A finished learning's curve; its presence without a state marks the learning finished.
pub const LEARNING_CURVE_FILE: &str = "learning.csv";
/// The genome with its learned gait.
pub const LEARNED_FILE: &str = "learned.ron";
const STATE_FORMAT: u32 = 1;

/// What a learning was asked for: a state resumes only the learning that wrote it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
struct LearnArguments {
    settings: Settings,
    plan: LearnPlan,
    genome: Genotype,
    /// What the genome grows with (an adopted one's own).
    params: DevParams,
    gait: Option<Gait>,
    solver: SolverEffort,
}

impl LearnArguments {
    fn of(learning: &Learning) -> Self {
        LearnArguments {
            settings: learning.settings,
            plan: learning.plan,
            genome: learning.robot.genome.genotype(),
            params: learning.robot.genome.params(),
            gait: learning.robot.gait.clone(),
            solver: learning.effort,
        }
    }

    /// The first argument that differs, as the command line names it.
    fn first_difference(&self, other: &LearnArguments) -> Option<&'static str> {
        let (a, b) = (self, other);
        [
            (
                a.genome != b.genome || a.params != b.params || a.gait != b.gait,
                "genome (the file or --robot)",
            ),
            (a.plan.evaluations != b.plan.evaluations, "evaluations"),
            (a.plan.seconds.to_bits() != b.plan.seconds.to_bits(), "seconds"),
            (a.plan.drops != b.plan.drops, "drops"),
            (a.plan.seed != b.plan.seed, "seed"),
            (a.settings.task != b.settings.task, "task"),
            (a.solver != b.solver, "solver"),
        ]
        .into_iter()
        .find_map(|(differs, name)| differs.then_some(name))
        .or_else(|| (a != b).then_some("arguments"))
    }
}

/// `state.ron` of a learning.
#[derive(Serialize, Deserialize)]
struct StateFile {
    format: u32,
    arguments: LearnArguments,
    state: LearnState,
}

#[derive(Debug, thiserror::Error)]
pub enum LearnFolderError {
    #[error(transparent)]
    File(#[from] FileError),
    #[error(transparent)]
    Folder(#[from] crate::files::saved_genomes::SavedGenomesError),
    #[error(
        "{0}: the state of another learning, whose {1} differs: give the arguments it was started with to resume it, or another --out"
    )]
    OtherLearning(String, &'static str),
    #[error("{0}: a learning's state of format {1}; this version reads format {STATE_FORMAT}")]
    Format(String, u32),
    #[error(
        "{0}: holds learned.ron but neither learning.csv nor state.ron: not a learning's folder, give another --out"
    )]
    NotALearning(String),
    #[error("{0}: {1}")]
    Curve(String, String),
    #[error("{0}: its plan: {1}")]
    Plan(String, crate::breeding::LearnPlanError),
    #[error("{0}: its distribution is not one of the robot's {1} numbers; remove the state to start again")]
    Dimension(String, usize),
}

/// What a learning's folder holds.
#[derive(Debug)]
pub enum LearnFolder {
    Fresh,
    Unfinished(LearnState),
    /// Its curve; it is left alone.
    Finished(Vec<LearnLine>),
}

/// What `folder` holds of `learning`; a state written by another learning is refused.
pub fn open(folder: &Path, learning: &Learning) -> Result<LearnFolder, LearnFolderError> {
    let state = folder.join(STATE_FILE);
    if state.exists() {
        let file = read_state(&state)?;
        if let Some(argument) = LearnArguments::of(learning).first_difference(&file.arguments) {
            return Err(LearnFolderError::OtherLearning(
                state.display().to_string(),
                argument,
            ));
        }
        return Ok(LearnFolder::Unfinished(file.state));
    }
    let curve = folder.join(LEARNING_CURVE_FILE);
    if curve.exists() {
        let text = files::read_text(&curve)?;
        return csv::Reader::from_reader(text.as_bytes())
            .deserialize()
            .collect::<Result<Vec<LearnLine>, _>>()
            .map(LearnFolder::Finished)
            .map_err(|e| LearnFolderError::Curve(curve.display().to_string(), e.to_string()));
    }
    if folder.join(LEARNED_FILE).exists() {
        return Err(LearnFolderError::NotALearning(folder.display().to_string()));
    }
    Ok(LearnFolder::Fresh)
}

fn read_state(path: &Path) -> Result<StateFile, LearnFolderError> {
    let text = files::read_text(path)?;
    let file: StateFile = files::parse(&text, Format::Ron).map_err(|e| FileError::new(path, e))?;
    if file.format != STATE_FORMAT {
        return Err(LearnFolderError::Format(path.display().to_string(), file.format));
    }
    file.arguments
        .plan
        .validate_to_run()
        .map_err(|e| LearnFolderError::Plan(path.display().to_string(), e))?;
    Ok(file)
}

/// The learning whose state is in `folder`, rebuilt from the arguments it was started with
/// (to run on `threads`), and its state: what the window resumes.
pub fn open_stopped(folder: &Path, threads: usize) -> Result<(Learning, LearnState), LearnFolderError> {
    let path = folder.join(STATE_FILE);
    let file = read_state(&path)?;
    let a = file.arguments;
    let learning = Learning {
        settings: a.settings,
        plan: a.plan,
        robot: Individual::grow(a.genome, a.params).with_gait(a.gait),
        threads,
        effort: a.solver,
    };
    fits(&path, &learning, &file.state)?;
    Ok((learning, file.state))
}

/// A state whose distribution has the robot's 2n + 1 numbers, so the learning can go on.
fn fits(path: &Path, learning: &Learning, state: &LearnState) -> Result<(), LearnFolderError> {
    let numbers = 2 * learning.robot.actuated().len() + 1;
    let cma = crate::model::CmaEs::resumed(state.cma.clone(), learning.plan.seed);
    match cma.is_ok() && state.cma.mean.len() == numbers {
        true => Ok(()),
        false => Err(LearnFolderError::Dimension(path.display().to_string(), numbers)),
    }
}

/// Replaces the learning's state in `folder` (created if missing) with `state`.
pub fn write_state(folder: &Path, learning: &Learning, state: &LearnState) -> Result<(), LearnFolderError> {
    crate::files::saved_genomes::create_dir(folder)?;
    let file = StateFile {
        format: STATE_FORMAT,
        arguments: LearnArguments::of(learning),
        state: state.clone(),
    };
    files::write_replacing(&folder.join(STATE_FILE), to_text(&file, Format::Ron).as_bytes())?;
    Ok(())
}

/// The genome file of the learned robot: its genome, bred on its task, with the best gait,
/// its provenance naming the learning of `source`.
pub fn learned_genome(learning: &Learning, state: &LearnState, source: &str) -> SavedGenome {
    let robot = &learning.robot;
    let plan = &learning.plan;
    let best = state.best.as_ref();
    let provenance = Provenance {
        seed: Some(plan.seed),
        parent: Some(source.to_string()),
        learned: Some(format!(
            "learn: {} evaluations of {} s on {} drops, seed {}; before {:.4} m, after {:.4} m",
            state.evaluations(),
            plan.seconds,
            plan.drops,
            plan.seed,
            state.before.fitness(),
            best.map_or(0.0, |b| b.score.fitness()),
        )),
        ..Provenance::new()
    };
    let s = &learning.settings;
    SavedGenome::new(
        robot.genome.genotype(),
        robot.genome.params(),
        s.controller,
        provenance,
    )
    .on(s.task)
    .with_gait(best.map(|b| b.gait.clone()))
}

/// Writes a finished learning's results into `folder`, then removes its state: the curve and
/// the learned genome of `source`. Returns the paths written.
pub fn finish(
    folder: &Path,
    learning: &Learning,
    finished: &LearnState,
    source: &str,
) -> Result<Vec<PathBuf>, LearnFolderError> {
    crate::files::saved_genomes::create_dir(folder)?;
    let mut csv = csv::Writer::from_writer(Vec::new());
    for line in &finished.lines {
        // Numbers into memory: this cannot fail.
        let _ = csv.serialize(line);
    }
    let written = vec![folder.join(LEARNING_CURVE_FILE), folder.join(LEARNED_FILE)];
    files::write_replacing(&written[0], &csv.into_inner().unwrap_or_default())?;
    let learned = learned_genome(learning, finished, source);
    files::write_replacing(&written[1], to_text(&learned, Format::Ron).as_bytes())?;
    match std::fs::remove_file(folder.join(STATE_FILE)) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            return Err(FileError::io(folder.join(STATE_FILE), &e).into());
        }
        _ => {}
    }
    Ok(written)
}
