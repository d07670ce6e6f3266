//! The right-hand panel's frame: the generation and its lineage, the clock, the row of
//! actions, then each group's own part (the robot cards, the Load list, the settings), with
//! the last message at its foot. Every widget writes a [`UiAction`]; the panel changes
//! nothing itself.

use crate::breeding::{Population, Session};
use crate::model::Task;
use crate::runs::trial::TRIAL_RANGE_S;
use crate::sim::arena::DropSide;
use crate::sim::breed::Current;
use crate::sim::clock::SimClock;
use crate::view::actions::{
    BreedAction, FileAction, HistoryAction, PlotAction, Status, TrialAction, UiAction, ViewAction,
};
use crate::view::breeding::{SettingsView, settings_ui};
use crate::view::cards::Cards;
use crate::view::cards::{CardsView, robot_cards};
use crate::view::clock::{self, RunningSpeed};
use crate::view::files::{LoadView, load_list};
use crate::view::input::PanelArea;
use crate::view::learning::{Learnings, learn_row};
use crate::view::search::Searches;
use crate::view::search::search_row;
use crate::view::state::Selection;
use crate::view::theme::{ERROR_COLOUR, action_button};
use crate::view::trial::Trials;
use crate::view::{Mode, PanelSet};
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use bevy_egui::{EguiContexts, EguiPrimaryContextPass, egui};
use egui::RichText;

/// The right panel's width in logical pixels: wide enough for a card, narrow enough to leave
/// most of a 1280-pixel window to the robots.
const PANEL_WIDTH: f32 = 350.0;

pub(in crate::view) fn plugin(app: &mut App) {
    app.add_systems(EguiPrimaryContextPass, side_panel.in_set(PanelSet::Side));
}

/// What the frame reads; each group's part brings its own.
#[derive(SystemParam)]
struct Frame<'w, 's> {
    population: Res<'w, Current<Population>>,
    session: Res<'w, Current<Session>>,
    clock: Res<'w, SimClock>,
    running: Res<'w, RunningSpeed>,
    selection: Res<'w, Selection>,
    status: Res<'w, Status>,
    mode: Res<'w, State<Mode>>,
    cards: Res<'w, Cards>,
    trials: Res<'w, Trials>,
    searches: Res<'w, Searches>,
    learnings: Res<'w, Learnings>,
    card_view: CardsView<'w, 's>,
    load_view: LoadView<'w>,
    settings_view: SettingsView<'w>,
}

fn side_panel(
    mut contexts: EguiContexts,
    frame: Frame,
    mut area: ResMut<PanelArea>,
    mut actions: MessageWriter<UiAction>,
) -> Result {
    let ctx = contexts.ctx_mut()?.clone();
    let mut root = egui::Ui::new(
        ctx.clone(),
        "root".into(),
        egui::UiBuilder::new()
            .layer_id(egui::LayerId::background())
            .max_rect(ctx.viewport_rect()),
    );
    let right = egui::Panel::right("panel")
        .exact_size(PANEL_WIDTH)
        .resizable(false)
        .show(&mut root, |ui| {
            // The last message sits at the panel's foot, so it never moves a button.
            egui::Panel::bottom("status").show(ui, |ui| status_line(ui, &frame.status));
            egui::ScrollArea::vertical().show(ui, |ui| {
                header(ui, &frame, &mut actions);
                ui.separator();
                robot_cards(ui, &frame.card_view, &mut actions);
                ui.separator();
                load_list(ui, &frame.load_view, &mut actions);
                settings_ui(ui, &frame.settings_view, &mut actions);
            });
        })
        .response
        .rect
        .width();
    *area = PanelArea { right, bottom: 0.0 };
    Ok(())
}

fn header(ui: &mut egui::Ui, frame: &Frame, actions: &mut MessageWriter<UiAction>) {
    let task = frame.population.current().settings.task;
    let on = match task {
        Task::Flat => String::new(),
        task => format!(" · {task}"),
    };
    ui.heading(format!("Generation {}{on}", frame.population.generation()));
    ui.label(RichText::new(lineage(&frame.population)).small());
    ui.add_space(4.0);
    ui.label(clock::clock_line(
        &frame.clock,
        frame.population.current().settings.controller,
    ));
    if let Some(actual) = frame.running.falling_behind(frame.clock.speed()) {
        let text = format!(
            "×{} chosen, running at ×{actual:.2}: physics cannot keep up",
            frame.clock.speed()
        );
        ui.colored_label(ERROR_COLOUR, RichText::new(text).small());
    }
    ui.add_enabled_ui(*frame.mode.get() == Mode::Live, |ui| {
        clock::clock_buttons(ui, &frame.clock, actions);
        ui.add_space(4.0);
        action_buttons(ui, frame, actions);
        trial_row(ui, &frame.trials, actions);
        let chosen = frame.selection.selected.is_some();
        search_row(ui, &frame.searches, chosen, task, actions);
        learn_row(ui, &frame.learnings, chosen, actions);
    });
}

fn action_buttons(ui: &mut egui::Ui, frame: &Frame, actions: &mut MessageWriter<UiAction>) {
    let chosen = frame.selection.selected.is_some();
    ui.horizontal(|ui| {
        let evolve = UiAction::Breed(BreedAction::FromSelected);
        action_button(ui, chosen, "Breed from selected (E)", evolve, actions);
        let random = UiAction::Breed(BreedAction::NewRandom);
        action_button(ui, true, "New random (R)", random, actions);
    });
    ui.horizontal(|ui| {
        action_button(ui, chosen, "Replay growth (G)", UiAction::EnterReplay, actions);
        let overview = UiAction::View(ViewAction::Overview);
        action_button(ui, true, "Overview (Home)", overview, actions);
    });
    ui.horizontal(|ui| {
        action_button(
            ui,
            chosen,
            "Save selected (S)",
            UiAction::File(FileAction::Save),
            actions,
        );
        let ticked = frame.cards.ticked().len();
        let export = format!("Export chosen ({ticked})");
        action_button(
            ui,
            ticked > 0,
            &export,
            UiAction::File(FileAction::Export),
            actions,
        );
    });
    ui.horizontal(|ui| {
        let (back, forward) = (
            frame.session.back_node().is_some(),
            frame.session.forward_node().is_some(),
        );
        let history = |step| UiAction::History(step);
        action_button(ui, back, "Back (Ctrl+Z)", history(HistoryAction::Back), actions);
        let forward_text = "Forward (Ctrl+Shift+Z)";
        action_button(
            ui,
            forward,
            forward_text,
            history(HistoryAction::Forward),
            actions,
        );
        action_button(ui, true, "History (H)", history(HistoryAction::Toggle), actions);
    });
}

/// Run trial, its seconds, which way up it lands, and Plots; the trial's progress while one
/// runs.
fn trial_row(ui: &mut egui::Ui, trials: &Trials, actions: &mut MessageWriter<UiAction>) {
    let mut seconds = trials.seconds;
    let mut upside_down = trials.side == DropSide::UpsideDown;
    ui.horizontal(|ui| {
        let idle = trials.running.is_none();
        action_button(
            ui,
            idle,
            "Run trial (T)",
            UiAction::Trial(TrialAction::Run),
            actions,
        );
        let field = egui::DragValue::new(&mut seconds)
            .range(TRIAL_RANGE_S)
            .speed(1.0)
            .suffix(" s");
        ui.add_enabled(idle, field);
        let turn_over = egui::Checkbox::new(&mut upside_down, "upside down");
        let turned = ui
            .add_enabled(idle, turn_over)
            .on_hover_text("land the trial's robots turned over");
        if turned.changed() {
            let side = if upside_down {
                DropSide::UpsideDown
            } else {
                DropSide::Upright
            };
            actions.write(UiAction::Trial(TrialAction::SetSide(side)));
        }
        action_button(
            ui,
            true,
            "Plots (L)",
            UiAction::Plots(PlotAction::Toggle),
            actions,
        );
    });
    if seconds != trials.seconds {
        actions.write(UiAction::Trial(TrialAction::SetSeconds(seconds)));
    }
    if let Some(running) = &trials.running {
        let text = format!("trial of generation {}", running.generation);
        ui.add(
            egui::ProgressBar::new(running.fraction())
                .text(text)
                .animate(true),
        );
    }
}

/// "gen 0 (seed 1) > robot 6 > gen 1 > loaded a.ron > gen 2" (egui's fonts have no arrow).
fn lineage(population: &Population) -> String {
    let mut text = String::new();
    for record in population.lineage() {
        if record.generation == 0 || record.parent.is_none() && record.source.is_none() {
            text = format!("gen {} (seed {})", record.generation, record.seed);
            continue;
        }
        match (&record.parent, &record.source) {
            (Some(p), _) => text += &format!(" > robot {}", p.slot + 1),
            (None, Some(source)) => text += &format!(" > loaded {source}"),
            (None, None) => {}
        }
        text += &format!(" > gen {}", record.generation);
    }
    text
}

fn status_line(ui: &mut egui::Ui, status: &Status) {
    if status.text.is_empty() {
        ui.label(RichText::new("Click a robot you like, then Breed from selected (E).").small());
        return;
    }
    let text = RichText::new(&status.text).small();
    if status.error {
        ui.colored_label(ERROR_COLOUR, text);
    } else {
        ui.label(text);
    }
}
