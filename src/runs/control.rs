//! Every hinge's target at every 20 Hz tick from t = 5 s, with the angle and senses it read
//! (SPEC 12) and the signal it published: worked out from the genome alone (no physics, the
//! ideal servo on flat ground), or from the robot run alone in its world as `evolve` scores
//! it. What `control` prints and what an export gives a builder to program.

use crate::breeding::Settings;
use crate::model::{self, Controller, Gait, Individual, TICK_HZ, Task, TickRecord, Wiring, reported_ticks};
use crate::sim::arena::{DropSide, DropTurn, Robot};
use crate::sim::controller::TickLog;
use crate::sim::monitor::{RobotMeasure, measured_robots};
use crate::sim::physics::steps_in;
use crate::sim::solver::SolverEffort;
use crate::sim::{Dropping, alone_app, run_steps};
use bevy::prelude::{Entity, With};
use serde::Serialize;

/// The `control --json` document.
#[derive(Serialize)]
pub struct ControlDocument {
    pub controller: Controller,
    /// The learned gait that drives the hinges instead, when the robot has one.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gait: Option<Gait>,
    pub tick_hz: u64,
    pub start_s: f64,
    /// Whether the ticks ran in the robot's world (`--sim`): then only its jointed actuated
    /// hinges are listed, the others have nothing to drive.
    pub physics: bool,
    /// The task the robot ran on (`--sim` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub task: Option<Task>,
    /// How the run in the robot's world went (`--sim` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub run: Option<SimulatedRun>,
    /// Where its centre of mass was before each tick (`--sim` only).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub centre_of_mass_m: Vec<[f32; 3]>,
    /// Where the push arena's ball was before each tick (`--sim` on push only).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub ball_m: Vec<[f32; 3]>,
    /// What `evolve` would score this drop (`--sim` only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fitness: Option<DropFitness>,
    pub hinges: Vec<HingeTicks>,
}

/// The robot's run in its world: how it landed and how far it went.
#[derive(Serialize)]
pub struct SimulatedRun {
    pub drop: DropSide,
    /// Horizontal distance its centre of mass went from t = 5 s, as `evolve` scores a drop.
    pub distance_m: f64,
    /// Whether a hinge passed its stop or came apart, or the robot went unstable: then
    /// `evolve` would score it 0.
    pub flagged: bool,
}

/// A drop as `evolve` scores it under each fitness its task has: 0 when flagged.
#[derive(Serialize)]
pub struct DropFitness {
    pub distance: f64,
    /// How far the ball went from t = 5 s (the push arena only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub push: Option<f64>,
}

#[derive(Serialize)]
pub struct HingeTicks {
    /// Birth order.
    pub hinge: usize,
    /// Its block in the body plan.
    pub block: usize,
    /// The stem cell that made it (none for a direct genome's servo).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stem: Option<u32>,
    pub actuated: bool,
    pub moving: bool,
    /// The other actuated hinges that join one of its two bodies.
    pub neighbours: Vec<usize>,
    pub targets_rad: Vec<f64>,
    /// The angle it read before each tick.
    pub angle_rad: Vec<f64>,
    /// `[clock_x, angle, touch, neighbours]` at each tick: SPEC 9.2's clock x (each clock
    /// input reads its own surface there) and the three body senses in [0, 1].
    pub senses: Vec<[f64; 4]>,
    pub signal: Vec<f64>,
}

impl ControlDocument {
    /// Every hinge of `individual`'s body at every tick of `seconds` from t = 5 s, without
    /// physics.
    pub fn of(controller: Controller, individual: &Individual, seconds: f64) -> Self {
        let controller = individual.genome.controller(controller);
        let wiring = Wiring::of(&individual.body_plan, individual.genome.growth());
        let records = reported_ticks(individual.drives(controller), &wiring, seconds);
        let ticks = records.into_iter().enumerate().collect();
        ControlDocument::with(controller, individual, &wiring, ticks, false)
    }

    /// The robot alone in its world for 5 s and `seconds` more, dropped as `evolve` drops
    /// it first (unturned, at the rule's effort) but landing `side` up: its jointed actuated
    /// hinges' ticks, and how far it went.
    pub fn simulated(
        controller: Controller,
        task: Task,
        individual: &Individual,
        seconds: f64,
        side: DropSide,
    ) -> Self {
        let controller = individual.genome.controller(controller);
        let settings = Settings {
            controller,
            task,
            ..Settings::default()
        };
        let dropping = Dropping {
            effort: SolverEffort::Rule,
            turn: DropTurn::default(),
            side,
        };
        let mut app = alone_app(settings, individual.clone(), dropping);
        let ran = run_logged(&mut app, individual, seconds);
        let ticks = ran.hinges.into_iter().collect();
        let measured = measured_robots(app.world_mut());
        let (run, fitness) = measured.first().map(|(_, m)| scored(m, side)).unzip();
        ControlDocument {
            task: Some(task),
            run,
            centre_of_mass_m: ran.centre_of_mass.iter().map(|p| p.to_array()).collect(),
            ball_m: ran.ball.iter().map(|p| p.to_array()).collect(),
            fitness,
            ..ControlDocument::with(controller, individual, &ran.wiring, ticks, true)
        }
    }

    fn with(
        controller: Controller,
        individual: &Individual,
        wiring: &Wiring,
        ticks: Vec<(usize, Vec<TickRecord>)>,
        physics: bool,
    ) -> Self {
        let (grown, plan) = (&individual.genome, &individual.body_plan);
        let moving = model::moving(individual.drives(controller));
        let motors = plan.motors_per_hinge();
        let blocks = plan.hinges();
        let neighbours = &wiring.neighbours;
        let hinges = ticks
            .into_iter()
            .map(|(hinge, records)| HingeTicks {
                hinge,
                block: blocks[hinge],
                stem: grown.growth().map(|g| g.births[hinge].stem),
                actuated: motors[hinge] > 0,
                moving: motors[hinge] > 0 && moving[hinge],
                neighbours: neighbours.of_hinge(hinge).to_vec(),
                targets_rad: records.iter().map(|r| r.target_rad).collect(),
                angle_rad: records.iter().map(|r| r.angle_rad).collect(),
                senses: records.iter().map(|r| senses_row(r.senses)).collect(),
                signal: records.iter().map(|r| r.signal).collect(),
            })
            .collect();
        ControlDocument {
            controller,
            gait: individual.gait.clone(),
            tick_hz: TICK_HZ,
            start_s: model::SETTLE_S,
            physics,
            task: None,
            run: None,
            centre_of_mass_m: Vec::new(),
            ball_m: Vec::new(),
            fitness: None,
            hinges,
        }
    }
}

/// `app`'s robot run for 5 s and `seconds` more with a tick log on it: the log.
fn run_logged(app: &mut bevy::app::App, individual: &Individual, seconds: f64) -> TickLog {
    app.update();
    let robot = app
        .world_mut()
        .query_filtered::<Entity, With<Robot>>()
        .iter(app.world())
        .next();
    let log = TickLog {
        wiring: Wiring::of(&individual.body_plan, individual.genome.growth()),
        ..TickLog::default()
    };
    if let Some(robot) = robot {
        app.world_mut().entity_mut(robot).insert(log.clone());
    }
    run_steps(app, model::SETTLE_STEPS + steps_in(seconds));
    robot
        .and_then(|r| app.world_mut().entity_mut(r).take::<TickLog>())
        .unwrap_or(log)
}

/// How the drop landed `side` up went, and what `evolve` would score it (0 when flagged).
fn scored(m: &RobotMeasure, side: DropSide) -> (SimulatedRun, DropFitness) {
    let flagged = m.unstable() || m.joints_gave_way();
    let score = |metres: f32| if flagged { 0.0 } else { f64::from(metres) };
    let run = SimulatedRun {
        drop: side,
        distance_m: f64::from(m.displacement_m),
        flagged,
    };
    let fitness = DropFitness {
        distance: score(m.displacement_m),
        push: m.ball.map(|b| score(b.displacement_m)),
    };
    (run, fitness)
}

fn senses_row(s: model::Senses) -> [f64; 4] {
    [s.clock_x, s.body.angle, s.body.touch, s.body.neighbours]
}
