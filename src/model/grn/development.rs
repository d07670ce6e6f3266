//! Development in a 3-D grid (SPEC 4): stem cells driven by the GRN divide, turn and
//! differentiate; every action goes into the growth log. The log is the single source of both
//! the final organism and growth replay: [`Organism::apply`] is the one function that changes
//! an organism, used by [`develop`] and by [`Growth::organism_at`] alike.

use super::genome::{GrnGenome, OUTPUT_COUNT};
use super::hormones;
use super::network::{Grn, STEPS_PER_ACTION, Scratch};
use crate::model::body::{Block, BlockKind, BodyPlan, Voxel};
use crate::model::params::DevParams;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;
use std::fmt;

/// What a hinge remembers of its birth (SPEC 9): the GRN state of the stem cell that made it,
/// right after that cell's 25 steps of the development step, the cell's stem identifier and
/// the step's hormone time `t / (T - 1)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HingeBirth {
    pub stem: u32,
    pub x_birth: f64,
    pub state: Vec<f64>,
}

/// The four rotations of a division plan, named as the output proteins.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Turn {
    TurnRight,
    TurnLeft,
    TurnTop,
    TurnBottom,
}

impl Turn {
    pub const ALL: [Turn; 4] = [Turn::TurnRight, Turn::TurnLeft, Turn::TurnTop, Turn::TurnBottom];
}

/// A stem cell's division plan: forward `d` and up `u`, perpendicular unit axis vectors.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Orientation {
    pub forward: Voxel,
    pub up: Voxel,
}

impl Orientation {
    /// The zygote faces +X with +Y up.
    pub fn zygote() -> Self {
        Orientation {
            forward: Voxel::x(),
            up: Voxel::y(),
        }
    }

    /// `r = d x u`.
    pub fn right(&self) -> Voxel {
        self.forward.cross(&self.up)
    }

    pub fn turned(self, turn: Turn) -> Self {
        let Orientation { forward: d, up: u } = self;
        match turn {
            Turn::TurnRight => Orientation {
                forward: self.right(),
                up: u,
            },
            Turn::TurnLeft => Orientation {
                forward: -self.right(),
                up: u,
            },
            Turn::TurnTop => Orientation { forward: u, up: -d },
            Turn::TurnBottom => Orientation { forward: -u, up: d },
        }
    }
}

/// One stem cell's action in one step, as the growth log records it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(tag = "action")]
pub enum Action {
    /// `new_stem` is the stem identifier of the daughter (the paper's "SyDn").
    SymmetricDivision {
        new_stem: u32,
    },
    AsymmetricDivision,
    Differentiation,
    Rotation {
        turn: Turn,
    },
    SpecialDivision,
}

impl Action {
    /// The paper's Figure 6 abbreviation: SyDn, AsD, Diff, TurnR/L/T/B, SpD.
    pub fn abbreviation(&self) -> String {
        match self {
            Action::SymmetricDivision { new_stem } => format!("SyD{new_stem}"),
            Action::AsymmetricDivision => "AsD".into(),
            Action::Differentiation => "Diff".into(),
            Action::Rotation { turn } => match turn {
                Turn::TurnRight => "TurnR",
                Turn::TurnLeft => "TurnL",
                Turn::TurnTop => "TurnT",
                Turn::TurnBottom => "TurnB",
            }
            .into(),
            Action::SpecialDivision => "SpD".into(),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct StemAction {
    pub stem: u32,
    #[serde(flatten)]
    pub action: Action,
}

/// Everything the stem cells did in development step `t` (0-based), in the order they acted.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct GrowthStep {
    pub t: u32,
    pub actions: Vec<StemAction>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum CellKind {
    /// An undifferentiated cell with its stem identifier and division plan.
    Stem { stem: u32, plan: Orientation },
    /// Differentiated structure (a noop block).
    B,
    /// Hinge cell: its axis is the mother's `u`, its forward the mother's `d` at birth.
    H { hinge_axis: Voxel, forward: Voxel },
    /// Motor cell.
    M,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Cell {
    pub pos: Voxel,
    pub kind: CellKind,
}

/// Why an action could not be applied. Development never produces one; a replay of a log
/// that does not belong to this organism would.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum GrowthError {
    #[error("no living stem cell {0}")]
    NoSuchStem(u32),
    #[error("stem cell {stem} cannot do {action:?} here")]
    Disabled { stem: u32, action: Action },
}

/// The organism at one moment of growth: cells in birth order (the zygote's own cell first),
/// the voxels they occupy, and the living stem cells.
#[derive(Clone, Debug)]
pub struct Organism {
    cells: Vec<Cell>,
    occupied: HashMap<Voxel, usize>,
    /// Cell index of each stem identifier while it is a living stem cell.
    stems: Vec<Option<usize>>,
    max_stem_cells: usize,
}

impl PartialEq for Organism {
    fn eq(&self, other: &Self) -> bool {
        self.cells == other.cells
    }
}

/// Which of the five actions (in output order 0..5) a stem cell may take right now.
pub type Enabled = [bool; 5];

impl Organism {
    pub fn zygote(max_stem_cells: usize) -> Self {
        let cell = Cell {
            pos: Voxel::zeros(),
            kind: CellKind::Stem {
                stem: 0,
                plan: Orientation::zygote(),
            },
        };
        Organism {
            cells: vec![cell],
            occupied: HashMap::from([(cell.pos, 0)]),
            stems: vec![Some(0)],
            max_stem_cells,
        }
    }

    pub fn cells(&self) -> &[Cell] {
        &self.cells
    }

    /// Stem cells ever created, the zygote included.
    pub fn stems_created(&self) -> usize {
        self.stems.len()
    }

    /// Living stem cells in ascending stem identifier: the order in which they act.
    pub fn living_stems(&self) -> Vec<(u32, Cell)> {
        self.stems
            .iter()
            .enumerate()
            .filter_map(|(s, c)| c.map(|i| (s as u32, self.cells[i])))
            .collect()
    }

    pub fn is_free(&self, v: &Voxel) -> bool {
        !self.occupied.contains_key(v)
    }

    fn stem(&self, stem: u32) -> Result<(usize, Voxel, Orientation), GrowthError> {
        let index = self
            .stems
            .get(stem as usize)
            .copied()
            .flatten()
            .ok_or(GrowthError::NoSuchStem(stem))?;
        match self.cells[index] {
            Cell {
                pos,
                kind: CellKind::Stem { plan, .. },
            } => Ok((index, pos, plan)),
            _ => Err(GrowthError::NoSuchStem(stem)),
        }
    }

    /// SPEC 4's enabling rules; Differentiation and Rotation are always possible.
    pub fn enabled(&self, stem: u32) -> Result<Enabled, GrowthError> {
        let (_, pos, plan) = self.stem(stem)?;
        Ok(self.enabled_at(pos, plan))
    }

    fn enabled_at(&self, pos: Voxel, plan: Orientation) -> Enabled {
        let ahead = self.is_free(&(pos + plan.forward));
        let two_ahead = self.is_free(&(pos + 2 * plan.forward));
        let can_add_stem = self.stems.len() < self.max_stem_cells;
        [ahead && can_add_stem, ahead, true, true, ahead && two_ahead]
    }

    fn push(&mut self, cell: Cell) -> usize {
        let index = self.cells.len();
        let previous = self.occupied.insert(cell.pos, index);
        debug_assert!(previous.is_none(), "two cells in one voxel");
        self.cells.push(cell);
        index
    }

    fn move_cell(&mut self, index: usize, to: Voxel) {
        let from = self.cells[index].pos;
        self.occupied.remove(&from);
        self.cells[index].pos = to;
        let previous = self.occupied.insert(to, index);
        debug_assert!(previous.is_none(), "two cells in one voxel");
    }

    /// Performs one stem cell's action: the only place an organism changes.
    pub fn apply(&mut self, stem: u32, action: Action) -> Result<(), GrowthError> {
        let (index, pos, plan) = self.stem(stem)?;
        let enabled = self.enabled_at(pos, plan);
        let d = plan.forward;
        let disabled = Err(GrowthError::Disabled { stem, action });
        match action {
            Action::SymmetricDivision { new_stem } => {
                if !enabled[0] || new_stem as usize != self.stems.len() {
                    return disabled;
                }
                self.move_cell(index, pos + d);
                let daughter = self.push(Cell {
                    pos,
                    kind: CellKind::Stem { stem: new_stem, plan },
                });
                self.stems.push(Some(daughter));
            }
            Action::AsymmetricDivision => {
                if !enabled[1] {
                    return disabled;
                }
                self.move_cell(index, pos + d);
                self.push(Cell {
                    pos,
                    kind: CellKind::B,
                });
            }
            Action::Differentiation => {
                self.cells[index].kind = CellKind::B;
                self.stems[stem as usize] = None;
            }
            Action::Rotation { turn } => {
                self.cells[index].kind = CellKind::Stem {
                    stem,
                    plan: plan.turned(turn),
                };
            }
            Action::SpecialDivision => {
                if !enabled[4] {
                    return disabled;
                }
                self.move_cell(index, pos + 2 * d);
                self.push(Cell {
                    pos,
                    kind: CellKind::H {
                        hinge_axis: plan.up,
                        forward: d,
                    },
                });
                self.push(Cell {
                    pos: pos + d,
                    kind: CellKind::M,
                });
            }
        }
        Ok(())
    }

    /// The cells of a body laid block by block (a direct genome's, SPEC 11): no stem cells.
    pub fn laid(blocks: impl IntoIterator<Item = Block>) -> Organism {
        let cells: Vec<Cell> = blocks
            .into_iter()
            .map(|b| Cell {
                pos: b.pos,
                kind: match (b.kind, b.axis, b.forward) {
                    (BlockKind::Hinge, Some(hinge_axis), Some(forward)) => {
                        CellKind::H { hinge_axis, forward }
                    }
                    (BlockKind::Motor, ..) => CellKind::M,
                    _ => CellKind::B,
                },
            })
            .collect();
        let occupied = cells.iter().enumerate().map(|(k, c)| (c.pos, k)).collect();
        Organism {
            cells,
            occupied,
            stems: Vec::new(),
            max_stem_cells: 0,
        }
    }

    /// The robot this organism becomes: stem and B-cells are noop blocks, H hinge, M motor.
    pub fn body_plan(&self) -> BodyPlan {
        let blocks = self
            .cells
            .iter()
            .map(|c| match c.kind {
                CellKind::Stem { .. } | CellKind::B => Block::new(c.pos, BlockKind::Noop),
                CellKind::H { hinge_axis, forward } => Block {
                    axis: Some(hinge_axis),
                    forward: Some(forward),
                    ..Block::new(c.pos, BlockKind::Hinge)
                },
                CellKind::M => Block::new(c.pos, BlockKind::Motor),
            })
            .collect();
        BodyPlan { blocks }
    }
}

/// The whole growth of one genome: its parameters, the log of every step and each hinge's
/// birth state (in birth order: the order of the hinge blocks in the body plan).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Growth {
    pub params: DevParams,
    pub steps: Vec<GrowthStep>,
    #[serde(skip)]
    pub births: Vec<HingeBirth>,
}

/// Picks the action: the enabled one of outputs 0..5 with the highest concentration (ties:
/// the lower index); for Rotation, the highest of outputs 5..9.
pub fn choose_action(outputs: &[f64], enabled: Enabled, new_stem: u32) -> Action {
    let best = |range: std::ops::Range<usize>, allowed: &dyn Fn(usize) -> bool| {
        range
            .filter(|&i| allowed(i))
            .fold(None, |best: Option<usize>, i| match best {
                Some(b) if outputs[b] >= outputs[i] => Some(b),
                _ => Some(i),
            })
            .expect("Differentiation and Rotation are always enabled")
    };
    match best(0..5, &|i| enabled[i]) {
        0 => Action::SymmetricDivision { new_stem },
        1 => Action::AsymmetricDivision,
        2 => Action::Differentiation,
        3 => Action::Rotation {
            turn: Turn::ALL[best(5..9, &|_| true) - 5],
        },
        _ => Action::SpecialDivision,
    }
}

/// Grows a genome from one cell (SPEC 4). Deterministic: no randomness at all.
pub fn develop(genome: &GrnGenome, params: DevParams) -> (Growth, Organism) {
    let grn = Grn::new(genome);
    let mut organism = Organism::zygote(params.max_stem_cells);
    // GRN state per stem identifier; a daughter starts from a copy of her mother's.
    let mut states: Vec<Vec<f64>> = vec![grn.initial_state()];
    let mut scratch = Scratch::default();
    let mut steps = Vec::new();
    let mut births = Vec::new();
    for t in 0..params.max_steps {
        let acting = organism.living_stems();
        if acting.is_empty() {
            break;
        }
        let mut actions = Vec::with_capacity(acting.len());
        for (stem, _) in acting {
            let state = &mut states[stem as usize];
            hormones::set_inputs(
                genome,
                grn.inputs(),
                state,
                (t, params.max_steps),
                (stem as usize, params.max_stem_cells),
            );
            grn.run(state, STEPS_PER_ACTION, &mut scratch);
            let enabled = organism.enabled(stem).expect("a living stem cell");
            let new_stem = organism.stems_created() as u32;
            // Validation keeps the nine outputs at the head of the chromosome.
            let action = choose_action(&state[..OUTPUT_COUNT], enabled, new_stem);
            organism.apply(stem, action).expect("an enabled action applies");
            match action {
                Action::SymmetricDivision { .. } => {
                    let copy = states[stem as usize].clone();
                    states.push(copy);
                }
                Action::SpecialDivision => births.push(HingeBirth {
                    stem,
                    x_birth: hormones::axis(t, params.max_steps),
                    state: states[stem as usize].clone(),
                }),
                _ => {}
            }
            actions.push(StemAction { stem, action });
        }
        steps.push(GrowthStep { t: t as u32, actions });
    }
    (
        Growth {
            params,
            steps,
            births,
        },
        organism,
    )
}

impl Growth {
    /// The organism after the first `k` steps (k = 0: the zygote alone), rebuilt from the log.
    /// `k` past the end gives the final organism.
    pub fn organism_at(&self, k: usize) -> Result<Organism, GrowthError> {
        let mut organism = Organism::zygote(self.params.max_stem_cells);
        for step in self.steps.iter().take(k) {
            for a in &step.actions {
                organism.apply(a.stem, a.action)?;
            }
        }
        Ok(organism)
    }

    /// The paper's Figure 6: row k is development step k (row 0 the zygote's birth, row k the
    /// actions of t = k - 1, after which the organism is `organism_at(k)`); one column per
    /// stem cell ever created. Cells read "Birth" in the row a stem cell appears, "-" once it
    /// has differentiated, and are empty before its birth.
    pub fn action_table(&self) -> ActionTable {
        // One column per stem identifier the log mentions, so every index below is in range.
        let columns = 1 + self
            .steps
            .iter()
            .flat_map(|step| &step.actions)
            .map(|a| match a.action {
                Action::SymmetricDivision { new_stem } => a.stem.max(new_stem),
                _ => a.stem,
            })
            .max()
            .unwrap_or(0) as usize;
        let mut rows = vec![vec![String::new(); columns]];
        rows[0][0] = "Birth".into();
        let mut ended = vec![false; columns];
        for step in &self.steps {
            let mut row: Vec<String> = ended
                .iter()
                .map(|&e| if e { "-".into() } else { String::new() })
                .collect();
            for a in &step.actions {
                row[a.stem as usize] = a.action.abbreviation();
                match a.action {
                    Action::Differentiation => ended[a.stem as usize] = true,
                    Action::SymmetricDivision { new_stem } => row[new_stem as usize] = "Birth".into(),
                    _ => {}
                }
            }
            rows.push(row);
        }
        ActionTable { rows }
    }
}

/// Rows of the Figure-6 table; `rows[k][s]` is what stem cell s did at step k.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ActionTable {
    pub rows: Vec<Vec<String>>,
}

impl fmt::Display for ActionTable {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let columns = self.rows.first().map_or(0, Vec::len);
        let width = self
            .rows
            .iter()
            .flatten()
            .map(String::len)
            .max()
            .unwrap_or(0)
            .max(5);
        write!(f, "{:>4}", "step")?;
        for s in 0..columns {
            write!(f, "  {:<width$}", format!("s{s}"))?;
        }
        writeln!(f)?;
        for (k, row) in self.rows.iter().enumerate() {
            write!(f, "{k:>4}")?;
            for cell in row {
                write!(f, "  {cell:<width$}")?;
            }
            writeln!(f)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::rng::seeded_rng;
    use proptest::prelude::*;

    fn v(x: i32, y: i32, z: i32) -> Voxel {
        Voxel::new(x, y, z)
    }

    fn stem_plan(o: &Organism, stem: u32) -> (Voxel, Orientation) {
        let (_, cell) = o.living_stems().into_iter().find(|(s, _)| *s == stem).unwrap();
        match cell.kind {
            CellKind::Stem { plan, .. } => (cell.pos, plan),
            _ => unreachable!(),
        }
    }

    #[test]
    fn zygote_faces_x_with_y_up_and_right_is_z() {
        let o = Orientation::zygote();
        assert_eq!((o.forward, o.up, o.right()), (v(1, 0, 0), v(0, 1, 0), v(0, 0, 1)));
    }

    #[test]
    fn the_four_turns_follow_the_spec_table() {
        let z = Orientation::zygote(); // d = +X, u = +Y, r = +Z
        let cases = [
            (Turn::TurnRight, v(0, 0, 1), v(0, 1, 0)),   // d = r
            (Turn::TurnLeft, v(0, 0, -1), v(0, 1, 0)),   // d = -r
            (Turn::TurnTop, v(0, 1, 0), v(-1, 0, 0)),    // (d, u) = (u, -d)
            (Turn::TurnBottom, v(0, -1, 0), v(1, 0, 0)), // (d, u) = (-u, d)
        ];
        for (turn, d, u) in cases {
            let mut o = Organism::zygote(10);
            o.apply(0, Action::Rotation { turn }).unwrap();
            assert_eq!(
                stem_plan(&o, 0),
                (v(0, 0, 0), Orientation { forward: d, up: u }),
                "{turn:?}"
            );
            assert_eq!(o.cells().len(), 1);
        }
        // Four right turns come back; top then bottom undoes itself.
        let r4 = (0..4).fold(z, |o, _| o.turned(Turn::TurnRight));
        assert_eq!(r4, z);
        assert_eq!(z.turned(Turn::TurnTop).turned(Turn::TurnBottom), z);
    }

    #[test]
    fn symmetric_division_puts_the_daughter_at_pos_and_moves_the_mother() {
        let mut o = Organism::zygote(10);
        o.apply(0, Action::SymmetricDivision { new_stem: 1 }).unwrap();
        assert_eq!(stem_plan(&o, 0), (v(1, 0, 0), Orientation::zygote()));
        assert_eq!(stem_plan(&o, 1), (v(0, 0, 0), Orientation::zygote()));
        assert_eq!(o.stems_created(), 2);
    }

    #[test]
    fn asymmetric_division_leaves_a_b_cell() {
        let mut o = Organism::zygote(10);
        o.apply(0, Action::AsymmetricDivision).unwrap();
        assert_eq!(stem_plan(&o, 0).0, v(1, 0, 0));
        assert_eq!(
            o.cells()[1],
            Cell {
                pos: v(0, 0, 0),
                kind: CellKind::B
            }
        );
        assert_eq!(o.stems_created(), 1);
    }

    #[test]
    fn differentiation_ends_the_stem_cell_in_place() {
        let mut o = Organism::zygote(10);
        o.apply(0, Action::Differentiation).unwrap();
        assert_eq!(
            o.cells(),
            &[Cell {
                pos: v(0, 0, 0),
                kind: CellKind::B
            }]
        );
        assert!(o.living_stems().is_empty());
        assert!(
            o.apply(0, Action::Differentiation).is_err(),
            "a B-cell never acts again"
        );
    }

    #[test]
    fn special_division_makes_hinge_motor_and_moves_two() {
        let mut o = Organism::zygote(10);
        o.apply(
            0,
            Action::Rotation {
                turn: Turn::TurnRight,
            },
        )
        .unwrap(); // d = +Z, u = +Y
        o.apply(0, Action::SpecialDivision).unwrap();
        assert_eq!(
            o.cells()[1],
            Cell {
                pos: v(0, 0, 0),
                kind: CellKind::H {
                    hinge_axis: v(0, 1, 0),
                    forward: v(0, 0, 1)
                }
            }
        );
        assert_eq!(
            o.cells()[2],
            Cell {
                pos: v(0, 0, 1),
                kind: CellKind::M
            }
        );
        assert_eq!(stem_plan(&o, 0).0, v(0, 0, 2));
        let plan = o.body_plan();
        assert_eq!(plan.counts().hinge, 1);
        assert_eq!(plan.actuated_hinges(), 1);
    }

    #[test]
    fn division_into_an_occupied_voxel_is_disabled_and_the_next_best_is_taken() {
        // After SyD, stem 1 sits at the origin facing +X, where stem 0 now is.
        let mut o = Organism::zygote(10);
        o.apply(0, Action::SymmetricDivision { new_stem: 1 }).unwrap();
        let enabled = o.enabled(1).unwrap();
        assert_eq!(enabled, [false, false, true, true, false]);
        // SyD is the favourite and AsD second, both disabled: Differentiation is next best.
        let outputs = [0.9, 0.8, 0.3, 0.2, 0.85, 0.0, 0.0, 0.0, 0.0];
        let action = choose_action(&outputs, enabled, 2);
        assert_eq!(action, Action::Differentiation);
        assert!(o.apply(1, Action::AsymmetricDivision).is_err());
        // Nothing in the way two voxels ahead either: special division needs both free.
        let mut o = Organism::zygote(10);
        o.apply(0, Action::AsymmetricDivision).unwrap(); // B at 0, stem at 1
        o.apply(0, Action::Rotation { turn: Turn::TurnLeft }).unwrap();
        o.apply(0, Action::Rotation { turn: Turn::TurnLeft }).unwrap(); // faces -X: B ahead
        assert_eq!(o.enabled(0).unwrap(), [false, false, true, true, false]);
    }

    #[test]
    fn the_stem_limit_disables_symmetric_division() {
        let mut o = Organism::zygote(2);
        o.apply(0, Action::SymmetricDivision { new_stem: 1 }).unwrap();
        assert!(!o.enabled(0).unwrap()[0], "S = 2 stem cells already created");
        assert!(o.enabled(0).unwrap()[1]);
    }

    #[test]
    fn ties_go_to_the_lower_index_and_rotation_reads_outputs_5_to_9() {
        let all = [true; 5];
        assert_eq!(
            choose_action(&[0.2; 9], all, 1),
            Action::SymmetricDivision { new_stem: 1 }
        );
        let outputs = [0.1, 0.1, 0.1, 0.5, 0.1, 0.2, 0.3, 0.3, 0.1];
        assert_eq!(
            choose_action(&outputs, all, 1),
            Action::Rotation { turn: Turn::TurnLeft }
        );
    }

    #[test]
    fn figure_6_table_has_births_and_dashes() {
        let growth = Growth {
            params: DevParams::default(),
            steps: vec![
                GrowthStep {
                    t: 0,
                    actions: vec![StemAction {
                        stem: 0,
                        action: Action::SymmetricDivision { new_stem: 1 },
                    }],
                },
                GrowthStep {
                    t: 1,
                    actions: vec![
                        StemAction {
                            stem: 0,
                            action: Action::Rotation {
                                turn: Turn::TurnBottom,
                            },
                        },
                        StemAction {
                            stem: 1,
                            action: Action::Differentiation,
                        },
                    ],
                },
                GrowthStep {
                    t: 2,
                    actions: vec![StemAction {
                        stem: 0,
                        action: Action::SpecialDivision,
                    }],
                },
            ],
            births: Vec::new(),
        };
        let rows = growth.action_table().rows;
        assert_eq!(
            rows,
            vec![
                vec!["Birth", ""],
                vec!["SyD1", "Birth"],
                vec!["TurnB", "Diff"],
                vec!["SpD", "-"]
            ]
        );
        assert_eq!(growth.organism_at(3).unwrap().body_plan().counts().total(), 4);
    }

    fn check_development(genome: &GrnGenome, params: DevParams) -> Result<(), TestCaseError> {
        let (growth, organism) = develop(genome, params);
        prop_assert!(growth.steps.len() <= params.max_steps);
        prop_assert!(organism.stems_created() <= params.max_stem_cells);
        let cells = organism.cells();
        let mut voxels: Vec<_> = cells.iter().map(|c| c.pos).collect();
        voxels.sort_by_key(|p| (p.x, p.y, p.z));
        voxels.dedup();
        prop_assert_eq!(voxels.len(), cells.len(), "two cells share a voxel");
        let plan = organism.body_plan();
        prop_assert!(plan.is_face_connected());
        prop_assert!(cells.len() <= 1 + 2 * params.max_stem_cells * params.max_steps);
        // Each cell moved at most 2 voxels per step from the origin.
        let reach = 2 * params.max_steps as i32;
        prop_assert!(cells.iter().all(|c| c.pos.abs().max() <= reach));
        // Replaying the log gives the same organism at the end, and every step in between
        // has as many cells as the log implies.
        let replayed = growth.organism_at(growth.steps.len()).unwrap();
        prop_assert_eq!(&replayed, &organism);
        prop_assert_eq!(replayed.body_plan(), plan);
        // Step k's actors are exactly the stem cells living after step k - 1, in ascending
        // identifier: cells born during a step act from the next one.
        for (k, step) in growth.steps.iter().enumerate() {
            let before = growth.organism_at(k).unwrap();
            let living: Vec<u32> = before.living_stems().into_iter().map(|(s, _)| s).collect();
            let acted: Vec<u32> = step.actions.iter().map(|a| a.stem).collect();
            prop_assert_eq!(acted, living, "step {}", k);
            prop_assert_eq!(step.t as usize, k);
        }
        Ok(())
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn development_stays_within_its_bounds(seed in any::<u64>(), steps in 1usize..=30, stems in 1usize..=16) {
            let genome = GrnGenome::random(&mut seeded_rng(seed));
            check_development(&genome, DevParams::new(steps, stems).unwrap())?;
        }

        #[test]
        fn development_with_the_paper_limits(seed in any::<u64>()) {
            check_development(&GrnGenome::random(&mut seeded_rng(seed)), DevParams::default())?;
        }
    }

    #[test]
    fn development_is_deterministic() {
        let g = GrnGenome::random(&mut seeded_rng(11));
        assert_eq!(
            develop(&g, DevParams::default()).0,
            develop(&g, DevParams::default()).0
        );
    }
}
