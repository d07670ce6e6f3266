//! What `watchmaker gui` is asked for, checked before a window opens: a bad argument is one
//! line and no window.

use super::breeding::request;
use super::history::SessionPath;
use super::screenshot;
use crate::breeding::PlanError;
use crate::breeding::{Grown, LearnPlan, Population, SearchPlan, Session, Settings};
use crate::files::saved_genomes;
use crate::files::{self, FileError};
use crate::model::{Controller, Encoding, Task, Viability, ViabilityError};
use crate::sim::breed::{Breed, BreedRefused, Breeder};
use std::path::PathBuf;
use std::time::SystemTime;

/// The command line's requests, unchecked.
#[derive(Debug, Clone)]
pub struct GuiRequest {
    /// A genome file (adopted, as Load does) or a session file (reopened).
    pub open: Option<PathBuf>,
    /// A session file to reopen.
    pub session: Option<PathBuf>,
    pub seed: u64,
    /// 1-based, as the pads are numbered.
    pub select: Option<usize>,
    pub replay_step: Option<usize>,
    pub screenshot: Option<PathBuf>,
    pub after_frames: u32,
    pub saved_genomes: PathBuf,
    /// Generation 0's controller, and New random's until the settings say otherwise.
    pub controller: Controller,
    /// Generation 0's encoding, and New random's.
    pub encoding: Encoding,
    /// Generation 0's task, and New random's until the settings say otherwise (a loaded
    /// genome or session keeps its own).
    pub task: Task,
    pub min_moving_hinges: usize,
    /// At most this many lines among the nine of generation 0 and New random.
    pub max_lines: usize,
    /// The first plan of Evolve automatically (A).
    pub search_plan: SearchPlan,
    /// The first plan of Learn a gait (W).
    pub learn_plan: LearnPlan,
}

/// What the window starts with, checked.
#[derive(Debug)]
pub struct GuiOptions {
    /// The generation on show first.
    pub population: Population,
    /// The session it belongs to.
    pub session: Session,
    /// Where the session is autosaved (nowhere for a screenshot).
    pub session_file: SessionPath,
    /// Where Save, Load and Export work.
    pub saved_genomes: PathBuf,
    /// Render `after_frames` frames, save the window as a PNG and exit.
    pub screenshot: Option<screenshot::Request>,
    /// Robot (0-based) selected, and followed by the camera, from the start.
    pub select: Option<usize>,
    /// Open the growth replay of the selected robot at this step.
    pub replay_step: Option<usize>,
    /// The first plan of Evolve automatically (A).
    pub search_plan: SearchPlan,
    /// The first plan of Learn a gait (W).
    pub learn_plan: LearnPlan,
}

#[derive(Debug, thiserror::Error)]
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
    #[error(transparent)]
    File(#[from] FileError),
    #[error("{0}: {1}")]
    Reopen(String, BreedRefused),
    #[error(
        "no X display (DISPLAY is not set): run it on a desktop, under `xvfb-run`, or use `watchmaker headless`"
    )]
    NoDisplay,
    #[error("the window app stopped with error {0}")]
    Stopped(u8),
    #[error("{0}: the screenshot was not written")]
    NoScreenshot(String),
    #[error("--{}", .0.to_string().replace('_', "-"))]
    Viability(#[from] ViabilityError),
    #[error(transparent)]
    Plan(#[from] PlanError),
    #[error(transparent)]
    LearnPlan(#[from] crate::breeding::LearnPlanError),
}

impl GuiRequest {
    pub fn check(self) -> Result<GuiOptions, GuiError> {
        if self.saved_genomes.exists() && !self.saved_genomes.is_dir() {
            return Err(GuiError::NotAFolder(self.saved_genomes.display().to_string()));
        }
        self.search_plan.validate_to_run()?;
        self.learn_plan.validate_to_run()?;
        let screenshot = self.screenshot()?;
        let (population, session, reopened) = self.opening()?;
        let select = match self.selected(&population)? {
            None if self.open.is_some() || reopened.is_some() => session.nodes[session.current].picked,
            select => select,
        };
        let session_file = match (&screenshot, reopened) {
            (Some(_), _) => SessionPath::default(),
            (None, Some(path)) => SessionPath::reopened(path),
            (None, None) => SessionPath::new_file(saved_genomes::new_session_path(
                &self.saved_genomes,
                SystemTime::now(),
            )),
        };
        Ok(GuiOptions {
            screenshot,
            population,
            session,
            session_file,
            saved_genomes: self.saved_genomes,
            select,
            replay_step: self.replay_step,
            search_plan: self.search_plan,
            learn_plan: self.learn_plan,
        })
    }

    /// The first generation and its session: generation 0 of the seed, a genome adopted on
    /// top of it, or a reopened session (whose path is returned) regrown where it was.
    fn opening(&self) -> Result<(Population, Session, Option<PathBuf>), GuiError> {
        let viability = Viability {
            min_moving_hinges: self.min_moving_hinges,
            max_lines: self.max_lines,
            ..Viability::default()
        };
        viability.validate()?;
        let mut population = Population::random(Settings {
            seed: self.seed,
            controller: self.controller,
            encoding: self.encoding,
            task: self.task,
            viability,
            ..Settings::default()
        });
        let mut session = Session::start(&population);
        let (path, request) = match (&self.session, &self.open) {
            (Some(path), _) => (path, Breed::Resume(Box::new(files::load_session(path)?))),
            (None, Some(path)) => (path, request(files::load_document(path)?, path)),
            (None, None) => return Ok((population, session, None)),
        };
        let resumed = matches!(request, Breed::Resume(_)).then(|| path.clone());
        let adopted = resumed.is_none();
        let mut breeder = Breeder {
            population: &mut population,
            session: &mut session,
            grown: &mut Grown::default(),
        };
        breeder
            .carry_out(request)
            .map_err(|e| GuiError::Reopen(path.display().to_string(), e))?;
        if adopted {
            // Robot 1 is the opened genome, selected as Load selects it.
            session.pick(0);
        }
        Ok((population, session, resumed))
    }

    /// The selected slot (0-based), with a replay step that robot's growth has.
    fn selected(&self, population: &Population) -> Result<Option<usize>, GuiError> {
        let robots = population.robots().len();
        let Some(k) = self.select else { return Ok(None) };
        if !(1..=robots).contains(&k) {
            return Err(GuiError::NoSuchRobot(k, robots));
        }
        let last = population.robots()[k - 1].genome.steps();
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
