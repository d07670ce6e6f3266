//! Save, Export and the Load list: the files of `saved_genomes/` that leave the robots as
//! they are, so they work in Live and in Replay alike. (Load makes a generation: breeding/.)
//! The list's part of the panel is `load_list.rs`; the export's contact sheet is drawn by
//! `export_sheet.rs`.

mod export_sheet;
mod load_list;

pub use load_list::{LoadView, load_list};

use crate::breeding::Population;
use crate::export::{ExportError, export_chosen};
use crate::files::saved_genomes::{self, Listing, SessionListing};
use crate::model::BodyPlan;
use crate::sim::breed::Current;
use crate::view::actions::{FileAction, Status, UiAction};
use crate::view::cards::Cards;
use crate::view::{ActionSet, CarryOutOrder};
use crate::view::{SavedGenomesDir, Selection};
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use std::path::PathBuf;
use std::time::SystemTime;

/// An export's contact sheet, to be drawn: the export folder, and each robot's genome file
/// name and body plan.
#[derive(Message, Debug, Clone)]
pub struct SheetWanted {
    pub folder: PathBuf,
    pub robots: Vec<(String, BodyPlan)>,
}

/// The files in `saved_genomes/` as last read (the Load list). The folder is read when the
/// list is first opened and again after a save or an export, not at start-up: every file is
/// parsed, and a folder can hold many.
#[derive(Resource, Debug, Default)]
pub struct SavedList {
    pub files: Vec<Listing>,
    /// The autosaved sessions, newest first.
    pub sessions: Vec<SessionListing>,
    pub error: Option<String>,
    /// False until read, and again once a save or an export changed the folder.
    pub current: bool,
}

/// The export's contact sheet, rendered in the window only.
pub(in crate::view) fn window_plugin(app: &mut App) {
    app.add_plugins(export_sheet::plugin);
}

pub(in crate::view) fn plugin(app: &mut App) {
    app.init_resource::<SavedList>()
        .add_message::<SheetWanted>()
        .add_systems(
            Update,
            files.in_set(ActionSet::CarryOut).in_set(CarryOutOrder::Files),
        );
}

/// What the file actions read and change.
#[derive(SystemParam)]
struct Folder<'w> {
    dir: Res<'w, SavedGenomesDir>,
    population: Res<'w, Current<Population>>,
    selection: Res<'w, Selection>,
    cards: ResMut<'w, Cards>,
    list: ResMut<'w, SavedList>,
    status: ResMut<'w, Status>,
    sheets: MessageWriter<'w, SheetWanted>,
}

fn files(mut actions: MessageReader<UiAction>, mut f: Folder) {
    for action in actions.read().filter_map(UiAction::file) {
        match *action {
            FileAction::Save => save(&mut f),
            FileAction::Export => export(&mut f),
            FileAction::Choose { slot, chosen } => {
                if let Some(card) = f.cards.robots.get_mut(&slot) {
                    card.export = chosen;
                }
            }
            FileAction::RefreshList => refresh(&mut f),
        }
    }
}

fn save(f: &mut Folder) {
    let Some(slot) = f.selection.selected else {
        f.status.fail("Save: select a robot first");
        return;
    };
    match saved_genomes::save_robot(&f.dir.0, &f.population, slot) {
        Ok(path) => {
            f.status
                .ok(format!("saved robot {} as {}", slot + 1, path.display()));
            f.list.current = false;
        }
        Err(e) => f.status.fail(format!("Save failed: {e}")),
    }
}

fn export(f: &mut Folder) {
    let slots = f.cards.ticked();
    let written = saved_genomes::chosen(&f.population, &slots)
        .map_err(ExportError::from)
        .and_then(|robots| export_chosen(&f.dir.0, &robots, SystemTime::now()));
    match written {
        Ok(export) => {
            f.status.ok(format!(
                "exported {} robot(s), {} files, into {}",
                slots.len(),
                export.files.len(),
                export.folder.display()
            ));
            f.list.current = false;
            let robots = slots.iter().zip(&export.genomes).map(|(&slot, genome)| {
                let name = genome.file_name().map(|n| n.to_string_lossy().into_owned());
                (
                    name.unwrap_or_default(),
                    f.population.robots()[slot].body_plan.clone(),
                )
            });
            f.sheets.write(SheetWanted {
                robots: robots.collect(),
                folder: export.folder,
            });
        }
        Err(e) => f.status.fail(format!("Export failed: {e}")),
    }
}

fn refresh(f: &mut Folder) {
    let listed =
        saved_genomes::list(&f.dir.0).and_then(|files| Ok((files, saved_genomes::list_sessions(&f.dir.0)?)));
    let ((files, sessions), error) = match listed {
        Ok(lists) => (lists, None),
        Err(e) => ((Vec::new(), Vec::new()), Some(e.to_string())),
    };
    *f.list = SavedList {
        files,
        sessions,
        error,
        current: true,
    };
}
