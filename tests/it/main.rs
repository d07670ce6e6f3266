//! One integration-test binary (it links once), a file per layer as `src/` has them:
//! breeding (sessions), sim (the physics and the arena in a headless app), files (on disk),
//! export, runs (headless runs, picks, trials), view (the window's handlers, headless), gui
//! (the real window under Xvfb), cli (the commands as a user runs them), direct (the
//! direct encoding through every layer), layers (every folder imports in order) and manual
//! (the docs cite the model's sections and name no issue).

mod breeding;
mod cli;
mod direct;
mod export;
mod files;
mod gui;
mod layers;
mod learning;
mod manual;
mod runs;
mod sim;
mod tasks;
mod vendor;
mod view;

use std::fs;
use std::path::{Path, PathBuf};

/// A fresh folder under the system temp dir, removed when dropped.
pub struct Scratch(PathBuf);

impl Scratch {
    pub fn new(name: &str) -> Self {
        let dir = std::env::temp_dir().join(format!("watchmaker-it-{name}-{}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        Scratch(dir)
    }

    pub fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

/// Every file under `dir`, in any of its folders, whose extension is `ext` (every file for an
/// empty `ext`), in path order.
pub fn files_under(dir: &Path, ext: &str) -> Vec<PathBuf> {
    let mut found = Vec::new();
    for entry in fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            found.extend(files_under(&path, ext));
        } else if ext.is_empty() || path.extension().is_some_and(|e| e == ext) {
            found.push(path);
        }
    }
    found.sort();
    found
}
