//! Errors of the benchmark library. Each names the file, trial, field or count at fault.

use std::path::PathBuf;

/// Why a campaign could not be loaded, aligned or scored.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// A file could not be read.
    #[error("{path}: cannot read")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    /// A file could not be written.
    #[error("{path}: cannot write")]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The manifest is not valid TOML or does not match the format.
    #[error("{path}: {msg}")]
    Manifest { path: PathBuf, msg: String },
    /// A field of the manifest has a bad value.
    #[error("{path}: {field}: {msg}")]
    Field {
        path: PathBuf,
        field: String,
        msg: String,
    },
    /// A file the manifest names does not exist.
    #[error("{path}: {field}: file not found: {file}")]
    MissingFile {
        path: PathBuf,
        field: String,
        file: PathBuf,
    },
    /// A trigger file is malformed.
    #[error("{path}: line {line}: {msg}")]
    TriggerLine {
        path: PathBuf,
        line: u64,
        msg: String,
    },
    /// Trigger presses and the visit sequence disagree in number.
    #[error("{presses} trigger presses but the visit sequence has {visits} markers; most suspicious gap: {gap}")]
    CountMismatch {
        presses: usize,
        visits: usize,
        gap: String,
    },
    /// The triggers or the trajectory do not fit the map.
    #[error("alignment: {0}")]
    Alignment(String),
    /// An IMU or model file could not be read.
    #[error("{0}")]
    Input(String),
    /// The navigation pipeline failed on a trial.
    #[error("trial '{trial}', variant '{variant}': {msg}")]
    Ins {
        trial: String,
        variant: String,
        msg: String,
    },
    /// A marker id is not in the map.
    #[error("marker {id} is not in the map (map has {known})")]
    UnknownMarker { id: u32, known: String },
}

impl BenchError {
    pub(crate) fn io(path: &std::path::Path, source: std::io::Error) -> Self {
        Self::Io {
            path: path.to_path_buf(),
            source,
        }
    }
    pub(crate) fn write(path: &std::path::Path, source: std::io::Error) -> Self {
        Self::Write {
            path: path.to_path_buf(),
            source,
        }
    }
}
