//! A task's arena (SPEC 13) built into one robot's world: the terraces and the height field
//! as static colliders that count as ground (they meet the robot, and touching them is
//! touching the ground), and the ball as a dynamic body the robot can push.

use super::physics::{FRICTION, GROUND_GROUP, Ground};
use crate::model;
use bevy::prelude::*;
use bevy_rapier3d::prelude::*;

/// The ball of the push arena, in its robot's world.
#[derive(Component, Debug)]
pub struct BallBody;

/// Spawns `arena`'s colliders and ball into the world of robot `world`, as its children (so
/// they go with it). The flat arena spawns nothing: its world is the plane alone.
pub fn spawn(commands: &mut Commands, world: Entity, arena: &model::Arena) {
    let link = RapierContextEntityLink(world);
    let ground = |name: &str| {
        (
            Name::new(name.to_string()),
            Ground,
            RigidBody::Fixed,
            Friction::coefficient(FRICTION),
            CollisionGroups::new(GROUND_GROUP, Group::ALL),
            link,
            ChildOf(world),
        )
    };
    for (k, c) in arena.cuboids.iter().enumerate() {
        let h = c.half_extents.map(|v| v as f32);
        commands.spawn((
            ground(&format!("Terrace box {k}")),
            Collider::cuboid(h[0], h[1], h[2]),
            Transform::from_translation(point(c.centre)),
        ));
    }
    if let Some(field) = &arena.height_field {
        let (collider, centre) = height_field(field);
        commands.spawn((
            ground("Height field"),
            collider,
            Transform::from_translation(centre),
        ));
    }
    if let Some(ball) = &arena.ball {
        commands.spawn((
            Name::new("Ball"),
            BallBody,
            RigidBody::Dynamic,
            Collider::ball(ball.radius_m as f32),
            ColliderMassProperties::Mass(ball.mass_kg as f32),
            Friction::coefficient(FRICTION),
            // It meets what the ground meets: the robot and the ground.
            CollisionGroups::new(GROUND_GROUP, Group::ALL),
            Sleeping::disabled(),
            Velocity::zero(),
            Transform::from_translation(point(ball.centre)),
            link,
            ChildOf(world),
        ));
    }
}

fn point(p: [f64; 3]) -> Vec3 {
    Vec3::new(p[0] as f32, p[1] as f32, p[2] as f32)
}

/// The field as a Rapier height field and where its centre goes. Rapier's rows run along z
/// and its columns along x, stored column by column: node (i along x, j along z) at
/// `i * side + j`, which is the model's `heights_m[i][j]` row after row.
fn height_field(field: &model::HeightField) -> (Collider, Vec3) {
    let side = field.side();
    let heights: Vec<f32> = field.heights_m.iter().flatten().map(|&h| h as f32).collect();
    let extent = (side - 1) as f64 * field.spacing_m;
    let scale = Vec3::new(extent as f32, 1.0, extent as f32);
    let centre = Vec3::new(
        (field.origin[0] + extent / 2.0) as f32,
        0.0,
        (field.origin[1] + extent / 2.0) as f32,
    );
    (Collider::heightfield(heights, side, side, scale), centre)
}
