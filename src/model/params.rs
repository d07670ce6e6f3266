//! What both encodings' development and mutation take: the development limits (SPEC 4's `T`
//! and `S`, SPEC 11's module cap) and the mutation rate (SPEC 5, 11). Neither encoding owns
//! them, so neither imports the other.

use serde::{Deserialize, Serialize};
use std::ops::RangeInclusive;

/// Nodes a direct genome expresses at most, unless a setting says otherwise (seeds/003 used
/// 5, 10 and 20).
pub const DEFAULT_MAX_MODULES: usize = 20;
/// The most nodes a direct genome file may hold.
pub const MAX_NODES: usize = 1000;

/// The paper's limits for the blind watchmaker: 20 steps, 10 stem cells.
pub const DEFAULT_MAX_STEPS: usize = 20;
pub const DEFAULT_MAX_STEM_CELLS: usize = 10;
/// Upper bounds a user may set. Each stem adds at most two cells a step, so an organism stays
/// below 1 + 2 * S * T cells (80 001 here).
pub const MAX_STEPS_LIMIT: usize = 200;
pub const MAX_STEM_CELLS_LIMIT: usize = 200;

/// Development parameters: `T` and `S` of SPEC 4, and the modules a direct genome may
/// express (SPEC 11; files from before it mean the default).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct DevParams {
    pub max_steps: usize,
    pub max_stem_cells: usize,
    #[serde(default = "default_max_modules")]
    pub max_modules: usize,
}

pub(crate) fn default_max_modules() -> usize {
    DEFAULT_MAX_MODULES
}

impl Default for DevParams {
    fn default() -> Self {
        DevParams {
            max_steps: DEFAULT_MAX_STEPS,
            max_stem_cells: DEFAULT_MAX_STEM_CELLS,
            max_modules: DEFAULT_MAX_MODULES,
        }
    }
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ParamsError {
    #[error("max_steps = {0} is outside 1..={MAX_STEPS_LIMIT}")]
    Steps(usize),
    #[error("max_stem_cells = {0} is outside 1..={MAX_STEM_CELLS_LIMIT}")]
    Stems(usize),
    #[error("max_modules = {0} is outside 1..={MAX_NODES}")]
    Modules(usize),
}

impl DevParams {
    pub fn new(max_steps: usize, max_stem_cells: usize) -> Result<Self, ParamsError> {
        let p = DevParams {
            max_steps,
            max_stem_cells,
            max_modules: DEFAULT_MAX_MODULES,
        };
        p.validate()?;
        Ok(p)
    }

    pub fn validate(&self) -> Result<(), ParamsError> {
        if !(1..=MAX_STEPS_LIMIT).contains(&self.max_steps) {
            return Err(ParamsError::Steps(self.max_steps));
        }
        if !(1..=MAX_STEM_CELLS_LIMIT).contains(&self.max_stem_cells) {
            return Err(ParamsError::Stems(self.max_stem_cells));
        }
        if !(1..=MAX_NODES).contains(&self.max_modules) {
            return Err(ParamsError::Modules(self.max_modules));
        }
        Ok(())
    }
}

/// The paper's "10% of the genome".
pub const DEFAULT_RATE: f64 = 0.10;
/// Allowed rates. The floor keeps "mutate again until it differs" quick: at 1e-4 a whole
/// genome of ~7800 genes is left untouched with probability e^-0.78 ~ 0.46.
pub const RATE_RANGE: RangeInclusive<f64> = 1e-4..=1.0;

/// A mutation rate known to be in [`RATE_RANGE`].
#[derive(Clone, Copy, Debug, PartialEq, PartialOrd, Serialize, Deserialize)]
#[serde(try_from = "f64", into = "f64")]
pub struct MutationRate(f64);

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("mutation rate {0:?} is outside [{lo}, {hi:?}]", lo = *RATE_RANGE.start(), hi = *RATE_RANGE.end())]
pub struct RateError(pub f64);

impl MutationRate {
    pub fn new(rate: f64) -> Result<Self, RateError> {
        if RATE_RANGE.contains(&rate) {
            Ok(MutationRate(rate))
        } else {
            Err(RateError(rate))
        }
    }

    pub fn get(self) -> f64 {
        self.0
    }
}

impl Default for MutationRate {
    fn default() -> Self {
        MutationRate(DEFAULT_RATE)
    }
}

impl TryFrom<f64> for MutationRate {
    type Error = RateError;
    fn try_from(v: f64) -> Result<Self, RateError> {
        MutationRate::new(v)
    }
}

impl From<MutationRate> for f64 {
    fn from(r: MutationRate) -> f64 {
        r.0
    }
}
