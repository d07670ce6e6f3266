//! One integration-test binary (it links once): the CLI as a user runs it, and files on disk.

mod cli;
mod files;
mod gui;
mod session;
mod sim;
mod storage;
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
