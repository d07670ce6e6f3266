//! Session files: a breeding session's tree of generations (`breeding::session`), written
//! atomically after every change and checked whole when read.

use super::disk::{FileError, load_with, write_new, write_replacing};
use super::text::{Format, Names, ParseError, Versions, parse, peek, to_text};
use crate::breeding::Session;
use crate::model::{Controller, Task};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The newest version of the session format this app reads. Version 2 added the controller
/// and the moving-hinge minimum to the settings (a version-1 file means the oscillator and a
/// minimum of 1); version 3 the generations of automated runs; version 4 the Sensing
/// controller; version 5 the tasks; version 6 learned gaits. A session is written at 6 when
/// it holds a gait, else at 5 when it names a task other than flat, else at 4 when it names
/// Sensing, at 3 otherwise.
pub const SESSION_FORMAT_VERSION: u32 = VERSIONS.gaits;

const VERSIONS: Versions = Versions {
    before_sensing: 3,
    sensing: 4,
    tasks: 5,
    gaits: 6,
};

fn names(session: &Session) -> Names<impl Iterator<Item = Controller> + '_, impl Iterator<Item = Task> + '_> {
    Names {
        controllers: session.controllers(),
        tasks: session.tasks(),
        gait: session.has_gait(),
    }
}

/// A session file: the breeding session's tree of generations (see `sim::session`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SessionFile {
    pub format_version: u32,
    #[serde(default)]
    pub app_version: String,
    pub session: Session,
}

/// Reads a session document, checking its version, its tree and every setting (the genomes,
/// the rates and the controllers check themselves as they are read), before anything is
/// regrown.
pub fn parse_session(text: &str, format: Format) -> Result<Session, ParseError> {
    peek(text, format, SESSION_FORMAT_VERSION)?;
    let file: SessionFile = parse(text, format)?;
    if file.format_version == 0 {
        return Err(ParseError::VersionZero);
    }
    VERSIONS.check(file.format_version, names(&file.session))?;
    file.session.check()?;
    Ok(file.session)
}

pub fn load_session(path: &Path) -> Result<Session, FileError> {
    load_with(path, parse_session)
}

/// Writes `session` over `path` atomically, as RON.
pub fn save_session(path: &Path, session: &Session) -> Result<(), FileError> {
    write_replacing(path, session_text(session).as_bytes())
}

/// Writes `session` as a new file at `path` (or a free variant of it); returns the path.
pub fn save_new_session(path: &Path, session: &Session) -> Result<PathBuf, FileError> {
    write_new(path, session_text(session).as_bytes())
}

fn session_text(session: &Session) -> String {
    let file = SessionFile {
        format_version: VERSIONS.written(names(session)),
        app_version: env!("CARGO_PKG_VERSION").into(),
        session: session.clone(),
    };
    to_text(&file, Format::Ron)
}
