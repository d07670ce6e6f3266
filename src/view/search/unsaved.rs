//! A finished run's (or learning's) folder stays until the session file holds the
//! generation made from its result: removed at once, a window killed before its next
//! autosave would lose the result with its state. Kept, the reopened session offers the run
//! again, and resuming it makes the same generation.

use super::stopped;
use crate::breeding::Session;
use crate::sim::breed::{Cause, Current, GenerationStarted};
use crate::view::actions::Status;
use crate::view::history::SessionPath;
use bevy::prelude::*;
use std::path::PathBuf;

/// What made a kept folder's result.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Made {
    Search,
    Learning,
}

/// The folders of finished runs and learnings whose generation is not on disk yet.
#[derive(Resource, Debug, Default)]
pub struct Unsaved {
    kept: Vec<Kept>,
}

#[derive(Debug)]
struct Kept {
    folder: PathBuf,
    made: Made,
    /// The generation holding the result has been made.
    recorded: bool,
}

impl Unsaved {
    /// Keeps `folder` until the generation `made` asked for is in the session file.
    pub fn keep_until_saved(&mut self, folder: PathBuf, made: Made) {
        self.kept.push(Kept {
            folder,
            made,
            recorded: false,
        });
    }
}

/// Ends each kept folder once its generation is made and the session file holds it.
pub(super) fn end_saved(
    mut unsaved: ResMut<Unsaved>,
    mut started: MessageReader<GenerationStarted>,
    file: Res<SessionPath>,
    session: Res<Current<Session>>,
    mut status: ResMut<Status>,
) {
    for g in started.read() {
        let made = match g.cause {
            Cause::Searched { .. } => Made::Search,
            Cause::Learned { .. } => Made::Learning,
            Cause::First
            | Cause::Random { .. }
            | Cause::Bred { .. }
            | Cause::Adopted { .. }
            | Cause::Revisited { .. }
            | Cause::Resumed { .. }
            | Cause::Restart => continue,
        };
        if let Some(k) = unsaved.kept.iter_mut().find(|k| k.made == made && !k.recorded) {
            k.recorded = true;
        }
    }
    // Comparing the session with the file's is left until there is something to end.
    if !unsaved.kept.iter().any(|k| k.recorded) || !file.holds(&session) {
        return;
    }
    for k in unsaved.kept.extract_if(.., |k| k.recorded) {
        if let Err(e) = stopped::end(&k.folder) {
            status.fail(format!("{}: the state was not removed: {e}", k.folder.display()));
        }
    }
}
