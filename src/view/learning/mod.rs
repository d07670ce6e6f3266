//! "Learn a gait" (W): CMA-ES tunes the selected robot's hinges (model §14, `runs::learning`)
//! on a thread of its own, the live arena running on, as an automated run does. At its end
//! the same nine become a new generation with that robot driven by its learned gait. Its
//! state is kept beside the session's file (`<session>.learning/`), so a window killed
//! mid-learning offers to resume it; the panel's part is `panel.rs`.

mod panel;

pub use panel::learn_row;

use crate::breeding::{LearnPlan, LearnRecord, Population, Session};
use crate::runs::learn_folder;
use crate::runs::learning::{LearnLine, LearnState, Learning, learn};
use crate::runs::search::Cancelled;
use crate::sim::breed::{Breed, Current};
use crate::sim::solver::SolverEffort;
use crate::view::ActionSet;
use crate::view::actions::{LearnAction, Status, UiAction};
use crate::view::history::SessionPath;
use crate::view::job::Job;
use crate::view::search::{Made, StartedFrom, Unsaved, stopped};
use crate::view::{Mode, Selection};
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use std::path::{Path, PathBuf};

/// A learning under way.
#[derive(Debug)]
pub struct RunningLearning {
    pub from: StartedFrom,
    pub learning: Learning,
    folder: Option<PathBuf>,
    pub job: Job<LearnState, LearnLine>,
}

impl RunningLearning {
    pub fn tried(&self) -> u64 {
        self.job.done()
    }

    pub fn fraction(&self) -> f32 {
        self.job.fraction(self.learning.evaluations())
    }

    pub fn lines(&self) -> Vec<LearnLine> {
        self.job.lines()
    }
}

/// A learning found stopped beside the reopened session, on offer to resume.
#[derive(Debug)]
pub struct StoppedLearning {
    pub folder: PathBuf,
    pub from: StartedFrom,
    pub learning: Learning,
    pub state: LearnState,
}

impl StoppedLearning {
    /// "robot 5 of gen 2, stopped after 36 of 300 tries".
    pub fn summary(&self) -> String {
        format!(
            "robot {} of gen {}, stopped after {} of {} tries",
            self.from.robot + 1,
            self.from.generation,
            self.state.evaluations(),
            self.learning.evaluations()
        )
    }
}

#[derive(Resource, Debug, Default)]
pub struct Learnings {
    /// The next learning's plan.
    pub plan: LearnPlan,
    pub running: Option<RunningLearning>,
    pub stopped: Option<StoppedLearning>,
}

pub(in crate::view) fn plugin(app: &mut App) {
    app.init_resource::<Learnings>()
        .add_systems(
            Update,
            (carry_out, collect)
                .chain()
                .run_if(in_state(Mode::Live))
                .in_set(ActionSet::CarryOut),
        )
        .add_systems(Last, offer_stopped.run_if(resource_changed::<SessionPath>));
}

/// The learning folder of the session autosaved as `session`.
pub fn folder_of(session: &Path) -> PathBuf {
    session.with_extension("learning")
}

#[derive(SystemParam)]
struct Start<'w> {
    learnings: ResMut<'w, Learnings>,
    population: Res<'w, Current<Population>>,
    session: Res<'w, Current<Session>>,
    selection: Res<'w, Selection>,
    status: ResMut<'w, Status>,
    session_file: Res<'w, SessionPath>,
}

fn carry_out(mut actions: MessageReader<UiAction>, mut s: Start) {
    for action in actions.read().filter_map(UiAction::learn) {
        match *action {
            LearnAction::Start if s.learnings.running.is_some() => {
                s.status.fail("a learning is already under way")
            }
            LearnAction::Start if s.learnings.stopped.is_some() => s
                .status
                .fail("a stopped learning is on offer: Shift+W resumes it, or Discard it first"),
            LearnAction::Start => match s.selection.selected {
                None => s.status.fail("Learn a gait: click the robot to learn for first"),
                Some(robot) => start(&mut s, robot),
            },
            LearnAction::Cancel => match &s.learnings.running {
                Some(running) => running.job.cancel(),
                None => s.status.fail("no learning to cancel"),
            },
            LearnAction::Plan(plan) => match plan.validate_to_run() {
                Ok(()) => s.learnings.plan = plan,
                Err(e) => s.status.fail(e.to_string()),
            },
            LearnAction::Resume if s.learnings.running.is_some() => {
                s.status.fail("a learning is already under way")
            }
            LearnAction::Resume => match s.learnings.stopped.take() {
                Some(stopped) => resume(&mut s, stopped),
                None => s.status.fail("no stopped learning to resume"),
            },
            LearnAction::Discard => match s.learnings.stopped.take() {
                Some(l) => match stopped::end(&l.folder) {
                    Ok(()) => s.status.ok(format!("discarded the learning of {}", l.summary())),
                    Err(e) => s
                        .status
                        .fail(format!("could not discard the stopped learning: {e}")),
                },
                None => s.status.fail("no stopped learning to discard"),
            },
        }
    }
}

/// A core is left to the live arena.
fn learning_threads() -> usize {
    crate::sim::cores().saturating_sub(1).max(1)
}

/// Starts a learning for robot `robot` of the live generation, with its settings.
fn start(s: &mut Start, robot: usize) {
    let Some(individual) = s.population.robots().get(robot) else {
        s.status.fail(format!("there is no robot {}", robot + 1));
        return;
    };
    let learning = Learning {
        settings: s.population.current().settings,
        plan: s.learnings.plan,
        robot: individual.clone(),
        threads: learning_threads(),
        effort: SolverEffort::Rule,
    };
    if let Err(e) = learning.actuated() {
        s.status.fail(format!("Learn a gait: {e}"));
        return;
    }
    let from = StartedFrom {
        node: s.session.current,
        robot,
        generation: s.population.generation(),
    };
    let folder = s
        .session_file
        .path
        .as_deref()
        .filter(|_| s.session_file.claimed)
        .map(folder_of);
    if let Some(Err(e)) = folder.as_deref().map(|f| stopped::begin(f, from)) {
        s.status.fail(format!("the learning cannot keep its state: {e}"));
        return;
    }
    let started = format!(
        "learning a gait for robot {}: {} tries",
        robot + 1,
        learning.evaluations()
    );
    launch(s, from, learning, None, folder);
    s.status.ok(started);
}

fn resume(s: &mut Start, stopped: StoppedLearning) {
    if stopped.from.node >= s.session.nodes.len() {
        s.status
            .fail("the stopped learning starts from a generation this session does not have");
        return;
    }
    s.status.ok(format!("learning of {} resumed", stopped.summary()));
    launch(
        s,
        stopped.from,
        stopped.learning,
        Some(stopped.state),
        Some(stopped.folder),
    );
}

/// The learning on a thread of its own, its state written into `folder` after every
/// generation.
fn launch(
    s: &mut Start,
    from: StartedFrom,
    learning: Learning,
    resumed: Option<LearnState>,
    folder: Option<PathBuf>,
) {
    let earlier = resumed
        .as_ref()
        .map_or_else(Vec::new, |state| state.lines.clone());
    let resumed_at = resumed.as_ref().map_or(0, LearnState::evaluations);
    let (job, kept) = (learning.clone(), folder.clone());
    let job = Job::spawn(earlier, resumed_at, move |watch, push| {
        learn(&job, watch, resumed, |state| {
            if let Some(folder) = &kept
                && let Err(e) = learn_folder::write_state(folder, &job, state)
            {
                warn!("the learning's state was not written: {e}");
            }
            if let Some(line) = state.lines.last() {
                push(line.clone());
            }
        })
    });
    s.learnings.running = Some(RunningLearning {
        from,
        learning,
        folder,
        job,
    });
}

/// A learning stopped beside the session just opened is offered.
fn offer_stopped(file: Res<SessionPath>, mut learnings: ResMut<Learnings>, mut status: ResMut<Status>) {
    if learnings.running.is_some() || !file.claimed {
        return;
    }
    let Some(folder) = file.path.as_deref().map(folder_of) else {
        return;
    };
    if learnings.stopped.as_ref().is_some_and(|l| l.folder == folder) {
        return;
    }
    if !folder.join(crate::runs::run_folder::STATE_FILE).is_file() {
        learnings.stopped = None;
        return;
    }
    let found = stopped::started_from(&folder)
        .map_err(|e| e.to_string())
        .and_then(|from| {
            let (learning, state) =
                learn_folder::open_stopped(&folder, learning_threads()).map_err(|e| e.to_string())?;
            Ok(StoppedLearning {
                folder: folder.clone(),
                from,
                learning,
                state,
            })
        });
    match found {
        Ok(l) => {
            status.ok(format!("a learning of {}: Shift+W resumes it", l.summary()));
            learnings.stopped = Some(l);
        }
        Err(e) => status.fail(format!("a stopped learning cannot be resumed: {e}")),
    }
}

/// Takes in a finished learning: the same nine again with the robot on its gait, back at
/// the generation it started in if the person has moved on meanwhile; its folder goes once
/// that generation is saved.
fn collect(
    mut learnings: ResMut<Learnings>,
    mut unsaved: ResMut<Unsaved>,
    session: Res<Current<Session>>,
    mut requests: MessageWriter<Breed>,
    mut status: ResMut<Status>,
) {
    let Some(mut running) = learnings.running.take_if(|r| r.job.is_finished()) else {
        return;
    };
    let Some(ended_as) = running.job.join() else {
        return;
    };
    let end = |status: &mut Status, folder: Option<&Path>| {
        if let Some(Err(e)) = folder.map(stopped::end) {
            status.fail(format!("the learning's state was not removed: {e}"));
        }
    };
    match ended_as {
        Ok(Ok(finished)) => {
            let Some(best) = finished.best else {
                status.fail("the learning ended without a gait");
                end(&mut status, running.folder.as_deref());
                return;
            };
            let from = running.from;
            if session.current != from.node {
                requests.write(Breed::Revisit(from.node));
            }
            let learning = LearnRecord {
                plan: running.learning.plan,
                before_m: finished.before.fitness(),
                after_m: best.score.fitness(),
                evaluations: finished.lines.last().map_or(0, |l| l.evaluations),
                gait: best.gait,
            };
            requests.write(Breed::Learned {
                robot: from.robot,
                learning: Box::new(learning),
            });
            if let Some(folder) = running.folder.take() {
                unsaved.keep_until_saved(folder, Made::Learning);
            }
        }
        Ok(Err(Cancelled)) => {
            status.ok(format!(
                "learning cancelled after {} tries; nothing recorded",
                running.tried()
            ));
            end(&mut status, running.folder.as_deref());
        }
        Err(_) => status.fail("the learning failed (its thread panicked)"),
    }
}
