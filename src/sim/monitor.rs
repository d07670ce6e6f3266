//! What each robot does during a run, kept on the robot entity as its [`RobotMeasure`]: its
//! core block and centre of mass, how far it has travelled on the ground since the
//! oscillation began, how far each hinge has swung (and so whether one went past its stop),
//! and whether the solver blew it up (then it is frozen and flagged, and the run goes on).
//! The stepper checks and records it after every step, on the world's own Rapier bodies.

use super::SimSet;
use super::arena::Robot;
use super::assembly::Assembly;
use super::breed::GenerationStarted;
use super::clock::SETTLE_S;
use super::physics::{
    ABSURD_DISTANCE_M, ABSURD_SPEED_M_S, ABSURD_SPIN_RAD_S, ANCHOR_TOLERANCE_M, HINGE_LIMIT_RAD,
    STOP_TOLERANCE_RAD,
};
use super::solver::{
    OVERSTRAINED_ANCHOR_M, OVERSTRAINED_STOP_RAD, Pace, STRAINED_ANCHOR_M, STRAINED_STOP_RAD,
};
use bevy::prelude::*;
use bevy_rapier3d::rapier::dynamics::{RigidBody, RigidBodyHandle, RigidBodySet};
use bevy_rapier3d::rapier::math::Pose;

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
    /// Each hinge's angle after the last step, by hinge number (0 for a locked hinge).
    pub angle_rad: Vec<f32>,
    /// Widest a hinge came apart at its anchor (the two halves' anchor points), metres: how
    /// far the solver let a joint give way.
    pub widest_anchor_gap_m: f32,
    /// Widest a hinge's axis turned off line (the angle between its two segments' copies of
    /// it), radians: how far the solver let a joint bend the ways a hinge cannot.
    pub widest_axis_error_rad: f32,
    /// Set when any part's pose or velocity became non-finite or absurd, with the time.
    pub unstable_at_s: Option<f64>,
    /// The push arena's ball (SPEC 13): where it is, and how far it has gone since the
    /// oscillation began; None in the other arenas.
    pub ball: Option<BallMeasure>,
    /// Poses of the segments at the last healthy step, restored when the robot is frozen.
    last_good: Vec<Transform>,
}

/// Where the push arena's ball is and how far it has gone.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BallMeasure {
    pub centre: Vec3,
    /// Where it was when the oscillation began (t = 5 s).
    pub start: Option<Vec3>,
    /// Horizontal distance of its centre from `start`, metres (0 before 5 s).
    pub displacement_m: f32,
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
        let dropped: Vec<Transform> = a.segments.iter().map(|s| robot.dropped(s)).collect();
        let ball = robot.arena.ball.map(|b| BallMeasure {
            centre: Vec3::new(b.centre[0] as f32, b.centre[1] as f32, b.centre[2] as f32),
            ..default()
        });
        RobotMeasure {
            core: robot.origin,
            ball,
            centre_of_mass: centre_of_mass(robot, &dropped),
            angle_rad: vec![0.0; max_abs_angle.len()],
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
    app.add_systems(PreUpdate, reset.in_set(SimSet::Reset));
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

/// A body the solver has not blown up: its pose and velocity finite and within reason.
pub(super) fn healthy(body: &RigidBody) -> bool {
    let (pose, linvel, angvel) = (body.position(), body.linvel(), body.angvel());
    pose.translation.is_finite()
        && pose.rotation.is_finite()
        && linvel.is_finite()
        && angvel.is_finite()
        && pose.translation.abs().max_element() < ABSURD_DISTANCE_M
        && linvel.length() < ABSURD_SPEED_M_S
        && angvel.length() < ABSURD_SPIN_RAD_S
}

/// The robot's segments' poses, by segment index.
pub fn poses(bodies: &RigidBodySet, segments: &[RigidBodyHandle]) -> Vec<Transform> {
    segments
        .iter()
        .map(|&h| {
            bodies.get(h).map_or(Transform::IDENTITY, |b| {
                let pose = b.position();
                Transform::from_translation(pose.translation).with_rotation(pose.rotation)
            })
        })
        .collect()
}

impl RobotMeasure {
    /// The solver blew the robot up at `t`: its segments go back to their last healthy poses,
    /// at rest, and it is flagged; its world steps no more.
    pub(super) fn freeze(&mut self, bodies: &mut RigidBodySet, segments: &[RigidBodyHandle], t: f64) {
        self.unstable_at_s = Some(t);
        for (&h, pose) in segments.iter().zip(&self.last_good) {
            if let Some(body) = bodies.get_mut(h) {
                body.set_position(Pose::from_parts(pose.translation, pose.rotation), false);
                body.set_linvel(Vec3::ZERO, false);
                body.set_angvel(Vec3::ZERO, false);
            }
        }
    }

    /// What the robot did in the step that ended at `t`, its segments now at `poses`: where
    /// it is, how far it has come since the oscillation began, how far each hinge turned and
    /// how far apart each joint's anchors came; and how hard its joints were strained.
    pub(super) fn record(&mut self, robot: &Robot, poses: Vec<Transform>, t: f64) -> Strain {
        if poses.is_empty() {
            return Strain::default(); // an empty body plan
        }
        let com = centre_of_mass(robot, &poses);
        self.core = poses[0].translation;
        self.centre_of_mass = com;
        if t >= SETTLE_S {
            let start = *self.start.get_or_insert(com);
            self.displacement_m = (com - start).with_y(0.0).length();
        }
        let mut strain = Strain::default();
        for (j, held) in robot
            .assembly
            .joints
            .iter()
            .zip(joint_states(&robot.assembly, &poses))
        {
            if let Some(Some(max)) = self.max_abs_angle.get_mut(j.hinge) {
                *max = max.max(held.angle_rad.abs());
            }
            if let Some(now) = self.angle_rad.get_mut(j.hinge) {
                *now = held.angle_rad;
            }
            strain = strain.with(held);
        }
        self.widest_anchor_gap_m = self.widest_anchor_gap_m.max(strain.anchor_gap_m);
        self.widest_axis_error_rad = self.widest_axis_error_rad.max(strain.axis_error_rad);
        self.last_good = poses;
        strain
    }

    /// The ball is at `centre` after the step that ended at `t`.
    pub(super) fn record_ball(&mut self, centre: Vec3, t: f64) {
        let Some(ball) = &mut self.ball else {
            return;
        };
        ball.centre = centre;
        if t >= SETTLE_S {
            let start = *ball.start.get_or_insert(centre);
            ball.displacement_m = (centre - start).with_y(0.0).length();
        }
    }
}

/// Where one joint stands: its hinge angle, how far apart its two anchor points are, and
/// how far the two segments' copies of its axis point apart (a hinge turns about one axis
/// only; the solver holds the other two).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointState {
    pub angle_rad: f32,
    pub anchor_gap_m: f32,
    pub axis_error_rad: f32,
}

/// Each joint of `assembly` (in its order) with its segments at `poses`.
pub fn joint_states<'a>(
    assembly: &'a Assembly,
    poses: &'a [Transform],
) -> impl Iterator<Item = JointState> + 'a {
    assembly.joints.iter().map(move |j| {
        let at = |s: usize| poses[s].transform_point(j.anchor - assembly.segments[s].origin());
        let (base, moving) = (poses[j.base].rotation, poses[j.moving].rotation);
        JointState {
            angle_rad: hinge_angle(base, moving, j.axis),
            anchor_gap_m: at(j.base).distance(at(j.moving)),
            axis_error_rad: axis_error(base, moving, j.axis),
        }
    })
}

/// How far a robot's joints gave way at one step: its worst hinge past its stop (0 when all
/// are inside), its widest anchor gap.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Strain {
    pub stop_excess_rad: f32,
    pub anchor_gap_m: f32,
    pub axis_error_rad: f32,
}

impl Strain {
    /// The joints of `assembly` with its segments at `poses`.
    pub fn of(assembly: &Assembly, poses: &[Transform]) -> Strain {
        joint_states(assembly, poses).fold(Strain::default(), Strain::with)
    }

    /// This strain, or `joint`'s where it is worse.
    fn with(self, joint: JointState) -> Strain {
        Strain {
            stop_excess_rad: self.stop_excess_rad.max(joint.angle_rad.abs() - HINGE_LIMIT_RAD),
            anchor_gap_m: self.anchor_gap_m.max(joint.anchor_gap_m),
            axis_error_rad: self.axis_error_rad.max(joint.axis_error_rad),
        }
    }

    /// A step that went from `before` to this strain gave way: it left the joints
    /// overstrained ([`Pace::Doubled`]) and a hinge further past its stop, or an anchor
    /// further apart, than before by more than [`STRAINED_STOP_RAD`] or
    /// [`STRAINED_ANCHOR_M`]. A hinge resting past its stop does not count; one pushed on does.
    pub fn gave_way_from(self, before: Strain) -> bool {
        self.pace() == Pace::Doubled
            && (self.stop_excess_rad > before.stop_excess_rad + STRAINED_STOP_RAD
                || self.anchor_gap_m > before.anchor_gap_m + STRAINED_ANCHOR_M)
    }

    /// The pace a solver's escalation (`physics::Escalation`) answers this strain with.
    pub fn pace(self) -> Pace {
        let beyond = |rad: f32, m: f32| self.stop_excess_rad > rad || self.anchor_gap_m > m;
        if beyond(OVERSTRAINED_STOP_RAD, OVERSTRAINED_ANCHOR_M) {
            Pace::Doubled
        } else if beyond(STRAINED_STOP_RAD, STRAINED_ANCHOR_M) {
            Pace::Escalated
        } else {
            Pace::Base
        }
    }
}

/// The angle between the hinge axis (given in the base's frame) as the base and as the moving
/// segment carry it.
pub fn axis_error(base: Quat, moving: Quat, axis: Vec3) -> f32 {
    let carried = (base.inverse() * moving) * axis;
    axis.cross(carried).length().atan2(axis.dot(carried))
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_gave_way_when_it_pushed_a_joint_on_past_the_overstrained_mark() {
        let at = |stop_excess_rad, anchor_gap_m| Strain {
            stop_excess_rad,
            anchor_gap_m,
            axis_error_rad: 0.0,
        };
        let inside = at(0.0, 0.0);
        assert!(at(0.03, 0.0).gave_way_from(inside));
        assert!(at(0.0, 0.006).gave_way_from(inside));
        assert!(
            !at(0.02, 0.004).gave_way_from(inside),
            "strained, not overstrained"
        );
        assert!(
            !at(0.034, 0.0).gave_way_from(at(0.03, 0.0)),
            "resting past its stop"
        );
        assert!(at(0.045, 0.0).gave_way_from(at(0.03, 0.0)), "pushed on past it");
    }

    #[test]
    fn a_hinge_turned_about_its_axis_is_on_line_and_one_bent_off_it_is_not() {
        let axis = Vec3::Z;
        let base = Quat::from_rotation_y(0.7);
        let about_axis = base * Quat::from_rotation_z(0.9);
        assert!(axis_error(base, about_axis, axis) < 1e-6);
        assert!((hinge_angle(base, about_axis, axis) - 0.9).abs() < 1e-6);
        let bent = about_axis * Quat::from_rotation_x(0.05);
        assert!((axis_error(base, bent, axis) - 0.05).abs() < 1e-5);
    }
}
