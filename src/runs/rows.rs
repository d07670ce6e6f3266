//! One row per robot, what the batch runs report: its body, and what it did when a run
//! measured it. `population`, `headless` and the trials print and rank by these; `--json`
//! prints them as they are.

use crate::breeding::Performance;
use crate::breeding::Settings;
use crate::model::{BlockCounts, Individual, Morphology, SameBodyAs};
use crate::sim::arena::Robot;
use crate::sim::monitor::RobotMeasure;
use serde::{Deserialize, Serialize};
use std::path::PathBuf;

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RobotRow {
    /// 1..=9, as the window numbers the pads.
    pub robot: usize,
    pub counts: BlockCounts,
    pub actuated_hinges: usize,
    /// Bounding box in blocks, x y z.
    pub extent: [i32; 3],
    /// Every measure of the body (`model/body/measures.rs`).
    pub morphology: Morphology,
    pub draws: u32,
    pub viable: bool,
    /// Whose body it repeats, when its draws ran out with distinct bodies on.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub same_body_as: Option<SameBodyAs>,
    /// Present when the robot was simulated.
    #[serde(flatten)]
    pub run: Option<RunRow>,
}

/// What a robot did in the arena.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunRow {
    pub hinges: usize,
    /// Hinge numbers (birth order) welded shut by a loop.
    pub locked_hinges: Vec<usize>,
    pub segments: usize,
    /// Horizontal travel of the centre of mass since t = 5 s, metres.
    pub displacement_m: f32,
    /// The same of the push arena's ball (the push task only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub ball_displacement_m: Option<f32>,
    /// Block 0's centre at the end of the run, metres.
    pub core: [f32; 3],
    pub centre_of_mass: [f32; 3],
    /// Largest |angle| per hinge (radians), null for a locked hinge.
    pub max_abs_angle_rad: Vec<Option<f32>>,
    pub unstable: bool,
    pub unstable_at_s: Option<f64>,
    /// How far the worst hinge went past its stop, radians (0 when none did).
    pub worst_stop_excess_rad: f32,
    /// More than `STOP_TOLERANCE_RAD` past: the run is not to be trusted.
    pub past_stops: bool,
    /// Widest a hinge came apart at its anchor during the run, metres.
    pub widest_anchor_gap_m: f32,
    /// More than `ANCHOR_TOLERANCE_M` apart: the run is not to be trusted either.
    pub joints_apart: bool,
}

impl RunRow {
    /// A joint gave way: past its stop, or apart at its anchor.
    pub fn joints_gave_way(&self) -> bool {
        self.past_stops || self.joints_apart
    }

    /// "ok", "0.07 rad past", "26 mm apart", or both.
    pub fn joints_text(&self) -> String {
        let past = self
            .past_stops
            .then(|| format!("{:.2} rad past", self.worst_stop_excess_rad));
        let apart = self
            .joints_apart
            .then(|| format!("{:.0} mm apart", self.widest_anchor_gap_m * 1e3));
        match (past, apart) {
            (None, None) => "ok".into(),
            (Some(t), None) | (None, Some(t)) => t,
            (Some(p), Some(a)) => format!("{p}, {a}"),
        }
    }
}

impl RobotRow {
    /// Robot `slot` (0-based) as grown.
    pub fn of(slot: usize, individual: &Individual) -> RobotRow {
        RobotRow {
            robot: slot + 1,
            counts: individual.body_plan.counts(),
            actuated_hinges: individual.body_plan.actuated_hinges(),
            extent: individual.body_plan.extent().into(),
            morphology: Morphology::of(&individual.body_plan),
            draws: individual.draws,
            viable: individual.viable,
            same_body_as: individual.same_body_as,
            run: None,
        }
    }

    /// With what it did in the arena.
    pub fn with_run(self, robot: &Robot, m: &RobotMeasure) -> RobotRow {
        RobotRow {
            run: Some(RunRow::of(robot, m)),
            ..self
        }
    }
}

impl RunRow {
    /// What `robot` did, as `m` measured it.
    pub fn of(robot: &Robot, m: &RobotMeasure) -> RunRow {
        let a = &robot.assembly;
        RunRow {
            // Every hinge is a joint or locked.
            hinges: a.joints.len() + a.locked_hinges.len(),
            locked_hinges: a.locked_hinges.clone(),
            segments: a.segments.len(),
            displacement_m: m.displacement_m,
            ball_displacement_m: m.ball.map(|b| b.displacement_m),
            core: m.core.to_array(),
            centre_of_mass: m.centre_of_mass.to_array(),
            max_abs_angle_rad: m.max_abs_angle.clone(),
            unstable: m.unstable(),
            unstable_at_s: m.unstable_at_s,
            worst_stop_excess_rad: m.worst_stop_excess_rad(),
            past_stops: m.past_stops(),
            widest_anchor_gap_m: m.widest_anchor_gap_m,
            joints_apart: m.joints_apart(),
        }
    }
}

impl Performance for RunRow {
    fn scored_m(&self) -> f32 {
        self.ball_displacement_m.unwrap_or(self.displacement_m)
    }

    fn unstable(&self) -> bool {
        self.unstable
    }

    fn joints_gave_way(&self) -> bool {
        RunRow::joints_gave_way(self)
    }
}

/// A whole run: what `headless --json` prints.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HeadlessRun {
    pub seed: u64,
    pub seconds: f64,
    pub pick: String,
    pub settings: Settings,
    pub generations: Vec<GenerationRun>,
}

/// One generation of a run: its robots' rows and the one picked.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GenerationRun {
    pub generation: u32,
    pub seed: u64,
    /// The robot (1..=9) of the previous generation these are mutants of.
    pub parent: Option<usize>,
    /// The genome file an adopted generation starts from.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub adopted: Option<String>,
    pub robots: Vec<RobotRow>,
    /// 1..=9.
    pub picked: usize,
    /// The picked genome's file.
    pub saved: PathBuf,
}
