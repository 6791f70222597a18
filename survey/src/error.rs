//! The error type of every fallible survey operation.

use std::path::PathBuf;

/// Everything that can go wrong reading, fitting, chaining or relaxing a survey.
#[derive(Debug, thiserror::Error)]
pub enum SurveyError {
    /// A file could not be read or written.
    #[error("{path}")]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A JSON file (map, layout) is malformed.
    #[error("{path}: invalid JSON")]
    Json {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        #[source]
        source: serde_json::Error,
    },
    /// A line of an observation file (CSV or GSI-16) is malformed.
    #[error("{path}:{line}: {message}")]
    Parse {
        /// The file.
        path: PathBuf,
        /// 1-based line number.
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// A file's content is valid line by line but wrong as a whole (schema, missing field).
    #[error("{path}: {message}")]
    Content {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The point geometry of a marker cannot determine a pose.
    #[error("marker {marker} at station {station}: degenerate geometry: {reason}")]
    Degenerate {
        /// Station name.
        station: String,
        /// Marker id.
        marker: u32,
        /// What makes it degenerate.
        reason: String,
    },
    /// A point set given directly to the alignment is degenerate.
    #[error("degenerate point set: {0}")]
    DegeneratePoints(String),
    /// The stations do not connect the markers into one chain or graph.
    #[error("survey graph: {0}")]
    Graph(String),
    /// A parameter is out of range.
    #[error("invalid parameter {name}: {reason}")]
    Parameter {
        /// Parameter name.
        name: &'static str,
        /// What is wrong.
        reason: String,
    },
    /// The SDP solver did not converge.
    #[error("SDP relaxation: {0}")]
    Solver(String),
}

impl SurveyError {
    /// The [`SurveyError::Io`] of an operation on `path`, for `map_err` (e.g. around
    /// `footmark_core::atomic::write_atomic`).
    pub fn io(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> SurveyError + '_ {
        move |source| SurveyError::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, SurveyError>;
