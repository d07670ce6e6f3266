//! The breeding session in the window: Back, Forward and the history's clicks become the
//! sim's [`Breed`] requests; the robot picked in each generation is recorded; a generation
//! shown again comes back with its pick selected; and every change of the session is
//! autosaved, atomically, to its file. The history window itself is `window.rs`.

mod lock;
mod window;

pub use lock::lock_of;

pub use crate::breeding::{Row, row_text, rows};

use crate::breeding::Session;
use crate::files::saved_genomes::{self, SavedGenomesError};
use crate::sim::breed::{Breed, BreedRefused, Cause, Current, GenerationStarted};
use crate::view::actions::{HistoryAction, Status, UiAction};
use crate::view::{ActionSet, Mode, SaveSet, Selection};
use bevy::prelude::*;
use std::path::PathBuf;

/// Where the session is autosaved.
#[derive(Resource, Debug, Default)]
pub struct SessionPath {
    /// None: not saved (a screenshot run).
    pub path: Option<PathBuf>,
    /// False while `path` is only the name asked for: the first save takes it, or a free
    /// variant of it, so two windows never share a file.
    pub claimed: bool,
    /// A session file being opened; it becomes `path` once the sim has resumed it.
    pub pending: Option<PathBuf>,
    /// The session as last written (or as opened), so an unchanged one is not rewritten.
    written: Option<Session>,
    /// The lock the window holds on `path` ([`lock_of`]) once it writes there.
    lock: Option<crate::files::Lock>,
}

impl SessionPath {
    /// A new session, autosaved as `path` (or a free variant) from its first change.
    pub fn new_file(path: PathBuf) -> Self {
        SessionPath {
            path: Some(path),
            ..default()
        }
    }

    /// A reopened session file, autosaved back into it.
    pub fn reopened(path: PathBuf) -> Self {
        SessionPath {
            path: Some(path),
            claimed: true,
            ..default()
        }
    }

    /// Whether the session file holds `session` as it is.
    pub fn holds(&self, session: &Session) -> bool {
        self.path.is_some() && self.written.as_ref() == Some(session)
    }
}

/// Whether the history window is open (H).
#[derive(Resource, Debug, Default, Clone, Copy, PartialEq, Eq)]
pub struct HistoryWindow {
    pub open: bool,
}

/// The history window, drawn in the window only.
pub(in crate::view) fn window_plugin(app: &mut App) {
    app.add_plugins(window::plugin);
}

pub(in crate::view) fn plugin(app: &mut App) {
    app.init_resource::<SessionPath>()
        .init_resource::<HistoryWindow>()
        .add_systems(Startup, remember_opened)
        .add_systems(
            Update,
            (
                history.run_if(in_state(Mode::Live)),
                after_breeding,
                record_pick.run_if(resource_changed::<Selection>),
            )
                .chain()
                .in_set(ActionSet::CarryOut),
        )
        .add_systems(
            PostUpdate,
            (
                lock::claim.run_if(resource_changed::<SessionPath>),
                autosave.run_if(resource_changed::<Current<Session>>),
            )
                .chain()
                .in_set(SaveSet::Autosave),
        );
}

fn history(
    mut actions: MessageReader<UiAction>,
    mut requests: MessageWriter<Breed>,
    mut window: ResMut<HistoryWindow>,
) {
    for action in actions.read().filter_map(UiAction::history) {
        match action {
            HistoryAction::Back => {
                requests.write(Breed::Back);
            }
            HistoryAction::Forward => {
                requests.write(Breed::Forward);
            }
            HistoryAction::Revisit(node) => {
                requests.write(Breed::Revisit(*node));
            }
            HistoryAction::Toggle => window.open = !window.open,
        }
    }
}

/// A generation shown again comes back with the robot picked in it selected; a session
/// file opened from the list becomes the autosave's file once the sim has resumed it.
fn after_breeding(
    mut started: MessageReader<GenerationStarted>,
    mut refused: MessageReader<BreedRefused>,
    session: Res<Current<Session>>,
    mut selection: ResMut<Selection>,
    mut file: ResMut<SessionPath>,
) {
    for g in started.read() {
        match g.cause {
            Cause::Revisited { node } => selection.selected = session.nodes[node].picked,
            // The robot that learned stays selected, to be watched or bred from.
            Cause::Learned { robot, .. } => selection.selected = Some(robot),
            Cause::Resumed { node } => {
                selection.selected = session.nodes[node].picked;
                if let Some(path) = file.pending.take() {
                    *file = SessionPath::reopened(path);
                }
            }
            Cause::First
            | Cause::Random { .. }
            | Cause::Bred { .. }
            | Cause::Adopted { .. }
            | Cause::Searched { .. }
            | Cause::Restart => {}
        }
    }
    if refused.read().count() > 0 {
        file.pending = None;
    }
}

/// The robot chosen in a generation is its pick (what the history shows, and what a
/// reopened session selects).
fn record_pick(selection: Res<Selection>, mut session: ResMut<Current<Session>>) {
    let Some(slot) = selection.selected else { return };
    if session.nodes[session.current].picked != Some(slot) {
        session.pick(slot);
    }
}

fn remember_opened(session: Res<Current<Session>>, mut file: ResMut<SessionPath>) {
    file.written = Some(session.0.clone());
}

fn autosave(session: Res<Current<Session>>, mut file: ResMut<SessionPath>, mut status: ResMut<Status>) {
    if file.written.as_ref() == Some(&session.0) {
        return;
    }
    let Some(path) = file.path.clone() else { return };
    let saved = if file.claimed {
        crate::files::save_session(&path, &session)
            .map(|()| path)
            .map_err(SavedGenomesError::from)
    } else {
        saved_genomes::save_new_session_in_folder(&path, &session)
    };
    match saved {
        Ok(path) => {
            if !file.claimed {
                info!("autosaving the session to {}", path.display());
            }
            *file = SessionPath {
                written: Some(session.0.clone()),
                pending: file.pending.take(),
                lock: file.lock.take(),
                ..SessionPath::reopened(path)
            };
        }
        Err(e) => status.fail(format!("autosave failed: {e}")),
    }
}
