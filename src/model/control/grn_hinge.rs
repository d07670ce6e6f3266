//! The GRN controller (SPEC 9.2): the robot's own network running on in each hinge from the
//! state of the stem cell that made it, its inputs read from the hormone surfaces along a
//! 6 s clock.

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
    /// (chromosome index, the 11 x 11 checkpoints) of each input protein.
    inputs: Vec<(usize, Vec<f64>)>,
    max_stem_cells: usize,
}

impl Network {
    pub fn new(genome: &GrnGenome, max_stem_cells: usize) -> Arc<Network> {
        let grn = Grn::new(genome);
        let inputs = grn
            .inputs()
            .iter()
            .map(|&(index, id)| (index, genome.surface(id).to_vec()))
            .collect();
        Arc::new(Network {
            grn,
            inputs,
            max_stem_cells,
        })
    }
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
        let tau = self.ticks as f64 / TICK_HZ as f64;
        let x = (1.0 - (2.0 * PI * (tau / CYCLE_S + self.x_birth)).cos()) / 2.0;
        let wx = hormones::bernstein(x);
        for (index, grid) in &self.net.inputs {
            let z = hormones::surface_of(grid, &wx, &self.wy);
            self.state[*index] = ((z + 1.0) / 2.0).clamp(0.0, 1.0);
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
