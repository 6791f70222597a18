//! The INS on every pyshoe-vicon trial of a folder, scored the way pyshoe scores it
//! (heading alignment, ARMSE) and with the usual RMSE (`footmark vicon-eval`).

use crate::fscore::{fscore_gammas, stem, FscoreGammas, FscoreMode};
use crate::{Inputs, Result, StudyError};
use footmark_core::format::Format;
use footmark_ins::adaptive::{auto_rate_hz, MeanFilter};
use footmark_ins::detect::DetectorOverrides;
use footmark_ins::detect::{Detector, Threshold};
use footmark_ins::ekf::{EkfConfig, Smoother};
use footmark_ins::eval::{evaluate_flags_aligned, stored_gamma, trial_flags, ZvSource};
use footmark_ins::spec::{AdaptiveSpec, InsSpec, ThresholdSpec};
use footmark_ins::tune::{
    read_labels, stance_recall_of_log, ClassGammaRule, FittedAdaptive, LabelledSet, LooOptions,
    StanceRecall, StanceRecallOptions,
};
use footmark_io::PyshoeTrial;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use serde_json::{json, Value};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// A threshold tuned over the folder's trials (replacing the specification's per trial).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Tuning {
    /// F-beta-optimal gamma against the trials' own Vicon zero-velocity truth: per trial
    /// (`fscore`), one pooled gamma (`fscore-global`) or leave-one-out (`fscore-loo`).
    Fscore(FscoreMode),
    /// A walk/run classifier and class gammas trained on `labels.csv`'s other trials.
    Loo(ClassGammaRule),
}

/// A vicon evaluation: the folder, the INS specification run on every trial (its
/// threshold may be a trial's stored one, `stored`, or its stored flags), and optionally a
/// threshold tuned over the folder instead.
#[derive(Debug, Clone, PartialEq)]
pub struct ViconEvalConfig {
    /// Folder of pyshoe-vicon .mat trials (with labels.csv, reference-pyshoe.csv if any).
    pub dir: PathBuf,
    /// The INS (detector, threshold, EKF, smoother).
    pub spec: InsSpec,
    /// A threshold tuned over the folder's trials (then `spec.threshold` is not used).
    pub tuning: Option<Tuning>,
}

impl ViconEvalConfig {
    /// The detector, when one runs (none with stored flags).
    fn detector(&self) -> Option<Detector> {
        (self.tuning.is_some() || self.spec.threshold.runs_detector()).then_some(self.spec.detector)
    }
}

/// The name of a threshold in the result's `zero_velocity.gamma` (as footmark has written
/// it: a number, `"stored"`, `{"auto": {...}}`).
fn gamma_name(t: &ThresholdSpec) -> Value {
    match t {
        ThresholdSpec::Fixed(g) => json!(g),
        ThresholdSpec::Auto(p) => json!({ "auto": p }),
        other => serde_json::to_value(other).unwrap_or(Value::Null),
    }
}

/// The threshold of one trial for the specification's threshold.
fn threshold_of(
    t: &ThresholdSpec,
    trial: &PyshoeTrial,
    det: &Detector,
    what: &str,
) -> Result<Threshold> {
    Ok(match t {
        ThresholdSpec::StoredGamma => Threshold::Fixed(stored_gamma(trial, det)?),
        ThresholdSpec::Fixed(g) => Threshold::Fixed(*g),
        ThresholdSpec::Auto(p) => {
            let stat = det.statistic(&trial.log)?;
            Threshold::PerSample(p.thresholds(&stat, auto_rate_hz(trial.log.t()))?)
        }
        ThresholdSpec::Adaptive(AdaptiveSpec {
            model: Some(model),
            gamma_walk: Some(gw),
            gamma_run: Some(gr),
        }) => crate::adaptive::adaptive_threshold(model, &trial.log, *gw, *gr, what)?,
        other => {
            return Err(StudyError::ThresholdNotHere(format!(
                "threshold {} is a campaign's (footmark bench), not vicon-eval's",
                serde_json::to_string(other).unwrap_or_default()
            )))
        }
    })
}

/// One trial's errors \[m\] after pyshoe's alignment (ARMSE) and the usual RMSE.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ViconTrial {
    /// Trial name (file stem).
    pub name: String,
    /// pyshoe's 2D ARMSE \[m\].
    pub armse_2d: f64,
    /// pyshoe's 3D ARMSE \[m\].
    pub armse_3d: f64,
    /// 2D RMSE \[m\].
    pub rmse_2d: f64,
    /// 3D RMSE \[m\].
    pub rmse_3d: f64,
    /// 2D RMSE after a 2D Umeyama alignment \[m\].
    pub rmse_2d_umeyama: f64,
    /// pyshoe's own 2D ARMSE \[m\] from reference-pyshoe.csv, when present.
    pub pyshoe_armse_2d: Option<f64>,
    /// The trial's labelled motion (`walk`, `run`) when the folder's labels.csv names it.
    #[serde(default)]
    pub motion: Option<String>,
    /// The estimate and the Vicon truth after pyshoe's alignment, for the report's
    /// figures (footmark's z-up frame: pyshoe's output frame with y mirrored back; the
    /// errors are the 2D errors the ARMSE averages). Version 2; absent in version 1 files.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub track: Option<footmark_benchmark::track::DenseTrack>,
    /// The motion capture's stances the flags missed or split, and the flagged runs that
    /// stand nowhere ([`footmark_ins::tune::stance_recall`], with the result's
    /// [`ViconEvalResult::stance_recall`] options). Version 3; absent in older files.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stance: Option<StanceRecall>,
}

/// The means and stance-recall totals over the trials of one recording day (the trial
/// names of pyshoe-vicon start with the day, `YYYY-MM-DD`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ViconDay {
    /// The day, `YYYY-MM-DD`.
    pub day: String,
    /// Scored trials of that day.
    pub trials: usize,
    /// Mean pyshoe 2D ARMSE \[m\].
    pub mean_armse_2d: f64,
    /// Mean pyshoe 3D ARMSE \[m\].
    pub mean_armse_3d: f64,
    /// Mean 2D RMSE \[m\].
    pub mean_rmse_2d: f64,
    /// Mean of pyshoe's own 2D ARMSE \[m\], when every trial of the day has one.
    pub pyshoe_mean_armse_2d: Option<f64>,
    /// Stance recall summed over the day's trials (`missed_at_s` left empty).
    pub stance: StanceRecall,
    /// Trials of the day with at least one missed stance.
    pub trials_with_missed: usize,
}

/// The recording day a trial's name starts with (`YYYY-MM-DD`), if it does.
pub fn recording_day(name: &str) -> Option<&str> {
    let d = name.get(..10)?;
    let b = d.as_bytes();
    let digits = |r: std::ops::Range<usize>| b[r].iter().all(u8::is_ascii_digit);
    (digits(0..4) && b[4] == b'-' && digits(5..7) && b[7] == b'-' && digits(8..10)).then_some(d)
}

/// The per-day summaries of `trials`, by day in order (trials whose name starts with no
/// day are in none).
fn by_day(trials: &[ViconTrial]) -> Vec<ViconDay> {
    let mut days: BTreeMap<&str, Vec<&ViconTrial>> = BTreeMap::new();
    for t in trials {
        if let Some(d) = recording_day(&t.name) {
            days.entry(d).or_default().push(t);
        }
    }
    days.into_iter()
        .map(|(day, ts)| {
            let n = ts.len() as f64;
            let mean = |g: fn(&ViconTrial) -> f64| ts.iter().map(|t| g(t)).sum::<f64>() / n;
            let mut stance = StanceRecall::default();
            for s in ts.iter().filter_map(|t| t.stance.as_ref()) {
                stance.add(s);
            }
            stance.missed_at_s.clear();
            ViconDay {
                day: day.to_string(),
                trials: ts.len(),
                mean_armse_2d: mean(|t| t.armse_2d),
                mean_armse_3d: mean(|t| t.armse_3d),
                mean_rmse_2d: mean(|t| t.rmse_2d),
                pyshoe_mean_armse_2d: (ts.iter().map(|t| t.pyshoe_armse_2d))
                    .sum::<Option<f64>>()
                    .map(|s| s / n),
                stance,
                trials_with_missed: (ts.iter())
                    .filter(|t| t.stance.as_ref().is_some_and(|s| s.missed > 0))
                    .count(),
            }
        })
        .collect()
}

/// The stance recall of a whole evaluation: the definition used and the counts summed over
/// the scored trials.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StanceRecallTotal {
    /// The definition of a truth stance and of a missed one.
    pub options: StanceRecallOptions,
    /// Counts over every scored trial (`missed_at_s` left empty: see each trial's).
    pub total: StanceRecall,
    /// Trials with at least one missed stance.
    pub trials_with_missed: usize,
}

/// How the zero-velocity flags were chosen, as recorded in the result.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ZvUsed {
    /// The stored field, for stored flags.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stored: Option<String>,
    /// The detector, when one ran.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub detector: Option<Detector>,
    /// The threshold (a number, `stored`, `{"auto": {...}}`, `fscore*`, or `adaptive`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma: Option<Value>,
    /// The F-beta tuning summary (`--gamma fscore*`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tuning: Option<Value>,
    /// The adaptive settings (`--adaptive`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub adaptive: Option<Value>,
    /// `stored flags (oracle)`, `fixed`, `auto`, `fscore`, `adaptive`, ...
    pub threshold_source: String,
    /// True when each trial's thresholds used that trial's own truth (an oracle).
    #[serde(default)]
    pub oracle: bool,
}

impl ZvUsed {
    /// A short label: `stored zv_shoe_opt`, `shoe, γ fscore`, `γ 1e7`, or `None`.
    pub fn label(&self) -> Option<String> {
        if let Some(f) = &self.stored {
            return Some(format!("stored {f}"));
        }
        let gamma = self.gamma.as_ref()?;
        match (&self.detector, gamma.as_str()) {
            (Some(d), Some(g)) => return Some(format!("{}, γ {g}", d.kind().name())),
            (None, Some(g)) => return Some(format!("γ {g}")),
            _ => {}
        }
        // a number or the automatic threshold, with the detector that ran
        let d = self.detector.as_ref()?.kind().name();
        match gamma.as_f64() {
            Some(g) => Some(format!("{d}, γ {g:e}")),
            None => gamma.get("auto").map(|_| format!("{d}, γ auto")),
        }
    }
}

/// The result of a vicon evaluation (`footmark vicon-eval --json`), format
/// `footmark-vicon-eval`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ViconEvalResult {
    /// `footmark-vicon-eval`.
    pub format: String,
    /// Format version.
    pub version: u32,
    /// The trials' folder.
    pub dir: String,
    /// How the flags were chosen.
    pub zero_velocity: ZvUsed,
    /// The filter.
    pub ekf: EkfConfig,
    /// The smoother.
    pub smoother: Smoother,
    /// The INS specification run on every trial (`footmark ins --spec` runs it on one);
    /// absent when the threshold was tuned over the folder (`zero_velocity.tuning`,
    /// `zero_velocity.adaptive`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub spec: Option<InsSpec>,
    /// Per trial, sorted by file name.
    pub trials: Vec<ViconTrial>,
    /// Means over the trials \[m\].
    pub mean_armse_2d: f64,
    /// Mean 3D ARMSE \[m\].
    pub mean_armse_3d: f64,
    /// Mean 2D RMSE \[m\].
    pub mean_rmse_2d: f64,
    /// Mean 3D RMSE \[m\].
    pub mean_rmse_3d: f64,
    /// Mean Umeyama 2D RMSE \[m\].
    pub mean_rmse_2d_umeyama: f64,
    /// Mean of pyshoe's own 2D ARMSE \[m\], when every trial has one.
    pub pyshoe_mean_armse_2d: Option<f64>,
    /// The trials that could not be scored (in no mean), with the reason.
    #[serde(default)]
    pub failed: Vec<FailedViconTrial>,
    /// Stance recall over the scored trials (version 3; absent in older files).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub stance_recall: Option<StanceRecallTotal>,
    /// Means and stance recall per recording day (version 3; empty in older files).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub by_day: Vec<ViconDay>,
}

/// A trial of the folder that could not be scored: shorter than the detector's window,
/// or with fewer than 2 finite truth positions (no displacement for pyshoe's heading
/// alignment).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FailedViconTrial {
    /// Trial name (file stem).
    pub name: String,
    /// Why it was not scored.
    pub reason: String,
}

/// Why `trial` cannot be scored with the detector `d` (none: stored flags), if so.
fn unscorable(trial: &PyshoeTrial, d: Option<&Detector>) -> Option<String> {
    let n = trial.log.len();
    if let Some(d) = d {
        if let Ok(w) = d.window.samples(Some(trial.log.rate_hz())) {
            if n < w {
                return Some(format!(
                    "{n} samples, shorter than the detector's window of {w} samples"
                ));
            }
        }
    }
    let truth = trial.log.truth()?;
    let finite = truth
        .iter()
        .filter(|p| p.iter().all(|x| x.is_finite()))
        .count();
    (finite < 2).then(|| {
        format!(
            "{n} samples with {finite} finite truth position(s): pyshoe's heading alignment \
             needs a truth displacement (2 or more)"
        )
    })
}

/// pyshoe's own 2D ARMSE per trial (`pyshoe_process_armse2d`: pyshoe's pipeline as it is,
/// scored against the translated truth) from `reference-pyshoe.csv` in `dir`, when
/// present. A file that is there but unreadable (not text, no `pyshoe_process_armse2d`
/// column, a value that is not a finite number >= 0) is an error naming the file and line,
/// never silently ignored.
fn reference(dir: &Path) -> Result<BTreeMap<String, f64>> {
    let mut m = BTreeMap::new();
    let path = dir.join("reference-pyshoe.csv");
    let bytes = match std::fs::read(&path) {
        Ok(b) => b,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(m),
        Err(e) => return Err(StudyError::read_path(&path)(e)),
    };
    let bad = |line: usize, msg: String| StudyError::BadReference {
        path: path.clone(),
        line,
        msg,
    };
    let text = std::str::from_utf8(&bytes).map_err(|e| {
        let at = e.valid_up_to();
        let line = bytes[..at].iter().filter(|&&b| b == b'\n').count() + 1;
        bad(line, "not UTF-8 text".into())
    })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_end_matches('\r')));
    let Some((_, header)) = lines.next() else {
        return Err(bad(
            1,
            "empty: expected a header naming pyshoe_process_armse2d".into(),
        ));
    };
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    let Some(col) = names.iter().position(|h| *h == "pyshoe_process_armse2d") else {
        return Err(bad(
            1,
            "the header names no pyshoe_process_armse2d column".into(),
        ));
    };
    for (line, l) in lines {
        if l.trim().is_empty() {
            continue;
        }
        let f: Vec<&str> = l.split(',').map(str::trim).collect();
        let (Some(name), Some(cell)) = (f.first(), f.get(col)) else {
            return Err(bad(
                line,
                format!("{} fields, the header names {}", f.len(), names.len()),
            ));
        };
        let v: f64 = match cell.parse() {
            Ok(v) if f64::is_finite(v) && v >= 0.0 => v,
            _ => {
                return Err(bad(
                    line,
                    format!(
                        "column 'pyshoe_process_armse2d': '{}' is not an error in m (a finite number >= 0)",
                        crate::error::printable(cell)
                    ),
                ))
            }
        };
        m.insert(name.to_string(), v);
    }
    Ok(m)
}

/// The .mat files of `dir`, sorted.
pub(crate) fn mat_files(dir: &Path) -> Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(StudyError::read_path(dir))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "mat"))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(StudyError::NoMatTrials {
            dir: dir.to_path_buf(),
        });
    }
    Ok(files)
}

/// Leave-one-out fits over `dir/labels.csv`: one without each labelled trial, one on all.
struct LooFits {
    fits: Vec<(Option<String>, FittedAdaptive)>,
    options: Value,
    per_trial: Vec<Value>,
}

fn loo_fits(c: &ViconEvalConfig, rule: ClassGammaRule, inputs: &dyn Inputs) -> Result<LooFits> {
    let det = c.spec.detector;
    let labels_path = c.dir.join("labels.csv");
    let labels = read_labels(&labels_path)?;
    let mut trials = Vec::new();
    for (name, motion) in &labels {
        let t = inputs.read_trial(&c.dir.join(format!("{name}.mat")))?; // names the file
        trials.push((name.clone(), *motion, t.log));
    }
    let o = LooOptions {
        detector: det,
        ekf: c.spec.ekf_config()?,
        rule,
        ..LooOptions::default()
    };
    let set = LabelledSet::prepare(trials, o).map_err(|source| StudyError::PreparingLabels {
        path: labels_path.clone(),
        source,
    })?;
    let mut excl: Vec<Option<String>> = set.trials.iter().map(|t| Some(t.name.clone())).collect();
    excl.push(None);
    let fits = excl
        .into_par_iter()
        .map(|e| set.fit(e.as_deref()).map(|f| (e, f)))
        .collect::<Result<_, _>>()?;
    Ok(LooFits {
        fits,
        options: serde_json::to_value(set.options())?,
        per_trial: Vec::new(),
    })
}

/// What a run needs prepared before its trials: the tuned or leave-one-out thresholds.
enum Prepared {
    None,
    /// The learned detector's model, read once for every trial.
    Learned(Box<footmark_ins::learned::ZvModel>),
    Tuned(FscoreGammas),
    Loo(LooFits),
}

impl Prepared {
    /// The zero-velocity source of trial `name` read from `f`.
    fn source(
        &mut self,
        c: &ViconEvalConfig,
        f: &Path,
        trial: &PyshoeTrial,
    ) -> Result<(ZvSource, Option<Detector>)> {
        let det = || -> Result<Detector> {
            c.spec.detector.validate(trial.log.len())?;
            Ok(c.spec.detector)
        };
        let (name, what) = (stem(f), f.display().to_string());
        let g = match (&c.tuning, self) {
            (None, Prepared::Learned(m)) => {
                return Ok((ZvSource::Flags(m.detect(&trial.log)?), None))
            }
            (None, _) => match &c.spec.threshold {
                ThresholdSpec::StoredFlags(field) => {
                    return Ok((ZvSource::Stored(field.clone()), None))
                }
                t => threshold_of(t, trial, &det()?, &what)?,
            },
            (Some(Tuning::Loo(_)), Prepared::Loo(l)) => {
                let fit = (l.fits.iter())
                    .find(|(e, _)| e.as_deref() == Some(name.as_str()))
                    .or_else(|| l.fits.iter().find(|(e, _)| e.is_none()))
                    .map(|(_, f)| f)
                    .ok_or(StudyError::NoLooFit)?;
                let g = fit.thresholds(&trial.log, MeanFilter::default(), &what)?;
                l.per_trial.push(json!({
                    "name": name, "gamma_walk": fit.gamma_walk, "gamma_run": fit.gamma_run,
                    "trained_on": fit.trained_on.len(),
                }));
                g
            }
            (Some(Tuning::Fscore(_)), Prepared::Tuned(t)) => Threshold::Fixed(
                *t.gammas
                    .get(&name)
                    .ok_or_else(|| StudyError::NoTunedGamma { name: name.clone() })?,
            ),
            (Some(_), _) => return Err(StudyError::LooFitsMissing),
        };
        let d = det()?;
        Ok((ZvSource::Detector(d, g), Some(d)))
    }
}

/// How the flags were chosen, for the result.
fn zv_used(c: &ViconEvalConfig, prepared: Prepared, detector: Option<Detector>) -> ZvUsed {
    let mut u = ZvUsed {
        stored: None,
        detector,
        gamma: Some(json!("adaptive")),
        tuning: None,
        adaptive: None,
        threshold_source: String::new(),
        oracle: false,
    };
    match (&c.tuning, prepared) {
        (Some(Tuning::Fscore(m)), Prepared::Tuned(t)) => {
            u.gamma = Some(json!(m.name()));
            u.tuning = Some(t.summary);
            u.threshold_source = "fscore".into();
            // per trial and pooled over all trials, each trial's own truth is used
            u.oracle = *m != FscoreMode::LeaveOneOut;
        }
        (Some(Tuning::Loo(rule)), p) => {
            let (options, per_trial) = match p {
                Prepared::Loo(l) => (Some(l.options), l.per_trial),
                _ => (None, Vec::new()),
            };
            u.threshold_source = "adaptive-loo".into();
            u.adaptive = Some(json!({
                "class_gamma": rule, "options": options, "per_trial": per_trial,
            }));
        }
        (Some(Tuning::Fscore(m)), _) => {
            u.gamma = Some(json!(m.name()));
            u.threshold_source = "fscore".into();
        }
        (None, _) => match &c.spec.threshold {
            ThresholdSpec::StoredFlags(f) => {
                u.stored = Some(f.clone());
                u.detector = None;
                u.gamma = None;
                u.threshold_source = "stored flags (oracle)".into();
                u.oracle = true;
            }
            ThresholdSpec::Learned(l) => {
                u.detector = None;
                u.gamma = None;
                u.threshold_source = match &l.model {
                    Some(m) => format!("learned ({})", m.display()),
                    None => "learned (the shipped model data/zv-lstm.json)".into(),
                };
            }
            ThresholdSpec::Adaptive(a) => {
                u.threshold_source = "adaptive".into();
                u.adaptive = Some(json!({
                    "model": a.model.as_ref().map(|m| m.display().to_string()),
                    "gamma_walk": a.gamma_walk, "gamma_run": a.gamma_run,
                }));
            }
            t => {
                u.gamma = Some(gamma_name(t));
                u.threshold_source = match t {
                    ThresholdSpec::StoredGamma => "stored gamma (oracle)",
                    ThresholdSpec::Auto(_) => "auto",
                    _ => "fixed",
                }
                .into();
                u.oracle = t.is_oracle();
            }
        },
    }
    u
}

/// Runs the INS on every .mat trial of `c.dir` (sorted by name) and scores it.
pub fn evaluate(c: &ViconEvalConfig, inputs: &dyn Inputs) -> Result<ViconEvalResult> {
    let files = mat_files(&c.dir)?;
    let mut prepared = match &c.tuning {
        Some(Tuning::Loo(rule)) => Prepared::Loo(loo_fits(c, *rule, inputs)?),
        Some(Tuning::Fscore(m)) => Prepared::Tuned(fscore_gammas(
            &c.dir,
            &files,
            &DetectorOverrides::default(),
            c.spec.detector,
            *m,
            inputs,
        )?),
        None => match &c.spec.threshold {
            ThresholdSpec::Learned(l) => Prepared::Learned(Box::new(l.model()?)),
            _ => Prepared::None,
        },
    };
    let ekf = c.spec.ekf_config()?;
    let refs = reference(&c.dir)?;
    // the labelled motions, when the folder has labels.csv (recorded per trial)
    let labels_path = c.dir.join("labels.csv");
    let motions = if labels_path.is_file() {
        read_labels(&labels_path)?
    } else {
        BTreeMap::new()
    };
    let recall = StanceRecallOptions::default();
    let bar = footmark_core::progress::bar(Some(files.len()));
    let (mut trials, mut detector, mut failed) = (Vec::new(), None, Vec::new());
    for f in &files {
        let trial = inputs.read_trial(f)?; // the error names the file
                                           // a trial too short for the detector's window fails before the detector is built
        if let Some(reason) = unscorable(&trial, c.detector().as_ref()) {
            failed.push(FailedViconTrial {
                name: stem(f),
                reason,
            });
            bar.inc(1);
            continue;
        }
        let (source, d) = prepared.source(c, f, &trial).map_err(|e| match e {
            // the stored threshold's absence is about this trial's file
            StudyError::Eval(e) => StudyError::Evaluating {
                path: f.clone(),
                source: e,
            },
            e => e,
        })?;
        detector = d.or(detector);
        let evaluating = |source| StudyError::Evaluating {
            path: f.clone(),
            source,
        };
        let flags = trial_flags(&trial, &source).map_err(evaluating)?;
        let (e, al) =
            evaluate_flags_aligned(&trial, &flags, &ekf, c.spec.smoother).map_err(evaluating)?;
        let stance = stance_recall_of_log(&trial.log, &flags, &recall)
            .map_err(StudyError::mocap_truth(f.display()))?;
        let name = stem(f);
        trials.push(ViconTrial {
            pyshoe_armse_2d: refs.get(&name).copied(),
            motion: motions.get(&name).map(|m| m.short_name().to_string()),
            name,
            armse_2d: e.armse_2d,
            armse_3d: e.armse_3d,
            rmse_2d: e.rmse_2d,
            rmse_3d: e.rmse_3d,
            rmse_2d_umeyama: e.rmse_2d_umeyama,
            track: Some(vicon_track(&al)),
            stance: Some(stance),
        });
        bar.inc(1);
    }
    bar.finish_and_clear();
    if trials.is_empty() {
        return Err(StudyError::NoScorableTrials {
            dir: c.dir.clone(),
            failed: failed
                .iter()
                .map(|f| format!("{}: {}", f.name, f.reason))
                .collect::<Vec<_>>()
                .join("; "),
        });
    }
    let n = trials.len() as f64;
    let mut total = StanceRecall::default();
    for s in trials.iter().filter_map(|t| t.stance.as_ref()) {
        total.add(s);
    }
    total.missed_at_s.clear();
    let stance_recall = Some(StanceRecallTotal {
        options: recall,
        total,
        trials_with_missed: (trials.iter())
            .filter(|t| t.stance.as_ref().is_some_and(|s| s.missed > 0))
            .count(),
    });
    let mean = |g: fn(&ViconTrial) -> f64| trials.iter().map(g).sum::<f64>() / n;
    // only when the reference lists exactly the folder's scored trials (not a larger set)
    let pyshoe_mean_armse_2d = (refs.len() == trials.len()
        && trials.iter().all(|t| t.pyshoe_armse_2d.is_some()))
    .then(|| trials.iter().filter_map(|t| t.pyshoe_armse_2d).sum::<f64>() / n);
    Ok(ViconEvalResult {
        format: ViconEvalResult::FORMAT.into(),
        version: ViconEvalResult::VERSION,
        dir: c.dir.display().to_string(),
        zero_velocity: zv_used(c, prepared, detector),
        ekf,
        smoother: c.spec.smoother,
        spec: c.tuning.is_none().then(|| c.spec.clone()),
        mean_armse_2d: mean(|e| e.armse_2d),
        mean_armse_3d: mean(|e| e.armse_3d),
        mean_rmse_2d: mean(|e| e.rmse_2d),
        mean_rmse_3d: mean(|e| e.rmse_3d),
        mean_rmse_2d_umeyama: mean(|e| e.rmse_2d_umeyama),
        pyshoe_mean_armse_2d,
        by_day: by_day(&trials),
        trials,
        failed,
        stance_recall,
    })
}

impl ViconEvalResult {
    /// The per-trial table `footmark vicon-eval` prints: ARMSE 2D/3D, RMSE 2D and pyshoe's
    /// own 2D ARMSE \[m\] per trial, then its stance recall (truth stances, missed, split,
    /// false stances), the means (the stance counts: totals), the same per recording day,
    /// then the failed trials (no trailing newline).
    pub fn table_text(&self) -> String {
        let mut t = vec![format!(
            "{:<24} {:>9} {:>9} {:>9} {:>9} {:>8} {:>6} {:>6} {:>6}",
            "trial",
            "armse2d",
            "armse3d",
            "rmse2d",
            "pyshoe2d",
            "stances",
            "missed",
            "split",
            "false"
        )];
        let counts = |s: Option<&StanceRecall>| match s {
            Some(s) => format!(
                "{:>8} {:>6} {:>6} {:>6}",
                s.stances, s.missed, s.split, s.false_stances
            ),
            None => String::new(),
        };
        for x in &self.trials {
            let p = (x.pyshoe_armse_2d)
                .map(|v| format!("{v:.3}"))
                .unwrap_or_default();
            t.push(format!(
                "{:<24} {:>9.4} {:>9.4} {:>9.4} {p:>9} {}",
                x.name,
                x.armse_2d,
                x.armse_3d,
                x.rmse_2d,
                counts(x.stance.as_ref())
            ));
        }
        t.push(format!(
            "{:<24} {:>9.4} {:>9.4} {:>9.4} {:>9} {}",
            "mean",
            self.mean_armse_2d,
            self.mean_armse_3d,
            self.mean_rmse_2d,
            (self.pyshoe_mean_armse_2d)
                .map(|v| format!("{v:.4}"))
                .unwrap_or_default(),
            counts(self.stance_recall.as_ref().map(|s| &s.total))
        ));
        for d in &self.by_day {
            t.push(format!(
                "{:<24} {:>9.4} {:>9.4} {:>9.4} {:>9} {}",
                format!("{} ({})", d.day, d.trials),
                d.mean_armse_2d,
                d.mean_armse_3d,
                d.mean_rmse_2d,
                (d.pyshoe_mean_armse_2d)
                    .map(|v| format!("{v:.4}"))
                    .unwrap_or_default(),
                counts(Some(&d.stance))
            ));
        }
        for f in &self.failed {
            t.push(format!("{:<24} FAILED: {}", f.name, f.reason));
        }
        t.join("\n")
    }
}

/// A threshold as `vicon-eval --gamma` spells it: one of the specification's, or one
/// tuned over the folder.
#[derive(Debug, Clone, PartialEq)]
pub enum GammaArg {
    /// A number, `auto` or `stored`.
    Spec(ThresholdSpec),
    /// `fscore`, `fscore-global`, `fscore-loo`.
    Tuned(FscoreMode),
}

impl GammaArg {
    /// Parses `stored`, `auto`, `fscore`, `fscore-global`, `fscore-loo` or a positive number.
    pub fn parse(s: &str) -> std::result::Result<Self, String> {
        match s {
            "fscore" => Ok(Self::Tuned(FscoreMode::PerTrial)),
            "fscore-global" => Ok(Self::Tuned(FscoreMode::Global)),
            "fscore-loo" => Ok(Self::Tuned(FscoreMode::LeaveOneOut)),
            _ => match ThresholdSpec::parse(s) {
                Ok(
                    t @ (ThresholdSpec::Fixed(_)
                    | ThresholdSpec::Auto(_)
                    | ThresholdSpec::StoredGamma),
                ) => Ok(Self::Spec(t)),
                _ => Err(format!(
                    "'{s}': expected a positive number, stored, auto, fscore, fscore-global or fscore-loo"
                )),
            },
        }
    }
}

impl Format for ViconEvalResult {
    const FORMAT: &'static str = "footmark-vicon-eval";
    /// 2: per trial the aligned tracks ([`ViconTrial::track`]); 3: the stance recall
    /// ([`ViconTrial::stance`], [`ViconEvalResult::stance_recall`]) and the per-day
    /// summaries ([`ViconEvalResult::by_day`]); version 1 and 2 files (without them) are
    /// read too.
    const VERSION: u32 = 3;
}

/// The report track of a trial aligned as pyshoe aligns it (estimate and truth in
/// pyshoe's output frame, [`footmark_ins::eval::Aligned`]), in footmark's z-up frame
/// (y mirrored back).
pub fn vicon_track(al: &footmark_ins::eval::Aligned) -> footmark_benchmark::track::DenseTrack {
    let z_up = |p: &[nalgebra::Vector3<f64>]| -> Vec<nalgebra::Vector3<f64>> {
        p.iter()
            .map(|p| nalgebra::Vector3::new(p.x, -p.y, p.z))
            .collect()
    };
    footmark_benchmark::track::DenseTrack::new(&z_up(&al.estimate), &z_up(&al.truth))
}
