use footmark_core::ImuError;
use std::path::PathBuf;

/// A file could not be read. Every variant names the file; row numbers are 1-based
/// lines of the file as a text editor shows them.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    #[error("{path}: cannot read: {cause}")]
    Io {
        path: PathBuf,
        /// The I/O error (in the message, not repeated as a source).
        cause: std::io::Error,
    },
    #[error("{path}: the file is empty")]
    Empty { path: PathBuf },
    /// Some lines end in CR alone: the streamed reader (lines end at LF) refuses the file,
    /// which [`crate::read_csv`] reads whole.
    #[error("{path}: some lines end in CR alone (classic Mac text, or mixed line ends): read the file whole (`footmark ins --in-memory`) or convert it")]
    BareCr { path: PathBuf },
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
    #[error("{path}: {cause}")]
    Invalid {
        path: PathBuf,
        /// Why the samples are invalid (in the message, not repeated as a source).
        cause: ImuError,
    },
    /// The data are readable but no IMU recording looks like that (see
    /// [`footmark_core::ImuLog::plausibility`]), or a warning under `--strict`.
    #[error("{path}: {}{msg}", sample.map(|i| format!("sample {i}: ")).unwrap_or_default())]
    Implausible {
        path: PathBuf,
        sample: Option<usize>,
        msg: String,
    },
    /// A reading option is out of range (e.g. a sample rate that is not finite and positive).
    #[error("{path}: option {option}: {msg}")]
    Option {
        path: PathBuf,
        option: &'static str,
        msg: String,
    },
}

/// Returns `log` unless [`footmark_core::ImuLog::plausibility`] finds an error in it (or, with
/// `strict`, a warning), as a [`ReadError::Implausible`] naming `path` and the sample.
/// The warnings are returned beside the log.
pub fn check_plausible(
    path: &std::path::Path,
    log: footmark_core::ImuLog,
    strict: bool,
) -> Result<(footmark_core::ImuLog, Vec<footmark_core::imu::Finding>), ReadError> {
    let findings = check_findings(path, log.plausibility(), strict)?;
    Ok((log, findings))
}

/// The error of the first finding that is an error (every finding under `strict`), else
/// the findings (warnings) unchanged: the one verdict of [`check_plausible`] and of the
/// streamed readers, which check block by block.
pub fn check_findings(
    path: &std::path::Path,
    findings: Vec<footmark_core::imu::Finding>,
    strict: bool,
) -> Result<Vec<footmark_core::imu::Finding>, ReadError> {
    if let Some(f) = findings
        .iter()
        .find(|f| strict || f.severity == footmark_core::imu::Severity::Error)
    {
        let strict_note = if f.severity == footmark_core::imu::Severity::Warning {
            " (a warning, an error under --strict)"
        } else {
            ""
        };
        return Err(ReadError::Implausible {
            path: path.to_path_buf(),
            sample: f.sample,
            msg: format!("{}{strict_note}", f.message),
        });
    }
    Ok(findings)
}

/// A plausibility warning of the file at `path` as one line: the file, the sample when
/// there is one, then the cause (the style of every reader error).
pub fn finding_text(path: &std::path::Path, f: &footmark_core::imu::Finding) -> String {
    let place = f
        .sample
        .map(|i| format!("sample {i}: "))
        .unwrap_or_default();
    format!("{}: {place}{}", path.display(), f.message)
}

/// [`crate::read_pyshoe_mat`], then [`check_plausible`] on its IMU log: the trial and
/// its plausibility warnings (errors under `strict`).
pub fn read_pyshoe_mat_checked(
    path: &std::path::Path,
    strict: bool,
) -> Result<(crate::PyshoeTrial, Vec<footmark_core::imu::Finding>), ReadError> {
    let mut trial = crate::read_pyshoe_mat(path)?;
    let (log, findings) = check_plausible(path, trial.log, strict)?;
    trial.log = log;
    Ok((trial, findings))
}

impl ReadError {
    pub(crate) fn io(path: &std::path::Path, cause: std::io::Error) -> Self {
        Self::Io {
            path: path.to_path_buf(),
            cause,
        }
    }
}
