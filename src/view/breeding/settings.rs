//! The settings for the next generation, at the foot of the side panel: the encoding, the
//! controller, the task, mutation rate, development limits, viability and the seed New random uses next.

use super::NextSeed;
use crate::breeding::{Population, Settings};
use crate::model::{
    Controller, DevParams, Encoding, GENERATION_SIZE, MAX_NODES, MAX_STEM_CELLS_LIMIT, MAX_STEPS_LIMIT,
    MutationRate, RATE_RANGE, Task,
};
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
    genome_rows(ui, settings);
    let mut rate = settings.rate.get();
    ui.label("mutation rate");
    ui.add(
        egui::DragValue::new(&mut rate)
            .range(RATE_RANGE)
            .speed(0.005)
            .max_decimals(4),
    );
    ui.end_row();
    if let Ok(rate) = MutationRate::new(rate) {
        settings.rate = rate;
    }
    limit_rows(ui, settings);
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
    ui.label("max lines");
    ui.add(egui::DragValue::new(&mut settings.viability.max_lines).range(0..=GENERATION_SIZE))
        .on_hover_text("of the nine, bodies one block wide; more are redrawn (9: no limit)");
    ui.end_row();
}

/// The encoding New random draws, and the controller (a direct genome's is always sine).
fn genome_rows(ui: &mut egui::Ui, settings: &mut Settings) {
    ui.label("genome");
    egui::ComboBox::from_id_salt("encoding")
        .selected_text(settings.encoding.name())
        .show_ui(ui, |ui| {
            for e in Encoding::ALL {
                ui.selectable_value(&mut settings.encoding, e, e.name());
            }
        })
        .response
        .on_hover_text(
            "grn: grown by the paper's development; direct: a tree of cubes and servos (New random)",
        );
    ui.end_row();
    if settings.encoding == Encoding::Direct {
        settings.controller = Controller::Sine;
    }
    ui.label("controller");
    ui.add_enabled_ui(settings.encoding == Encoding::Grn, |ui| {
        egui::ComboBox::from_id_salt("controller")
            .selected_text(settings.controller.name())
            .show_ui(ui, |ui| {
                for c in Controller::ALL {
                    ui.selectable_value(&mut settings.controller, c, c.name());
                }
            })
            .response
            .on_hover_text("what drives the hinges of New random's robots and the mutants'");
    });
    ui.end_row();
    task_rows(ui, &mut settings.task);
}

/// The task of the next generation and of New random, one button each (four, all in view),
/// and the rough ground's seed.
fn task_rows(ui: &mut egui::Ui, task: &mut Task) {
    ui.label("task");
    ui.horizontal(|ui| {
        for t in Task::ALL {
            let chosen = task.name() == t.name();
            if ui
                .selectable_label(chosen, t.name())
                .on_hover_text(task_hint(t))
                .clicked()
                && !chosen
            {
                *task = t;
            }
        }
    });
    ui.end_row();
    if let Task::Rough { seed } = task {
        ui.label("seed of the rough ground");
        ui.add(egui::DragValue::new(seed));
        ui.end_row();
    }
}

fn task_hint(task: Task) -> &'static str {
    match task {
        Task::Flat => "flat ground; scored by how far the robot goes",
        Task::Steps => "terraces rising 2 cm every 20 cm from the start; scored by how far the robot goes",
        Task::Rough { .. } => "bumps up to 3 cm on a 10 cm grid; scored by how far the robot goes",
        Task::Push => "a 10 cm ball beside the robot; scored by how far the ball goes",
    }
}

/// Development's limits: steps and stem cells for a GRN, modules for a direct genome.
fn limit_rows(ui: &mut egui::Ui, settings: &mut Settings) {
    let mut p: DevParams = settings.params;
    if settings.encoding == Encoding::Direct {
        ui.label("max modules");
        ui.add(egui::DragValue::new(&mut p.max_modules).range(1..=MAX_NODES));
        ui.end_row();
    } else {
        ui.label("max steps");
        ui.add(egui::DragValue::new(&mut p.max_steps).range(1..=MAX_STEPS_LIMIT));
        ui.end_row();
        ui.label("max stem cells");
        ui.add(egui::DragValue::new(&mut p.max_stem_cells).range(1..=MAX_STEM_CELLS_LIMIT));
        ui.end_row();
    }
    if p.validate().is_ok() {
        settings.params = p;
    }
}
