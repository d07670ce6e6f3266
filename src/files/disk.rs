//! Files on disk: reading a document whole (and refusing anything too large to be one),
//! writing new files that never replace an existing one, replacing a file atomically, and
//! the errors a user can act on.

use super::text::{Format, ParseError};
use std::fs;
use std::io::{self, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU32, Ordering};

/// A genome file is ~150 KB; anything past this is not one, and is refused before parsing.
pub const MAX_FILE_BYTES: u64 = 16 * 1024 * 1024;
/// How many `name-N` alternatives to try before giving up on a free file name.
const MAX_NAME_TRIES: u32 = 10_000;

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
    #[error("larger than {} MiB; not a file of ours", .0 >> 20)]
    /// The limit, in bytes.
    TooLarge(u64),
    #[error("folder {0} does not exist")]
    NoFolder(String),
    #[error("needs a file name")]
    NoFileName,
    #[error("no free file name left")]
    NoFreeName,
    #[error(transparent)]
    Parse(#[from] ParseError),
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

/// Reads a whole file, refusing anything larger than [`MAX_FILE_BYTES`]. `-` is stdin.
pub fn read_text(path: &Path) -> Result<String, FileError> {
    read_text_up_to(path, MAX_FILE_BYTES)
}

/// Reads a whole file, refusing anything larger than `max_bytes` (a run's state holds a
/// genome per survivor, more than a document's limit). `-` is stdin.
pub fn read_text_up_to(path: &Path, max_bytes: u64) -> Result<String, FileError> {
    let mut text = String::new();
    let limited = |r: &mut dyn Read, text: &mut String| r.take(max_bytes + 1).read_to_string(text);
    let result = if path == Path::new("-") {
        limited(&mut io::stdin().lock(), &mut text)
    } else {
        if path.is_dir() {
            return Err(FileError::new(path, FileProblem::IsFolder));
        }
        fs::File::open(path).and_then(|mut f| limited(&mut f, &mut text))
    };
    result.map_err(|e| FileError::io(path, &e))?;
    if text.len() as u64 > max_bytes {
        return Err(FileError::new(path, FileProblem::TooLarge(max_bytes)));
    }
    Ok(text)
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

/// Reads `path` and parses it in the format its extension (or its content) says.
pub fn load_with<T>(path: &Path, parse: fn(&str, Format) -> Result<T, ParseError>) -> Result<T, FileError> {
    let text = read_text(path)?;
    let format = Format::from_path(path).unwrap_or_else(|| Format::sniff(&text));
    parse(&text, format).map_err(|e| FileError::new(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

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
