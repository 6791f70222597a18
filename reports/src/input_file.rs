//! The file form of a [`ReportInput`] (`report-input.json`): the input with its format name
//! and version, `format` = `footmark-report-input` and `format_version` = `2`
//! (`version` is the input's own field: the software version that produced the results).
//!
//! A file without `format` (written by footmark before the typed result files) is read as
//! format version 0: the same content. Any other `format`, or another `format_version`, is
//! an error naming the file and the field.

use crate::error::ReportError;
use crate::report::ReportInput;
use serde::{Deserialize, Serialize};
use std::path::Path;

/// [`ReportInput`]'s format tag, for messages.
const REPORTINPUT_TAG_FORMAT: &str =
    <crate::report::ReportInput as footmark_core::format::Format>::FORMAT;
/// [`ReportInput`]'s format tag, for messages.
const REPORTINPUT_TAG_VERSION: u32 =
    <crate::report::ReportInput as footmark_core::format::Format>::VERSION;

/// The format versions read.
pub const INPUT_VERSIONS_READ: [u32; 2] = [1, 2];

/// `report-input.json` as written: the input, its format name and format version.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReportInputFile<'a> {
    /// `footmark-report-input`.
    pub format: &'static str,
    /// `2`.
    pub format_version: u32,
    /// The report input (its fields at the top level of the file).
    #[serde(flatten)]
    pub input: &'a ReportInput,
}

impl<'a> ReportInputFile<'a> {
    /// The file form of `input`, at the current format version.
    pub fn new(input: &'a ReportInput) -> Self {
        Self {
            format: <crate::report::ReportInput as footmark_core::format::Format>::FORMAT,
            format_version: <crate::report::ReportInput as footmark_core::format::Format>::VERSION,
            input,
        }
    }
}

/// The identifying fields, read before the rest.
#[derive(Deserialize)]
struct Tag {
    #[serde(default)]
    format: Option<serde_json::Value>,
    #[serde(default)]
    format_version: Option<serde_json::Value>,
}

/// The format version of a report input's JSON `text` (0: no `format`, an older file), or
/// a message naming the wrong field.
pub fn input_version(text: &str) -> Result<u32, String> {
    let tag: Tag = serde_json::from_str(text).map_err(|e| e.to_string())?;
    match (tag.format, tag.format_version) {
        (None | Some(serde_json::Value::Null), _) => Ok(0),
        (Some(serde_json::Value::String(f)), v) if f == <crate::report::ReportInput as footmark_core::format::Format>::FORMAT => match v {
            Some(v) => match v.as_u64().and_then(|v| u32::try_from(v).ok()) {
                Some(n) if INPUT_VERSIONS_READ.contains(&n) => Ok(n),
                _ => Err(format!(
                    "`format_version`: {REPORTINPUT_TAG_FORMAT} version {v} is not supported (this footmark reads versions 1 and {REPORTINPUT_TAG_VERSION})"
                )),
            },
            None => Err(format!(
                "`format_version`: expected the {REPORTINPUT_TAG_FORMAT} version number"
            )),
        },
        (Some(f), _) => Err(format!(
            "`format`: {f} is not a report input (expected \"{REPORTINPUT_TAG_FORMAT}\")"
        )),
    }
}

/// Reads `report-input.json` at `path` (current format version, or version 0): errors
/// name the file, then the field or line and column, then the cause.
pub fn read_input(path: &Path) -> Result<ReportInput, ReportError> {
    let text = std::fs::read_to_string(path).map_err(|source| ReportError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let json = |source| ReportError::Json {
        path: path.to_path_buf(),
        source,
    };
    // not JSON at all: the parser's message with line and column
    serde_json::from_str::<serde::de::IgnoredAny>(&text).map_err(json)?;
    input_version(&text).map_err(|message| ReportError::Format {
        path: path.to_path_buf(),
        message,
    })?;
    serde_json::from_str(&text).map_err(json)
}
