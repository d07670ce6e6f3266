//! What a person can ask for, from a button, a key or a click, as one message type, and the
//! system that carries it out on the sim's resources. Keys are ignored while egui has the
//! keyboard (a text field or a number being typed).

use super::{Mode, SavedGenomesDir, Selection};
use crate::model::viability::GENERATION_SIZE;
use crate::saved_genomes::{self, Listing};
use crate::sim::oscillator::SimClock;
use crate::sim::population::Population;
use bevy::prelude::*;
use bevy_egui::input::egui_wants_any_keyboard_input;
use std::path::PathBuf;
use std::time::SystemTime;

#[derive(Message, Clone, Debug, PartialEq)]
pub enum UiAction {
    /// Choose robot `slot` (a click, or the panel).
    Select(usize),
    /// Choose robot `slot` and fly the camera to it, following it (keys 1-9, a double-click).
    Focus(usize),
    /// The camera's view of all nine (Home).
    Overview,
    Evolve,
    NewRandom,
    Restart,
    TogglePause,
    SetSpeed(f32),
    Save,
    Load(PathBuf),
    Export,
    RefreshList,
    EnterReplay,
    LeaveReplay,
}

/// The panel's last message: what a file action did, or why it could not.
#[derive(Resource, Debug, Default, Clone)]
pub struct Status {
    pub text: String,
    pub error: bool,
}

impl Status {
    fn ok(&mut self, text: impl Into<String>) {
        self.text = text.into();
        self.error = false;
        info!("{}", self.text);
    }

    fn fail(&mut self, text: impl Into<String>) {
        self.text = text.into();
        self.error = true;
        warn!("{}", self.text);
    }
}

/// The "export" checkbox of each robot card; cleared with every new generation.
#[derive(Resource, Debug, Default)]
pub struct ExportChoice {
    pub chosen: [bool; GENERATION_SIZE],
    /// The `Population::generation_epoch` these ticks belong to.
    generation: Option<u64>,
}

/// The files in `saved_genomes/` as last read (the Load list). The folder is read when the
/// list is first opened and again after a save or an export, not at start-up: every file is
/// parsed, and a folder can hold many.
#[derive(Resource, Debug, Default)]
pub struct SavedList {
    pub files: Vec<Listing>,
    pub error: Option<String>,
    /// False until read, and again once a save or an export changed the folder.
    pub current: bool,
}

/// The seed that New random generation (R) uses next; it moves on by one each time, so R
/// always gives new robots and each lineage still records the seed it came from.
#[derive(Resource, Debug)]
pub struct NextSeed(pub u64);

pub(super) fn plugin(app: &mut App) {
    let next = app.world().resource::<Population>().settings.seed.wrapping_add(1);
    app.add_message::<UiAction>()
        .init_resource::<Status>()
        .init_resource::<ExportChoice>()
        .init_resource::<SavedList>()
        .insert_resource(NextSeed(next))
        .add_systems(
            Update,
            (
                keyboard.run_if(not(egui_wants_any_keyboard_input)),
                apply,
                clear_export_choice,
            )
                .chain(),
        );
}

fn keyboard(keys: Res<ButtonInput<KeyCode>>, mode: Res<State<Mode>>, mut actions: MessageWriter<UiAction>) {
    const DIGITS: [KeyCode; 9] = [
        KeyCode::Digit1,
        KeyCode::Digit2,
        KeyCode::Digit3,
        KeyCode::Digit4,
        KeyCode::Digit5,
        KeyCode::Digit6,
        KeyCode::Digit7,
        KeyCode::Digit8,
        KeyCode::Digit9,
    ];
    if *mode.get() == Mode::Replay {
        // Replay has its own keys (arrows, Escape); see replay.rs.
        return;
    }
    for (slot, key) in DIGITS.iter().enumerate() {
        if keys.just_pressed(*key) {
            actions.write(UiAction::Focus(slot));
        }
    }
    let bindings = [
        (KeyCode::Home, UiAction::Overview),
        (KeyCode::KeyE, UiAction::Evolve),
        (KeyCode::KeyR, UiAction::NewRandom),
        (KeyCode::Space, UiAction::Restart),
        (KeyCode::KeyP, UiAction::TogglePause),
        (KeyCode::KeyG, UiAction::EnterReplay),
        (KeyCode::KeyS, UiAction::Save),
    ];
    for (key, action) in bindings {
        if keys.just_pressed(key) {
            actions.write(action);
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn apply(
    mut actions: MessageReader<UiAction>,
    mut population: ResMut<Population>,
    mut selection: ResMut<Selection>,
    mut clock: ResMut<SimClock>,
    mut status: ResMut<Status>,
    mut list: ResMut<SavedList>,
    mut next_seed: ResMut<NextSeed>,
    mut next_mode: ResMut<NextState<Mode>>,
    mode: Res<State<Mode>>,
    choice: Res<ExportChoice>,
    dir: Res<SavedGenomesDir>,
) {
    let dir = &dir.0;
    for action in actions.read() {
        let live = *mode.get() == Mode::Live;
        match action {
            UiAction::Select(slot) | UiAction::Focus(slot) if *slot < population.robots().len() => {
                if selection.selected != Some(*slot) {
                    info!("selected robot {}", slot + 1);
                }
                selection.selected = Some(*slot);
            }
            UiAction::Select(_) | UiAction::Focus(_) | UiAction::Overview => {}
            UiAction::Evolve if live => match selection.selected {
                None => status.fail("Evolve: click the robot you like first (or press 1-9)"),
                Some(slot) => match population.evolve(slot) {
                    Ok(()) => {
                        selection.selected = None;
                        status.ok(format!(
                            "generation {}: nine mutants of robot {}",
                            population.generation(),
                            slot + 1
                        ));
                    }
                    Err(e) => status.fail(e.to_string()),
                },
            },
            UiAction::NewRandom if live => {
                let seed = next_seed.0;
                population.new_random(seed);
                next_seed.0 = seed.wrapping_add(1);
                selection.selected = None;
                status.ok(format!("new random generation 0 from seed {seed}"));
            }
            UiAction::Restart if live => population.restart(),
            UiAction::TogglePause if live => {
                let paused = !clock.paused();
                clock.set_paused(paused);
            }
            UiAction::SetSpeed(speed) => clock.set_speed(*speed),
            UiAction::Save => match selection.selected {
                None => status.fail("Save: select a robot first"),
                Some(slot) => match saved_genomes::save_robot(dir, &population, slot) {
                    Ok(path) => {
                        status.ok(format!("saved robot {} as {}", slot + 1, path.display()));
                        list.current = false;
                    }
                    Err(e) => status.fail(format!("Save failed: {e}")),
                },
            },
            UiAction::Load(path) if live => match saved_genomes::load(&mut population, path) {
                Ok(()) => {
                    selection.selected = Some(0);
                    status.ok(format!(
                        "loaded {}: generation {} is it (robot 1) and eight mutants",
                        path.display(),
                        population.generation()
                    ));
                }
                Err(e) => status.fail(format!("Load failed: {e}")),
            },
            UiAction::Export => {
                let slots: Vec<usize> = (0..population.robots().len())
                    .filter(|&k| choice.chosen[k])
                    .collect();
                match saved_genomes::export(dir, &population, &slots, SystemTime::now()) {
                    Ok(export) => {
                        status.ok(format!(
                            "exported {} robot(s), {} files, into {}",
                            slots.len(),
                            export.files.len(),
                            export.folder.display()
                        ));
                        list.current = false;
                    }
                    Err(e) => status.fail(format!("Export failed: {e}")),
                }
            }
            UiAction::RefreshList => refresh(&mut list, dir),
            UiAction::EnterReplay if live => match selection.selected {
                None => status.fail("Replay: select a robot first"),
                Some(_) => next_mode.set(Mode::Replay),
            },
            UiAction::LeaveReplay => next_mode.set(Mode::Live),
            // Generations and the clock stay put while a replay is open.
            _ => status.fail("leave the replay first (Esc)"),
        }
    }
}

fn refresh(list: &mut SavedList, dir: &std::path::Path) {
    let (files, error) = match saved_genomes::list(dir) {
        Ok(files) => (files, None),
        Err(e) => (Vec::new(), Some(e)),
    };
    *list = SavedList {
        files,
        error,
        current: true,
    };
}

fn clear_export_choice(population: Res<Population>, mut choice: ResMut<ExportChoice>) {
    let now = Some(population.generation_epoch());
    if choice.generation != now {
        *choice = ExportChoice {
            generation: now,
            ..default()
        };
    }
}
