//! The simulation's cost: generation 0 of seed 1 for 11 simulated seconds (660 steps at
//! 60 Hz), once through the headless Bevy app and once as the same nine robots in bare
//! rapier3d (its own PhysicsPipeline, no Bevy), plus the Bevy app with no robots at all, so
//! the difference can be split into physics, bevy_rapier's syncing and the schedule.
//!
//! `cargo bench --bench sim`; real-time factor = 11 s / the measured time.

use bevy_rapier3d::rapier::prelude::*;
use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use watchmaker::sim::arena::Layout;
use watchmaker::sim::oscillator::target_angle;
use watchmaker::sim::physics::*;
use watchmaker::sim::population::{Population, Settings};
use watchmaker::sim::{headless_app, run_steps};

const STEPS: u64 = 660;

fn generation_zero() -> Population {
    Population::random(Settings {
        seed: 1,
        ..Settings::default()
    })
}

/// The nine robots as plain Rapier sets, built from the same assemblies and constants.
struct Bare {
    pipeline: PhysicsPipeline,
    params: IntegrationParameters,
    islands: IslandManager,
    broad_phase: BroadPhaseBvh,
    narrow_phase: NarrowPhase,
    bodies: RigidBodySet,
    colliders: ColliderSet,
    joints: ImpulseJointSet,
    multibody: MultibodyJointSet,
    ccd: CCDSolver,
    /// Actuated joints and their hinge numbers.
    driven: Vec<(ImpulseJointHandle, usize)>,
}

impl Bare {
    fn new(population: &Population) -> Bare {
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let mut joints = ImpulseJointSet::new();
        let mut driven = Vec::new();
        let ground = ColliderBuilder::cuboid(GROUND_HALF_SIDE_M, 0.5, GROUND_HALF_SIDE_M)
            .translation(Vector::new(0.0, -0.5, 0.0))
            .friction(FRICTION)
            .collision_groups(InteractionGroups::new(
                Group::GROUP_32,
                Group::ALL,
                InteractionTestMode::And,
            ));
        colliders.insert(ground);
        let layout = Layout::of(population.robots().iter().map(|r| &r.body_plan));
        for (slot, (a, origin)) in layout.robots.iter().enumerate() {
            let own = Group::from_bits_truncate(1 << slot);
            let groups = InteractionGroups::new(own, Group::GROUP_32 | own, InteractionTestMode::And);
            let handles: Vec<RigidBodyHandle> = a
                .segments
                .iter()
                .map(|s| {
                    let body = bodies.insert(
                        RigidBodyBuilder::dynamic()
                            .translation(*origin + s.origin())
                            .can_sleep(false),
                    );
                    for p in &s.parts {
                        let (c, h) = (p.centre - s.origin(), p.half_extents);
                        let collider = ColliderBuilder::cuboid(h.x, h.y, h.z)
                            .translation(c)
                            .mass(p.mass_kg)
                            .friction(FRICTION)
                            .collision_groups(groups);
                        colliders.insert_with_parent(collider, body, &mut bodies);
                    }
                    body
                })
                .collect();
            for j in &a.joints {
                let joint = hinge_joint(a, j);
                let handle = joints.insert(handles[j.base], handles[j.moving], joint, true);
                if j.actuated() {
                    driven.push((handle, j.hinge));
                }
            }
        }
        Bare {
            pipeline: PhysicsPipeline::new(),
            params: integration_parameters(),
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies,
            colliders,
            joints,
            multibody: MultibodyJointSet::new(),
            ccd: CCDSolver::new(),
            driven,
        }
    }

    fn run(&mut self, steps: u64) {
        let gravity = Vector::new(0.0, -GRAVITY_M_S2, 0.0);
        for step in 0..steps {
            let t = step as f64 / PHYSICS_HZ;
            for &(handle, hinge) in &self.driven {
                drive(
                    &mut self.joints.get_mut(handle, false).unwrap().data,
                    target_angle(t, hinge),
                );
            }
            self.pipeline.step(
                gravity,
                &self.params,
                &mut self.islands,
                &mut self.broad_phase,
                &mut self.narrow_phase,
                &mut self.bodies,
                &mut self.colliders,
                &mut self.joints,
                &mut self.multibody,
                &mut self.ccd,
                &(),
                &(),
            );
        }
    }
}

fn simulation(c: &mut Criterion) {
    let population = generation_zero();
    let mut group = c.benchmark_group("gen0 seed1, 11 s");
    group.sample_size(10);
    group.bench_function("bevy headless", |b| {
        b.iter_batched(
            || {
                let p = Population::from_individuals(population.settings, population.robots().to_vec());
                headless_app(p)
            },
            |mut app| {
                run_steps(&mut app, STEPS);
                black_box(app)
            },
            BatchSize::PerIteration,
        )
    });
    group.bench_function("bare rapier3d", |b| {
        b.iter_batched(
            || Bare::new(&population),
            |mut bare| {
                bare.run(STEPS);
                black_box(bare)
            },
            BatchSize::PerIteration,
        )
    });
    group.bench_function("bevy headless, no robots", |b| {
        b.iter_batched(
            || headless_app(Population::from_individuals(population.settings, Vec::new())),
            |mut app| {
                run_steps(&mut app, STEPS);
                black_box(app)
            },
            BatchSize::PerIteration,
        )
    });
    group.finish();
}

criterion_group!(benches, simulation);
criterion_main!(benches);
