//! A learned gait (SPEC 14): a period for the robot and a sinusoid per actuated hinge, and
//! the vector of numbers CMA-ES searches over for it.

use super::controller::TARGET_LIMIT_RAD;
use super::sine::Sinusoid;
use crate::model::timing::{CYCLE_S, SETTLE_S};
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};
use std::ops::RangeInclusive;

/// The periods a gait may have, in seconds.
pub const GAIT_PERIOD_S: RangeInclusive<f64> = 1.0..=12.0;

/// One actuated hinge's part of a gait: its number (birth order), amplitude and phase.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct GaitHinge {
    pub hinge: usize,
    pub amplitude: f64,
    pub phase: f64,
}

/// A robot's learned gait: every hinge it names follows `amplitude * sin(2 pi (t - 5) / P +
/// phase)` from the settle on; a hinge it does not name is held at 0.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Gait {
    pub period_s: f64,
    pub hinges: Vec<GaitHinge>,
}

/// A hinge as a gait drives it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct GaitWave {
    pub amplitude_rad: f64,
    pub phase_rad: f64,
    pub period_s: f64,
}

impl GaitWave {
    pub fn target(&self, t: f64) -> f64 {
        if t < SETTLE_S {
            return 0.0;
        }
        self.amplitude_rad * (2.0 * PI * (t - SETTLE_S) / self.period_s + self.phase_rad).sin()
    }
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum GaitError {
    #[error("a gait's period must be {lo}..={hi} s, not {0}", lo = *GAIT_PERIOD_S.start(), hi = *GAIT_PERIOD_S.end())]
    Period(String),
    #[error("a gait's amplitude must be 0..=pi/3, not {0} (hinge {1})")]
    Amplitude(String, usize),
    #[error("a gait's phase must be finite, not {0} (hinge {1})")]
    Phase(String, usize),
    #[error("a gait names hinge {0} twice")]
    Twice(usize),
    #[error("the gait names hinge {hinge}, and the body has {hinges} hinges")]
    NoSuchHinge { hinge: usize, hinges: usize },
}

impl Gait {
    /// SPEC 14's map from a vector of 2n + 1 numbers to a gait of the `actuated` hinges (n of
    /// them, in birth order); every number is taken, none refused.
    pub fn of_vector(x: &[f64], actuated: &[usize]) -> Gait {
        let unit = |v: f64| v.clamp(0.0, 1.0);
        let at = |i: usize| x.get(i).copied().unwrap_or(0.0);
        let hinges = actuated
            .iter()
            .enumerate()
            .map(|(i, &hinge)| GaitHinge {
                hinge,
                amplitude: TARGET_LIMIT_RAD * unit(at(2 * i + 1)),
                phase: TAU * (at(2 * i + 2) - at(2 * i + 2).floor()),
            })
            .collect();
        Gait {
            period_s: *GAIT_PERIOD_S.start() + (*GAIT_PERIOD_S.end() - *GAIT_PERIOD_S.start()) * unit(at(0)),
            hinges,
        }
    }

    /// A vector that [`Gait::of_vector`] maps to this gait (for the `actuated` hinges; one it
    /// does not name starts at SPEC 14's pi/6 and pi).
    pub fn vector(&self, actuated: &[usize]) -> Vec<f64> {
        let mut x =
            vec![(self.period_s - *GAIT_PERIOD_S.start()) / (*GAIT_PERIOD_S.end() - *GAIT_PERIOD_S.start())];
        for hinge in actuated {
            let (amplitude, phase) = self
                .hinges
                .iter()
                .find(|h| h.hinge == *hinge)
                .map_or((PI / 6.0, PI), |h| (h.amplitude, h.phase));
            x.push(amplitude / TARGET_LIMIT_RAD);
            x.push(phase.rem_euclid(TAU) / TAU);
        }
        x
    }

    /// SPEC 14's start where the robot has no gait of its own: 6 s, pi/6 and pi per hinge.
    pub fn start(actuated: &[usize]) -> Gait {
        Gait::of_sinusoids(actuated.iter().map(|&hinge| {
            (
                hinge,
                Sinusoid {
                    amplitude_rad: PI / 6.0,
                    phase_rad: PI,
                },
            )
        }))
    }

    /// The gait of a robot whose hinges run sinusoids of the 6 s cycle (the sine controller,
    /// a direct genome), given as (hinge, sinusoid).
    pub fn of_sinusoids(sinusoids: impl IntoIterator<Item = (usize, Sinusoid)>) -> Gait {
        let hinges = sinusoids
            .into_iter()
            .map(|(hinge, s)| GaitHinge {
                hinge,
                amplitude: s.amplitude_rad.clamp(0.0, TARGET_LIMIT_RAD),
                phase: s.phase_rad.rem_euclid(TAU),
            })
            .collect();
        Gait {
            period_s: CYCLE_S,
            hinges,
        }
    }

    /// The wave hinge `hinge` follows: none for a hinge the gait does not name.
    pub fn wave(&self, hinge: usize) -> Option<GaitWave> {
        self.hinges.iter().find(|h| h.hinge == hinge).map(|h| GaitWave {
            amplitude_rad: h.amplitude,
            phase_rad: h.phase,
            period_s: self.period_s,
        })
    }

    /// Its numbers within SPEC 14's ranges, each hinge named once and within a body of
    /// `hinges` hinges (what a file must hold).
    pub fn validate(&self, hinges: usize) -> Result<(), GaitError> {
        let (lo, hi) = (*GAIT_PERIOD_S.start(), *GAIT_PERIOD_S.end());
        if !(lo..=hi).contains(&self.period_s) {
            return Err(GaitError::Period(self.period_s.to_string()));
        }
        let mut seen = std::collections::BTreeSet::new();
        for h in &self.hinges {
            if !(0.0..=TARGET_LIMIT_RAD).contains(&h.amplitude) {
                return Err(GaitError::Amplitude(h.amplitude.to_string(), h.hinge));
            }
            if !h.phase.is_finite() {
                return Err(GaitError::Phase(h.phase.to_string(), h.hinge));
            }
            if h.hinge >= hinges {
                return Err(GaitError::NoSuchHinge {
                    hinge: h.hinge,
                    hinges,
                });
            }
            if !seen.insert(h.hinge) {
                return Err(GaitError::Twice(h.hinge));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_vector_maps_as_spec_14_says() {
        let gait = Gait::of_vector(&[0.5, 0.5, 1.25, 2.0, -0.5], &[1, 4]);
        assert_eq!(gait.period_s, 6.5);
        assert_eq!(gait.hinges[0].hinge, 1);
        assert!((gait.hinges[0].amplitude - PI / 6.0).abs() < 1e-15);
        assert!((gait.hinges[0].phase - TAU * 0.25).abs() < 1e-15);
        assert_eq!(gait.hinges[1].amplitude, TARGET_LIMIT_RAD);
        assert!((gait.hinges[1].phase - PI).abs() < 1e-15);
        let clamped = Gait::of_vector(&[-3.0, 7.0, 0.0], &[0]);
        assert_eq!(
            (clamped.period_s, clamped.hinges[0].amplitude),
            (1.0, TARGET_LIMIT_RAD)
        );
    }

    #[test]
    fn a_gait_goes_to_its_vector_and_back() {
        let start = Gait::start(&[0, 2, 3]);
        assert_eq!(start.period_s, 6.0);
        let back = Gait::of_vector(&start.vector(&[0, 2, 3]), &[0, 2, 3]);
        for (a, b) in start.hinges.iter().zip(&back.hinges) {
            assert_eq!(a.hinge, b.hinge);
            assert!((a.amplitude - b.amplitude).abs() < 1e-12 && (a.phase - b.phase).abs() < 1e-12);
        }
        assert!((back.period_s - 6.0).abs() < 1e-12);
    }

    #[test]
    fn a_six_second_gait_drives_a_hinge_as_the_sine_controller() {
        let s = Sinusoid {
            amplitude_rad: 0.7,
            phase_rad: 1.1,
        };
        let wave = Gait::of_sinusoids([(3, s)]).wave(3).unwrap();
        for t in [0.0, 4.99, 5.0, 7.3, 13.9] {
            assert!((wave.target(t) - s.target(t)).abs() < 1e-12);
        }
        assert_eq!(Gait::of_sinusoids([(3, s)]).wave(2), None);
    }

    #[test]
    fn a_gait_out_of_range_is_refused_naming_what() {
        let mut gait = Gait::start(&[0, 1]);
        assert_eq!(gait.validate(2), Ok(()));
        assert!(matches!(
            gait.validate(1),
            Err(GaitError::NoSuchHinge { hinge: 1, hinges: 1 })
        ));
        gait.period_s = 0.5;
        assert_eq!(gait.validate(2), Err(GaitError::Period("0.5".into())));
        gait.period_s = 6.0;
        gait.hinges[1].hinge = 0;
        assert_eq!(gait.validate(2), Err(GaitError::Twice(0)));
        gait.hinges[1].amplitude = 2.0;
        assert!(matches!(gait.validate(2), Err(GaitError::Amplitude(_, 0))));
    }
}
