//! The simulation layer: Bevy plugins that need no window. The window and the headless mode
//! add exactly these; nothing here knows about meshes, cameras, the panel or the file format.

pub mod arena;
pub mod assembly;
pub mod measure;
pub mod oscillator;
pub mod physics;
pub mod population;
pub mod session;

use bevy::prelude::*;

/// Ordering across the sim's files. In `PreUpdate`, `Breed` (the population carries out
/// [`population::Breed`] requests and announces [`population::GenerationStarted`]), then
/// `Spawn` (the arena drops the new robots), then `Reset` (clock and measurements start
/// over), so whatever reacts to a new generation later in the frame sees its robots. In
/// `FixedUpdate`, `Guard` then `Control` come before Rapier's step and `Tick` then `Measure`
/// after its writeback. Every set is ordered, so a run is the same on the single- and
/// multi-threaded executors.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SimSet {
    Breed,
    Spawn,
    Reset,
    Guard,
    Control,
    Tick,
    Measure,
}

/// Everything the window and the headless mode share. Needs `Time` and transforms from the
/// host app (`MinimalPlugins` + `TransformPlugin`, or `DefaultPlugins`).
pub fn plugin(app: &mut App) {
    app.configure_sets(PreUpdate, (SimSet::Breed, SimSet::Spawn, SimSet::Reset).chain())
        .add_plugins((
            population::plugin,
            session::plugin,
            physics::plugin,
            oscillator::plugin,
            arena::plugin,
            measure::plugin,
        ));
}

/// A headless app: the sim plugins on `MinimalPlugins`, one fixed 60 Hz physics step per
/// `update()` and no sleeping between them, so it runs as fast as the CPU allows.
pub fn headless_app(population: population::Population) -> App {
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, bevy::transform::TransformPlugin))
        .insert_resource(bevy::time::TimeUpdateStrategy::FixedTimesteps(1))
        .insert_resource(population)
        .add_plugins(plugin);
    app.finish();
    app.cleanup();
    // A fixed step of nine small robots is one core's work (Rapier runs single-threaded); the
    // multi-threaded executor's hand-offs between tiny systems cost more than they save.
    for (_, schedule) in app.world_mut().resource_mut::<Schedules>().iter_mut() {
        schedule.set_executor(bevy::ecs::schedule::SingleThreadedExecutor::new());
    }
    app
}

/// Runs `app` until the sim clock has counted `steps` physics steps since the last drop.
pub fn run_steps(app: &mut App, steps: u64) {
    while app.world().resource::<oscillator::SimClock>().steps() < steps {
        app.update();
    }
}
