//! The worlds stepped in blocks. Bevy's fixed loop only counts the steps that are due (one
//! per 1/60 s of the sim clock's virtual time); then each robot's world takes all of them in
//! one task on the compute pool: for every step the controller sets the servo targets, Rapier
//! steps, and the monitor checks and measures, all on the world's own Rapier data. The threads
//! wait for each other once a block, and bevy_rapier's sync and writeback and Bevy's transform
//! propagation run once a block, not once a step.

use super::SimSet;
use super::arena::{Hinge, Robot, RobotParts, Segment};
use super::clock::SimClock;
use super::controller::{HingeControl, TickLog};
use super::monitor::{self, RobotMeasure, Strain};
use super::physics::{Ground, PHYSICS_HZ, aimed_at, drive};
use super::solver::{ESCALATION_HOLD_STEPS, Pace, Solver};
use super::terrain::BallBody;
use crate::model::{
    BodyReading, HingeDrive, SETTLE_STEPS, STEPS_PER_TICK, SensingHinge, reported_tick, sense_and_tick,
};
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use bevy::tasks::ComputeTaskPool;
use bevy_rapier3d::prelude::*;
use bevy_rapier3d::rapier::dynamics::{
    CCDSolver, ImpulseJointHandle, ImpulseJointSet, IntegrationParameters, IslandManager,
    MultibodyJointHandle, MultibodyJointSet, RigidBodyHandle, RigidBodySet,
};
use bevy_rapier3d::rapier::geometry::{ColliderHandle, ColliderSet, DefaultBroadPhase, NarrowPhase};
use bevy_rapier3d::rapier::pipeline::PhysicsPipeline;
use std::collections::{HashMap, HashSet};
use std::ops::Range;

/// Physics steps a headless run takes per `App::update()` at most (the window takes what
/// each frame's fixed loop counts).
pub const HEADLESS_BLOCK_STEPS: u64 = 60;

/// Steps counted by the fixed loop and not yet taken.
#[derive(Resource, Debug, Default)]
pub struct PendingSteps(pub u64);

/// How many threads step the worlds; 1 steps them one after another on the schedule's own
/// thread.
#[derive(Resource, Clone, Copy, Debug, PartialEq, Eq)]
pub struct StepThreads(pub usize);

impl Default for StepThreads {
    fn default() -> Self {
        StepThreads(super::cores())
    }
}

/// A robot's Rapier handles, read once its bodies and joints are in its world: its segments'
/// bodies by segment index, its actuated hinges' joints, its ground's colliders (the plane
/// and the arena's) and the arena's ball.
#[derive(Component, Debug)]
pub struct Links {
    bodies: Vec<RigidBodyHandle>,
    drives: Vec<Drive>,
    grounds: Vec<ColliderHandle>,
    ball: Option<RigidBodyHandle>,
}

/// An actuated hinge as the controller drives it.
#[derive(Clone, Copy, Debug)]
struct Drive {
    hinge: usize,
    /// The joint runs from the moving segment to the base one: its target is negated.
    reversed: bool,
    joint: JointHandle,
    /// The segments it joins, base first.
    segments: [usize; 2],
}

/// Where a world stands with its solver's escalation: its pace, the step from which it goes
/// back to its base effort, how many steps it has taken at each escalated pace, and the
/// strain its last step ended under (what a redone step is measured against).
#[derive(Component, Clone, Copy, Debug, Default)]
pub struct Escalated {
    pace: Pace,
    until_step: u64,
    pub escalated_steps: u64,
    pub doubled_steps: u64,
    /// Steps taken again ([`Solver::redo`]).
    pub redone_steps: u64,
    last: Strain,
}

impl Escalated {
    /// Sets `parameters` to the passes and sweeps `solver` takes at step `step`; a solver
    /// without escalation keeps its own.
    pub fn set_pace(&mut self, solver: Solver, parameters: &mut IntegrationParameters, step: u64) {
        if solver.escalation.is_some() {
            solver.pace(parameters, self.pace_at(step));
        }
    }

    /// The pace of step `step`.
    fn pace_at(&mut self, step: u64) -> Pace {
        if step >= self.until_step {
            self.pace = Pace::Base;
        }
        match self.pace {
            Pace::Base => {}
            Pace::Escalated => self.escalated_steps += 1,
            Pace::Doubled => self.doubled_steps += 1,
        }
        self.pace
    }

    /// Step `step` ended under `strain`.
    pub fn strained(&mut self, step: u64, strain: Strain) {
        self.last = strain;
        let pace = strain.pace();
        if pace > Pace::Base {
            self.pace = self.pace.max(pace);
            self.until_step = step + 1 + ESCALATION_HOLD_STEPS;
        }
    }
}

#[derive(Clone, Copy, Debug)]
enum JointHandle {
    Impulse(ImpulseJointHandle),
    Multibody(MultibodyJointHandle),
}

pub(super) fn plugin(app: &mut App) {
    app.init_resource::<PendingSteps>()
        .init_resource::<StepThreads>()
        .add_systems(FixedUpdate, count_step)
        .configure_sets(PostUpdate, SimSet::Step.in_set(PhysicsSet::StepSimulation))
        .add_systems(PostUpdate, (link, step_worlds).chain().in_set(SimSet::Step));
}

fn count_step(mut pending: ResMut<PendingSteps>) {
    pending.0 += 1;
}

/// A robot as `link` reads it: its solver, its world's bodies and its parts.
type Unlinked = (
    Entity,
    &'static Robot,
    &'static Solver,
    &'static mut RapierRigidBodySet,
    Option<&'static RobotParts>,
);

/// The handles of the grounds and balls of every world, by its robot.
#[derive(SystemParam)]
struct WorldHandles<'w, 's> {
    grounds: Query<'w, 's, (&'static RapierContextEntityLink, &'static RapierColliderHandle), With<Ground>>,
    balls: Query<'w, 's, (&'static RapierContextEntityLink, &'static RapierRigidBodyHandle), With<BallBody>>,
}

impl WorldHandles<'_, '_> {
    fn grounds(&self) -> HashMap<Entity, Vec<ColliderHandle>> {
        let mut of: HashMap<Entity, Vec<ColliderHandle>> = HashMap::new();
        for (world, collider) in &self.grounds {
            of.entry(world.0).or_default().push(collider.0);
        }
        of
    }

    fn balls(&self) -> HashMap<Entity, RigidBodyHandle> {
        self.balls.iter().map(|(world, body)| (world.0, body.0)).collect()
    }
}

/// The handles of every robot whose bodies and joints bevy_rapier has just put in its world;
/// its bodies may spin fast if its solver says so.
fn link(
    mut robots: Query<Unlinked, Without<Links>>,
    segments: Query<(&Segment, &RapierRigidBodyHandle)>,
    hinges: Query<(&Hinge, &ChildOf)>,
    impulse: Query<&RapierImpulseJointHandle>,
    multibody: Query<&RapierMultibodyJointHandle>,
    handles: WorldHandles,
    mut commands: Commands,
) {
    // Every frame runs this; only a new drop has robots to link.
    if robots.is_empty() {
        return;
    }
    let (mut grounds_of, balls_of) = (handles.grounds(), handles.balls());
    for (entity, robot, solver, mut world_bodies, parts) in &mut robots {
        let Some(grounds) = grounds_of.remove(&entity) else {
            continue;
        };
        let ball = balls_of.get(&entity).copied();
        if robot.arena.ball.is_some() != ball.is_some() {
            continue;
        }
        let parts: Vec<Entity> = parts.map(|p| p.iter().collect()).unwrap_or_default();
        let mut bodies = vec![None; robot.assembly.segments.len()];
        for (segment, handle) in segments.iter_many(&parts) {
            bodies[segment.index] = Some(handle.0);
        }
        let drives: Option<Vec<Drive>> = hinges
            .iter()
            .filter(|(h, child_of)| h.actuated && parts.contains(&child_of.parent()))
            .map(|(h, _)| {
                let joint = match (impulse.get(h.joint), multibody.get(h.joint)) {
                    (Ok(j), _) => JointHandle::Impulse(j.0),
                    (_, Ok(j)) => JointHandle::Multibody(j.0),
                    _ => return None,
                };
                let j = robot.assembly.joints.iter().find(|j| j.hinge == h.hinge)?;
                Some(Drive {
                    hinge: h.hinge,
                    reversed: h.reversed,
                    joint,
                    segments: [j.base, j.moving],
                })
            })
            .collect();
        let bodies: Option<Vec<RigidBodyHandle>> = bodies.into_iter().collect();
        if let (Some(bodies), Some(mut drives)) = (bodies, drives) {
            drives.sort_by_key(|d| d.hinge);
            for &h in &bodies {
                if let Some(body) = world_bodies.bodies.get_mut(h) {
                    body.set_allow_fast_rotation(solver.fast_rotation);
                }
            }
            commands.entity(entity).insert((
                Links {
                    bodies,
                    drives,
                    grounds,
                    ball,
                },
                Escalated::default(),
            ));
        }
    }
}

/// A world's parts and its robot, as a task steps them.
type WorldItem<'a> = (
    Entity,
    Mut<'a, RapierContextSimulation>,
    Mut<'a, RapierContextColliders>,
    Mut<'a, RapierContextJoints>,
    Mut<'a, RapierRigidBodySet>,
    Mut<'a, SimulationToRenderTime>,
    &'a RapierConfiguration,
    &'a Robot,
    &'a Solver,
    &'a Links,
    Mut<'a, RobotMeasure>,
    Mut<'a, Escalated>,
    Option<Mut<'a, TickLog>>,
);

/// The steps due, every world in a task of its own, the costliest first (the worlds differ
/// in cost by 50x; started last, a big one would keep the other threads waiting at the end of
/// the block). No collision events and no hooks are asked for, so the worlds share nothing.
fn step_worlds(
    mut worlds: Query<WorldItem>,
    mut controls: Query<(&RapierContextEntityLink, &Hinge, &mut HingeControl)>,
    mut pending: ResMut<PendingSteps>,
    mut clock: ResMut<SimClock>,
    time: Res<Time>,
    threads: Res<StepThreads>,
) {
    let steps = clock.steps()..clock.steps() + std::mem::take(&mut pending.0);
    if steps.is_empty() {
        return;
    }
    let mut items: Vec<WorldItem> = worlds.iter_mut().collect();
    items.sort_by_key(|(_, _, colliders, joints, _, _, _, _, solver, ..)| {
        let rows =
            colliders.colliders.len() + joints.impulse_joints.len() + joints.multibody_joints.iter().count();
        std::cmp::Reverse(rows * solver.work())
    });
    let mut drives = robot_drives(&mut controls);
    let tasks: Vec<_> = items
        .into_iter()
        .map(|item| {
            let hinges = drives.remove(&item.0).unwrap_or_default();
            (item, hinges)
        })
        .collect();
    let time = &*time;
    clock.advance(steps.end - steps.start);
    if threads.0 <= 1 {
        for (item, hinges) in tasks {
            step_world(item, hinges, steps.clone(), time);
        }
        return;
    }
    ComputeTaskPool::get().scope(|scope| {
        for (item, hinges) in tasks {
            let steps = steps.clone();
            scope.spawn(async move { step_world(item, hinges, steps, time) });
        }
    });
}

/// Each robot's actuated hinges' controls, in hinge order (the order of `Links::drives`).
fn robot_drives<'a>(
    controls: &'a mut Query<(&RapierContextEntityLink, &Hinge, &mut HingeControl)>,
) -> HashMap<Entity, Vec<Mut<'a, HingeControl>>> {
    let mut by_robot: HashMap<Entity, Vec<(usize, Mut<HingeControl>)>> = HashMap::new();
    for (link, hinge, control) in controls.iter_mut().filter(|(_, h, _)| h.actuated) {
        by_robot.entry(link.0).or_default().push((hinge.hinge, control));
    }
    by_robot
        .into_iter()
        .map(|(robot, mut hinges)| {
            hinges.sort_by_key(|(h, _)| *h);
            (robot, hinges.into_iter().map(|(_, c)| c).collect())
        })
        .collect()
}

/// Steps `steps` (counted from the drop) of one robot's world: a frozen robot's world steps
/// no more, and one that blows up is frozen before the step (a bad value set from outside)
/// or after it (the solver's own).
fn step_world(item: WorldItem, mut controls: Vec<Mut<HingeControl>>, steps: Range<u64>, time: &Time) {
    let (
        _,
        mut world,
        mut colliders,
        mut joints,
        mut bodies,
        mut lag,
        config,
        robot,
        solver,
        links,
        mut m,
        mut e,
        mut log,
    ) = item;
    if !config.physics_pipeline_active || controls.len() != links.drives.len() {
        return;
    }
    for step in steps {
        let t = step as f64 / PHYSICS_HZ;
        if m.unstable() {
            return;
        }
        if !healthy(&bodies, links) {
            return m.freeze(&mut bodies.bodies, &links.bodies, t);
        }
        let body = Body {
            world: &world,
            colliders: &colliders,
            links,
            measure: &m,
        };
        match log.as_deref_mut() {
            Some(log) if is_tick(step) => log_tick(&body, log, &mut controls, step),
            _ => sense(&body, &mut controls, step),
        }
        drive_hinges(&mut joints, links, &mut controls, step);
        e.set_pace(*solver, &mut world.integration_parameters, step);
        let mut rapier = RapierWorld {
            simulation: &mut world,
            colliders: &mut colliders,
            joints: &mut joints,
            bodies: &mut bodies,
            lag: &mut lag,
            config,
            solver: *solver,
            time,
        };
        if rapier.step_held(robot, links, e.last) {
            e.redone_steps += 1;
        }
        let after = (step + 1) as f64 / PHYSICS_HZ;
        if !healthy(&bodies, links) {
            return m.freeze(&mut bodies.bodies, &links.bodies, after);
        }
        let strain = m.record(robot, monitor::poses(&bodies.bodies, &links.bodies), after);
        if let Some(ball) = links.ball.and_then(|h| bodies.bodies.get(h)) {
            m.record_ball(ball.translation(), after);
        }
        e.strained(step, strain);
    }
}

/// One robot's Rapier world as a step changes it, and how it is stepped.
struct RapierWorld<'a> {
    simulation: &'a mut RapierContextSimulation,
    colliders: &'a mut RapierContextColliders,
    joints: &'a mut RapierContextJoints,
    bodies: &'a mut RapierRigidBodySet,
    lag: &'a mut SimulationToRenderTime,
    config: &'a RapierConfiguration,
    solver: Solver,
    time: &'a Time,
}

/// What a step changes of a world, as it was before the step.
struct Snapshot {
    islands: IslandManager,
    broad_phase: DefaultBroadPhase,
    narrow_phase: NarrowPhase,
    ccd_solver: CCDSolver,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    bodies: RigidBodySet,
    lag: f32,
}

impl RapierWorld<'_> {
    /// One step from a world whose joints are under `before`; with [`Solver::redo`], taken
    /// again harder if a joint of `robot` gave way in it. Says whether it was.
    fn step_held(&mut self, robot: &Robot, links: &Links, before: Strain) -> bool {
        let snapshot = self.solver.redo.then(|| self.snapshot());
        self.step();
        let Some(snapshot) = snapshot else {
            return false;
        };
        let gave_way = healthy(self.bodies, links) && self.strain(robot, links).gave_way_from(before);
        if gave_way {
            self.redo(snapshot);
        }
        gave_way
    }

    fn step(&mut self) {
        self.simulation.step_simulation(
            self.colliders,
            self.joints,
            self.bodies,
            self.config.gravity,
            self.solver.timestep(),
            None,
            &(),
            self.time,
            self.lag,
            None,
        );
    }

    fn strain(&self, robot: &Robot, links: &Links) -> Strain {
        Strain::of(
            &robot.assembly,
            &monitor::poses(&self.bodies.bodies, &links.bodies),
        )
    }

    fn snapshot(&self) -> Snapshot {
        Snapshot {
            islands: self.simulation.islands.clone(),
            broad_phase: self.simulation.broad_phase.clone(),
            narrow_phase: self.simulation.narrow_phase.clone(),
            ccd_solver: self.simulation.ccd_solver.clone(),
            colliders: self.colliders.colliders.clone(),
            impulse_joints: self.joints.impulse_joints.clone(),
            multibody_joints: self.joints.multibody_joints.clone(),
            bodies: self.bodies.bodies.clone(),
            lag: self.lag.diff,
        }
    }

    /// Puts the world back as `before` and takes the step again with twice the passes and
    /// twice the sweeps ([`Solver::redo`]). The pipeline is a new one: its caches were of the
    /// step undone.
    fn redo(&mut self, before: Snapshot) {
        self.simulation.islands = before.islands;
        self.simulation.broad_phase = before.broad_phase;
        self.simulation.narrow_phase = before.narrow_phase;
        self.simulation.ccd_solver = before.ccd_solver;
        self.simulation.pipeline = PhysicsPipeline::new();
        self.colliders.colliders = before.colliders;
        self.joints.impulse_joints = before.impulse_joints;
        self.joints.multibody_joints = before.multibody_joints;
        self.bodies.bodies = before.bodies;
        self.lag.diff = before.lag;
        let parameters = self.simulation.integration_parameters;
        let harder = &mut self.simulation.integration_parameters;
        harder.num_solver_iterations *= 2;
        harder.num_internal_pgs_iterations *= 2;
        self.step();
        self.simulation.integration_parameters = parameters;
    }
}

/// What a robot's hinges read of their world before a tick: the state after the last step.
struct Body<'w> {
    world: &'w RapierContextSimulation,
    colliders: &'w RapierContextColliders,
    links: &'w Links,
    measure: &'w RobotMeasure,
}

impl Body<'_> {
    /// Each jointed actuated hinge's angle as the monitor measured it, signed as its targets,
    /// and whether either of its bodies touches the ground or the arena's (SPEC 12, 13).
    fn readings(&self) -> HashMap<usize, BodyReading> {
        let phase = &self.world.narrow_phase;
        let touching: HashSet<RigidBodyHandle> = self
            .links
            .grounds
            .iter()
            .flat_map(|&ground| phase.contact_pairs_with(ground))
            .filter(|pair| pair.has_any_active_contact())
            .flat_map(|pair| [pair.collider1, pair.collider2])
            .filter_map(|c| self.colliders.colliders.get(c).and_then(|c| c.parent()))
            .collect();
        let angles = &self.measure.angle_rad;
        self.links
            .drives
            .iter()
            .map(|d| {
                let reading = BodyReading {
                    angle_rad: f64::from(angles.get(d.hinge).copied().unwrap_or(0.0)),
                    touch: d
                        .segments
                        .iter()
                        .any(|&s| touching.contains(&self.links.bodies[s])),
                };
                (d.hinge, reading)
            })
            .collect()
    }
}

fn is_tick(step: u64) -> bool {
    step >= SETTLE_STEPS && (step - SETTLE_STEPS).is_multiple_of(STEPS_PER_TICK)
}

/// The Sensing tick due at `step`, if any (SPEC 12).
fn sense(body: &Body, controls: &mut [Mut<HingeControl>], step: u64) {
    let due = |c: &Mut<HingeControl>| c.drive.sensing().is_some_and(|s| s.due(step));
    if !controls.iter().any(due) {
        return;
    }
    let readings = body.readings();
    let drives = hinge_drives(body.links, controls);
    sense_and_tick(drives.into_iter(), step, |hinge, _: &SensingHinge| {
        readings[&hinge]
    });
}

/// The tick at `step` of every hinge, each one's record added to `log`.
fn log_tick(body: &Body, log: &mut TickLog, controls: &mut [Mut<HingeControl>], step: u64) {
    let readings = body.readings();
    let mut drives = hinge_drives(body.links, controls);
    let records = reported_tick(&mut drives, &log.wiring, step, |hinge| readings[&hinge]);
    for ((hinge, _), record) in drives.iter().zip(records) {
        log.hinges.entry(*hinge).or_default().push(record);
    }
    log.centre_of_mass.push(body.measure.centre_of_mass);
    log.ball.extend(body.measure.ball.map(|b| b.centre));
}

/// The robot's drives with their hinge numbers (`controls` are in `Links::drives` order).
fn hinge_drives<'c>(
    links: &Links,
    controls: &'c mut [Mut<HingeControl>],
) -> Vec<(usize, &'c mut HingeDrive)> {
    links
        .drives
        .iter()
        .map(|d| d.hinge)
        .zip(controls.iter_mut().map(|c| &mut c.drive))
        .collect()
}

fn healthy(bodies: &RapierRigidBodySet, links: &Links) -> bool {
    links
        .bodies
        .iter()
        .all(|&h| bodies.bodies.get(h).is_none_or(monitor::healthy))
}

/// Points each actuated hinge's servo at its controller's target for step `step`. An impulse
/// joint is touched only when its target moves: Rapier rebuilds the joints' solver layout
/// after any mutable access to one.
fn drive_hinges(
    joints: &mut RapierContextJoints,
    links: &Links,
    controls: &mut [Mut<HingeControl>],
    step: u64,
) {
    for (d, control) in links.drives.iter().zip(controls.iter_mut()) {
        let target = control.target(step);
        let target = if d.reversed { -target } else { target };
        match d.joint {
            JointHandle::Impulse(h) => {
                let aimed = joints.impulse_joints.get(h).map(|j| aimed_at(&j.data));
                if aimed.is_some_and(|now| now != Some(target))
                    && let Some(joint) = joints.impulse_joints.get_mut(h, false)
                {
                    drive(&mut joint.data, target);
                }
            }
            JointHandle::Multibody(h) => {
                if let Some(link) = joints
                    .multibody_joints
                    .get_mut(h)
                    .and_then(|(body, id)| body.link_mut(id))
                {
                    drive(&mut link.joint.data, target);
                }
            }
        }
    }
}
