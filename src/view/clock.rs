//! Pause, resume and the speed of the sim clock, from the window (Live only: a replay keeps
//! the clock paused and gives it back as it was).

use super::Mode;
use super::actions::{ActionSet, ClockAction, UiAction};
use crate::sim::oscillator::SimClock;
use bevy::prelude::*;

pub(super) fn plugin(app: &mut App) {
    app.add_systems(
        Update,
        control.run_if(in_state(Mode::Live)).in_set(ActionSet::CarryOut),
    );
}

fn control(mut actions: MessageReader<UiAction>, mut clock: ResMut<SimClock>) {
    for action in actions.read().filter_map(UiAction::clock) {
        match *action {
            ClockAction::TogglePause => {
                let paused = !clock.paused();
                clock.set_paused(paused);
            }
            ClockAction::SetSpeed(speed) => clock.set_speed(speed),
        }
    }
}
