//! "Evolve automatically" (A): an automated run (SPEC 10, `runs::search`) from the
//! selected robot, on a thread of its own as a trial is, the live arena running on. Its best
//! nine distinct bodies then become a new generation made from that robot, recorded whole in
//! the session; the panel's part is `panel.rs`.

mod panel;

pub use panel::{search_row, series};

use crate::breeding::{Population, SearchPlan, Session};
use crate::runs::search::{self, Cancelled, GenerationLine, Search, SearchState, Watch};
use crate::sim::breed::{Breed, Current};
use crate::sim::physics::SolverEffort;
use crate::view::actions::{ActionSet, SearchAction, Status, UiAction};
use crate::view::{Mode, Selection};
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use std::sync::atomic::Ordering;
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

/// A run under way.
#[derive(Debug)]
pub struct RunningSearch {
    /// The session node and the robot (0-based) it started from.
    pub node: usize,
    pub robot: usize,
    pub generation: u32,
    pub search: Search,
    pub watch: Arc<Watch>,
    /// Each generation's line as it is done.
    pub lines: Arc<Mutex<Vec<GenerationLine>>>,
    /// Taken when the run is collected.
    handle: Option<JoinHandle<Result<SearchState, Cancelled>>>,
}

impl RunningSearch {
    /// Done so far, 0..=1.
    pub fn fraction(&self) -> f32 {
        let done = self.watch.evaluated.load(Ordering::Relaxed);
        done as f32 / self.search.plan.evaluations().max(1) as f32
    }

    /// The lines so far (a copy, so the run's thread is never kept waiting).
    pub fn lines(&self) -> Vec<GenerationLine> {
        self.lines.lock().map(|l| l.clone()).unwrap_or_default()
    }
}

/// A run nobody will collect (the window closed) stops at its next evaluation.
impl Drop for RunningSearch {
    fn drop(&mut self) {
        self.watch.cancel.store(true, Ordering::Relaxed);
    }
}

#[derive(Resource, Debug, Default)]
pub struct Searches {
    /// The next run's plan.
    pub plan: SearchPlan,
    pub running: Option<RunningSearch>,
}

pub(in crate::view) fn plugin(app: &mut App) {
    app.init_resource::<Searches>().add_systems(
        Update,
        (carry_out, collect)
            .chain()
            .run_if(in_state(Mode::Live))
            .in_set(ActionSet::CarryOut),
    );
}

/// What starting a run reads.
#[derive(SystemParam)]
struct Start<'w> {
    searches: ResMut<'w, Searches>,
    population: Res<'w, Current<Population>>,
    session: Res<'w, Current<Session>>,
    selection: Res<'w, Selection>,
    status: ResMut<'w, Status>,
}

fn carry_out(mut actions: MessageReader<UiAction>, mut s: Start) {
    for action in actions.read().filter_map(UiAction::search) {
        match *action {
            SearchAction::Start if s.searches.running.is_some() => {
                s.status.fail("an automated run is already under way")
            }
            SearchAction::Start => match s.selection.selected {
                None => s
                    .status
                    .fail("Evolve automatically: click the robot to start from first"),
                Some(robot) => start(&mut s, robot),
            },
            SearchAction::Cancel => match &s.searches.running {
                Some(running) => running.watch.cancel.store(true, Ordering::Relaxed),
                None => s.status.fail("no automated run to cancel"),
            },
            SearchAction::Plan(plan) => match plan.validate_to_run() {
                Ok(()) => s.searches.plan = plan,
                Err(e) => s.status.fail(e.to_string()),
            },
        }
    }
}

/// Starts a run from robot `robot` of the live generation: mutants of its genome, with the
/// generation's settings and controller, seeded from the generation's seed and the robot.
fn start(s: &mut Start, robot: usize) {
    let current = s.population.current();
    let Some(individual) = s.population.robots().get(robot) else {
        s.status.fail(format!("there is no robot {}", robot + 1));
        return;
    };
    let search = Search {
        settings: crate::breeding::Settings {
            seed: search::run_seed(current.seed, robot as u64),
            ..current.settings
        },
        plan: s.searches.plan,
        from: Some(individual.genome.genotype()),
        // A core is left to the live arena.
        threads: crate::sim::cores().saturating_sub(1).max(1),
        effort: SolverEffort::ByRobot,
    };
    let (watch, lines) = (Arc::new(Watch::default()), Arc::new(Mutex::new(Vec::new())));
    let (w, l, job) = (watch.clone(), lines.clone(), search.clone());
    let handle = std::thread::spawn(move || {
        search::run(&job, &w, None, |state| {
            if let (Ok(mut lines), Some(line)) = (l.lock(), state.lines.last()) {
                lines.push(line.clone());
            }
        })
    });
    s.status.ok(format!(
        "automated run from robot {} started: {} evaluations",
        robot + 1,
        search.plan.evaluations()
    ));
    s.searches.running = Some(RunningSearch {
        node: s.session.current,
        robot,
        generation: s.population.generation(),
        search,
        watch,
        lines,
        handle: Some(handle),
    });
}

/// Takes in a finished run: its best become a generation made from the robot it started
/// from, back at the generation it started in if the person has moved on meanwhile.
fn collect(
    mut searches: ResMut<Searches>,
    session: Res<Current<Session>>,
    mut selection: ResMut<Selection>,
    mut requests: MessageWriter<Breed>,
    mut status: ResMut<Status>,
) {
    let finished = |r: &RunningSearch| r.handle.as_ref().is_some_and(JoinHandle::is_finished);
    if !searches.running.as_ref().is_some_and(finished) {
        return;
    }
    let Some(mut running) = searches.running.take() else {
        return;
    };
    let Some(handle) = running.handle.take() else {
        return;
    };
    match handle.join() {
        Ok(Ok(finished)) => {
            let name = format!("gen {} robot {} automated", running.generation, running.robot + 1);
            let run = finished.record(&running.search, &name);
            if session.current != running.node {
                requests.write(Breed::Revisit(running.node));
            }
            requests.write(Breed::Searched {
                robot: Some(running.robot),
                run: Box::new(run),
            });
            // As after Evolve: nothing is picked in the new generation yet.
            selection.selected = None;
        }
        Ok(Err(Cancelled)) => status.ok(format!(
            "automated run cancelled after {} evaluations; nothing recorded",
            running.watch.evaluated.load(Ordering::Relaxed)
        )),
        Err(_) => status.fail("the automated run failed (its thread panicked)"),
    }
}
