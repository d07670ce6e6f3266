//! "Evolve automatically" (A): an automated run (model §10, `runs::search`) from the
//! selected robot, on a thread of its own as a trial is, the live arena running on. Its best
//! nine distinct bodies then become a new generation made from that robot, recorded whole in
//! the session; the panel's part is `panel.rs`, a run that outlives its window
//! `stopped.rs`, and a finished one's folder kept until its generation is saved `unsaved.rs`.

mod panel;
pub mod stopped;
mod unsaved;

pub use panel::{Offer, fitness_plot, progress_bar, search_row, series, stopped_row};
pub use stopped::{StartedFrom, StoppedRun};
pub use unsaved::{Made, Unsaved};

use crate::breeding::{Population, SearchPlan, Session};
use crate::runs::search::{self, Cancelled, GenerationLine, Search, SearchState};
use crate::sim::breed::{Breed, Current};
use crate::sim::solver::SolverEffort;
use crate::view::actions::{SearchAction, Status, UiAction};
use crate::view::history::SessionPath;
use crate::view::job::Job;
use crate::view::{ActionSet, Mode, SaveSet, Selection};
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use std::path::PathBuf;

/// A run under way.
#[derive(Debug)]
pub struct RunningSearch {
    /// The session node, robot (0-based) and generation it started from.
    pub from: StartedFrom,
    pub search: Search,
    /// Where its state is kept beside the session's file (none for a session not saved).
    folder: Option<PathBuf>,
    pub job: Job<SearchState, GenerationLine>,
}

impl RunningSearch {
    /// Evaluations done so far, those before a resume included.
    pub fn evaluated(&self) -> u64 {
        self.job.done()
    }

    /// Done so far, 0..=1.
    pub fn fraction(&self) -> f32 {
        self.job.fraction(self.search.plan.evaluations())
    }

    /// The lines so far.
    pub fn lines(&self) -> Vec<GenerationLine> {
        self.job.lines()
    }
}

#[derive(Resource, Debug, Default)]
pub struct Searches {
    /// The next run's plan.
    pub plan: SearchPlan,
    pub running: Option<RunningSearch>,
    /// A run found stopped beside the reopened session, on offer to resume.
    pub stopped: Option<StoppedRun>,
}

pub(in crate::view) fn plugin(app: &mut App) {
    app.init_resource::<Searches>()
        .init_resource::<Unsaved>()
        .add_systems(
            Update,
            (carry_out, collect)
                .chain()
                .run_if(in_state(Mode::Live))
                .in_set(ActionSet::CarryOut),
        )
        .add_systems(PostUpdate, unsaved::end_saved.in_set(SaveSet::Saved))
        .add_systems(Last, offer_stopped.run_if(resource_changed::<SessionPath>));
}

/// What starting a run reads.
#[derive(SystemParam)]
struct Start<'w> {
    searches: ResMut<'w, Searches>,
    population: Res<'w, Current<Population>>,
    session: Res<'w, Current<Session>>,
    selection: Res<'w, Selection>,
    status: ResMut<'w, Status>,
    session_file: Res<'w, SessionPath>,
}

fn carry_out(mut actions: MessageReader<UiAction>, mut s: Start) {
    for action in actions.read().filter_map(UiAction::search) {
        match *action {
            SearchAction::Start if s.searches.running.is_some() => {
                s.status.fail("an automated run is already under way")
            }
            // Its state would be written over.
            SearchAction::Start if s.searches.stopped.is_some() => s
                .status
                .fail("a stopped automated run is on offer: Shift+A resumes it, or Discard it first"),
            SearchAction::Start => match s.selection.selected {
                None => s
                    .status
                    .fail("Evolve automatically: click the robot to start from first"),
                Some(robot) => start(&mut s, robot),
            },
            SearchAction::Cancel => match &s.searches.running {
                Some(running) => running.job.cancel(),
                None => s.status.fail("no automated run to cancel"),
            },
            SearchAction::Plan(plan) => match plan.validate_to_run() {
                Ok(()) => s.searches.plan = plan,
                Err(e) => s.status.fail(e.to_string()),
            },
            SearchAction::Resume if s.searches.running.is_some() => {
                s.status.fail("an automated run is already under way")
            }
            SearchAction::Resume => match s.searches.stopped.take() {
                Some(run) => resume(&mut s, run),
                None => s.status.fail("no stopped automated run to resume"),
            },
            SearchAction::Discard => match s.searches.stopped.take() {
                Some(run) => match stopped::end(&run.folder) {
                    Ok(()) => s
                        .status
                        .ok(format!("discarded the automated run from {}", run.summary())),
                    Err(e) => s.status.fail(format!("could not discard the stopped run: {e}")),
                },
                None => s.status.fail("no stopped automated run to discard"),
            },
        }
    }
}

/// A core is left to the live arena.
fn search_threads() -> usize {
    crate::sim::cores().saturating_sub(1).max(1)
}

/// Starts a run from robot `robot` of the live generation: mutants of its genome, with the
/// generation's settings and controller, seeded from the generation's seed and the robot.
fn start(s: &mut Start, robot: usize) {
    let current = s.population.current();
    let Some(individual) = s.population.robots().get(robot) else {
        s.status.fail(format!("there is no robot {}", robot + 1));
        return;
    };
    if let Err(e) = s.searches.plan.validate_on(current.settings.task) {
        s.status.fail(e.to_string());
        return;
    }
    let search = Search {
        settings: crate::breeding::Settings {
            seed: search::run_seed(current.seed, robot as u64),
            ..current.settings
        },
        plan: s.searches.plan,
        from: Some(individual.genome.genotype()),
        threads: search_threads(),
        effort: SolverEffort::Rule,
        prune: crate::runs::search::Prune::Hopeless,
    };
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
        .map(stopped::folder_of);
    if let Some(Err(e)) = folder.as_deref().map(|f| stopped::begin(f, from)) {
        s.status
            .fail(format!("the automated run cannot keep its state: {e}"));
        return;
    }
    let started = format!(
        "automated run from robot {} started: {} evaluations",
        robot + 1,
        search.plan.evaluations()
    );
    launch(s, from, search, None, folder);
    s.status.ok(started);
}

/// Resumes a stopped run from its state, in its folder.
fn resume(s: &mut Start, run: StoppedRun) {
    if run.from.node >= s.session.nodes.len() {
        s.status
            .fail("the stopped run starts from a generation this session does not have");
        return;
    }
    s.status
        .ok(format!("automated run from {} resumed", run.summary()));
    launch(s, run.from, run.search, Some(run.state), Some(run.folder));
}

/// The run on a thread of its own, its state written into `folder` after every generation.
fn launch(
    s: &mut Start,
    from: StartedFrom,
    search: Search,
    resumed: Option<SearchState>,
    folder: Option<PathBuf>,
) {
    let earlier = resumed
        .as_ref()
        .map_or_else(Vec::new, |state| state.lines.clone());
    let resumed_at = resumed.as_ref().map_or(0, SearchState::evaluations);
    let (job, kept) = (search.clone(), folder.clone());
    let job = Job::spawn(earlier, resumed_at, move |watch, push| {
        search::run(&job, watch, resumed, |state| {
            if let Some(folder) = &kept
                && let Err(e) = crate::runs::run_folder::write_state(folder, &job, state)
            {
                warn!("the automated run's state was not written: {e}");
            }
            if let Some(line) = state.lines.last() {
                push(line.clone());
            }
        })
    });
    s.searches.running = Some(RunningSearch {
        from,
        search,
        folder,
        job,
    });
}

/// A run stopped beside the session just opened is offered; nothing is offered while a run
/// is under way.
fn offer_stopped(file: Res<SessionPath>, mut searches: ResMut<Searches>, mut status: ResMut<Status>) {
    if searches.running.is_some() || !file.claimed {
        return;
    }
    let Some(folder) = file.path.as_deref().map(stopped::folder_of) else {
        return;
    };
    if searches.stopped.as_ref().is_some_and(|r| r.folder == folder) {
        return;
    }
    match stopped::find(&folder, search_threads()) {
        None => searches.stopped = None,
        Some(Ok(run)) => {
            status.ok(format!(
                "an automated run from {}: Shift+A resumes it",
                run.summary()
            ));
            searches.stopped = Some(run);
        }
        Some(Err(e)) => status.fail(format!("a stopped automated run cannot be resumed: {e}")),
    }
}

/// Takes in a finished run: its best become a generation made from the robot it started
/// from, back at the generation it started in if the person has moved on meanwhile; its
/// folder goes once that generation is saved.
fn collect(
    mut searches: ResMut<Searches>,
    mut unsaved: ResMut<Unsaved>,
    session: Res<Current<Session>>,
    mut selection: ResMut<Selection>,
    mut requests: MessageWriter<Breed>,
    mut status: ResMut<Status>,
) {
    let Some(mut running) = searches.running.take_if(|r| r.job.is_finished()) else {
        return;
    };
    let Some(ended_as) = running.job.join() else {
        return;
    };
    match ended_as {
        Ok(Ok(finished)) => {
            let from = running.from;
            let name = format!("gen {} robot {} automated", from.generation, from.robot + 1);
            let run = finished.record(&running.search, &name);
            if session.current != from.node {
                requests.write(Breed::Revisit(from.node));
            }
            requests.write(Breed::Searched {
                robot: Some(from.robot),
                run: Box::new(run),
            });
            if let Some(folder) = running.folder.take() {
                unsaved.keep_until_saved(folder, Made::Search);
            }
            // As after Evolve: nothing is picked in the new generation yet.
            selection.selected = None;
        }
        Ok(Err(Cancelled)) => {
            status.ok(format!(
                "automated run cancelled after {} evaluations; nothing recorded",
                running.evaluated()
            ));
            if let Some(Err(e)) = running.folder.as_deref().map(stopped::end) {
                status.fail(format!("the automated run's state was not removed: {e}"));
            }
        }
        Err(_) => status.fail("the automated run failed (its thread panicked)"),
    }
}
