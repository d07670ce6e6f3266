//! What drives each hinge once the robot has grown (SPEC 9, 12): the paper's square wave, the
//! robot's own GRN running on in each hinge from its birth state, a sinusoid per hinge read
//! from its birth state, or the GRN reading its body. Every target but Sensing's is a
//! function of the genome, the hinge's birth and the physics step counted from the drop (the
//! GRN's by running its ticks in order); Sensing's also of what the body senses, which
//! without physics is the ideal servo. So the sim, `control` and the viability filter agree
//! to the bit.

use super::controller::{Controller, MOVING_RANGE_RAD, MOVING_WINDOW_STEPS};
use super::gait::{Gait, GaitWave};
use super::grn_hinge::{GrnHinge, Network};
use super::oscillator::square_wave;
use super::sensing::{BodyReading, Neighbours, SensingHinge, tick_together};
use super::sine::Sinusoid;
use crate::model::grn::{GrnGenome, Growth, HingeBirth};
use crate::model::timing::{SETTLE_STEPS, STEPS_PER_TICK, TICK_HZ, seconds};

/// One hinge as its robot's controller drives it.
#[derive(Clone, Debug)]
pub enum HingeDrive {
    Oscillator {
        hinge: usize,
    },
    Sine(Sinusoid),
    /// A learned gait's sinusoid (SPEC 14).
    Gait(GaitWave),
    Grn(Box<GrnHinge>),
    Sensing(Box<SensingHinge>),
}

impl HingeDrive {
    /// The drive of every hinge of a robot, in birth order; only Sensing reads `neighbours`.
    pub fn all(
        controller: Controller,
        genome: &GrnGenome,
        births: &[HingeBirth],
        max_stem_cells: usize,
        neighbours: &Neighbours,
    ) -> Vec<HingeDrive> {
        match controller {
            Controller::Oscillator => (0..births.len())
                .map(|hinge| HingeDrive::Oscillator { hinge })
                .collect(),
            Controller::Sine => births.iter().map(|b| HingeDrive::Sine(Sinusoid::of(b))).collect(),
            Controller::Grn => {
                let net = Network::new(genome, max_stem_cells);
                births
                    .iter()
                    .map(|b| HingeDrive::Grn(Box::new(GrnHinge::new(net.clone(), b))))
                    .collect()
            }
            Controller::Sensing => {
                let net = Network::new(genome, max_stem_cells);
                births
                    .iter()
                    .enumerate()
                    .map(|(hinge, b)| {
                        let grn = GrnHinge::new(net.clone(), b);
                        HingeDrive::Sensing(Box::new(SensingHinge::new(grn, neighbours.of_hinge(hinge))))
                    })
                    .collect()
            }
        }
    }

    /// The drive of each of `hinges` hinges under `gait`: its wave, or held at 0 where the
    /// gait names none.
    pub fn of_gait(gait: &Gait, hinges: usize) -> Vec<HingeDrive> {
        let still = GaitWave {
            amplitude_rad: 0.0,
            phase_rad: 0.0,
            period_s: gait.period_s,
        };
        (0..hinges)
            .map(|h| HingeDrive::Gait(gait.wave(h).unwrap_or(still)))
            .collect()
    }

    /// The drive of every hinge of a robot grown as `growth` records, in birth order.
    pub fn grown(
        controller: Controller,
        genome: &GrnGenome,
        growth: &Growth,
        neighbours: &Neighbours,
    ) -> Vec<HingeDrive> {
        HingeDrive::all(
            controller,
            genome,
            &growth.births,
            growth.params.max_stem_cells,
            neighbours,
        )
    }

    /// The target at physics step `step`; steps must not go back. A Sensing hinge holds the
    /// target of its last tick: its ticks are run for the whole robot ([`sense_and_tick`]).
    pub fn target(&mut self, step: u64) -> f64 {
        match self {
            HingeDrive::Oscillator { hinge } => square_wave(seconds(step), *hinge),
            HingeDrive::Sine(s) => s.target(seconds(step)),
            HingeDrive::Gait(w) => w.target(seconds(step)),
            HingeDrive::Grn(g) => g.target(step),
            HingeDrive::Sensing(s) => s.target(),
        }
    }

    /// The signal it publishes (SPEC 12): under Grn and Sensing its GRN's c7 / (c7 + c8) after
    /// its last tick; a drive without a GRN has none, 0.5.
    pub fn signal(&self) -> f64 {
        match self {
            HingeDrive::Grn(g) => g.signal(),
            HingeDrive::Sensing(s) => s.signal(),
            HingeDrive::Oscillator { .. } | HingeDrive::Sine(_) | HingeDrive::Gait(_) => 0.5,
        }
    }

    pub fn sensing(&self) -> Option<&SensingHinge> {
        match self {
            HingeDrive::Sensing(s) => Some(s),
            HingeDrive::Oscillator { .. }
            | HingeDrive::Sine(_)
            | HingeDrive::Gait(_)
            | HingeDrive::Grn(_) => None,
        }
    }

    pub fn sensing_mut(&mut self) -> Option<&mut SensingHinge> {
        match self {
            HingeDrive::Sensing(s) => Some(s),
            HingeDrive::Oscillator { .. }
            | HingeDrive::Sine(_)
            | HingeDrive::Gait(_)
            | HingeDrive::Grn(_) => None,
        }
    }
}

/// Runs every Sensing tick due by physics step `step` among a robot's drives, given as
/// (hinge number, drive), all hinges together (SPEC 12), each reading its body from
/// `reading`; other drives are left alone. Returns whether a tick ran.
pub fn sense_and_tick<'a>(
    drives: impl Iterator<Item = (usize, &'a mut HingeDrive)>,
    step: u64,
    reading: impl Fn(usize, &SensingHinge) -> BodyReading,
) -> bool {
    let mut hinges: Vec<(usize, &mut SensingHinge)> = drives
        .filter_map(|(h, d)| d.sensing_mut().map(|s| (h, s)))
        .collect();
    let mut ran = false;
    while hinges.first().is_some_and(|(_, s)| s.due(step)) {
        tick_together(&mut hinges, &reading);
        ran = true;
    }
    ran
}

/// Each hinge's target at each of `steps` (ascending), hinges in birth order, without
/// physics: a Sensing robot senses the ideal servo on flat ground.
pub fn targets(mut drives: Vec<HingeDrive>, steps: impl Iterator<Item = u64>) -> Vec<Vec<f64>> {
    let mut out = vec![Vec::new(); drives.len()];
    for step in steps {
        sense_and_tick(drives.iter_mut().enumerate(), step, |_, s| BodyReading::ideal(s));
        for (d, targets) in drives.iter_mut().zip(out.iter_mut()) {
            targets.push(d.target(step));
        }
    }
    out
}

/// Each hinge's target at every 20 Hz tick of `seconds` from t = 5 s (what `control` prints
/// and an export's targets table holds).
pub fn tick_targets(drives: Vec<HingeDrive>, seconds: f64) -> Vec<Vec<f64>> {
    let ticks = (seconds * TICK_HZ as f64).round() as u64;
    targets(drives, (0..ticks).map(|n| SETTLE_STEPS + n * STEPS_PER_TICK))
}

/// Whether each hinge (birth order) is moving (SPEC 9.2): its target ranges over more than
/// 0.3 rad in the second cycle. Whether it is actuated is the body plan's business.
pub fn moving(drives: Vec<HingeDrive>) -> Vec<bool> {
    targets(drives, MOVING_WINDOW_STEPS)
        .iter()
        .map(|t| {
            let (lo, hi) = t.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
            hi - lo > MOVING_RANGE_RAD
        })
        .collect()
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;
    use crate::model::grn::{CHECKPOINTS_PER_SURFACE, PRECISION, Protein, ProteinKind};
    use std::f64::consts::{FRAC_PI_3, PI};

    /// Nine outputs and one input of identifier `id`, every hormone checkpoint at 0.6, so the
    /// input reads (0.6 + 1) / 2 = 0.8 at every tick under Grn. Output 5 is enhanced by the
    /// input (A+ = 1), output 6 inhibited by it (A- = 1); every other affinity is e^-51 or
    /// less, or equal on both sides, so a GRN step adds v / 10 to c5 and takes it from c6 (v
    /// what the input reads), then normalises.
    pub(in crate::model::control) fn one_input_genome(id: u8) -> GrnGenome {
        let mut proteins: Vec<Protein> = (0..9)
            .map(|id| Protein {
                id,
                enhancer: 63,
                inhibitor: 63,
                kind: ProteinKind::Output,
            })
            .collect();
        proteins[5].enhancer = id;
        proteins[6].inhibitor = id;
        proteins.push(Protein {
            id,
            enhancer: 63,
            inhibitor: 63,
            kind: ProteinKind::Input,
        });
        GrnGenome {
            proteins,
            beta: 1.0,
            delta: 1.0,
            hormones: vec![0.6; PRECISION as usize * CHECKPOINTS_PER_SURFACE],
        }
    }

    fn two_hinge_genome() -> GrnGenome {
        one_input_genome(10)
    }

    fn birth(outputs: [f64; 9], stem: u32, x_birth: f64) -> HingeBirth {
        let mut state = outputs.to_vec();
        state.push(0.0);
        HingeBirth { stem, x_birth, state }
    }

    /// Hinge 0 starts with c5 = 0.3, c6 = 0.2; hinge 1 with c5 = 0.2, c6 = 0.6 (the other
    /// outputs hold 0.5 and 0.2 in all).
    fn births() -> Vec<HingeBirth> {
        vec![
            birth([0.1, 0.1, 0.1, 0.1, 0.1, 0.3, 0.2, 0.0, 0.0], 0, 0.0),
            birth([0.1, 0.0, 0.0, 0.1, 0.0, 0.2, 0.6, 0.0, 0.0], 1, 0.5),
        ]
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    #[test]
    fn the_grn_targets_of_a_hand_made_two_hinge_genome_follow_the_hand_worked_ticks() {
        let drives = HingeDrive::all(
            Controller::Grn,
            &two_hinge_genome(),
            &births(),
            10,
            &Neighbours::default(),
        );
        let steps = [0, 299, 300, 301, 302, 303, 306];
        let t = targets(drives, steps.into_iter());
        // Hinge 1, tick 0 (5 steps, the non-inputs summing to 1 throughout): c5 = 0.2 + 5 x
        // 0.08 = 0.6, c6 = 0.6 - 0.4 = 0.2, so (pi/3)(0.4 / 0.8) = pi/6; held for 3 steps.
        let pi6 = std::f64::consts::FRAC_PI_6;
        let hinge1 = &t[1];
        assert_eq!(&hinge1[..2], &[0.0, 0.0], "settling");
        assert!(hinge1[2..5].iter().all(|&v| close(v, pi6)), "{hinge1:?}");
        // Tick 1: c6 goes 0.12, 0.04, then below 0, clipped to 0: the target is pi/3.
        assert!(
            close(hinge1[5], FRAC_PI_3) && close(hinge1[6], FRAC_PI_3),
            "{hinge1:?}"
        );
        // Hinge 0: c6 = 0.2 is gone after three steps of tick 0: pi/3 from the first tick.
        assert!(t[0][2..].iter().all(|&v| close(v, FRAC_PI_3)), "{:?}", t[0]);
    }

    #[test]
    fn a_grn_hinge_that_skips_steps_runs_the_same_ticks() {
        let genome = GrnGenome::random(&mut crate::model::rng::seeded_rng(5));
        let b = HingeBirth {
            stem: 3,
            x_birth: 0.25,
            state: (0..genome.proteins.len()).map(|k| 1.0 / (1 + k) as f64).collect(),
        };
        let every: Vec<f64> = targets(
            HingeDrive::all(
                Controller::Grn,
                &genome,
                std::slice::from_ref(&b),
                10,
                &Neighbours::default(),
            ),
            0..1200,
        )
        .remove(0);
        let mut skipping =
            HingeDrive::all(Controller::Grn, &genome, &[b], 10, &Neighbours::default()).remove(0);
        for step in (0..1200).step_by(37) {
            assert_eq!(skipping.target(step).to_bits(), every[step as usize].to_bits());
        }
    }

    #[test]
    fn the_sinusoid_reads_its_birth_outputs() {
        let a = Sinusoid::of(&birth([0.1, 0.2, 0.1, 0.1, 0.4, 0.05, 0.05, 0.0, 0.0], 0, 0.25));
        // The turns' share is 0.1 of 1.0, plus the birth time 0.25; SpecialDivision is the
        // strongest action output.
        assert!(close(a.phase_rad, 2.0 * PI * 0.35) && close(a.amplitude_rad, FRAC_PI_3));
        let b = Sinusoid::of(&birth([0.1, 0.4, 0.1, 0.1, 0.1, 0.0, 0.0, 0.0, 0.0], 0, 0.0));
        assert!(close(b.phase_rad, 0.0) && close(b.amplitude_rad, FRAC_PI_3 / 4.0));
        let dead = Sinusoid::of(&birth([0.0; 9], 0, 0.5));
        assert_eq!((dead.amplitude_rad, dead.phase_rad), (0.0, PI));
        assert_eq!(a.target(4.99), 0.0);
        assert!(close(a.target(5.0), FRAC_PI_3 * (2.0 * PI * 0.35).sin()));
        assert!(
            close(a.target(6.5), FRAC_PI_3 * (2.0 * PI * 0.35).cos()),
            "a quarter cycle on"
        );
    }

    #[test]
    fn the_oscillator_is_spec_6s_square_wave() {
        for (t, expected) in [
            (0.0, 0.0),
            (4.99, 0.0),
            (5.0, -1.0),
            (7.99, -1.0),
            (8.0, 1.0),
            (10.99, 1.0),
            (11.0, -1.0),
        ] {
            for hinge in 0..6 {
                let inverted = if hinge % 3 == 2 { -1.0 } else { 1.0 };
                assert_eq!(
                    square_wave(t, hinge),
                    expected * inverted * FRAC_PI_3,
                    "t {t}, hinge {hinge}"
                );
            }
        }
        let mut d = HingeDrive::all(
            Controller::Oscillator,
            &two_hinge_genome(),
            &births(),
            10,
            &Neighbours::default(),
        );
        assert_eq!(d[1].target(330), -FRAC_PI_3, "5.5 s");
    }

    #[test]
    fn a_hinge_moves_when_its_target_spans_more_than_0_3_rad_in_the_second_cycle() {
        let genome = two_hinge_genome();
        let small = birth([0.1, 0.4, 0.1, 0.1, 0.0375, 0.0, 0.0, 0.0, 0.0], 0, 0.0);
        let large = birth([0.1, 0.4, 0.1, 0.1, 0.0625, 0.0, 0.0, 0.0, 0.0], 0, 0.0);
        // Amplitudes pi/3 x 0.09375 = 0.098 rad (a span of 0.196) and 0.164 rad (0.327).
        let sine = HingeDrive::all(
            Controller::Sine,
            &genome,
            &[small, large],
            10,
            &Neighbours::default(),
        );
        assert_eq!(moving(sine), vec![false, true]);
        assert_eq!(
            moving(HingeDrive::all(
                Controller::Oscillator,
                &genome,
                &births(),
                10,
                &Neighbours::default()
            )),
            vec![true, true]
        );
        assert_eq!(
            moving(HingeDrive::all(
                Controller::Grn,
                &genome,
                &births(),
                10,
                &Neighbours::default()
            )),
            vec![false, false],
            "held at pi/3"
        );
    }
}
