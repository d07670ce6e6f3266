//! The paper's open-loop controller (SPEC 6): every hinge on the same square wave.

use super::controller::TARGET_LIMIT_RAD;
use crate::model::timing::{CYCLE_S, SETTLE_S};

/// The paper's square wave (SPEC 6) for hinge number `hinge` at `t` seconds.
pub fn square_wave(t: f64, hinge: usize) -> f64 {
    if t < SETTLE_S {
        return 0.0;
    }
    let first_half = (t - SETTLE_S).rem_euclid(CYCLE_S) < CYCLE_S / 2.0;
    let target = if first_half {
        -TARGET_LIMIT_RAD
    } else {
        TARGET_LIMIT_RAD
    };
    if hinge % 3 == 2 { -target } else { target }
}
