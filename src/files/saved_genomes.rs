//! The `saved_genomes/` folder as the window and the headless mode use it: a robot of the
//! population as a genome file, save one, list what is there, a file as a genome from
//! outside the lineage, the robots chosen for an export. Every write goes through `disk`, so
//! nothing is ever overwritten.

use super::disk::{FileError, utc_timestamp};
use super::genome_file::{self, Provenance, SavedGenome};
use super::session_file;
use super::text::Format;
use crate::breeding::{Outsider, Population, Session};
use crate::model::Difference;
use std::fs;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

/// Where the app keeps genomes.
pub const SAVED_GENOMES_DIR: &str = "saved_genomes";

#[derive(Debug, thiserror::Error)]
pub enum SavedGenomesError {
    #[error("robot {} does not exist", .0 + 1)]
    NoSuchRobot(usize),
    #[error("no robot is ticked for export")]
    NothingChosen,
    #[error("{path}: cannot create the folder: {source}")]
    CreateFolder { path: String, source: std::io::Error },
    #[error("{path}: cannot read the folder: {source}")]
    ReadFolder { path: String, source: std::io::Error },
    #[error(transparent)]
    File(#[from] FileError),
}

/// Robot `slot` of the current generation as a genome file: its genome, the parameters it
/// grew with, and where it came from.
pub fn saved_genome(population: &Population, slot: usize) -> Option<SavedGenome> {
    let robot = population.robots().get(slot)?;
    let record = population.current();
    // Slot 0 of an adopted generation is the loaded genome itself, not a mutant of it.
    let unchanged = slot < record.outsiders;
    let provenance = Provenance {
        seed: Some(record.seed),
        generation: Some(population.generation()),
        slot: Some(slot as u32),
        parent: record.parent_name().map(|name| {
            if unchanged {
                format!("{name} (unchanged)")
            } else {
                name
            }
        }),
        mutation_rate: (population.generation() > 0 && !unchanged).then(|| record.settings.rate.get()),
        draws: Some(robot.draws),
        max_lines: Some(record.settings.viability.max_lines).filter(|&k| k < crate::model::GENERATION_SIZE),
        ..Provenance::new()
    };
    Some(
        SavedGenome::new(
            robot.genome.genotype(),
            record.settings.params,
            record.settings.controller,
            provenance,
        )
        .on(record.settings.task)
        .with_gait(robot.gait.clone()),
    )
}

/// The name `save_robot` asks for: `gen<g>-robot<k>.ron`, k counted from 1.
pub fn robot_file_name(generation: u32, slot: usize) -> String {
    format!("gen{generation}-robot{}.ron", slot + 1)
}

/// Saves robot `slot` of the current generation as [`robot_file_name`] (or a free variant of
/// that name) in `dir`, creating the folder when needed; returns the path written.
pub fn save_robot(dir: &Path, population: &Population, slot: usize) -> Result<PathBuf, SavedGenomesError> {
    let saved = saved_genome(population, slot).ok_or(SavedGenomesError::NoSuchRobot(slot))?;
    create_dir(dir)?;
    let path = dir.join(robot_file_name(population.generation(), slot));
    Ok(genome_file::save_new(&path, &saved, Format::Ron)?)
}

/// One file of the folder, read or not.
#[derive(Clone, Debug)]
pub struct Listing {
    pub path: PathBuf,
    pub genome: Result<SavedGenome, super::FileProblem>,
}

impl Listing {
    pub fn name(&self) -> String {
        file_name(&self.path)
    }

    /// "generation 3, parent generation 2 robot 5": what the load list shows.
    pub fn summary(&self) -> String {
        match &self.genome {
            Err(e) => format!("unreadable: {e}"),
            Ok(saved) => {
                let p = &saved.provenance;
                let generation = p
                    .generation
                    .map_or_else(|| "generation ?".into(), |g| format!("generation {g}"));
                let parent = p.parent.as_deref().unwrap_or("none (random)");
                match saved.genome.encoding() {
                    crate::model::Encoding::Grn => format!("{generation}, parent {parent}"),
                    e => format!("{e} genome, {generation}, parent {parent}"),
                }
            }
        }
    }
}

fn file_name(path: &Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// The genome files (`.ron`, `.json`) directly in `dir`, by name, each parsed and validated.
/// A missing folder is an empty list: nothing has been saved yet.
pub fn list(dir: &Path) -> Result<Vec<Listing>, SavedGenomesError> {
    let mut paths: Vec<PathBuf> = files_in(dir)?
        .into_iter()
        .filter(|p| Format::from_path(p).is_some())
        .collect();
    paths.sort();
    Ok(paths
        .into_iter()
        .map(|path| Listing {
            genome: genome_file::load(&path).map_err(|e| e.problem),
            path,
        })
        .collect())
}

/// A genome file as a genome from outside the lineage, named by its file name.
pub fn outsider(saved: SavedGenome, path: &Path) -> Outsider {
    Outsider {
        params: saved.params(),
        controller: saved.controller,
        task: saved.task,
        genome: saved.genome,
        gait: saved.gait,
        source: file_name(path),
    }
}

/// The folder of `dir` that the window autosaves its sessions into.
pub const SESSIONS: &str = "sessions";

/// Where a session started at `now` is autosaved: `dir/sessions/<UTC start time>.ron`.
pub fn new_session_path(dir: &Path, now: SystemTime) -> PathBuf {
    dir.join(SESSIONS).join(format!("{}.ron", utc_timestamp(now)))
}

/// Writes `session` as a new file at `path` (or a free variant of it), creating its folder
/// when needed; returns the path written.
pub fn save_new_session_in_folder(path: &Path, session: &Session) -> Result<PathBuf, SavedGenomesError> {
    if let Some(folder) = path.parent() {
        create_dir(folder)?;
    }
    Ok(session_file::save_new_session(path, session)?)
}

/// One session file of `dir/sessions/`, read or not.
#[derive(Clone, Debug)]
pub struct SessionListing {
    pub path: PathBuf,
    pub session: Result<Session, super::FileProblem>,
}

impl SessionListing {
    pub fn name(&self) -> String {
        file_name(&self.path)
    }

    /// "14 generations, 2 branches, at generation 5".
    pub fn summary(&self) -> String {
        match &self.session {
            Err(e) => format!("unreadable: {e}"),
            Ok(s) => {
                let branches = s.branch_tips();
                let current = s.nodes[s.current].generation;
                format!(
                    "{} generations, {branches} branch{}, at generation {current}",
                    s.nodes.len(),
                    if branches == 1 { "" } else { "es" }
                )
            }
        }
    }
}

/// The session files of `dir/sessions/`, the last written first. A missing folder is an
/// empty list.
pub fn list_sessions(dir: &Path) -> Result<Vec<SessionListing>, SavedGenomesError> {
    let folder = dir.join(SESSIONS);
    let mut paths: Vec<(SystemTime, PathBuf)> = files_in(&folder)?
        .into_iter()
        .filter(|p| Format::from_path(p) == Some(Format::Ron))
        .map(|p| {
            (
                fs::metadata(&p)
                    .and_then(|m| m.modified())
                    .unwrap_or(SystemTime::UNIX_EPOCH),
                p,
            )
        })
        .collect();
    paths.sort_by(|a, b| b.cmp(a));
    Ok(paths
        .into_iter()
        .map(|(_, path)| SessionListing {
            session: session_file::load_session(&path).map_err(|e| e.problem),
            path,
        })
        .collect())
}

/// A robot ticked for export: its slot, its genome file, and for a mutant what changed
/// from its parent.
#[derive(Clone, Debug)]
pub struct Chosen {
    pub slot: usize,
    pub saved: SavedGenome,
    pub difference: Option<Difference>,
}

/// Robots `slots` of the current generation, as an export writes them.
pub fn chosen(population: &Population, slots: &[usize]) -> Result<Vec<Chosen>, SavedGenomesError> {
    if slots.is_empty() {
        return Err(SavedGenomesError::NothingChosen);
    }
    slots
        .iter()
        .map(|&slot| {
            let saved = saved_genome(population, slot).ok_or(SavedGenomesError::NoSuchRobot(slot))?;
            let difference = population.difference(slot);
            Ok(Chosen {
                slot,
                saved,
                difference,
            })
        })
        .collect()
}

/// The files directly in `dir`; none when it does not exist.
fn files_in(dir: &Path) -> Result<Vec<PathBuf>, SavedGenomesError> {
    let entries = match fs::read_dir(dir) {
        Ok(entries) => entries,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(source) => {
            return Err(SavedGenomesError::ReadFolder {
                path: dir.display().to_string(),
                source,
            });
        }
    };
    Ok(entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file())
        .collect())
}

/// Creates `dir` and its parents when missing.
pub fn create_dir(dir: &Path) -> Result<(), SavedGenomesError> {
    fs::create_dir_all(dir).map_err(|source| SavedGenomesError::CreateFolder {
        path: dir.display().to_string(),
        source,
    })
}
