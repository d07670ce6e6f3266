//! Physics configuration (SPEC 5): every physical constant in one place, and the joints and
//! bodies a robot's world is built of (how it is solved is `solver.rs`). The robots never touch, so each
//! robot is its own Rapier world (a bevy_rapier context, with its own ground): each is
//! deterministic on its own, so a run does not depend on the thread count, and a blow-up in
//! one cannot reach the others. `stepper.rs` steps them.

use super::assembly::{Assembly, Joint, SegmentPlan};
use bevy::prelude::*;
use bevy_rapier3d::prelude::*;
use bevy_rapier3d::rapier::dynamics::{
    GenericJoint as RapierJoint, IntegrationParameters, MassProperties as RapierMassProperties,
    RevoluteJointBuilder as RapierRevolute,
};
use bevy_rapier3d::rapier::math::Pose;
use std::f32::consts::FRAC_PI_3;

/// The physics rate: the controllers are defined on its steps (`model/timing.rs`).
pub const PHYSICS_HZ: f64 = crate::model::PHYSICS_HZ;
pub const STEP_S: f64 = 1.0 / PHYSICS_HZ;

/// Physics steps in `seconds` of simulated time (at least one).
pub fn steps_in(seconds: f64) -> u64 {
    (seconds * PHYSICS_HZ).round().max(1.0) as u64
}
pub use super::assembly::MOTOR_TORQUE_NM;
/// Coulomb friction of every block and of the ground (Rapier averages the two).
pub const FRICTION: f32 = 0.8;
pub const GRAVITY_M_S2: f32 = 9.81;
/// Hinge travel either side of straight.
pub const HINGE_LIMIT_RAD: f32 = FRAC_PI_3;
/// A robot one of whose hinges passed its stop by more than this in a run is flagged: the
/// solver let the limit give way, and what the robot did is not to be trusted.
pub const STOP_TOLERANCE_RAD: f32 = 0.05;
/// Likewise a robot one of whose hinges came apart at its anchor by more than this: the
/// solver did not hold the joint together (docs/studies/solver-effort.md).
pub const ANCHOR_TOLERANCE_M: f32 = 0.01;
/// Servo gain of an actuated hinge. With Rapier's force-based motor model the servo torque is
/// `stiffness x error - damping x angular velocity`, clamped to the hinge's maximum torque:
/// a hinge at rest pushes with its full torque beyond 0.04 rad (2.3 deg) of error.
pub const MOTOR_STIFFNESS_NM_PER_RAD: f32 = 10.0;
/// With the stiffness, the servo aims at a speed of 20 rad/s per radian of error (a 50 ms time
/// constant), so it brakes before a stop instead of slamming into it: Rapier's limits only act
/// once crossed (docs/decisions.md, "Simulation decisions").
pub const MOTOR_DAMPING_NMS_PER_RAD: f32 = 0.5;
/// Viscous damping of a hinge no motor touches: it swings freely, losing a little energy.
pub const FREE_HINGE_DAMPING_NMS_PER_RAD: f32 = 0.002;
/// Gap between a robot's lowest point and the ground when it is dropped.
pub const DROP_HEIGHT_M: f32 = 0.01;
/// Half the side of the square ground slab.
pub const GROUND_HALF_SIDE_M: f32 = 100.0;
/// Half the ground slab's thickness: deeper than a block moves in a step below
/// [`ABSURD_SPEED_M_S`], so no block can pass through it (the worlds run without CCD).
pub const GROUND_HALF_THICKNESS_M: f32 = 1.0;
/// Free ground between the reach spheres of two neighbouring robots: room to crawl and fall.
pub const CLEARANCE_M: f32 = 1.0;
/// Beyond these a body is taken to have left the physics behind, and its robot is frozen.
pub const ABSURD_DISTANCE_M: f32 = 1_000.0;
pub const ABSURD_SPEED_M_S: f32 = 100.0;
pub const ABSURD_SPIN_RAD_S: f32 = 1_000.0;
/// Collision group of the ground; robot `k` uses group bit `k` (its world holds only it).
pub const GROUND_GROUP: Group = Group::GROUP_32;

/// The ground slab's top face is the plane y = 0.
#[derive(Component, Debug)]
pub struct Ground;

/// The revolute joint of one hinge, in Rapier's own terms so the bare-Rapier benchmark builds
/// the very same joint: anchor at the hinge block's centre, limits +-pi/3, contacts off (the
/// two halves share the block and overlap as it bends), and a force-based motor, whose
/// stiffness and damping are N m/rad and N m s/rad as written and whose torque is clamped to
/// max_force, so a hinge applies at most its motors' torque. An unactuated hinge gets a pure
/// velocity damper.
/// `reversed` builds it from the moving segment to the base one (a multibody link whose
/// child is the base): its angle is then the negative of the hinge's. Its limits are
/// `speculative` as the world's solver asks (`Solver::speculative`).
pub fn hinge_joint(assembly: &Assembly, j: &Joint, speculative: bool, reversed: bool) -> RapierJoint {
    let (first, second) = j.ends(reversed);
    let (first, second) = (&assembly.segments[first], &assembly.segments[second]);
    let revolute = RapierRevolute::new(j.axis)
        .local_anchor1(j.anchor - first.origin())
        .local_anchor2(j.anchor - second.origin())
        .limits([-HINGE_LIMIT_RAD, HINGE_LIMIT_RAD])
        .motor_model(MotorModel::ForceBased)
        .contacts_enabled(false);
    let revolute = if j.actuated() {
        revolute
            .motor_position(0.0, MOTOR_STIFFNESS_NM_PER_RAD, MOTOR_DAMPING_NMS_PER_RAD)
            .motor_max_force(j.max_torque_nm())
    } else {
        revolute.motor_velocity(0.0, FREE_HINGE_DAMPING_NMS_PER_RAD)
    };
    let mut joint: RapierJoint = revolute.build().into();
    joint.speculative_limits = speculative;
    joint
}

/// Where an actuated hinge's servo points now, radians.
pub fn aimed_at(joint: &RapierJoint) -> Option<f32> {
    joint.motor(JointAxis::AngX).map(|m| m.target_pos)
}

/// Points an actuated hinge's servo at `target` (radians); false when it already was.
pub fn drive(joint: &mut RapierJoint, target: f32) -> bool {
    if aimed_at(joint) == Some(target) {
        return false;
    }
    joint.set_motor_position(
        JointAxis::AngX,
        target,
        MOTOR_STIFFNESS_NM_PER_RAD,
        MOTOR_DAMPING_NMS_PER_RAD,
    );
    true
}

/// The exact mass, centre of mass and inertia of a segment's blocks (each a uniform cuboid
/// of its kind's mass) in the segment body's frame: its colliders, merged boxes, carry none.
pub fn segment_mass(segment: &SegmentPlan) -> RapierMassProperties {
    let origin = segment.origin();
    segment
        .parts
        .iter()
        .map(|p| {
            let h = p.half_extents;
            let density = p.mass_kg / (8.0 * h.x * h.y * h.z);
            RapierMassProperties::from_cuboid(density, h)
                .transform_by(&Pose::from_translation(p.centre - origin))
        })
        .sum()
}

/// What makes a robot entity its own Rapier world, with `parameters` for its solver.
pub fn world(parameters: IntegrationParameters) -> impl Bundle {
    let mut simulation = RapierContextSimulation::default();
    simulation.integration_parameters = parameters;
    (
        simulation,
        RapierConfiguration {
            gravity: Vec3::NEG_Y * GRAVITY_M_S2,
            ..RapierConfiguration::new(1.0)
        },
    )
}

/// The ground of one world: a slab whose top face is the plane y = 0.
pub fn ground(world: Entity) -> impl Bundle {
    (
        Name::new("Ground"),
        Ground,
        RigidBody::Fixed,
        Collider::cuboid(GROUND_HALF_SIDE_M, GROUND_HALF_THICKNESS_M, GROUND_HALF_SIDE_M),
        Friction::coefficient(FRICTION),
        CollisionGroups::new(GROUND_GROUP, Group::ALL),
        Transform::from_xyz(0.0, -GROUND_HALF_THICKNESS_M, 0.0),
        RapierContextEntityLink(world),
    )
}

pub(super) fn plugin(app: &mut App) {
    // bevy_rapier syncs and writes back once a frame, in PostUpdate; the stepper steps the
    // worlds in between, a block of steps each (`stepper.rs`).
    let sets = [PhysicsSet::SyncBackend, PhysicsSet::Writeback];
    app.insert_resource(Time::<Fixed>::from_hz(PHYSICS_HZ))
        .insert_resource(TimestepMode::Fixed {
            dt: STEP_S as f32,
            substeps: 1,
        })
        .add_plugins(
            RapierPhysicsPlugin::<NoUserData>::default()
                .with_custom_initialization(RapierContextInitialization::NoAutomaticRapierContext)
                .with_physics_sets_systems(sets.into_iter().collect()),
        );
}
