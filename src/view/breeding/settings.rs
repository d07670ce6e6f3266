//! The settings for the next generation, at the foot of the side panel: the controller,
//! mutation rate, development limits, viability and the seed New random uses next.

use super::NextSeed;
use crate::breeding::{Population, Settings};
use crate::model::growth::{MAX_STEM_CELLS_LIMIT, MAX_STEPS_LIMIT};
use crate::model::mutation::RATE_RANGE;
use crate::model::{Controller, DevParams, MutationRate};
use crate::sim::breed::Current;
use crate::view::Mode;
use crate::view::actions::{BreedAction, UiAction};
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use bevy_egui::egui;

/// What the settings read.
#[derive(SystemParam)]
pub struct SettingsView<'w> {
    population: Res<'w, Current<Population>>,
    next_seed: Res<'w, NextSeed>,
    mode: Res<'w, State<Mode>>,
}

pub fn settings_ui(ui: &mut egui::Ui, view: &SettingsView, actions: &mut MessageWriter<UiAction>) {
    let mut settings = view.population.settings;
    let mut next_seed = view.next_seed.0;
    egui::CollapsingHeader::new("Settings (for the next generation)")
        .id_salt("settings")
        .show(ui, |ui| {
            ui.add_enabled_ui(*view.mode.get() == Mode::Live, |ui| {
                egui::Grid::new("settings-grid")
                    .num_columns(2)
                    .show(ui, |ui| settings_grid(ui, &mut settings, &mut next_seed));
            });
        });
    if settings != view.population.settings || next_seed != view.next_seed.0 {
        actions.write(UiAction::Breed(BreedAction::Configure { settings, next_seed }));
    }
}

fn settings_grid(ui: &mut egui::Ui, settings: &mut Settings, next_seed: &mut u64) {
    ui.label("controller");
    egui::ComboBox::from_id_salt("controller")
        .selected_text(settings.controller.name())
        .show_ui(ui, |ui| {
            for c in Controller::ALL {
                ui.selectable_value(&mut settings.controller, c, c.name());
            }
        })
        .response
        .on_hover_text("what drives the hinges of New random and Evolve's robots");
    ui.end_row();
    let mut rate = settings.rate.get();
    ui.label("mutation rate");
    ui.add(
        egui::DragValue::new(&mut rate)
            .range(RATE_RANGE.0..=RATE_RANGE.1)
            .speed(0.005)
            .max_decimals(4),
    );
    ui.end_row();
    if let Ok(rate) = MutationRate::new(rate) {
        settings.rate = rate;
    }
    let (mut steps, mut stems) = (settings.params.max_steps, settings.params.max_stem_cells);
    ui.label("max steps");
    ui.add(egui::DragValue::new(&mut steps).range(1..=MAX_STEPS_LIMIT));
    ui.end_row();
    ui.label("max stem cells");
    ui.add(egui::DragValue::new(&mut stems).range(1..=MAX_STEM_CELLS_LIMIT));
    ui.end_row();
    if let Ok(params) = DevParams::new(steps, stems) {
        settings.params = params;
    }
    ui.label("min blocks");
    ui.add(egui::DragValue::new(&mut settings.viability.min_blocks).range(0..=10_000));
    ui.end_row();
    ui.label("min hinges");
    ui.add(egui::DragValue::new(&mut settings.viability.min_hinges).range(0..=1_000));
    ui.end_row();
    ui.label("min moving hinges");
    ui.add(egui::DragValue::new(&mut settings.viability.min_moving_hinges).range(0..=1_000))
        .on_hover_text("actuated hinges whose target spans more than 0.3 rad from 11 to 17 s");
    ui.end_row();
    ui.label("distinct bodies");
    ui.checkbox(&mut settings.viability.distinct_bodies, "")
        .on_hover_text("redraw a robot whose body repeats its parent's or an earlier robot's");
    ui.end_row();
    ui.label("seed of New random");
    ui.add(egui::DragValue::new(next_seed));
    ui.end_row();
}
