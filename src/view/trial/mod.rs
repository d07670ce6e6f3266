//! "Run trial" (T): the current nine from a fresh drop, run on a thread of their own for the
//! chosen seconds, upright or upside down (`runs::trial`), with a progress bar, then their
//! ranking (`ranking.rs`).
//! The live arena goes on meanwhile and is not touched.

mod ranking;

use crate::breeding::{Population, Session};
use crate::runs::trial::{self, DEFAULT_TRIAL_S, TRIAL_RANGE_S, TrialResult};
use crate::sim::arena::DropSide;
use crate::sim::breed::Current;
use crate::sim::physics::steps_in;
use crate::view::ActionSet;
use crate::view::Mode;
use crate::view::actions::{Status, TrialAction, UiAction};
use bevy::prelude::*;
use std::collections::HashMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use std::thread::JoinHandle;

/// A trial under way.
#[derive(Debug)]
pub struct RunningTrial {
    pub generation: u32,
    pub node: usize,
    pub steps: u64,
    pub progress: Arc<AtomicU64>,
    handle: JoinHandle<TrialResult>,
}

impl RunningTrial {
    /// Done so far, 0..=1.
    pub fn fraction(&self) -> f32 {
        self.progress.load(Ordering::Relaxed) as f32 / self.steps.max(1) as f32
    }
}

#[derive(Resource, Debug)]
pub struct Trials {
    /// Seconds the next trial runs.
    pub seconds: f64,
    /// Which way up the next trial's robots land.
    pub side: DropSide,
    pub running: Option<RunningTrial>,
    /// The last finished trial and its session node, shown until closed.
    pub shown: Option<(usize, TrialResult)>,
    /// Every finished trial's result by session node, for the lineage plot.
    pub by_node: HashMap<usize, TrialResult>,
}

impl Default for Trials {
    fn default() -> Self {
        Trials {
            seconds: DEFAULT_TRIAL_S,
            side: DropSide::Upright,
            running: None,
            shown: None,
            by_node: HashMap::new(),
        }
    }
}

/// The ranking window, drawn in the window only.
pub(in crate::view) fn window_plugin(app: &mut App) {
    app.add_plugins(ranking::plugin);
}

pub(in crate::view) fn plugin(app: &mut App) {
    app.init_resource::<Trials>().add_systems(
        Update,
        (carry_out.run_if(in_state(Mode::Live)), collect).in_set(ActionSet::CarryOut),
    );
}

fn carry_out(
    mut actions: MessageReader<UiAction>,
    mut trials: ResMut<Trials>,
    population: Res<Current<Population>>,
    session: Res<Current<Session>>,
    mut status: ResMut<Status>,
) {
    for action in actions.read().filter_map(UiAction::trial) {
        match *action {
            TrialAction::Run if trials.running.is_some() => status.fail("a trial is already running"),
            TrialAction::Run => {
                let (population, seconds, side) = (population.0.clone(), trials.seconds, trials.side);
                let progress = Arc::new(AtomicU64::new(0));
                let counter = progress.clone();
                trials.running = Some(RunningTrial {
                    generation: population.generation(),
                    node: session.current,
                    steps: steps_in(seconds),
                    progress,
                    handle: std::thread::spawn(move || trial::run(population, seconds, side, counter)),
                });
                status.ok(format!("trial of {seconds:.0} s, landing {side}, started"));
            }
            TrialAction::SetSeconds(s) => {
                trials.seconds = s.clamp(*TRIAL_RANGE_S.start(), *TRIAL_RANGE_S.end());
            }
            TrialAction::SetSide(side) => trials.side = side,
            TrialAction::Close => trials.shown = None,
        }
    }
}

/// Takes in a finished trial.
fn collect(mut trials: ResMut<Trials>, mut status: ResMut<Status>) {
    if !trials.running.as_ref().is_some_and(|r| r.handle.is_finished()) {
        return;
    }
    let Some(running) = trials.running.take() else {
        return;
    };
    match running.handle.join() {
        Ok(result) => {
            let first = result.ranking.first();
            let winner = first.map_or(0, |r| r.slot + 1);
            let went = match first.and_then(|r| r.run.ball_displacement_m) {
                Some(_) => "pushed its ball farthest",
                None => "went farthest",
            };
            status.ok(format!(
                "trial of generation {} done: robot {winner} {went}",
                result.generation
            ));
            trials.by_node.insert(running.node, result.clone());
            trials.shown = Some((running.node, result));
        }
        Err(_) => status.fail("the trial failed (its thread panicked)"),
    }
}
