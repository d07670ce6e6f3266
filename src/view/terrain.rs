//! Each pad's arena (model §13) as its robot meets it: the terraces and the rough ground's
//! field, drawn within the robot's square of the floor (each arena reaches metres out, and
//! nine side by side would overlap), and the push arena's ball wherever it rolls.

use crate::export::palette::Palette;
use crate::model;
use crate::sim::arena::{Pads, Robot};
use crate::sim::terrain::BallBody;
use bevy::asset::RenderAssetUsages;
use bevy::mesh::{Indices, PrimitiveTopology};
use bevy::prelude::*;

/// Terrace colour at the start's height and at the top one, sRGB: they lighten as they rise.
const LOW_SRGB: [f32; 3] = [0.52, 0.50, 0.46];
const HIGH_SRGB: [f32; 3] = [0.80, 0.74, 0.62];
const BALL_SRGB: [f32; 3] = [0.86, 0.22, 0.26];

pub(in crate::view) fn plugin(app: &mut App) {
    app.init_resource::<TerrainLook>()
        .add_observer(draw_arena)
        .add_observer(draw_ball);
}

/// The arenas' materials and the ball's mesh, made once: a material per terrace height (so
/// they lighten as they rise), the field's, the ball's.
#[derive(Resource)]
struct TerrainLook {
    terraces: Vec<Handle<StandardMaterial>>,
    field: Handle<StandardMaterial>,
    ball: (Handle<Mesh>, Handle<StandardMaterial>),
}

impl FromWorld for TerrainLook {
    fn from_world(world: &mut World) -> Self {
        let ball_mesh = world
            .resource_mut::<Assets<Mesh>>()
            .add(Sphere::new(model::BALL_RADIUS_M as f32));
        let mut materials = world.resource_mut::<Assets<StandardMaterial>>();
        let terraces = (1..=model::TERRACES)
            .map(|k| materials.add(look(k as f32 / model::TERRACES as f32)))
            .collect();
        let [r, g, b] = BALL_SRGB;
        TerrainLook {
            terraces,
            field: materials.add(look(0.4)),
            ball: (
                ball_mesh,
                materials.add(StandardMaterial {
                    base_color: Color::srgb(r, g, b),
                    perceptual_roughness: 0.5,
                    ..default()
                }),
            ),
        }
    }
}

/// An arena's square of floor around its pad: the half of the spacing each side.
#[derive(Clone, Copy)]
struct Cell {
    min: Vec2,
    max: Vec2,
}

impl Cell {
    fn around(pad: Vec3, spacing: f32) -> Cell {
        let half = Vec2::splat(spacing / 2.0);
        Cell {
            min: pad.xz() - half,
            max: pad.xz() + half,
        }
    }

    /// The part of the box `centre` ± `half` (horizontally) inside the cell, if any.
    fn clip(self, centre: Vec2, half: Vec2) -> Option<(Vec2, Vec2)> {
        let (lo, hi) = ((centre - half).max(self.min), (centre + half).min(self.max));
        (lo.x < hi.x && lo.y < hi.y).then(|| ((lo + hi) / 2.0, (hi - lo) / 2.0))
    }

    fn contains(self, p: Vec2) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }
}

/// A new robot's terraces and field, children of it (so they go with it).
fn draw_arena(
    add: On<Add, Robot>,
    robots: Query<&Robot>,
    pads: Res<Pads>,
    look: Res<TerrainLook>,
    palette: Res<Palette>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut commands: Commands,
) {
    let Ok(robot) = robots.get(add.entity) else {
        return;
    };
    let arena = &robot.arena;
    let Some(&pad) = pads.pads.get(robot.slot) else {
        return;
    };
    let cell = Cell::around(pad, pads.spacing);
    let mut parts: Vec<(Mesh3d, MeshMaterial3d<StandardMaterial>, Transform)> = Vec::new();
    for c in &arena.cuboids {
        let half = Vec2::new(c.half_extents[0] as f32, c.half_extents[2] as f32);
        let Some((centre, half)) = cell.clip(Vec2::new(c.centre[0] as f32, c.centre[2] as f32), half) else {
            continue;
        };
        let top = (c.centre[1] + c.half_extents[1]) as f32;
        // Terrace k stands k rises high.
        let k = (f64::from(top) / model::TERRACE_RISE_M).round() as usize;
        let material = look.terraces[k.clamp(1, look.terraces.len()) - 1].clone();
        let transform = Transform::from_xyz(centre.x, top / 2.0, centre.y).with_scale(Vec3::new(
            2.0 * half.x,
            top,
            2.0 * half.y,
        ));
        parts.push((Mesh3d(palette.cube.clone()), MeshMaterial3d(material), transform));
    }
    if let Some(field) = &arena.height_field {
        let mesh = meshes.add(field_mesh(field, cell));
        parts.push((
            Mesh3d(mesh),
            MeshMaterial3d(look.field.clone()),
            Transform::default(),
        ));
    }
    // What is drawn under the robot (terraces, field, ball) inherits its visibility.
    commands.entity(add.entity).insert(Visibility::default());
    for part in parts {
        commands.spawn((part, Pickable::IGNORE, ChildOf(add.entity)));
    }
}

/// The ground's look at `rise` (0 at the start's height, 1 at the top terrace).
fn look(rise: f32) -> StandardMaterial {
    let mix = |k: usize| LOW_SRGB[k] + (HIGH_SRGB[k] - LOW_SRGB[k]) * rise.clamp(0.0, 1.0);
    StandardMaterial {
        base_color: Color::srgb(mix(0), mix(1), mix(2)),
        perceptual_roughness: 0.8,
        ..default()
    }
}

/// The field's triangles whose nodes lie in `cell`, lifted a hair above the floor where the
/// field is flat so the floor does not show through.
fn field_mesh(field: &model::HeightField, cell: Cell) -> Mesh {
    let side = field.side();
    let node = |i: usize, j: usize| {
        let x = field.origin[0] + i as f64 * field.spacing_m;
        let z = field.origin[1] + j as f64 * field.spacing_m;
        Vec3::new(x as f32, field.heights_m[i][j] as f32 + 0.001, z as f32)
    };
    let mut positions: Vec<[f32; 3]> = Vec::new();
    for i in 0..side - 1 {
        for j in 0..side - 1 {
            let quad = [node(i, j), node(i + 1, j), node(i + 1, j + 1), node(i, j + 1)];
            if !quad.iter().all(|p| cell.contains(p.xz())) {
                continue;
            }
            // Counter-clockwise seen from above, so the faces look up.
            for k in [0, 2, 1, 0, 3, 2] {
                positions.push(quad[k].to_array());
            }
        }
    }
    let indices = (0..positions.len() as u32).collect();
    Mesh::new(PrimitiveTopology::TriangleList, RenderAssetUsages::default())
        .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
        .with_inserted_indices(Indices::U32(indices))
        .with_computed_normals()
}

/// The push arena's ball, a red sphere that rolls with its body.
fn draw_ball(add: On<Add, BallBody>, look: Res<TerrainLook>, mut commands: Commands) {
    let (mesh, material) = look.ball.clone();
    commands.entity(add.entity).insert((
        Mesh3d(mesh),
        MeshMaterial3d(material),
        Visibility::default(),
        Pickable::IGNORE,
    ));
}
