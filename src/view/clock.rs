//! Pause, resume and the speed of the sim clock, from the window (Live only: a replay keeps
//! the clock paused and gives it back as it was), the speed the simulation really runs at,
//! which falls below the chosen one when physics cannot keep up, and the clock's line and
//! buttons in the side panel.

use super::Mode;
use super::actions::{BreedAction, ClockAction, UiAction};
use crate::model::Controller;
use crate::sim::clock::{CYCLE_S, MAX_SPEED, MIN_SPEED, Phase, SETTLE_S, SimClock};
use crate::view::ActionSet;
use crate::view::theme::action_button;
use bevy::prelude::*;
use bevy_egui::egui;

const SPEEDS: [f32; 6] = [0.25, 0.5, 1.0, 2.0, 4.0, 8.0];
const _: () = assert!(SPEEDS[0] >= MIN_SPEED && SPEEDS[5] <= MAX_SPEED);

/// Simulated seconds per real second over the last [`SPEED_WINDOW_S`] of real time; None
/// while paused or not yet measured.
#[derive(Resource, Debug, Default)]
pub struct RunningSpeed {
    pub factor: Option<f32>,
    /// Real and simulated seconds when the current window began.
    window_start: Option<(f64, f64)>,
}

const SPEED_WINDOW_S: f64 = 1.0;

impl RunningSpeed {
    /// The speed actually reached, when it is clearly below `chosen` (10% or more).
    pub fn falling_behind(&self, chosen: f32) -> Option<f32> {
        self.factor.filter(|&f| f < 0.9 * chosen)
    }
}

pub(in crate::view) fn plugin(app: &mut App) {
    app.init_resource::<RunningSpeed>().add_systems(
        Update,
        (
            control.run_if(in_state(Mode::Live)).in_set(ActionSet::CarryOut),
            measure_speed,
        ),
    );
}

fn measure_speed(real: Res<Time<Real>>, clock: Res<SimClock>, mut speed: ResMut<RunningSpeed>) {
    let now = (real.elapsed_secs_f64(), clock.seconds());
    if clock.paused() {
        *speed = RunningSpeed::default();
        return;
    }
    match speed.window_start {
        // A restart (the clock went back) starts a new window.
        Some(start) if now.1 >= start.1 => {
            if now.0 - start.0 >= SPEED_WINDOW_S {
                speed.factor = Some(((now.1 - start.1) / (now.0 - start.0)) as f32);
                speed.window_start = Some(now);
            }
        }
        _ => speed.window_start = Some(now),
    }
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

/// "t = 6.2 s · oscillating, first half (1.2 of 6 s)", or for the other controllers
/// "t = 6.2 s · grn controller (1.2 of 6 s)".
pub fn clock_line(clock: &SimClock, controller: Controller) -> String {
    let t = clock.seconds();
    let in_cycle = (t - SETTLE_S).rem_euclid(CYCLE_S);
    let phase = match (clock.phase(), controller) {
        (Phase::Settling, _) => format!("settling ({:.1} of {SETTLE_S:.0} s)", t),
        (Phase::Oscillating { first_half }, Controller::Oscillator) => format!(
            "oscillating, {} half ({in_cycle:.1} of {CYCLE_S:.0} s)",
            if first_half { "first" } else { "second" },
        ),
        (Phase::Oscillating { .. }, c) => format!("{c} controller ({in_cycle:.1} of {CYCLE_S:.0} s)"),
    };
    let paused = if clock.paused() { " · paused" } else { "" };
    format!("t = {t:.1} s · {phase}{paused}")
}

/// Pause or resume, Restart, and the speeds.
pub fn clock_buttons(ui: &mut egui::Ui, clock: &SimClock, actions: &mut MessageWriter<UiAction>) {
    ui.horizontal(|ui| {
        let pause = if clock.paused() { "Resume (P)" } else { "Pause (P)" };
        action_button(
            ui,
            true,
            pause,
            UiAction::Clock(ClockAction::TogglePause),
            actions,
        );
        action_button(
            ui,
            true,
            "Restart (Space)",
            UiAction::Breed(BreedAction::Restart),
            actions,
        );
    });
    ui.horizontal(|ui| {
        ui.label("speed");
        for s in SPEEDS {
            let label = if s < 1.0 {
                format!("×{s}")
            } else {
                format!("×{s:.0}")
            };
            if ui.selectable_label(clock.speed() == s, label).clicked() {
                actions.write(UiAction::Clock(ClockAction::SetSpeed(s)));
            }
        }
    });
}
