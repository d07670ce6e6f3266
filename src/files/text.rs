//! Documents as text (SPEC 8): RON for what the app writes into `saved_genomes/`, JSON for
//! interchange, one serde model for both. Every read names where it went wrong: the line and
//! column in RON, the field's path in JSON.

use crate::breeding::SessionError;
use crate::model::{Controller, Encoding, ParamsError, Task};
use serde::de::{DeserializeOwned, IgnoredAny};
use serde::{Deserialize, Deserializer, Serialize};
use std::path::Path;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Ron,
    Json,
}

impl Format {
    /// By extension: `.json` is JSON, `.ron` is RON, anything else is `None`.
    pub fn from_path(path: &Path) -> Option<Format> {
        match path.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "json" => Some(Format::Json),
            "ron" => Some(Format::Ron),
            _ => None,
        }
    }

    /// A JSON document starts with `{` or `[`; a RON struct with `(` or a name.
    pub fn sniff(text: &str) -> Format {
        match text.trim_start().chars().next() {
            Some('{') | Some('[') => Format::Json,
            _ => Format::Ron,
        }
    }
}

/// Why a document's text is not what it should be; one line, naming the place.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ParseError {
    #[error("the file is empty")]
    Empty,
    #[error(
        "format_version {found} is newer than this Watchmaker reads ({newest}); update Watchmaker to open it"
    )]
    Newer { found: u64, newest: u32 },
    #[error("format_version 0 is not a Watchmaker format")]
    VersionZero,
    #[error("the {controller} controller needs format_version {needs}, and this file says {found}")]
    OlderThanController {
        controller: Controller,
        found: u32,
        needs: u32,
    },
    #[error("the {task} task needs format_version {needs}, and this file says {found}")]
    OlderThanTask { task: Task, found: u32, needs: u32 },
    #[error("a learned gait needs format_version {needs}, and this file says {found}")]
    OlderThanGait { found: u32, needs: u32 },
    /// A syntax or value error, located by line and column (RON) or field path (JSON).
    #[error("{0}")]
    Invalid(String),
    #[error(transparent)]
    Params(#[from] ParamsError),
    #[error(transparent)]
    Gait(#[from] crate::model::GaitError),
    #[error(transparent)]
    Session(#[from] SessionError),
}

/// A format's versions around what older Watchmakers cannot read: the Sensing controller,
/// and a task other than flat ground. A document is written at the oldest version that holds
/// what it names, so that older Watchmakers still open it, and one read must not name
/// anything below the version that added it.
pub(super) struct Versions {
    pub before_sensing: u32,
    pub sensing: u32,
    pub tasks: u32,
    pub gaits: u32,
}

/// What a document names that decides its version: its controllers, its tasks and whether
/// it holds a learned gait.
pub(super) struct Names<C, T> {
    pub controllers: C,
    pub tasks: T,
    pub gait: bool,
}

impl<C: Iterator<Item = Controller>, T: Iterator<Item = Task>> Names<C, T> {
    fn sensing(&mut self) -> bool {
        self.controllers.any(|c| c == Controller::Sensing)
    }

    fn task_other_than_flat(&mut self) -> Option<Task> {
        self.tasks.find(|t| !t.is_flat())
    }
}

impl Versions {
    /// The version a document naming `names` is written at.
    pub fn written<C, T>(&self, mut names: Names<C, T>) -> u32
    where
        C: Iterator<Item = Controller>,
        T: Iterator<Item = Task>,
    {
        if names.gait {
            self.gaits
        } else if names.task_other_than_flat().is_some() {
            self.tasks
        } else if names.sensing() {
            self.sensing
        } else {
            self.before_sensing
        }
    }

    /// A document of version `found` naming `names` names none its version lacks.
    pub fn check<C, T>(&self, found: u32, mut names: Names<C, T>) -> Result<(), ParseError>
    where
        C: Iterator<Item = Controller>,
        T: Iterator<Item = Task>,
    {
        if found < self.sensing && names.sensing() {
            return Err(ParseError::OlderThanController {
                controller: Controller::Sensing,
                found,
                needs: self.sensing,
            });
        }
        if found < self.gaits && names.gait {
            return Err(ParseError::OlderThanGait {
                found,
                needs: self.gaits,
            });
        }
        match names.task_other_than_flat() {
            Some(task) if found < self.tasks => Err(ParseError::OlderThanTask {
                task,
                found,
                needs: self.tasks,
            }),
            _ => Ok(()),
        }
    }
}

/// Just enough of a document to decide how to read the rest.
#[derive(Deserialize)]
pub(super) struct Peek {
    #[serde(default, deserialize_with = "some")]
    pub format_version: Option<u64>,
    #[serde(default, deserialize_with = "present")]
    pub genome: bool,
    #[serde(default, deserialize_with = "present")]
    pub session: bool,
    #[serde(default, deserialize_with = "some_encoding")]
    pub encoding: Option<Encoding>,
}

fn some_encoding<'de, D: Deserializer<'de>>(d: D) -> Result<Option<Encoding>, D::Error> {
    Encoding::deserialize(d).map(Some)
}

// RON spells an Option as `Some(1)`; the file says `format_version: 1`.
fn some<'de, D: Deserializer<'de>>(d: D) -> Result<Option<u64>, D::Error> {
    u64::deserialize(d).map(Some)
}

fn present<'de, D: Deserializer<'de>>(d: D) -> Result<bool, D::Error> {
    IgnoredAny::deserialize(d).map(|_| true)
}

/// Parses a document in `format`; the message says where and what went wrong.
pub fn parse<T: DeserializeOwned>(text: &str, format: Format) -> Result<T, ParseError> {
    parse_located(text, format).map_err(ParseError::Invalid)
}

fn parse_located<T: DeserializeOwned>(text: &str, format: Format) -> Result<T, String> {
    match format {
        Format::Json => {
            let mut de = serde_json::Deserializer::from_str(text);
            let value = serde_path_to_error::deserialize(&mut de)
                .map_err(|e| located(e.path(), e.inner().to_string()))?;
            de.end().map_err(|e| e.to_string())?;
            Ok(value)
        }
        Format::Ron => {
            let mut de = ron::Deserializer::from_str(text).map_err(|e| ron_message(text, &e, None))?;
            let value = serde_path_to_error::deserialize(&mut de).map_err(|e| {
                let path = e.path().clone();
                ron_message(text, &de.span_error(e.into_inner()), Some(&path))
            })?;
            de.end().map_err(|e| ron_message(text, &de.span_error(e), None))?;
            Ok(value)
        }
    }
}

/// `genome.beta: message`; "." is the document itself and "?" a place the path lost track of.
fn located(path: &serde_path_to_error::Path, message: String) -> String {
    match path.to_string().as_str() {
        "." | "?" => message,
        p => format!("{p}: {message}"),
    }
}

fn ron_message(text: &str, e: &ron::error::SpannedError, path: Option<&serde_path_to_error::Path>) -> String {
    let code = e.code.to_string();
    let message = match path {
        Some(path) => located(path, code),
        None => code,
    };
    // An error on the last line of a cut-off file is best named as such.
    let last_line = text.trim_end().lines().count().max(1);
    let cut_off = e.span.start.line >= last_line && !text.trim_end().ends_with(')');
    let hint = if cut_off {
        " (the file ends there: is it truncated?)"
    } else {
        ""
    };
    format!(
        "line {}, column {}: {message}{hint}",
        e.span.start.line, e.span.start.col
    )
}

/// Refuses an empty document and one from a newer version than `newest` (whose other fields
/// would only confuse the reader), and says what the document looks like, when it can tell.
pub(super) fn peek(text: &str, format: Format, newest: u32) -> Result<Option<Peek>, ParseError> {
    if text.trim().is_empty() {
        return Err(ParseError::Empty);
    }
    let peek: Option<Peek> = parse(text, format).ok();
    match peek {
        Some(Peek {
            format_version: Some(v),
            ..
        }) if v > u64::from(newest) => Err(ParseError::Newer { found: v, newest }),
        _ => Ok(peek),
    }
}

/// Serialises any document: pretty RON, or pretty JSON; both end with a newline.
pub fn to_text<T: Serialize>(value: &T, format: Format) -> String {
    let mut text = match format {
        Format::Ron => ron::ser::to_string_pretty(value, ron::ser::PrettyConfig::default())
            .expect("our types serialise to RON"),
        Format::Json => serde_json::to_string_pretty(value).expect("our types serialise to JSON"),
    };
    text.push('\n');
    text
}
