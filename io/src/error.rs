use footmark_core::ImuError;
use std::path::PathBuf;

/// A file could not be read. Every variant names the file; row numbers are 1-based
/// lines of the file as a text editor shows them.
#[derive(Debug, thiserror::Error)]
pub enum ReadError {
    /// The file could not be opened or read (missing, permissions, an I/O failure).
    #[error("{path}: cannot read: {cause}")]
    Io {
        /// The file that could not be read, as given.
        path: PathBuf,
        /// The I/O error (in the message, not repeated as a source).
        cause: std::io::Error,
    },
    /// The file has no content at all (zero bytes, or no data rows after the header).
    #[error("{path}: the file is empty")]
    Empty {
        /// The empty file, as given.
        path: PathBuf,
    },
    /// Some lines end in CR alone: the streamed reader (lines end at LF) refuses the file,
    /// which [`crate::read_csv`] reads whole.
    #[error("{path}: some lines end in CR alone (classic Mac text, or mixed line ends): read the file whole (`footmark ins --in-memory`) or convert it")]
    BareCr {
        /// The file with CR-only line ends, as given.
        path: PathBuf,
    },
    /// A line of a text file is malformed as a whole (e.g. the wrong number of cells).
    #[error("{path}: line {line}: {msg}")]
    Line {
        /// The file, as given.
        path: PathBuf,
        /// The offending line (1-based, as a text editor shows it).
        line: u64,
        /// What is wrong with the line.
        msg: String,
    },
    /// One cell of a text file is unreadable (e.g. not a number, or not finite).
    #[error("{path}: line {line}, column '{column}': {msg}")]
    Cell {
        /// The file, as given.
        path: PathBuf,
        /// The line of the cell (1-based, as a text editor shows it).
        line: u64,
        /// The column of the cell, by its header name.
        column: String,
        /// What is wrong with the cell.
        msg: String,
    },
    /// The header row is unusable: a required column is missing, duplicated or unknown.
    #[error("{path}: header: {msg}")]
    Header {
        /// The file, as given.
        path: PathBuf,
        /// What is wrong with the header.
        msg: String,
    },
    /// A named field of a MATLAB file (a variable, e.g. `gt`) is missing or has the wrong
    /// shape or type.
    #[error("{path}: field '{field}': {msg}")]
    Field {
        /// The file, as given.
        path: PathBuf,
        /// The field's name as stored in the file.
        field: String,
        /// What is wrong with the field.
        msg: String,
    },
    #[error("{path}: not a readable MATLAB level-5 file (truncated or malformed): {msg}")]
    /// The file is not a readable MATLAB level-5 file (truncated or malformed).
    Mat {
        /// The file, as given.
        path: PathBuf,
        /// Where the MATLAB structure broke off or what is malformed in it.
        msg: String,
    },
    /// The samples were read but do not form a valid IMU log (see [`ImuError`]).
    #[error("{path}: {cause}")]
    Invalid {
        /// The file, as given.
        path: PathBuf,
        /// Why the samples are invalid (in the message, not repeated as a source).
        cause: ImuError,
    },
    /// The data are readable but no IMU recording looks like that (see
    /// [`footmark_core::ImuLog::plausibility`]), or a warning under `--strict`.
    #[error("{path}: {}{msg}", sample.map(|i| format!("sample {i}: ")).unwrap_or_default())]
    Implausible {
        /// The file, as given.
        path: PathBuf,
        /// The first offending sample (0-based), when the finding is about one sample.
        sample: Option<usize>,
        /// The plausibility finding.
        msg: String,
    },
    /// A vendor's export (see [`crate::Layout`]): the streamed reader refuses it, the
    /// whole-file reader ([`crate::read_csv`]) reads it.
    #[error("{path}: {layout}: not streamable, it is read whole (drop --stream)")]
    VendorLayout {
        /// The file, as given.
        path: PathBuf,
        /// The detected vendor layout's name.
        layout: &'static str,
    },
    /// A ROS bag is malformed, or holds no readable Imu topic: `place` names the topic
    /// and the message (`topic '/imu', message 3: `), or where the container broke off.
    #[error("{path}: {place}{msg}")]
    Bag {
        /// The bag, as given.
        path: PathBuf,
        /// The topic and the message (0-based index within the topic), or the point
        /// reached in the file, ending in `: `; empty for the bag as a whole.
        place: String,
        /// What is wrong.
        msg: String,
    },
    /// A reading option is out of range (e.g. a sample rate that is not finite and positive).
    #[error("{path}: option {option}: {msg}")]
    Option {
        /// The file the option was given for.
        path: PathBuf,
        /// The option's name.
        option: &'static str,
        /// Why the option's value is refused.
        msg: String,
    },
}

/// Returns `log` unless [`footmark_core::ImuLog::plausibility`] finds an error in it (or, with
/// `strict`, a warning), as a [`ReadError::Implausible`] naming `path` and the sample.
/// The warnings are returned beside the log.
pub fn check_plausible(
    path: &std::path::Path,
    log: footmark_core::ImuLog,
    strict: impl Into<footmark_core::imu::Strictness>,
) -> Result<(footmark_core::ImuLog, Vec<footmark_core::imu::Finding>), ReadError> {
    let findings = check_findings(path, log.plausibility(), strict)?;
    Ok((log, findings))
}

/// The error of the first finding that is an error (every finding under `--strict`, the
/// unit findings under `--strict-units`: see [`footmark_core::imu::Strictness`]; `true` is
/// `--strict`), else the findings (warnings) unchanged: the one verdict of
/// [`check_plausible`] and of the streamed readers, which check block by block.
pub fn check_findings(
    path: &std::path::Path,
    findings: Vec<footmark_core::imu::Finding>,
    strict: impl Into<footmark_core::imu::Strictness>,
) -> Result<Vec<footmark_core::imu::Finding>, ReadError> {
    let strict = strict.into();
    if let Some(f) = findings.iter().find(|f| strict.is_error(f)) {
        let strict_note = if f.severity == footmark_core::imu::Severity::Warning {
            format!(" (a warning, an error under {})", strict.flag_for(f))
        } else {
            String::new()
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
    strict: impl Into<footmark_core::imu::Strictness>,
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
