//! A headless run's folder: its picks (`gen<g>-robot<k>.ron`), its lineage (`session.ron`)
//! and the run so far (`headless.ron`: its arguments, its lineage and every generation's
//! rows), all written after each generation. `headless.ron` is replaced atomically and last,
//! so it only ever names generations whose files are whole. Started again on the folder with
//! the same arguments, a run goes on from the generation after its last and writes the bytes
//! an uninterrupted run writes, since each generation's draws come from the seed and the
//! generation's number; with more `--generations` it breeds on.

use super::rows::HeadlessRun;
use super::run_folder::{LOCK_FILE, SESSION_FILE};
use crate::breeding::{Outsider, Population, Session, SessionError, Settings};
use crate::files::saved_genomes::{SavedGenomesError, robot_file_name, saved_genome};
use crate::files::{self, FileError, Format, to_text};
use crate::model::GENERATION_SIZE;
use crate::sim::solver::SolverEffort;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The run so far, in its folder.
pub const HEADLESS_FILE: &str = "headless.ron";
/// Written by this version; others are refused.
const STATE_FORMAT: u32 = 1;
/// Every generation adds nine robots' rows (a few kB): far more than a document's limit for
/// a long run.
const STATE_MAX_BYTES: u64 = 4 << 30;

/// What a run was asked for, `--generations` and `--threads` aside: a folder goes on only
/// with the run that wrote it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HeadlessArguments {
    pub settings: Settings,
    pub seconds: f64,
    /// As `--pick` names it.
    pub pick: String,
    /// The genome files it started from, as read (on the run's task).
    pub genomes: Vec<Outsider>,
    pub solver: SolverEffort,
}

impl HeadlessArguments {
    /// The first argument that differs between two runs, as the command line names it.
    fn first_difference(&self, other: &HeadlessArguments) -> Option<&'static str> {
        let (a, b) = (self, other);
        let (s, t) = (&a.settings, &b.settings);
        [
            (s.seed != t.seed, "seed"),
            (a.seconds.to_bits() != b.seconds.to_bits(), "seconds"),
            (a.pick != b.pick, "pick"),
        ]
        .into_iter()
        .find_map(|(differs, name)| differs.then_some(name))
        .or_else(|| s.first_difference(t))
        .or_else(|| (a.genomes != b.genomes).then_some("genome"))
        .or_else(|| (a.solver != b.solver).then_some("solver"))
        .or_else(|| (a != b).then_some("arguments"))
    }
}

/// A run that has made at least one generation: its lineage (the last generation picked)
/// and its rows.
#[derive(Debug)]
pub struct RunSoFar {
    pub session: Session,
    pub run: HeadlessRun,
}

/// `headless.ron`.
#[derive(Serialize, Deserialize)]
struct StateFile {
    format: u32,
    arguments: HeadlessArguments,
    session: Session,
    run: HeadlessRun,
}

#[derive(Debug, thiserror::Error)]
pub enum HeadlessFolderError {
    #[error(transparent)]
    File(#[from] FileError),
    #[error(transparent)]
    Folder(#[from] SavedGenomesError),
    #[error(
        "{0}: a run whose {1} differs: give the arguments it was started with to go on with it, or another --out"
    )]
    OtherRun(String, &'static str),
    #[error("{0}: a headless run of format {1}; this version reads format {STATE_FORMAT}")]
    Format(String, u32),
    #[error("{0}: {1}")]
    Lineage(String, SessionError),
    #[error("{0}: its lineage and its rows disagree; remove the folder to start again")]
    Disagree(String),
    #[error(
        "{0}: holds files but no {HEADLESS_FILE}: not a headless run's folder, give a new or empty --out"
    )]
    NotARun(String),
    #[error("{0}: cannot read the folder: {1}")]
    Read(String, std::io::Error),
}

/// The run `folder` holds, if any: `None` for a missing or empty folder (a lock file aside),
/// which a new run may take; a run with other arguments, or files of something else, is
/// refused.
pub fn open(folder: &Path, arguments: &HeadlessArguments) -> Result<Option<RunSoFar>, HeadlessFolderError> {
    let path = folder.join(HEADLESS_FILE);
    if path.exists() {
        return read(&path, arguments).map(Some);
    }
    // The lock file of the run that holds the folder (or of one killed) is no file of a run.
    let others = |entries: std::fs::ReadDir| entries.flatten().any(|e| e.file_name() != LOCK_FILE);
    match std::fs::read_dir(folder).map(|entries| !others(entries)) {
        Ok(true) => Ok(None),
        Ok(false) => Err(HeadlessFolderError::NotARun(folder.display().to_string())),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(None),
        Err(e) => Err(HeadlessFolderError::Read(folder.display().to_string(), e)),
    }
}

fn read(path: &Path, arguments: &HeadlessArguments) -> Result<RunSoFar, HeadlessFolderError> {
    let shown = path.display().to_string();
    let text = files::read_text_up_to(path, STATE_MAX_BYTES)?;
    let file: StateFile = files::parse(&text, Format::Ron).map_err(|e| FileError::new(path, e))?;
    if file.format != STATE_FORMAT {
        return Err(HeadlessFolderError::Format(shown, file.format));
    }
    if let Some(argument) = arguments.first_difference(&file.arguments) {
        return Err(HeadlessFolderError::OtherRun(shown, argument));
    }
    let session = file.session;
    session
        .check()
        .map_err(|e| HeadlessFolderError::Lineage(shown.clone(), e))?;
    // A headless lineage is one branch: a generation a node, the last one current.
    let generations = &file.run.generations;
    let picks_a_robot = generations
        .iter()
        .all(|g| (1..=GENERATION_SIZE).contains(&g.picked));
    if !picks_a_robot || generations.is_empty() || session.path(session.current).len() != generations.len() {
        return Err(HeadlessFolderError::Disagree(shown));
    }
    Ok(RunSoFar {
        session,
        run: file.run,
    })
}

/// Writes what a generation adds to the folder (created if missing), `headless.ron` last:
/// the last pick of `run`, a robot of `population` (its current generation), into the file
/// its row names; the lineage `session`; and the run.
pub fn write(
    folder: &Path,
    arguments: &HeadlessArguments,
    population: &Population,
    session: &Session,
    run: &HeadlessRun,
) -> Result<(), HeadlessFolderError> {
    crate::files::saved_genomes::create_dir(folder)?;
    if let Some(last) = run.generations.last() {
        let slot = last.picked - 1;
        let saved = saved_genome(population, slot).ok_or(SavedGenomesError::NoSuchRobot(slot))?;
        files::write_replacing(&last.saved, to_text(&saved, Format::Ron).as_bytes())?;
    }
    files::save_session(&folder.join(SESSION_FILE), session)?;
    let file = StateFile {
        format: STATE_FORMAT,
        arguments: arguments.clone(),
        session: session.clone(),
        run: run.clone(),
    };
    files::write_replacing(
        &folder.join(HEADLESS_FILE),
        to_text(&file, Format::Ron).as_bytes(),
    )?;
    Ok(())
}

/// Where generation `generation`'s pick `slot` (0-based) goes in `folder`.
pub fn pick_path(folder: &Path, generation: u32, slot: usize) -> PathBuf {
    folder.join(robot_file_name(generation, slot))
}
