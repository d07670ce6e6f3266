//! One writer per session file: the window that autosaves into a session holds its lock
//! (`files::Lock`, on `<session>.lock` beside it), and the automated run and the learning
//! kept beside the session are covered by it. A window that opens a session another process
//! holds says so, and goes on in a copy: a new session file holding the same tree, which its
//! new generations then branch from; the locked file is never written.

use super::SessionPath;
use crate::breeding::Session;
use crate::files::{Lock, LockError, saved_genomes};
use crate::sim::breed::Current;
use crate::view::actions::Status;
use bevy::prelude::*;
use std::path::{Path, PathBuf};
use std::time::SystemTime;

/// The lock file of the session file `session`.
pub fn lock_of(session: &Path) -> PathBuf {
    session.with_extension("lock")
}

/// Takes the lock of the session file the window writes into, once it has one; a session
/// held by another process is copied, and the copy is written instead.
pub(super) fn claim(
    mut file: ResMut<SessionPath>,
    session: Res<Current<Session>>,
    mut status: ResMut<Status>,
) {
    let Some(path) = file.path.clone().filter(|_| file.claimed) else {
        return;
    };
    if file.lock.as_ref().is_some_and(|l| l.path() == lock_of(&path)) {
        return;
    }
    match Lock::take(&lock_of(&path), &format!("session {}", path.display())) {
        Ok(lock) => {
            if let Lock::Unsupported { .. } = lock {
                status.fail(format!(
                    "{} cannot be locked on this file system: another window could write into it too",
                    path.display()
                ));
            }
            file.lock = Some(lock);
        }
        Err(held @ (LockError::HeldBy { .. } | LockError::Held { .. })) => {
            go_on_in_a_copy(&mut file, &session, &path, held, &mut status)
        }
        Err(e @ LockError::Io { .. }) => status.fail(format!("{e}; autosaving without a lock")),
    }
}

/// Writes the session as a new file beside `held_path`, which another process holds, and
/// makes it the window's file.
fn go_on_in_a_copy(
    file: &mut SessionPath,
    session: &Session,
    held_path: &Path,
    held: LockError,
    status: &mut Status,
) {
    let folder = held_path.parent().unwrap_or(Path::new("."));
    let asked = folder.join(
        saved_genomes::new_session_path(Path::new(""), SystemTime::now())
            .file_name()
            .map_or_else(|| "copy.ron".into(), PathBuf::from),
    );
    match saved_genomes::save_new_session_in_folder(&asked, session) {
        Ok(copy) => {
            status.ok(format!(
                "{held}: this window goes on in a copy, {}, whose new generations branch from it",
                copy.display()
            ));
            *file = SessionPath {
                written: Some(session.clone()),
                ..SessionPath::reopened(copy)
            };
        }
        Err(e) => {
            status.fail(format!(
                "{held}, and no copy could be written ({e}): nothing is saved"
            ));
            file.path = None;
        }
    }
}
