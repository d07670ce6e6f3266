//! An automated run that outlives its window: while it runs, its state after every
//! generation (`runs::run_folder`) and where it started go into a folder beside the session's
//! file (`session-….automated/`); the window closed or killed, the session reopened offers
//! it, and resuming it gives the generation an uninterrupted run gives. A cancelled run
//! takes its folder with it, a finished one once its generation is saved (`unsaved.rs`).

use crate::files::{self, FileError, Format, to_text};
use crate::runs::run_folder::{self, RunFolderError};
use crate::runs::search::{Search, SearchState};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Where a run started from, beside its state.
const STARTED_FILE: &str = "started.ron";

/// The session node, robot (0-based) and generation a run started from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct StartedFrom {
    pub node: usize,
    pub robot: usize,
    pub generation: u32,
}

/// A run found stopped beside the session, on offer to resume.
#[derive(Debug)]
pub struct StoppedRun {
    pub folder: PathBuf,
    pub from: StartedFrom,
    pub search: Search,
    pub state: SearchState,
}

impl StoppedRun {
    /// "robot 5 of gen 0, stopped after generation 1 of 10".
    pub fn summary(&self) -> String {
        let done = self.state.lines.last().map_or(0, |l| l.generation);
        format!(
            "robot {} of gen {}, stopped after generation {done} of {}",
            self.from.robot + 1,
            self.from.generation,
            self.search.plan.generations
        )
    }
}

/// The run folder of the session autosaved as `session`.
pub fn folder_of(session: &Path) -> PathBuf {
    session.with_extension("automated")
}

/// Makes the folder of a run (or a learning) and records where it started.
pub fn begin(folder: &Path, from: StartedFrom) -> Result<(), RunFolderError> {
    crate::files::saved_genomes::create_dir(folder)?;
    files::write_replacing(&folder.join(STARTED_FILE), to_text(&from, Format::Ron).as_bytes())?;
    Ok(())
}

/// The run stopped in `folder`, if there is one (to run on `threads`).
pub fn find(folder: &Path, threads: usize) -> Option<Result<StoppedRun, RunFolderError>> {
    if !folder.join(run_folder::STATE_FILE).is_file() {
        return None;
    }
    Some(read(folder, threads))
}

/// Where the run or learning kept in `folder` started from.
pub fn started_from(folder: &Path) -> Result<StartedFrom, FileError> {
    files::load_with(&folder.join(STARTED_FILE), |text, format| {
        files::parse(text, format)
    })
}

fn read(folder: &Path, threads: usize) -> Result<StoppedRun, RunFolderError> {
    let from = started_from(folder)?;
    let (search, state) = run_folder::open_stopped(folder, threads)?;
    Ok(StoppedRun {
        folder: folder.to_path_buf(),
        from,
        search,
        state,
    })
}

/// Removes the folder of a run (or a learning): its state and where it started, nothing
/// else.
pub fn end(folder: &Path) -> Result<(), FileError> {
    for name in [run_folder::STATE_FILE, STARTED_FILE] {
        let path = folder.join(name);
        match std::fs::remove_file(&path) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(FileError::io(&path, &e)),
            _ => {}
        }
    }
    // Left in place if anything else was put there.
    let _ = std::fs::remove_dir(folder);
    Ok(())
}
