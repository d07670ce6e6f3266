//! What each robot does during a run: its core block and centre of mass, how far it has
//! travelled on the ground since the oscillation began, how far each hinge has swung, and
//! whether the solver blew it up (then it is frozen and flagged, and the run goes on).

use super::SimSet;
use super::oscillator::{SETTLE_S, SimClock};
use super::world::{Arena, Frozen, SpawnedRobot};
use bevy::prelude::*;
use bevy_rapier3d::prelude::*;

/// Beyond these a body is taken to have left the physics behind.
pub const ABSURD_DISTANCE_M: f32 = 1_000.0;
pub const ABSURD_SPEED_M_S: f32 = 100.0;
pub const ABSURD_SPIN_RAD_S: f32 = 1_000.0;

#[derive(Clone, Debug, Default, PartialEq)]
pub struct RobotMeasure {
    /// World centre of block 0, the zygote's block.
    pub core: Vec3,
    pub centre_of_mass: Vec3,
    /// Centre of mass when the oscillation began (t = 5 s).
    pub start: Option<Vec3>,
    /// Horizontal distance of the centre of mass from `start`, metres (0 before 5 s).
    pub displacement_m: f32,
    /// Largest |angle| each hinge reached, by hinge number; None for a locked hinge.
    pub max_abs_angle: Vec<Option<f32>>,
    /// Set when any part's pose or velocity became non-finite or absurd, with the time.
    pub unstable_at_s: Option<f64>,
    /// Poses of the segments at the last healthy step, restored when the robot is frozen.
    last_good: Vec<Transform>,
}

impl RobotMeasure {
    pub fn unstable(&self) -> bool {
        self.unstable_at_s.is_some()
    }
}

/// Per robot, in slot order; reset whenever a generation is spawned.
#[derive(Resource, Debug, Default)]
pub struct Measurements {
    pub robots: Vec<RobotMeasure>,
}

impl Measurements {
    pub(super) fn reset(&mut self, arena: &Arena) {
        self.robots = arena.robots.iter().map(initial_measure).collect();
    }
}

fn initial_measure(robot: &SpawnedRobot) -> RobotMeasure {
    let hinges = robot.assembly.joints.len() + robot.assembly.locked_hinges.len();
    let mut max_abs_angle = vec![Some(0.0); hinges];
    for &h in &robot.assembly.locked_hinges {
        max_abs_angle[h] = None;
    }
    let dropped: Vec<Transform> = robot
        .assembly
        .segments
        .iter()
        .map(|s| Transform::from_translation(robot.origin + s.origin()))
        .collect();
    RobotMeasure {
        core: robot.origin,
        centre_of_mass: centre_of_mass(robot, &dropped),
        max_abs_angle,
        last_good: dropped,
        ..default()
    }
}

/// The robot's centre of mass with its segments at `poses`.
fn centre_of_mass(robot: &SpawnedRobot, poses: &[Transform]) -> Vec3 {
    let mut weighted = Vec3::ZERO;
    for (segment, pose) in robot.assembly.segments.iter().zip(poses) {
        for p in &segment.parts {
            weighted += pose.transform_point(p.centre - segment.origin()) * p.mass_kg;
        }
    }
    weighted / robot.assembly.mass_kg().max(f32::MIN_POSITIVE)
}

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<Measurements>()
        // Before the step, so a bad velocity set from outside never reaches the solver; after
        // it, so a blow-up inside the solver is caught at once.
        .add_systems(FixedUpdate, freeze_unstable.in_set(SimSet::Guard))
        .add_systems(
            FixedUpdate,
            (freeze_unstable, measure).chain().in_set(SimSet::Measure),
        );
}

fn healthy(t: &Transform, v: &Velocity) -> bool {
    t.translation.is_finite()
        && t.rotation.is_finite()
        && v.linear.is_finite()
        && v.angular.is_finite()
        && t.translation.abs().max_element() < ABSURD_DISTANCE_M
        && v.linear.length() < ABSURD_SPEED_M_S
        && v.angular.length() < ABSURD_SPIN_RAD_S
}

fn freeze_unstable(
    mut commands: Commands,
    arena: Res<Arena>,
    clock: Res<SimClock>,
    mut measurements: ResMut<Measurements>,
    mut bodies: Query<(&mut Transform, &mut Velocity), Without<Frozen>>,
) {
    for (robot, m) in arena.robots.iter().zip(&mut measurements.robots) {
        if m.unstable() {
            continue;
        }
        let sick = robot
            .segments
            .iter()
            .any(|&e| bodies.get(e).is_ok_and(|(t, v)| !healthy(t, v)));
        if !sick {
            continue;
        }
        m.unstable_at_s = Some(clock.seconds());
        for (&e, good) in robot.segments.iter().zip(&m.last_good) {
            if let Ok((mut t, mut v)) = bodies.get_mut(e) {
                *t = *good;
                *v = Velocity::zero();
            }
            commands.entity(e).insert((RigidBody::Fixed, Frozen));
        }
        for &j in &robot.joints {
            commands.entity(j).insert(Frozen);
        }
    }
}

fn measure(
    arena: Res<Arena>,
    clock: Res<SimClock>,
    mut measurements: ResMut<Measurements>,
    bodies: Query<&Transform, Without<Frozen>>,
) {
    let t = clock.seconds();
    for (robot, m) in arena.robots.iter().zip(&mut measurements.robots) {
        let Ok(poses) = robot
            .segments
            .iter()
            .map(|&e| bodies.get(e).copied())
            .collect::<Result<Vec<_>, _>>()
        else {
            continue; // frozen, or not yet in the world
        };
        let Some(core) = poses.first() else {
            continue; // an empty body plan
        };
        m.core = core.translation;
        m.centre_of_mass = centre_of_mass(robot, &poses);
        if t >= SETTLE_S {
            let start = *m.start.get_or_insert(m.centre_of_mass);
            m.displacement_m = (m.centre_of_mass - start).with_y(0.0).length();
        }
        for j in &robot.assembly.joints {
            let angle = hinge_angle(poses[j.base].rotation, poses[j.moving].rotation, j.axis).abs();
            if let Some(Some(max)) = m.max_abs_angle.get_mut(j.hinge) {
                *max = max.max(angle);
            }
        }
        m.last_good = poses;
    }
}

/// Rotation of the moving segment relative to the base one about the hinge axis (given in the
/// base's frame), in (-pi, pi]: the same angle Rapier's revolute joint limits and drives.
pub fn hinge_angle(base: Quat, moving: Quat, axis: Vec3) -> f32 {
    let q = base.inverse() * moving;
    let twist = 2.0 * q.xyz().dot(axis).atan2(q.w);
    // atan2 gives (-2pi, 2pi] here; bring it back to one turn.
    if twist > std::f32::consts::PI {
        twist - std::f32::consts::TAU
    } else if twist <= -std::f32::consts::PI {
        twist + std::f32::consts::TAU
    } else {
        twist
    }
}
