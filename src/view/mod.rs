//! The window (DESIGN "view"): meshes, camera, picking, the egui panel and the growth replay,
//! added on top of the unchanged sim plugins. Buttons, keys and clicks all become
//! [`actions::UiAction`] messages, which one system applies to the sim's resources.

pub mod actions;
pub mod camera;
pub mod panel;
pub mod picking;
pub mod replay;
pub mod scene;
pub mod screenshot;

use crate::sim::population::Population;
use bevy::prelude::*;
use bevy::window::WindowResolution;
use std::path::PathBuf;

/// The window's size in logical pixels; screenshots have this size at scale factor 1.
pub const WINDOW_SIZE: (u32, u32) = (1280, 720);

/// What `watchmaker gui` was asked for on the command line.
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

/// Live: the nine robots move. Replay: the selected robot's growth, step by step; the live
/// simulation is paused and hidden meanwhile and resumes untouched.
#[derive(States, Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub enum Mode {
    #[default]
    Live,
    Replay,
}

/// Which robot is chosen (clicked, or keys 1-9) and which the pointer is over; 0-based slots.
#[derive(Resource, Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct Selection {
    pub selected: Option<usize>,
    pub hovered: Option<usize>,
}

/// The folder that Save, Load and Export use.
#[derive(Resource, Debug, Clone)]
pub struct SavedGenomesDir(pub PathBuf);

/// The window app: Bevy's default plugins, egui, mesh picking, the orbit camera, the sim
/// plugins and the view's own.
pub fn app(options: GuiOptions) -> App {
    let mut app = App::new();
    let window = Window {
        title: "Watchmaker".into(),
        resolution: WindowResolution::new(WINDOW_SIZE.0, WINDOW_SIZE.1),
        ..default()
    };
    app.add_plugins(DefaultPlugins.set(WindowPlugin {
        primary_window: Some(window),
        ..default()
    }))
    .add_plugins((
        bevy_egui::EguiPlugin::default(),
        MeshPickingPlugin,
        bevy_panorbit_camera::PanOrbitCameraPlugin,
    ))
    .insert_resource(options.population)
    .insert_resource(SavedGenomesDir(options.saved_genomes.clone()))
    .insert_resource(Selection {
        selected: options.select,
        hovered: None,
    })
    .add_plugins(crate::sim::plugin)
    .init_state::<Mode>()
    .add_plugins((
        actions::plugin,
        scene::plugin,
        camera::plugin,
        picking::plugin,
        panel::plugin,
        replay::plugin,
    ));
    screenshot::add(&mut app, options.select, options.replay_step, options.screenshot);
    app
}

/// Opens the window and runs until it is closed (or the screenshot is taken).
pub fn run(options: GuiOptions) -> Result<(), String> {
    // winit panics without a display; say what to do instead. This build speaks X11 only
    // (Wayland desktops provide it through XWayland, which sets DISPLAY).
    #[cfg(all(unix, not(target_os = "macos")))]
    if std::env::var_os("DISPLAY").is_none_or(|d| d.is_empty()) {
        return Err("no X display (DISPLAY is not set): run it on a desktop, under `xvfb-run`, or use `watchmaker headless`".into());
    }
    let request = options.screenshot.clone();
    match app(options).run() {
        AppExit::Success => {}
        AppExit::Error(code) => return Err(format!("the window app stopped with error {code}")),
    }
    match request {
        Some(r) if !r.path.is_file() => Err(format!("{}: the screenshot was not written", r.path.display())),
        _ => Ok(()),
    }
}
