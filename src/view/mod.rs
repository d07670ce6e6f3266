//! The window (DESIGN "view"): meshes, camera, picking, the egui panels and the growth
//! replay, added on top of the unchanged sim plugins. Buttons, keys and clicks all become
//! [`actions::UiAction`] messages; each group of them has one handler, in the folder (or
//! file) of its group, beside that group's state and its part of the panels.

pub mod actions;
pub mod breeding;
pub mod cards;
pub mod clock;
pub mod files;
pub mod history;
pub mod input;
pub mod job;
pub mod labels;
pub mod learning;
pub mod options;
pub mod plots;
pub mod replay;
pub mod scenery;
pub mod screenshot;
pub mod search;
pub mod side_panel;
pub mod state;
pub mod terrain;
pub mod theme;
pub mod trial;

pub use options::{GuiError, GuiOptions, GuiRequest};
pub use state::{Mode, SavedGenomesDir, Selection};

use crate::sim::breed::Current;
use bevy::prelude::*;
use bevy::window::WindowResolution;
use std::path::PathBuf;

/// Lines a generation of the window may hold unless told: random bodies are mostly lines
/// (86% of the viable ones), and a first generation of nine sticks leaves little to choose.
pub const WINDOW_MAX_LINES: usize = 3;

/// The window's size in logical pixels; screenshots have this size at scale factor 1.
pub const WINDOW_SIZE: (u32, u32) = (1280, 720);

/// In `Update`, the keys ask before the handlers carry out, so a key acts in its own frame.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ActionSet {
    Ask,
    CarryOut,
}

/// Within [`ActionSet::CarryOut`], the handlers another folder's follow: the files' handler
/// before the cards' new deal of a generation.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CarryOutOrder {
    Files,
    Cards,
}

/// In `PostUpdate`, the session is autosaved, then what waits for it to be on disk (a
/// finished run's folder) looks: before `Last`, where the window's title goes out, and the
/// frame's drawing, so nothing of a generation shows before the file holds it.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SaveSet {
    Autosave,
    Saved,
}

/// The panels are drawn in this order each pass: the side panel takes its strip first, the
/// replay panel the bottom of what is left, and the labels go over the rest.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PanelSet {
    Side,
    Bottom,
    Labels,
}

/// What the window's commands need beyond the sim, without drawing anything: the mode, the
/// selection and the handler of every [`actions::UiAction`]. The window adds it; tests add
/// it to a headless app (with `StatesPlugin`) to drive the handlers.
pub fn controls(app: &mut App, saved_genomes: PathBuf, select: Option<usize>) {
    app.insert_resource(SavedGenomesDir(saved_genomes))
        .insert_resource(Selection {
            selected: select,
            hovered: None,
        })
        .init_state::<Mode>()
        .configure_sets(Update, (ActionSet::Ask, ActionSet::CarryOut).chain())
        .configure_sets(Update, (CarryOutOrder::Files, CarryOutOrder::Cards).chain())
        .configure_sets(PostUpdate, (SaveSet::Autosave, SaveSet::Saved).chain())
        .add_plugins((
            actions::plugin,
            breeding::plugin,
            clock::plugin,
            files::plugin,
            history::plugin,
            input::plugin,
            cards::plugin,
            replay::plugin,
            trial::plugin,
            search::plugin,
            learning::plugin,
            plots::plugin,
        ));
}

/// The window app: Bevy's default plugins, egui, mesh picking, the orbit camera, the sim
/// plugins and the view's own.
pub fn app(options: GuiOptions) -> App {
    let mut app = App::new();
    let window = Window {
        title: "Watchmaker".into(),
        resolution: WindowResolution::new(WINDOW_SIZE.0, WINDOW_SIZE.1),
        ..default()
    };
    app.add_plugins(
        DefaultPlugins
            .set(WindowPlugin {
                primary_window: Some(window),
                ..default()
            })
            .set(crate::sim::task_pools(crate::sim::cores())),
    )
    .add_plugins((
        bevy_egui::EguiPlugin::default(),
        MeshPickingPlugin,
        bevy_panorbit_camera::PanOrbitCameraPlugin,
    ))
    .insert_resource(Current(options.population))
    .insert_resource(Current(options.session))
    .insert_resource(options.session_file)
    .insert_resource(search::Searches {
        plan: options.search_plan,
        ..Default::default()
    })
    .insert_resource(learning::Learnings {
        plan: options.learn_plan,
        ..Default::default()
    })
    .add_plugins(crate::sim::plugin);
    controls(&mut app, options.saved_genomes, options.select);
    app.configure_sets(
        bevy_egui::EguiPrimaryContextPass,
        (PanelSet::Side, PanelSet::Bottom, PanelSet::Labels).chain(),
    )
    .add_plugins((
        input::window_plugin,
        scenery::plugin,
        terrain::plugin,
        side_panel::plugin,
        history::window_plugin,
        replay::window_plugin,
        labels::plugin,
        trial::window_plugin,
        plots::window_plugin,
        files::window_plugin,
    ));
    screenshot::add(&mut app, options.select, options.replay_step, options.screenshot);
    app
}

/// Opens the window and runs until it is closed (or the screenshot is taken).
pub fn run(options: GuiOptions) -> Result<(), GuiError> {
    // winit panics without a display; say what to do instead. This build speaks X11 only
    // (Wayland desktops provide it through XWayland, which sets DISPLAY).
    #[cfg(all(unix, not(target_os = "macos")))]
    if std::env::var_os("DISPLAY").is_none_or(|d| d.is_empty()) {
        return Err(GuiError::NoDisplay);
    }
    let request = options.screenshot.clone();
    match app(options).run() {
        AppExit::Success => {}
        AppExit::Error(code) => return Err(GuiError::Stopped(code.get())),
    }
    match request {
        Some(r) if !r.path.is_file() => Err(GuiError::NoScreenshot(r.path.display().to_string())),
        _ => Ok(()),
    }
}
