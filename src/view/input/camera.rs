//! Looking at the robots: bevy_panorbit_camera's orbit (left drag), pan (right drag) and zoom
//! (wheel); [`ViewAction`]s choose a robot, fly to it and follow it, or show all nine, and a
//! new generation brings the overview back. A second camera draws only egui; the 3D one
//! renders into the space the panels leave.

use crate::sim::arena::{Pads, Robot};
use crate::sim::breed::{Cause, GenerationStarted};
use crate::sim::monitor::RobotMeasure;
use crate::view::ActionSet;
use crate::view::actions::{UiAction, ViewAction};
use crate::view::{Mode, Selection};
use bevy::camera::Viewport;
use bevy::camera::visibility::RenderLayers;
use bevy::prelude::*;
use bevy::window::PrimaryWindow;
use bevy_egui::{EguiGlobalSettings, PrimaryEguiContext};
use bevy_panorbit_camera::{PanOrbitCamera, PanOrbitCameraSystemSet};

/// Looking down at this angle from the horizon, radians.
const OVERVIEW_PITCH_RAD: f32 = 0.95;
/// The follow view's distance: this many of the robot's reach, and never nearer than
/// `FOLLOW_MIN_RADIUS_M`.
const FOLLOW_REACH_FACTOR: f32 = 5.0;
const FOLLOW_MIN_RADIUS_M: f32 = 0.6;
const FOLLOW_PITCH_RAD: f32 = 0.55;

/// The robot the camera follows, if any.
#[derive(Resource, Debug, Default)]
pub struct Follow(pub Option<usize>);

/// The panels' sizes in logical pixels, written by the panel each frame; the 3D view gets
/// the rest of the window.
#[derive(Resource, Debug, Default, Clone, Copy)]
pub struct PanelArea {
    pub right: f32,
    pub bottom: f32,
}

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<Follow>()
        .init_resource::<PanelArea>()
        .add_systems(Startup, spawn_cameras)
        .add_systems(
            Update,
            (
                gate_input,
                // The replay aims the camera itself.
                (look, overview_on_new_generation, follow)
                    .chain()
                    .run_if(in_state(Mode::Live))
                    .in_set(ActionSet::CarryOut),
                viewport,
            )
                .chain()
                .before(PanOrbitCameraSystemSet),
        );
}

fn spawn_cameras(mut commands: Commands, mut egui: ResMut<EguiGlobalSettings>) {
    egui.auto_create_primary_context = false;
    commands.spawn((
        Name::new("Scene camera"),
        Camera3d::default(),
        PanOrbitCamera {
            button_orbit: MouseButton::Left,
            button_pan: MouseButton::Right,
            pitch_lower_limit: Some(0.02),
            zoom_lower_limit: 0.1,
            // Smooth by wall time: the sim's virtual clock stops when paused and in replay.
            use_real_time: true,
            ..default()
        },
        Transform::from_xyz(0.0, 4.0, 6.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
    commands.spawn((
        Name::new("Panel camera"),
        PrimaryEguiContext,
        Camera2d,
        // It draws egui only, on top of the scene.
        RenderLayers::none(),
        Camera {
            order: 1,
            clear_color: ClearColorConfig::None,
            ..default()
        },
    ));
}

/// A drag that starts on the panel must not turn the scene.
fn gate_input(wants: Option<Res<bevy_egui::input::EguiWantsInput>>, mut cameras: Query<&mut PanOrbitCamera>) {
    let Some(wants) = wants else { return };
    let enabled = !(wants.wants_any_pointer_input());
    for mut camera in &mut cameras {
        if camera.enabled != enabled {
            camera.enabled = enabled;
        }
    }
}

/// Where the camera should fly: a focus, and the distance and angles when they change.
#[derive(Clone, Copy, Debug, Default)]
pub struct Aim {
    pub focus: Vec3,
    pub radius: Option<f32>,
    pub yaw: Option<f32>,
    pub pitch: Option<f32>,
}

impl Aim {
    /// Sets the camera's targets; before its first frame the orbit camera would replace
    /// targets with its current pose, so then the pose is set too.
    pub fn apply(self, camera: &mut PanOrbitCamera) {
        let fresh = !camera.initialized;
        camera.target_focus = self.focus;
        if fresh {
            camera.focus = self.focus;
        }
        if let Some(r) = self.radius {
            camera.target_radius = r;
            if fresh {
                camera.radius = Some(r);
            }
        }
        if let Some(y) = self.yaw {
            camera.target_yaw = y;
            if fresh {
                camera.yaw = Some(y);
            }
        }
        if let Some(p) = self.pitch {
            camera.target_pitch = p;
            if fresh {
                camera.pitch = Some(p);
            }
        }
    }

    /// The camera as it is heading now.
    pub fn of(camera: &PanOrbitCamera) -> Aim {
        Aim {
            focus: camera.target_focus,
            radius: Some(camera.target_radius),
            yaw: Some(camera.target_yaw),
            pitch: Some(camera.target_pitch),
        }
    }
}

fn overview(camera: &mut PanOrbitCamera, arena: &Pads) {
    Aim {
        focus: Vec3::ZERO,
        // All three rows and columns of pads in view, with some ground around them.
        radius: Some(3.3 * arena.spacing.max(0.5)),
        yaw: Some(0.0),
        pitch: Some(OVERVIEW_PITCH_RAD),
    }
    .apply(camera);
}

fn look(
    mut actions: MessageReader<UiAction>,
    mut selection: ResMut<Selection>,
    mut follow: ResMut<Follow>,
    mut cameras: Query<&mut PanOrbitCamera>,
    robots: Query<&Robot>,
    arena: Res<Pads>,
) {
    for action in actions.read().filter_map(UiAction::view) {
        match *action {
            ViewAction::Select(slot) | ViewAction::Focus(slot) => {
                let Some(robot) = robots.iter().find(|r| r.slot == slot) else {
                    continue;
                };
                if selection.selected != Some(slot) {
                    info!("selected robot {}", slot + 1);
                }
                selection.selected = Some(slot);
                if *action == ViewAction::Focus(slot) {
                    follow.0 = Some(slot);
                    for mut camera in &mut cameras {
                        focus_on(&mut camera, robot);
                    }
                }
            }
            ViewAction::Overview => {
                follow.0 = None;
                for mut camera in &mut cameras {
                    overview(&mut camera, &arena);
                }
            }
        }
    }
}

fn focus_on(camera: &mut PanOrbitCamera, robot: &Robot) {
    Aim {
        focus: robot.origin,
        radius: Some((FOLLOW_REACH_FACTOR * robot.assembly.reach()).max(FOLLOW_MIN_RADIUS_M)),
        yaw: None,
        pitch: Some(FOLLOW_PITCH_RAD),
    }
    .apply(camera);
}

/// A new generation has new spacing and new robots: back to the overview, following nobody.
/// A restart (the same robots dropped again) leaves the camera where the person put it; so
/// does the very first generation when the command line asked to follow a robot.
fn overview_on_new_generation(
    mut started: MessageReader<GenerationStarted>,
    arena: Res<Pads>,
    mut follow: ResMut<Follow>,
    mut cameras: Query<&mut PanOrbitCamera>,
) {
    let Some(last) = started.read().last() else {
        return;
    };
    match last.cause {
        Cause::Restart => return,
        Cause::First if follow.0.is_some() => return,
        _ => {}
    }
    follow.0 = None;
    for mut camera in &mut cameras {
        overview(&mut camera, &arena);
    }
}

fn follow(
    mut follow: ResMut<Follow>,
    robots: Query<(&Robot, &RobotMeasure)>,
    buttons: Res<ButtonInput<MouseButton>>,
    wants: Option<Res<bevy_egui::input::EguiWantsInput>>,
    mut cameras: Query<&mut PanOrbitCamera>,
) {
    let Some(slot) = follow.0 else { return };
    // Panning means the person wants to look elsewhere.
    let on_panel = wants.is_some_and(|w| w.wants_any_pointer_input());
    if buttons.just_pressed(MouseButton::Right) && !on_panel {
        follow.0 = None;
        return;
    }
    let Some((_, m)) = robots.iter().find(|(r, _)| r.slot == slot) else {
        return;
    };
    for mut camera in &mut cameras {
        Aim {
            focus: m.centre_of_mass,
            radius: None,
            yaw: None,
            pitch: None,
        }
        .apply(&mut camera);
    }
}

fn viewport(
    area: Res<PanelArea>,
    window: Single<&Window, With<PrimaryWindow>>,
    mut cameras: Query<&mut Camera, With<PanOrbitCamera>>,
) {
    let scale = window.scale_factor();
    let full = UVec2::new(window.physical_width(), window.physical_height());
    let cut = (Vec2::new(area.right, area.bottom) * scale)
        .as_uvec2()
        .min(full.saturating_sub(UVec2::ONE));
    let size = (full - cut).max(UVec2::ONE);
    for mut camera in &mut cameras {
        let current = camera
            .viewport
            .as_ref()
            .map(|v| (v.physical_position, v.physical_size));
        if current != Some((UVec2::ZERO, size)) {
            camera.viewport = Some(Viewport {
                physical_position: UVec2::ZERO,
                physical_size: size,
                ..default()
            });
        }
    }
}
