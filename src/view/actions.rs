//! What a person can ask for, from a button, a key or a click: one message type, grouped by
//! the concern that carries it out. Each group has one handler, in its own file, gated by the
//! mode it works in; what arrives in the wrong mode is answered here.

use super::{ActionSet, Mode};
use crate::breeding::{LearnPlan, SearchPlan, Settings};
use crate::sim::arena::DropSide;
use bevy::prelude::*;
use std::path::PathBuf;

#[derive(Message, Clone, Debug, PartialEq)]
pub enum UiAction {
    /// Looking at the robots (input/camera.rs, in Live).
    View(ViewAction),
    /// Making generations (breeding/, in Live).
    Breed(BreedAction),
    /// The sim clock (clock.rs, in Live).
    Clock(ClockAction),
    /// Moving through the session's generations (history/, in Live).
    History(HistoryAction),
    /// Files of `saved_genomes/` that leave the robots as they are (files/, in any mode).
    File(FileAction),
    /// How the robot cards are listed (cards/, in any mode).
    Cards(CardAction),
    /// Locomotion trials of the current nine (trial/, in Live).
    Trial(TrialAction),
    /// Automated runs from the selected robot (search/, in Live).
    Search(SearchAction),
    /// Learning a gait for the selected robot (learning/, in Live).
    Learn(LearnAction),
    /// The plots window (plots/, in any mode).
    Plots(PlotAction),
    /// Open the selected robot's growth replay (replay/, in Live).
    EnterReplay,
    /// Controls of an open replay (replay/, in Replay).
    Replay(ReplayControl),
}

/// Each group's handler reads only its own group: `actions.read().filter_map(UiAction::breed)`.
impl UiAction {
    pub fn view(&self) -> Option<&ViewAction> {
        match self {
            UiAction::View(a) => Some(a),
            _ => None,
        }
    }

    pub fn breed(&self) -> Option<&BreedAction> {
        match self {
            UiAction::Breed(a) => Some(a),
            _ => None,
        }
    }

    pub fn clock(&self) -> Option<&ClockAction> {
        match self {
            UiAction::Clock(a) => Some(a),
            _ => None,
        }
    }

    pub fn history(&self) -> Option<&HistoryAction> {
        match self {
            UiAction::History(a) => Some(a),
            _ => None,
        }
    }

    pub fn file(&self) -> Option<&FileAction> {
        match self {
            UiAction::File(a) => Some(a),
            _ => None,
        }
    }

    pub fn cards(&self) -> Option<&CardAction> {
        match self {
            UiAction::Cards(a) => Some(a),
            _ => None,
        }
    }

    pub fn trial(&self) -> Option<&TrialAction> {
        match self {
            UiAction::Trial(a) => Some(a),
            _ => None,
        }
    }

    pub fn search(&self) -> Option<&SearchAction> {
        match self {
            UiAction::Search(a) => Some(a),
            _ => None,
        }
    }

    pub fn learn(&self) -> Option<&LearnAction> {
        match self {
            UiAction::Learn(a) => Some(a),
            _ => None,
        }
    }

    pub fn plots(&self) -> Option<&PlotAction> {
        match self {
            UiAction::Plots(a) => Some(a),
            _ => None,
        }
    }

    pub fn replay(&self) -> Option<&ReplayControl> {
        match self {
            UiAction::Replay(a) => Some(a),
            _ => None,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ViewAction {
    /// Choose robot `slot` (a click, or its card).
    Select(usize),
    /// Choose robot `slot` and fly the camera to it, following it (keys 1-9, a double-click).
    Focus(usize),
    /// The camera's view of all nine (Home).
    Overview,
}

#[derive(Clone, Debug, PartialEq)]
pub enum BreedAction {
    /// Nine mutants of the selected robot (Breed from selected, E).
    FromSelected,
    /// Generation 0 of a new lineage, from the next seed.
    NewRandom,
    /// Drop the same robots again.
    Restart,
    /// A genome file becomes robot 1 of a new generation, with eight mutants; a session
    /// file replaces the session.
    Load(PathBuf),
    /// The settings for the next generation, and the seed New random uses next.
    Configure { settings: Settings, next_seed: u64 },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HistoryAction {
    /// The generation the current one was made from (Ctrl+Z).
    Back,
    /// Down the branch again (Ctrl+Shift+Z).
    Forward,
    /// Generation node `node` of the session (a click in the history).
    Revisit(usize),
    /// Open or close the history window (H).
    Toggle,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ClockAction {
    TogglePause,
    SetSpeed(f32),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FileAction {
    /// Save the selected robot's genome.
    Save,
    /// Export the ticked robots.
    Export,
    /// Tick (or untick) robot `slot` for export.
    Choose { slot: usize, chosen: bool },
    /// Read the folder again for the Load list.
    RefreshList,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CardAction {
    /// List the robots by this measure (they keep their numbers).
    SortBy(SortBy),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PlotAction {
    /// Open or close the plots window (L).
    Toggle,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TrialAction {
    /// Run the current nine from a fresh drop, off the frame loop (T).
    Run,
    /// Seconds the next trial runs.
    SetSeconds(f64),
    /// Which way up the next trial's robots land.
    SetSide(DropSide),
    /// Close the ranking.
    Close,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum LearnAction {
    /// A learning for the selected robot, off the frame loop (W).
    Start,
    /// Stop the learning under way; nothing is recorded.
    Cancel,
    /// The plan of the next learning.
    Plan(LearnPlan),
    /// Go on with the learning found stopped beside the reopened session (Shift+W).
    Resume,
    /// Forget that learning: its state is removed.
    Discard,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SearchAction {
    /// An automated run from the selected robot, off the frame loop (A).
    Start,
    /// Stop the run under way; nothing is recorded.
    Cancel,
    /// The plan of the next run.
    Plan(SearchPlan),
    /// Go on with the run found stopped beside the reopened session (Shift+A).
    Resume,
    /// Forget that run: its state is removed.
    Discard,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ReplayControl {
    First,
    Back,
    Forward,
    Last,
    Seek(usize),
    TogglePlay,
    /// Playback speed, development steps per second.
    SetRate(f32),
    Leave,
}

/// The panel's last message: what an action did, or why it could not.
#[derive(Resource, Debug, Default, Clone, PartialEq)]
pub struct Status {
    pub text: String,
    pub error: bool,
}

impl Status {
    pub fn ok(&mut self, text: impl Into<String>) {
        self.text = text.into();
        self.error = false;
        info!("{}", self.text);
    }

    pub fn fail(&mut self, text: impl Into<String>) {
        self.text = text.into();
        self.error = true;
        warn!("{}", self.text);
    }
}

/// What the list can be sorted by: the robot's number, or any measure, largest first.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum SortBy {
    #[default]
    Number,
    Size,
    Symmetry,
    Regularity,
    Joints,
    Limbs,
    LimbLength,
    Branching,
    Coverage,
    Proportion,
    /// How far it has moved since t = 5 s (live).
    Displacement,
}

impl SortBy {
    pub const ALL: [SortBy; 11] = [
        SortBy::Number,
        SortBy::Size,
        SortBy::Symmetry,
        SortBy::Regularity,
        SortBy::Joints,
        SortBy::Limbs,
        SortBy::LimbLength,
        SortBy::Branching,
        SortBy::Coverage,
        SortBy::Proportion,
        SortBy::Displacement,
    ];

    pub fn label(self) -> &'static str {
        match self {
            SortBy::Number => "number",
            SortBy::Size => "size",
            SortBy::Symmetry => "symmetry",
            SortBy::Regularity => "regularity",
            SortBy::Joints => "joints",
            SortBy::Limbs => "limbs",
            SortBy::LimbLength => "limb length",
            SortBy::Branching => "branching",
            SortBy::Coverage => "coverage",
            SortBy::Proportion => "proportion",
            SortBy::Displacement => "displacement",
        }
    }
}

pub(in crate::view) fn plugin(app: &mut App) {
    app.add_message::<UiAction>()
        .init_resource::<Status>()
        .add_systems(OnExit(Mode::Live), drop_pending)
        .add_systems(OnExit(Mode::Replay), drop_pending)
        .add_systems(
            Update,
            refuse_in_replay
                .run_if(in_state(Mode::Replay))
                .in_set(ActionSet::CarryOut),
        );
}

/// What was asked in one mode is not carried out in the next: a handler gated off by its
/// mode would otherwise read the last frames' actions when its mode comes back.
fn drop_pending(mut actions: ResMut<Messages<UiAction>>) {
    actions.clear();
}

/// Generations, the clock and the camera stay put while a replay is open.
fn refuse_in_replay(mut actions: MessageReader<UiAction>, mut status: ResMut<Status>) {
    for action in actions.read() {
        match action {
            UiAction::View(_)
            | UiAction::Breed(_)
            | UiAction::Clock(_)
            | UiAction::History(_)
            | UiAction::Trial(_)
            | UiAction::Search(_)
            | UiAction::Learn(_)
            | UiAction::EnterReplay => {
                status.fail("leave the replay first (Esc)");
            }
            // Carried out in replay too.
            UiAction::File(_) | UiAction::Cards(_) | UiAction::Plots(_) | UiAction::Replay(_) => {}
        }
    }
}
