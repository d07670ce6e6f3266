//! The side panel's part for learning a gait: Learn a gait with the next learning's plan
//! beside it, and while one runs its progress, the live best and median, and Cancel.

use super::{Learnings, RunningLearning};
use crate::breeding::{CurvePoint, DROPS_RANGE, LearnPlan};
use crate::view::actions::{LearnAction, UiAction};
use crate::view::search::{Offer, fitness_plot, progress_bar, stopped_row};
use bevy::prelude::*;
use bevy_egui::egui;
use std::ops::RangeInclusive;

/// The window offers shorter ranges than the command line: a learning here shares the
/// machine with the live arena.
const TRIES_SHOWN: RangeInclusive<u64> = 1..=5000;
const SECONDS_SHOWN: RangeInclusive<f64> = 6.0..=120.0;

pub fn learn_row(
    ui: &mut egui::Ui,
    learnings: &Learnings,
    chosen: bool,
    actions: &mut MessageWriter<UiAction>,
) {
    let idle = learnings.running.is_none();
    let mut plan = learnings.plan;
    ui.horizontal(|ui| {
        let start = egui::Button::new("Learn a gait (W)");
        let hint =
            "CMA-ES tunes the selected robot's hinges: a period, and an amplitude and a phase per hinge";
        if ui
            .add_enabled(chosen && idle, start)
            .on_hover_text(hint)
            .clicked()
        {
            actions.write(UiAction::Learn(LearnAction::Start));
        }
        ui.add_enabled_ui(idle, |ui| plan_fields(ui, &mut plan));
    });
    if plan != learnings.plan {
        actions.write(UiAction::Learn(LearnAction::Plan(plan)));
    }
    if let Some(running) = &learnings.running {
        progress(ui, running, actions);
    }
    if let Some(stopped) = learnings.stopped.as_ref().filter(|_| idle) {
        let text = format!("Stopped learning: {}", stopped.summary());
        if let Some(offer) = stopped_row(ui, &text, "Resume (Shift+W)") {
            actions.write(UiAction::Learn(match offer {
                Offer::Resume => LearnAction::Resume,
                Offer::Discard => LearnAction::Discard,
            }));
        }
    }
}

fn plan_fields(ui: &mut egui::Ui, plan: &mut LearnPlan) {
    let tries = egui::DragValue::new(&mut plan.evaluations).range(TRIES_SHOWN);
    ui.add(tries.suffix(" tries"));
    let seconds = egui::DragValue::new(&mut plan.seconds)
        .range(SECONDS_SHOWN)
        .speed(1.0);
    ui.add(seconds.suffix(" s"));
    let suffix = if plan.drops == 1 { " drop" } else { " drops" };
    let drops = egui::DragValue::new(&mut plan.drops).range(DROPS_RANGE);
    ui.add(drops.suffix(suffix));
}

/// The learning under way: its progress bar, Cancel, and its best and median so far.
fn progress(ui: &mut egui::Ui, running: &RunningLearning, actions: &mut MessageWriter<UiAction>) {
    let lines = running.lines();
    let best = lines
        .last()
        .map_or(String::new(), |l| format!(", best {:.2} m", l.best));
    let text = format!(
        "robot {}: {}/{} tried{best}",
        running.from.robot + 1,
        running.tried(),
        running.learning.evaluations()
    );
    if progress_bar(ui, running.fraction(), text) {
        actions.write(UiAction::Learn(LearnAction::Cancel));
    }
    let curve: Vec<CurvePoint> = lines.iter().map(CurvePoint::from).collect();
    fitness_plot(ui, "live learning", &curve, 90.0);
}
