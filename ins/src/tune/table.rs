//! Table I of the paper: optimal walking and running thresholds per subject, and means.

use super::TuneError;
use footmark_core::atomic::write_atomic;
use footmark_core::table::{csv_field, markdown_table, Align};
use serde::Serialize;
use std::path::Path;

/// The optimal thresholds of one subject (or one trial, when subjects are unknown).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SubjectGammas {
    /// Subject (or trial) name.
    pub subject: String,
    /// F-beta-optimal `gamma` for walking (SHOE statistic, unitless), when tuned.
    pub walk: Option<f64>,
    /// F-beta-optimal `gamma` for running, when tuned.
    pub run: Option<f64>,
}

/// Table I: one column per subject, rows walk and run, and the mean of each row over the
/// subjects that have a value.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct GammaTable {
    /// Subjects in column order.
    pub subjects: Vec<SubjectGammas>,
}

fn mean(v: impl Iterator<Item = f64>) -> Option<f64> {
    let (s, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    (n > 0).then(|| s / n as f64)
}

impl GammaTable {
    /// The paper's Table I (Wagstaff et al. 2017), subjects 1-5.
    pub fn paper() -> Self {
        let walk = [0.90, 1.20, 1.19, 0.36, 1.15];
        let run = [5.96, 6.55, 10.02, 32.55, 10.49];
        Self {
            subjects: (0..5)
                .map(|i| SubjectGammas {
                    subject: (i + 1).to_string(),
                    walk: Some(walk[i] * 1e5),
                    run: Some(run[i] * 1e5),
                })
                .collect(),
        }
    }

    /// Mean walking `gamma` over the subjects that have one.
    pub fn mean_walk(&self) -> Option<f64> {
        mean(self.subjects.iter().filter_map(|s| s.walk))
    }

    /// Mean running `gamma` over the subjects that have one.
    pub fn mean_run(&self) -> Option<f64> {
        mean(self.subjects.iter().filter_map(|s| s.run))
    }

    /// `{"subjects": [{subject, walk, run}...], "mean": {"walk", "run"}}` (null = not tuned).
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "subjects": self.subjects,
            "mean": { "walk": self.mean_walk(), "run": self.mean_run() },
        })
    }

    /// CSV `subject,walk,run`, one row per subject and a last row `mean`; empty cell =
    /// not tuned. Values in full precision (unscaled).
    pub fn to_csv(&self) -> String {
        let cell = |x: Option<f64>| x.map(|v| format!("{v}")).unwrap_or_default();
        let mut s = String::from("subject,walk,run\n");
        for r in &self.subjects {
            s.push_str(&format!(
                "{},{},{}\n",
                csv_field(&r.subject),
                cell(r.walk),
                cell(r.run)
            ));
        }
        s.push_str(&format!(
            "mean,{},{}\n",
            cell(self.mean_walk()),
            cell(self.mean_run())
        ));
        s
    }

    /// Markdown in the paper's layout: columns = subjects then Mean, rows Walk and Run,
    /// values in units of 1e5 with 2 decimals (the mean in bold); `-` = not tuned.
    pub fn to_markdown(&self) -> String {
        let cell = |x: Option<f64>| x.map(|v| format!("{:.2}", v / 1e5));
        let mut header = vec!["Optimal gamma (x 1e5)".to_string()];
        header.extend(self.subjects.iter().map(|r| r.subject.clone()));
        header.push("Mean".into());
        let mut align = vec![Align::Default];
        align.extend(std::iter::repeat_n(Align::Right, self.subjects.len() + 1));
        let rows: Vec<Vec<String>> = [
            (
                "Walk",
                (|r: &SubjectGammas| r.walk) as fn(&SubjectGammas) -> Option<f64>,
                self.mean_walk(),
            ),
            ("Run", |r: &SubjectGammas| r.run, self.mean_run()),
        ]
        .into_iter()
        .map(|(name, get, m)| {
            let mut row = vec![name.to_string()];
            row.extend(
                self.subjects
                    .iter()
                    .map(|r| cell(get(r)).unwrap_or_else(|| "-".into())),
            );
            row.push(
                cell(m)
                    .map(|v| format!("**{v}**"))
                    .unwrap_or_else(|| "-".into()),
            );
            row
        })
        .collect();
        markdown_table(&header, &align, &rows)
    }

    /// Writes the table atomically; the format follows the extension: `.json`, `.csv`,
    /// anything else Markdown.
    pub fn write(&self, path: &Path) -> Result<(), TuneError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase());
        let text = match ext.as_deref() {
            Some("json") => {
                let mut v = self.to_json();
                v["format"] =
                    <crate::tune::table::GammaTable as footmark_core::format::Format>::FORMAT
                        .into();
                v["version"] =
                    <crate::tune::table::GammaTable as footmark_core::format::Format>::VERSION
                        .into();
                serde_json::to_string_pretty(&v).map_err(|e| TuneError::Write(e.to_string()))?
            }
            Some("csv") => self.to_csv(),
            _ => self.to_markdown(),
        };
        write_atomic(path, |w| w.write_all(text.as_bytes()))
            .map_err(|e| TuneError::Write(format!("{}: {e}", path.display())))
    }
}

/// The format tag of [`GammaTable`] files (`format`, `version`).
impl footmark_core::format::Format for GammaTable {
    const FORMAT: &'static str = "footmark-table1";
    const VERSION: u32 = 1;
}
