//! The simulation on `MinimalPlugins`: assembly of hand-built body plans, the controller,
//! the arena and the unstable-robot guard, asserted on the world after real physics steps.

use bevy::prelude::*;
use bevy_rapier3d::prelude::*;
use std::f32::consts::FRAC_PI_3;
use watchmaker::breeding::{Population, Settings};
use watchmaker::files::saved_genomes::saved_genome;
use watchmaker::model::{
    Block, BlockKind, BodyPlan, Controller, DevParams, Genotype, GrnGenome, Individual, Senses, Voxel,
    seeded_rng, targets,
};
use watchmaker::sim::arena::{DropSide, DropTurn, Hinge, PartOf, Robot, Segment};
use watchmaker::sim::assembly::Assembly;
use watchmaker::sim::breed::{Breed, Current};
use watchmaker::sim::clock::SimClock;
use watchmaker::sim::controller::HingeControl;
use watchmaker::sim::monitor::{RobotMeasure, hinge_angle, measured_robots};
use watchmaker::sim::physics::MOTOR_TORQUE_NM;
use watchmaker::sim::solver::{Solver, SolverEffort};
use watchmaker::sim::stepper::Escalated;
use watchmaker::sim::{headless_app, run_steps};

const SETTLED: u64 = 300; // 5 s
const RUN: u64 = 660; // 11 s

fn v(x: i32, y: i32, z: i32) -> Voxel {
    Voxel::new(x, y, z)
}

fn noop(x: i32, y: i32, z: i32) -> Block {
    Block::new(v(x, y, z), BlockKind::Noop)
}

fn motor(x: i32, y: i32, z: i32) -> Block {
    Block::new(v(x, y, z), BlockKind::Motor)
}

fn hinge(pos: Voxel, axis: Voxel, forward: Voxel) -> Block {
    Block {
        axis: Some(axis),
        forward: Some(forward),
        ..Block::new(pos, BlockKind::Hinge)
    }
}

/// An app whose generation is these body plans (the genomes are placeholders).
fn app_with(plans: Vec<BodyPlan>) -> App {
    app_solved_by(plans, SolverEffort::Rule)
}

fn app_solved_by(plans: Vec<BodyPlan>, effort: SolverEffort) -> App {
    let settings = Settings::default();
    let robots = plans
        .into_iter()
        .map(|body_plan| Individual {
            body_plan,
            ..Individual::grow(
                Genotype::Grn(GrnGenome::random(&mut seeded_rng(0))),
                DevParams::default(),
            )
        })
        .collect();
    let mut app = headless_app(Population::from_individuals(settings, robots));
    app.insert_resource(effort);
    app.update();
    app
}

fn generation_zero(seed: u64) -> App {
    let mut app = headless_app(Population::random(Settings {
        seed,
        ..Settings::default()
    }));
    app.update();
    app
}

fn count<C: Component>(app: &mut App) -> usize {
    app.world_mut().query::<&C>().iter(app.world()).count()
}

/// Each robot's measures, in slot order.
fn measures(app: &mut App) -> Vec<RobotMeasure> {
    measured_robots(app.world_mut())
        .into_iter()
        .map(|(_, m)| m.clone())
        .collect()
}

/// One spawned robot as the tests look at it.
struct Spawned {
    assembly: Assembly,
    origin: Vec3,
    /// Rigid bodies by segment index.
    segments: Vec<Entity>,
}

/// Every spawned robot, in slot order.
fn spawned(app: &mut App) -> Vec<Spawned> {
    let world = app.world_mut();
    let mut robots: Vec<(usize, Entity, Spawned)> = world
        .query::<(Entity, &Robot)>()
        .iter(world)
        .map(|(e, r)| {
            let s = Spawned {
                assembly: r.assembly.clone(),
                origin: r.origin,
                segments: vec![Entity::PLACEHOLDER; r.assembly.segments.len()],
            };
            (r.slot, e, s)
        })
        .collect();
    robots.sort_by_key(|r| r.0);
    let parts: Vec<(Entity, usize, Entity)> = world
        .query::<(Entity, &Segment, &PartOf)>()
        .iter(world)
        .map(|(e, s, p)| (e, s.index, p.0))
        .collect();
    for (e, index, robot) in parts {
        let r = robots.iter_mut().find(|r| r.1 == robot).unwrap();
        r.2.segments[index] = e;
    }
    robots.into_iter().map(|r| r.2).collect()
}

/// The slot of the robot a segment belongs to.
fn slot_of(world: &World, segment: Entity) -> usize {
    let robot = world.get::<PartOf>(segment).unwrap().0;
    world.get::<Robot>(robot).unwrap().slot
}

/// Every hinge's current angle, by (slot, hinge number).
fn angles(app: &mut App) -> Vec<((usize, usize), f32)> {
    let world = app.world_mut();
    let hinges: Vec<(usize, usize, Entity, Entity, Vec3)> = world
        .query::<&Hinge>()
        .iter(world)
        .map(|h| (slot_of(world, h.moving), h.hinge, h.base, h.moving, h.axis))
        .collect();
    hinges
        .into_iter()
        .map(|(slot, n, base, moving, axis)| {
            let rot = |e| world.get::<Transform>(e).unwrap().rotation;
            ((slot, n), hinge_angle(rot(base), rot(moving), axis))
        })
        .collect()
}

fn angle_of(app: &mut App, slot: usize, n: usize) -> f32 {
    angles(app).into_iter().find(|(k, _)| *k == (slot, n)).unwrap().1
}

/// N N H M N along +x, the hinge turning about +y.
fn line_with_one_hinge() -> BodyPlan {
    BodyPlan {
        blocks: vec![
            noop(0, 0, 0),
            noop(1, 0, 0),
            hinge(v(2, 0, 0), v(0, 1, 0), v(1, 0, 0)),
            motor(3, 0, 0),
            noop(4, 0, 0),
        ],
    }
}

#[test]
fn the_rule_weighs_the_body_not_only_its_joints() {
    let light = line_with_one_hinge();
    let mut heavy = line_with_one_hinge();
    // 75 noop blocks more, 3 kg, beyond the motor: still one joint.
    heavy.blocks.extend((5..80).map(|x| noop(x, 0, 0)));
    let held = |passes, sweeps| {
        Solver::impulse(passes, sweeps)
            .speculative()
            .correcting_at(watchmaker::sim::solver::HELD_CORRECTIVE_RAD_S)
            .redoing()
    };
    let rule = |plan: &BodyPlan| Solver::by_rule(&Assembly::of(plan));
    assert_eq!(Assembly::of(&heavy).joints.len(), 1);
    assert!(Assembly::of(&heavy).mass_kg() >= watchmaker::sim::solver::HEAVY_ROBOT_KG);
    assert_eq!(rule(&light), held(12, 12).escalating_to(16, 16));
    assert_eq!(rule(&heavy), held(24, 24).escalating_to(32, 32));
}

/// A core, a hinge about +y and its motor: the arm swings in the ground plane, so gravity
/// puts no load on the hinge.
fn free_arm() -> BodyPlan {
    BodyPlan {
        blocks: vec![
            noop(-1, 0, 0),
            hinge(v(0, 0, 0), v(0, 1, 0), v(1, 0, 0)),
            motor(1, 0, 0),
        ],
    }
}

#[test]
fn a_line_with_one_hinge_is_two_bodies_and_one_joint() {
    let mut app = app_with(vec![line_with_one_hinge()]);
    app.update();
    assert_eq!(count::<Segment>(&mut app), 2);
    assert_eq!(count::<ImpulseJoint>(&mut app), 1);
    assert_eq!(
        count::<RapierImpulseJointHandle>(&mut app),
        1,
        "the joint reached Rapier"
    );
    let a = &spawned(&mut app)[0].assembly;
    assert!(a.locked_hinges.is_empty());
    assert_eq!(a.segments[0].parts.len(), 3, "two noops and the base half");
    assert_eq!(
        a.segments[1].parts.len(),
        3,
        "the moving half, the motor and a noop"
    );
}

#[test]
fn a_ring_closing_around_a_hinge_locks_it_into_one_body() {
    // H's moving half touches M, M touches N(1,0,1), which touches the core N(0,0,1), which
    // touches H's side: the loop welds both halves into one body.
    let ring = BodyPlan {
        blocks: vec![
            noop(0, 0, 1),
            hinge(v(0, 0, 0), v(0, 1, 0), v(1, 0, 0)),
            motor(1, 0, 0),
            noop(1, 0, 1),
        ],
    };
    let mut app = app_with(vec![ring]);
    app.update();
    assert_eq!(count::<Segment>(&mut app), 1);
    assert_eq!(count::<ImpulseJoint>(&mut app), 0);
    assert_eq!(spawned(&mut app)[0].assembly.locked_hinges, vec![0]);
    let m = &measures(&mut app)[0];
    assert_eq!(
        m.max_abs_angle,
        vec![None],
        "a locked hinge has no angle to report"
    );
}

/// Two hinges side by side between the same two segments (noops -x, motors +x), about +y
/// and `second_axis`.
fn two_hinges_between_two_segments(second_axis: Voxel) -> BodyPlan {
    BodyPlan {
        blocks: vec![
            noop(-1, 0, 0),
            noop(-1, 0, 1),
            hinge(v(0, 0, 0), v(0, 0, 1), v(1, 0, 0)),
            hinge(v(0, 0, 1), second_axis, v(1, 0, 0)),
            motor(1, 0, 0),
            motor(1, 0, 1),
        ],
    }
}

#[test]
fn hinges_whose_loop_cannot_turn_are_locked_and_a_loop_on_one_axis_turns() {
    let crossed = Assembly::of(&two_hinges_between_two_segments(v(0, 1, 0)));
    assert_eq!((crossed.segments.len(), crossed.joints.len()), (1, 0));
    assert_eq!(crossed.locked_hinges, vec![0, 1]);
    let one_axis = Assembly::of(&two_hinges_between_two_segments(v(0, 0, 1)));
    assert_eq!((one_axis.segments.len(), one_axis.joints.len()), (2, 2));
    assert!(one_axis.locked_hinges.is_empty());
    let mut app = app_with(vec![two_hinges_between_two_segments(v(0, 0, 1))]);
    run_steps(&mut app, RUN);
    let m = &measures(&mut app)[0];
    assert!(
        m.max_abs_angle.iter().flatten().all(|&a| a > 0.8 * FRAC_PI_3),
        "{m:?}"
    );
    assert!(!m.joints_gave_way(), "{m:?}");
}

/// The free arm with its core on the moving side: as a multibody, its one joint is built
/// from the moving segment to the base one.
fn free_arm_from_its_motor() -> BodyPlan {
    BodyPlan {
        blocks: vec![
            motor(1, 0, 0),
            hinge(v(0, 0, 0), v(0, 1, 0), v(1, 0, 0)),
            noop(-1, 0, 0),
        ],
    }
}

#[test]
fn a_multibody_is_driven_like_impulse_joints_and_never_comes_apart() {
    let plans = || vec![free_arm(), free_arm_from_its_motor()];
    let mut impulse = app_with(plans());
    let mut multibody = app_solved_by(plans(), SolverEffort::Fixed(Solver::multibody(4, 1)));
    run_steps(&mut multibody, 1);
    assert_eq!(count::<MultibodyJoint>(&mut multibody), 2);
    assert_eq!(
        count::<RapierMultibodyJointHandle>(&mut multibody),
        2,
        "in Rapier"
    );
    assert_eq!(count::<ImpulseJoint>(&mut multibody), 0);
    run_steps(&mut impulse, 1);
    let mut lowest = [[0.0f32; 2]; 2];
    while impulse.world().resource::<SimClock>().steps() < SETTLED + 180 {
        for (low, app) in lowest.iter_mut().zip([&mut impulse, &mut multibody]) {
            app.update();
            for (slot, low) in low.iter_mut().enumerate() {
                *low = low.min(angle_of(app, slot, 0));
            }
        }
    }
    assert!(
        lowest.iter().flatten().all(|&low| low <= -0.8 * FRAC_PI_3),
        "impulse, then multibody: {lowest:?}"
    );
    for m in measures(&mut multibody) {
        assert!(m.widest_anchor_gap_m < 1e-4, "{m:?}");
    }
}

#[test]
fn a_hinge_touching_two_motors_gets_twice_the_torque() {
    let two_motors = BodyPlan {
        blocks: vec![
            noop(-1, 0, 0),
            hinge(v(0, 0, 0), v(0, 1, 0), v(1, 0, 0)),
            motor(1, 0, 0),
            motor(0, 0, 1),
        ],
    };
    let mut app = app_with(vec![two_motors, free_arm()]);
    app.update();
    let world = app.world_mut();
    let mut limits: Vec<(usize, f32)> = world
        .query::<(&Hinge, &ImpulseJoint)>()
        .iter(world)
        .map(|(h, j)| {
            let motor = j.data.as_ref().motor(JointAxis::AngX).unwrap();
            (slot_of(world, h.moving), motor.max_force)
        })
        .collect();
    limits.sort_by_key(|l| l.0);
    assert_eq!(limits, vec![(0, 2.0 * MOTOR_TORQUE_NM), (1, MOTOR_TORQUE_NM)]);
}

#[test]
fn a_free_hinge_holds_straight_then_swings_to_both_limits() {
    let mut app = app_with(vec![free_arm()]);
    let mut settle_max = 0.0f32;
    while app.world().resource::<SimClock>().steps() < SETTLED {
        app.update();
        settle_max = settle_max.max(angle_of(&mut app, 0, 0).abs());
    }
    assert!(
        settle_max < 0.05,
        "held at 0 while settling, swung {settle_max} rad"
    );
    let mut low = 0.0f32;
    while app.world().resource::<SimClock>().steps() < SETTLED + 180 {
        app.update();
        low = low.min(angle_of(&mut app, 0, 0));
    }
    assert!(low <= -0.8 * FRAC_PI_3, "first half-cycle reached {low} rad");
    let mut high = 0.0f32;
    while app.world().resource::<SimClock>().steps() < SETTLED + 360 {
        app.update();
        high = high.max(angle_of(&mut app, 0, 0));
    }
    assert!(high >= 0.8 * FRAC_PI_3, "second half-cycle reached {high} rad");
}

/// Three hinges about +y in a line, each beside its motor: hinge 2 is inverted (SPEC 6).
fn line_of_three_hinges() -> BodyPlan {
    let y = v(0, 1, 0);
    let x = v(1, 0, 0);
    BodyPlan {
        blocks: vec![
            noop(0, 0, 0),
            hinge(v(1, 0, 0), y, x),
            motor(2, 0, 0),
            hinge(v(3, 0, 0), y, x),
            motor(4, 0, 0),
            hinge(v(5, 0, 0), y, x),
            motor(6, 0, 0),
        ],
    }
}

/// Rapier solves the joints of one colour (joints that share no body) four to a SIMD lane;
/// as published only colours of 64 joints or more, and never a joint with a motor, so no
/// robot's hinges used the lanes (vendor/rapier3d.patch lets them). In a line of three
/// hinges the outer two share a colour and are solved together, the middle one alone: all
/// three follow their servos to their stops and hold them.
#[test]
fn hinges_solved_together_in_simd_lanes_follow_their_servos_as_one_solved_alone() {
    let mut app = app_with(vec![line_of_three_hinges()]);
    run_steps(&mut app, RUN);
    let m = measures(&mut app).remove(0);
    assert_eq!(m.max_abs_angle.len(), 3);
    for (n, a) in m.max_abs_angle.iter().enumerate() {
        let a = a.expect("no hinge of the line is locked");
        assert!(a >= 0.9 * FRAC_PI_3, "hinge {n} swung only to {a} rad");
        assert!(a <= FRAC_PI_3 + 0.02, "hinge {n} passed its stop: {a} rad");
    }
    assert!(m.widest_anchor_gap_m < 0.001, "{} m apart", m.widest_anchor_gap_m);
}

#[test]
fn every_third_hinge_moves_opposite_to_the_others() {
    let mut app = app_with(vec![line_of_three_hinges()]);
    run_steps(&mut app, SETTLED + 170);
    let (a0, a1, a2) = (
        angle_of(&mut app, 0, 0),
        angle_of(&mut app, 0, 1),
        angle_of(&mut app, 0, 2),
    );
    assert!(
        a0 < -0.5 && a1 < -0.5,
        "normal hinges go negative first: {a0}, {a1}"
    );
    assert!(a2 > 0.5, "the inverted hinge goes positive: {a2}");
}

#[test]
fn generation_zero_stays_within_limits_above_ground_and_apart() {
    let mut app = generation_zero(1);
    let mut lowest = f32::INFINITY;
    let mut closest = f32::INFINITY;
    let mut settling_swing = 0.0f32;
    let mut widest_gap = 0.0f32;
    while app.world().resource::<SimClock>().steps() < RUN {
        app.update();
        if app.world().resource::<SimClock>().steps() <= SETTLED {
            for (_, a) in actuated_angles(&mut app) {
                settling_swing = settling_swing.max(a.abs());
            }
        }
        widest_gap = widest_gap.max(joint_gaps(&mut app));
        let boxes = robot_boxes(&mut app);
        for (lo, _) in &boxes {
            lowest = lowest.min(lo.y);
        }
        for i in 0..boxes.len() {
            for j in i + 1..boxes.len() {
                closest = closest.min(box_gap(boxes[i], boxes[j]));
            }
        }
    }
    eprintln!("settling swing {settling_swing} rad, widest joint gap {widest_gap} m");
    assert!(
        settling_swing < 0.1,
        "an actuated hinge swung {settling_swing} rad while held at 0"
    );
    assert!(
        widest_gap < 0.01,
        "a joint came {widest_gap} m apart at its anchor"
    );
    assert!(lowest > -0.01, "a block sank {lowest} m into the ground");
    assert!(closest > 0.10, "two robots came within {closest} m");
    let m = measures(&mut app);
    assert_eq!(m.len(), 9);
    for (slot, r) in m.iter().enumerate() {
        assert!(!r.unstable(), "robot {} was flagged unstable", slot + 1);
        for a in r.max_abs_angle.iter().flatten() {
            assert!(
                *a <= FRAC_PI_3 + 0.05,
                "robot {} swung a hinge to {a} rad",
                slot + 1
            );
        }
    }
    let moved = m
        .iter()
        .filter(|r| r.max_abs_angle.iter().flatten().any(|a| *a > 0.3))
        .count();
    assert!(moved >= 5, "only {moved} robots bent a hinge past 0.3 rad");
}

/// Turned over, a robot lands as high above the ground as upright, its first block where its
/// top was: a tower of three blocks with one more beside its top.
#[test]
fn an_upside_down_drop_lands_the_robot_turned_over_as_high_above_the_ground() {
    let tower = BodyPlan {
        blocks: vec![noop(0, 0, 0), noop(0, 1, 0), noop(0, 2, 0), noop(1, 2, 0)],
    };
    let core_at_drop = |side: DropSide| {
        let robot = Individual {
            body_plan: tower.clone(),
            ..Individual::grow(
                Genotype::Grn(GrnGenome::random(&mut seeded_rng(0))),
                DevParams::default(),
            )
        };
        let mut app = headless_app(Population::from_individuals(Settings::default(), vec![robot]));
        app.insert_resource(side);
        app.update();
        let world = app.world_mut();
        let robot = world.query::<&Robot>().single(world).unwrap();
        robot.dropped(&robot.assembly.segments[0])
    };
    let edge = watchmaker::model::BLOCK_EDGE_M as f32;
    let drop = watchmaker::sim::physics::DROP_HEIGHT_M;
    let (up, over) = (
        core_at_drop(DropSide::Upright),
        core_at_drop(DropSide::UpsideDown),
    );
    assert_eq!(up.rotation, Quat::IDENTITY);
    assert!((up.translation.y - (drop + edge / 2.0)).abs() < 1e-6, "{up:?}");
    assert!(
        (over.translation.y - (drop + 2.5 * edge)).abs() < 1e-6,
        "{over:?}"
    );
    assert!((over.rotation * Vec3::Y).y < -0.999, "turned over: {over:?}");
    // The footprint stays on its pad: the top block beside the core is still at +x of it.
    assert!((over.translation.x - up.translation.x).abs() < 1e-6);
}

/// A drop turned about the vertical is the same experiment: generation 0 of seed 1 turned by
/// a third of a turn settles as the unturned one does (each robot's height, its centre of
/// mass's drift turned back, its hinges), and keeps its joints through the first cycle.
#[test]
fn a_turned_drop_settles_as_the_unturned_one_and_keeps_its_joints() {
    let drop = |turn: f32| {
        let mut app = headless_app(Population::random(Settings {
            seed: 1,
            ..Settings::default()
        }));
        app.insert_resource(DropTurn(turn));
        app.update();
        run_steps(&mut app, SETTLED);
        let settled = measured_robots(app.world_mut())
            .into_iter()
            .map(|(r, m)| (m.centre_of_mass - r.origin, m.angle_rad.clone()))
            .collect::<Vec<_>>();
        run_steps(&mut app, RUN);
        (settled, measures(&mut app))
    };
    let third = std::f32::consts::TAU / 3.0;
    let (unturned, _) = drop(0.0);
    let (turned, after) = drop(third);
    for (slot, ((a, a_angles), (b, b_angles))) in unturned.iter().zip(&turned).enumerate() {
        let back = Quat::from_rotation_y(-third) * *b;
        assert!(
            (back - *a).length() < 0.005,
            "robot {}: centre of mass {a} from its drop unturned, {back} turned back",
            slot + 1
        );
        for (x, y) in a_angles.iter().zip(b_angles) {
            assert!(
                (x - y).abs() < 0.02,
                "robot {}: a hinge at {x} and {y} rad",
                slot + 1
            );
        }
    }
    for (slot, m) in after.iter().enumerate() {
        assert!(
            !m.unstable() && !m.joints_gave_way(),
            "robot {} gave way turned",
            slot + 1
        );
    }
}

fn actuated_angles(app: &mut App) -> Vec<((usize, usize), f32)> {
    let world = app.world_mut();
    let actuated: Vec<(usize, usize)> = world
        .query::<&Hinge>()
        .iter(world)
        .filter(|h| h.actuated)
        .map(|h| (slot_of(world, h.moving), h.hinge))
        .collect();
    angles(app)
        .into_iter()
        .filter(|(k, _)| actuated.contains(k))
        .collect()
}

/// The widest distance between where the two bodies of any joint put its anchor.
fn joint_gaps(app: &mut App) -> f32 {
    let robots = spawned(app);
    let world = app.world();
    let mut widest = 0.0f32;
    for robot in &robots {
        let a = &robot.assembly;
        for j in &a.joints {
            let at = |segment: usize| {
                let pose = world.get::<Transform>(robot.segments[segment]).unwrap();
                pose.transform_point(j.anchor - a.segments[segment].origin())
            };
            widest = widest.max(at(j.base).distance(at(j.moving)));
        }
    }
    widest
}

/// World-space bounding box of every part of each robot, from the bodies' poses.
fn robot_boxes(app: &mut App) -> Vec<(Vec3, Vec3)> {
    let robots = spawned(app);
    let world = app.world();
    robots
        .iter()
        .map(|robot| {
            let mut lo = Vec3::INFINITY;
            let mut hi = Vec3::NEG_INFINITY;
            for (segment, &e) in robot.assembly.segments.iter().zip(&robot.segments) {
                let pose = world.get::<Transform>(e).unwrap();
                for p in &segment.parts {
                    for corner in 0..8 {
                        let sign = Vec3::new(
                            if corner & 1 == 0 { -1.0 } else { 1.0 },
                            if corner & 2 == 0 { -1.0 } else { 1.0 },
                            if corner & 4 == 0 { -1.0 } else { 1.0 },
                        );
                        let c = pose.transform_point(p.centre - segment.origin() + sign * p.half_extents);
                        lo = lo.min(c);
                        hi = hi.max(c);
                    }
                }
            }
            (lo, hi)
        })
        .collect()
}

fn box_gap(a: (Vec3, Vec3), b: (Vec3, Vec3)) -> f32 {
    let gap = (b.0 - a.1).max(a.0 - b.1).max(Vec3::ZERO);
    gap.length()
}

#[test]
fn two_runs_from_one_seed_end_bit_identical() {
    let cores = |seed| {
        let mut app = generation_zero(seed);
        run_steps(&mut app, RUN);
        measures(&mut app)
            .iter()
            .map(|r| r.core.to_array().map(f32::to_bits))
            .collect::<Vec<_>>()
    };
    let first = cores(1);
    assert_eq!(first, cores(1));
    assert_ne!(first, cores(2), "a different seed grows different robots");

    // The window runs the same plugins on Bevy's multi-threaded executor: same result.
    let mut app = App::new();
    app.add_plugins((MinimalPlugins, bevy::transform::TransformPlugin))
        .insert_resource(bevy::time::TimeUpdateStrategy::FixedTimesteps(1))
        .insert_resource(Current(Population::random(Settings::default())))
        .add_plugins(watchmaker::sim::plugin);
    app.finish();
    app.cleanup();
    run_steps(&mut app, RUN);
    let threaded: Vec<_> = measures(&mut app)
        .iter()
        .map(|r| r.core.to_array().map(f32::to_bits))
        .collect();
    assert_eq!(first, threaded);
}

#[test]
fn twenty_generations_leak_no_entities() {
    let mut app = generation_zero(1);
    run_steps(&mut app, 2);
    let mut extra = Vec::new();
    for _ in 0..20 {
        app.world_mut().write_message(Breed::Mutants(0));
        // One frame: the new robots take their first physics step in it, and Rapier must
        // hold only them by then (the old bodies would collide with them otherwise).
        app.update();
        let (bodies, joints) = rapier_counts(&mut app);
        let robots = spawned(&mut app);
        let segments: usize = robots.iter().map(|r| r.segments.len()).sum();
        let hinges: usize = robots.iter().map(|r| r.assembly.joints.len()).sum();
        assert_eq!(
            (bodies, joints),
            (segments + robots.len(), hinges),
            "Rapier bodies (each world's ground too) and joints vs the arena's"
        );
        let robot_entities: usize = robots
            .iter()
            .map(|r| {
                let boxes: usize = r
                    .assembly
                    .segments
                    .iter()
                    .map(|s| s.collision_boxes().len())
                    .sum();
                // The robot with its ground, segments, joints, drawn parts and merged boxes.
                2 + r.segments.len() + r.assembly.joints.len() + r.assembly.parts().count() + boxes
            })
            .sum();
        extra.push(app.world().entities().count_spawned() as usize - robot_entities);
    }
    assert_eq!(app.world().resource::<Current<Population>>().generation(), 20);
    assert!(
        extra.windows(2).all(|w| w[0] == w[1]),
        "entities besides the robots: {extra:?}"
    );
}

/// Rigid bodies (the grounds included) and impulse joints inside Rapier itself, over every
/// robot's world.
fn rapier_counts(app: &mut App) -> (usize, usize) {
    let world = app.world_mut();
    world
        .query::<(&RapierRigidBodySet, &RapierContextJoints)>()
        .iter(world)
        .fold((0, 0), |(b, j), (bodies, joints)| {
            (b + bodies.bodies.len(), j + joints.impulse_joints.len())
        })
}

#[test]
fn a_robot_given_a_non_finite_velocity_is_frozen_and_flagged() {
    let mut app = app_with(vec![line_with_one_hinge(), free_arm()]);
    run_steps(&mut app, 30);
    let body = spawned(&mut app)[0].segments[1];
    app.world_mut().get_mut::<Velocity>(body).unwrap().linear = Vec3::NAN;
    run_steps(&mut app, 60);
    let m = measures(&mut app);
    assert!(m[0].unstable());
    assert!(!m[1].unstable(), "the other robot runs on");
    assert!(m[0].core.is_finite());
    let t = app.world().get::<Transform>(body).unwrap();
    assert!(
        t.translation.is_finite(),
        "the frozen body was put back where it was"
    );
}

#[test]
fn a_solver_blow_up_is_caught_after_the_step() {
    let mut app = app_with(vec![free_arm(), line_with_one_hinge()]);
    run_steps(&mut app, 30);
    let body = spawned(&mut app)[0].segments[0];
    // Applied inside Rapier's step, so only the check after the step can see it.
    app.world_mut().entity_mut(body).insert(ExternalImpulse {
        impulse: Vec3::splat(1e9),
        torque_impulse: Vec3::ZERO,
    });
    run_steps(&mut app, 60);
    let m = measures(&mut app);
    assert!(m[0].unstable());
    assert!(!m[1].unstable());
    let clock = app.world().resource::<SimClock>().seconds();
    assert!(clock >= 1.0, "the run went on");
}

/// A harm done to a body entity.
type Hurt = Box<dyn Fn(&mut EntityWorldMut)>;

/// What a person or a bug can do to a body from outside the solver.
fn hostile_values() -> Vec<(&'static str, Hurt)> {
    vec![
        (
            "a NaN position",
            Box::new(|e: &mut EntityWorldMut| {
                e.get_mut::<Transform>().unwrap().translation = Vec3::NAN;
            }),
        ),
        (
            "an infinite spin",
            Box::new(|e: &mut EntityWorldMut| {
                e.get_mut::<Velocity>().unwrap().angular = Vec3::INFINITY;
            }),
        ),
        (
            "the largest impulse",
            Box::new(|e: &mut EntityWorldMut| {
                e.insert(ExternalImpulse {
                    impulse: Vec3::splat(f32::MAX),
                    torque_impulse: Vec3::splat(f32::MAX),
                });
            }),
        ),
        (
            "a position a kilometre away",
            Box::new(|e: &mut EntityWorldMut| {
                e.get_mut::<Transform>().unwrap().translation = Vec3::splat(5e3);
            }),
        ),
    ]
}

#[test]
fn hostile_values_freeze_impulse_and_multibody_robots_without_a_panic() {
    for solver in [Solver::impulse(8, 4), Solver::multibody(8, 4)] {
        for (what, hurt) in hostile_values() {
            let plans = vec![free_arm_from_its_motor(), line_with_one_hinge(), free_arm()];
            let mut app = app_solved_by(plans, SolverEffort::Fixed(solver));
            run_steps(&mut app, 30);
            let body = spawned(&mut app)[0].segments[1];
            hurt(&mut app.world_mut().entity_mut(body));
            run_steps(&mut app, 120);
            let m = measures(&mut app);
            assert!(m[0].unstable(), "{what} ({solver:?}): not frozen");
            assert!(!m[1].unstable() && !m[2].unstable(), "{what}: the others run on");
            assert!(m[0].core.is_finite(), "{what}: frozen where it was");
        }
    }
}

#[test]
fn the_clock_pauses_speeds_up_and_restarts_with_the_robots() {
    let mut app = app_with(vec![free_arm()]);
    run_steps(&mut app, 10);
    let steps = |app: &App| app.world().resource::<SimClock>().steps();
    app.world_mut().resource_mut::<SimClock>().set_paused(true);
    app.update(); // the pause reaches virtual time before this frame's fixed loop runs
    let paused_at = steps(&app);
    for _ in 0..5 {
        app.update();
    }
    assert_eq!(steps(&app), paused_at, "no physics while paused");

    let mut clock = app.world_mut().resource_mut::<SimClock>();
    clock.set_paused(false);
    clock.set_speed(100.0);
    assert_eq!(clock.speed(), 8.0, "speed is clamped to x8");
    clock.set_speed(4.0);
    app.update();
    let before = steps(&app);
    app.update();
    assert_eq!(steps(&app) - before, 4, "x4 runs four fixed steps per frame here");

    let dropped_at = spawned(&mut app)[0].origin;
    assert_ne!(measures(&mut app)[0].core, dropped_at);
    app.world_mut().write_message(Breed::Restart);
    app.update();
    assert!(steps(&app) <= 4, "the clock restarted with the drop");
    assert_eq!(count::<Segment>(&mut app), 2, "the old bodies are gone");
}

#[test]
fn a_single_block_and_an_empty_body_plan_run_without_a_panic() {
    let mut app = app_with(vec![
        BodyPlan {
            blocks: vec![noop(0, 0, 0)],
        },
        BodyPlan { blocks: vec![] },
    ]);
    run_steps(&mut app, 60);
    let m = measures(&mut app);
    assert_eq!(m.len(), 2, "the empty robot is measured too");
    for r in &m {
        assert!(!r.unstable() && r.core.is_finite(), "{r:?}");
    }
    // The lone block lands: its centre ends half a block above the ground.
    assert!((m[0].core.y - 0.025).abs() < 0.002, "{}", m[0].core.y);
}

#[test]
fn the_population_records_its_lineage() {
    let mut p = Population::random(Settings::default());
    let parent = p.robots()[4].genome.clone();
    p.breed(4).unwrap();
    assert_eq!(p.generation(), 1);
    assert!(
        p.robots().iter().all(|r| r.genome != parent),
        "nine mutants, no clone"
    );
    let record = p.current();
    assert_eq!(record.parent.map(|r| (r.generation, r.slot)), Some((0, 4)));
    assert_ne!(record.seed, p.lineage()[0].seed);
    assert!(p.breed(9).is_err(), "there is no robot 10");

    let saved = saved_genome(&p, 2).unwrap();
    assert_eq!(saved.provenance.generation, Some(1));
    assert_eq!(saved.provenance.parent.as_deref(), Some("generation 0 robot 5"));

    p.adopt(parent.genotype(), DevParams::default(), "parent.ron");
    assert_eq!(
        p.robots()[0].genome,
        parent,
        "slot 1 is the adopted genome unchanged"
    );
    assert!(p.robots()[1..].iter().all(|r| r.genome != parent));
    assert_eq!((p.generation(), p.lineage().len()), (2, 3));
    assert_eq!(p.current().source.as_deref(), Some("parent.ron"));
    assert_eq!(
        saved_genome(&p, 3).unwrap().provenance.parent.as_deref(),
        Some("parent.ron")
    );
}

/// A heavy 5 x 5 plate, a tall pillar, and on top a hinge about +z holding an arm of a motor and
/// `arm` noops straight out along +x; `extra_motor` puts a second motor on the hinge's side.
fn gantry(arm: i32, extra_motor: bool) -> BodyPlan {
    let mut blocks = vec![noop(0, 0, 0)];
    for x in -2..=2 {
        for z in -2..=2 {
            if (x, z) != (0, 0) {
                blocks.push(noop(x, 0, z));
            }
        }
    }
    // High enough that the arm can drop to its stop without touching the ground.
    const TOP: i32 = 9;
    blocks.extend((1..TOP).map(|y| noop(0, y, 0)));
    blocks.push(hinge(v(0, TOP, 0), v(0, 0, 1), v(1, 0, 0)));
    blocks.push(motor(1, TOP, 0));
    blocks.extend((2..2 + arm).map(|x| noop(x, TOP, 0)));
    if extra_motor {
        blocks.push(motor(0, TOP, 1));
    }
    BodyPlan { blocks }
}

#[test]
fn a_hinge_holds_up_to_its_motors_torque_and_no_more() {
    use watchmaker::model::{HINGE_MASS_KG, MOTOR_MASS_KG, NOOP_MASS_KG};
    use watchmaker::sim::physics::{GRAVITY_M_S2, MOTOR_STIFFNESS_NM_PER_RAD};
    // Gravity torque about the hinge of an arm held straight out: half the hinge at 1.25 cm,
    // the motor at 5 cm, then noops at 10, 15, ... cm.
    let load = |arm: i32| {
        let noops: f32 = (2..2 + arm).map(|k| k as f32 * 0.05).sum();
        GRAVITY_M_S2 * (HINGE_MASS_KG / 2.0 * 0.0125 + MOTOR_MASS_KG * 0.05 + NOOP_MASS_KG * noops)
    };
    let (light, heavy) = (load(4), load(6));
    assert!(light < MOTOR_TORQUE_NM && MOTOR_TORQUE_NM < heavy && heavy < 2.0 * MOTOR_TORQUE_NM);

    let mut app = app_with(vec![gantry(4, false), gantry(6, false), gantry(6, true)]);
    let mut heavy_sag = f32::INFINITY;
    while app.world().resource::<SimClock>().steps() < 270 {
        app.update(); // up to 4.5 s: still settling, every target is 0
        if app.world().resource::<SimClock>().steps() > 150 {
            heavy_sag = heavy_sag.min(angle_of(&mut app, 1, 0).abs());
        }
    }
    // A servo holding a load sags by load / stiffness; one that cannot hold it falls until
    // gravity's torque drops to its maximum (cos 0.8 rad = 0.4 / 0.57) and swings about there.
    let mut held = |slot, load: f32| {
        let sag = angle_of(&mut app, slot, 0).abs();
        let expected = load / MOTOR_STIFFNESS_NM_PER_RAD;
        assert!(
            (sag - expected).abs() < 0.005,
            "robot {}: sags {sag} rad, expected {expected}",
            slot + 1
        );
    };
    held(0, light);
    held(2, heavy);
    assert!(
        heavy_sag > 0.4,
        "one motor (0.4 N m) held {heavy} N m within {heavy_sag} rad"
    );
    assert!(measures(&mut app).iter().all(|r| !r.unstable()));
}

#[test]
fn displacement_counts_from_the_end_of_settling() {
    let mut app = app_with(vec![free_arm(), line_with_one_hinge()]);
    run_steps(&mut app, SETTLED - 1);
    let m = measures(&mut app);
    assert!(m.iter().all(|r| r.start.is_none() && r.displacement_m == 0.0));
    run_steps(&mut app, SETTLED);
    for r in &measures(&mut app) {
        assert_eq!(
            r.start,
            Some(r.centre_of_mass),
            "the start is where the robot is at 5 s"
        );
    }
    run_steps(&mut app, SETTLED + 120);
    for r in &measures(&mut app) {
        let start = r.start.unwrap();
        let travelled = (r.centre_of_mass - start).with_y(0.0).length();
        assert_eq!(r.displacement_m, travelled);
    }
}

/// Issue 10's measurement: every robot of generation 0 of seeds 1..4 evolved as Evolve does,
/// with distinct bodies off and on. On, no mutant may repeat its parent's or a sibling's body
/// unless it is marked so. `cargo test --test it distinct -- --nocapture` prints the numbers.
#[test]
fn with_distinct_bodies_no_mutant_repeats_its_parent_or_a_sibling_unmarked() {
    let count = |distinct_bodies: bool| {
        let (mut same_as_parent, mut marked, mut draws) = (0, 0, 0);
        for seed in 1..=4 {
            let settings = Settings {
                seed,
                viability: watchmaker::model::Viability {
                    distinct_bodies,
                    ..Default::default()
                },
                ..Settings::default()
            };
            let generation0 = Population::random(settings);
            for slot in 0..9 {
                let mut p = Population::random(settings);
                p.breed(slot).unwrap();
                let parent = &generation0.robots()[slot].body_plan;
                for (k, kid) in p.robots().iter().enumerate() {
                    draws += kid.draws;
                    marked += usize::from(kid.same_body_as.is_some());
                    let repeats = &kid.body_plan == parent
                        || p.robots()[..k].iter().any(|s| s.body_plan == kid.body_plan);
                    same_as_parent += usize::from(&kid.body_plan == parent);
                    if distinct_bodies {
                        assert_eq!(
                            repeats,
                            kid.same_body_as.is_some(),
                            "seed {seed} robot {} kid {k}",
                            slot + 1
                        );
                    }
                }
            }
        }
        (same_as_parent, marked, draws)
    };
    let (off_same, _, off_draws) = count(false);
    let (on_same, on_marked, on_draws) = count(true);
    eprintln!(
        "324 mutants: distinct bodies off: {off_same} with the parent's body, {off_draws} draws; \
         on: {on_same} with the parent's body ({on_marked} marked repeats), {on_draws} draws"
    );
    assert!(on_same <= on_marked);
}

#[test]
fn the_adopted_large_population_keeps_its_joints_within_their_stops_and_together() {
    let saved = watchmaker::files::load(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/large-gen7.json"
    )))
    .unwrap();
    let mut population = Population::random(Settings::default());
    let params = saved.params();
    population.adopt(saved.genome, params, "large-gen7.json");
    let blocks: usize = population.robots().iter().map(|r| r.body_plan.blocks.len()).sum();
    assert!(blocks > 1_300, "{blocks} blocks");
    let mut app = headless_app(population);
    run_steps(&mut app, RUN);
    for (slot, m) in measures(&mut app).iter().enumerate() {
        let (k, excess, gap) = (slot + 1, m.worst_stop_excess_rad(), m.widest_anchor_gap_m);
        eprintln!(
            "robot {k}: {excess:.3} rad past its stops, anchors {:.1} mm apart",
            gap * 1e3
        );
        assert!(!m.unstable(), "robot {k} blew up");
        assert!(excess <= 0.05, "robot {k} passed a stop by {excess} rad");
        assert!(gap < 0.01, "robot {k} came {gap} m apart at an anchor");
    }
}

/// Each actuated hinge carries its own drive (the GRN's state in it), and the servo is pointed
/// where the model's controller says, step by step.
#[test]
fn every_actuated_hinge_is_driven_by_its_lineages_controller() {
    for controller in [Controller::Grn, Controller::Sine, Controller::Oscillator] {
        let population = Population::random(Settings {
            controller,
            ..Settings::default()
        });
        let mut app = headless_app(population.clone());
        app.update();
        run_steps(&mut app, 420);
        let mut q = app
            .world_mut()
            .query::<(&Hinge, &HingeControl, &RapierContextEntityLink)>();
        let mut robots = app.world_mut().query::<&Robot>();
        let mut checked = 0;
        for (hinge, control, link) in q.iter(app.world()) {
            let slot = robots.get(app.world(), link.0).unwrap().slot;
            let r = &population.robots()[slot];
            let mut drive = r.drives(controller).remove(hinge.hinge);
            // The last step taken was 419: its target is the one the servo holds.
            let expected = (0..420).map(|s| drive.target(s)).last().unwrap() as f32;
            if hinge.actuated {
                assert_eq!(
                    control.target_rad.to_bits(),
                    expected.to_bits(),
                    "{controller} robot {slot} hinge {}",
                    hinge.hinge
                );
                checked += 1;
            }
        }
        assert!(checked > 20, "{controller}: {checked} hinges");
    }
}

/// The gantry's pillar with an unpowered hinge on top and an arm of `arm` noops along +x:
/// nothing holds the arm up, so it falls onto a stop and swings there.
fn falling_arm(arm: i32) -> BodyPlan {
    let mut plan = gantry(arm, false);
    let motor = plan
        .blocks
        .iter()
        .position(|b| b.kind == BlockKind::Motor)
        .unwrap();
    plan.blocks[motor] = noop(1, 9, 0);
    plan
}

/// How the falling arm held once it had settled.
struct ArmHeld {
    past_stop_rad: f32,
    redone_steps: u64,
}

/// The falling arm solved by `solver` until it has settled.
fn falling_arm_held_by(solver: Solver) -> ArmHeld {
    let mut app = app_solved_by(vec![falling_arm(1)], SolverEffort::Fixed(solver));
    run_steps(&mut app, SETTLED);
    let mut escalated = app.world_mut().query::<&Escalated>();
    let redone_steps = escalated.single(app.world()).unwrap().redone_steps;
    ArmHeld {
        past_stop_rad: measures(&mut app)[0].worst_stop_excess_rad(),
        redone_steps,
    }
}

/// Rapier's limit row acts only once a hinge has crossed its stop, so a hinge that reaches
/// its stop at speed passes it by about its speed times the solver's substep; the speculative
/// limit (vendor/rapier3d.patch) stops it at the stop. One pass of one sweep, so a substep is
/// the whole 1/60 s step.
#[test]
fn a_speculative_limit_stops_a_falling_arm_at_its_stop() {
    let cheap = Solver::impulse(1, 1);
    let plain = falling_arm_held_by(cheap).past_stop_rad;
    let speculative = falling_arm_held_by(cheap.speculative()).past_stop_rad;
    assert!(
        plain > 0.1,
        "without speculation the arm passed its stop by only {plain} rad"
    );
    assert!(
        speculative < 0.01,
        "the speculative limit let it pass by {speculative} rad"
    );
}

/// A step in which a hinge is carried past its stop is taken again from the world as it was,
/// with twice the passes and sweeps (`Solver::redo`): the falling arm at one pass of one
/// sweep, without speculative limits, passes its stop by far less.
#[test]
fn a_step_that_carries_a_hinge_past_its_stop_is_taken_again_harder() {
    let cheap = Solver::impulse(1, 1);
    let (plain, redoing) = (falling_arm_held_by(cheap), falling_arm_held_by(cheap.redoing()));
    assert_eq!(
        plain.redone_steps, 0,
        "a solver without the lever took a step again"
    );
    assert!(redoing.redone_steps > 0, "no step was taken again");
    assert!(
        redoing.past_stop_rad < plain.past_stop_rad / 2.0,
        "taken again it passed by {} rad, against {} rad",
        redoing.past_stop_rad,
        plain.past_stop_rad
    );
}

/// Every actuated hinge's target and its last senses, by (slot, hinge), after `steps` of a
/// Sensing generation stepped on `threads` threads.
fn sensing_run(population: &Population, threads: usize, steps: u64) -> Vec<((usize, usize), f32, Senses)> {
    let mut app = watchmaker::sim::headless_app_on(population.clone(), threads);
    app.update();
    run_steps(&mut app, steps);
    let mut robots = app.world_mut().query::<&Robot>();
    let mut q = app
        .world_mut()
        .query::<(&Hinge, &HingeControl, &RapierContextEntityLink)>();
    let mut out: Vec<_> = q
        .iter(app.world())
        .filter(|(h, ..)| h.actuated)
        .map(|(h, c, link)| {
            let slot = robots.get(app.world(), link.0).unwrap().slot;
            let senses = c
                .drive
                .sensing()
                .and_then(|s| s.senses())
                .expect("a Sensing hinge that ticked");
            ((slot, h.hinge), c.target_rad, senses)
        })
        .collect();
    out.sort_by_key(|(k, ..)| *k);
    out
}

/// SPEC 12 in the world: the hinges read their angles and the ground, so their targets part
/// from the ideal servo's, the same on one thread and two.
#[test]
fn sensing_hinges_read_their_world_and_run_alike_on_any_thread_count() {
    let population = Population::random(Settings {
        controller: Controller::Sensing,
        ..Settings::default()
    });
    let steps = 600;
    let one = sensing_run(&population, 1, steps);
    let two = sensing_run(&population, 2, steps);
    let bits = |run: &[((usize, usize), f32, Senses)]| -> Vec<((usize, usize), u32, [u64; 4])> {
        run.iter()
            .map(|(k, t, s)| {
                let b = s.body;
                (
                    *k,
                    t.to_bits(),
                    [s.clock_x, b.angle, b.touch, b.neighbours].map(f64::to_bits),
                )
            })
            .collect()
    };
    assert_eq!(bits(&one), bits(&two));
    assert!(one.len() > 20, "{} hinges", one.len());
    assert!(
        one.iter().any(|(_, _, s)| s.body.touch == 1.0),
        "robots lie on the ground"
    );
    assert!(
        one.iter()
            .all(|(_, _, s)| s.body.touch == 0.0 || s.body.touch == 1.0)
    );
    // The ideal servo on flat ground: the targets the same genomes give without physics.
    let ideal = |(slot, hinge): (usize, usize)| {
        let drives = population.robots()[slot].drives(Controller::Sensing);
        targets(drives, 0..steps)[hinge].last().copied().unwrap() as f32
    };
    let parted = one
        .iter()
        .filter(|(k, t, _)| ideal(*k).to_bits() != t.to_bits())
        .count();
    assert!(parted > 0, "no hinge's target depends on its body");
}
