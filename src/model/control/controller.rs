//! Which controller drives a lineage's hinges (SPEC 9), by name, and the limits every
//! controller's targets share.

use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_3;

/// The largest target: the hinge's stop.
pub const TARGET_LIMIT_RAD: f64 = FRAC_PI_3;
/// A hinge is moving when its target ranges over more than this in the second cycle.
pub const MOVING_RANGE_RAD: f64 = 0.3;
/// The second cycle, `[11 s, 17 s)`, in physics steps.
pub const MOVING_WINDOW_STEPS: std::ops::Range<u64> = 660..1020;

/// A lineage's controller; files that name none mean the paper's.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Controller {
    #[default]
    Oscillator,
    Grn,
    Sine,
    Sensing,
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown controller {0:?} (oscillator, grn, sine or sensing)")]
pub struct UnknownController(pub String);

impl Controller {
    pub const ALL: [Controller; 4] = [
        Controller::Oscillator,
        Controller::Grn,
        Controller::Sine,
        Controller::Sensing,
    ];

    /// The name on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Controller::Oscillator => "oscillator",
            Controller::Grn => "grn",
            Controller::Sine => "sine",
            Controller::Sensing => "sensing",
        }
    }
}

impl std::fmt::Display for Controller {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for Controller {
    type Err = UnknownController;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Controller::ALL
            .into_iter()
            .find(|c| c.name().eq_ignore_ascii_case(s) || format!("{c:?}") == s)
            .ok_or_else(|| UnknownController(s.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn controllers_read_their_names() {
        for c in Controller::ALL {
            assert_eq!(c.name().parse::<Controller>(), Ok(c));
            assert_eq!(format!("{c:?}").parse::<Controller>(), Ok(c));
        }
        assert!("square".parse::<Controller>().is_err());
    }
}
