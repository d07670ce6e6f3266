//! Who writes: an advisory lock (`File::try_lock`, flock on Linux and the BSDs, LockFileEx
//! on Windows) on a small lock file beside what is written, holding the writer's process id
//! so a refusal can name it. The lock goes with its process: the system drops it when the
//! process ends, killed or not, so a lock file left behind holds nothing. A file system
//! that cannot lock (some network and FUSE mounts) gives an [`Lock::Unsupported`]: the
//! writer goes on without one, and says so.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

/// A lock held while it lives (or, where locks are not supported, the lock file named).
#[derive(Debug)]
pub enum Lock {
    Held {
        path: PathBuf,
        file: File,
    },
    /// The file system could not lock `path`; nothing is held.
    Unsupported {
        path: PathBuf,
    },
}

#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LockError {
    #[error("{what} is in use by process {pid} (it holds {path})")]
    HeldBy { what: String, pid: u32, path: String },
    #[error("{what} is in use by another process (it holds {path})")]
    Held { what: String, path: String },
    #[error("{path}: cannot be locked: {problem}")]
    Io { path: String, problem: String },
}

impl Lock {
    /// Takes the lock of `path` (its lock file, created if missing) for `what` the lock
    /// guards, as the user names it ("session FILE", "run folder DIR"), without waiting.
    pub fn take(path: &Path, what: &str) -> Result<Lock, LockError> {
        let io = |e: std::io::Error| LockError::Io {
            path: path.display().to_string(),
            problem: e.to_string(),
        };
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(path)
            .map_err(io)?;
        match file.try_lock() {
            Ok(()) => {
                file.set_len(0).map_err(io)?;
                file.rewind().map_err(io)?;
                write!(file, "{}", std::process::id()).map_err(io)?;
                Ok(Lock::Held {
                    path: path.to_path_buf(),
                    file,
                })
            }
            Err(TryLockError::WouldBlock) => {
                let mut text = String::new();
                let _ = file.read_to_string(&mut text);
                let (what, shown) = (what.to_string(), path.display().to_string());
                Err(match text.trim().parse() {
                    Ok(pid) => LockError::HeldBy {
                        what,
                        pid,
                        path: shown,
                    },
                    Err(_) => LockError::Held { what, path: shown },
                })
            }
            Err(TryLockError::Error(e)) if e.kind() == std::io::ErrorKind::Unsupported => {
                Ok(Lock::Unsupported {
                    path: path.to_path_buf(),
                })
            }
            Err(TryLockError::Error(e)) => Err(io(e)),
        }
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        match self {
            Lock::Held { path, .. } | Lock::Unsupported { path } => path,
        }
    }

    /// Gives the lock up and removes its file (a finished run's folder keeps only its
    /// results).
    pub fn release(self) {
        let path = self.path().to_path_buf();
        // Removed while still held, so no other process can take this file in between.
        let _ = std::fs::remove_file(&path);
        drop(self);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_second_taker_is_refused_naming_the_holder_until_it_lets_go() {
        let dir = std::env::temp_dir().join(format!("watchmaker-lock-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("x.lock");
        let first = Lock::take(&path, "session x").unwrap();
        assert!(matches!(first, Lock::Held { .. }), "this file system locks");
        let e = Lock::take(&path, "session x").unwrap_err();
        let pid = std::process::id();
        assert_eq!(
            e.to_string(),
            format!(
                "session x is in use by process {pid} (it holds {})",
                path.display()
            )
        );
        drop(first);
        let again = Lock::take(&path, "session x").unwrap();
        again.release();
        assert!(!path.exists());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
