//! What the real motion-capture trials show about zero-velocity thresholds: one table
//! row per `footmark vicon-eval` run (its threshold source), with the mean 2D ARMSE \[m\]
//! over all its trials, the labelled and the unlabelled ones, each recording day, and
//! the ratios to the best oracle run and to pyshoe's own pipeline; the caption states the
//! findings (the best threshold source that does not use a trial's own truth, how far it
//! is from the oracle, the recording day where it is worst), computed from the rows.
//!
//! Recording days are the `YYYY-MM-DD` prefixes of the trial names (pyshoe-vicon trials
//! are named by their start time); a trial without one counts under `other`.

use crate::error::ReportError;
use crate::tables::{Cell, Table, ViconEvalRow, ViconEvalSet};
use std::collections::BTreeSet;

/// File stem of the table.
pub const NAME: &str = "real_thresholds";

/// The target of issue #18: the best source without the trials' own truth within this
/// factor of the oracle's mean.
pub const TARGET_VS_ORACLE: f64 = 1.5;

/// The recording day of a trial name: its `YYYY-MM-DD` prefix, else `other`.
pub fn recording_day(name: &str) -> String {
    let b = name.as_bytes();
    let is_day = b.len() >= 10
        && b[..10].iter().enumerate().all(|(i, c)| {
            if i == 4 || i == 7 {
                *c == b'-'
            } else {
                c.is_ascii_digit()
            }
        });
    if is_day {
        name[..10].to_string()
    } else {
        "other".to_string()
    }
}

/// The summary of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSummary {
    /// The run's label.
    pub label: String,
    /// Its threshold source (`?` when unknown).
    pub source: String,
    /// Whether it used each trial's own truth.
    pub oracle: bool,
    /// Trials.
    pub trials: usize,
    /// Mean 2D ARMSE \[m\] over all trials.
    pub mean: f64,
    /// Over the trials with a labelled motion, when there are some.
    pub labelled: Option<f64>,
    /// Over the trials without one, when there are some (and some are labelled).
    pub unlabelled: Option<f64>,
    /// Per recording day (in the order of [`Findings::days`]), when it has trials.
    pub per_day: Vec<Option<f64>>,
    /// Mean of pyshoe's own 2D ARMSE over the same trials, when known for all of them.
    pub pyshoe: Option<f64>,
}

fn mean_of<'a>(rows: impl Iterator<Item = &'a ViconEvalRow>) -> Option<f64> {
    let v: Vec<f64> = rows.map(|r| r.armse_2d).collect();
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// The runs summarised, and the findings stated from them.
#[derive(Debug, Clone, PartialEq)]
pub struct Findings {
    /// Recording days of all runs' trials, sorted.
    pub days: Vec<String>,
    /// Oracle runs first, then by mean ARMSE (ties: input order).
    pub runs: Vec<RunSummary>,
    /// Sentences stating what the runs show.
    pub statements: Vec<String>,
}

impl Findings {
    /// Summarises `sets`; `None` when there is no run.
    pub fn from_sets(sets: &[ViconEvalSet]) -> Result<Option<Self>, ReportError> {
        if sets.is_empty() {
            return Ok(None);
        }
        let days: Vec<String> = sets
            .iter()
            .flat_map(|s| s.trials.iter().map(|t| recording_day(&t.name)))
            .collect::<BTreeSet<_>>()
            .into_iter()
            .collect();
        let mut runs = Vec::new();
        for s in sets {
            let mean = mean_of(s.trials.iter()).ok_or_else(|| {
                ReportError::invalid(NAME, format!("vicon-eval run '{}' has no trials", s.label))
            })?;
            if let Some(t) = s.trials.iter().find(|t| !t.armse_2d.is_finite()) {
                return Err(ReportError::invalid(
                    NAME,
                    format!("run '{}', trial {}: ARMSE is not finite", s.label, t.name),
                ));
            }
            let any_labelled = s.trials.iter().any(|t| t.motion.is_some());
            let pyshoe: Option<Vec<f64>> = s.trials.iter().map(|t| t.pyshoe_armse_2d).collect();
            runs.push(RunSummary {
                label: s.label.clone(),
                source: s.threshold_source.clone().unwrap_or_else(|| "?".into()),
                oracle: s.oracle,
                trials: s.trials.len(),
                mean,
                labelled: mean_of(s.trials.iter().filter(|t| t.motion.is_some())),
                unlabelled: if any_labelled {
                    mean_of(s.trials.iter().filter(|t| t.motion.is_none()))
                } else {
                    None
                },
                per_day: days
                    .iter()
                    .map(|d| mean_of(s.trials.iter().filter(|t| &recording_day(&t.name) == d)))
                    .collect(),
                pyshoe: pyshoe.map(|v| v.iter().sum::<f64>() / v.len() as f64),
            });
        }
        runs.sort_by(|a, b| b.oracle.cmp(&a.oracle).then(a.mean.total_cmp(&b.mean)));
        let statements = statements(&days, &runs);
        Ok(Some(Self {
            days,
            runs,
            statements,
        }))
    }

    /// The table (one row per run; the caption holds the statements).
    pub fn table(&self) -> Table {
        let best_oracle = self.runs.iter().find(|r| r.oracle).map(|r| r.mean);
        let num = |v: Option<f64>, d: usize| {
            v.map_or(Cell::Empty, |value| Cell::Num { value, decimals: d })
        };
        let mut header: Vec<String> = vec![
            "Thresholds".into(),
            "Source".into(),
            "Oracle".into(),
            "Trials".into(),
            "All [m]".into(),
            "Labelled [m]".into(),
            "Unlabelled [m]".into(),
        ];
        header.extend(self.days.iter().map(|d| format!("{d} [m]")));
        header.push("× oracle".into());
        header.push("× pyshoe".into());
        let rows = self
            .runs
            .iter()
            .map(|r| {
                let mut row = vec![
                    Cell::Text(r.label.clone()),
                    Cell::Text(r.source.clone()),
                    Cell::Text(if r.oracle { "yes" } else { "no" }.into()),
                    Cell::Num {
                        value: r.trials as f64,
                        decimals: 0,
                    },
                    num(Some(r.mean), 4),
                    num(r.labelled, 4),
                    num(r.unlabelled, 4),
                ];
                row.extend(r.per_day.iter().map(|d| num(*d, 4)));
                row.push(num(best_oracle.map(|o| r.mean / o), 2));
                row.push(num(r.pyshoe.map(|p| r.mean / p), 2));
                row
            })
            .collect();
        let trials = self.runs.iter().map(|r| r.trials).max().unwrap_or(0);
        Table {
            name: NAME.into(),
            caption: format!(
                "What the real trials show: mean pyshoe 2D ARMSE of the INS on {trials} motion-capture trials ({} recording days) for each threshold source (oracle rows use each trial's own truth for its thresholds). {}",
                self.days.len(),
                self.statements.join(" ")
            ),
            header,
            rows,
        }
    }
}

fn statements(days: &[String], runs: &[RunSummary]) -> Vec<String> {
    let mut out = Vec::new();
    let oracle = runs.iter().find(|r| r.oracle);
    let honest = runs.iter().find(|r| !r.oracle);
    match (honest, oracle) {
        (Some(h), Some(o)) => {
            let ratio = h.mean / o.mean;
            out.push(format!(
                "Best without the trials' own truth: {} ({}), {:.4} m, {:.2} × the oracle {} ({:.4} m): the {:.1} × target is {}.",
                h.label,
                h.source,
                h.mean,
                ratio,
                o.label,
                o.mean,
                TARGET_VS_ORACLE,
                if ratio <= TARGET_VS_ORACLE { "met" } else { "not met" }
            ));
            // the day where the honest run is farthest from the oracle
            let worst = days
                .iter()
                .enumerate()
                .filter_map(|(i, d)| match (h.per_day[i], o.per_day[i]) {
                    (Some(x), Some(y)) if y > 0.0 => Some((d, x, y)),
                    _ => None,
                })
                .max_by(|a, b| (a.1 / a.2).total_cmp(&(b.1 / b.2)));
            if let Some((d, x, y)) = worst {
                out.push(format!(
                    "Its worst recording day against the oracle: {d}, {x:.4} m against {y:.4} m ({:.2} ×).",
                    x / y
                ));
            }
        }
        (Some(h), None) => out.push(format!(
            "Best threshold source: {} ({}), {:.4} m (no oracle run to compare with).",
            h.label, h.source, h.mean
        )),
        (None, Some(o)) => out.push(format!(
            "Only oracle runs: the best is {} at {:.4} m.",
            o.label, o.mean
        )),
        (None, None) => {}
    }
    if let Some(f) = runs.iter().find(|r| !r.oracle && r.source == "fixed") {
        if let Some(h) = honest.filter(|h| h.label != f.label) {
            out.push(format!(
                "The best single fixed threshold, {}, scores {:.4} m: {:.2} × the best source.",
                f.label,
                f.mean,
                f.mean / h.mean
            ));
        }
    }
    if let Some(p) = runs.iter().find_map(|r| r.pyshoe) {
        out.push(format!(
            "pyshoe's own pipeline (its per-trial optimal thresholds) scores {p:.4} m on the same trials."
        ));
    }
    out
}

/// The real-data findings table of `sets`, or `None` when there is no run.
pub fn real_thresholds_table(sets: &[ViconEvalSet]) -> Result<Option<Table>, ReportError> {
    Ok(Findings::from_sets(sets)?.map(|f| f.table()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(name: &str, armse: f64, motion: Option<&str>, pyshoe: f64) -> ViconEvalRow {
        ViconEvalRow {
            name: name.into(),
            armse_2d: armse,
            armse_3d: 2.0 * armse,
            rmse_2d: armse,
            rmse_3d: armse,
            pyshoe_armse_2d: Some(pyshoe),
            motion: motion.map(str::to_string),
        }
    }

    /// Three trials on two days; the first is labelled.
    fn set(label: &str, source: &str, oracle: bool, e: [f64; 3]) -> ViconEvalSet {
        ViconEvalSet {
            label: label.into(),
            trials: vec![
                row("2017-11-22-11-22-03", e[0], Some("walk"), 0.03),
                row("2017-11-22-11-23-25", e[1], None, 0.02),
                row("2018-02-09-11-19-39", e[2], None, 0.04),
            ],
            threshold_source: Some(source.into()),
            oracle,
        }
    }

    #[test]
    fn days_come_from_the_trial_names() {
        assert_eq!(recording_day("2018-02-09-11-19-39"), "2018-02-09");
        assert_eq!(recording_day("2018-02-09"), "2018-02-09");
        assert_eq!(recording_day("trial-1"), "other");
        assert_eq!(recording_day("2018_02_09-x"), "other");
    }

    #[test]
    fn rows_and_statements_are_computed_from_the_runs() {
        let sets = vec![
            set("γ 1e8", "fixed", false, [0.10, 0.20, 0.60]),
            set("auto", "auto", false, [0.04, 0.02, 0.09]),
            set(
                "stored zv_shoe_opt",
                "stored flags (oracle)",
                true,
                [0.03, 0.01, 0.05],
            ),
        ];
        let f = Findings::from_sets(&sets).unwrap().unwrap();
        assert_eq!(f.days, ["2017-11-22", "2018-02-09"]);
        let labels: Vec<&str> = f.runs.iter().map(|r| r.label.as_str()).collect();
        assert_eq!(labels, ["stored zv_shoe_opt", "auto", "γ 1e8"]);
        let auto = &f.runs[1];
        assert!((auto.mean - 0.05).abs() < 1e-15);
        assert_eq!(auto.labelled, Some(0.04));
        assert!((auto.unlabelled.unwrap() - 0.055).abs() < 1e-15);
        assert!((auto.per_day[0].unwrap() - 0.03).abs() < 1e-15);
        assert_eq!(auto.per_day[1], Some(0.09));
        assert!((auto.pyshoe.unwrap() - 0.03).abs() < 1e-15);
        // oracle mean 0.03: auto is 1.67 x, the worst day is 2018-02-09 (0.09 vs 0.05)
        let s = f.statements.join(" ");
        assert!(s.contains("Best without the trials' own truth: auto (auto), 0.0500 m, 1.67 × the oracle stored zv_shoe_opt (0.0300 m): the 1.5 × target is not met."), "{s}");
        assert!(s.contains("worst recording day against the oracle: 2018-02-09, 0.0900 m against 0.0500 m (1.80 ×)"), "{s}");
        assert!(
            s.contains(
                "The best single fixed threshold, γ 1e8, scores 0.3000 m: 6.00 × the best source."
            ),
            "{s}"
        );
        assert!(
            s.contains("pyshoe's own pipeline (its per-trial optimal thresholds) scores 0.0300 m"),
            "{s}"
        );
        let t = f.table();
        assert_eq!(t.name, "real_thresholds");
        assert_eq!(t.header.len(), 7 + 2 + 2);
        assert_eq!(t.rows[1][0].exact(), "auto");
        assert_eq!(t.rows[1][4].exact(), format!("{}", auto.mean));
        assert_eq!(t.rows[1][9].display(), "1.67");
        assert_eq!(t.rows[0][2].exact(), "yes");
        assert!(t
            .caption
            .contains("3 motion-capture trials (2 recording days)"));
    }

    #[test]
    fn the_target_is_met_when_within_one_and_a_half_times_the_oracle() {
        let sets = vec![
            set("auto", "auto", false, [0.04, 0.02, 0.06]),
            set("oracle", "stored gamma (oracle)", true, [0.03, 0.02, 0.05]),
        ];
        let f = Findings::from_sets(&sets).unwrap().unwrap();
        assert!(f.statements[0].contains("1.20 ×"), "{:?}", f.statements);
        assert!(
            f.statements[0].ends_with("target is met."),
            "{:?}",
            f.statements
        );
    }

    #[test]
    fn empty_runs_are_refused_and_no_run_gives_no_table() {
        assert_eq!(real_thresholds_table(&[]).unwrap(), None);
        let mut s = set("auto", "auto", false, [0.04, 0.02, 0.06]);
        s.trials.clear();
        let e = real_thresholds_table(&[s]).unwrap_err().to_string();
        assert!(e.contains("'auto' has no trials"), "{e}");
        let mut s = set("auto", "auto", false, [0.04, f64::NAN, 0.06]);
        s.trials[0].armse_2d = 0.01;
        let e = real_thresholds_table(&[s]).unwrap_err().to_string();
        assert!(
            e.contains("2017-11-22-11-23-25: ARMSE is not finite"),
            "{e}"
        );
    }
}
