//! The keyboard, as [`UiAction`]s: one table for the live arena and one for the replay.
//! Keys are ignored while egui has the keyboard (a text field or a number being typed).

use crate::view::ActionSet;
use crate::view::Mode;
use crate::view::actions::{
    BreedAction, ClockAction, FileAction, HistoryAction, LearnAction, PlotAction, ReplayControl,
    SearchAction, TrialAction, UiAction, ViewAction,
};
use bevy::prelude::*;
use bevy_egui::input::egui_wants_any_keyboard_input;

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

pub(super) fn plugin(app: &mut App) {
    app.add_systems(
        Update,
        (
            live.run_if(in_state(Mode::Live)),
            replay.run_if(in_state(Mode::Replay)),
        )
            .run_if(not(egui_wants_any_keyboard_input))
            .in_set(ActionSet::Ask),
    );
}

/// Held now, or pressed this frame: at a few frames a second (llvmpipe) a quick chord can
/// press and release its modifier between two frames.
fn held(keys: &ButtonInput<KeyCode>, modifier: [KeyCode; 2]) -> bool {
    keys.any_pressed(modifier) || keys.any_just_pressed(modifier)
}

fn live(keys: Res<ButtonInput<KeyCode>>, mut actions: MessageWriter<UiAction>) {
    if held(&keys, [KeyCode::ControlLeft, KeyCode::ControlRight]) {
        undo_keys(&keys, &mut actions);
        return;
    }
    for (slot, key) in DIGITS.iter().enumerate() {
        if keys.just_pressed(*key) {
            actions.write(UiAction::View(ViewAction::Focus(slot)));
        }
    }
    let bindings = [
        (KeyCode::Home, UiAction::View(ViewAction::Overview)),
        (KeyCode::KeyE, UiAction::Breed(BreedAction::FromSelected)),
        (KeyCode::KeyR, UiAction::Breed(BreedAction::NewRandom)),
        (KeyCode::Space, UiAction::Breed(BreedAction::Restart)),
        (KeyCode::KeyP, UiAction::Clock(ClockAction::TogglePause)),
        (KeyCode::KeyG, UiAction::EnterReplay),
        (KeyCode::KeyS, UiAction::File(FileAction::Save)),
        (KeyCode::KeyH, UiAction::History(HistoryAction::Toggle)),
        (KeyCode::KeyT, UiAction::Trial(TrialAction::Run)),
        (KeyCode::KeyA, UiAction::Search(SearchAction::Start)),
        (KeyCode::KeyW, UiAction::Learn(LearnAction::Start)),
        (KeyCode::KeyL, UiAction::Plots(PlotAction::Toggle)),
    ];
    let shift = held(&keys, [KeyCode::ShiftLeft, KeyCode::ShiftRight]);
    for (key, action) in bindings {
        if keys.just_pressed(key) {
            actions.write(match action {
                UiAction::Search(SearchAction::Start) if shift => UiAction::Search(SearchAction::Resume),
                UiAction::Learn(LearnAction::Start) if shift => UiAction::Learn(LearnAction::Resume),
                action => action,
            });
        }
    }
}

/// Ctrl+Z goes Back, Ctrl+Shift+Z (or Ctrl+Y) Forward, as undo and redo do elsewhere.
fn undo_keys(keys: &ButtonInput<KeyCode>, actions: &mut MessageWriter<UiAction>) {
    let shift = held(keys, [KeyCode::ShiftLeft, KeyCode::ShiftRight]);
    if keys.just_pressed(KeyCode::KeyZ) {
        let step = if shift {
            HistoryAction::Forward
        } else {
            HistoryAction::Back
        };
        actions.write(UiAction::History(step));
    }
    if keys.just_pressed(KeyCode::KeyY) {
        actions.write(UiAction::History(HistoryAction::Forward));
    }
}

fn replay(keys: Res<ButtonInput<KeyCode>>, mut actions: MessageWriter<UiAction>) {
    let bindings = [
        (KeyCode::ArrowRight, ReplayControl::Forward),
        (KeyCode::ArrowLeft, ReplayControl::Back),
        (KeyCode::Home, ReplayControl::First),
        (KeyCode::End, ReplayControl::Last),
        (KeyCode::Space, ReplayControl::TogglePlay),
        (KeyCode::Escape, ReplayControl::Leave),
        (KeyCode::KeyG, ReplayControl::Leave),
    ];
    for (key, control) in bindings {
        if keys.just_pressed(key) {
            actions.write(UiAction::Replay(control));
        }
    }
}
