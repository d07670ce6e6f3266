//! The Sensing controller (SPEC 12): each actuated hinge runs the robot's GRN as under Grn,
//! but an input protein of identifier k reads sense `k mod 4` of its hinge (the clock, its
//! own angle, ground touch, its neighbours' signals). All hinges of a robot tick together:
//! every one reads, then every one steps, then every one publishes its signal.

use super::controller::TARGET_LIMIT_RAD;
use super::grn_hinge::GrnHinge;
use crate::model::body::{BodyPlan, HingeJoint, Segmentation};
use crate::model::timing::{SETTLE_STEPS, STEPS_PER_TICK};
use std::collections::HashMap;

/// What an input protein reads, chosen by its identifier.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sense {
    Clock,
    Angle,
    Touch,
    Neighbours,
}

impl Sense {
    /// Sense `k mod 4` for identifier `k`.
    pub fn of(id: u8) -> Sense {
        match id % 4 {
            0 => Sense::Clock,
            1 => Sense::Angle,
            2 => Sense::Touch,
            _ => Sense::Neighbours,
        }
    }
}

/// What the body tells one hinge before a tick: from its world, or from the ideal servo on
/// flat ground when there is no physics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodyReading {
    /// The hinge's angle, signed as its targets.
    pub angle_rad: f64,
    /// Whether a collider of either body the hinge joins touches the ground.
    pub touch: bool,
}

impl BodyReading {
    /// Without physics (SPEC 12): the servo reached the target of the tick before, and the
    /// ground is touched.
    pub fn ideal(hinge: &SensingHinge) -> BodyReading {
        BodyReading {
            angle_rad: hinge.target(),
            touch: true,
        }
    }
}

/// A hinge's body senses at a tick, each in [0, 1], as its inputs read them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BodySenses {
    pub angle: f64,
    pub touch: f64,
    pub neighbours: f64,
}

impl BodySenses {
    pub fn new(reading: BodyReading, neighbours: f64) -> BodySenses {
        let span = 2.0 * TARGET_LIMIT_RAD;
        BodySenses {
            angle: ((reading.angle_rad + TARGET_LIMIT_RAD) / span).clamp(0.0, 1.0),
            touch: if reading.touch { 1.0 } else { 0.0 },
            neighbours,
        }
    }

    /// The value an input of identifier `id` reads; `None` for the clock, which each input
    /// reads from its own hormone surface.
    fn read_by(&self, id: u8) -> Option<f64> {
        match Sense::of(id) {
            Sense::Clock => None,
            Sense::Angle => Some(self.angle),
            Sense::Touch => Some(self.touch),
            Sense::Neighbours => Some(self.neighbours),
        }
    }
}

/// Every sense of a hinge at one tick, as `control` reports it: the clock's x (each clock
/// input reads its own surface there) and the three body senses.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Senses {
    pub clock_x: f64,
    pub body: BodySenses,
}

/// For each hinge (birth order), the other actuated hinges that join one of its two rigid
/// bodies (SPEC 5's segments). A hinge that is not a joint, or not actuated, has none and is
/// nobody's neighbour: it joins no two bodies, and nothing drives it.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Neighbours(Vec<Vec<usize>>);

impl Neighbours {
    pub fn of(plan: &BodyPlan) -> Neighbours {
        let motors = plan.motors_per_hinge();
        let joints: Vec<HingeJoint> = Segmentation::of(plan)
            .joints
            .into_iter()
            .filter(|j| motors[j.hinge] > 0)
            .collect();
        let shares = |a: &HingeJoint, b: &HingeJoint| {
            [a.base, a.moving].iter().any(|s| *s == b.base || *s == b.moving)
        };
        let mut of_hinge = vec![Vec::new(); motors.len()];
        for a in &joints {
            of_hinge[a.hinge] = joints
                .iter()
                .filter(|b| b.hinge != a.hinge && shares(a, b))
                .map(|b| b.hinge)
                .collect();
        }
        Neighbours(of_hinge)
    }

    /// The neighbours of hinge `hinge`, ascending.
    pub fn of_hinge(&self, hinge: usize) -> &[usize] {
        self.0.get(hinge).map_or(&[], Vec::as_slice)
    }
}

/// One hinge under Sensing: its GRN, its neighbours and the signal it published last.
#[derive(Clone, Debug)]
pub struct SensingHinge {
    grn: GrnHinge,
    neighbours: Vec<usize>,
    signal: f64,
    senses: Option<Senses>,
}

impl SensingHinge {
    pub fn new(grn: GrnHinge, neighbours: &[usize]) -> SensingHinge {
        SensingHinge {
            grn,
            neighbours: neighbours.to_vec(),
            signal: 0.5,
            senses: None,
        }
    }

    /// Whether a tick is due by physics step `step` that has not run yet.
    pub fn due(&self, step: u64) -> bool {
        step >= SETTLE_STEPS && self.grn.ticks() <= (step - SETTLE_STEPS) / STEPS_PER_TICK
    }

    /// The target of the last tick, held until the next (0 before the first).
    pub fn target(&self) -> f64 {
        self.grn.held_target()
    }

    /// The signal published at the last tick (0.5 before the first).
    pub fn signal(&self) -> f64 {
        self.signal
    }

    /// What the hinge sensed at its last tick.
    pub fn senses(&self) -> Option<Senses> {
        self.senses
    }

    pub fn neighbours(&self) -> &[usize] {
        &self.neighbours
    }

    /// One tick on `senses` (its clock is its own): its GRN steps, its signal is published.
    /// [`tick_together`] gives every hinge of a robot its senses; a replay of what `control
    /// --sim` reported may give them too.
    pub fn tick_on(&mut self, senses: Senses) {
        self.grn.run_tick(|id| senses.body.read_by(id));
        self.signal = self.grn.signal();
        self.senses = Some(senses);
    }
}

/// The mean of the signals in `signals` of `neighbours` (0.5 without any).
pub(super) fn neighbour_mean(neighbours: &[usize], signals: &HashMap<usize, f64>) -> f64 {
    let known: Vec<f64> = neighbours
        .iter()
        .filter_map(|n| signals.get(n).copied())
        .collect();
    if known.is_empty() {
        0.5
    } else {
        known.iter().sum::<f64>() / known.len() as f64
    }
}

/// One tick of a robot's Sensing hinges, given as (hinge number, hinge): each reads its
/// senses (`reading` of its body, its neighbours' signals of the tick before), then each runs
/// its GRN steps and publishes its signal. Neighbours outside `hinges` are not heard.
pub fn tick_together(
    hinges: &mut [(usize, &mut SensingHinge)],
    reading: impl Fn(usize, &SensingHinge) -> BodyReading,
) {
    let signals: HashMap<usize, f64> = hinges.iter().map(|(h, s)| (*h, s.signal)).collect();
    let senses: Vec<Senses> = hinges
        .iter()
        .map(|(h, s)| Senses {
            clock_x: s.grn.clock_x(),
            body: BodySenses::new(reading(*h, s), neighbour_mean(&s.neighbours, &signals)),
        })
        .collect();
    for ((_, hinge), senses) in hinges.iter_mut().zip(senses) {
        hinge.tick_on(senses);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::body::{Block, BlockKind, Voxel};
    use crate::model::control::drives::tests::one_input_genome;
    use crate::model::control::{Controller, HingeDrive, targets};
    use crate::model::grn::{GrnGenome, HingeBirth, ProteinKind};
    use std::f64::consts::{FRAC_PI_3, FRAC_PI_4, FRAC_PI_6};

    /// c5 = 0.2, c6 = 0.6; c7 and c8 (which no input moves) make its signal `signal`.
    fn birth(signal: f64) -> HingeBirth {
        let mut state = vec![
            0.0,
            0.0,
            0.0,
            0.0,
            0.0,
            0.2,
            0.6,
            0.2 * signal,
            0.2 * (1.0 - signal),
        ];
        state.push(0.0);
        HingeBirth {
            stem: 0,
            x_birth: 0.0,
            state,
        }
    }

    /// The worked example (docs/controllers-and-evolution.md): the one-input genome of the Grn
    /// example with input identifier `id`, in two hinges that are each other's neighbours,
    /// born with signals 0.5 and 0.75.
    fn pair(id: u8) -> Vec<HingeDrive> {
        let neighbours = Neighbours(vec![vec![1], vec![0]]);
        HingeDrive::all(
            Controller::Sensing,
            &one_input_genome(id),
            &[birth(0.5), birth(0.75)],
            1,
            &neighbours,
        )
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-9
    }

    /// Tick 0 reads v and runs 5 steps: c5 = 0.2 + v/2, c6 = 0.6 - v/2, target
    /// (pi/3)(v - 0.4)/0.8.
    fn after_tick_0(v: f64) -> f64 {
        FRAC_PI_3 * (v - 0.4) / 0.8
    }

    #[test]
    fn each_input_identifier_reads_its_sense_of_the_ideal_servo_on_flat_ground() {
        let ticks = |id| targets(pair(id), [300, 303].into_iter());
        // 12 = 0 mod 4, the clock: (0.6 + 1) / 2 = 0.8, as under Grn.
        let clock = ticks(12);
        assert!(close(clock[0][0], after_tick_0(0.8)) && close(clock[0][0], FRAC_PI_6));
        // 14, touch: 1 on flat ground: c5 = 0.7, c6 = 0.1, (pi/3)(0.75) = pi/4.
        assert!(close(ticks(14)[0][0], FRAC_PI_4));
        // 13, the angle: the target before, 0 at tick 0, reads 0.5: (pi/3)(0.1/0.8) = pi/24.
        // At tick 1 the angle pi/24 reads (1/24 + 1/3)/(2/3) = 0.5625: c5 = 0.45 + 0.28125.
        let angle = ticks(13);
        assert!(close(angle[0][0], FRAC_PI_3 / 8.0), "{angle:?}");
        assert!(close(angle[0][1], FRAC_PI_3 * (0.73125 - 0.06875) / 0.8));
        // 15, the neighbours: 0.5 at tick 0 for both; at tick 1 hinge 0 hears hinge 1's 0.75
        // (c5 = 0.45 + 0.375, c6 = 0.35 - 0.375 < 0, clipped: then pi/3 from that step) and
        // hinge 1 hears 0.5 (c5 = 0.7, c6 = 0.1).
        let heard = ticks(15);
        assert!(close(heard[0][0], FRAC_PI_3 / 8.0) && close(heard[1][0], FRAC_PI_3 / 8.0));
        assert!(
            close(heard[0][1], FRAC_PI_3) && close(heard[1][1], FRAC_PI_4),
            "{heard:?}"
        );
    }

    #[test]
    fn a_tick_reads_the_body_it_is_given_and_publishes_its_signal() {
        let mut drives = pair(14);
        let untouched = |_: usize, _: &SensingHinge| BodyReading {
            angle_rad: -FRAC_PI_3,
            touch: false,
        };
        let ran = crate::model::control::sense_and_tick(drives.iter_mut().enumerate(), 300, untouched);
        assert!(ran);
        let h = drives[1].sensing().unwrap();
        // Touch 0: nothing moves, (pi/3)(-0.4/0.8) = -pi/6.
        assert!(close(h.target(), -FRAC_PI_6), "{}", h.target());
        assert!(close(h.signal(), 0.75));
        let senses = h.senses().unwrap();
        assert_eq!(
            (senses.body.angle, senses.body.touch, senses.body.neighbours),
            (0.0, 0.0, 0.5)
        );
        assert!(!h.due(302) && h.due(303));
        assert!(!crate::model::control::sense_and_tick(
            drives.iter_mut().enumerate(),
            302,
            untouched
        ));
    }

    #[test]
    fn inputs_that_all_read_the_clock_drive_exactly_as_grn() {
        let mut rng = crate::model::rng::seeded_rng(11);
        for _ in 0..8 {
            let mut genome = GrnGenome::random(&mut rng);
            for p in genome
                .proteins
                .iter_mut()
                .filter(|p| p.kind == ProteinKind::Input)
            {
                p.id -= p.id % 4;
            }
            let births: Vec<HingeBirth> = (0..3)
                .map(|k| HingeBirth {
                    stem: k,
                    x_birth: f64::from(k) / 4.0,
                    state: (0..genome.proteins.len())
                        .map(|i| 1.0 / (1 + i + k as usize) as f64)
                        .collect(),
                })
                .collect();
            let chain = Neighbours(vec![vec![1], vec![0, 2], vec![1]]);
            let run = |c| targets(HingeDrive::all(c, &genome, &births, 10, &chain), 0..1500);
            let bits = |t: Vec<Vec<f64>>| -> Vec<Vec<u64>> {
                t.into_iter()
                    .map(|h| h.into_iter().map(f64::to_bits).collect())
                    .collect()
            };
            assert_eq!(bits(run(Controller::Sensing)), bits(run(Controller::Grn)));
        }
    }

    #[test]
    fn neighbours_are_the_actuated_joints_that_share_a_segment() {
        let at = |x, kind| Block::new(Voxel::new(x, 0, 0), kind);
        let hinge = |x| Block {
            axis: Some(Voxel::new(0, 0, 1)),
            forward: Some(Voxel::new(1, 0, 0)),
            ..at(x, BlockKind::Hinge)
        };
        // noop, hinge, motor, hinge, motor, hinge, motor, hinge, noop: four segments in a line;
        // the last hinge touches motor 6 only through its base half, so it is actuated too.
        let mut blocks = vec![at(0, BlockKind::Noop)];
        for x in [1, 3, 5] {
            blocks.extend([hinge(x), at(x + 1, BlockKind::Motor)]);
        }
        blocks.extend([hinge(7), at(8, BlockKind::Noop)]);
        let line = Neighbours::of(&BodyPlan { blocks });
        assert_eq!(line, Neighbours(vec![vec![1], vec![0, 2], vec![1, 3], vec![2]]));
        // Without the motors nothing is actuated: nobody has neighbours.
        let mut bare = vec![at(0, BlockKind::Noop), hinge(1), at(2, BlockKind::Noop), hinge(3)];
        bare.push(at(4, BlockKind::Noop));
        assert_eq!(
            Neighbours::of(&BodyPlan { blocks: bare }),
            Neighbours(vec![vec![], vec![]])
        );
        assert_eq!(Neighbours::default().of_hinge(3), &[] as &[usize]);
    }
}
