//! The arena (SPEC 5): nine robots on a 3 x 3 grid of pads, spaced by their reach so they can
//! never touch, each dropped with its lowest point 1 cm above the ground. Whenever the
//! population's epoch changes, the old robots are despawned and the new ones spawned.

use super::SimSet;
use super::assembly::Assembly;
use super::measure::Measurements;
use super::oscillator::SimClock;
use super::physics::{DROP_HEIGHT_M, FRICTION, GROUND_GROUP, hinge_joint};
use super::population::Population;
use crate::model::{BlockKind, BodyPlan};
use bevy::prelude::*;
use bevy_rapier3d::prelude::*;

/// Free ground between the reach spheres of two neighbouring robots: room to crawl and fall.
pub const CLEARANCE_M: f32 = 1.0;

/// The robot entity of slot `slot`: it holds no physics; its segments point back at it.
#[derive(Component, Debug)]
pub struct Robot {
    pub slot: usize,
}

/// A rigid body: segment `index` of robot `slot`'s [`Assembly`].
#[derive(Component, Debug)]
pub struct Segment {
    pub slot: usize,
    pub index: usize,
}

/// A collider child of a segment: one block, or one half of a hinge block.
#[derive(Component, Debug)]
pub struct BlockPart {
    pub slot: usize,
    pub block: usize,
    pub kind: BlockKind,
}

/// A revolute joint entity (a child of the moving segment, holding the `ImpulseJoint`).
#[derive(Component, Debug)]
pub struct Hinge {
    pub slot: usize,
    /// Hinge number in birth order.
    pub hinge: usize,
    pub base: Entity,
    pub moving: Entity,
    /// The hinge axis in the base segment's frame (segments spawn unrotated).
    pub axis: Vec3,
    pub actuated: bool,
    pub max_torque_nm: f32,
}

/// Marks every entity of a robot that the solver blew up: it no longer moves or is driven.
#[derive(Component, Debug)]
pub struct Frozen;

/// One spawned robot: what it is made of, where it was dropped, and its entities.
#[derive(Debug)]
pub struct SpawnedRobot {
    pub assembly: Assembly,
    /// World position of block 0's centre at the drop.
    pub origin: Vec3,
    pub robot: Entity,
    /// Rigid bodies, indexed like `assembly.segments`.
    pub segments: Vec<Entity>,
    /// Joint entities, indexed like `assembly.joints`.
    pub joints: Vec<Entity>,
}

/// Where the current generation stands.
#[derive(Resource, Debug, Default)]
pub struct Arena {
    /// Distance between neighbouring pad centres, metres.
    pub spacing: f32,
    /// Pad centres on the ground, slot order (row-major, slot 0 at -x, -z).
    pub pads: Vec<Vec3>,
    pub robots: Vec<SpawnedRobot>,
    /// The population epoch these robots were spawned for.
    epoch: Option<u64>,
}

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<Arena>()
        .add_systems(PreUpdate, respawn_on_new_epoch.in_set(SimSet::Spawn));
}

/// Where a generation goes: the pads and, per robot, its segments and its drop origin.
#[derive(Debug)]
pub struct Layout {
    pub spacing: f32,
    pub pads: Vec<Vec3>,
    /// Each robot's assembly and the world position of its block 0 at the drop.
    pub robots: Vec<(Assembly, Vec3)>,
}

impl Layout {
    /// Pads 3 x 3 with spacing = two of the largest reach plus the clearance, so no rigid
    /// motion of one robot about its pad can bring it near another's; each robot's footprint
    /// centred on its pad, its lowest point `DROP_HEIGHT_M` above the ground.
    pub fn of<'a>(plans: impl IntoIterator<Item = &'a BodyPlan>) -> Layout {
        let assemblies: Vec<Assembly> = plans.into_iter().map(Assembly::of).collect();
        let reach = assemblies.iter().map(Assembly::reach).fold(0.0, f32::max);
        let spacing = 2.0 * reach + CLEARANCE_M;
        let pads: Vec<Vec3> = (0..assemblies.len())
            .map(|k| {
                let (row, col) = ((k / 3) as f32, (k % 3) as f32);
                Vec3::new((col - 1.0) * spacing, 0.0, (row - 1.0) * spacing)
            })
            .collect();
        let robots = assemblies
            .into_iter()
            .zip(&pads)
            .map(|(a, &pad)| {
                let origin = pad - a.footprint_centre() + Vec3::Y * (DROP_HEIGHT_M - a.lowest_point());
                (a, origin)
            })
            .collect();
        Layout {
            spacing,
            pads,
            robots,
        }
    }
}

fn respawn_on_new_epoch(
    mut commands: Commands,
    population: Res<Population>,
    mut arena: ResMut<Arena>,
    mut clock: ResMut<SimClock>,
    mut measurements: ResMut<Measurements>,
) {
    if arena.epoch == Some(population.epoch()) {
        return;
    }
    for old in arena.robots.drain(..) {
        for e in old.segments.into_iter().chain([old.robot]) {
            commands.entity(e).despawn();
        }
    }
    let layout = Layout::of(population.robots().iter().map(|r| &r.body_plan));
    let robots = layout
        .robots
        .into_iter()
        .enumerate()
        .map(|(slot, (assembly, origin))| spawn_robot(&mut commands, slot, assembly, origin))
        .collect();
    *arena = Arena {
        spacing: layout.spacing,
        pads: layout.pads,
        robots,
        epoch: Some(population.epoch()),
    };
    clock.restart();
    measurements.reset(&arena);
}

/// Spawns one robot's segments, colliders and joints, with its lowest point where `origin`
/// puts it; the segments are top-level bodies, unrotated.
pub fn spawn_robot(commands: &mut Commands, slot: usize, assembly: Assembly, origin: Vec3) -> SpawnedRobot {
    let robot = commands
        .spawn((Name::new(format!("Robot {}", slot + 1)), Robot { slot }))
        .id();
    // Robots meet the ground and themselves, never each other.
    let groups = CollisionGroups::new(
        Group::from_bits_truncate(1 << slot),
        GROUND_GROUP | Group::from_bits_truncate(1 << slot),
    );
    let segments: Vec<Entity> = assembly
        .segments
        .iter()
        .enumerate()
        .map(|(index, segment)| {
            let body_origin = segment.origin();
            commands
                .spawn((
                    Name::new(format!("Robot {} segment {index}", slot + 1)),
                    Segment { slot, index },
                    RigidBody::Dynamic,
                    Sleeping::disabled(),
                    Velocity::zero(),
                    Transform::from_translation(origin + body_origin),
                ))
                .with_children(|parent| {
                    for part in &segment.parts {
                        let h = part.half_extents;
                        parent.spawn((
                            BlockPart {
                                slot,
                                block: part.block,
                                kind: part.kind,
                            },
                            Collider::cuboid(h.x, h.y, h.z),
                            ColliderMassProperties::Mass(part.mass_kg),
                            Friction::coefficient(FRICTION),
                            groups,
                            Transform::from_translation(part.centre - body_origin),
                        ));
                    }
                })
                .id()
        })
        .collect();
    // Impulse joints, not multibody ones: a body plan can close loops through hinges (two
    // hinges between the same two segments, or a ring of three), which a multibody tree cannot
    // hold; with SOLVER_ITERATIONS passes the impulse joints of a 20-hinge chain stay together
    // (tests/it/sim.rs measures the anchor gap).
    let joints = assembly
        .joints
        .iter()
        .map(|j| {
            let revolute = TypedJoint::GenericJoint(GenericJoint {
                raw: hinge_joint(&assembly, j),
            });
            let hinge = Hinge {
                slot,
                hinge: j.hinge,
                base: segments[j.base],
                moving: segments[j.moving],
                axis: j.axis,
                actuated: j.actuated(),
                max_torque_nm: j.max_torque_nm(),
            };
            commands
                .spawn((
                    Name::new(format!("Robot {} hinge {}", slot + 1, j.hinge)),
                    hinge,
                    ImpulseJoint::new(segments[j.base], revolute),
                    Transform::default(),
                    ChildOf(segments[j.moving]),
                ))
                .id()
        })
        .collect();
    SpawnedRobot {
        assembly,
        origin,
        robot,
        segments,
        joints,
    }
}
