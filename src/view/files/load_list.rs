//! The Load list in the side panel: the autosaved sessions (newest first) and the genome
//! files of `saved_genomes/`, each with a button, its name and a summary (in red when it
//! cannot be read).

use super::SavedList;
use crate::view::actions::{BreedAction, FileAction, UiAction};
use crate::view::theme::ERROR_COLOUR;
use crate::view::{Mode, SavedGenomesDir};
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use bevy_egui::egui;
use egui::RichText;
use std::path::Path;

/// What the list reads.
#[derive(SystemParam)]
pub struct LoadView<'w> {
    list: Res<'w, SavedList>,
    dir: Res<'w, SavedGenomesDir>,
    mode: Res<'w, State<Mode>>,
}

pub fn load_list(ui: &mut egui::Ui, view: &LoadView, actions: &mut MessageWriter<UiAction>) {
    let dir = view.dir.0.display().to_string();
    let list = &view.list;
    let count = if list.current {
        let count = |n: usize, what: &str| format!("{n} {what}{}", if n == 1 { "" } else { "s" });
        let (files, sessions) = (list.files.len(), list.sessions.len());
        format!(" ({}, {})", count(files, "genome"), count(sessions, "session"))
    } else {
        String::new()
    };
    let live = *view.mode.get() == Mode::Live;
    egui::CollapsingHeader::new(format!("Load from {dir}/{count}"))
        .id_salt("load")
        .show(ui, |ui| {
            // Opening the list reads the folder if it is not current.
            let clicked = ui.small_button("Refresh").clicked();
            if clicked || !list.current {
                actions.write(UiAction::File(FileAction::RefreshList));
            }
            if let Some(e) = &list.error {
                ui.colored_label(ERROR_COLOUR, e);
            }
            if list.files.is_empty() && list.sessions.is_empty() && list.error.is_none() {
                ui.label("nothing saved yet");
            }
            if !list.sessions.is_empty() {
                // The autosaved sessions, the last written first, then the genomes.
                ui.label(RichText::new("Sessions").strong());
                for file in &list.sessions {
                    let entry = (file.name(), file.summary(), file.session.is_ok());
                    file_entry(ui, (live, "Open"), &file.path, entry, actions);
                }
                ui.label(RichText::new("Genomes").strong());
            }
            for file in &list.files {
                let entry = (file.name(), file.summary(), file.genome.is_ok());
                file_entry(ui, (live, "Load"), &file.path, entry, actions);
            }
        });
}

/// A file of the list: its button and name, then its summary (in red when unreadable).
fn file_entry(
    ui: &mut egui::Ui,
    (live, verb): (bool, &str),
    path: &Path,
    (name, summary, readable): (String, String, bool),
    actions: &mut MessageWriter<UiAction>,
) {
    ui.horizontal(|ui| {
        if ui.add_enabled(live, egui::Button::new(verb).small()).clicked() {
            actions.write(UiAction::Breed(BreedAction::Load(path.to_path_buf())));
        }
        ui.label(name);
    });
    let summary = RichText::new(summary).small();
    if readable {
        ui.label(summary);
    } else {
        ui.colored_label(ERROR_COLOUR, summary);
    }
}
