//! What `watchmaker gui` is asked for, checked before a window opens: a bad argument is one
//! line and no window.

use super::screenshot;
use crate::sim::population::{Population, Settings};
use std::path::PathBuf;

/// The command line's requests, unchecked.
#[derive(Debug, Clone)]
pub struct GuiRequest {
    pub seed: u64,
    /// 1-based, as the pads are numbered.
    pub select: Option<usize>,
    pub replay_step: Option<usize>,
    pub screenshot: Option<PathBuf>,
    pub after_frames: u32,
    pub saved_genomes: PathBuf,
}

/// What the window starts with, checked.
#[derive(Debug)]
pub struct GuiOptions {
    /// Generation 0.
    pub population: Population,
    /// Where Save, Load and Export work.
    pub saved_genomes: PathBuf,
    /// Render `after_frames` frames, save the window as a PNG and exit.
    pub screenshot: Option<screenshot::Request>,
    /// Robot (0-based) selected, and followed by the camera, from the start.
    pub select: Option<usize>,
    /// Open the growth replay of the selected robot at this step.
    pub replay_step: Option<usize>,
}

#[derive(Debug, thiserror::Error, PartialEq, Eq)]
pub enum GuiError {
    #[error("--select {0}: robots are 1..={1}")]
    NoSuchRobot(usize, usize),
    #[error(
        "--replay-step {step}: robot {robot} of seed {seed} grew in {last} steps, so steps are 0..={last}"
    )]
    NoSuchStep {
        step: usize,
        robot: usize,
        seed: u64,
        last: usize,
    },
    #[error("--screenshot {0}: the file must end in .png")]
    NotPng(String),
    #[error("--screenshot {0}: no folder {1}")]
    NoScreenshotFolder(String, String),
    #[error("--after-frames 0: at least one frame must be rendered")]
    NoFrames,
    #[error("--saved-genomes {0}: not a folder")]
    NotAFolder(String),
    #[error(
        "no X display (DISPLAY is not set): run it on a desktop, under `xvfb-run`, or use `watchmaker headless`"
    )]
    NoDisplay,
    #[error("the window app stopped with error {0}")]
    Stopped(u8),
    #[error("{0}: the screenshot was not written")]
    NoScreenshot(String),
}

impl GuiRequest {
    pub fn check(self) -> Result<GuiOptions, GuiError> {
        let population = Population::random(Settings {
            seed: self.seed,
            ..Settings::default()
        });
        let select = self.selected(&population)?;
        let screenshot = self.screenshot()?;
        if self.saved_genomes.exists() && !self.saved_genomes.is_dir() {
            return Err(GuiError::NotAFolder(self.saved_genomes.display().to_string()));
        }
        Ok(GuiOptions {
            screenshot,
            population,
            saved_genomes: self.saved_genomes,
            select,
            replay_step: self.replay_step,
        })
    }

    /// The selected slot (0-based), with a replay step that robot's growth has.
    fn selected(&self, population: &Population) -> Result<Option<usize>, GuiError> {
        let robots = population.robots().len();
        let Some(k) = self.select else { return Ok(None) };
        if !(1..=robots).contains(&k) {
            return Err(GuiError::NoSuchRobot(k, robots));
        }
        let last = population.robots()[k - 1].growth.steps.len();
        match self.replay_step {
            Some(step) if step > last => Err(GuiError::NoSuchStep {
                step,
                robot: k,
                seed: self.seed,
                last,
            }),
            _ => Ok(Some(k - 1)),
        }
    }

    fn screenshot(&self) -> Result<Option<screenshot::Request>, GuiError> {
        let Some(path) = self.screenshot.clone() else {
            return Ok(None);
        };
        let shown = path.display().to_string();
        if !path.extension().is_some_and(|e| e.eq_ignore_ascii_case("png")) {
            return Err(GuiError::NotPng(shown));
        }
        if let Some(dir) = path.parent().filter(|p| !p.as_os_str().is_empty())
            && !dir.is_dir()
        {
            return Err(GuiError::NoScreenshotFolder(shown, dir.display().to_string()));
        }
        if self.after_frames == 0 {
            return Err(GuiError::NoFrames);
        }
        Ok(Some(screenshot::Request {
            path,
            after_frames: self.after_frames,
        }))
    }
}
