//! What each robot does during a run, kept on the robot entity as its [`RobotMeasure`]: its
//! core block and centre of mass, how far it has travelled on the ground since the
//! oscillation began, how far each hinge has swung (and so whether one went past its stop),
//! and whether the solver blew it up (then it is frozen and flagged, and the run goes on).

use super::SimSet;
use super::arena::{Frozen, Hinge, Robot, RobotParts, Segment};
use super::breed::GenerationStarted;
use super::oscillator::{SETTLE_S, SimClock};
use super::physics::{
    ABSURD_DISTANCE_M, ABSURD_SPEED_M_S, ABSURD_SPIN_RAD_S, ANCHOR_TOLERANCE_M, HINGE_LIMIT_RAD,
    STOP_TOLERANCE_RAD,
};
use bevy::prelude::*;
use bevy_rapier3d::prelude::*;

#[derive(Component, Clone, Debug, Default, PartialEq)]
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
    /// Widest a hinge came apart at its anchor (the two halves' anchor points), metres: how
    /// far the solver let a joint give way.
    pub widest_anchor_gap_m: f32,
    /// Set when any part's pose or velocity became non-finite or absurd, with the time.
    pub unstable_at_s: Option<f64>,
    /// Poses of the segments at the last healthy step, restored when the robot is frozen.
    last_good: Vec<Transform>,
}

impl RobotMeasure {
    pub fn unstable(&self) -> bool {
        self.unstable_at_s.is_some()
    }

    /// How far the worst hinge went past its stop (0 when none did), radians.
    pub fn worst_stop_excess_rad(&self) -> f32 {
        self.max_abs_angle
            .iter()
            .flatten()
            .fold(0.0, |worst, &a| worst.max(a - HINGE_LIMIT_RAD))
    }

    /// A hinge passed its stop by more than [`STOP_TOLERANCE_RAD`]: flagged, like an unstable
    /// robot.
    pub fn past_stops(&self) -> bool {
        self.worst_stop_excess_rad() > STOP_TOLERANCE_RAD
    }

    /// A hinge came apart at its anchor by more than [`ANCHOR_TOLERANCE_M`]: flagged too.
    pub fn joints_apart(&self) -> bool {
        self.widest_anchor_gap_m > ANCHOR_TOLERANCE_M
    }

    /// The solver let a joint give way (past its stop, or apart): what the robot did is not
    /// to be trusted.
    pub fn joints_gave_way(&self) -> bool {
        self.past_stops() || self.joints_apart()
    }

    /// Where a robot starts: at its drop, nothing moved yet.
    fn at_drop(robot: &Robot) -> RobotMeasure {
        let a = &robot.assembly;
        let mut max_abs_angle = vec![Some(0.0); a.joints.len() + a.locked_hinges.len()];
        for &h in &a.locked_hinges {
            max_abs_angle[h] = None;
        }
        let dropped: Vec<Transform> = a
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
}

/// The robots of the current generation with their measures, in slot order.
pub fn measured_robots(world: &mut World) -> Vec<(&Robot, &RobotMeasure)> {
    let mut query = world.query::<(&Robot, &RobotMeasure)>();
    let mut robots: Vec<_> = query.iter(world).collect();
    robots.sort_by_key(|(r, _)| r.slot);
    robots
}

/// The robot's centre of mass with its segments at `poses`.
fn centre_of_mass(robot: &Robot, poses: &[Transform]) -> Vec3 {
    let mut weighted = Vec3::ZERO;
    for (segment, pose) in robot.assembly.segments.iter().zip(poses) {
        for p in &segment.parts {
            weighted += pose.transform_point(p.centre - segment.origin()) * p.mass_kg;
        }
    }
    weighted / robot.assembly.mass_kg().max(f32::MIN_POSITIVE)
}

pub(super) fn plugin(app: &mut App) {
    app.add_systems(PreUpdate, reset.in_set(SimSet::Reset))
        // Before the step, so a bad velocity set from outside never reaches the solver; after
        // it, so a blow-up inside the solver is caught at once.
        .add_systems(FixedUpdate, freeze_unstable.in_set(SimSet::Guard))
        .add_systems(
            FixedUpdate,
            (freeze_unstable, measure).chain().in_set(SimSet::Measure),
        );
}

/// Every robot of a new drop starts its measures afresh; it runs after the arena's spawn,
/// whose robots it needs.
fn reset(
    mut started: MessageReader<GenerationStarted>,
    robots: Query<(Entity, &Robot)>,
    mut commands: Commands,
) {
    if started.read().count() == 0 {
        return;
    }
    for (entity, robot) in &robots {
        commands.entity(entity).insert(RobotMeasure::at_drop(robot));
    }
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
    clock: Res<SimClock>,
    mut robots: Query<(&RobotParts, &mut RobotMeasure)>,
    mut segments: Query<(&Segment, &mut Transform, &mut Velocity, &Children), Without<Frozen>>,
    hinges: Query<(), With<Hinge>>,
) {
    for (parts, mut m) in &mut robots {
        let sick = parts
            .iter()
            .any(|e| segments.get(e).is_ok_and(|(_, t, v, _)| !healthy(t, v)));
        if m.unstable() || !sick {
            continue;
        }
        m.unstable_at_s = Some(clock.seconds());
        for e in parts.iter() {
            let Ok((segment, mut t, mut v, children)) = segments.get_mut(e) else {
                continue;
            };
            *t = m.last_good[segment.index];
            *v = Velocity::zero();
            commands.entity(e).insert((RigidBody::Fixed, Frozen));
            for child in children.iter().filter(|&c| hinges.contains(c)) {
                commands.entity(child).insert(Frozen);
            }
        }
    }
}

fn measure(
    clock: Res<SimClock>,
    mut robots: Query<(&Robot, &RobotParts, &mut RobotMeasure)>,
    segments: Query<(&Segment, &Transform), Without<Frozen>>,
) {
    let t = clock.seconds();
    for (robot, parts, mut m) in &mut robots {
        let Some(poses) = poses(robot, parts, &segments) else {
            continue; // frozen, or not yet in the world
        };
        let com = centre_of_mass(robot, &poses);
        m.core = poses[0].translation;
        m.centre_of_mass = com;
        if t >= SETTLE_S {
            let start = *m.start.get_or_insert(com);
            m.displacement_m = (com - start).with_y(0.0).length();
        }
        let a = &robot.assembly;
        for j in &a.joints {
            let angle = hinge_angle(poses[j.base].rotation, poses[j.moving].rotation, j.axis).abs();
            if let Some(Some(max)) = m.max_abs_angle.get_mut(j.hinge) {
                *max = max.max(angle);
            }
            let at = |s: usize| poses[s].transform_point(j.anchor - a.segments[s].origin());
            m.widest_anchor_gap_m = m.widest_anchor_gap_m.max(at(j.base).distance(at(j.moving)));
        }
        m.last_good = poses;
    }
}

/// The segments' poses by segment index; None while any is frozen or missing.
fn poses(
    robot: &Robot,
    parts: &RobotParts,
    segments: &Query<(&Segment, &Transform), Without<Frozen>>,
) -> Option<Vec<Transform>> {
    let mut poses = vec![None; robot.assembly.segments.len()];
    for e in parts.iter() {
        let (segment, t) = segments.get(e).ok()?;
        *poses.get_mut(segment.index)? = Some(*t);
    }
    poses.into_iter().collect()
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
