//! What a person needs to build a robot from real blocks: every block, hinge and latch as
//! tables, the parts list, an order to latch the blocks in, and what drives the hinges.

use crate::model::{
    BlockKind, BodyPlan, Controller, Gait, HINGE_MASS_KG, HingeDrive, MOTOR_MASS_KG, NOOP_MASS_KG,
    Segmentation, Task, Voxel, axis_of, face_neighbours,
};
use serde::Serialize;
use std::collections::BTreeSet;

/// Block edge in millimetres.
const EDGE_MM: f64 = crate::model::BLOCK_EDGE_M * 1000.0;

pub fn kind_name(kind: BlockKind) -> &'static str {
    match kind {
        BlockKind::Noop => "noop",
        BlockKind::Hinge => "hinge",
        BlockKind::Motor => "motor",
    }
}

/// "+x", "-z", ... for a unit grid direction.
pub fn face_name(d: Voxel) -> String {
    let axis = ["x", "y", "z"];
    axis_of(d).map_or_else(
        || "0".into(),
        |a| format!("{}{}", if d[a] > 0 { "+" } else { "-" }, axis[a]),
    )
}

/// One block: its place on the grid (block 0 is the core) and, for a hinge, its axis and the
/// side of its moving half.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct BlockRow {
    pub block: usize,
    pub kind: &'static str,
    pub x: i32,
    pub y: i32,
    pub z: i32,
    /// Hinges only: the rotation axis.
    pub axis: Option<String>,
    /// Hinges only: the face of the moving half.
    pub forward: Option<String>,
}

/// One hinge, in birth order.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HingeRow {
    pub hinge: usize,
    pub block: usize,
    pub axis: Option<String>,
    /// Rigid segment of its base half and of its moving half (as the simulation builds them).
    pub base_segment: Option<usize>,
    pub moving_segment: Option<usize>,
    /// Its halves are held together (directly, or by a loop of hinges): it cannot turn.
    pub locked: bool,
    /// The motor blocks touching it, which drive it.
    pub motor_blocks: Vec<usize>,
    /// Under the sine controller: its servo's amplitude and phase (target = amplitude x
    /// sin(2 pi (t - 5 s) / 6 s + phase) from t = 5 s).
    pub amplitude_rad: Option<f64>,
    pub phase_rad: Option<f64>,
}

/// Two blocks latched face to face.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LatchRow {
    pub latch: usize,
    /// The lower-numbered block, and the face of it that is latched.
    pub block_a: usize,
    pub face_a: String,
    pub block_b: usize,
    /// The hinge whose rotating face (the face of its moving half) this latch is, if any.
    pub rotating_face_of_hinge: Option<usize>,
}

/// What to buy and what it weighs.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PartsList {
    pub noop: usize,
    pub hinge: usize,
    pub motor: usize,
    pub latches: usize,
    /// From the simulation's block masses (SPEC 5).
    pub mass_kg: f64,
    /// Bounding box along x, y, z.
    pub bounding_box_mm: [f64; 3],
    /// Motor blocks touching each hinge, in birth order.
    pub motors_per_hinge: Vec<usize>,
}

/// One assembly step: a block latched to one already placed, or the first of a new piece.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Step {
    pub step: usize,
    pub block: usize,
    /// 1-based piece (connected part) it belongs to.
    pub piece: usize,
    /// The earlier block of its piece it latches to (none for a piece's first block), and
    /// that block's face.
    pub latched_to: Option<usize>,
    pub face: Option<String>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Blueprint {
    /// What drives the hinges: the servo program a builder writes.
    pub controller: Controller,
    /// What the robot was bred on and scored for.
    pub task: Task,
    /// Whether that program reads the body (Sensing: angles, touch, neighbours), so no table
    /// of targets can stand for it.
    pub program_depends_on_body: bool,
    /// A gait learned for this body, which drives it instead of the controller: its period
    /// here, its amplitudes and phases in the hinge rows.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub gait: Option<Gait>,
    pub blocks: Vec<BlockRow>,
    pub hinges: Vec<HingeRow>,
    pub latches: Vec<LatchRow>,
    pub parts: PartsList,
    /// How many pieces the body is in (1 when every block is latched to the rest).
    pub pieces: usize,
    pub steps: Vec<Step>,
}

impl Blueprint {
    pub fn of(plan: &BodyPlan) -> Blueprint {
        let latches = latches(plan);
        let steps = steps(plan);
        let pieces = steps.iter().map(|s| s.piece).max().unwrap_or(0);
        Blueprint {
            controller: Controller::Oscillator,
            task: Task::Flat,
            program_depends_on_body: false,
            gait: None,
            blocks: blocks(plan),
            hinges: hinges(plan),
            parts: parts(plan, latches.len()),
            latches,
            pieces,
            steps,
        }
    }
}

impl Blueprint {
    /// The blueprint of a robot driven by `controller`, whose hinges' drives are `drives`
    /// (birth order): the sinusoids' amplitudes and phases go into the hinge rows.
    pub fn driven_by(mut self, controller: Controller, drives: &[HingeDrive]) -> Blueprint {
        self.controller = controller;
        self.program_depends_on_body = reads_body(controller);
        for (row, drive) in self.hinges.iter_mut().zip(drives) {
            let wave = match drive {
                HingeDrive::Sine(s) => Some((s.amplitude_rad, s.phase_rad)),
                HingeDrive::Gait(w) => Some((w.amplitude_rad, w.phase_rad)),
                HingeDrive::Oscillator { .. } | HingeDrive::Grn(_) | HingeDrive::Sensing(_) => None,
            };
            if let Some((amplitude, phase)) = wave {
                row.amplitude_rad = Some(amplitude);
                row.phase_rad = Some(phase);
            }
        }
        self
    }
}

impl Blueprint {
    /// The blueprint of a robot driven by `gait`, when it has one (its hinge rows come from
    /// [`Blueprint::driven_by`] with the gait's drives).
    pub fn with_gait(self, gait: Option<Gait>) -> Blueprint {
        Blueprint {
            program_depends_on_body: self.program_depends_on_body && gait.is_none(),
            gait,
            ..self
        }
    }

    /// The blueprint of a robot bred on `task`.
    pub fn on(self, task: Task) -> Blueprint {
        Blueprint { task, ..self }
    }
}

/// Whether `controller`'s targets depend on what the body does.
pub fn reads_body(controller: Controller) -> bool {
    match controller {
        Controller::Sensing => true,
        Controller::Oscillator | Controller::Grn | Controller::Sine => false,
    }
}

fn blocks(plan: &BodyPlan) -> Vec<BlockRow> {
    let core = plan.blocks.first().map_or(Voxel::zeros(), |b| b.pos);
    plan.blocks
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let p = b.pos - core;
            BlockRow {
                block: i,
                kind: kind_name(b.kind),
                x: p.x,
                y: p.y,
                z: p.z,
                axis: b.axis.map(face_name),
                forward: b.forward.map(face_name),
            }
        })
        .collect()
}

fn hinges(plan: &BodyPlan) -> Vec<HingeRow> {
    let cut = Segmentation::of(plan);
    let locked: BTreeSet<usize> = cut.locked_hinges.iter().copied().collect();
    let index = plan.index();
    plan.hinges()
        .into_iter()
        .enumerate()
        .map(|(hinge, i)| HingeRow {
            hinge,
            block: i,
            axis: plan.blocks[i].axis.map(face_name),
            base_segment: cut.segment_of_part[2 * i],
            moving_segment: cut.segment_of_part[2 * i + 1],
            locked: locked.contains(&hinge),
            motor_blocks: face_neighbours(&index, plan.blocks[i].pos)
                .filter(|&(n, _)| plan.blocks[n].kind == BlockKind::Motor)
                .map(|(n, _)| n)
                .collect(),
            amplitude_rad: None,
            phase_rad: None,
        })
        .collect()
}

fn latches(plan: &BodyPlan) -> Vec<LatchRow> {
    let index = plan.index();
    let hinge_number = plan.hinge_numbers();
    let rotating = |i: usize, d: Voxel| {
        let b = &plan.blocks[i];
        (b.kind == BlockKind::Hinge && b.forward == Some(d)).then(|| hinge_number[&i])
    };
    let mut rows = Vec::new();
    for (a, block) in plan.blocks.iter().enumerate() {
        for (b, d) in face_neighbours(&index, block.pos).filter(|&(b, _)| b > a) {
            rows.push(LatchRow {
                latch: rows.len(),
                block_a: a,
                face_a: face_name(d),
                block_b: b,
                rotating_face_of_hinge: rotating(a, d).or_else(|| rotating(b, -d)),
            });
        }
    }
    rows
}

fn parts(plan: &BodyPlan, latches: usize) -> PartsList {
    let counts = plan.counts();
    let mass = counts.noop as f64 * f64::from(NOOP_MASS_KG)
        + counts.hinge as f64 * f64::from(HINGE_MASS_KG)
        + counts.motor as f64 * f64::from(MOTOR_MASS_KG);
    PartsList {
        noop: counts.noop,
        hinge: counts.hinge,
        motor: counts.motor,
        latches,
        mass_kg: mass,
        bounding_box_mm: size_mm(plan),
        motors_per_hinge: plan.motors_per_hinge(),
    }
}

/// The bounding box along x, y, z, in millimetres.
pub fn size_mm(plan: &BodyPlan) -> [f64; 3] {
    let extent = plan.extent();
    [0, 1, 2].map(|a| f64::from(extent[a]) * EDGE_MM)
}

/// Blocks in an order in which each is latched to one already placed: from block 0, always
/// the lowest-numbered (earliest born) block touching what is built, so the steps follow
/// growth wherever growth itself is a valid order. A block touching nothing built starts a
/// new piece, from the lowest-numbered block left.
pub fn steps(plan: &BodyPlan) -> Vec<Step> {
    let index = plan.index();
    let mut placed = vec![false; plan.blocks.len()];
    // Candidates by block number, each with the placed block and face it would latch to.
    let mut frontier: BTreeSet<(usize, usize, [i32; 3])> = BTreeSet::new();
    let mut steps = Vec::new();
    let mut piece = 0;
    while steps.len() < plan.blocks.len() {
        let (block, latched) = match frontier.pop_first() {
            Some((b, _, _)) if placed[b] => continue,
            Some((b, to, d)) => (b, Some((to, Voxel::from(d)))),
            None => {
                piece += 1;
                let first = placed.iter().position(|p| !p).unwrap_or(0);
                (first, None)
            }
        };
        placed[block] = true;
        steps.push(Step {
            step: steps.len() + 1,
            block,
            piece,
            latched_to: latched.map(|(to, _)| to),
            face: latched.map(|(_, d)| face_name(d)),
        });
        for (n, d) in face_neighbours(&index, plan.blocks[block].pos) {
            if !placed[n] {
                frontier.insert((n, block, [d.x, d.y, d.z]));
            }
        }
    }
    steps
}

/// The steps as numbered lines a person can follow.
pub fn steps_text(blueprint: &Blueprint) -> String {
    let mut text = format!(
        "{} blocks in {} piece{}\n",
        blueprint.blocks.len(),
        blueprint.pieces,
        if blueprint.pieces == 1 { "" } else { "s" }
    );
    for s in &blueprint.steps {
        let b = &blueprint.blocks[s.block];
        let what = match &b.axis {
            Some(axis) => format!("{} {} (axis {axis})", b.kind, s.block),
            None => format!("{} {}", b.kind, s.block),
        };
        let line = match (s.latched_to, &s.face) {
            (Some(to), Some(face)) => format!("latch {what} to the {face} face of block {to}"),
            _ if s.piece == 1 => format!("start piece 1 with {what}, the core"),
            _ => format!(
                "start piece {} with {what}: it is not latched to the pieces before",
                s.piece
            ),
        };
        text.push_str(&format!("{:>4}. {line} at ({}, {}, {})\n", s.step, b.x, b.y, b.z));
    }
    text
}
