//! Growth replay (`Mode::Replay`): the selected robot's organism at step k, rebuilt from its
//! growth log, standing on its pad; stem cells are green with their division plan drawn
//! (the arrow is d, the short tick u), differentiated cells take their block colours. The
//! live robots are hidden and their clock paused meanwhile; leaving puts both back as they
//! were. The panel draws the controls and the paper's Figure-6 table from [`Replay`].

use super::actions::UiAction;
use super::camera::Aim;
use super::scene::Palette;
use super::{Mode, Selection};
use crate::model::body_plan::BLOCK_EDGE_M;
use crate::model::growth::{ActionTable, Cell, CellKind, Organism, Voxel};
use crate::model::{BlockKind, Growth};
use crate::sim::assembly::{grid_offset_m, to_vec3};
use crate::sim::oscillator::SimClock;
use crate::sim::population::Population;
use crate::sim::world::{Arena, Segment};
use bevy::prelude::*;
use bevy_egui::input::egui_wants_any_keyboard_input;
use bevy_panorbit_camera::PanOrbitCamera;

pub const STEM_COLOUR: Color = Color::srgb(0.30, 0.85, 0.42);
const PLAN_FORWARD_COLOUR: Color = Color::srgb(0.85, 0.10, 0.75);
const PLAN_UP_COLOUR: Color = Color::srgb(0.05, 0.65, 0.85);
const REPLAY_YAW_RAD: f32 = 0.6;
const REPLAY_PITCH_RAD: f32 = 0.5;
const EDGE_M: f32 = BLOCK_EDGE_M as f32;
/// Default playback speed, development steps per second.
pub const DEFAULT_STEPS_PER_S: f32 = 2.0;

/// The replay of robot `slot`'s growth.
#[derive(Resource, Debug)]
pub struct Replay {
    pub slot: usize,
    growth: Growth,
    pub table: ActionTable,
    /// Shown: the organism after `step` development steps (row `step` of the table).
    pub step: usize,
    pub playing: bool,
    pub steps_per_s: f32,
    since_step_s: f32,
    /// World position of the zygote's cell.
    origin: Vec3,
    /// The step whose cells are in the scene, and its organism.
    shown: Option<(usize, Organism)>,
}

impl Replay {
    /// The last step: the grown organism.
    pub fn last_step(&self) -> usize {
        self.growth.steps.len()
    }

    pub fn set_step(&mut self, step: usize) {
        self.step = step.min(self.last_step());
    }

    /// Where the stem cells are, for their labels: world position and "s<id>".
    pub fn stem_labels(&self) -> Vec<(Vec3, String)> {
        self.living_stems()
            .map(|(stem, cell)| (self.world(cell.pos) + Vec3::Y * 0.6 * EDGE_M, format!("s{stem}")))
            .collect()
    }

    /// The stem cells of the organism on show.
    fn living_stems(&self) -> impl Iterator<Item = (u32, Cell)> {
        self.shown
            .iter()
            .flat_map(|(_, organism)| organism.living_stems())
    }

    fn world(&self, v: Voxel) -> Vec3 {
        self.origin + grid_offset_m(v)
    }
}

/// The step a replay opens at, when the command line asked for one.
#[derive(Resource, Debug, Default)]
pub struct ReplayStart(pub Option<usize>);

/// How the live view was when the replay opened.
#[derive(Resource, Debug)]
struct LiveView {
    paused: bool,
    camera: Option<Aim>,
}

#[derive(Component)]
struct ReplayCell;

#[derive(Resource)]
struct StemMaterial(Handle<StandardMaterial>);

impl FromWorld for StemMaterial {
    fn from_world(world: &mut World) -> Self {
        StemMaterial(
            world
                .resource_mut::<Assets<StandardMaterial>>()
                .add(StandardMaterial {
                    base_color: STEM_COLOUR,
                    emissive: STEM_COLOUR.to_linear() * 0.3,
                    perceptual_roughness: 0.5,
                    ..default()
                }),
        )
    }
}

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<ReplayStart>()
        .init_resource::<StemMaterial>()
        .add_systems(OnEnter(Mode::Replay), enter)
        .add_systems(OnExit(Mode::Replay), leave)
        .add_systems(
            Update,
            (
                keyboard.run_if(not(egui_wants_any_keyboard_input)),
                play,
                rebuild,
                division_plans,
            )
                .chain()
                .run_if(in_state(Mode::Replay).and_then(resource_exists::<Replay>)),
        );
}

#[allow(clippy::too_many_arguments)]
fn enter(
    mut commands: Commands,
    selection: Res<Selection>,
    population: Res<Population>,
    arena: Res<Arena>,
    mut start: ResMut<ReplayStart>,
    mut clock: ResMut<SimClock>,
    mut segments: Query<&mut Visibility, With<Segment>>,
    mut cameras: Query<&mut PanOrbitCamera>,
    mut next: ResMut<NextState<Mode>>,
) {
    let Some((slot, robot)) = selection
        .selected
        .and_then(|slot| population.robots().get(slot).map(|r| (slot, r)))
    else {
        next.set(Mode::Live);
        return;
    };
    let growth = robot.growth.clone();
    let last = growth.steps.len();
    let chosen = start.0.take();
    let step = chosen.map_or(0, |s| s.min(last));
    // Stand the grown organism on its pad; every earlier step fits inside its box.
    let (lo, hi) = robot.body_plan.bounding_box();
    let centre = grid_offset_m(lo).midpoint(grid_offset_m(hi));
    let pad = arena.pads.get(slot).copied().unwrap_or_default();
    let origin = Vec3::new(pad.x - centre.x, (0.5 - lo.y as f32) * EDGE_M, pad.z - centre.z);
    commands.insert_resource(LiveView {
        paused: clock.paused(),
        camera: cameras.iter().next().map(Aim::of),
    });
    clock.set_paused(true);
    for mut visibility in &mut segments {
        *visibility = Visibility::Hidden;
    }
    for mut camera in &mut cameras {
        // A three-quarter view; `rebuild` then keeps the growing organism framed.
        Aim {
            focus: pad,
            radius: None,
            yaw: Some(REPLAY_YAW_RAD),
            pitch: Some(REPLAY_PITCH_RAD),
        }
        .apply(&mut camera);
    }
    commands.insert_resource(Replay {
        slot,
        table: growth.action_table(),
        growth,
        step,
        // Opened at a chosen step it waits there; opened from the panel it plays.
        playing: chosen.is_none(),
        steps_per_s: DEFAULT_STEPS_PER_S,
        since_step_s: 0.0,
        origin,
        shown: None,
    });
}

fn leave(
    mut commands: Commands,
    live: Option<Res<LiveView>>,
    mut clock: ResMut<SimClock>,
    mut segments: Query<&mut Visibility, With<Segment>>,
    mut cameras: Query<&mut PanOrbitCamera>,
) {
    commands.remove_resource::<Replay>();
    for mut visibility in &mut segments {
        *visibility = Visibility::Inherited;
    }
    let Some(live) = live else { return };
    clock.set_paused(live.paused);
    if let Some(aim) = live.camera {
        for mut camera in &mut cameras {
            aim.apply(&mut camera);
        }
    }
    commands.remove_resource::<LiveView>();
}

fn keyboard(
    keys: Res<ButtonInput<KeyCode>>,
    mut replay: ResMut<Replay>,
    mut actions: MessageWriter<UiAction>,
) {
    let step = replay.step;
    if keys.just_pressed(KeyCode::ArrowRight) {
        replay.playing = false;
        replay.set_step(step + 1);
    }
    if keys.just_pressed(KeyCode::ArrowLeft) {
        replay.playing = false;
        replay.set_step(step.saturating_sub(1));
    }
    if keys.just_pressed(KeyCode::Home) {
        replay.set_step(0);
    }
    if keys.just_pressed(KeyCode::End) {
        let last = replay.last_step();
        replay.set_step(last);
    }
    if keys.just_pressed(KeyCode::Space) {
        toggle_play(&mut replay);
    }
    if keys.just_pressed(KeyCode::Escape) || keys.just_pressed(KeyCode::KeyG) {
        actions.write(UiAction::LeaveReplay);
    }
}

/// Play, or pause; playing from the last step starts again from the zygote.
pub fn toggle_play(replay: &mut Replay) {
    replay.playing = !replay.playing;
    if replay.playing && replay.step == replay.last_step() {
        replay.step = 0;
    }
    replay.since_step_s = 0.0;
}

fn play(time: Res<Time<Real>>, mut replay: ResMut<Replay>) {
    if !replay.playing {
        return;
    }
    replay.since_step_s += time.delta_secs();
    let period = 1.0 / replay.steps_per_s.max(0.1);
    if replay.since_step_s >= period {
        replay.since_step_s -= period;
        let next = replay.step + 1;
        replay.set_step(next);
        if replay.step == replay.last_step() {
            replay.playing = false;
        }
    }
}

/// Respawns the cells whenever the step changes.
fn rebuild(
    mut commands: Commands,
    mut replay: ResMut<Replay>,
    old: Query<Entity, With<ReplayCell>>,
    palette: Res<Palette>,
    stem: Res<StemMaterial>,
    mut cameras: Query<&mut PanOrbitCamera>,
) {
    if replay
        .shown
        .as_ref()
        .is_some_and(|(step, _)| *step == replay.step)
    {
        return;
    }
    let Ok(organism) = replay.growth.organism_at(replay.step) else {
        return;
    };
    for e in &old {
        commands.entity(e).despawn();
    }
    let size = Vec3::splat(0.92 * EDGE_M);
    for cell in organism.cells() {
        let material = match cell.kind {
            CellKind::Stem { .. } => stem.0.clone(),
            CellKind::B => palette.block(BlockKind::Noop),
            CellKind::H { .. } => palette.block(BlockKind::Hinge),
            CellKind::M => palette.block(BlockKind::Motor),
        };
        let mut entity = commands.spawn((
            ReplayCell,
            DespawnOnExit(Mode::Replay),
            Mesh3d(palette.cube.clone()),
            MeshMaterial3d(material),
            Transform::from_translation(replay.world(cell.pos)).with_scale(size),
            Pickable::IGNORE,
        ));
        if let CellKind::H { hinge_axis, .. } = cell.kind {
            // In the cube's scaled frame: a rod along the axis, a little longer than the cube.
            entity.with_child((
                Mesh3d(palette.rod.clone()),
                MeshMaterial3d(palette.axis.clone()),
                Transform {
                    rotation: Quat::from_rotation_arc(Vec3::Y, to_vec3(hinge_axis).normalize()),
                    scale: Vec3::new(0.2, 1.2, 0.2),
                    ..default()
                },
                Pickable::IGNORE,
            ));
        }
    }
    // Frame the organism as it is now: the camera zooms out as it grows.
    let plan = organism.body_plan();
    let (lo, hi) = plan.bounding_box();
    let centre = replay.world(lo).midpoint(replay.world(hi));
    let extent = grid_offset_m(plan.extent());
    for mut camera in &mut cameras {
        Aim {
            focus: centre,
            radius: Some((2.2 * extent.max_element()).max(0.35)),
            yaw: None,
            pitch: None,
        }
        .apply(&mut camera);
    }
    replay.shown = Some((replay.step, organism));
}

/// Each stem cell's division plan: d as an arrow out of its face, u as a short tick.
fn division_plans(replay: Res<Replay>, mut gizmos: Gizmos) {
    for (_, cell) in replay.living_stems() {
        let CellKind::Stem { plan, .. } = cell.kind else {
            continue;
        };
        let centre = replay.world(cell.pos);
        let d = to_vec3(plan.forward) * EDGE_M;
        let u = to_vec3(plan.up) * EDGE_M;
        gizmos.arrow(centre + d * 0.5, centre + d * 1.4, PLAN_FORWARD_COLOUR);
        gizmos.line(centre + u * 0.5, centre + u * 0.9, PLAN_UP_COLOUR);
    }
}
