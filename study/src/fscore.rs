//! F-beta-tuned thresholds of pyshoe-vicon trials against their own Vicon zero-velocity
//! truth (`footmark vicon-eval --gamma fscore | fscore-global | fscore-loo`).

use crate::{Inputs, Result, StudyError};
use footmark_ins::detect::Detector;
use footmark_ins::detect::DetectorOverrides;
use footmark_ins::tune::{
    leave_one_out, per_trial, pooled, read_labels, MocapDetector, Motion, OperatingPoint, Search,
    TrialScores,
};
use serde_json::json;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// How `vicon-eval --gamma fscore*` picks each trial's threshold.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FscoreMode {
    /// Each trial's own F-beta optimum against its own motion-capture truth.
    PerTrial,
    /// One gamma for all trials, pooled sample-wise.
    Global,
    /// Each trial gets the optimum of the other trials pooled (leave-one-out).
    LeaveOneOut,
}

impl FscoreMode {
    /// Name used in `--gamma` and the JSON: fscore, fscore-global, fscore-loo.
    pub fn name(self) -> &'static str {
        match self {
            FscoreMode::PerTrial => "fscore",
            FscoreMode::Global => "fscore-global",
            FscoreMode::LeaveOneOut => "fscore-loo",
        }
    }
}

/// F-beta-tuned thresholds: per trial name, the gamma to use (units of the detector
/// statistic), and a JSON summary (motions used, which trials fell back to the walking
/// defaults).
pub struct FscoreGammas {
    /// Gamma per trial name.
    pub gammas: BTreeMap<String, f64>,
    /// Mode, labels file, per-trial operating points.
    pub summary: serde_json::Value,
}

/// An operating point as JSON: gamma, f_beta, precision, recall.
pub fn point_json(p: &OperatingPoint) -> serde_json::Value {
    json!({
        "gamma": p.gamma,
        "f_beta": p.f_beta,
        "precision": p.precision,
        "recall": p.recall,
    })
}

pub(crate) fn stem(p: &Path) -> String {
    p.file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// One trial's statistic and truth at its motion's speed threshold.
fn score_trial(
    f: &Path,
    motion: Motion,
    det: &DetectorOverrides,
    base: Detector,
    inputs: &dyn Inputs,
) -> Result<TrialScores> {
    let trial = inputs.read_trial(f)?; // the error names the file
    let det = (det.build(base, trial.log.len())).map_err(StudyError::detector_for(f))?;
    let truth = MocapDetector::new(footmark_ins::tune::defaults(motion)?.speed_threshold_mps)?
        .truth(&trial.log)
        .map_err(StudyError::mocap_truth(f.display()))?;
    Ok(TrialScores {
        name: stem(f),
        statistic: det.statistic(&trial.log)?,
        truth: truth.zv,
    })
}

/// Tunes the threshold of `det` over `base` on `files` (pyshoe .mat with per-sample
/// truth). The motion of a trial comes from `labels.csv` in `dir` when it is listed there,
/// otherwise the walking defaults apply (reported in `summary.unlabelled`). Each trial's
/// truth uses its motion's speed threshold; per-trial tuning uses its motion's beta2, the
/// pooled and leave-one-out modes pool all trials with the walking beta2 = 0.16.
pub fn fscore_gammas(
    dir: &Path,
    files: &[PathBuf],
    det: &DetectorOverrides,
    base: Detector,
    mode: FscoreMode,
    inputs: &dyn Inputs,
) -> Result<FscoreGammas> {
    let labels_path = dir.join("labels.csv");
    let labels = if labels_path.is_file() {
        read_labels(&labels_path)? // the error names the file
    } else {
        Default::default()
    };
    let bar = footmark_core::progress::bar(Some(files.len()));
    let (mut trials, mut motions, mut unlabelled) = (Vec::new(), Vec::new(), Vec::new());
    for f in files {
        let motion = labels.get(&stem(f)).copied().unwrap_or_else(|| {
            unlabelled.push(stem(f));
            Motion::Walking
        });
        trials.push(score_trial(f, motion, det, base, inputs)?);
        motions.push(motion);
        bar.inc(1);
    }
    bar.finish_and_clear();
    if trials.is_empty() {
        return Err(StudyError::NoTrials);
    }
    let points = tune_points(&trials, &motions, mode)?;
    if !unlabelled.is_empty() {
        crate::log_line(format_args!(
            "footmark: {} of {} trials are not in {}: tuned with the walking defaults (0.1 m/s, beta2 0.16)",
            unlabelled.len(),
            trials.len(),
            labels_path.display()
        ));
    }
    let gammas = trials
        .iter()
        .zip(&points)
        .map(|(t, p)| (t.name.clone(), p.gamma))
        .collect();
    let per: Vec<_> = (trials.iter().zip(&points).zip(&motions))
        .map(|((t, p), m)| {
            let mut v = point_json(p);
            v["name"] = json!(t.name);
            v["motion"] = json!(m);
            v
        })
        .collect();
    let walk_beta2 = footmark_ins::tune::defaults(Motion::Walking)?.beta2;
    let summary = json!({
        "mode": mode.name(),
        "labels": labels_path.display().to_string(),
        "labelled": trials.len() - unlabelled.len(),
        "unlabelled": unlabelled,
        "unlabelled_defaults": "walk: speed threshold 0.1 m/s, beta2 0.16",
        "pooled_beta2": (mode != FscoreMode::PerTrial).then_some(walk_beta2),
        "global_gamma": (mode == FscoreMode::Global).then(|| points[0].gamma),
        "per_trial": per,
    });
    Ok(FscoreGammas { gammas, summary })
}

/// Each trial's operating point under `mode`.
fn tune_points(
    trials: &[TrialScores],
    motions: &[Motion],
    mode: FscoreMode,
) -> Result<Vec<OperatingPoint>> {
    let walk_beta2 = footmark_ins::tune::defaults(Motion::Walking)?.beta2;
    Ok(match mode {
        FscoreMode::PerTrial => trials
            .iter()
            .zip(motions)
            .map(|(t, m)| {
                per_trial(
                    std::slice::from_ref(t),
                    footmark_ins::tune::defaults(*m)?.beta2,
                    Search::Exact,
                )
                .map(|v| v[0])
                .map_err(StudyError::fscore(format!("tuning {}", t.name)))
            })
            .collect::<Result<_>>()?,
        FscoreMode::Global => {
            let p = pooled(trials, walk_beta2, Search::Exact)
                .map_err(StudyError::fscore("pooled tuning"))?;
            vec![p; trials.len()]
        }
        FscoreMode::LeaveOneOut => {
            if trials.len() < 2 {
                return Err(StudyError::TooFewTrials);
            }
            leave_one_out(trials, walk_beta2, Search::Exact)
                .map_err(StudyError::fscore("leave-one-out tuning"))?
        }
    })
}
