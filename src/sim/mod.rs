//! The simulation layer: Bevy plugins that need no window, on top of the model and breeding's
//! plain data. The window and the headless mode add exactly these; nothing here knows about
//! meshes, cameras, the panel or the file format.

pub mod arena;
pub mod assembly;
pub mod breed;
pub mod clock;
pub mod controller;
pub mod monitor;
pub mod physics;
pub mod solver;
pub mod stepper;
pub mod terrain;

use crate::breeding::{Population, Settings};
use crate::model::Individual;
use bevy::app::{TaskPoolOptions, TaskPoolThreadAssignmentPolicy};
use bevy::prelude::*;
use bevy::time::TimeUpdateStrategy;

/// Ordering across the sim's files. In `PreUpdate`, `Breed` (the breeder carries out
/// [`breed::Breed`] requests and announces [`breed::GenerationStarted`]), then
/// `Spawn` (the arena drops the new robots), then `Reset` (clock and measurements start
/// over), so whatever reacts to a new generation later in the frame sees its robots. In
/// `PostUpdate`, between bevy_rapier's sync and its writeback, `Step` takes the steps the
/// fixed loop counted. Every set is ordered, so a run is the same on the single- and
/// multi-threaded executors.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SimSet {
    Breed,
    Spawn,
    Reset,
    Step,
}

/// Everything the window and the headless mode share. Needs `Time` and transforms from the
/// host app (`MinimalPlugins` + `TransformPlugin`, or `DefaultPlugins`).
pub fn plugin(app: &mut App) {
    app.configure_sets(PreUpdate, (SimSet::Breed, SimSet::Spawn, SimSet::Reset).chain())
        .init_resource::<solver::SolverEffort>()
        .add_plugins((
            breed::plugin,
            physics::plugin,
            stepper::plugin,
            clock::plugin,
            controller::plugin,
            arena::plugin,
            monitor::plugin,
        ));
}

/// Bevy's task pools for stepping the robots' worlds on `threads` threads: the thread that
/// steps them works too, so the compute pool gets one fewer. (Bevy's default gives the
/// compute pool only the cores the IO and async pools leave: one thread on a 2-core machine.)
pub fn task_pools(threads: usize) -> TaskPoolPlugin {
    let compute = threads.saturating_sub(1).max(1);
    TaskPoolPlugin {
        task_pool_options: TaskPoolOptions {
            compute: TaskPoolThreadAssignmentPolicy {
                min_threads: compute,
                max_threads: compute,
                percent: 1.0,
                on_thread_spawn: None,
                on_thread_destroy: None,
            },
            ..default()
        },
    }
}

/// This machine's cores.
pub fn cores() -> usize {
    std::thread::available_parallelism().map_or(1, usize::from)
}

/// A headless app: the sim plugins on `MinimalPlugins`, one fixed 60 Hz physics step per
/// `update()` (a block of them in [`run_steps`]) and no sleeping between them, so it runs as
/// fast as the CPU allows, the worlds stepped on every core.
pub fn headless_app(population: Population) -> App {
    headless_app_on(population, cores())
}

/// As [`headless_app`], stepping the worlds on `threads` threads. A process has one set of
/// task pools: the first app made in it decides their size.
pub fn headless_app_on(population: Population, threads: usize) -> App {
    let mut app = App::new();
    app.add_plugins((
        MinimalPlugins.set(task_pools(threads)),
        bevy::transform::TransformPlugin,
    ))
    .insert_resource(stepper::StepThreads(threads))
    .insert_resource(TimeUpdateStrategy::FixedTimesteps(1))
    .insert_resource(breed::Current(population))
    .add_plugins(plugin);
    app.finish();
    app.cleanup();
    // A block of steps is one update: virtual time must not clip its delta.
    app.world_mut()
        .resource_mut::<Time<Virtual>>()
        .set_max_delta(std::time::Duration::from_secs(3600));
    // The worlds step in parallel inside one system; around it the systems are tiny, and the
    // multi-threaded executor's hand-offs between them would cost more than they save.
    for (_, schedule) in app.world_mut().resource_mut::<Schedules>().iter_mut() {
        schedule.set_executor(bevy::ecs::schedule::SingleThreadedExecutor::new());
    }
    app
}

/// How one drop of a robot scored by its distance is run: drop `k` of `n` is turned by k/n
/// of a turn, and every second one (k odd) solved with twice the passes of the solver
/// `effort` picks for the robot. On level, isotropic ground the drops are the same
/// experiment, so their distances differ only by the solver's errors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dropping {
    pub effort: solver::SolverEffort,
    pub turn: arena::DropTurn,
    pub side: arena::DropSide,
}

impl Dropping {
    pub fn nth(effort: solver::SolverEffort, individual: &Individual, k: u32, n: u32) -> Dropping {
        let effort = match k % 2 {
            0 => effort,
            _ => effort.with_twice_the_passes(&assembly::Assembly::of(&individual.body_plan)),
        };
        Dropping {
            effort,
            turn: arena::DropTurn::nth(k, n),
            side: arena::DropSide::Upright,
        }
    }
}

/// One robot alone in its own world, dropped as `dropping` says: how `evolve` scores a
/// robot and `effort` measures one.
pub fn alone_app(settings: Settings, individual: Individual, dropping: Dropping) -> App {
    let alone = Population::from_individuals(settings, vec![individual]);
    let mut app = headless_app_on(alone, 1);
    app.insert_resource(dropping.effort)
        .insert_resource(dropping.turn)
        .insert_resource(dropping.side);
    app
}

/// Runs `app` until the sim clock has counted `steps` physics steps since the last drop.
pub fn run_steps(app: &mut App, steps: u64) {
    run_steps_with(app, steps, |_| {});
}

/// [`run_steps`], telling `each` the clock's step count after every update. Each update takes
/// a block of up to [`stepper::HEADLESS_BLOCK_STEPS`]; the app is left at one step an update.
pub fn run_steps_with(app: &mut App, steps: u64, mut each: impl FnMut(u64)) {
    let done = |app: &App| app.world().resource::<clock::SimClock>().steps();
    while done(app) < steps {
        let block = (steps - done(app)).min(stepper::HEADLESS_BLOCK_STEPS);
        app.insert_resource(TimeUpdateStrategy::FixedTimesteps(block as u32));
        app.update();
        each(done(app));
    }
    app.insert_resource(TimeUpdateStrategy::FixedTimesteps(1));
}
