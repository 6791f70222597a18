//! Errors of the benchmark library. Each names the file, trial, field or count at fault.

use std::path::PathBuf;

/// Why a campaign could not be loaded, aligned or scored.
#[derive(Debug, thiserror::Error)]
pub enum BenchError {
    /// A file could not be read.
    #[error("{path}: cannot read")]
    Io {
        /// The file at fault.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A file could not be written.
    #[error("{path}: cannot write")]
    Write {
        /// The file at fault.
        path: PathBuf,
        /// The I/O error.
        source: std::io::Error,
    },
    /// A marker map (`map.file`) could not be read (the survey error names the file).
    #[error(transparent)]
    Map(#[from] footmark_survey::SurveyError),
    /// The manifest is not valid TOML or does not match the format.
    #[error("{path}: {msg}")]
    Manifest {
        /// The manifest.
        path: PathBuf,
        /// What is wrong.
        msg: String,
    },
    /// A field of the manifest has a bad value.
    #[error("{path}: {field}: {msg}")]
    Field {
        /// The file at fault.
        path: PathBuf,
        /// The manifest field (e.g. `trials[2].imu`).
        field: String,
        /// What is wrong.
        msg: String,
    },
    /// A file the manifest names does not exist.
    #[error("{path}: {field}: file not found: {file}")]
    MissingFile {
        /// The file at fault.
        path: PathBuf,
        /// The manifest field (e.g. `trials[2].imu`).
        field: String,
        /// The file the field names.
        file: PathBuf,
    },
    /// A trigger file is malformed.
    #[error("{path}: line {line}: {msg}")]
    TriggerLine {
        /// The file at fault.
        path: PathBuf,
        /// The line (1-based).
        line: u64,
        /// What is wrong.
        msg: String,
    },
    /// Trigger presses and the visit sequence disagree in number.
    #[error("{presses} trigger presses but the visit sequence has {visits} markers; most suspicious gap: {gap}")]
    CountMismatch {
        /// Trigger presses found.
        presses: usize,
        /// Markers of the visit sequence.
        visits: usize,
        /// The most suspicious gap between presses, in words.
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
        /// The trial id.
        trial: String,
        /// The variant name.
        variant: String,
        /// What is wrong.
        msg: String,
    },
    /// A marker id is not in the map.
    #[error("marker {id} is not in the map (map has {known})")]
    UnknownMarker {
        /// The marker id.
        id: u32,
        /// The map's ids, in words.
        known: String,
    },
}

impl BenchError {
    pub(crate) fn io(path: &std::path::Path, source: std::io::Error) -> Self {
        Self::Io {
            path: path.to_path_buf(),
            source,
        }
    }
    /// A file that could not be written: `path` and the I/O error.
    pub fn write(path: &std::path::Path, source: std::io::Error) -> Self {
        Self::Write {
            path: path.to_path_buf(),
            source,
        }
    }
}
