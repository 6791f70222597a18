//! The motion labels of pyshoe's Vicon trials (`labels.csv`: `trial,motion`).

use super::Motion;
use std::collections::BTreeMap;
use std::path::Path;

/// Why a labels file cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum LabelsError {
    /// The file cannot be opened or read.
    #[error("{path}: {cause}")]
    Io {
        /// The file.
        path: String,
        /// The I/O error (in the message, not repeated as a source).
        cause: std::io::Error,
    },
    /// A malformed row (1-based line number).
    #[error("{path}, line {line}: {message}")]
    Row {
        /// The file.
        path: String,
        /// The line (1-based).
        line: usize,
        /// What is wrong.
        message: String,
    },
}

/// Reads `trial,motion` rows (header required; motion `walk` or `run`) into a map from
/// trial name (file stem, e.g. `2017-11-22-11-22-03`) to motion.
pub fn read_labels(path: &Path) -> Result<BTreeMap<String, Motion>, LabelsError> {
    let p = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|cause| LabelsError::Io {
        path: p.clone(),
        cause,
    })?;
    parse_labels(&text, &p)
}

/// [`read_labels`] on text; `origin` names the source in errors.
pub fn parse_labels(text: &str, origin: &str) -> Result<BTreeMap<String, Motion>, LabelsError> {
    let row_err = |line: usize, message: String| LabelsError::Row {
        path: origin.to_string(),
        line,
        message,
    };
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    match lines.next() {
        Some((_, h)) if h.trim().eq_ignore_ascii_case("trial,motion") => {}
        Some((i, h)) => {
            return Err(row_err(
                i + 1,
                format!("expected the header 'trial,motion', found '{}'", h.trim()),
            ))
        }
        None => return Err(row_err(1, "empty file".into())),
    }
    let mut out = BTreeMap::new();
    for (i, l) in lines {
        let f: Vec<&str> = l.split(',').map(str::trim).collect();
        if f.len() != 2 || f[0].is_empty() {
            return Err(row_err(
                i + 1,
                format!("expected 'trial,motion', found '{}'", l.trim()),
            ));
        }
        let m: Motion = super::parse_motion(f[1]).map_err(|e| row_err(i + 1, e))?;
        if out.insert(f[0].to_string(), m).is_some() {
            return Err(row_err(
                i + 1,
                format!("trial '{}' is labelled twice", f[0]),
            ));
        }
    }
    Ok(out)
}
