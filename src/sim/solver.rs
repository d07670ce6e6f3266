//! How a robot's world is solved: the [`Solver`] (passes, sweeps and the levers that hold a
//! hinge at its stop), its escalation while the joints are strained and the [`Pace`] a step
//! takes, the solver rule ([`Solver::by_rule`]), and [`SolverEffort`], what a run asks for,
//! spelled as `watchmaker effort --solver` takes it.

use super::assembly::Assembly;
use super::physics::STEP_S;
use bevy::prelude::*;
use bevy_rapier3d::prelude::TimestepMode;
use bevy_rapier3d::rapier::dynamics::IntegrationParameters;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::str::FromStr;

/// How one robot's world is solved: solver passes of Gauss-Seidel sweeps each, its joints as
/// impulse joints or as a multibody (reduced coordinates, held exactly), whether joint
/// impulses carry over from one step to the next (warm start), how many Rapier steps make
/// one 1/60 s step, and three levers on how a hinge's stop is held
/// (docs/studies/solver-effort.md): speculative limits, the speed at which a hinge past its
/// stop is brought back, and whether a body may spin faster than Rapier's CCD cap. It is a
/// component of the robot, which the stepper reads.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct Solver {
    pub passes: usize,
    pub sweeps: usize,
    pub multibody: bool,
    pub warmstart: bool,
    pub substeps: usize,
    /// The limit row acts before the stop is reached, not once it is crossed.
    pub speculative: bool,
    /// Fastest a joint past its limit (or apart) is corrected, rad/s (m/s for anchors):
    /// Rapier's `normalized_max_corrective_velocity`, 3 by default.
    pub corrective_rad_s: u16,
    /// The bodies may turn more than pi/4 a step (Rapier caps it for CCD, off here).
    pub fast_rotation: bool,
    /// The passes and sweeps the world takes instead while its joints are strained.
    pub escalation: Option<Escalation>,
    /// A step in which the joints gave way (`Strain::gave_way_from`, in monitor.rs) is taken again from
    /// the world as it was before it, with twice the passes and twice the sweeps it was taken
    /// at: the one step in which a heavy segment carries its hinge past the stop, before any
    /// escalation can answer. It depends only on the world's state, as the escalation does.
    pub redo: bool,
}

/// More solving for a world whose joints were strained: from the step after a step that
/// left a hinge more than [`STRAINED_STOP_RAD`] past its stop or an anchor more than
/// [`STRAINED_ANCHOR_M`] apart, the world takes these passes and sweeps, and twice as many of
/// each beyond [`OVERSTRAINED_STOP_RAD`] or [`OVERSTRAINED_ANCHOR_M`], until
/// [`ESCALATION_HOLD_STEPS`] steps have passed without a strained one. It depends only on the
/// world's own state, so a run stays deterministic.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Escalation {
    pub passes: usize,
    pub sweeps: usize,
}

/// How hard a world is solved at a step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, PartialOrd, Ord)]
pub enum Pace {
    /// The solver's own passes and sweeps.
    #[default]
    Base,
    /// Its escalation's.
    Escalated,
    /// Twice its escalation's passes and sweeps.
    Doubled,
}

/// A fifth of the flag's tolerances (`STOP_TOLERANCE_RAD` and `ANCHOR_TOLERANCE_M`, in
/// physics.rs), and half.
pub const STRAINED_STOP_RAD: f32 = 0.01;
pub const STRAINED_ANCHOR_M: f32 = 0.002;
pub const OVERSTRAINED_STOP_RAD: f32 = 0.025;
pub const OVERSTRAINED_ANCHOR_M: f32 = 0.005;
/// One second.
pub const ESCALATION_HOLD_STEPS: u64 = 60;

impl Solver {
    /// Rapier's own cap on the corrective speed.
    pub const RAPIER_CORRECTIVE_RAD_S: u16 = 3;

    pub const fn impulse(passes: usize, sweeps: usize) -> Solver {
        Solver {
            passes,
            sweeps,
            multibody: false,
            warmstart: false,
            substeps: 1,
            speculative: false,
            corrective_rad_s: Solver::RAPIER_CORRECTIVE_RAD_S,
            fast_rotation: false,
            escalation: None,
            redo: false,
        }
    }

    pub const fn multibody(passes: usize, sweeps: usize) -> Solver {
        Solver {
            multibody: true,
            ..Solver::impulse(passes, sweeps)
        }
    }

    /// The same, warm-starting its joints.
    pub const fn warm(self) -> Solver {
        Solver {
            warmstart: true,
            ..self
        }
    }

    /// The same, in `substeps` Rapier steps per 1/60 s.
    pub const fn substepped(self, substeps: usize) -> Solver {
        Solver { substeps, ..self }
    }

    /// The same with speculative limits.
    pub const fn speculative(self) -> Solver {
        Solver {
            speculative: true,
            ..self
        }
    }

    /// The same, correcting at up to `rad_s`.
    pub const fn correcting_at(self, rad_s: u16) -> Solver {
        Solver {
            corrective_rad_s: rad_s,
            ..self
        }
    }

    /// The same, its bodies free to spin fast.
    pub const fn spinning_fast(self) -> Solver {
        Solver {
            fast_rotation: true,
            ..self
        }
    }

    /// The same, escalating to `passes` x `sweeps` while its joints are strained.
    pub const fn escalating_to(self, passes: usize, sweeps: usize) -> Solver {
        Solver {
            escalation: Some(Escalation { passes, sweeps }),
            ..self
        }
    }

    /// The same, taking a step in which a joint gave way again, harder ([`Solver::redo`]).
    pub const fn redoing(self) -> Solver {
        Solver { redo: true, ..self }
    }

    /// The same with twice the passes, its escalation's too: a second opinion on a
    /// trajectory at about twice the cost (a search's odd drops).
    pub const fn with_twice_the_passes(self) -> Solver {
        self.times(2, 1)
    }

    /// The same with twice the passes and twice the sweeps, its escalation's too: about four
    /// times the work, what confirms a search's leader.
    pub const fn fourfold(self) -> Solver {
        self.times(2, 2)
    }

    /// The same with `passes` times the passes and `sweeps` times the sweeps, at its base
    /// pace and its escalation's alike.
    const fn times(self, passes: usize, sweeps: usize) -> Solver {
        let escalation = match self.escalation {
            Some(e) => Some(Escalation {
                passes: passes * e.passes,
                sweeps: sweeps * e.sweeps,
            }),
            None => None,
        };
        Solver {
            passes: passes * self.passes,
            sweeps: sweeps * self.sweeps,
            escalation,
            ..self
        }
    }

    /// Sets `parameters` to the passes and sweeps this solver takes at `pace`.
    pub fn pace(self, parameters: &mut IntegrationParameters, pace: Pace) {
        let (passes, sweeps) = match (self.escalation, pace) {
            (None, _) | (_, Pace::Base) => (self.passes, self.sweeps),
            (Some(e), Pace::Escalated) => (e.passes, e.sweeps),
            (Some(e), Pace::Doubled) => (2 * e.passes, 2 * e.sweeps),
        };
        parameters.num_solver_iterations = passes.max(1);
        parameters.num_internal_pgs_iterations = sweeps.max(1);
    }

    /// The solver rule: the solver that keeps a robot's hinges within 0.05 rad of their stops and 1 cm of their
    /// anchors, as `watchmaker effort` and bred lineages measured it on robots that move and
    /// hit the ground (docs/studies/solver-effort.md): speculative limits, a corrective speed of
    /// [`HELD_CORRECTIVE_RAD_S`] and a step taken again where a joint gave way
    /// ([`Solver::redo`]) for every robot with joints; up to 40 joints, 12 passes of 12
    /// sweeps escalating to 16 x 16 (and 32 x 32) while the joints are strained, or, weighing
    /// [`HEAVY_ROBOT_KG`] or more, 24 x 24 escalating to 32 x 32 (and 64 x 64): heavy segments on
    /// few joints are what pass the stops, not the joint count; more than 40 joints, 16 x 16
    /// in four substeps. A robot without joints has only contacts to solve.
    pub fn by_rule(assembly: &Assembly) -> Solver {
        let held = |passes, sweeps| {
            Solver::impulse(passes, sweeps)
                .speculative()
                .correcting_at(HELD_CORRECTIVE_RAD_S)
                .redoing()
        };
        let heavy = assembly.mass_kg() >= HEAVY_ROBOT_KG;
        match assembly.joints.len() {
            0 => Solver::impulse(4, 1),
            1..=40 if heavy => held(24, 24).escalating_to(32, 32),
            1..=40 => held(12, 12).escalating_to(16, 16),
            _ => held(16, 16).substepped(4),
        }
    }

    /// Gauss-Seidel sweeps per 1/60 s step in all: what the solver's cost grows with.
    pub const fn work(self) -> usize {
        self.passes * self.sweeps * self.substeps
    }

    /// How the stepper steps a world of this solver.
    pub fn timestep(self) -> TimestepMode {
        TimestepMode::Fixed {
            dt: STEP_S as f32,
            substeps: self.substeps.max(1),
        }
    }

    pub fn parameters(self) -> IntegrationParameters {
        let mut parameters = IntegrationParameters {
            dt: STEP_S as f32,
            warmstart_joints: self.warmstart,
            normalized_max_corrective_velocity: f32::from(self.corrective_rad_s),
            // CCD moves a fast body back to its impact after the solve, joints ignored, so
            // joints come apart (docs/decisions.md, "Simulation decisions"). Nothing here needs it: the
            // only fixed collider is the ground, too thick to pass through in one step.
            max_ccd_substeps: 0,
            ..default()
        };
        self.pace(&mut parameters, Pace::Base);
        parameters
    }
}

/// How much solving each robot's world gets: the rule's solver for the robot, or one solver
/// for every robot (to compare candidates, `watchmaker effort`). Written and read as
/// [`FromStr`] spells it (`rule`, `12x12pc30a16x16r`), in files too.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(into = "String", try_from = "String")]
pub enum SolverEffort {
    /// What the robot needs ([`Solver::by_rule`]); the bare-Rapier benchmark uses it too.
    #[default]
    Rule,
    Fixed(Solver),
}

impl SolverEffort {
    /// How `assembly`'s world is solved.
    pub fn solver(self, assembly: &Assembly) -> Solver {
        match self {
            SolverEffort::Rule => Solver::by_rule(assembly),
            SolverEffort::Fixed(solver) => solver,
        }
    }

    /// Twice the effort for `assembly` ([`Solver::with_twice_the_passes`]).
    pub fn with_twice_the_passes(self, assembly: &Assembly) -> SolverEffort {
        SolverEffort::Fixed(self.solver(assembly).with_twice_the_passes())
    }

    /// Four times the effort for `assembly` ([`Solver::fourfold`]).
    pub fn fourfold(self, assembly: &Assembly) -> SolverEffort {
        SolverEffort::Fixed(self.solver(assembly).fourfold())
    }
}

/// From this mass a robot of up to 40 joints gets the rule's heavy tier, a margin below the
/// lightest robot that 12 x 12 let pass its stops (docs/studies/solver-effort.md, "The heavy tier").
pub const HEAVY_ROBOT_KG: f32 = 3.0;

/// The rule's corrective speed: ten times Rapier's 3, at which a hinge past its stop under a
/// servo's full torque kept creeping further (docs/studies/solver-effort.md).
pub const HELD_CORRECTIVE_RAD_S: u16 = 30;

/// The most passes or sweeps a solver may name: enough for sixteen times every tier of the
/// rule (the heavy tier's escalation, 32 x 32, becomes 128 x 128), the exploit check's effort.
const MOST_PASSES_OR_SWEEPS: usize = 128;

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error(
    "'{0}' is not a solver: PxS with optional mb before and, after it, w (warm start), p (speculative limits), f (fast rotation), cN (corrective speed), sN (substeps), aPxS (escalation) and r (redo) in that order, as 8x4, mb8x1, 12x12w, 8x8pc30, 8x4s2, 8x4pc30a16x16 or 24x24pc30a32x32r; or rule"
)]
pub struct SolverError(String);

/// `rule`, or `[mb]PxS[w][p][f][cN][sN][aPxS][r]`: `8x4`, `mb8x1`, `12x12w`, `8x8pfc30`,
/// `8x4ws2`, `8x4pc30a16x16`, `24x24pc30a32x32r`.
impl FromStr for SolverEffort {
    type Err = SolverError;

    fn from_str(text: &str) -> Result<SolverEffort, SolverError> {
        if text == "rule" {
            return Ok(SolverEffort::Rule);
        }
        let bad = || SolverError(text.to_string());
        let (multibody, rest) = match text.strip_prefix("mb") {
            Some(rest) => (true, rest),
            None => (false, text),
        };
        let (p, rest) = rest.split_once('x').ok_or_else(bad)?;
        let (s, mut rest) = split_number(rest);
        let count = |n: &str| {
            n.parse::<usize>()
                .ok()
                .filter(|n| (1..=MOST_PASSES_OR_SWEEPS).contains(n))
        };
        let (passes, sweeps) = count(p).zip(count(s)).ok_or_else(bad)?;
        let mut solver = Solver::impulse(passes, sweeps);
        solver.multibody = multibody;
        solver.warmstart = take_flag(&mut rest, 'w');
        solver.speculative = take_flag(&mut rest, 'p');
        solver.fast_rotation = take_flag(&mut rest, 'f');
        let corrective = take_number(&mut rest, 'c').map_err(|_| bad())?;
        solver.corrective_rad_s = match corrective {
            Some(c) => u16::try_from(c)
                .ok()
                .filter(|c| (1..=1000).contains(c))
                .ok_or_else(bad)?,
            None => Solver::RAPIER_CORRECTIVE_RAD_S,
        };
        solver.substeps = take_number(&mut rest, 's').map_err(|_| bad())?.unwrap_or(1);
        if let Some(before) = rest.strip_suffix('r') {
            solver.redo = true;
            rest = before;
        }
        if let Some(escalation) = rest.strip_prefix('a') {
            let (p, s) = escalation.split_once('x').ok_or_else(bad)?;
            let (passes, sweeps) = count(p).zip(count(s)).ok_or_else(bad)?;
            solver = solver.escalating_to(passes, sweeps);
            rest = "";
        }
        if !rest.is_empty() || !(1..=16).contains(&solver.substeps) {
            return Err(bad());
        }
        Ok(SolverEffort::Fixed(solver))
    }
}

/// Takes `flag` off the front of `rest`, saying whether it was there.
fn take_flag(rest: &mut &str, flag: char) -> bool {
    match rest.strip_prefix(flag) {
        Some(after) => {
            *rest = after;
            true
        }
        None => false,
    }
}

/// Takes `letter` and the number after it off the front of `rest`, if it starts so.
fn take_number(rest: &mut &str, letter: char) -> Result<Option<usize>, std::num::ParseIntError> {
    let Some(after) = rest.strip_prefix(letter) else {
        return Ok(None);
    };
    let (n, after) = split_number(after);
    *rest = after;
    n.parse().map(Some)
}

/// The leading digits of `text`, and what follows them.
fn split_number(text: &str) -> (&str, &str) {
    text.split_at(text.find(|c: char| !c.is_ascii_digit()).unwrap_or(text.len()))
}

impl fmt::Display for SolverEffort {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let SolverEffort::Fixed(s) = self else {
            return f.write_str("rule");
        };
        let flag = |on: bool, letter: &'static str| if on { letter } else { "" };
        let mb = flag(s.multibody, "mb");
        write!(f, "{mb}{}x{}", s.passes, s.sweeps)?;
        let (w, p, fast) = (
            flag(s.warmstart, "w"),
            flag(s.speculative, "p"),
            flag(s.fast_rotation, "f"),
        );
        write!(f, "{w}{p}{fast}")?;
        if s.corrective_rad_s != Solver::RAPIER_CORRECTIVE_RAD_S {
            write!(f, "c{}", s.corrective_rad_s)?;
        }
        if s.substeps > 1 {
            write!(f, "s{}", s.substeps)?;
        }
        if let Some(e) = s.escalation {
            write!(f, "a{}x{}", e.passes, e.sweeps)?;
        }
        f.write_str(flag(s.redo, "r"))
    }
}

impl From<SolverEffort> for String {
    fn from(effort: SolverEffort) -> String {
        effort.to_string()
    }
}

impl TryFrom<String> for SolverEffort {
    type Error = SolverError;

    fn try_from(text: String) -> Result<SolverEffort, SolverError> {
        text.parse()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_lever_reads_back_as_it_is_written() {
        for text in [
            "4x1",
            "mb8x4",
            "12x12w",
            "8x8p",
            "8x8f",
            "8x8c30",
            "8x6pc30a16x16",
            "8x4ws2",
            "16x16pfc100s4a32x16",
            "24x24pc30a32x32r",
            "16x16pc30s4r",
            "96x96pc30a128x128r",
        ] {
            let effort: SolverEffort = text.parse().unwrap();
            assert_eq!(effort.to_string(), text);
        }
        let Ok(SolverEffort::Fixed(s)) = "8x6pfc30s2a16x16r".parse() else {
            panic!("not a solver");
        };
        let expected = Solver::impulse(8, 6)
            .speculative()
            .spinning_fast()
            .correcting_at(30)
            .substepped(2)
            .escalating_to(16, 16)
            .redoing();
        assert_eq!(s, expected);
        assert_eq!("rule".parse(), Ok(SolverEffort::Rule));
    }

    #[test]
    fn a_solver_twice_over_doubles_its_passes_and_fourfold_its_sweeps_too_escalation_included() {
        let apply = |text: &str, times: fn(Solver) -> Solver| match text.parse() {
            Ok(SolverEffort::Fixed(s)) => SolverEffort::Fixed(times(s)).to_string(),
            other => panic!("{other:?}"),
        };
        assert_eq!(
            apply("12x12pc30a16x16", Solver::with_twice_the_passes),
            "24x12pc30a32x16"
        );
        assert_eq!(apply("16x16pc30s4", Solver::with_twice_the_passes), "32x16pc30s4");
        assert_eq!(apply("mb8x4", Solver::with_twice_the_passes), "mb16x4");
        assert_eq!(apply("12x12pc30a16x16", Solver::fourfold), "24x24pc30a32x32");
        assert_eq!(apply("16x16pc30s4", Solver::fourfold), "32x32pc30s4");
        assert_eq!(apply("mb8x4", Solver::fourfold), "mb16x8");
    }

    #[test]
    fn a_misspelt_solver_is_refused() {
        for text in [
            "",
            "8",
            "8x",
            "x8",
            "0x4",
            "8x129",
            "8x4q",
            "8x4c",
            "8x4c0",
            "8x4cx",
            "8x4s0",
            "8x4s17",
            "8x4a",
            "8x4a16",
            "8x4a16x16p",
            "8x4fp",
            "8x4rr",
            "8x4ra16x16",
            "rules",
        ] {
            assert!(text.parse::<SolverEffort>().is_err(), "{text:?} was taken");
        }
    }
}
