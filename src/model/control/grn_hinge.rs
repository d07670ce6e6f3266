//! The GRN controller (SPEC 9.2): the robot's own network running on in each hinge from the
//! state of the stem cell that made it, its inputs read from the hormone surfaces along a
//! 6 s clock. Under Sensing (SPEC 12) the same hinge reads some inputs from its body instead.

use super::controller::TARGET_LIMIT_RAD;
use crate::model::grn::hormones::{self, ORDER};
use crate::model::grn::{Grn, GrnGenome, HingeBirth, Scratch};
use crate::model::timing::{CYCLE_S, SETTLE_STEPS, STEPS_PER_TICK, TICK_HZ};
use std::f64::consts::PI;
use std::sync::Arc;

/// GRN steps per tick (SPEC 9.2).
pub const GRN_STEPS_PER_TICK: usize = 5;

/// What the hinges of one robot share under the GRN controller: its network and the hormone
/// surfaces of its input proteins.
#[derive(Debug)]
pub struct Network {
    grn: Grn,
    inputs: Vec<Input>,
    max_stem_cells: usize,
}

impl Network {
    pub fn new(genome: &GrnGenome, max_stem_cells: usize) -> Arc<Network> {
        let grn = Grn::new(genome);
        let inputs = grn
            .inputs()
            .iter()
            .map(|&(index, id)| Input {
                index,
                id,
                surface: genome.surface(id).to_vec(),
            })
            .collect();
        Arc::new(Network {
            grn,
            inputs,
            max_stem_cells,
        })
    }
}

/// SPEC 9.2's clock at tick `tick` of a hinge born at hormone time `x_birth`: 0 -> 1 -> 0
/// every 6 s, shifted by the birth time.
pub fn clock_x(tick: u64, x_birth: f64) -> f64 {
    let tau = tick as f64 / TICK_HZ as f64;
    (1.0 - (2.0 * PI * (tau / CYCLE_S + x_birth)).cos()) / 2.0
}

/// An input protein: where it sits in the state, its identifier (which sense it reads under
/// Sensing) and its hormone surface's 11 x 11 checkpoints.
#[derive(Debug)]
struct Input {
    index: usize,
    id: u8,
    surface: Vec<f64>,
}

/// One hinge's copy of the robot's GRN (SPEC 9.2), ticking at 20 Hz from 5 s.
#[derive(Clone, Debug)]
pub struct GrnHinge {
    net: Arc<Network>,
    state: Vec<f64>,
    x_birth: f64,
    /// The Bernstein weights of the hinge's `y = s / (S - 1)`.
    wy: [f64; ORDER + 1],
    /// Ticks run so far.
    ticks: u64,
    target: f64,
    scratch: Scratch,
}

impl GrnHinge {
    pub fn new(net: Arc<Network>, birth: &HingeBirth) -> GrnHinge {
        let wy = hormones::bernstein(hormones::axis(birth.stem as usize, net.max_stem_cells));
        GrnHinge {
            net,
            state: birth.state.clone(),
            x_birth: birth.x_birth,
            wy,
            ticks: 0,
            target: 0.0,
            scratch: Scratch::default(),
        }
    }

    /// The target for physics step `step`: every tick due by then is run, in order, so a
    /// caller may skip steps but never go back.
    pub fn target(&mut self, step: u64) -> f64 {
        if step < SETTLE_STEPS {
            return 0.0;
        }
        let due = (step - SETTLE_STEPS) / STEPS_PER_TICK + 1;
        while self.ticks < due {
            self.tick();
        }
        self.target
    }

    fn tick(&mut self) {
        self.run_tick(|_| None);
    }

    /// Ticks run so far.
    pub(super) fn ticks(&self) -> u64 {
        self.ticks
    }

    /// The target of the last tick (0 before the first).
    pub(super) fn held_target(&self) -> f64 {
        self.target
    }

    /// SPEC 9.2's clock x at the next tick.
    pub(super) fn clock_x(&self) -> f64 {
        clock_x(self.ticks, self.x_birth)
    }

    /// SPEC 12's signal after the last tick: `c7 / (c7 + c8)`, 0.5 when both are 0.
    pub fn signal(&self) -> f64 {
        let (top, bottom) = (self.state[7], self.state[8]);
        if top + bottom > 0.0 {
            top / (top + bottom)
        } else {
            0.5
        }
    }

    /// One tick: every input reads what `sensed` gives for its identifier (under Sensing,
    /// the sense it chooses), else its hormone surface at the clock; then 5 GRN steps and the
    /// target from c5, c6.
    pub(super) fn run_tick(&mut self, sensed: impl Fn(u8) -> Option<f64>) {
        let wx = hormones::bernstein(self.clock_x());
        for input in &self.net.inputs {
            let read = sensed(input.id);
            self.state[input.index] = read.unwrap_or_else(|| {
                let z = hormones::surface_of(&input.surface, &wx, &self.wy);
                ((z + 1.0) / 2.0).clamp(0.0, 1.0)
            });
        }
        self.net
            .grn
            .run(&mut self.state, GRN_STEPS_PER_TICK, &mut self.scratch);
        let (right, left) = (self.state[5], self.state[6]);
        self.target = if right + left > 0.0 {
            TARGET_LIMIT_RAD * (right - left) / (right + left)
        } else {
            0.0
        };
        self.ticks += 1;
    }
}
