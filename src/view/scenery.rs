//! What the robots stand on and look like: ground, grid, the nine numbered pads, the light, and
//! a mesh for every block the sim spawns (added by observers, so the sim never knows about
//! meshes), in the export palette's look. The selected robot glows and its pad lights up.

use super::Selection;
use crate::breeding::Population;
use crate::export::palette::{Highlight, Palette};
use crate::sim::arena::{BlockPart, HingeHalf, Pads, PartOf, Segment};
use crate::sim::breed::Current;
use bevy::light::CascadeShadowConfigBuilder;
use bevy::prelude::*;

/// Edge of the ground grid's cells, metres.
const GRID_CELL_M: f32 = 0.25;
/// Pads are this fraction of the spacing between robots.
pub const PAD_FRACTION: f32 = 0.45;

/// Every mesh of robot `slot`, and its pad; a click on one selects the robot.
#[derive(Component, Debug, Clone, Copy)]
pub struct RobotMesh {
    pub slot: usize,
}

/// A block's cube (not its axis rod): its material follows the selection.
#[derive(Component, Debug, Clone, Copy)]
struct BlockMesh {
    kind: crate::model::BlockKind,
}

/// A pad under robot `slot`.
#[derive(Component, Debug)]
pub struct Pad {
    pub slot: usize,
}

/// The ground and the pads, respawned together when the arena changes.
#[derive(Component)]
struct Floor;

fn highlight_of(slot: usize, selection: &Selection) -> Highlight {
    if selection.selected == Some(slot) {
        Highlight::Selected
    } else if selection.hovered == Some(slot) {
        Highlight::Hovered
    } else {
        Highlight::Plain
    }
}

/// The ground's and the pads' materials (pads by highlight), made once.
#[derive(Resource)]
struct FloorLook {
    pads: [Handle<StandardMaterial>; 3],
    ground: Handle<StandardMaterial>,
}

impl FromWorld for FloorLook {
    fn from_world(world: &mut World) -> Self {
        let mut materials = world.resource_mut::<Assets<StandardMaterial>>();
        let mut material = |colour: Color| {
            materials.add(StandardMaterial {
                base_color: colour,
                perceptual_roughness: 0.6,
                ..default()
            })
        };
        FloorLook {
            pads: [
                material(Color::srgb(0.62, 0.64, 0.66)),
                material(Color::srgb(0.62, 0.72, 0.82)),
                material(Color::srgb(0.95, 0.84, 0.52)),
            ],
            ground: material(Color::srgb(0.47, 0.49, 0.50)),
        }
    }
}

pub(in crate::view) fn plugin(app: &mut App) {
    app.init_resource::<Palette>()
        .init_resource::<FloorLook>()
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

/// A block part gets a cube the size of its collider, and a hinge's part a dark rod along
/// its hinge axis through the hinge block's centre, where the sim put them.
fn dress_block(
    add: On<Add, BlockPart>,
    parts: Query<(&BlockPart, Option<&HingeHalf>, &ChildOf)>,
    segments: Query<&PartOf, With<Segment>>,
    robots: Query<&crate::sim::arena::Robot>,
    palette: Res<Palette>,
    mut commands: Commands,
) {
    let Ok((part, hinge, child_of)) = parts.get(add.entity) else {
        return;
    };
    let Ok(robot) = segments.get(child_of.parent()).and_then(|p| robots.get(p.0)) else {
        return;
    };
    let slot = robot.slot;
    let mut entity = commands.entity(add.entity);
    entity.insert(Visibility::default());
    let cube = palette.cuboid(part.kind, Vec3::ZERO, part.half_extents);
    entity.with_child((RobotMesh { slot }, BlockMesh { kind: part.kind }, cube));
    if let Some(h) = hinge {
        entity.with_child((RobotMesh { slot }, palette.axis_rod(h.axis, h.anchor)));
    }
}

/// Ground and pads follow the arena, whose spacing changes with every generation.
fn pads_and_ground(
    arena: Res<Pads>,
    palette: Res<Palette>,
    floor: Res<FloorLook>,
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
        MeshMaterial3d(floor.ground.clone()),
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
            MeshMaterial3d(floor.pads[0].clone()),
            Transform::from_translation(*centre + Vec3::Y * 0.001).with_scale(Vec3::new(pad, 0.002, pad)),
        ));
    }
}

/// The ground's side: the three rows of pads and a metre of margin all round.
fn floor_side_m(spacing: f32) -> f32 {
    3.0 * spacing + 2.0
}

/// Grid lines on the ground, faint, every `GRID_CELL_M`.
fn grid(arena: Res<Pads>, mut gizmos: Gizmos) {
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
    floor: Res<FloorLook>,
    fresh: Query<(), Added<Mesh3d>>,
    mut blocks: Query<(&RobotMesh, &BlockMesh, &mut MeshMaterial3d<StandardMaterial>), Without<Pad>>,
    mut pads: Query<(&Pad, &mut MeshMaterial3d<StandardMaterial>), Without<BlockMesh>>,
) {
    if !selection.is_changed() && fresh.is_empty() {
        return;
    }
    for (robot, block, mut material) in &mut blocks {
        let want = palette.block(block.kind, highlight_of(robot.slot, &selection));
        if material.0 != want {
            material.0 = want;
        }
    }
    for (pad, mut material) in &mut pads {
        let want = &floor.pads[highlight_of(pad.slot, &selection) as usize];
        if material.0 != *want {
            material.0 = want.clone();
        }
    }
}

fn window_title(population: Res<Current<Population>>, mut windows: Query<&mut Window>) {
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
