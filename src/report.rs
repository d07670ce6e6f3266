//! What the command line prints about robots: the tables of `population` and `headless` (one
//! row type for a robot: its body, and what it did when a run measured it) and `diff`'s
//! difference between a parent and a child, as text or as JSON.

use crate::model::diff::Difference;
use crate::model::measures::Morphology;
use crate::model::{BlockCounts, Individual, SameBodyAs};
use crate::sim::arena::Robot;
use crate::sim::measure::RobotMeasure;
use serde::Serialize;
use std::io::{self, Write};

#[derive(Clone, Debug, Serialize)]
pub struct RobotRow {
    /// 1..=9, as the window numbers the pads.
    pub robot: usize,
    pub counts: BlockCounts,
    pub actuated_hinges: usize,
    /// Bounding box in blocks, x y z.
    pub extent: [i32; 3],
    /// Every measure of the body (`model::measures`).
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
#[derive(Clone, Debug, Serialize)]
pub struct RunRow {
    pub hinges: usize,
    /// Hinge numbers (birth order) welded shut by a loop.
    pub locked_hinges: Vec<usize>,
    pub segments: usize,
    /// Horizontal travel of the centre of mass since t = 5 s, metres.
    pub displacement_m: f32,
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
    fn joints_text(&self) -> String {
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

/// The grown robots, one line each.
pub fn write_bodies(out: &mut impl Write, rows: &[RobotRow]) -> io::Result<()> {
    writeln!(
        out,
        "robot  blocks  noop  hinge  motor  actuated  size      draws  viable"
    )?;
    for r in rows {
        let (c, [x, y, z]) = (r.counts, r.extent);
        writeln!(
            out,
            "{:>5}  {:>6}  {:>4}  {:>5}  {:>5}  {:>8}  {:<8}  {:>5}  {}",
            r.robot,
            c.total(),
            c.noop,
            c.hinge,
            c.motor,
            r.actuated_hinges,
            format!("{x}x{y}x{z}"),
            r.draws,
            if r.viable { "yes" } else { "no" }
        )?;
    }
    Ok(())
}

/// The simulated robots, one line each, `picked` (1..=9) starred; rows without a run are
/// left out.
pub fn write_runs(out: &mut impl Write, rows: &[RobotRow], picked: usize) -> io::Result<()> {
    writeln!(
        out,
        "robot  blocks  noop  hinge  motor  hinges  actuated  locked  displacement  joints          unstable"
    )?;
    for (r, run) in rows.iter().filter_map(|r| Some((r, r.run.as_ref()?))) {
        let c = r.counts;
        writeln!(
            out,
            "{:>4}{} {:>6}  {:>4}  {:>5}  {:>5}  {:>6}  {:>8}  {:>6}  {:>10.4} m  {:<14}  {}",
            r.robot,
            if r.robot == picked { '*' } else { ' ' },
            c.total(),
            c.noop,
            c.hinge,
            c.motor,
            run.hinges,
            r.actuated_hinges,
            run.locked_hinges.len(),
            run.displacement_m,
            run.joints_text(),
            match run.unstable_at_s {
                Some(t) => format!("yes (at {t:.2} s)"),
                None => "no".to_string(),
            }
        )?;
    }
    Ok(())
}

/// `diff` as text: a summary line, then every change.
pub fn write_difference(out: &mut impl Write, d: &Difference) -> io::Result<()> {
    let (g, b) = (&d.genome, &d.body);
    writeln!(out, "{} -> {}: {}", d.parent, d.child, d.summary())?;
    for p in &g.added {
        writeln!(out, "  + protein {}: {}", p.index, protein(&p.protein))?;
    }
    for p in &g.removed {
        writeln!(out, "  - protein {}: {}", p.index, protein(&p.protein))?;
    }
    for c in &g.changed {
        writeln!(
            out,
            "  ~ protein {} {}: {} -> {}",
            c.index, c.attribute, c.old, c.new
        )?;
    }
    for (name, value) in [("beta", g.beta), ("delta", g.delta)] {
        if let Some((old, new)) = value {
            writeln!(out, "  ~ {name}: {old} -> {new}")?;
        }
    }
    let inputs: Vec<String> = g.input_surfaces_changed.iter().map(u8::to_string).collect();
    writeln!(
        out,
        "  checkpoints: {} changed on {} surfaces; surfaces of the child's inputs among them: [{}]",
        g.checkpoints_changed,
        g.surfaces_changed.len(),
        inputs.join(" ")
    )?;
    let kinds = |c: &BlockCounts| format!("{} noop, {} hinge, {} motor", c.noop, c.hinge, c.motor);
    let size = |[x, y, z]: [i32; 3]| format!("{x}x{y}x{z}");
    writeln!(
        out,
        "  body: {} -> {} blocks, size {} -> {}; gained {}; lost {}",
        b.blocks_before,
        b.blocks_after,
        size(b.size_before),
        size(b.size_after),
        kinds(&b.gained),
        kinds(&b.lost)
    )
}

fn protein(p: &crate::model::Protein) -> String {
    format!(
        "{:?} id {} enhancer {} inhibitor {}",
        p.kind, p.id, p.enhancer, p.inhibitor
    )
}
