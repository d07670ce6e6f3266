//! The `saved_genomes/` folder as the window and the headless mode use it: a robot of the
//! population as a genome file, save one, list what is there, read one back as a request to
//! adopt it, export a chosen few with their body plans. Every write goes through `storage`,
//! so nothing is ever overwritten.

use crate::build::{self, BuildError};
use crate::model::develop;
use crate::sim::population::{Breed, Outsider, Population};
use crate::sim::session::Session;
use crate::storage::{self, DevelopmentReport, Document, FileError, Format, Provenance, SavedGenome};
use std::fs;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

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
    #[error(transparent)]
    Build(#[from] BuildError),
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
        ..Provenance::new()
    };
    Some(SavedGenome::new(
        robot.genome.clone(),
        record.settings.params,
        provenance,
    ))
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
    Ok(storage::save_new(&path, &saved, Format::Ron)?)
}

/// One file of the folder, read or not.
#[derive(Clone, Debug)]
pub struct Listing {
    pub path: PathBuf,
    pub genome: Result<SavedGenome, storage::FileProblem>,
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
                format!("{generation}, parent {parent}")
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
            genome: storage::load(&path).map_err(|e| e.problem),
            path,
        })
        .collect())
}

/// A genome file as a genome from outside the lineage, named by its file name.
pub fn outsider(saved: SavedGenome, path: &Path) -> Outsider {
    Outsider {
        params: saved.params(),
        genome: saved.genome,
        source: file_name(path),
    }
}

/// Reads a file as a request: a genome file to make it the parent of a new generation (it
/// grows with the parameters it was saved with, robot 1 is it unchanged and eight are its
/// mutants), a session file to resume it. Reading changes nothing; the population changes
/// when the request is carried out.
pub fn opening(path: &Path) -> Result<Breed, SavedGenomesError> {
    Ok(match storage::load_document(path)? {
        Document::Genome(saved) => Breed::Adopt(vec![outsider(*saved, path)]),
        Document::Session(session) => Breed::Resume(Box::new(session)),
    })
}

/// The folder of `dir` that the window autosaves its sessions into.
pub const SESSIONS: &str = "sessions";

/// Where a session started at `now` is autosaved: `dir/sessions/<UTC start time>.ron`.
pub fn new_session_path(dir: &Path, now: SystemTime) -> PathBuf {
    dir.join(SESSIONS)
        .join(format!("{}.ron", storage::utc_timestamp(now)))
}

/// Writes `session` as a new file at `path` (or a free variant of it), creating its folder
/// when needed; returns the path written.
pub fn save_new_session(path: &Path, session: &Session) -> Result<PathBuf, SavedGenomesError> {
    if let Some(folder) = path.parent() {
        create_dir(folder)?;
    }
    Ok(storage::save_new_session(path, session)?)
}

/// One session file of `dir/sessions/`, read or not.
#[derive(Clone, Debug)]
pub struct SessionListing {
    pub path: PathBuf,
    pub session: Result<Session, storage::FileProblem>,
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
            session: storage::load_session(&path).map_err(|e| e.problem),
            path,
        })
        .collect())
}

/// What an export wrote: its folder and the files in it.
#[derive(Debug)]
pub struct Export {
    pub folder: PathBuf,
    pub files: Vec<PathBuf>,
    /// Each robot's `robot<k>.ron`, in the order of the slots.
    pub genomes: Vec<PathBuf>,
}

/// Writes robots `slots` of the current generation into a new `dir/export-<UTC timestamp>/`
/// (`-1`, `-2`, ... when taken): per robot `robot<k>.ron`, `robot<k>.json` (the same genome
/// document), `robot<k>-body.json` (its body plan and growth log, as `develop --json`
/// prints them) and, for a mutant, `robot<k>-diff.json` (what changed from its parent, as
/// `diff --json` prints it), and the build bundle of `build::write_bundle`.
pub fn export(
    dir: &Path,
    population: &Population,
    slots: &[usize],
    now: SystemTime,
) -> Result<Export, SavedGenomesError> {
    if slots.is_empty() {
        return Err(SavedGenomesError::NothingChosen);
    }
    let robots: Vec<(usize, SavedGenome)> = slots
        .iter()
        .map(|&slot| {
            saved_genome(population, slot)
                .map(|saved| (slot, saved))
                .ok_or(SavedGenomesError::NoSuchRobot(slot))
        })
        .collect::<Result<_, _>>()?;
    create_dir(dir)?;
    let folder = storage::create_new_dir(&dir.join(format!("export-{}", storage::utc_timestamp(now))))?;
    let (mut files, mut genomes) = (Vec::new(), Vec::new());
    for (slot, saved) in robots {
        let k = slot + 1;
        let (growth, organism) = develop(&saved.genome, saved.params());
        let plan = organism.body_plan();
        let body = DevelopmentReport::new(&growth, &plan);
        let write = |name: String, text: String| storage::write_new(&folder.join(name), text.as_bytes());
        let bundle = build::write_bundle(&folder, &format!("robot{k}"), &saved, &plan)?;
        genomes.extend(bundle.first().cloned());
        files.extend(bundle);
        files.push(write(
            format!("robot{k}-body.json"),
            storage::to_text(&body, Format::Json),
        )?);
        if let Some(difference) = population.difference(slot) {
            let text = storage::to_text(&difference, Format::Json);
            files.push(write(format!("robot{k}-diff.json"), text)?);
        }
    }
    Ok(Export {
        folder,
        files,
        genomes,
    })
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
