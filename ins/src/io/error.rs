use crate::ImuError;
use std::path::PathBuf;

/// A file could not be read. Every variant names the file; row numbers are 1-based
/// lines of the file as a text editor shows them.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    #[error("{path}: cannot read: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: the file is empty")]
    Empty { path: PathBuf },
    #[error("{path}: line {line}: {msg}")]
    Line {
        path: PathBuf,
        line: u64,
        msg: String,
    },
    #[error("{path}: line {line}, column '{column}': {msg}")]
    Cell {
        path: PathBuf,
        line: u64,
        column: String,
        msg: String,
    },
    #[error("{path}: header: {msg}")]
    Header { path: PathBuf, msg: String },
    #[error("{path}: field '{field}': {msg}")]
    Field {
        path: PathBuf,
        field: String,
        msg: String,
    },
    #[error("{path}: not a readable MATLAB level-5 file (truncated or malformed): {msg}")]
    Mat { path: PathBuf, msg: String },
    #[error("{path}: {source}")]
    Invalid { path: PathBuf, source: ImuError },
}

impl ReadError {
    pub(crate) fn io(path: &std::path::Path, source: std::io::Error) -> Self {
        Self::Io {
            path: path.to_path_buf(),
            source,
        }
    }
}
