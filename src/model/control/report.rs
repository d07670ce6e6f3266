//! What `control` reports of every tick: each hinge's target, the angle and the senses it read
//! (SPEC 12's, for every controller, though only Sensing acts on them) and its signal.

use super::drives::{HingeDrive, sense_and_tick};
use super::grn_hinge::clock_x;
use super::sensing::{BodyReading, BodySenses, Neighbours, Senses, neighbour_mean};
use crate::model::body::BodyPlan;
use crate::model::grn::Growth;
use crate::model::timing::{SETTLE_STEPS, STEPS_PER_TICK, TICK_HZ};
use std::collections::HashMap;

/// One hinge at one tick, as the tick left it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TickRecord {
    pub target_rad: f64,
    /// The angle it read before the tick.
    pub angle_rad: f64,
    pub senses: Senses,
    pub signal: f64,
}

/// How a robot's hinges are wired for their senses: their neighbours and the birth times
/// their clocks are shifted by (0 for a hinge without a birth, a direct genome's servo).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Wiring {
    pub neighbours: Neighbours,
    pub x_birth: Vec<f64>,
}

impl Wiring {
    pub fn of(plan: &BodyPlan, growth: Option<&Growth>) -> Wiring {
        Wiring {
            neighbours: Neighbours::of(plan),
            x_birth: growth.map_or_else(Vec::new, |g| g.births.iter().map(|b| b.x_birth).collect()),
        }
    }
}

/// The tick at physics step `step` (t = 5 s + n/20 s) of a robot's drives, given as (hinge
/// number, drive): every hinge reads `reading` and its neighbours' signals of the tick
/// before, the Sensing hinges tick on what they read, the others run their own tick, and each
/// is reported. A drive that does not act on its senses is reported with what it read.
pub fn reported_tick(
    drives: &mut [(usize, &mut HingeDrive)],
    wiring: &Wiring,
    step: u64,
    reading: impl Fn(usize) -> BodyReading,
) -> Vec<TickRecord> {
    let tick = (step - SETTLE_STEPS) / STEPS_PER_TICK;
    let signals: HashMap<usize, f64> = drives.iter().map(|(h, d)| (*h, d.signal())).collect();
    let read: Vec<(BodyReading, Senses)> = drives
        .iter()
        .map(|(h, _)| {
            let body = reading(*h);
            let heard = neighbour_mean(wiring.neighbours.of_hinge(*h), &signals);
            let clock = clock_x(tick, wiring.x_birth.get(*h).copied().unwrap_or(0.0));
            (
                body,
                Senses {
                    clock_x: clock,
                    body: BodySenses::new(body, heard),
                },
            )
        })
        .collect();
    sense_and_tick(drives.iter_mut().map(|(h, d)| (*h, &mut **d)), step, |h, _| {
        reading(h)
    });
    drives
        .iter_mut()
        .zip(read)
        .map(|((_, d), (body, senses))| TickRecord {
            target_rad: d.target(step),
            angle_rad: body.angle_rad,
            senses: d.sensing().and_then(|s| s.senses()).unwrap_or(senses),
            signal: d.signal(),
        })
        .collect()
}

/// Every hinge's records (birth order) at every tick of `seconds` from t = 5 s, without
/// physics: the ideal servo (the angle is the target of the tick before) on flat ground.
pub fn reported_ticks(mut drives: Vec<HingeDrive>, wiring: &Wiring, seconds: f64) -> Vec<Vec<TickRecord>> {
    let ticks = (seconds * TICK_HZ as f64).round() as u64;
    let mut out = vec![Vec::new(); drives.len()];
    let mut before = vec![0.0; drives.len()];
    for n in 0..ticks {
        let mut pairs: Vec<(usize, &mut HingeDrive)> = drives.iter_mut().enumerate().collect();
        let ideal = |h: usize| BodyReading {
            angle_rad: before[h],
            touch: true,
        };
        let records = reported_tick(&mut pairs, wiring, SETTLE_STEPS + n * STEPS_PER_TICK, ideal);
        for ((hinge, r), last) in out.iter_mut().zip(records).zip(before.iter_mut()) {
            *last = r.target_rad;
            hinge.push(r);
        }
    }
    out
}
