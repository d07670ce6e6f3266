//! The simulation's cost, 11 simulated seconds (660 steps at 60 Hz) of two populations:
//! generation 0 of seed 1 (246 blocks) and `large-gen7.json` adopted as Load adopts it
//! (1358 blocks). Each is run through the headless Bevy app (what the window and `headless`
//! run), and as the same nine robots in bare rapier3d (one PhysicsPipeline per robot, no
//! Bevy) built from the same assemblies and constants, once per candidate, each adding one
//! change to the one before: one collider per block or half-block with 8 x 8 solver effort
//! for everyone, merged boxes, the per-robot solver effort, and the nine worlds on every
//! core. Also the Bevy app with no robots, for the schedule's own cost.
//!
//! Then what users run: generation 0 of a default `evolve` (seed 21's 36 random robots, at
//! 3 drops and at one), and one robot of each size class alone, per 1/60 s step.
//!
//! `cargo bench --bench sim`; real-time factor = 11 s / the measured time.

use bevy_rapier3d::rapier::prelude::*;
use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use watchmaker::breeding::{Population, Settings};
use watchmaker::model::{Task, square_wave};
use watchmaker::sim::arena::Layout;
use watchmaker::sim::assembly::Assembly;
use watchmaker::sim::monitor::{Strain, poses};
use watchmaker::sim::physics::*;
use watchmaker::sim::solver::{Solver, SolverEffort};
use watchmaker::sim::stepper::Escalated;
use watchmaker::sim::{cores, headless_app, run_steps};

const STEPS: u64 = 660;

fn generation_zero() -> Population {
    Population::random(Settings {
        seed: 1,
        ..Settings::default()
    })
}

fn large_gen7() -> Population {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/large-gen7.json");
    let saved = watchmaker::files::load(std::path::Path::new(path)).expect("the test genome");
    let params = saved.params();
    let mut population = generation_zero();
    population.adopt(saved.genome, params, "large-gen7.json");
    population
}

/// How the bare worlds are built and run.
#[derive(Clone, Copy)]
struct Candidate {
    merged: bool,
    by_robot: bool,
    threads: usize,
}

/// One robot in its own bare Rapier world.
struct World {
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
    /// Rapier steps per 1/60 s step.
    substeps: usize,
    /// Actuated joints and their hinge numbers.
    driven: Vec<(ImpulseJointHandle, usize)>,
    /// What the escalation needs, as the app's stepper does it: the solver, the robot, its
    /// segments' bodies, and the step before which the world takes the escalated effort.
    solver: Solver,
    assembly: Assembly,
    segments: Vec<RigidBodyHandle>,
    escalated: Escalated,
}

impl World {
    fn new(a: &Assembly, origin: Vector, c: Candidate) -> World {
        let effort = if c.by_robot {
            SolverEffort::Rule
        } else {
            SolverEffort::Fixed(Solver::impulse(8, 8))
        };
        let solver = effort.solver(a);
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let ground = ColliderBuilder::cuboid(GROUND_HALF_SIDE_M, GROUND_HALF_THICKNESS_M, GROUND_HALF_SIDE_M)
            .translation(Vector::new(0.0, -GROUND_HALF_THICKNESS_M, 0.0))
            .friction(FRICTION);
        colliders.insert(ground);
        let handles: Vec<RigidBodyHandle> = a
            .segments
            .iter()
            .map(|s| {
                let mut body = RigidBodyBuilder::dynamic()
                    .translation(origin + s.origin())
                    .can_sleep(false)
                    .allow_fast_rotation(solver.fast_rotation);
                if c.merged {
                    body = body.additional_mass_properties(segment_mass(s));
                }
                let body = bodies.insert(body);
                let boxes: Vec<(Vector, Vector, f32)> = if c.merged {
                    let boxes = s.collision_boxes().into_iter();
                    boxes.map(|b| (b.centre, b.half_extents, 0.0)).collect()
                } else {
                    s.parts
                        .iter()
                        .map(|p| (p.centre, p.half_extents, p.mass_kg))
                        .collect()
                };
                for (centre, h, mass) in boxes {
                    let collider = ColliderBuilder::cuboid(h.x, h.y, h.z)
                        .translation(centre - s.origin())
                        .mass(mass)
                        .friction(FRICTION);
                    colliders.insert_with_parent(collider, body, &mut bodies);
                }
                body
            })
            .collect();
        let mut joints = ImpulseJointSet::new();
        let mut driven = Vec::new();
        for j in &a.joints {
            let handle = joints.insert(
                handles[j.base],
                handles[j.moving],
                hinge_joint(a, j, solver.speculative, false),
                true,
            );
            if j.actuated() {
                driven.push((handle, j.hinge));
            }
        }
        let mut params = solver.parameters();
        params.dt /= solver.substeps as f32;
        World {
            substeps: solver.substeps,
            pipeline: PhysicsPipeline::new(),
            params,
            islands: IslandManager::new(),
            broad_phase: BroadPhaseBvh::new(),
            narrow_phase: NarrowPhase::new(),
            bodies,
            colliders,
            joints,
            multibody: MultibodyJointSet::new(),
            ccd: CCDSolver::new(),
            driven,
            solver,
            assembly: a.clone(),
            segments: handles,
            escalated: Escalated::default(),
        }
    }

    fn run(&mut self, steps: u64) {
        let gravity = Vector::new(0.0, -GRAVITY_M_S2, 0.0);
        for step in 0..steps {
            let t = step as f64 / PHYSICS_HZ;
            for &(handle, hinge) in &self.driven {
                // As the app's stepper does: a joint is touched only when its target moves.
                let target = square_wave(t, hinge) as f32;
                if self.joints.get(handle).map(|j| aimed_at(&j.data)) != Some(Some(target)) {
                    drive(&mut self.joints.get_mut(handle, false).unwrap().data, target);
                }
            }
            self.escalated.set_pace(self.solver, &mut self.params, step);
            for _ in 0..self.substeps {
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
            if self.solver.escalation.is_some() {
                let strain = Strain::of(&self.assembly, &poses(&self.bodies, &self.segments));
                self.escalated.strained(step, strain);
            }
        }
    }
}

fn worlds(population: &Population, c: Candidate) -> Vec<World> {
    let layout = Layout::of(population.robots().iter().map(|r| &r.body_plan));
    let mut worlds: Vec<World> = layout
        .robots
        .iter()
        .map(|(a, origin)| World::new(a, *origin, c))
        .collect();
    // Largest first, dealt out in turn, so the threads get about equal shares.
    worlds.sort_by_key(|w| {
        let work = w.params.num_solver_iterations * w.params.num_internal_pgs_iterations * w.substeps;
        std::cmp::Reverse(w.colliders.len() * work)
    });
    worlds
}

/// Every world for `steps`, on `threads` threads (the worlds share nothing).
fn run_all(worlds: &mut [World], steps: u64, threads: usize) {
    let mut shares: Vec<Vec<&mut World>> = (0..threads.max(1)).map(|_| Vec::new()).collect();
    for (k, w) in worlds.iter_mut().enumerate() {
        shares[k % threads.max(1)].push(w);
    }
    std::thread::scope(|s| {
        for share in shares {
            s.spawn(move || share.into_iter().for_each(|w| w.run(steps)));
        }
    });
}

/// `population` in the headless app for 11 s, every core.
fn bench_headless(b: &mut criterion::Bencher, population: &Population) {
    b.iter_batched(
        || headless_app(population.clone()),
        |mut app| {
            run_steps(&mut app, STEPS);
            black_box(app)
        },
        BatchSize::PerIteration,
    )
}

fn population_group(c: &mut Criterion, name: &str, population: &Population) {
    let mut group = c.benchmark_group(format!("{name}, 11 s"));
    group.sample_size(10);
    group.bench_function("bevy headless", |b| bench_headless(b, population));
    let candidates = [
        (
            "bare, per-block colliders, 8x8, 1 thread",
            Candidate {
                merged: false,
                by_robot: false,
                threads: 1,
            },
        ),
        (
            "bare, merged boxes, 8x8, 1 thread",
            Candidate {
                merged: true,
                by_robot: false,
                threads: 1,
            },
        ),
        (
            "bare, merged boxes, per-robot effort, 1 thread",
            Candidate {
                merged: true,
                by_robot: true,
                threads: 1,
            },
        ),
        (
            "bare, merged boxes, per-robot effort, every core",
            Candidate {
                merged: true,
                by_robot: true,
                threads: cores(),
            },
        ),
    ];
    for (label, candidate) in candidates {
        group.bench_function(label, |b| {
            b.iter_batched(
                || worlds(population, candidate),
                |mut worlds| {
                    run_all(&mut worlds, STEPS, candidate.threads);
                    black_box(worlds)
                },
                BatchSize::PerIteration,
            )
        });
    }
    group.finish();
}

fn simulation(c: &mut Criterion) {
    population_group(c, "gen0 seed1", &generation_zero());
    population_group(c, "large-gen7 adopted", &large_gen7());
    let empty = generation_zero().settings;
    c.bench_function("bevy headless, no robots, 11 s", |b| {
        b.iter_batched(
            || headless_app(Population::from_individuals(empty, Vec::new())),
            |mut app| {
                run_steps(&mut app, STEPS);
                black_box(app)
            },
            BatchSize::PerIteration,
        )
    });
}

/// Automated evolution's throughput: generation 0 of seed 1's nine robots, each evaluated
/// alone for 20 s (1200 steps) as `evolve` does, nine at a time on every core; beside the
/// same nine in bare Rapier worlds with the same effort on the same cores.
fn evaluations(c: &mut Criterion) {
    use rayon::prelude::*;
    use watchmaker::breeding::SearchPlan;
    use watchmaker::runs::search::{Search, evaluate};
    let population = generation_zero();
    let search = Search {
        settings: population.settings,
        plan: SearchPlan {
            population: 9,
            generations: 0,
            seconds: 20.0,
            fitness: watchmaker::breeding::Fitness::Distance,
            drops: 1,
        },
        from: None,
        threads: cores(),
        effort: watchmaker::sim::solver::SolverEffort::Rule,
        prune: watchmaker::runs::search::Prune::Hopeless,
    };
    let mut group = c.benchmark_group("9 evaluations of gen0 seed1, 20 s each, every core");
    group.sample_size(10);
    let three_drops = Search {
        plan: SearchPlan {
            drops: watchmaker::breeding::DROPS_DEFAULT,
            ..search.plan
        },
        ..search.clone()
    };
    for (name, search) in [
        ("search::evaluate", &search),
        ("search::evaluate, 3 drops", &three_drops),
    ] {
        group.bench_function(name, |b| {
            b.iter(|| {
                let done: Vec<_> = population
                    .robots()
                    .par_iter()
                    .enumerate()
                    .map(|(slot, r)| evaluate(search, r.clone(), 0, slot).distance_m)
                    .collect();
                black_box(done)
            })
        });
    }
    let candidate = Candidate {
        merged: true,
        by_robot: true,
        threads: cores(),
    };
    group.bench_function("bare, merged boxes, per-robot effort", |b| {
        b.iter_batched(
            || worlds(&population, candidate),
            |mut worlds| {
                run_all(&mut worlds, steps_in(20.0), candidate.threads);
                black_box(worlds)
            },
            BatchSize::PerIteration,
        )
    });
    group.finish();
}

/// What a default `evolve` does first: generation 0 of `evolve --seed 21`'s run 0, 36 random
/// robots, each scored on its drops for 20 s, the leader confirmed at four times the effort
/// (the search's own pool on every core); at the default 3 drops and at one.
fn default_evolve(c: &mut Criterion) {
    use watchmaker::breeding::{DROPS_DEFAULT, SearchPlan};
    use watchmaker::runs::search::{Prune, Search, Watch, run, run_seed};
    let search = |drops| Search {
        settings: Settings {
            seed: run_seed(21, 0),
            ..Settings::default()
        },
        plan: SearchPlan {
            population: 36,
            generations: 0,
            seconds: 20.0,
            fitness: watchmaker::breeding::Fitness::Distance,
            drops,
        },
        from: None,
        threads: cores(),
        effort: SolverEffort::Rule,
        prune: Prune::Hopeless,
    };
    let mut group = c.benchmark_group("evolve --seed 21, generation 0 (36 random robots, 20 s)");
    group.sample_size(10);
    for (name, drops) in [
        ("3 drops and the confirmation", DROPS_DEFAULT),
        ("1 drop and the confirmation", 1),
    ] {
        let search = search(drops);
        group.bench_function(name, |b| {
            b.iter(|| black_box(run(&search, &Watch::default(), None, |_| {}).map(|s| s.lines)))
        });
    }
    group.finish();
}

/// One robot of each size class alone for 20 s at the rule, as `evolve` scores one drop:
/// criterion's throughput is its physics steps, so its time per element is the time of one
/// 1/60 s step. The robots are of seed 21's default `evolve` (benches/data/).
fn robots_alone(c: &mut Criterion) {
    use watchmaker::sim::{Dropping, alone_app};
    let mut group = c.benchmark_group("one robot alone, 20 s at the rule");
    group.sample_size(10);
    group.throughput(criterion::Throughput::Elements(steps_in(20.0)));
    for (name, file) in SIZE_CLASSES {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("benches/data")
            .join(file);
        let saved = watchmaker::files::load(&path).expect("the bench's genome");
        let settings = Settings {
            params: saved.params(),
            controller: saved.controller,
            ..Settings::default()
        };
        let individual = watchmaker::model::Individual::grow(saved.genome.clone(), saved.params());
        let dropping = Dropping::nth(SolverEffort::Rule, &individual, 0, 1);
        group.bench_function(name, |b| {
            b.iter_batched(
                || alone_app(settings, individual.clone(), dropping),
                |mut app| {
                    run_steps(&mut app, steps_in(20.0));
                    black_box(app)
                },
                BatchSize::PerIteration,
            )
        });
    }
    group.finish();
}

/// The size classes' robots: a name for the row and its genome file in benches/data/.
const SIZE_CLASSES: [(&str, &str); 3] = [
    ("2 joints", "robot-2-joints.ron"),
    ("about 20 joints", "robot-20-joints.ron"),
    ("about 60 joints", "robot-60-joints.ron"),
];

/// Each task's arena under generation 0 of seed 1: the nine robots in the app, 11 s, every
/// core (flat is the `gen0 seed1` group's `bevy headless` row, run again here beside them).
fn tasks(c: &mut Criterion) {
    let mut group = c.benchmark_group("gen0 seed1 on each task, 11 s");
    group.sample_size(10);
    for task in Task::ALL {
        let population = Population::random(Settings {
            seed: 1,
            task,
            ..Settings::default()
        });
        group.bench_function(task.name(), |b| bench_headless(b, &population));
    }
    group.finish();
}

criterion_group!(
    benches,
    simulation,
    evaluations,
    default_evolve,
    robots_alone,
    tasks
);
criterion_main!(benches);
