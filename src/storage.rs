//! Genome files (SPEC 8): RON for what the app writes into `saved_genomes/`, JSON for
//! interchange, one serde model for both. Every read is validated (the genome checks itself
//! while it is deserialised); every write goes to a temporary file first and is then linked
//! into place under a name that does not exist yet, so nothing is overwritten or half-written.

use crate::model::growth::{DevParams, GrowthStep, ParamsError};
use crate::model::measures::Morphology;
use crate::model::{Block, BlockCounts, BodyPlan, Genome, Growth};
use crate::sim::session::{Origin, Session, SessionError};
use serde::de::{DeserializeOwned, IgnoredAny};
use serde::{Deserialize, Deserializer, Serialize};
use std::fs;
use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU32, Ordering};

/// Version of the saved-genome format this app writes and the newest it reads.
pub const FORMAT_VERSION: u32 = 1;
/// Where the app keeps genomes.
pub const SAVED_GENOMES_DIR: &str = "saved_genomes";
/// A genome file is ~150 KB; anything past this is not one, and is refused before parsing.
pub const MAX_FILE_BYTES: u64 = 16 * 1024 * 1024;
/// How many `name-N` alternatives to try before giving up on a free file name.
const MAX_NAME_TRIES: u32 = 10_000;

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

/// Where a genome came from, so a lineage can be traced and replayed.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Provenance {
    /// Version of Watchmaker that wrote the file.
    #[serde(default)]
    pub app_version: String,
    /// Seed of the draw that produced this genome (generation seed for a population).
    #[serde(default)]
    pub seed: Option<u64>,
    #[serde(default)]
    pub generation: Option<u32>,
    /// Slot in its generation, 0..9.
    #[serde(default)]
    pub slot: Option<u32>,
    /// Name of the parent's file (or a description) when this genome is a mutant.
    #[serde(default)]
    pub parent: Option<String>,
    #[serde(default)]
    pub mutation_rate: Option<f64>,
    /// Draws the viability filter needed for this genome.
    #[serde(default)]
    pub draws: Option<u32>,
}

impl Provenance {
    pub fn new() -> Self {
        Provenance {
            app_version: env!("CARGO_PKG_VERSION").into(),
            ..Provenance::default()
        }
    }
}

/// A genome file: the genome, the development parameters it is meant for, and its provenance.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SavedGenome {
    pub format_version: u32,
    pub max_steps: usize,
    pub max_stem_cells: usize,
    pub provenance: Provenance,
    pub genome: Genome,
}

impl SavedGenome {
    pub fn new(genome: Genome, params: DevParams, provenance: Provenance) -> Self {
        SavedGenome {
            format_version: FORMAT_VERSION,
            max_steps: params.max_steps,
            max_stem_cells: params.max_stem_cells,
            provenance,
            genome,
        }
    }

    pub fn params(&self) -> DevParams {
        DevParams {
            max_steps: self.max_steps,
            max_stem_cells: self.max_stem_cells,
        }
    }

    /// What the genome grows into with its own parameters.
    pub fn body_plan(&self) -> BodyPlan {
        crate::model::develop(&self.genome, self.params()).1.body_plan()
    }
}

/// The `develop --json` document and the body-plan JSON of an export (SPEC 8).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DevelopmentReport {
    pub max_steps: usize,
    pub max_stem_cells: usize,
    pub counts: BlockCounts,
    pub actuated_hinges: usize,
    /// Smallest and largest voxel on each axis.
    pub bounding_box: [[i32; 3]; 2],
    /// Every measure of the body (`model::measures`).
    pub morphology: Morphology,
    /// Birth order; block 0 is the zygote's own cell.
    pub blocks: Vec<Block>,
    pub steps: Vec<GrowthStep>,
}

impl DevelopmentReport {
    pub fn new(growth: &Growth, plan: &BodyPlan) -> Self {
        let (lo, hi) = plan.bounding_box();
        DevelopmentReport {
            max_steps: growth.params.max_steps,
            max_stem_cells: growth.params.max_stem_cells,
            counts: plan.counts(),
            actuated_hinges: plan.actuated_hinges(),
            bounding_box: [lo.into(), hi.into()],
            morphology: Morphology::of(plan),
            blocks: plan.blocks.clone(),
            steps: growth.steps.clone(),
        }
    }
}

/// A file that could not be read or written, with a message a user can act on.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{path}: {problem}")]
pub struct FileError {
    /// The file as the user named it (`-` for standard input).
    pub path: String,
    pub problem: FileProblem,
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum FileProblem {
    #[error("no such file or folder")]
    NotFound,
    #[error("permission denied")]
    PermissionDenied,
    #[error("not UTF-8 text")]
    NotText,
    #[error("{0}")]
    Io(String),
    #[error("is a folder, not a genome file")]
    IsFolder,
    #[error("larger than {} MiB; not a genome file", MAX_FILE_BYTES >> 20)]
    TooLarge,
    #[error("folder {0} does not exist")]
    NoFolder(String),
    #[error("needs a file name")]
    NoFileName,
    #[error("no free file name left")]
    NoFreeName,
    #[error(transparent)]
    Parse(#[from] ParseError),
}

/// Why a document's text is not what it should be; one line, naming the place.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ParseError {
    #[error("the file is empty")]
    Empty,
    #[error(
        "format_version {0} is newer than this Watchmaker reads ({FORMAT_VERSION}); update Watchmaker to open it"
    )]
    Newer(u64),
    #[error("format_version 0 is not a Watchmaker format")]
    VersionZero,
    /// A syntax or value error, located by line and column (RON) or field path (JSON).
    #[error("{0}")]
    Invalid(String),
    #[error(transparent)]
    Params(#[from] ParamsError),
    #[error(transparent)]
    Session(#[from] SessionError),
}

impl FileError {
    pub fn new(path: impl AsRef<Path>, problem: impl Into<FileProblem>) -> Self {
        FileError {
            path: path.as_ref().display().to_string(),
            problem: problem.into(),
        }
    }

    pub fn io(path: impl AsRef<Path>, e: &io::Error) -> Self {
        let problem = match e.kind() {
            io::ErrorKind::NotFound => FileProblem::NotFound,
            io::ErrorKind::PermissionDenied => FileProblem::PermissionDenied,
            io::ErrorKind::InvalidData => FileProblem::NotText,
            _ => FileProblem::Io(e.to_string()),
        };
        FileError::new(path, problem)
    }
}

/// Just enough of a document to decide how to read the rest.
#[derive(Deserialize)]
struct Peek {
    #[serde(default, deserialize_with = "some")]
    format_version: Option<u64>,
    #[serde(default, deserialize_with = "present")]
    genome: bool,
    #[serde(default, deserialize_with = "present")]
    session: bool,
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
fn peek(text: &str, format: Format, newest: u32) -> Result<Option<Peek>, ParseError> {
    if text.trim().is_empty() {
        return Err(ParseError::Empty);
    }
    let peek: Option<Peek> = parse(text, format).ok();
    match peek {
        Some(Peek {
            format_version: Some(v),
            ..
        }) if v > u64::from(newest) => Err(ParseError::Newer(v)),
        _ => Ok(peek),
    }
}

/// Reads a genome document: a saved file, or a bare genome (which gets the default
/// development parameters and an empty provenance).
pub fn parse_genome(text: &str, format: Format) -> Result<SavedGenome, ParseError> {
    let peek = peek(text, format, FORMAT_VERSION)?;
    let bare = matches!(
        peek,
        Some(Peek {
            format_version: None,
            genome: false,
            ..
        })
    );
    let saved = if bare {
        let genome: Genome = parse(text, format)?;
        SavedGenome::new(genome, DevParams::default(), Provenance::default())
    } else {
        parse::<SavedGenome>(text, format)?
    };
    if saved.format_version == 0 {
        return Err(ParseError::VersionZero);
    }
    // The one place development parameters from outside are checked.
    saved.params().validate()?;
    Ok(saved)
}

/// Version of the session format this app writes and the newest it reads.
pub const SESSION_FORMAT_VERSION: u32 = 1;

/// A session file: the breeding session's tree of generations (see `sim::session`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SessionFile {
    pub format_version: u32,
    #[serde(default)]
    pub app_version: String,
    pub session: Session,
}

/// Reads a session document, checking its version, its tree and every loaded genome's
/// parameters (the genomes check themselves as they are read).
pub fn parse_session(text: &str, format: Format) -> Result<Session, ParseError> {
    peek(text, format, SESSION_FORMAT_VERSION)?;
    let file: SessionFile = parse(text, format)?;
    if file.format_version == 0 {
        return Err(ParseError::VersionZero);
    }
    file.session.check()?;
    for node in &file.session.nodes {
        if let Origin::Loaded { genomes, .. } = &node.origin {
            for outsider in genomes {
                outsider.params.validate()?;
            }
        }
    }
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
        format_version: SESSION_FORMAT_VERSION,
        app_version: env!("CARGO_PKG_VERSION").into(),
        session: session.clone(),
    };
    to_text(&file, Format::Ron)
}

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

/// Reads a whole file, refusing anything larger than [`MAX_FILE_BYTES`]. `-` is stdin.
pub fn read_text(path: &Path) -> Result<String, FileError> {
    let mut text = String::new();
    let limited = |r: &mut dyn Read, text: &mut String| r.take(MAX_FILE_BYTES + 1).read_to_string(text);
    let result = if path == Path::new("-") {
        limited(&mut io::stdin().lock(), &mut text)
    } else {
        if path.is_dir() {
            return Err(FileError::new(path, FileProblem::IsFolder));
        }
        fs::File::open(path).and_then(|mut f| limited(&mut f, &mut text))
    };
    result.map_err(|e| FileError::io(path, &e))?;
    if text.len() as u64 > MAX_FILE_BYTES {
        return Err(FileError::new(path, FileProblem::TooLarge));
    }
    Ok(text)
}

/// Loads a genome file; the format comes from the extension, or from the content.
pub fn load(path: &Path) -> Result<SavedGenome, FileError> {
    load_with(path, parse_genome)
}

/// Reads `path` and parses it in the format its extension (or its content) says.
fn load_with<T>(path: &Path, parse: fn(&str, Format) -> Result<T, ParseError>) -> Result<T, FileError> {
    let text = read_text(path)?;
    let format = Format::from_path(path).unwrap_or_else(|| Format::sniff(&text));
    parse(&text, format).map_err(|e| FileError::new(path, e))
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

/// Writes `contents` to `path`, or to `stem-1.ext`, `stem-2.ext`, ... when that exists, and
/// returns the path written. The data goes to a temporary file in the same folder first and
/// is then hard-linked to a free name: the link fails rather than replace an existing file,
/// so a concurrent writer cannot be overwritten either.
pub fn write_new(path: &Path, contents: &[u8]) -> Result<PathBuf, FileError> {
    let tmp = write_temporary(path, contents)?;
    let result = link_to_free_name(&tmp, path);
    let _ = fs::remove_file(&tmp);
    result
}

/// Replaces `path` with `contents` atomically: a temporary file in the same folder, synced,
/// renamed over it, and the folder synced, so a crash at any moment leaves either the old
/// version or the new one whole (what an autosave needs).
pub fn write_replacing(path: &Path, contents: &[u8]) -> Result<(), FileError> {
    let tmp = write_temporary(path, contents)?;
    if let Err(e) = fs::rename(&tmp, path) {
        let _ = fs::remove_file(&tmp);
        return Err(FileError::io(path, &e));
    }
    // The rename itself lives in the folder's entry, which needs syncing too.
    fs::File::open(folder_of(path))
        .and_then(|dir| dir.sync_all())
        .map_err(|e| FileError::io(path, &e))
}

fn folder_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// `contents` in a fresh, synced temporary file next to `path`.
fn write_temporary(path: &Path, contents: &[u8]) -> Result<PathBuf, FileError> {
    let dir = folder_of(path);
    if !dir.is_dir() {
        return Err(FileError::new(
            path,
            FileProblem::NoFolder(dir.display().to_string()),
        ));
    }
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or_else(|| FileError::new(path, FileProblem::NoFileName))?;
    static COUNTER: AtomicU32 = AtomicU32::new(0);
    let tmp = dir.join(format!(
        ".{name}.tmp-{}-{}",
        std::process::id(),
        COUNTER.fetch_add(1, Ordering::Relaxed)
    ));
    let written = fs::File::create(&tmp).and_then(|mut f| {
        f.write_all(contents)?;
        f.sync_all()
    });
    match written {
        Ok(()) => Ok(tmp),
        Err(e) => {
            let _ = fs::remove_file(&tmp);
            Err(FileError::io(path, &e))
        }
    }
}

fn link_to_free_name(tmp: &Path, path: &Path) -> Result<PathBuf, FileError> {
    for n in 0..MAX_NAME_TRIES {
        let candidate = numbered(path, n);
        match fs::hard_link(tmp, &candidate) {
            Ok(()) => return Ok(candidate),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            // Some file systems have no hard links: fall back to a checked rename.
            Err(_) if !candidate.exists() => {
                return fs::rename(tmp, &candidate)
                    .map(|()| candidate.clone())
                    .map_err(|e| FileError::io(&candidate, &e));
            }
            Err(e) => return Err(FileError::io(&candidate, &e)),
        }
    }
    Err(FileError::new(path, FileProblem::NoFreeName))
}

/// Creates the folder `path`, or `path-1`, `path-2`, ... when it exists, and returns it.
pub fn create_new_dir(path: &Path) -> Result<PathBuf, FileError> {
    for n in 0..MAX_NAME_TRIES {
        let candidate = numbered(path, n);
        match fs::create_dir(&candidate) {
            Ok(()) => return Ok(candidate),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(FileError::io(&candidate, &e)),
        }
    }
    Err(FileError::new(path, FileProblem::NoFreeName))
}

/// The `n`th alternative to a taken name: `path` itself for 0, then `stem-n.ext` (files and
/// folders alike).
fn numbered(path: &Path, n: u32) -> PathBuf {
    if n == 0 {
        return path.to_path_buf();
    }
    let stem = path.file_stem().and_then(|s| s.to_str()).unwrap_or("genome");
    let name = match path.extension().and_then(|s| s.to_str()) {
        Some(ext) => format!("{stem}-{n}.{ext}"),
        None => format!("{stem}-{n}"),
    };
    path.with_file_name(name)
}

/// Saves a genome document under `path` (or a free variant of it) in `format`.
pub fn save_new(path: &Path, saved: &SavedGenome, format: Format) -> Result<PathBuf, FileError> {
    write_new(path, to_text(saved, format).as_bytes())
}

/// `YYYYMMDD-HHMMSS` in UTC, for folder names that sort by time (no time-zone database needed).
pub fn utc_timestamp(t: std::time::SystemTime) -> String {
    let secs = t.duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
    let (days, rem) = ((secs / 86_400) as i64, secs % 86_400);
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}{month:02}{day:02}-{:02}{:02}{:02}",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{develop, seeded_rng};
    use proptest::prelude::*;

    fn saved(seed: u64) -> SavedGenome {
        let provenance = Provenance {
            seed: Some(seed),
            ..Provenance::new()
        };
        SavedGenome::new(
            Genome::random(&mut seeded_rng(seed)),
            DevParams::default(),
            provenance,
        )
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]
        #[test]
        fn ron_and_json_round_trips_are_exact(seed in any::<u64>()) {
            let s = saved(seed);
            for format in [Format::Ron, Format::Json] {
                let back = parse_genome(&to_text(&s, format), format).unwrap();
                prop_assert_eq!(&back, &s);
                // bit-exact floats, not just ==
                for (a, b) in back.genome.hormones.iter().zip(&s.genome.hormones) {
                    prop_assert_eq!(a.to_bits(), b.to_bits());
                }
            }
        }

        #[test]
        fn growth_json_round_trips(seed in any::<u64>()) {
            let g = Genome::random(&mut seeded_rng(seed));
            let (growth, organism) = develop(&g, DevParams::default());
            let report = DevelopmentReport::new(&growth, &organism.body_plan());
            let back: DevelopmentReport = parse(&to_text(&report, Format::Json), Format::Json).unwrap();
            prop_assert_eq!(back, report);
        }
    }

    #[test]
    fn a_bare_genome_is_accepted_with_default_parameters() {
        let g = saved(3).genome;
        for format in [Format::Ron, Format::Json] {
            let back = parse_genome(&to_text(&g, format), format).unwrap();
            assert_eq!(back.genome, g);
            assert_eq!(back.params(), DevParams::default());
        }
    }

    #[test]
    fn json_field_names_are_the_spec_ones() {
        let g = Genome::random(&mut seeded_rng(1));
        let (growth, organism) = develop(&g, DevParams::default());
        let json: serde_json::Value =
            serde_json::to_value(DevelopmentReport::new(&growth, &organism.body_plan())).unwrap();
        let hinge = json["blocks"]
            .as_array()
            .unwrap()
            .iter()
            .find(|b| b["kind"] == "Hinge");
        if let Some(h) = hinge {
            assert_eq!(h["axis"].as_array().unwrap().len(), 3);
            assert_eq!(h["forward"].as_array().unwrap().len(), 3);
        }
        let zygote: [i32; 3] = organism.cells()[0].pos.into();
        assert_eq!(json["blocks"][0]["pos"], serde_json::json!(zygote));
        let noop = json["blocks"]
            .as_array()
            .unwrap()
            .iter()
            .find(|b| b["kind"] == "Noop")
            .unwrap();
        assert!(noop.get("axis").is_none() && noop.get("forward").is_none());
        let first = &json["steps"][0];
        assert_eq!(first["t"], 0);
        assert_eq!(first["actions"][0]["stem"], 0);
        assert!(first["actions"][0]["action"].is_string());
        let saved = serde_json::to_value(saved(1)).unwrap();
        assert_eq!(saved["genome"]["proteins"][0]["kind"], "Output");
        assert_eq!(saved["genome"]["hormones"].as_array().unwrap().len(), 7744);
        assert_eq!(saved["format_version"], 1);
    }

    #[test]
    fn each_bad_file_is_refused_with_its_field_named() {
        let good = to_text(&saved(1), Format::Ron);
        let json = to_text(&saved(1), Format::Json);
        let swap_first = |text: &str, from: &str, to: &str| text.replacen(from, to, 1);
        let mut hormones_short = saved(1);
        hormones_short.genome.hormones.pop();
        let mut outputs_late = saved(1);
        outputs_late.genome.proteins.swap(0, 12);
        let mut tag = saved(1);
        tag.genome.proteins[12].enhancer = 64;
        let mut beta = saved(1);
        beta.genome.beta = 7.0;
        let mut nan = saved(1);
        nan.genome.hormones[100] = f64::NAN;
        let cases: Vec<(String, Format, &str)> = vec![
            (good[..good.len() / 2].to_string(), Format::Ron, "line "),
            (
                to_text(&tag, Format::Ron),
                Format::Ron,
                "proteins[12].enhancer = 64 is outside 0..=63",
            ),
            (
                to_text(&beta, Format::Ron),
                Format::Ron,
                "beta = 7.0 is outside [0.5, 2.0]",
            ),
            (
                to_text(&hormones_short, Format::Json),
                Format::Json,
                "hormones has 7743 checkpoints",
            ),
            (to_text(&nan, Format::Ron), Format::Ron, "hormones[100] = NaN"),
            (to_text(&outputs_late, Format::Ron), Format::Ron, "proteins[0] is"),
            (
                swap_first(&good, "format_version: 1", "format_version: 2"),
                Format::Ron,
                "format_version 2 is newer",
            ),
            (
                swap_first(&json, "\"format_version\": 1", "\"format_version\": 9"),
                Format::Json,
                "format_version 9 is newer",
            ),
            (
                swap_first(&good, "max_steps: 20", "max_steps: 0"),
                Format::Ron,
                "max_steps = 0 is outside",
            ),
            (
                swap_first(&json, "\"beta\": ", "\"beta\": \"x\", \"zz\": "),
                Format::Json,
                "genome.beta",
            ),
            ("  \n".into(), Format::Json, "the file is empty"),
            ("[1, 2]".into(), Format::Json, "expected"),
        ];
        for (text, format, expected) in cases {
            let err = parse_genome(&text, format).unwrap_err().to_string();
            assert!(err.contains(expected), "expected {expected:?} in {err:?}");
            assert!(!err.contains('\n'), "one line: {err:?}");
        }
    }

    #[test]
    fn timestamps_are_utc_calendar_dates() {
        use std::time::{Duration, UNIX_EPOCH};
        assert_eq!(utc_timestamp(UNIX_EPOCH), "19700101-000000");
        // 2026-12-13 08:44:29 UTC, and a leap day.
        assert_eq!(
            utc_timestamp(UNIX_EPOCH + Duration::from_secs(1_797_151_469)),
            "20261213-084429"
        );
        assert_eq!(
            utc_timestamp(UNIX_EPOCH + Duration::from_secs(951_782_400)),
            "20000229-000000"
        );
    }
}
