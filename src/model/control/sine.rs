//! The sine controller (SPEC 9.3): a sinusoid per hinge, its amplitude and phase read from the
//! hinge's birth state.

use super::controller::TARGET_LIMIT_RAD;
use crate::model::grn::{HingeBirth, OUTPUT_COUNT};
use crate::model::timing::{CYCLE_S, SETTLE_S};
use serde::Serialize;
use std::f64::consts::PI;

/// A hinge's sinusoid (SPEC 9.3).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Sinusoid {
    pub amplitude_rad: f64,
    pub phase_rad: f64,
}

impl Sinusoid {
    pub fn of(birth: &HingeBirth) -> Sinusoid {
        let o = &birth.state[..OUTPUT_COUNT];
        let all: f64 = o.iter().sum();
        let turns: f64 = o[5..9].iter().sum();
        let share = if all > 0.0 { turns / all } else { 0.0 };
        let strongest = o[..5].iter().fold(0.0_f64, |m, &c| m.max(c));
        let amplitude_rad = if strongest > 0.0 {
            TARGET_LIMIT_RAD * o[4] / strongest
        } else {
            0.0
        };
        Sinusoid {
            amplitude_rad,
            phase_rad: 2.0 * PI * (share + birth.x_birth),
        }
    }

    pub fn target(&self, t: f64) -> f64 {
        if t < SETTLE_S {
            return 0.0;
        }
        self.amplitude_rad * (2.0 * PI * (t - SETTLE_S) / CYCLE_S + self.phase_rad).sin()
    }
}
