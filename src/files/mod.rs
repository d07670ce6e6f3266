//! What is on disk: genome files and session files (SPEC 8) as RON and JSON, read with
//! located errors and written atomically, never replacing a file; and the `saved_genomes/`
//! folder the window and the headless mode keep them in. Opening a file gives a
//! [`Document`]; what to do with it is the caller's.

pub mod disk;
pub mod genome_file;
mod lock;
pub mod saved_genomes;
pub mod session_file;
pub mod text;

pub use disk::{
    FileError, FileProblem, MAX_FILE_BYTES, create_new_dir, load_with, read_text, read_text_up_to,
    utc_timestamp, write_new, write_replacing,
};
pub use genome_file::{
    Development, FORMAT_VERSION, Provenance, SavedGenome, Written, load, parse_genome, save_new,
    written_version,
};
pub use lock::{Lock, LockError};
pub use saved_genomes::SAVED_GENOMES_DIR;
pub use session_file::{SESSION_FORMAT_VERSION, load_session, parse_session, save_new_session, save_session};
pub use text::{Format, ParseError, parse, to_text};

use crate::breeding::Session;
use std::path::Path;
use text::Peek;

/// A file the window can open: a genome or a whole session.
#[derive(Clone, Debug, PartialEq)]
pub enum Document {
    Genome(Box<SavedGenome>),
    Session(Session),
}

/// Reads a genome file or a session file, telling them apart by their fields.
pub fn load_document(path: &Path) -> Result<Document, FileError> {
    load_with(path, |text, format| {
        let session = parse::<Peek>(text, format).is_ok_and(|p| p.session);
        if session {
            parse_session(text, format).map(Document::Session)
        } else {
            parse_genome(text, format).map(|g| Document::Genome(Box::new(g)))
        }
    })
}
