//! What the robots stand on and look like: ground, grid, the nine numbered pads, the light, and
//! a mesh for every block the sim spawns (added by observers, so the sim never knows about
//! meshes). Colours say the block's kind; the selected robot glows and its pad lights up.

use super::Selection;
use crate::build::mesh;
use crate::model::BlockKind;
use crate::model::body_plan::BLOCK_EDGE_M;
use crate::sim::arena::{Arena, BlockPart, PartOf, Robot, Segment};
use crate::sim::assembly::{grid_offset_m, to_vec3};
use crate::sim::population::Population;
use bevy::light::CascadeShadowConfigBuilder;
use bevy::prelude::*;

/// Mesh cubes are drawn this much smaller than their colliders so neighbouring blocks read
/// as separate blocks.
const BLOCK_GAP: f32 = 0.94;
/// Edge of the ground grid's cells, metres.
const GRID_CELL_M: f32 = 0.25;
/// Pads are this fraction of the spacing between robots.
pub const PAD_FRACTION: f32 = 0.45;

pub const NOOP_COLOUR: Color = srgb(mesh::NOOP_SRGB);
pub const HINGE_COLOUR: Color = srgb(mesh::HINGE_SRGB);
pub const MOTOR_COLOUR: Color = srgb(mesh::MOTOR_SRGB);
pub const AXIS_COLOUR: Color = srgb(mesh::AXIS_SRGB);
/// The exported meshes have the window's colours.
const fn srgb([r, g, b]: [f32; 3]) -> Color {
    Color::srgb(r, g, b)
}
pub const SELECTED_COLOUR: Color = Color::srgb(1.0, 0.84, 0.20);
pub const HOVERED_COLOUR: Color = Color::srgb(0.70, 0.86, 1.0);

/// Every mesh of robot `slot`, and its pad; a click on one selects the robot.
#[derive(Component, Debug, Clone, Copy)]
pub struct RobotMesh {
    pub slot: usize,
}

/// A block's cube (not its axis rod): its material follows the selection.
#[derive(Component, Debug, Clone, Copy)]
struct BlockMesh {
    kind: BlockKind,
}

/// A pad under robot `slot`.
#[derive(Component, Debug)]
pub struct Pad {
    pub slot: usize,
}

/// The ground and the pads, respawned together when the arena changes.
#[derive(Component)]
struct Floor;

/// How a robot is drawn: plain, under the pointer, or chosen.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Look {
    Plain,
    Hovered,
    Selected,
}

impl Look {
    fn of(slot: usize, selection: &Selection) -> Look {
        if selection.selected == Some(slot) {
            Look::Selected
        } else if selection.hovered == Some(slot) {
            Look::Hovered
        } else {
            Look::Plain
        }
    }
}

/// Shared meshes and materials, made once.
#[derive(Resource)]
pub struct Palette {
    /// A unit cube and a unit cylinder along y, scaled per use.
    pub cube: Handle<Mesh>,
    pub rod: Handle<Mesh>,
    /// Per kind (noop, hinge, motor) and look (plain, hovered, selected).
    blocks: [[Handle<StandardMaterial>; 3]; 3],
    pub axis: Handle<StandardMaterial>,
    pads: [Handle<StandardMaterial>; 3],
    ground: Handle<StandardMaterial>,
}

impl Palette {
    pub fn block(&self, kind: BlockKind) -> Handle<StandardMaterial> {
        self.blocks[kind_index(kind)][0].clone()
    }
}

fn kind_index(kind: BlockKind) -> usize {
    match kind {
        BlockKind::Noop => 0,
        BlockKind::Hinge => 1,
        BlockKind::Motor => 2,
    }
}

impl FromWorld for Palette {
    fn from_world(world: &mut World) -> Self {
        let mut meshes = world.resource_mut::<Assets<Mesh>>();
        let cube = meshes.add(Cuboid::new(1.0, 1.0, 1.0));
        let rod = meshes.add(Cylinder::new(0.5, 1.0));
        let mut materials = world.resource_mut::<Assets<StandardMaterial>>();
        let mut material = |colour: Color, glow: Option<Color>| {
            materials.add(StandardMaterial {
                base_color: colour,
                perceptual_roughness: 0.6,
                emissive: glow.map_or(LinearRgba::BLACK, |g| g.to_linear() * 0.2),
                ..default()
            })
        };
        let blocks = [NOOP_COLOUR, HINGE_COLOUR, MOTOR_COLOUR].map(|c| {
            [
                material(c, None),
                material(c, Some(HOVERED_COLOUR)),
                material(c, Some(SELECTED_COLOUR)),
            ]
        });
        let axis = material(AXIS_COLOUR, None);
        let pads = [
            material(Color::srgb(0.62, 0.64, 0.66), None),
            material(Color::srgb(0.62, 0.72, 0.82), None),
            material(Color::srgb(0.95, 0.84, 0.52), None),
        ];
        let ground = material(Color::srgb(0.47, 0.49, 0.50), None);
        Palette {
            cube,
            rod,
            blocks,
            axis,
            pads,
            ground,
        }
    }
}

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<Palette>()
        .insert_resource(ClearColor(Color::srgb(0.72, 0.78, 0.84)))
        .insert_resource(GlobalAmbientLight {
            color: Color::WHITE,
            brightness: 500.0,
            ..default()
        })
        .add_systems(Startup, light)
        .add_observer(show_segment)
        .add_observer(dress_block)
        .add_systems(Update, (pads_and_ground, highlight, window_title, grid));
}

fn light(mut commands: Commands) {
    commands.spawn((
        DirectionalLight {
            illuminance: 9_000.0,
            shadow_maps_enabled: true,
            // Bevy's biases suit metre-sized things; these blocks are 5 cm.
            shadow_depth_bias: 0.002,
            shadow_normal_bias: 0.6,
            ..default()
        },
        // The robots are small and near: short cascades keep their shadows sharp.
        CascadeShadowConfigBuilder {
            num_cascades: 2,
            first_cascade_far_bound: 4.0,
            maximum_distance: 20.0,
            ..default()
        }
        .build(),
        Transform::from_xyz(3.0, 8.0, 5.0).looking_at(Vec3::ZERO, Vec3::Y),
    ));
}

/// Segments are bare rigid bodies in the sim; visibility lets their children's meshes show
/// (and the replay hide a whole robot at once).
fn show_segment(add: On<Add, Segment>, mut commands: Commands) {
    commands.entity(add.entity).insert(Visibility::default());
}

/// A block part gets a cube the size of its collider, and a hinge part a dark rod along its
/// hinge axis through the hinge block's centre.
fn dress_block(
    add: On<Add, BlockPart>,
    parts: Query<(&BlockPart, &Transform, &ChildOf)>,
    segments: Query<(&Segment, &PartOf)>,
    robots: Query<&Robot>,
    population: Res<Population>,
    palette: Res<Palette>,
    mut commands: Commands,
) {
    let Ok((part, transform, child_of)) = parts.get(add.entity) else {
        return;
    };
    let Ok((segment, part_of)) = segments.get(child_of.parent()) else {
        return;
    };
    let Ok(robot) = robots.get(part_of.0) else {
        return;
    };
    let size = 2.0 * part.half_extents;
    let slot = robot.slot;
    let mut entity = commands.entity(add.entity);
    entity.insert(Visibility::default());
    entity.with_child((
        RobotMesh { slot },
        BlockMesh { kind: part.kind },
        Mesh3d(palette.cube.clone()),
        MeshMaterial3d(palette.block(part.kind)),
        Transform::from_scale(size * BLOCK_GAP),
    ));
    let Some(individual) = population
        .robots()
        .get(slot)
        .filter(|_| part.kind == BlockKind::Hinge)
    else {
        return;
    };
    let blocks = &individual.body_plan.blocks;
    let block = &blocks[part.block];
    let Some(axis) = block.axis else {
        return;
    };
    // Both in the robot's frame: the hinge block's centre, and this half's centre.
    let block_centre = grid_offset_m(block.pos - blocks[0].pos);
    let part_centre = robot.assembly.segments[segment.index].origin() + transform.translation;
    entity.with_child((
        RobotMesh { slot },
        Mesh3d(palette.rod.clone()),
        MeshMaterial3d(palette.axis.clone()),
        Transform {
            translation: block_centre - part_centre,
            rotation: Quat::from_rotation_arc(Vec3::Y, to_vec3(axis).normalize()),
            scale: Vec3::new(0.18, 1.12, 0.18) * BLOCK_EDGE_M as f32,
        },
    ));
}

/// Ground and pads follow the arena, whose spacing changes with every generation.
fn pads_and_ground(
    arena: Res<Arena>,
    palette: Res<Palette>,
    old: Query<Entity, With<Floor>>,
    mut commands: Commands,
) {
    if !arena.is_changed() || arena.pads.is_empty() {
        return;
    }
    for e in &old {
        commands.entity(e).despawn();
    }
    let side = floor_side_m(arena.spacing);
    commands.spawn((
        Floor,
        Mesh3d(palette.cube.clone()),
        MeshMaterial3d(palette.ground.clone()),
        Transform::from_xyz(0.0, -0.01, 0.0).with_scale(Vec3::new(side, 0.02, side)),
        Pickable::IGNORE,
    ));
    let pad = PAD_FRACTION * arena.spacing;
    for (slot, centre) in arena.pads.iter().enumerate() {
        // Pickable as the robot itself: a robot in the overview is a few pixels wide and moves,
        // its pad is a broad target that stays put.
        commands.spawn((
            Floor,
            Pad { slot },
            RobotMesh { slot },
            Mesh3d(palette.cube.clone()),
            MeshMaterial3d(palette.pads[0].clone()),
            Transform::from_translation(*centre + Vec3::Y * 0.001).with_scale(Vec3::new(pad, 0.002, pad)),
        ));
    }
}

/// The ground's side: the three rows of pads and a metre of margin all round.
fn floor_side_m(spacing: f32) -> f32 {
    3.0 * spacing + 2.0
}

/// Grid lines on the ground, faint, every `GRID_CELL_M`.
fn grid(arena: Res<Arena>, mut gizmos: Gizmos) {
    let cells = (floor_side_m(arena.spacing) / GRID_CELL_M).ceil() as u32;
    gizmos.grid(
        Isometry3d::new(
            Vec3::Y * 0.0005,
            Quat::from_rotation_x(std::f32::consts::FRAC_PI_2),
        ),
        UVec2::splat(cells),
        Vec2::splat(GRID_CELL_M),
        Color::srgba(1.0, 1.0, 1.0, 0.08),
    );
}

/// Re-tints only when the selection or the hover moved, or new meshes (blocks, pads)
/// appeared.
fn highlight(
    selection: Res<Selection>,
    palette: Res<Palette>,
    fresh: Query<(), Added<Mesh3d>>,
    mut blocks: Query<(&RobotMesh, &BlockMesh, &mut MeshMaterial3d<StandardMaterial>), Without<Pad>>,
    mut pads: Query<(&Pad, &mut MeshMaterial3d<StandardMaterial>), Without<BlockMesh>>,
) {
    if !selection.is_changed() && fresh.is_empty() {
        return;
    }
    let look_index = |slot| Look::of(slot, &selection) as usize;
    for (robot, block, mut material) in &mut blocks {
        let want = &palette.blocks[kind_index(block.kind)][look_index(robot.slot)];
        if material.0 != *want {
            material.0 = want.clone();
        }
    }
    for (pad, mut material) in &mut pads {
        let want = &palette.pads[look_index(pad.slot)];
        if material.0 != *want {
            material.0 = want.clone();
        }
    }
}

fn window_title(population: Res<Population>, mut windows: Query<&mut Window>) {
    if !population.is_changed() {
        return;
    }
    let title = format!(
        "Watchmaker - generation {} (seed {})",
        population.generation(),
        population.lineage()[0].seed
    );
    for mut window in &mut windows {
        if window.title != title {
            window.title = title.clone();
        }
    }
}
