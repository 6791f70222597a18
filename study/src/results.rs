//! Typed result files: every result a pipeline writes or prints is a serde struct whose
//! JSON carries `format` (a name such as `footmark-vicon-eval`) and `version`, as the
//! campaign manifest does; [`read_result`] reads a file back by those two fields.

use crate::train::TrainResult;
use crate::tune::{TuneResult, TuneTable};
use crate::vicon::ViconEvalResult;
use crate::{Result, StudyError};
use footmark_benchmark::single::ScoreReport;
use footmark_benchmark::CampaignResult;
use footmark_core::format::Format;
use serde::de::DeserializeOwned;
use serde::Serialize;
use std::path::Path;

/// One result file, by its `format`.
#[derive(Debug, Clone, PartialEq)]
pub enum ResultFile {
    /// `footmark vicon-eval --json`.
    ViconEval(Box<ViconEvalResult>),
    /// `footmark tune --json`.
    Tune(TuneResult),
    /// `footmark tune --table FILE.json`.
    Table1(TuneTable),
    /// `footmark train --json`.
    Train(TrainResult),
    /// `footmark score --json` (version 1 files too, without tracks).
    Score(Box<ScoreReport>),
    /// `footmark bench`'s results.json (and the demo's bench.json); version 1 files are
    /// read too (their Table II columns: `gamma_walk`, `gamma_run`, `gamma_adapt`).
    Bench(Box<CampaignResult>),
}

#[derive(serde::Deserialize)]
struct Tag {
    format: Option<String>,
    version: Option<serde_json::Value>,
}

/// [`parse`], also accepting versions `older` (whose fields are a subset of the
/// current version's, the new ones optional).
fn parse_since<T: Format + DeserializeOwned>(
    path: &Path,
    text: &str,
    version: Option<&serde_json::Value>,
    older: &[u64],
) -> Result<T> {
    match version.and_then(serde_json::Value::as_u64) {
        Some(v) if older.contains(&v) => {
            serde_json::from_str(text).map_err(|source| StudyError::InvalidResult {
                path: path.to_path_buf(),
                format: T::FORMAT,
                source,
            })
        }
        _ => parse(path, text, version),
    }
}

fn parse<T: Format + DeserializeOwned>(
    path: &Path,
    text: &str,
    version: Option<&serde_json::Value>,
) -> Result<T> {
    match version.and_then(serde_json::Value::as_u64) {
        Some(v) if v == u64::from(T::VERSION) => {}
        Some(version) => {
            return Err(StudyError::UnsupportedVersion {
                path: path.to_path_buf(),
                format: T::FORMAT,
                version,
                supported: T::VERSION,
            })
        }
        None => {
            return Err(StudyError::MissingVersion {
                path: path.to_path_buf(),
                format: T::FORMAT,
            })
        }
    }
    serde_json::from_str(text).map_err(|source| StudyError::InvalidResult {
        path: path.to_path_buf(),
        format: T::FORMAT,
        source,
    })
}

/// A campaign result: the current version, version 3 (variants without their `spec`),
/// version 2 (also without footprint scores), or version 1 (Table II with the three fixed
/// columns `gamma_walk`, `gamma_run`, `gamma_adapt`), read as the current version with
/// those three variants as its columns.
fn parse_bench(
    path: &Path,
    text: &str,
    version: Option<&serde_json::Value>,
) -> Result<CampaignResult> {
    const FORMAT: &str = CampaignResult::FORMAT;
    match version.and_then(serde_json::Value::as_u64) {
        Some(1) => {}
        // version 3 added optional fields only (footprint ground truth), version 4 each
        // variant's `spec` (read from the short fields when absent)
        Some(2) | Some(3) => {
            return serde_json::from_str(text).map_err(|source| StudyError::InvalidResult {
                path: path.to_path_buf(),
                format: FORMAT,
                source,
            })
        }
        Some(v) if v != u64::from(CampaignResult::VERSION) => {
            return Err(StudyError::UnsupportedBenchVersion {
                path: path.to_path_buf(),
                format: FORMAT,
                version: v,
                newest: CampaignResult::VERSION,
            })
        }
        _ => return parse(path, text, version),
    }
    let invalid = |source| StudyError::InvalidResult {
        path: path.to_path_buf(),
        format: FORMAT,
        source,
    };
    let mut v: serde_json::Value = serde_json::from_str(text).map_err(invalid)?;
    let upgrade = |t: &mut serde_json::Value, field: String| -> Result<()> {
        let old: footmark_core::table2::Table2V1 =
            serde_json::from_value(t.take()).map_err(|source| StudyError::InvalidOldTable2 {
                path: path.to_path_buf(),
                format: FORMAT,
                field,
                source,
            })?;
        *t = serde_json::to_value(footmark_core::table2::Table2::from(old)).map_err(invalid)?;
        Ok(())
    };
    if let Some(t) = v.get_mut("table2") {
        upgrade(t, "table2".into())?;
    }
    if let Some(serde_json::Value::Array(ts)) = v.get_mut("table2_by_alignment") {
        for (i, t) in ts.iter_mut().enumerate() {
            upgrade(t, format!("table2_by_alignment[{i}]"))?;
        }
    }
    v["version"] = CampaignResult::VERSION.into();
    serde_json::from_value(v).map_err(invalid)
}

/// Reads the result file at `path`: `Ok(None)` when it is JSON without a known `format`.
/// Errors name the file, then the field or line and column, then the cause.
pub fn read_result(path: &Path) -> Result<Option<ResultFile>> {
    let text = std::fs::read_to_string(path).map_err(StudyError::read_path(path))?;
    let tag: Tag = match serde_json::from_str::<serde_json::Value>(&text) {
        Ok(v) => serde_json::from_value(v).unwrap_or(Tag {
            format: None,
            version: None,
        }),
        Err(source) => {
            return Err(StudyError::NotJson {
                path: path.to_path_buf(),
                source,
            })
        }
    };
    let v = tag.version.as_ref();
    let r = match tag.format.as_deref() {
        Some(ViconEvalResult::FORMAT) => {
            parse_since(path, &text, v, &[1, 2]).map(|r| ResultFile::ViconEval(Box::new(r)))
        }
        Some(ScoreReport::FORMAT) => {
            parse_since(path, &text, v, &[1]).map(|r| ResultFile::Score(Box::new(r)))
        }
        Some(TuneResult::FORMAT) => parse(path, &text, v).map(ResultFile::Tune),
        Some(TuneTable::FORMAT) => parse(path, &text, v).map(ResultFile::Table1),
        Some(TrainResult::FORMAT) => parse(path, &text, v).map(ResultFile::Train),
        Some(CampaignResult::FORMAT) => {
            parse_bench(path, &text, v).map(|r| ResultFile::Bench(Box::new(r)))
        }
        _ => return Ok(None),
    };
    r.map(Some)
}

/// `value` as a JSON object (keys sorted), ready to print or write.
pub fn to_json<T: Format + Serialize>(value: &T) -> serde_json::Result<serde_json::Value> {
    serde_json::to_value(value)
}
