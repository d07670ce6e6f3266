//! The arena (SPEC 5): nine robots on a 3 x 3 grid of pads, spaced by their reach so they can
//! never touch, each dropped with its lowest point 1 cm above the ground, into its own world
//! with the ground of the generation's task (SPEC 13, `terrain`). A robot is an
//! entity holding its assembly; its rigid segments are [`PartOf`] it (and go with it), its
//! block colliders and hinge joints are children of those segments. On every
//! [`GenerationStarted`] the old robots are despawned and the population's spawned.

use super::SimSet;
use super::assembly::{Assembly, Linkage, SegmentPlan};
use super::breed::{Current, GenerationStarted};
use super::physics::{self, CLEARANCE_M, DROP_HEIGHT_M, FRICTION, GROUND_GROUP, hinge_joint};
use super::solver::{Solver, SolverEffort};
use super::terrain;
use crate::breeding::Population;
use crate::model::{self, BlockKind, BodyPlan, Footprint, Task};
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use bevy_rapier3d::prelude::*;

/// Robot `slot` (0-based, the pad it stands on) of the current generation.
#[derive(Component, Debug)]
pub struct Robot {
    pub slot: usize,
    pub assembly: Assembly,
    /// World position of block 0's centre at the drop.
    pub origin: Vec3,
    /// Every segment's rotation at the drop: the arena's [`DropTurn`] about the vertical,
    /// after its [`DropSide`]'s half turn when upside down.
    pub turn: Quat,
    /// The ground it is dropped on, besides the plane: its task's arena about its footprint.
    pub arena: model::Arena,
}

impl Robot {
    /// Robot `slot`, its block 0 at `origin` and every segment turned by `turn`, in the arena
    /// of `task` laid about it as dropped.
    pub fn dropped_on(task: Task, slot: usize, assembly: Assembly, origin: Vec3, turn: Quat) -> Robot {
        let footprint = footprint(&assembly, origin, turn);
        Robot {
            slot,
            assembly,
            origin,
            turn,
            arena: model::Arena::of(task, footprint),
        }
    }

    /// Where a segment of this robot is at the drop, nothing moved yet.
    pub fn dropped(&self, segment: &SegmentPlan) -> Transform {
        Transform::from_translation(self.origin + self.turn * segment.origin()).with_rotation(self.turn)
    }
}

/// The horizontal box of `assembly`'s blocks with block 0 at `origin`, all turned by `turn`.
fn footprint(assembly: &Assembly, origin: Vec3, turn: Quat) -> Footprint {
    let corners = assembly.segments.iter().flat_map(|s| &s.parts).flat_map(|p| {
        let signs = [-1.0, 1.0];
        signs.into_iter().flat_map(move |x| {
            signs.into_iter().flat_map(move |z| {
                signs
                    .into_iter()
                    .map(move |y| origin + turn * (p.centre + Vec3::new(x, y, z) * p.half_extents))
            })
        })
    });
    let (lo, hi) = corners.fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), c| (lo.min(c), hi.max(c)),
    );
    if !lo.is_finite() {
        return Footprint {
            centre_x: f64::from(origin.x),
            centre_z: f64::from(origin.z),
            half_x: 0.0,
            half_z: 0.0,
        };
    }
    let (centre, half) = ((lo + hi) / 2.0, (hi - lo) / 2.0);
    Footprint {
        centre_x: f64::from(centre.x),
        centre_z: f64::from(centre.z),
        half_x: f64::from(half.x),
        half_z: f64::from(half.z),
    }
}

/// How far every robot is turned about the vertical at its drop, radians. On a level,
/// isotropic ground a turned drop is the same experiment, so the distances of drops turned
/// differently differ only by the solver's errors (the search's fitness takes the smallest).
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct DropTurn(pub f32);

impl DropTurn {
    /// Drop `k` of `n`: turned by k/n of a turn, so drop 0 is the unturned one.
    pub fn nth(k: u32, n: u32) -> DropTurn {
        DropTurn(std::f32::consts::TAU * k as f32 / n.max(1) as f32)
    }
}

/// Which way up every robot lands at its drop: as it grew, or turned over (half a turn about
/// the horizontal x axis, before the [`DropTurn`]), so a closed-loop controller meets a body
/// that its open-loop clock did not expect.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum DropSide {
    #[default]
    Upright,
    UpsideDown,
}

impl DropSide {
    /// Where the robot's lowest point is, relative to its origin, once it has landed this way
    /// up, and the horizontal centre of its footprint before the turn about the vertical.
    fn landing(self, assembly: &Assembly) -> (f32, Vec3) {
        match self {
            DropSide::Upright => (assembly.lowest_point(), assembly.footprint_centre()),
            DropSide::UpsideDown => (-assembly.highest_point(), OVER * assembly.footprint_centre()),
        }
    }

    /// The drop's whole rotation, `turn` about the vertical after this side.
    fn rotation(self, turn: Quat) -> Quat {
        match self {
            DropSide::Upright => turn,
            DropSide::UpsideDown => turn * OVER,
        }
    }
}

/// Half a turn about x, exactly: (x, y, z) to (x, -y, -z).
const OVER: Quat = Quat::from_xyzw(1.0, 0.0, 0.0, 0.0);

impl std::fmt::Display for DropSide {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            DropSide::Upright => "upright",
            DropSide::UpsideDown => "upside-down",
        })
    }
}

/// A drop side that is neither `upright` nor `upside-down`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown drop {0:?}: upright or upside-down")]
pub struct UnknownDropSide(pub String);

impl std::str::FromStr for DropSide {
    type Err = UnknownDropSide;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s {
            "upright" => Ok(DropSide::Upright),
            "upside-down" => Ok(DropSide::UpsideDown),
            _ => Err(UnknownDropSide(s.to_string())),
        }
    }
}

/// A rigid segment belongs to its robot; despawning the robot despawns its segments (and
/// with them their colliders and joints).
#[derive(Component, Debug)]
#[relationship(relationship_target = RobotParts)]
pub struct PartOf(pub Entity);

/// The robot's segments, in the order of its assembly's segments.
#[derive(Component, Debug)]
#[relationship_target(relationship = PartOf, linked_spawn)]
pub struct RobotParts(Vec<Entity>);

/// A rigid body: segment `index` of its robot's [`Assembly`].
#[derive(Component, Debug)]
pub struct Segment {
    pub index: usize,
}

/// A child of a segment where block `block` of the body plan (or one half of it, for a
/// hinge) sits: what the window draws. The segment collides through its merged boxes.
#[derive(Component, Debug)]
pub struct BlockPart {
    pub block: usize,
    pub kind: BlockKind,
    pub half_extents: Vec3,
}

/// On a part that is half of a hinge block (or a whole one that could not be split): the
/// hinge's axis and its anchor, the hinge block's centre, in this part's own frame.
#[derive(Component, Debug, Clone, Copy, PartialEq)]
pub struct HingeHalf {
    pub axis: Vec3,
    pub anchor: Vec3,
}

/// A hinge between two segments (an entity under the moving segment).
#[derive(Component, Debug)]
pub struct Hinge {
    /// Hinge number in birth order.
    pub hinge: usize,
    pub base: Entity,
    pub moving: Entity,
    /// The hinge axis in the base segment's frame (all segments spawn with the same turn).
    pub axis: Vec3,
    pub actuated: bool,
    /// The entity whose joint component drives the hinge: this one (an `ImpulseJoint`) or
    /// its child segment in the multibody tree (a `MultibodyJoint`).
    pub joint: Entity,
    /// The joint runs from the moving segment to the base one: its angle is negated.
    pub reversed: bool,
}

/// Where the current generation stands.
#[derive(Resource, Debug, Default)]
pub struct Pads {
    /// Distance between neighbouring pad centres, metres.
    pub spacing: f32,
    /// Pad centres on the ground, slot order (row-major, slot 0 at -x, -z).
    pub pads: Vec<Vec3>,
}

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<Pads>()
        .init_resource::<DropTurn>()
        .init_resource::<DropSide>()
        .add_systems(PreUpdate, respawn.in_set(SimSet::Spawn));
}

/// Where a generation goes: the pads and, per robot, its segments and its drop origin.
#[derive(Debug)]
pub struct Layout {
    pub spacing: f32,
    pub pads: Vec<Vec3>,
    /// Each robot's assembly and the world position of its block 0 at the drop.
    pub robots: Vec<(Assembly, Vec3)>,
    pub turn: Quat,
}

impl Layout {
    /// Pads 3 x 3 with spacing = two of the largest reach plus the clearance, so no rigid
    /// motion of one robot about its pad can bring it near another's; each robot's footprint
    /// centred on its pad, its lowest point `DROP_HEIGHT_M` above the ground.
    pub fn of<'a>(plans: impl IntoIterator<Item = &'a BodyPlan>) -> Layout {
        Layout::turned(plans, DropTurn::default(), DropSide::Upright)
    }

    /// As [`Layout::of`], every robot landing `side` up and turned by `turn` about the
    /// vertical through block 0 (neither moves its lowest point nor, the footprint
    /// re-centred, its reach about its pad).
    pub fn turned<'a>(
        plans: impl IntoIterator<Item = &'a BodyPlan>,
        turn: DropTurn,
        side: DropSide,
    ) -> Layout {
        let turn = Quat::from_rotation_y(turn.0);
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
                let (lowest, footprint) = side.landing(&a);
                let origin = pad - turn * footprint + Vec3::Y * (DROP_HEIGHT_M - lowest);
                (a, origin)
            })
            .collect();
        Layout {
            spacing,
            pads,
            robots,
            turn: side.rotation(turn),
        }
    }
}

/// What the robot of `plan` is dropped into alone, as `evolve` drops it (turned by `turn`,
/// upright): its task's arena in its own world.
pub fn arena_alone(plan: &BodyPlan, task: Task, turn: DropTurn) -> model::Arena {
    let layout = Layout::turned([plan], turn, DropSide::Upright);
    let (assembly, origin) = layout
        .robots
        .into_iter()
        .next()
        .unwrap_or_else(|| (Assembly::of(plan), Vec3::ZERO));
    Robot::dropped_on(task, 0, assembly, origin, layout.turn).arena
}

/// How the arena drops its robots: the effort each world is solved at, and the turn and side
/// they land at.
#[derive(SystemParam)]
struct DropOrders<'w> {
    effort: Res<'w, SolverEffort>,
    turn: Res<'w, DropTurn>,
    side: Res<'w, DropSide>,
}

fn respawn(
    mut started: MessageReader<GenerationStarted>,
    mut commands: Commands,
    population: Res<Current<Population>>,
    orders: DropOrders,
    mut pads: ResMut<Pads>,
    old: Query<Entity, With<Robot>>,
) {
    // Several requests in one frame: only the last generation is dropped.
    if started.read().count() == 0 {
        return;
    }
    for robot in &old {
        commands.entity(robot).despawn();
    }
    let plans = population.robots().iter().map(|r| &r.body_plan);
    let layout = Layout::turned(plans, *orders.turn, *orders.side);
    // The task the generation was made on (the settings are the next one's).
    let task = population.current().settings.task;
    for (slot, (assembly, origin)) in layout.robots.into_iter().enumerate() {
        let solver = orders.effort.solver(&assembly);
        let robot = Robot::dropped_on(task, slot, assembly, origin, layout.turn);
        spawn_robot(&mut commands, robot, solver);
    }
    *pads = Pads {
        spacing: layout.spacing,
        pads: layout.pads,
    };
}

/// Spawns `robot` as its own world (solved by `solver`) with its ground, segments, colliders
/// and joints, each segment where [`Robot::dropped`] puts it.
pub fn spawn_robot(commands: &mut Commands, robot: Robot, solver: Solver) -> Entity {
    let slot = robot.slot;
    let poses: Vec<Transform> = robot.assembly.segments.iter().map(|s| robot.dropped(s)).collect();
    let assembly = robot.assembly.clone();
    let arena = robot.arena.clone();
    // The robot first: observers of its parts (the window's meshes) look it up. It is its
    // own physics world, with its own ground.
    let entity = commands
        .spawn((
            Name::new(format!("Robot {}", slot + 1)),
            robot,
            physics::world(solver.parameters()),
            solver,
            Transform::default(),
        ))
        .id();
    commands.spawn((physics::ground(entity), ChildOf(entity)));
    terrain::spawn(commands, entity, &arena);
    let spawning = Spawning { robot: entity, slot };
    let segments: Vec<Entity> = (0..assembly.segments.len())
        .map(|index| spawn_segment(commands, spawning, &assembly.segments[index], index, poses[index]))
        .collect();
    spawn_joints(commands, spawning, &assembly, solver, &segments);
    entity
}

/// The robot whose parts are being spawned: its entity, and its slot in the generation.
#[derive(Clone, Copy)]
struct Spawning {
    robot: Entity,
    slot: usize,
}

impl Spawning {
    /// Its own physics world.
    fn world(self) -> RapierContextEntityLink {
        RapierContextEntityLink(self.robot)
    }

    /// Robots meet the ground and themselves, never each other.
    fn groups(self) -> CollisionGroups {
        let own = Group::from_bits_truncate(1 << self.slot);
        CollisionGroups::new(own, GROUND_GROUP | own)
    }
}

/// Segment `index` of robot `slot` (entity `robot`): a dynamic body with its blocks' exact
/// mass, the parts the window draws, and its merged collision boxes.
fn spawn_segment(
    commands: &mut Commands,
    at: Spawning,
    segment: &SegmentPlan,
    index: usize,
    pose: Transform,
) -> Entity {
    let body_origin = segment.origin();
    commands
        .spawn((
            Name::new(format!("Robot {} segment {index}", at.slot + 1)),
            Segment { index },
            PartOf(at.robot),
            at.world(),
            RigidBody::Dynamic,
            AdditionalMassProperties::MassProperties(MassProperties::from_rapier(physics::segment_mass(
                segment,
            ))),
            Sleeping::disabled(),
            Velocity::zero(),
            pose,
        ))
        .with_children(|parent| {
            spawn_parts(parent, segment, body_origin);
            spawn_colliders(parent, at, segment, body_origin);
        })
        .id()
}

/// The segment's block parts, as the window draws them; a hinge block's part carries its axis
/// and anchor.
fn spawn_parts(parent: &mut ChildSpawnerCommands, segment: &SegmentPlan, body_origin: Vec3) {
    for part in &segment.parts {
        let drawn = (
            BlockPart {
                block: part.block,
                kind: part.kind,
                half_extents: part.half_extents,
            },
            Transform::from_translation(part.centre - body_origin),
        );
        // In one bundle: the window dresses a part as soon as it is added.
        match part.hinge {
            Some(hinge) => {
                let anchor = hinge.block_centre - part.centre;
                parent.spawn((
                    drawn,
                    HingeHalf {
                        axis: hinge.axis,
                        anchor,
                    },
                ));
            }
            None => {
                parent.spawn(drawn);
            }
        }
    }
}

/// The segment's merged collision boxes, massless: the body's mass is its blocks'
/// (`segment_mass`).
fn spawn_colliders(
    parent: &mut ChildSpawnerCommands,
    at: Spawning,
    segment: &SegmentPlan,
    body_origin: Vec3,
) {
    let (world, groups) = (at.world(), at.groups());
    for b in segment.collision_boxes() {
        let h = b.half_extents;
        parent.spawn((
            Collider::cuboid(h.x, h.y, h.z),
            ColliderMassProperties::Density(0.0),
            Friction::coefficient(FRICTION),
            groups,
            world,
            Transform::from_translation(b.centre - body_origin),
        ));
    }
}

/// Each hinge is an entity under its moving segment. As impulse joints, it holds the
/// joint; as a multibody, the joints of its spanning tree are on their child segments
/// (`Assembly::linkages`), and only a joint that closes a loop stays an impulse joint.
fn spawn_joints(
    commands: &mut Commands,
    at: Spawning,
    assembly: &Assembly,
    solver: Solver,
    segments: &[Entity],
) {
    for (j, linkage) in assembly.joints.iter().zip(assembly.linkages()) {
        let link = solver.multibody && linkage != Linkage::ClosesLoop;
        let reversed = link && linkage == Linkage::Link { child_is_base: true };
        let joint = TypedJoint::GenericJoint(GenericJoint {
            raw: hinge_joint(assembly, j, solver.speculative, reversed),
        });
        let (first, second) = j.ends(reversed);
        let hinge = commands.spawn_empty().id();
        let held_by = if link { segments[second] } else { hinge };
        commands.entity(hinge).insert((
            Name::new(format!("Robot {} hinge {}", at.slot + 1, j.hinge)),
            Hinge {
                hinge: j.hinge,
                base: segments[j.base],
                moving: segments[j.moving],
                axis: j.axis,
                actuated: j.actuated(),
                joint: held_by,
                reversed,
            },
            at.world(),
            Transform::default(),
            ChildOf(segments[j.moving]),
        ));
        if link {
            let joint = MultibodyJoint::new(segments[first], joint);
            commands.entity(held_by).insert(joint);
        } else {
            commands
                .entity(hinge)
                .insert(ImpulseJoint::new(segments[first], joint));
        }
    }
}
