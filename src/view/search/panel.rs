//! The side panel's part for automated runs: Evolve automatically with the next run's plan
//! beside it, and while one runs its progress, a live plot of the survivors' best and
//! median fitness, and Cancel.

use super::{RunningSearch, Searches};
use crate::breeding::{CurvePoint, DROPS_RANGE, Fitness, POPULATION_RANGE};
use crate::model::Task;
use crate::view::actions::{SearchAction, UiAction};
use bevy::prelude::*;
use bevy_egui::egui;
use egui_plot::{Legend, Line, Plot, PlotPoints};
use std::ops::RangeInclusive;

/// The window offers shorter ranges than the command line: a run here shares the machine
/// with the live arena.
const GENERATIONS_SHOWN: u32 = 1000;
const POPULATION_SHOWN: usize = 200;
const SECONDS_SHOWN: RangeInclusive<f64> = 6.0..=120.0;
const DROPS_HINT: &str = "A robot scores the smallest distance of its drops: each turned about \
    the vertical, every second one solved twice as hard";

pub fn search_row(
    ui: &mut egui::Ui,
    searches: &Searches,
    chosen: bool,
    task: Task,
    actions: &mut MessageWriter<UiAction>,
) {
    let idle = searches.running.is_none();
    let mut plan = searches.plan;
    if plan.validate_on(task).is_err() {
        plan.fitness = Fitness::default_for(task);
    }
    ui.horizontal(|ui| {
        let start = egui::Button::new("Evolve automatically (A)");
        if ui.add_enabled(chosen && idle, start).clicked() {
            actions.write(UiAction::Search(SearchAction::Start));
        }
        ui.add_enabled_ui(idle, |ui| {
            egui::ComboBox::from_id_salt("fitness")
                .selected_text(plan.fitness.name())
                .show_ui(ui, |ui| {
                    for f in Fitness::for_task(task) {
                        ui.selectable_value(&mut plan.fitness, f, f.name());
                    }
                });
        });
    });
    ui.add_enabled_ui(idle, |ui| {
        ui.horizontal(|ui| {
            let generations = egui::DragValue::new(&mut plan.generations).range(1..=GENERATIONS_SHOWN);
            ui.add(generations.suffix(" generations"));
            let population = egui::DragValue::new(&mut plan.population)
                .range(*POPULATION_RANGE.start()..=POPULATION_SHOWN);
            ui.add(population.prefix("of "));
            let seconds = egui::DragValue::new(&mut plan.seconds)
                .range(SECONDS_SHOWN)
                .speed(1.0);
            ui.add(seconds.suffix(" s"));
            if plan.fitness.is_run() {
                let suffix = if plan.drops == 1 { " drop" } else { " drops" };
                let drops = egui::DragValue::new(&mut plan.drops).range(DROPS_RANGE);
                ui.add(drops.suffix(suffix)).on_hover_text(DROPS_HINT);
            }
        });
    });
    if plan != searches.plan {
        actions.write(UiAction::Search(SearchAction::Plan(plan)));
    }
    if let Some(running) = &searches.running {
        progress(ui, running, actions);
    }
    if let Some(stopped) = searches.stopped.as_ref().filter(|_| idle) {
        let text = format!("Stopped run: {}", stopped.summary());
        if let Some(offer) = stopped_row(ui, &text, "Resume (Shift+A)") {
            actions.write(UiAction::Search(match offer {
                Offer::Resume => SearchAction::Resume,
                Offer::Discard => SearchAction::Discard,
            }));
        }
    }
}

/// What a person did with work found stopped.
pub enum Offer {
    Resume,
    Discard,
}

/// A stopped run's or learning's line, with Resume (labelled `resume`) and Discard.
pub fn stopped_row(ui: &mut egui::Ui, text: &str, resume: &str) -> Option<Offer> {
    ui.horizontal_wrapped(|ui| {
        ui.label(text);
        let resumed = ui.button(resume).clicked();
        let discarded = ui.button("Discard").clicked();
        match (resumed, discarded) {
            (true, _) => Some(Offer::Resume),
            (false, true) => Some(Offer::Discard),
            (false, false) => None,
        }
    })
    .inner
}

/// Work under way: its progress bar with `text`; true when Cancel is clicked.
pub fn progress_bar(ui: &mut egui::Ui, fraction: f32, text: String) -> bool {
    ui.horizontal(|ui| {
        ui.add(egui::ProgressBar::new(fraction).text(text).desired_width(260.0));
        ui.button("Cancel").clicked()
    })
    .inner
}

/// The run under way: its progress bar, Cancel, and its curve so far.
fn progress(ui: &mut egui::Ui, running: &RunningSearch, actions: &mut MessageWriter<UiAction>) {
    let lines = running.lines();
    let plan = &running.search.plan;
    let text = format!(
        "robot {}: gen {}/{}, {}/{} evaluated",
        running.from.robot + 1,
        lines.last().map_or(0, |l| l.generation),
        plan.generations,
        running.evaluated(),
        plan.evaluations()
    );
    if progress_bar(ui, running.fraction(), text) {
        actions.write(UiAction::Search(SearchAction::Cancel));
    }
    let curve: Vec<CurvePoint> = lines.iter().map(CurvePoint::from).collect();
    fitness_plot(ui, "live fitness", &curve, 110.0);
}

/// One of a curve's values over evaluations (also the plots window's).
pub fn series(curve: &[CurvePoint], f: fn(&CurvePoint) -> f64) -> PlotPoints<'static> {
    curve.iter().map(|p| [p.evaluations as f64, f(p)]).collect()
}

/// The survivors' best and median fitness over evaluations.
pub fn fitness_plot(ui: &mut egui::Ui, id: &str, curve: &[CurvePoint], height: f32) {
    let series = |f| series(curve, f);
    Plot::new(id)
        .height(height)
        .legend(Legend::default())
        .x_axis_label("evaluations")
        .include_y(0.0)
        .show(ui, |plot| {
            plot.line(Line::new("best", series(|p| p.best)));
            plot.line(Line::new("median", series(|p| p.median)));
        });
}
