//! Physics configuration (SPEC 5): every physical constant in one place, how each robot's
//! world is solved, and the joints and bodies it is built of. The robots never touch, so each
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
/// solver did not hold the joint together (docs/performance.md, "Solver effort").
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

/// How one robot's world is solved: solver passes of Gauss-Seidel sweeps each, its joints as
/// impulse joints or as a multibody (reduced coordinates, held exactly), whether joint
/// impulses carry over from one step to the next (warm start), how many Rapier steps make
/// one 1/60 s step, and three levers on how a hinge's stop is held (docs/performance.md, "Solver
/// effort"): speculative limits, the speed at which a hinge past its stop is brought back,
/// and whether a body may spin faster than Rapier's CCD cap. It is a component of the robot,
/// which the stepper reads.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct Solver {
    pub passes: usize,
    pub sweeps: usize,
    pub multibody: bool,
    pub warmstart: bool,
    pub substeps: usize,
    /// The limit row acts before the stop is reached, not once it is crossed.
    pub speculative: bool,
    /// Fastest a joint past its limit (or apart) is corrected, rad/s (m/s for anchors):
    /// Rapier's `normalized_max_corrective_velocity`, 3 by default.
    pub corrective_rad_s: u16,
    /// The bodies may turn more than pi/4 a step (Rapier caps it for CCD, off here).
    pub fast_rotation: bool,
    /// The passes and sweeps the world takes instead while its joints are strained.
    pub escalation: Option<Escalation>,
    /// A step in which the joints gave way (`Strain::gave_way_from`, in monitor.rs) is taken again from
    /// the world as it was before it, with twice the passes and twice the sweeps it was taken
    /// at: the one step in which a heavy segment carries its hinge past the stop, before any
    /// escalation can answer. It depends only on the world's state, as the escalation does.
    pub redo: bool,
}

/// More solving for a world whose joints were strained: from the step after a step that
/// left a hinge more than [`STRAINED_STOP_RAD`] past its stop or an anchor more than
/// [`STRAINED_ANCHOR_M`] apart, the world takes these passes and sweeps, and twice as many of
/// each beyond [`OVERSTRAINED_STOP_RAD`] or [`OVERSTRAINED_ANCHOR_M`], until
/// [`ESCALATION_HOLD_STEPS`] steps have passed without a strained one. It depends only on the
/// world's own state, so a run stays deterministic.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Escalation {
    pub passes: usize,
    pub sweeps: usize,
}

/// How hard a world is solved at a step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord)]
pub enum Pace {
    /// The solver's own passes and sweeps.
    #[default]
    Base,
    /// Its escalation's.
    Escalated,
    /// Twice its escalation's passes and sweeps.
    Doubled,
}

/// A fifth of the flag's tolerances ([`STOP_TOLERANCE_RAD`], [`ANCHOR_TOLERANCE_M`]), and half.
pub const STRAINED_STOP_RAD: f32 = 0.01;
pub const STRAINED_ANCHOR_M: f32 = 0.002;
pub const OVERSTRAINED_STOP_RAD: f32 = 0.025;
pub const OVERSTRAINED_ANCHOR_M: f32 = 0.005;
/// One second.
pub const ESCALATION_HOLD_STEPS: u64 = 60;

impl Solver {
    /// Rapier's own cap on the corrective speed.
    pub const RAPIER_CORRECTIVE_RAD_S: u16 = 3;

    pub const fn impulse(passes: usize, sweeps: usize) -> Solver {
        Solver {
            passes,
            sweeps,
            multibody: false,
            warmstart: false,
            substeps: 1,
            speculative: false,
            corrective_rad_s: Solver::RAPIER_CORRECTIVE_RAD_S,
            fast_rotation: false,
            escalation: None,
            redo: false,
        }
    }

    pub const fn multibody(passes: usize, sweeps: usize) -> Solver {
        Solver {
            multibody: true,
            ..Solver::impulse(passes, sweeps)
        }
    }

    /// The same, warm-starting its joints.
    pub const fn warm(self) -> Solver {
        Solver {
            warmstart: true,
            ..self
        }
    }

    /// The same, in `substeps` Rapier steps per 1/60 s.
    pub const fn substepped(self, substeps: usize) -> Solver {
        Solver { substeps, ..self }
    }

    /// The same with speculative limits.
    pub const fn speculative(self) -> Solver {
        Solver {
            speculative: true,
            ..self
        }
    }

    /// The same, correcting at up to `rad_s`.
    pub const fn correcting_at(self, rad_s: u16) -> Solver {
        Solver {
            corrective_rad_s: rad_s,
            ..self
        }
    }

    /// The same, its bodies free to spin fast.
    pub const fn spinning_fast(self) -> Solver {
        Solver {
            fast_rotation: true,
            ..self
        }
    }

    /// The same, escalating to `passes` x `sweeps` while its joints are strained.
    pub const fn escalating_to(self, passes: usize, sweeps: usize) -> Solver {
        Solver {
            escalation: Some(Escalation { passes, sweeps }),
            ..self
        }
    }

    /// The same, taking a step in which a joint gave way again, harder ([`Solver::redo`]).
    pub const fn redoing(self) -> Solver {
        Solver { redo: true, ..self }
    }

    /// The same with twice the passes, its escalation's too: a second opinion on a
    /// trajectory at about twice the cost (a search's odd drops).
    pub const fn twice(self) -> Solver {
        self.times(2, 1)
    }

    /// The same with twice the passes and twice the sweeps, its escalation's too: about four
    /// times the work, what confirms a search's leader.
    pub const fn fourfold(self) -> Solver {
        self.times(2, 2)
    }

    /// The same with `passes` times the passes and `sweeps` times the sweeps, at its base
    /// pace and its escalation's alike.
    const fn times(self, passes: usize, sweeps: usize) -> Solver {
        let escalation = match self.escalation {
            Some(e) => Some(Escalation {
                passes: passes * e.passes,
                sweeps: sweeps * e.sweeps,
            }),
            None => None,
        };
        Solver {
            passes: passes * self.passes,
            sweeps: sweeps * self.sweeps,
            escalation,
            ..self
        }
    }

    /// Sets `parameters` to the passes and sweeps this solver takes at `pace`.
    pub fn pace(self, parameters: &mut IntegrationParameters, pace: Pace) {
        let (passes, sweeps) = match (self.escalation, pace) {
            (None, _) | (_, Pace::Base) => (self.passes, self.sweeps),
            (Some(e), Pace::Escalated) => (e.passes, e.sweeps),
            (Some(e), Pace::Doubled) => (2 * e.passes, 2 * e.sweeps),
        };
        parameters.num_solver_iterations = passes.max(1);
        parameters.num_internal_pgs_iterations = sweeps.max(1);
    }

    /// Gauss-Seidel sweeps per 1/60 s step in all: what the solver's cost grows with.
    pub const fn work(self) -> usize {
        self.passes * self.sweeps * self.substeps
    }

    /// How the stepper steps a world of this solver.
    pub fn timestep(self) -> TimestepMode {
        TimestepMode::Fixed {
            dt: STEP_S as f32,
            substeps: self.substeps.max(1),
        }
    }

    pub fn parameters(self) -> IntegrationParameters {
        let mut parameters = IntegrationParameters {
            dt: STEP_S as f32,
            warmstart_joints: self.warmstart,
            normalized_max_corrective_velocity: f32::from(self.corrective_rad_s),
            // CCD moves a fast body back to its impact after the solve, joints ignored, so
            // joints come apart (docs/decisions.md, "Simulation decisions"). Nothing here needs it: the
            // only fixed collider is the ground, too thick to pass through in one step.
            max_ccd_substeps: 0,
            ..default()
        };
        self.pace(&mut parameters, Pace::Base);
        parameters
    }
}

/// How much solving each robot's world gets.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SolverEffort {
    /// What the robot needs ([`SolverEffort::needed`]); the bare-Rapier benchmark uses it too.
    #[default]
    ByRobot,
    /// The same for every robot, to compare candidates (`watchmaker effort`).
    Fixed(Solver),
}

impl SolverEffort {
    /// How `assembly`'s world is solved.
    pub fn solver(self, assembly: &Assembly) -> Solver {
        match self {
            SolverEffort::ByRobot => SolverEffort::needed(assembly),
            SolverEffort::Fixed(solver) => solver,
        }
    }

    /// Twice the effort for `assembly` ([`Solver::twice`]).
    pub fn twice(self, assembly: &Assembly) -> SolverEffort {
        SolverEffort::Fixed(self.solver(assembly).twice())
    }

    /// Four times the effort for `assembly` ([`Solver::fourfold`]).
    pub fn fourfold(self, assembly: &Assembly) -> SolverEffort {
        SolverEffort::Fixed(self.solver(assembly).fourfold())
    }

    /// The solver that keeps a robot's hinges within 0.05 rad of their stops and 1 cm of their
    /// anchors, as `watchmaker effort` and bred lineages measured it on robots that move and
    /// hit the ground (docs/performance.md, "Solver effort"): speculative limits, a corrective speed of
    /// [`HELD_CORRECTIVE_RAD_S`] and a step taken again where a joint gave way
    /// ([`Solver::redo`]) for every robot with joints; up to 40 joints, 12 passes of 12
    /// sweeps escalating to 16 x 16 (and 32 x 32) while the joints are strained, or, weighing
    /// [`HEAVY_ROBOT_KG`] or more, 24 x 24 escalating to 32 x 32 (and 64 x 64): heavy segments on
    /// few joints are what pass the stops, not the joint count; more than 40 joints, 16 x 16
    /// in four substeps. A robot without joints has only contacts to solve.
    pub fn needed(assembly: &Assembly) -> Solver {
        let held = |passes, sweeps| {
            Solver::impulse(passes, sweeps)
                .speculative()
                .correcting_at(HELD_CORRECTIVE_RAD_S)
                .redoing()
        };
        let heavy = assembly.mass_kg() >= HEAVY_ROBOT_KG;
        match assembly.joints.len() {
            0 => Solver::impulse(4, 1),
            1..=40 if heavy => held(24, 24).escalating_to(32, 32),
            1..=40 => held(12, 12).escalating_to(16, 16),
            _ => held(16, 16).substepped(4),
        }
    }
}

/// From this mass a robot of up to 40 joints gets the rule's heavy tier, a margin below the
/// lightest robot that 12 x 12 let pass its stops (docs/performance.md, "The heavy tier").
pub const HEAVY_ROBOT_KG: f32 = 3.0;

/// The rule's corrective speed: ten times Rapier's 3, at which a hinge past its stop under a
/// servo's full torque kept creeping further (docs/performance.md, "Solver effort").
pub const HELD_CORRECTIVE_RAD_S: u16 = 30;

/// The revolute joint of one hinge, in Rapier's own terms so the bare-Rapier benchmark builds
/// the very same joint: anchor at the hinge block's centre, limits +-pi/3, contacts off (the
/// two halves share the block and overlap as it bends), and a force-based motor, whose
/// stiffness and damping are N m/rad and N m s/rad as written and whose torque is clamped to
/// max_force, so a hinge applies at most its motors' torque. An unactuated hinge gets a pure
/// velocity damper.
/// `reversed` builds it from the moving segment to the base one (a multibody link whose
/// child is the base): its angle is then the negative of the hinge's. Its limits are
/// speculative when `solver`'s are.
pub fn hinge_joint(assembly: &Assembly, j: &Joint, solver: Solver, reversed: bool) -> RapierJoint {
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
    joint.speculative_limits = solver.speculative;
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
        .init_resource::<SolverEffort>()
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
