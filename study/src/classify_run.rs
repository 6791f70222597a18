//! `footmark classify`: the windows of one recording labelled by a trained motion
//! classifier, mean-filtered to walk / not walk, optionally written per sample (CSV: t \[s\],
//! raw class, filtered class). The result is [`ClassifySummary`] (format `footmark-classify`).

use crate::error::NameWrite;
use crate::summaries::ClassifySummary;
use crate::{Inputs, Result, StudyError};
use footmark_classify::Model;
use footmark_core::ImuLog;
use footmark_ins::adaptive::{AdaptiveSchedule, AdaptiveThreshold, MeanFilter};
use std::collections::BTreeMap;
use std::path::PathBuf;

/// What to classify and how (the flags of `footmark classify`).
#[derive(Debug, Clone, PartialEq)]
pub struct ClassifyConfig {
    /// Model file written by `footmark train`.
    pub model: PathBuf,
    /// IMU file.
    pub file: PathBuf,
    /// Samples between window starts (default: 0.2 s, K / 5 of a 1 s window).
    pub hop: Option<usize>,
    /// Mean filter look-ahead W_s \[windows\].
    pub w_s: usize,
    /// Mean filter threshold: share of non-walk windows that makes the output non-walk.
    pub threshold: f64,
    /// Name of the walking class (every other class but `stand` counts as run for the
    /// filter).
    pub walk_class: String,
    /// Per-sample classes CSV to write, if any.
    pub out: Option<PathBuf>,
}

/// The name of the filter's non-walk class: the one class of the model that is neither
/// walking nor standing ([`Model::is_stand_class`]) when there is one, else `not_walk`.
fn run_name(model: &Model, walk_class: &str) -> String {
    let others: Vec<&String> = (model.classes.iter().enumerate())
        .filter(|&(i, c)| c != walk_class && !model.is_stand_class(i))
        .map(|(_, c)| c)
        .collect();
    match others.as_slice() {
        [one] => (*one).clone(),
        _ => "not_walk".to_string(),
    }
}

/// Writes `t,raw,filtered` per sample, atomically.
fn write_classes(
    c: &ClassifyConfig,
    out: &std::path::Path,
    log: &ImuLog,
    model: &Model,
    sched: &AdaptiveSchedule,
    run_name: &str,
) -> Result<()> {
    footmark_core::atomic::write_atomic(out, |w| {
        writeln!(w, "t,raw,filtered")?;
        let samples = log.t().iter().zip(&sched.sample_class);
        for ((t, &class), &run) in samples.zip(&sched.sample_run) {
            let f = if run { run_name } else { c.walk_class.as_str() };
            writeln!(w, "{t:.6},{},{f}", model.classes[class])?;
        }
        Ok(())
    })
    .name_write(out)
}

/// Classifies the recording of `c` (read through `inputs`), writes the per-sample CSV when
/// asked, and returns the summary.
pub fn classify(c: &ClassifyConfig, inputs: &dyn Inputs) -> Result<ClassifySummary> {
    let model = Model::load(&c.model)?;
    let log = inputs.read_imu(&c.file)?;
    if !(c.threshold.is_finite() && (0.0..=1.0).contains(&c.threshold)) {
        return Err(StudyError::InvalidOption(format!(
            "--threshold {} must be within [0, 1]",
            c.threshold
        )));
    }
    let k = model.features.window.k;
    let hop = c.hop.unwrap_or(model.features.window.default_hop());
    if hop == 0 {
        return Err(StudyError::InvalidOption("--hop must be at least 1".into()));
    }
    let p = AdaptiveThreshold {
        gamma_walk: 0.0,
        gamma_run: 1.0,
        filter: MeanFilter {
            w_s: c.w_s,
            threshold: c.threshold,
        },
        hop,
        walk_class: c.walk_class.clone(),
    };
    let what = c.file.display().to_string();
    let sched = AdaptiveSchedule::compute(&model, &log, &p, &what)?;
    let run_name = run_name(&model, &c.walk_class);
    let counts: BTreeMap<String, usize> = (model.classes.iter().enumerate())
        .map(|(i, name)| {
            let n = sched.windows.class.iter().filter(|&&l| l == i).count();
            (name.clone(), n)
        })
        .collect();
    let filtered_run = sched.window_run.iter().filter(|&&b| b).count();
    if let Some(out) = &c.out {
        write_classes(c, out, &log, &model, &sched, &run_name)?;
    }
    let mut filtered_counts = BTreeMap::new();
    filtered_counts.insert(c.walk_class.clone(), sched.window_run.len() - filtered_run);
    filtered_counts.insert(run_name, filtered_run);
    Ok(ClassifySummary {
        format: ClassifySummary::format(),
        version: ClassifySummary::version(),
        file: what,
        model: c.model.display().to_string(),
        lag_s: (k as f64 / 2.0 + (c.w_s * hop) as f64) / model.features.window.rate_hz,
        classes: model.classes,
        k,
        hop,
        windows: sched.windows.class.len(),
        counts,
        filtered_counts,
        out: c.out.as_ref().map(|p| p.display().to_string()),
    })
}
