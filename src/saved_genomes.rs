//! The `saved_genomes/` folder as the window and the headless mode use it: save one robot,
//! list what is there, load one back, export a chosen few with their body plans. Every write
//! goes through `storage`, so nothing is ever overwritten.

use crate::model::develop;
use crate::sim::population::Population;
use crate::storage::{self, DevelopmentReport, FileError, Format, SavedGenome};
use std::fs;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

/// The name `save_robot` asks for: `gen<g>-robot<k>.ron`, k counted from 1.
pub fn robot_file_name(generation: u32, slot: usize) -> String {
    format!("gen{generation}-robot{}.ron", slot + 1)
}

/// Saves robot `slot` of the current generation as [`robot_file_name`] (or a free variant of
/// that name) in `dir`, creating the folder when needed; returns the path written.
pub fn save_robot(dir: &Path, population: &Population, slot: usize) -> Result<PathBuf, String> {
    let saved = population
        .saved_genome(slot)
        .ok_or_else(|| format!("robot {} does not exist", slot + 1))?;
    create_dir(dir)?;
    let path = dir.join(robot_file_name(population.generation(), slot));
    storage::save_new(&path, &saved, Format::Ron).map_err(|e| e.to_string())
}

/// One file of the folder, read or not.
#[derive(Clone, Debug)]
pub struct Listing {
    pub path: PathBuf,
    pub genome: Result<SavedGenome, String>,
}

impl Listing {
    pub fn name(&self) -> String {
        self.path
            .file_name()
            .map_or_else(String::new, |n| n.to_string_lossy().into_owned())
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

/// The genome files (`.ron`, `.json`) directly in `dir`, by name, each parsed and validated.
/// A missing folder is an empty list: nothing has been saved yet.
pub fn list(dir: &Path) -> Result<Vec<Listing>, String> {
    let entries = match fs::read_dir(dir) {
        Ok(entries) => entries,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(format!("{}: cannot read the folder: {e}", dir.display())),
    };
    let mut paths: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && Format::from_path(p).is_some())
        .collect();
    paths.sort();
    Ok(paths
        .into_iter()
        .map(|path| Listing {
            genome: storage::load(&path).map_err(|e| e.message),
            path,
        })
        .collect())
}

/// Makes `saved` the parent of a new generation: it grows with the parameters it was saved
/// with, slot 1 is it unchanged and eight are its mutants.
pub fn adopt(population: &mut Population, saved: SavedGenome, source: &Path) -> Result<(), String> {
    let params = saved.params();
    params
        .validate()
        .map_err(|e| format!("{}: {e}", source.display()))?;
    population.settings.params = params;
    let name = source.file_name().map_or_else(
        || source.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    population.adopt(saved.genome, name);
    Ok(())
}

/// Reads a genome file and adopts it; on any error the population is left as it was.
pub fn load(population: &mut Population, path: &Path) -> Result<(), String> {
    let saved = storage::load(path).map_err(|e: FileError| e.to_string())?;
    adopt(population, saved, path)
}

/// What an export wrote: its folder and the files in it.
#[derive(Debug)]
pub struct Export {
    pub folder: PathBuf,
    pub files: Vec<PathBuf>,
}

/// Writes robots `slots` of the current generation into a new `dir/export-<UTC timestamp>/`:
/// per robot `robot<k>.ron`, `robot<k>.json` (the same genome document) and
/// `robot<k>-body.json` (its body plan and growth log, as `develop --json` prints them).
pub fn export(
    dir: &Path,
    population: &Population,
    slots: &[usize],
    now: SystemTime,
) -> Result<Export, String> {
    if slots.is_empty() {
        return Err("no robot is ticked for export".into());
    }
    let robots: Vec<(usize, SavedGenome)> = slots
        .iter()
        .map(|&slot| {
            population
                .saved_genome(slot)
                .map(|saved| (slot, saved))
                .ok_or_else(|| format!("robot {} does not exist", slot + 1))
        })
        .collect::<Result<_, _>>()?;
    create_dir(dir)?;
    let folder = new_folder(&dir.join(format!("export-{}", storage::utc_timestamp(now))))?;
    let mut files = Vec::new();
    for (slot, saved) in robots {
        let k = slot + 1;
        let (growth, organism) = develop(&saved.genome, saved.params());
        let body = DevelopmentReport::new(&growth, &organism.body_plan());
        let write = |name: String, text: String| {
            storage::write_new(&folder.join(name), text.as_bytes()).map_err(|e| e.to_string())
        };
        files.push(write(
            format!("robot{k}.ron"),
            storage::to_text(&saved, Format::Ron),
        )?);
        files.push(write(
            format!("robot{k}.json"),
            storage::to_text(&saved, Format::Json),
        )?);
        files.push(write(
            format!("robot{k}-body.json"),
            storage::to_text(&body, Format::Json),
        )?);
    }
    Ok(Export { folder, files })
}

fn create_dir(dir: &Path) -> Result<(), String> {
    fs::create_dir_all(dir).map_err(|e| format!("{}: cannot create the folder: {e}", dir.display()))
}

/// Creates `path`, or `path-2`, `path-3`, ... when it exists (two exports in one second).
fn new_folder(path: &Path) -> Result<PathBuf, String> {
    for n in 1..1000 {
        let candidate = if n == 1 {
            path.to_path_buf()
        } else {
            PathBuf::from(format!("{}-{n}", path.display()))
        };
        match fs::create_dir(&candidate) {
            Ok(()) => return Ok(candidate),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(format!("{}: cannot create the folder: {e}", candidate.display())),
        }
    }
    Err(format!("{}: no free folder name left", path.display()))
}
