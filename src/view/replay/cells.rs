//! What the replay shows in the scene: the organism's cells, respawned whenever the step
//! changes (stem cells green with their division plan drawn, the arrow d and the short tick
//! u; differentiated cells in their block colours), and the camera keeping it framed.

use super::Replay;
use crate::export::palette::Palette;
use crate::model::{BLOCK_EDGE_M, BlockKind, CellKind};
use crate::sim::assembly::{grid_offset_m, to_vec3};
use crate::view::ActionSet;
use crate::view::Mode;
use crate::view::input::Aim;
use bevy::prelude::*;
use bevy_panorbit_camera::PanOrbitCamera;

pub const STEM_COLOUR: Color = Color::srgb(0.30, 0.85, 0.42);
const PLAN_FORWARD_COLOUR: Color = Color::srgb(0.85, 0.10, 0.75);
const PLAN_UP_COLOUR: Color = Color::srgb(0.05, 0.65, 0.85);
const EDGE_M: f32 = BLOCK_EDGE_M as f32;

#[derive(Component, Clone)]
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
    app.init_resource::<StemMaterial>().add_systems(
        Update,
        (rebuild, division_plans)
            .chain()
            .run_if(in_state(Mode::Replay).and_then(resource_exists::<Replay>))
            .after(ActionSet::CarryOut),
    );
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
    let Some(organism) = replay.organism_to_show() else {
        return;
    };
    for e in &old {
        commands.entity(e).despawn();
    }
    let half = Vec3::splat(EDGE_M / 2.0);
    for cell in organism.cells() {
        let at = replay.world(cell.pos);
        let (kind, stem_cell) = match cell.kind {
            CellKind::Stem { .. } => (BlockKind::Noop, true),
            CellKind::B => (BlockKind::Noop, false),
            CellKind::H { .. } => (BlockKind::Hinge, false),
            CellKind::M => (BlockKind::Motor, false),
        };
        let (mesh, material, transform) = palette.cuboid(kind, at, half);
        let material = if stem_cell {
            MeshMaterial3d(stem.0.clone())
        } else {
            material
        };
        let cells = (ReplayCell, DespawnOnExit(Mode::Replay), Pickable::IGNORE);
        commands.spawn((cells.clone(), mesh, material, transform));
        if let CellKind::H { hinge_axis, .. } = cell.kind {
            commands.spawn((cells, palette.axis_rod(to_vec3(hinge_axis), at)));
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
