//! The files a run writes (recording, plot, summary): checked before the run starts,
//! written under a temporary name beside their final one, renamed when complete.
//!
//! So a bad path fails in a second, not after an hour of simulation; two outputs, or an
//! output and the scenario file, can never be the same file; and a reader never sees a
//! half-written file under the final name (a run killed outright leaves only its
//! `.NAME.partial-…` file).
//!
//! ```
//! use formation_sim::output::{Output, OutputError, check_distinct};
//! let dir = tempfile::tempdir().unwrap();
//! let summary = Output::new("--summary", dir.path().join("s.json")).unwrap();
//! std::fs::write(summary.partial(), "{}").unwrap();
//! summary.commit().unwrap();
//! assert!(dir.path().join("s.json").is_file());
//!
//! // A file in a directory that does not exist is refused before anything runs …
//! let missing = Output::new("--record", dir.path().join("no/such/run.mcap"));
//! assert!(matches!(missing, Err(OutputError::NoDirectory { .. })));
//! // … and so are two outputs naming the same file.
//! let a = Output::new("--record", dir.path().join("x")).unwrap();
//! let b = Output::new("--summary", dir.path().join("x")).unwrap();
//! assert!(matches!(check_distinct(&[&a, &b], None), Err(OutputError::Same { .. })));
//! ```

use std::path::{Path, PathBuf};

/// Why an output cannot be written.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum OutputError {
    /// The directory the file would go in does not exist (or is not a directory).
    #[error("{role} {path}: no directory {dir}")]
    NoDirectory {
        /// The option or argument that named the file.
        role: &'static str,
        /// The file.
        path: PathBuf,
        /// Its directory.
        dir: PathBuf,
    },
    /// The path names something that is not a regular file (a directory, a device).
    #[error("{role} {path}: not a regular file; give the path of a file")]
    NotRegular {
        /// The option or argument that named the file.
        role: &'static str,
        /// The file.
        path: PathBuf,
    },
    /// Nothing can be written in the directory.
    #[error("{role} {path}: cannot write in {dir}: {source}")]
    Unwritable {
        /// The option or argument that named the file.
        role: &'static str,
        /// The file.
        path: PathBuf,
        /// Its directory.
        dir: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// Two outputs name the same file.
    #[error("{first} and {second} both name {path}")]
    Same {
        /// One option.
        first: &'static str,
        /// The other.
        second: &'static str,
        /// The file.
        path: PathBuf,
    },
    /// An output names the scenario file being run.
    #[error("{role} {path} is the scenario file itself")]
    IsInput {
        /// The option that named the file.
        role: &'static str,
        /// The file.
        path: PathBuf,
    },
    /// The finished file could not be put in place.
    #[error("{role} {path}: {source}")]
    Commit {
        /// The option that named the file.
        role: &'static str,
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
}

/// One file a run will write, reserved under its temporary name (removed when the
/// `Output` is dropped uncommitted).
#[derive(Debug)]
pub struct Output {
    role: &'static str,
    path: PathBuf,
    /// The same file, resolved (its directory canonical), to compare outputs.
    resolved: PathBuf,
    partial: PathBuf,
}

impl Output {
    /// Checks that `path` (named by the option `role`, for messages) can be written —
    /// its directory exists and takes a new file, and the path itself is absent or a
    /// regular file — and creates the temporary file the writer will fill.
    ///
    /// # Errors
    /// [`OutputError::NoDirectory`], [`OutputError::NotRegular`],
    /// [`OutputError::Unwritable`].
    pub fn new(role: &'static str, path: impl Into<PathBuf>) -> Result<Self, OutputError> {
        let path = path.into();
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let canonical = std::fs::canonicalize(&dir)
            .ok()
            .filter(|d| d.is_dir())
            .ok_or_else(|| OutputError::NoDirectory {
                role,
                path: path.clone(),
                dir: dir.clone(),
            })?;
        let Some(name) = path.file_name() else {
            return Err(OutputError::NotRegular { role, path });
        };
        if let Ok(meta) = std::fs::metadata(&path)
            && !meta.is_file()
        {
            return Err(OutputError::NotRegular { role, path });
        }
        // `.NAME.partial-XXXXXX.EXT`: hidden, unpredictable, and with the extension
        // that decides a plot's format.
        let stem = path.file_stem().unwrap_or(name).to_string_lossy();
        let suffix = path
            .extension()
            .map_or_else(String::new, |e| format!(".{}", e.to_string_lossy()));
        let file = tempfile::Builder::new()
            .prefix(&format!(".{stem}.partial-"))
            .suffix(&suffix)
            .tempfile_in(&dir)
            .map_err(|source| OutputError::Unwritable {
                role,
                path: path.clone(),
                dir: dir.clone(),
                source,
            })?;
        let (_, partial) = file.keep().map_err(|e| OutputError::Unwritable {
            role,
            path: path.clone(),
            dir,
            source: e.error,
        })?;
        Ok(Self {
            role,
            resolved: canonical.join(name),
            path,
            partial,
        })
    }

    /// The file as named.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Where the writer writes (beside [`Output::path`], renamed by [`Output::commit`]).
    pub fn partial(&self) -> &Path {
        &self.partial
    }

    /// Puts the written file in place under its name.
    ///
    /// # Errors
    /// [`OutputError::Commit`] if the rename fails.
    pub fn commit(&self) -> Result<(), OutputError> {
        std::fs::rename(&self.partial, &self.path).map_err(|source| OutputError::Commit {
            role: self.role,
            path: self.path.clone(),
            source,
        })
    }
}

impl Drop for Output {
    /// Removes the temporary file if it was not committed (the run failed before it).
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.partial);
    }
}

/// Checks that no two `outputs` are the same file and that none is `input` (the
/// scenario file run, if any).
///
/// # Errors
/// [`OutputError::Same`], [`OutputError::IsInput`].
pub fn check_distinct(outputs: &[&Output], input: Option<&Path>) -> Result<(), OutputError> {
    let input = input.and_then(|p| std::fs::canonicalize(p).ok());
    for (i, a) in outputs.iter().enumerate() {
        if input.as_deref() == Some(a.resolved.as_path()) {
            return Err(OutputError::IsInput {
                role: a.role,
                path: a.path.clone(),
            });
        }
        if let Some(b) = outputs
            .iter()
            .skip(i + 1)
            .find(|b| b.resolved == a.resolved)
        {
            return Err(OutputError::Same {
                first: a.role,
                second: b.role,
                path: a.path.clone(),
            });
        }
    }
    Ok(())
}
