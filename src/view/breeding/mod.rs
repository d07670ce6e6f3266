//! Making generations from the window: Evolve, New random, Restart, Load (a genome or a
//! session) and the settings for the next generation become [`Breed`] requests to the sim;
//! each generation the sim then announces, or each refusal, is reported in the status line.
//! The settings' part of the panel is `settings.rs`.

mod settings;

pub use settings::{SettingsView, settings_ui};

use crate::breeding::Population;
use crate::files::Document;
use crate::files::saved_genomes::outsider;
use crate::sim::breed::{Breed, BreedRefused, Cause, Current, GenerationStarted};
use crate::view::ActionSet;
use crate::view::actions::{BreedAction, Status, UiAction};
use crate::view::history::SessionPath;
use crate::view::{Mode, Selection};
use bevy::ecs::system::SystemParam;
use bevy::prelude::*;
use std::path::Path;

/// The seed that New random generation (R) uses next; it moves on by one each time, so R
/// always gives new robots and each lineage still records the seed it came from.
#[derive(Resource, Debug)]
pub struct NextSeed(pub u64);

/// What opening `document` (read from `path`) asks of the sim: a genome file becomes the
/// parent of a new generation (robot 1 is it unchanged, eight are its mutants, grown with the
/// parameters it was saved with); a session file is resumed.
pub fn request(document: Document, path: &Path) -> Breed {
    match document {
        Document::Genome(saved) => Breed::Adopt(vec![outsider(*saved, path)]),
        Document::Session(session) => Breed::Resume(Box::new(session)),
    }
}

pub(in crate::view) fn plugin(app: &mut App) {
    let next = app
        .world()
        .resource::<Current<Population>>()
        .settings
        .seed
        .wrapping_add(1);
    app.insert_resource(NextSeed(next)).add_systems(
        Update,
        (breed.run_if(in_state(Mode::Live)), announce)
            .chain()
            .in_set(ActionSet::CarryOut),
    );
}

/// What the breeding actions change.
#[derive(SystemParam)]
struct BreedControls<'w> {
    population: ResMut<'w, Current<Population>>,
    selection: ResMut<'w, Selection>,
    next_seed: ResMut<'w, NextSeed>,
    status: ResMut<'w, Status>,
    session_file: ResMut<'w, SessionPath>,
    requests: MessageWriter<'w, Breed>,
}

fn breed(mut actions: MessageReader<UiAction>, mut b: BreedControls) {
    for action in actions.read().filter_map(UiAction::breed) {
        match action {
            BreedAction::FromSelected => match b.selection.selected.take() {
                None => b
                    .status
                    .fail("Breed: click the robot you like first (or press 1-9)"),
                Some(slot) => {
                    b.requests.write(Breed::Mutants(slot));
                }
            },
            BreedAction::NewRandom => {
                let seed = b.next_seed.0;
                b.next_seed.0 = seed.wrapping_add(1);
                b.selection.selected = None;
                b.requests.write(Breed::NewRandom(seed));
            }
            BreedAction::Restart => {
                b.requests.write(Breed::Restart);
            }
            BreedAction::Load(path) => match crate::files::load_document(path) {
                Ok(document) => {
                    let request = request(document, path);
                    if let Breed::Resume(_) = request {
                        b.session_file.pending = Some(path.clone());
                    } else {
                        b.selection.selected = Some(0);
                    }
                    b.requests.write(request);
                }
                Err(e) => b.status.fail(format!("Load failed: {e}")),
            },
            BreedAction::Configure { settings, next_seed } => {
                b.population.settings = *settings;
                b.next_seed.0 = *next_seed;
            }
        }
    }
}

/// What a line limit did to a random generation: ", 3 of 9 lines (at most 3)".
fn line_limit(population: &Population) -> String {
    let k = population.settings.viability.max_lines;
    if k >= crate::model::GENERATION_SIZE {
        return String::new();
    }
    let lines = population
        .robots()
        .iter()
        .filter(|r| crate::model::Shape::of(&r.body_plan) == crate::model::Shape::Line)
        .count();
    let draws: u32 = population.robots().iter().map(|r| r.draws).sum();
    format!(", {lines} of 9 lines (at most {k}; {draws} tries)")
}

/// Says what each new generation is, or why a request was refused.
fn announce(
    mut started: MessageReader<GenerationStarted>,
    mut refused: MessageReader<BreedRefused>,
    population: Res<Current<Population>>,
    mut status: ResMut<Status>,
) {
    for e in refused.read() {
        status.fail(e.to_string());
    }
    for g in started.read() {
        let text = match &g.cause {
            Cause::First | Cause::Restart => continue,
            Cause::Random { seed } => {
                format!(
                    "new random generation 0 from seed {seed}{}",
                    line_limit(&population)
                )
            }
            Cause::Bred { parent } => {
                format!(
                    "generation {}: nine mutants of robot {}",
                    g.generation,
                    parent + 1
                )
            }
            Cause::Adopted { source } => format!(
                "loaded {source}: generation {} is it (robot 1) and eight mutants",
                g.generation
            ),
            Cause::Searched { robot, summary } => format!(
                "generation {}: the best of an automated run{} ({summary})",
                g.generation,
                robot.map_or(String::new(), |r| format!(" from robot {}", r + 1))
            ),
            Cause::Learned { robot, summary } => format!(
                "generation {}: the same nine, robot {} with its learned gait ({summary})",
                g.generation,
                robot + 1
            ),
            Cause::Revisited { .. } => format!("generation {} again", g.generation),
            Cause::Resumed { .. } => format!("session reopened at generation {}", g.generation),
        };
        status.ok(text);
    }
}
