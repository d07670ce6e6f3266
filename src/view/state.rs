//! What the window is in: its mode, the robot chosen and the one under the pointer, and the
//! folder its files go to.

use bevy::prelude::*;
use std::path::PathBuf;

/// Live: the nine robots move. Replay: the selected robot's growth, step by step; the live
/// simulation is paused and hidden meanwhile and resumes untouched.
#[derive(States, Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub enum Mode {
    #[default]
    Live,
    Replay,
}

/// Which robot is chosen (clicked, or keys 1-9) and which the pointer is over; 0-based slots.
#[derive(Resource, Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct Selection {
    pub selected: Option<usize>,
    pub hovered: Option<usize>,
}

/// The folder that Save, Load and Export use.
#[derive(Resource, Debug, Clone)]
pub struct SavedGenomesDir(pub PathBuf);
