//! Picking a parent by a pick (farthest, random or a slot) instead of by eye (`headless --pick`, and a trial's ranking):
//! the robot number, the farthest honest robot, or one at random from the generation's seed.

use crate::model::{GENERATION_SIZE, slot_rng};
use rand::RngExt;
use std::fmt;
use std::str::FromStr;

/// How the parent of the next generation is chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Pick {
    /// Robot 1..=9 (stored 0-based).
    Slot(usize),
    /// The largest distance since the oscillation began, of what the task scores (the robot,
    /// or on the push arena its ball); unstable robots never win, and
    /// one whose joints gave way (past a stop, or apart) wins only when every robot's did.
    Farthest,
    /// Uniformly, from a stream of the generation's seed.
    Random,
}

#[derive(Debug, thiserror::Error, PartialEq, Eq)]
#[error("'{0}' is not a robot 1..=9, 'farthest' or 'random'")]
pub struct PickError(String);

impl FromStr for Pick {
    type Err = PickError;

    fn from_str(s: &str) -> Result<Self, PickError> {
        match s {
            "farthest" => Ok(Pick::Farthest),
            "random" => Ok(Pick::Random),
            _ => match s.parse::<usize>() {
                Ok(k @ 1..=GENERATION_SIZE) => Ok(Pick::Slot(k - 1)),
                _ => Err(PickError(s.to_string())),
            },
        }
    }
}

impl fmt::Display for Pick {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Pick::Slot(k) => write!(f, "{}", k + 1),
            Pick::Farthest => f.write_str("farthest"),
            Pick::Random => f.write_str("random"),
        }
    }
}

/// What a pick reads of a robot's run.
pub trait Performance {
    /// Horizontal travel since the gait began of what the task scores, metres: the robot's
    /// centre of mass, or on the push arena its ball.
    fn scored_m(&self) -> f32;
    /// The solver blew it up, and it was frozen.
    fn unstable(&self) -> bool;
    /// A joint passed its stop or came apart: the run is not to be trusted.
    fn joints_gave_way(&self) -> bool;
}

/// The 0-based slot `chosen` picks; `seed` is the generation's.
pub fn pick(chosen: Pick, robots: &[impl Performance], seed: u64) -> usize {
    match chosen {
        Pick::Slot(k) => k.min(robots.len().saturating_sub(1)),
        Pick::Farthest => farthest_first(robots)
            .into_iter()
            .find(|&k| !robots[k].unstable())
            .unwrap_or(0),
        // Stream 9 of the generation's seed: slots 0..9 use streams 0..9 for their draws.
        Pick::Random => slot_rng(seed, GENERATION_SIZE).random_range(0..robots.len().max(1)),
    }
}

/// Slots best first as the farthest pick ranks them: stable robots before unstable ones, those whose
/// joints held before those whose did not, then the larger displacement, and ties to the
/// lower number, so the order is reproducible.
pub fn farthest_first(robots: &[impl Performance]) -> Vec<usize> {
    let key = |k: usize| (!robots[k].unstable(), !robots[k].joints_gave_way());
    let mut slots: Vec<usize> = (0..robots.len()).collect();
    slots.sort_by(|&a, &b| {
        key(b)
            .cmp(&key(a))
            .then(robots[b].scored_m().total_cmp(&robots[a].scored_m()))
            .then(a.cmp(&b))
    });
    slots
}
