//! Running a campaign: every INS variant on every trial, in parallel (rayon), with a
//! progress bar on stderr (hidden when stderr is not a terminal); then trigger clock
//! estimation, frame alignment, scoring and the tables.

use crate::campaign::{
    Campaign, GroundTruth, InsSpec, Layout, Motion, ThresholdSpec, TrajectoryClock, TrialSpec,
    Variant, VariantSource,
};
use crate::error::BenchError;
use crate::external::{estimate_offset, read_external};
use crate::footprints::{
    read_footprints, score_footprints, stances, Footprint, FootprintScore, Stance,
};
use crate::loops::{
    find_loop_window, score_window, table2_alignment, table2_metric, LoopScore, LoopWindow,
    PercentOf, STAND_STILL_RULE,
};
use crate::score::{score_trajectory, TrialScore, Visit};
use crate::tables::{Table2, Table2Block, Table2Metric, Table2Row};
use crate::triggers::{
    check_count, estimate_clock, read_triggers, route_distances, ClockMode, ClockModel, PathLength,
};
use crate::{FrameAlignment, PlanarTransform};
use footmark_classify::Model;
use footmark_core::{ImuLog, Trajectory};
use footmark_ins::adaptive::{auto_rate_hz, AutoThreshold};
use footmark_ins::adaptive::{AdaptiveSchedule, AdaptiveThreshold, MeanFilter};
use footmark_ins::detect::{decide, Detector, Threshold};
use footmark_io::{finding_text, read_imu_checked, read_pyshoe_mat_checked, CsvOptions};
use nalgebra::Vector3;
use rayon::prelude::*;
use std::collections::BTreeMap;
use std::path::Path;

/// Options of [`run_campaign`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunOptions {
    /// Show a progress bar on stderr (it stays hidden anyway when stderr is no terminal).
    pub progress: bool,
    /// Keep the aligned horizontal track of every variant (decimated to `track_hz`).
    pub tracks: bool,
    /// Rate of the kept tracks \[Hz\].
    pub track_hz: f64,
    /// Treat plausibility warnings about a trial's IMU data (likely unit mistakes, see
    /// [`footmark_core::ImuLog::plausibility`]) as errors.
    pub strict: bool,
}

impl Default for RunOptions {
    fn default() -> Self {
        Self {
            progress: true,
            tracks: true,
            track_hz: 5.0,
            strict: false,
        }
    }
}

/// One variant on one trial.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct VariantResult {
    /// Variant name.
    pub variant: String,
    /// Scores, one per frame alignment of the campaign (same order), when it ran.
    pub scores: Vec<TrialScore>,
    /// Share of samples flagged zero-velocity (footmark's INS variants; None for external
    /// trajectories).
    pub zero_velocity_share: Option<f64>,
    /// Why the variant could not be scored, when it could not.
    pub error: Option<String>,
    /// Aligned (first alignment) horizontal positions \[m\], map frame, decimated; for loop
    /// trials the trajectory's own frame translated to start at the origin.
    pub track_xy: Vec<[f64; 2]>,
    /// Loop-closure scores (loop ground truth).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub loop_score: Option<LoopScore>,
    /// The clock offset \[s\] added to an external trajectory's times (given or estimated).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub clock_offset_s: Option<f64>,
    /// Footprint scores (footprint ground truth), one per frame alignment of the campaign.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub footprint_scores: Vec<FootprintScore>,
}

/// One trial's results.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TrialResult {
    /// Trial id.
    pub id: String,
    /// Subject id.
    pub subject: String,
    /// Motion.
    pub motion: Motion,
    /// Samples and duration \[s\].
    pub samples: usize,
    /// Duration \[s\].
    pub duration_s: f64,
    /// The trigger clock model used (identity for the same clock).
    pub clock: ClockModel,
    /// How the clock was obtained.
    pub clock_mode: ClockMode,
    /// The marker visits on the IMU clock.
    pub visits: Vec<Visit>,
    /// SVM accuracy \[%\] of the filtered walk/run output against the trial's true motion
    /// per marker segment (between the first and last visit), when a model was given.
    pub svm_accuracy: Option<f64>,
    /// Per variant, in campaign order.
    pub variants: Vec<VariantResult>,
    /// Plausibility warnings about the trial's IMU file (each names the file and the
    /// sample), absent when there are none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
    /// The start and end of a loop trial (loop ground truth).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub loop_window: Option<LoopWindow>,
    /// Why the trial could not be scored at all (e.g. a loop or end-point trial without
    /// a leading or trailing stand-still), when it could not: its variants then carry the
    /// same reason and it counts in no table.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// The trial's footprints (footprint ground truth; results.json version 3), also when
    /// no variant could be scored at them.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub footprints: Vec<Footprint>,
}

/// Mean loop-closure scores of one variant over the loop trials of one subject and motion.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LoopSummaryRow {
    /// Motion.
    pub motion: Motion,
    /// Subject id, or `all` for the mean over subjects' trials.
    pub subject: String,
    /// Variant name.
    pub variant: String,
    /// Trials scored.
    pub trials: usize,
    /// Mean loop-closure error \[m\] (horizontal).
    pub loop_closure_m: f64,
    /// Mean loop-closure error \[%\] of the route length, or of the estimated path length
    /// when a trial gives no route length (see `percent_of`).
    pub loop_closure_pct: f64,
    /// `route_length` when every trial gave its route length, else
    /// `estimated_path_length` (some or all percentages are of the estimate).
    pub percent_of: PercentOf,
    /// Mean estimated path length \[m\].
    pub estimated_path_length_m: f64,
    /// Mean estimated path length minus route length \[m\], over the trials with a route
    /// length.
    pub path_length_error_m: Option<f64>,
    /// Mean end-point error \[m\], over the end-point trials giving their end offset.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_error_m: Option<f64>,
    /// Mean lower bound of the end-point error \[m\] (`| |p_end - p_start| - d |`), over
    /// the end-point trials.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_error_lower_bound_m: Option<f64>,
}

/// Mean scores of one variant over the trials of one subject and motion.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SummaryRow {
    /// Motion.
    pub motion: Motion,
    /// Subject id, or `all` for the mean over subjects.
    pub subject: String,
    /// Variant name.
    pub variant: String,
    /// Frame alignment.
    pub alignment: FrameAlignment,
    /// Trials scored.
    pub trials: usize,
    /// Mean furthest-point 2D error \[m\].
    pub furthest_point_error_m: f64,
    /// Mean RMSE over the markers \[m\].
    pub rmse_m: f64,
    /// Mean loop closure \[m\].
    pub loop_closure_m: f64,
    /// Mean loop closure [% of path length].
    pub loop_closure_pct: f64,
}

/// What the campaign shows, measured from its Table II (first alignment): the columns of
/// footmark's INS with the subjects' gamma_walk, gamma_run and the adaptive threshold
/// (the first variant of each threshold rule in manifest order; by default the variants
/// `gamma_walk`, `gamma_run`, `gamma_adapt`).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Findings {
    /// Mean furthest-point error \[m\] on run/walk: (gamma_walk, gamma_run, gamma_adapt).
    pub run_walk_m: [Option<f64>; 3],
    /// gamma_adapt's mean is below both fixed thresholds' on run/walk trials.
    pub adaptive_beats_fixed_on_run_walk: bool,
    /// Mean furthest-point error \[m\] on running: (gamma_walk, gamma_run).
    pub running_m: [Option<f64>; 2],
    /// gamma_walk fails on running: its mean error is at least 3 times gamma_run's.
    pub walk_threshold_fails_on_running: bool,
}

impl Findings {
    /// `adaptive_beats_fixed_on_run_walk`, or `None` when it was not measured (a mean of
    /// the three run/walk columns is missing: no trial, or no such variant); the flag is
    /// then `false`, which is no finding.
    pub fn adaptive_beats(&self) -> Option<bool> {
        self.run_walk_m
            .iter()
            .all(Option::is_some)
            .then_some(self.adaptive_beats_fixed_on_run_walk)
    }

    /// `walk_threshold_fails_on_running`, or `None` when it was not measured (see
    /// [`Findings::adaptive_beats`]).
    pub fn walk_fails(&self) -> Option<bool> {
        self.running_m
            .iter()
            .all(Option::is_some)
            .then_some(self.walk_threshold_fails_on_running)
    }
}

/// A finding as text: `true`, `false`, or `not measured (WHY)`.
pub fn verdict_text(f: Option<bool>, why: &str) -> String {
    match f {
        Some(b) => b.to_string(),
        None => format!("not measured ({why})"),
    }
}

fn results_format() -> String {
    <crate::run::CampaignResult as footmark_core::format::Format>::FORMAT.to_string()
}

/// The result of a campaign (serde; results.json, format `footmark-bench-results`).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CampaignResult {
    /// `footmark-bench-results`.
    #[serde(default = "results_format")]
    pub format: String,
    /// `4`.
    #[serde(default)]
    pub version: u32,
    /// Campaign name.
    pub name: String,
    /// Manifest file.
    pub manifest: String,
    /// Variants run.
    pub variants: Vec<Variant>,
    /// Frame alignments scored (the first is the headline, used by `table2`).
    pub alignments: Vec<FrameAlignment>,
    /// Table II with the first alignment.
    pub table2: Table2,
    /// Table II with every alignment (same order as `alignments`).
    pub table2_by_alignment: Vec<Table2>,
    /// Per subject and motion (and `all`), every variant and alignment.
    pub summary: Vec<SummaryRow>,
    /// What the results show.
    pub findings: Findings,
    /// Per trial.
    pub trials: Vec<TrialResult>,
    /// Per subject and motion (and `all`), every variant: loop-closure scores (loop
    /// campaigns; `summary` is then empty).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub loop_summary: Vec<LoopSummaryRow>,
}

/// Loaded inputs of one trial.
struct Loaded {
    log: ImuLog,
    /// Plausibility warnings about the IMU file, as one-line messages.
    warnings: Vec<String>,
    presses: Vec<f64>,
    /// Visited marker ids and positions (map frame).
    visited: Vec<(u32, Vector3<f64>)>,
    /// The footprints (footprint ground truth).
    footprints: Vec<Footprint>,
}

/// Per-trial data shared by its variants.
struct Prepared {
    loaded: Loaded,
    /// Statistic per detector (each distinct detector of the variants once).
    statistics: Vec<(Detector, Vec<f64>)>,
    schedule: Option<AdaptiveSchedule>,
    /// Start and end of a loop trial.
    loop_window: Option<LoopWindow>,
    /// Why the trial cannot be scored (no stand-still at the start or end).
    failed: Option<String>,
    /// Footprint trials: the stances of the campaign's detector with the subject's
    /// gamma_walk (the stances external trajectories are scored in).
    stances: Vec<Stance>,
}

/// A variant's trajectory on one trial.
struct Run {
    traj: Trajectory,
    /// Share of zero-velocity samples (footmark's INS).
    share: Option<f64>,
    /// Offset added to an external trajectory's clock \[s\].
    offset_s: Option<f64>,
    /// Stances of footmark's INS (its zero-velocity runs, IMU clock).
    stances: Option<Vec<Stance>>,
}

/// The statistic of `d` among a trial's statistics.
fn statistic_of<'a>(stats: &'a [(Detector, Vec<f64>)], d: &Detector) -> Option<&'a [f64]> {
    stats
        .iter()
        .find(|(x, _)| x == d)
        .map(|(_, s)| s.as_slice())
}

/// Reads a trial's IMU file and marker visits (presses on the trigger clock).
fn load_trial(c: &Campaign, t: &TrialSpec, strict: bool) -> Result<Loaded, BenchError> {
    let text = |f: Vec<footmark_core::imu::Finding>| -> Vec<String> {
        f.iter().map(|f| finding_text(&t.imu, f)).collect()
    };
    let csv = CsvOptions {
        rate_hz: t.rate_hz,
        ..CsvOptions::default()
    };
    match t.layout {
        Layout::Footmark if t.ground_truth != GroundTruth::Markers => {
            let (log, findings) = read_imu_checked(&t.imu, &csv, strict)
                .map_err(|e| BenchError::Input(format!("{e} (trial '{}')", t.id)))?;
            let footprints = match &t.footprints {
                Some(f) => read_footprints(f)
                    .map_err(|e| BenchError::Input(format!("{e} (trial '{}')", t.id)))?,
                None => Vec::new(),
            };
            Ok(Loaded {
                log,
                warnings: text(findings),
                presses: Vec::new(),
                visited: Vec::new(),
                footprints,
            })
        }
        Layout::Footmark => {
            let (log, findings) = read_imu_checked(&t.imu, &csv, strict)
                .map_err(|e| BenchError::Input(format!("{e} (trial '{}')", t.id)))?;
            let trig = t
                .triggers
                .as_deref()
                .ok_or_else(|| BenchError::Input(format!("trial '{}': no trigger file", t.id)))?;
            let presses = read_triggers(trig)?;
            check_count(&presses, t.visits.len()).map_err(|e| {
                BenchError::Input(format!("trial '{}' ({}): {e}", t.id, trig.display()))
            })?;
            let mut visited = Vec::with_capacity(t.visits.len());
            for &id in &t.visits {
                let p = c
                    .markers
                    .get(&id)
                    .ok_or_else(|| BenchError::UnknownMarker {
                        id,
                        known: crate::campaign::known(&c.markers),
                    })?;
                visited.push((id, *p));
            }
            Ok(Loaded {
                log,
                warnings: text(findings),
                presses,
                visited,
                footprints: Vec::new(),
            })
        }
        Layout::PyshoeHallway => {
            let (tr, findings) = read_pyshoe_mat_checked(&t.imu, strict)
                .map_err(|e| BenchError::Input(format!("{e} (trial '{}')", t.id)))?;
            let (idx, gt) = tr.sparse_truth.ok_or_else(|| {
                BenchError::Input(format!(
                    "trial '{}': {}: the pyshoe hallway layout needs `gt` and `gt_idx`",
                    t.id,
                    t.imu.display()
                ))
            })?;
            let (visited, presses) = pyshoe_visits(&tr.log, &idx, &gt);
            if visited.len() < 2 {
                return Err(BenchError::Input(format!(
                    "trial '{}': {}: needs at least 2 ground-truth markers, found {}",
                    t.id,
                    t.imu.display(),
                    visited.len()
                )));
            }
            Ok(Loaded {
                log: tr.log,
                warnings: text(findings),
                presses,
                visited,
                footprints: Vec::new(),
            })
        }
    }
}

/// Marker visits of pyshoe's hallway layout: marker `k` is the ground-truth row `k`; rows
/// within 1 cm of an earlier one are the same marker (a revisit) and share its id, ids
/// numbered 1, 2, ... in order of first appearance. Times are `ts[gt_idx[k]]`.
pub fn pyshoe_visits(
    log: &ImuLog,
    idx: &[usize],
    gt: &[Vector3<f64>],
) -> (Vec<(u32, Vector3<f64>)>, Vec<f64>) {
    let mut ids: Vec<Vector3<f64>> = Vec::new();
    let mut visited = Vec::new();
    let mut times = Vec::new();
    for (&i, p) in idx.iter().zip(gt) {
        let id = match ids.iter().position(|q| (q - p).norm() < 0.01) {
            Some(k) => k,
            None => {
                ids.push(*p);
                ids.len() - 1
            }
        };
        visited.push((id as u32 + 1, *p));
        times.push(log.t()[i]);
    }
    (visited, times)
}

fn prepare(
    c: &Campaign,
    t: &TrialSpec,
    models: &BTreeMap<String, Model>,
    strict: bool,
) -> Result<Prepared, BenchError> {
    let loaded = load_trial(c, t, strict)?;
    let mut detectors: Vec<(Detector, &str)> = c
        .variants
        .iter()
        .filter_map(|v| v.spec().map(|s| (s.detector, v.name.as_str())))
        .collect();
    if t.ground_truth != GroundTruth::Markers {
        detectors.push((c.detector, "(stance detection)"));
    }
    let mut statistics: Vec<(Detector, Vec<f64>)> = Vec::new();
    for (d, name) in detectors {
        if statistic_of(&statistics, &d).is_none() {
            let s = d.statistic(&loaded.log).map_err(|e| BenchError::Ins {
                trial: t.id.clone(),
                variant: name.to_string(),
                msg: e.to_string(),
            })?;
            statistics.push((d, s));
        }
    }
    let campaign_stat = statistic_of(&statistics, &c.detector).unwrap_or(&[]);
    let (loop_window, failed) = if t.ground_truth.stand_still() {
        // no guessed threshold: the automatic one, from the recording itself
        let stat = campaign_stat;
        let tt = loaded.log.t();
        let found = AutoThreshold::default()
            .thresholds(stat, auto_rate_hz(tt))
            .map_err(|e| e.to_string())
            .and_then(|thr| find_loop_window(tt, stat, &thr, STAND_STILL_RULE));
        match found {
            Ok(w) => (Some(w), None),
            Err(e) => (None, Some(format!("{}: {e}", t.imu.display()))),
        }
    } else {
        (None, None)
    };
    let stances = if t.ground_truth == GroundTruth::Footprints {
        let stat = campaign_stat;
        let g = Threshold::Fixed(c.subjects[&t.subject].gamma_walk);
        let zv = decide(stat, &g).map_err(|e| BenchError::Ins {
            trial: t.id.clone(),
            variant: "(stance detection)".into(),
            msg: e.to_string(),
        })?;
        stances(loaded.log.t(), &zv)
    } else {
        Vec::new()
    };
    let schedule = schedule(c, t, &loaded, models)?;
    Ok(Prepared {
        loaded,
        statistics,
        schedule,
        loop_window,
        failed,
        stances,
    })
}

/// The adaptive threshold schedule of a trial, when a variant needs it or the subject has
/// a classifier (for the SVM accuracy).
fn schedule(
    c: &Campaign,
    t: &TrialSpec,
    loaded: &Loaded,
    models: &BTreeMap<String, Model>,
) -> Result<Option<AdaptiveSchedule>, BenchError> {
    let adapt = c
        .variants
        .iter()
        .any(|v| v.gamma().is_some_and(ThresholdSpec::is_subject_adaptive));
    let needs_schedule = adapt || models.contains_key(&t.subject);
    Ok(match (needs_schedule, models.get(&t.subject)) {
        (true, Some(model)) => {
            let sub = &c.subjects[&t.subject];
            let walk_class = ["walk", "walking"]
                .iter()
                .find(|n| model.class_index(n).is_some())
                .unwrap_or(&"walk")
                .to_string();
            let p = AdaptiveThreshold {
                gamma_walk: sub.gamma_walk,
                gamma_run: sub.gamma_run,
                filter: MeanFilter::default(),
                hop: (model.features.window.k / 5).max(1),
                walk_class,
            };
            Some(
                AdaptiveSchedule::compute(model, &loaded.log, &p, &t.id)
                    .map_err(|e| BenchError::Input(format!("trial '{}': classifier: {e}", t.id)))?,
            )
        }
        (true, None) if adapt => {
            return Err(BenchError::Input(format!(
                "trial '{}': subject '{}' has no classifier model for gamma_adapt",
                t.id, t.subject
            )))
        }
        _ => None,
    })
}

/// The trajectory of one variant on one prepared trial: footmark's INS, or the external
/// file (its clock offset applied when given; estimated ones come later).
fn run_variant(c: &Campaign, t: &TrialSpec, p: &Prepared, v: &Variant) -> Result<Run, BenchError> {
    if let Some(why) = &p.failed {
        return Err(BenchError::Input(why.clone()));
    }
    match &v.source {
        VariantSource::Ins(spec) => run_ins(c, t, p, &v.name, spec),
        VariantSource::External(e) => Ok(Run {
            traj: read_external(e, &t.id)?,
            share: None,
            offset_s: Some(e.clock_offset_s),
            stances: None,
        }),
    }
}

/// Zero-velocity flags and trajectory of footmark's INS on one prepared trial: the
/// detector's statistic, the variant's threshold, then [`InsSpec::trajectory`] (the same
/// filter and smoother as `footmark ins`).
fn run_ins(
    c: &Campaign,
    t: &TrialSpec,
    p: &Prepared,
    name: &str,
    spec: &InsSpec,
) -> Result<Run, BenchError> {
    let err = |msg: String| BenchError::Ins {
        trial: t.id.clone(),
        variant: name.to_string(),
        msg,
    };
    let sub = &c.subjects[&t.subject];
    if let ThresholdSpec::Learned(l) = &spec.threshold {
        // the learned detector: flags from its model, no statistic or threshold
        let zv =
            (l.model().and_then(|m| m.detect(&p.loaded.log))).map_err(|e| err(e.to_string()))?;
        return ins_run_of(t, p, spec, zv).map_err(err);
    }
    let stat = statistic_of(&p.statistics, &spec.detector)
        .ok_or_else(|| err("detector statistic missing".into()))?;
    let gamma = match &spec.threshold {
        ThresholdSpec::SubjectWalk => Threshold::Fixed(sub.gamma_walk),
        ThresholdSpec::SubjectRun => Threshold::Fixed(sub.gamma_run),
        ThresholdSpec::Fixed(g) => Threshold::Fixed(*g),
        ThresholdSpec::Auto(a) => Threshold::PerSample(
            a.thresholds(stat, auto_rate_hz(p.loaded.log.t()))
                .map_err(|e| err(e.to_string()))?,
        ),
        ThresholdSpec::Oracle => {
            if t.ground_truth != GroundTruth::Markers && t.motion == Motion::RunWalk {
                return Err(err(format!(
                    "gamma \"oracle\" needs marker segments: a run/walk {} trial has none",
                    match t.ground_truth {
                        GroundTruth::Footprints => "footprint",
                        _ => "loop",
                    }
                )));
            }
            if t.layout != Layout::PyshoeHallway && t.clock != ClockMode::Same {
                return Err(err(
                    "gamma \"oracle\" needs the triggers on the IMU clock (clock = \"same\")"
                        .into(),
                ));
            }
            Threshold::PerSample(oracle_gamma(
                p.loaded.log.t(),
                &p.loaded.presses,
                t.motion,
                sub.gamma_walk,
                sub.gamma_run,
            ))
        }
        t if t.is_subject_adaptive() => match &p.schedule {
            Some(s) => Threshold::PerSample(s.gamma.clone()),
            None => return Err(err("no adaptive schedule (no classifier model)".into())),
        },
        other => {
            return Err(err(format!(
                "threshold {} is not a campaign variant's",
                serde_json::to_string(other).unwrap_or_default()
            )))
        }
    };
    let zv = decide(stat, &gamma).map_err(|e| err(e.to_string()))?;
    ins_run_of(t, p, spec, zv).map_err(err)
}

/// The run of `spec`'s filter and smoother over the flags `zv` of one prepared trial.
fn ins_run_of(t: &TrialSpec, p: &Prepared, spec: &InsSpec, zv: Vec<bool>) -> Result<Run, String> {
    let share = zv.iter().filter(|&&z| z).count() as f64 / zv.len().max(1) as f64;
    let traj = spec
        .trajectory(&p.loaded.log, &zv)
        .map_err(|e| e.to_string())?;
    let stances =
        (t.ground_truth == GroundTruth::Footprints).then(|| stances(p.loaded.log.t(), &zv));
    Ok(Run {
        traj,
        share: Some(share),
        offset_s: None,
        stances,
    })
}

/// Puts the external trajectories with `clock = "estimate-offset"` on the IMU clock: the
/// offset that best matches their speed profile to the clock reference variant's.
fn estimate_external_clocks(c: &Campaign, t: &TrialSpec, runs: &mut [Result<Run, BenchError>]) {
    let Some(j) = c.variants.iter().position(|v| v.name == c.clock_reference) else {
        return;
    };
    for (k, v) in c.variants.iter().enumerate() {
        let estimate = v.external().map(|e| e.clock) == Some(TrajectoryClock::EstimateOffset);
        if !estimate || runs[k].is_err() {
            continue;
        }
        let found = match &runs[j] {
            Ok(r) => runs[k]
                .as_ref()
                .map_err(|_| String::new())
                .and_then(|x| estimate_offset(&r.traj, &x.traj)),
            Err(e) => Err(format!("the clock reference variant failed: {e}")),
        };
        runs[k] = match (
            std::mem::replace(&mut runs[k], Err(BenchError::Input(String::new()))),
            found,
        ) {
            (Ok(mut run), Ok(off)) => {
                run.traj.t.iter_mut().for_each(|x| *x += off);
                run.offset_s = Some(off);
                Ok(run)
            }
            (_, Err(e)) => Err(BenchError::Ins {
                trial: t.id.clone(),
                variant: v.name.clone(),
                msg: format!("estimating the trajectory's clock offset: {e}"),
            }),
            (Err(e), _) => Err(e),
        };
    }
}

/// Every trial's motion is a Table II trial kind ([`Motion::TRIALS`]): the gaits the
/// simulator knows (jogging, ...) have no walk/run truth per marker segment.
fn check_trial_motions(c: &Campaign) -> Result<(), BenchError> {
    for (i, t) in c.trials.iter().enumerate() {
        t.motion
            .expect_one_of(&Motion::TRIALS, "a Table II trial")
            .map_err(|e| BenchError::Field {
                path: c.path.clone(),
                field: format!("trials[{i}] ('{}').motion", t.id),
                msg: e.to_string(),
            })?;
    }
    Ok(())
}

/// Per-sample threshold from the true motion of the marker segment each time stamp `t`
/// \[s\] falls in (segments start at the trigger `presses` \[s\], same clock; before the first
/// press the first segment, after the last the last one).
fn oracle_gamma(t: &[f64], presses: &[f64], motion: Motion, walk: f64, run: f64) -> Vec<f64> {
    t.iter()
        .map(|&ti| match motion.class_at(presses, ti) {
            Some(1) => run,
            _ => walk,
        })
        .collect()
}

/// SVM accuracy \[%\]: the filtered run flag of each sample between the first and last
/// visit against the true class of its marker segment.
fn svm_accuracy(
    log: &ImuLog,
    visits_t: &[f64],
    motion: Motion,
    schedule: &AdaptiveSchedule,
) -> Option<f64> {
    let segs = visits_t.len().checked_sub(1).filter(|&s| s > 0)?;
    let (mut right, mut total) = (0usize, 0usize);
    for (i, &ti) in log.t().iter().enumerate() {
        if ti < visits_t[0] || ti >= visits_t[segs] {
            continue;
        }
        let truth = motion.class_at(visits_t, ti) == Some(1);
        total += 1;
        if schedule.sample_run.get(i) == Some(&truth) {
            right += 1;
        }
    }
    (total > 0).then(|| 100.0 * right as f64 / total as f64)
}

fn progress_bar(n: usize, show: bool) -> indicatif::ProgressBar {
    let pb = footmark_core::progress::with_template(
        footmark_core::progress::bar_if(show, Some(n)),
        "{prefix} [{bar:40}] {pos}/{len} {msg} ({elapsed})",
    );
    pb.set_prefix("bench");
    pb
}

/// Runs every variant on every trial of the manifest at `manifest` and scores them.
pub fn run_campaign(manifest: &Path, opts: &RunOptions) -> Result<CampaignResult, BenchError> {
    let c = Campaign::load(manifest)?;
    run_loaded(&c, opts)
}

/// The subjects' classifier models by subject id.
fn load_models(c: &Campaign) -> Result<BTreeMap<String, Model>, BenchError> {
    let mut models = BTreeMap::new();
    for s in c.subjects.values() {
        if let Some(m) = &s.model {
            let model = Model::load(m)
                .map_err(|e| BenchError::Input(format!("{e} (model of subject '{}')", s.id)))?;
            models.insert(s.id.clone(), model);
        }
    }
    Ok(models)
}

/// The whole trajectory (IMU clock, navigation frame, before any alignment) of the
/// variant named `variant` on the trial `trial`, as the campaign runs it: for an INS
/// variant the same states `footmark ins` writes with the same specification.
pub fn variant_trajectory(
    c: &Campaign,
    trial: &str,
    variant: &str,
    strict: bool,
) -> Result<Trajectory, BenchError> {
    let t = (c.trials.iter().find(|t| t.id == trial))
        .ok_or_else(|| BenchError::Input(format!("no trial '{trial}'")))?;
    let v = (c.variants.iter().find(|v| v.name == variant))
        .ok_or_else(|| BenchError::Input(format!("no variant '{variant}'")))?;
    let p = prepare(c, t, &load_models(c)?, strict)?;
    Ok(run_variant(c, t, &p, v)?.traj)
}

/// [`run_campaign`] on an already loaded campaign.
pub fn run_loaded(c: &Campaign, opts: &RunOptions) -> Result<CampaignResult, BenchError> {
    check_trial_motions(c)?;
    let models = load_models(c)?;
    let jobs = c.trials.len() * (c.variants.len() + 1);
    let pb = progress_bar(jobs, opts.progress);
    pb.set_message("reading and classifying");
    let prepared: Vec<Prepared> = c
        .trials
        .par_iter()
        .map(|t| {
            let r = prepare(c, t, &models, opts.strict);
            pb.inc(1);
            r
        })
        .collect::<Result<_, _>>()?;
    pb.set_message("navigating");
    let pairs: Vec<(usize, usize)> = (0..c.trials.len())
        .flat_map(|i| (0..c.variants.len()).map(move |j| (i, j)))
        .collect();
    let runs: Vec<Result<Run, BenchError>> = pairs
        .par_iter()
        .map(|&(i, j)| {
            let r = run_variant(c, &c.trials[i], &prepared[i], &c.variants[j]);
            pb.inc(1);
            r
        })
        .collect();
    pb.finish_and_clear();
    let mut runs = runs.into_iter();
    let mut trials = Vec::with_capacity(c.trials.len());
    for (i, t) in c.trials.iter().enumerate() {
        let mut per: Vec<Result<Run, BenchError>> = runs.by_ref().take(c.variants.len()).collect();
        estimate_external_clocks(c, t, &mut per);
        trials.push(score_trial(c, t, &prepared[i], per, opts)?);
    }
    let loops = c.ground_truth().stand_still();
    let feet = c.ground_truth() == GroundTruth::Footprints;
    // a trial that could not be scored at all counts in no table
    let scored: Vec<TrialResult> = trials
        .iter()
        .filter(|t| t.error.is_none())
        .cloned()
        .collect();
    let table2_by_alignment: Vec<Table2> = if loops {
        vec![table2(c, &scored, None)]
    } else if feet {
        (0..c.alignments.len())
            .map(|a| footprint_table2(c, &scored, a))
            .collect()
    } else {
        (0..c.alignments.len())
            .map(|a| table2(c, &scored, Some(a)))
            .collect()
    };
    let table2 = table2_by_alignment[0].clone();
    let findings = findings(c, &table2);
    Ok(CampaignResult {
        format: <crate::run::CampaignResult as footmark_core::format::Format>::FORMAT.to_string(),
        version: <crate::run::CampaignResult as footmark_core::format::Format>::VERSION,
        name: c.name.clone(),
        manifest: c.path.display().to_string(),
        variants: c.variants.clone(),
        alignments: if loops {
            Vec::new()
        } else {
            c.alignments.clone()
        },
        summary: summary(c, &trials),
        loop_summary: loop_summary(c, &trials),
        table2,
        table2_by_alignment,
        findings,
        trials,
    })
}

/// Every visit must fall inside the IMU recording (on the IMU clock): a press after the
/// recording ends (or before it starts) would be scored at the frozen first or last
/// position. Tolerance: one second beyond either end (clock-fit residuals).
fn check_visits_in_recording(
    t: &TrialSpec,
    imu_t: &[f64],
    visits: &[Visit],
) -> Result<(), BenchError> {
    let (Some(&t0), Some(&t1)) = (imu_t.first(), imu_t.last()) else {
        return Ok(());
    };
    const SLACK_S: f64 = 1.0;
    let outside: Vec<String> = visits
        .iter()
        .enumerate()
        .filter(|(_, v)| !(v.t_s >= t0 - SLACK_S && v.t_s <= t1 + SLACK_S))
        .map(|(k, v)| format!("press {} (marker {}) at {:.2} s", k + 1, v.marker, v.t_s))
        .collect();
    if outside.is_empty() {
        return Ok(());
    }
    Err(BenchError::Alignment(format!(
        "trial '{}': {}: the IMU recording covers {t0:.2}-{t1:.2} s but {} of {} trigger \
         presses fall outside it ({}); the IMU file ends early or the trigger file belongs \
         to another recording",
        t.id,
        t.imu.display(),
        outside.len(),
        visits.len(),
        outside.join(", ")
    )))
}

fn score_trial(
    c: &Campaign,
    t: &TrialSpec,
    p: &Prepared,
    runs: Vec<Result<Run, BenchError>>,
    opts: &RunOptions,
) -> Result<TrialResult, BenchError> {
    let loaded = &p.loaded;
    if let Some(why) = &p.failed {
        return Ok(failed_trial(c, t, loaded, why));
    }
    let (clock, mode, visits) = match p.loop_window {
        Some(_) => (ClockModel::identity(), ClockMode::Same, Vec::new()),
        None if t.ground_truth == GroundTruth::Footprints => {
            (ClockModel::identity(), ClockMode::Same, Vec::new())
        }
        None => marker_visits(c, t, loaded, &runs)?,
    };
    let step = ((loaded.log.rate_hz() / opts.track_hz).round() as usize).max(1);
    let svm = svm_window(t, &visits, p.loop_window.as_ref(), &loaded.footprints).and_then(|w| {
        p.schedule
            .as_ref()
            .and_then(|s| svm_accuracy(&loaded.log, &w, t.motion, s))
    });
    let visited_p: Vec<Vector3<f64>> = loaded.visited.iter().map(|v| v.1).collect();
    let path_length = route_distances(&visited_p, c.route.as_deref())
        .last()
        .copied()
        .unwrap_or(0.0);
    let scoring = Scoring {
        c,
        t,
        loop_window: p.loop_window.as_ref(),
        visits: &visits,
        path_length,
        step,
        tracks: opts.tracks,
        footprints: &loaded.footprints,
        stances: &p.stances,
    };
    let variants = c
        .variants
        .iter()
        .zip(runs)
        .map(|(v, r)| scoring.variant_result(v, r))
        .collect();
    Ok(TrialResult {
        id: t.id.clone(),
        subject: t.subject.clone(),
        motion: t.motion,
        samples: loaded.log.len(),
        duration_s: loaded.log.duration_s(),
        clock,
        clock_mode: mode,
        visits,
        svm_accuracy: svm,
        variants,
        warnings: loaded.warnings.clone(),
        loop_window: p.loop_window,
        error: None,
        footprints: loaded.footprints.clone(),
    })
}

/// A trial that cannot be scored (`why`): every variant carries the reason.
fn failed_trial(c: &Campaign, t: &TrialSpec, loaded: &Loaded, why: &str) -> TrialResult {
    let variants = c
        .variants
        .iter()
        .map(|v| VariantResult {
            variant: v.name.clone(),
            scores: Vec::new(),
            zero_velocity_share: None,
            error: Some(why.to_string()),
            track_xy: Vec::new(),
            loop_score: None,
            clock_offset_s: None,
            footprint_scores: Vec::new(),
        })
        .collect();
    TrialResult {
        id: t.id.clone(),
        subject: t.subject.clone(),
        motion: t.motion,
        samples: loaded.log.len(),
        duration_s: loaded.log.duration_s(),
        clock: ClockModel::identity(),
        clock_mode: ClockMode::Same,
        visits: Vec::new(),
        svm_accuracy: None,
        variants,
        warnings: loaded.warnings.clone(),
        loop_window: None,
        error: Some(why.to_string()),
        footprints: loaded.footprints.clone(),
    }
}

/// What every variant of one trial is scored with.
struct Scoring<'a> {
    c: &'a Campaign,
    t: &'a TrialSpec,
    loop_window: Option<&'a LoopWindow>,
    visits: &'a [Visit],
    /// Route length between the first and last visit \[m\].
    path_length: f64,
    /// Decimation of the kept tracks \[samples\].
    step: usize,
    tracks: bool,
    /// The footprints (footprint ground truth).
    footprints: &'a [Footprint],
    /// The stances external trajectories are scored in (footprint ground truth).
    stances: &'a [Stance],
}

impl Scoring<'_> {
    /// Scores one variant's run (or reports why it has none).
    fn variant_result(&self, v: &Variant, r: Result<Run, BenchError>) -> VariantResult {
        let mut vr = VariantResult {
            variant: v.name.clone(),
            scores: Vec::new(),
            zero_velocity_share: None,
            error: None,
            track_xy: Vec::new(),
            loop_score: None,
            clock_offset_s: None,
            footprint_scores: Vec::new(),
        };
        let run = match r {
            Ok(run) => run,
            Err(e) => {
                vr.error = Some(e.to_string());
                return vr;
            }
        };
        vr.zero_velocity_share = run.share;
        vr.clock_offset_s = run.offset_s;
        let external = v.external().map(|e| e.path_for(&self.t.id));
        let scored = match self.loop_window {
            Some(w) => score_loop_variant(&run.traj, w, self.t, external.as_deref()),
            None if self.t.ground_truth == GroundTruth::Footprints => {
                match score_footprint_variant(
                    self.c,
                    self.t,
                    &run.traj,
                    run.stances.as_deref().unwrap_or(self.stances),
                    self.footprints,
                    external.as_deref(),
                ) {
                    Ok((f, tf)) => {
                        vr.footprint_scores = f;
                        Ok((Vec::new(), None, tf))
                    }
                    Err(e) => Err(e),
                }
            }
            None => score_marker_variant(
                self.c,
                &run.traj,
                self.visits,
                self.path_length,
                external.as_deref(),
            ),
        };
        match scored {
            Err(e) => vr.error = Some(e),
            Ok((scores, loop_score, tf)) => {
                if self.tracks {
                    vr.track_xy = run
                        .traj
                        .states
                        .iter()
                        .step_by(self.step)
                        .map(|s| {
                            let q = tf.apply(&s.p);
                            [q.x, q.y]
                        })
                        .collect();
                }
                vr.scores = scores;
                vr.loop_score = loop_score;
            }
        }
        vr
    }
}

/// The span the SVM accuracy is measured on: the marker visits, or for pure loop trials
/// the loop window (a run/walk loop trial has no segments to compare with).
fn svm_window(
    t: &TrialSpec,
    visits: &[Visit],
    w: Option<&LoopWindow>,
    fps: &[Footprint],
) -> Option<Vec<f64>> {
    if t.ground_truth == GroundTruth::Footprints {
        return match (t.motion, fps.first(), fps.last()) {
            (Motion::RunWalk, _, _) => None,
            (_, Some(a), Some(b)) => Some(vec![a.t_s, b.t_s]),
            _ => None,
        };
    }
    match w {
        None => Some(visits.iter().map(|v| v.t_s).collect()),
        Some(_) if t.motion == Motion::RunWalk => None,
        Some(w) => Some(vec![w.t_start_s, w.t_end_s]),
    }
}

/// The trigger clock (estimated from the clock reference variant unless the same) and
/// the marker visits on the IMU clock.
fn marker_visits(
    c: &Campaign,
    t: &TrialSpec,
    loaded: &Loaded,
    runs: &[Result<Run, BenchError>],
) -> Result<(ClockModel, ClockMode, Vec<Visit>), BenchError> {
    let visited_p: Vec<Vector3<f64>> = loaded.visited.iter().map(|v| v.1).collect();
    let route_m = route_distances(&visited_p, c.route.as_deref());
    let mode = if t.layout == Layout::PyshoeHallway {
        ClockMode::Same
    } else {
        t.clock
    };
    let clock = if mode == ClockMode::Same {
        ClockModel::identity()
    } else {
        let j = c
            .variants
            .iter()
            .position(|v| v.name == c.clock_reference)
            .unwrap_or(0);
        let traj = match &runs[j] {
            Ok(r) => &r.traj,
            Err(e) => {
                return Err(BenchError::Alignment(format!(
                    "trial '{}': the clock reference variant failed: {e}",
                    t.id
                )))
            }
        };
        let path = PathLength::new(&traj.t, &traj.positions());
        estimate_clock(&loaded.presses, &route_m, &path, mode)
            .map_err(|e| BenchError::Alignment(format!("trial '{}': {e}", t.id)))?
    };
    let visits: Vec<Visit> = loaded
        .visited
        .iter()
        .zip(&loaded.presses)
        .map(|(&(marker, p_map), &tp)| Visit {
            marker,
            t_s: clock.apply(tp),
            p_map,
        })
        .collect();
    check_visits_in_recording(t, loaded.log.t(), &visits)?;
    Ok((clock, mode, visits))
}

/// Scores and the transform of the kept track.
type Scored = (Vec<TrialScore>, Option<LoopScore>, PlanarTransform);

/// An external trajectory must cover the scored times (one second of slack, as the IMU
/// recording): outside, its positions would be frozen at an end.
fn check_covers(traj: &Trajectory, times: &[f64], file: Option<&Path>) -> Result<(), String> {
    let (Some(file), Some(&t0), Some(&t1)) = (file, traj.t.first(), traj.t.last()) else {
        return Ok(());
    };
    const SLACK_S: f64 = 1.0;
    match times.iter().find(|&&x| !(x >= t0 - SLACK_S && x <= t1 + SLACK_S)) {
        Some(x) => Err(format!(
            "{}: the trajectory covers {t0:.2}-{t1:.2} s (IMU clock) but a scored time is {x:.2} s;              check the variant's clock and clock_offset_s",
            file.display()
        )),
        None => Ok(()),
    }
}

fn score_marker_variant(
    c: &Campaign,
    traj: &Trajectory,
    visits: &[Visit],
    path_length: f64,
    external: Option<&Path>,
) -> Result<Scored, String> {
    let times: Vec<f64> = visits.iter().map(|v| v.t_s).collect();
    check_covers(traj, &times, external)?;
    let mut scores = Vec::new();
    for &a in &c.alignments {
        scores.push(score_trajectory(traj, visits, a, path_length).map_err(|e| e.to_string())?);
    }
    let tf = scores[0].transform;
    Ok((scores, None, tf))
}

/// Scores a trajectory at the footprints with every alignment of the campaign; the
/// transform of the kept track is the first alignment's.
fn score_footprint_variant(
    c: &Campaign,
    t: &TrialSpec,
    traj: &Trajectory,
    stances: &[Stance],
    fps: &[Footprint],
    external: Option<&Path>,
) -> Result<(Vec<FootprintScore>, PlanarTransform), String> {
    let times: Vec<f64> = fps.iter().map(|f| f.t_s).collect();
    check_covers(traj, &times, external)?;
    let k = t
        .align_footprint
        .unwrap_or(crate::footprints::DEFAULT_ALIGN_FOOTPRINT);
    let mut out = Vec::new();
    for &a in &c.alignments {
        out.push(score_footprints(traj, stances, fps, a, k)?);
    }
    let tf = out[0].transform;
    Ok((out, tf))
}

fn score_loop_variant(
    traj: &Trajectory,
    w: &LoopWindow,
    t: &TrialSpec,
    external: Option<&Path>,
) -> Result<Scored, String> {
    check_covers(traj, &[w.t_start_s, w.t_end_s], external)?;
    let s = score_window(traj, w, t)?;
    if !s.loop_closure_m.is_finite() {
        return Err("the position at the start or end is not finite (the filter diverged)".into());
    }
    let tf = PlanarTransform {
        yaw_rad: 0.0,
        translation_m: -s.p_start.xy(),
    };
    Ok((Vec::new(), Some(s), tf))
}

fn mean(v: &[f64]) -> Option<f64> {
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

/// Table II for alignment number `a` of the campaign (furthest-point errors), or with
/// `None` the loop-closure errors of a loop campaign: one column per variant of the
/// campaign, in manifest order.
fn table2(c: &Campaign, trials: &[TrialResult], a: Option<usize>) -> Table2 {
    let loop_metric = table2_metric(&c.trials);
    let value = |v: &VariantResult| match a {
        Some(a) => v.scores.get(a).map(|s| s.furthest_point_error_m),
        None => v
            .loop_score
            .as_ref()
            .and_then(|s| s.table2_value(loop_metric)),
    };
    let [walking, running, run_walk] = table2_blocks(c, trials, value);
    Table2 {
        alignment: match a {
            Some(a) => c.alignments[a].label().to_string(),
            None => table2_alignment(loop_metric).to_string(),
        },
        metric: match a {
            Some(_) => Table2Metric::FurthestPoint,
            None => loop_metric,
        },
        variants: c.variants.iter().map(|v| v.name.clone()).collect(),
        walking,
        running,
        run_walk,
    }
}

/// Table II's walking, running and run/walk blocks: per subject, the mean over its trials
/// of `value` of each variant (one column per variant, in manifest order) and of the SVM
/// accuracy.
fn table2_blocks(
    c: &Campaign,
    trials: &[TrialResult],
    value: impl Fn(&VariantResult) -> Option<f64>,
) -> [Table2Block; 3] {
    let n = c.variants.len();
    let block = |m: Motion| {
        let mut rows = Vec::new();
        for s in c.subjects.keys() {
            let ts: Vec<&TrialResult> = trials
                .iter()
                .filter(|t| t.motion == m && &t.subject == s)
                .collect();
            if ts.is_empty() {
                continue;
            }
            let err = |j: usize| -> Option<f64> {
                let v: Vec<f64> = ts
                    .iter()
                    .filter_map(|t| t.variants.get(j).and_then(&value))
                    .collect();
                mean(&v)
            };
            let acc: Vec<f64> = ts.iter().filter_map(|t| t.svm_accuracy).collect();
            rows.push(Table2Row {
                subject: s.clone(),
                trials: ts.len(),
                svm_accuracy: mean(&acc),
                errors_m: (0..n).map(err).collect(),
            });
        }
        Table2Block::from_rows(rows, n)
    };
    [
        block(Motion::Walking),
        block(Motion::Running),
        block(Motion::RunWalk),
    ]
}

/// Table II of a footprint campaign with alignment number `a`: the mean over trials of
/// each trial's mean footprint error.
fn footprint_table2(c: &Campaign, trials: &[TrialResult], a: usize) -> Table2 {
    let [walking, running, run_walk] = table2_blocks(c, trials, |v: &VariantResult| {
        v.footprint_scores.get(a).map(|s| s.mean_error_m)
    });
    let k = c
        .trials
        .first()
        .and_then(|t| t.align_footprint)
        .unwrap_or(crate::footprints::DEFAULT_ALIGN_FOOTPRINT);
    let same_k = c.trials.iter().all(|t| t.align_footprint == Some(k));
    let label = crate::footprints::alignment_label(c.alignments[a], k);
    Table2 {
        alignment: if same_k || c.alignments[a] != FrameAlignment::Causal {
            label
        } else {
            "causal (footprint 0 on the first position, heading to each trial's align_footprint)"
                .into()
        },
        metric: Table2Metric::FootprintMean,
        variants: c.variants.iter().map(|v| v.name.clone()).collect(),
        walking,
        running,
        run_walk,
    }
}

/// Loop-closure means per motion, subject (and `all`) and variant.
fn loop_summary(c: &Campaign, trials: &[TrialResult]) -> Vec<LoopSummaryRow> {
    let mut out = Vec::new();
    for m in [Motion::Walking, Motion::Running, Motion::RunWalk] {
        let mut subjects: Vec<Option<&String>> = c.subjects.keys().map(Some).collect();
        subjects.push(None);
        for s in subjects {
            for (j, v) in c.variants.iter().enumerate() {
                let sc: Vec<&LoopScore> = trials
                    .iter()
                    .filter(|t| t.motion == m && s.is_none_or(|s| &t.subject == s))
                    .filter_map(|t| t.variants[j].loop_score.as_ref())
                    .collect();
                if sc.is_empty() {
                    continue;
                }
                let f = |g: &dyn Fn(&LoopScore) -> f64| {
                    mean(&sc.iter().map(|x| g(x)).collect::<Vec<_>>()).unwrap_or(f64::NAN)
                };
                let errs: Vec<f64> = sc.iter().filter_map(|x| x.path_length_error_m).collect();
                let ends: Vec<_> = sc.iter().filter_map(|x| x.end_point.as_ref()).collect();
                let end_m: Vec<f64> = ends.iter().filter_map(|e| e.end_error_m).collect();
                let end_lb: Vec<f64> = ends.iter().map(|e| e.end_error_lower_bound_m).collect();
                out.push(LoopSummaryRow {
                    motion: m,
                    subject: s.cloned().unwrap_or_else(|| "all".into()),
                    variant: v.name.clone(),
                    trials: sc.len(),
                    loop_closure_m: f(&|x| x.loop_closure_m),
                    loop_closure_pct: f(&|x| x.loop_closure_pct),
                    percent_of: if sc.iter().all(|x| x.percent_of == PercentOf::RouteLength) {
                        PercentOf::RouteLength
                    } else {
                        PercentOf::EstimatedPathLength
                    },
                    estimated_path_length_m: f(&|x| x.estimated_path_length_m),
                    path_length_error_m: mean(&errs),
                    end_error_m: mean(&end_m),
                    end_error_lower_bound_m: mean(&end_lb),
                });
            }
        }
    }
    out
}

fn summary(c: &Campaign, trials: &[TrialResult]) -> Vec<SummaryRow> {
    let mut out = Vec::new();
    for m in [Motion::Walking, Motion::Running, Motion::RunWalk] {
        let mut subjects: Vec<Option<&String>> = c.subjects.keys().map(Some).collect();
        subjects.push(None);
        for s in subjects {
            for (j, v) in c.variants.iter().enumerate() {
                for (a, al) in c.alignments.iter().enumerate() {
                    let sc: Vec<&TrialScore> = trials
                        .iter()
                        .filter(|t| t.motion == m && s.is_none_or(|s| &t.subject == s))
                        .filter_map(|t| t.variants[j].scores.get(a))
                        .collect();
                    if sc.is_empty() {
                        continue;
                    }
                    let f = |g: &dyn Fn(&TrialScore) -> f64| {
                        mean(&sc.iter().map(|x| g(x)).collect::<Vec<_>>()).unwrap_or(f64::NAN)
                    };
                    out.push(SummaryRow {
                        motion: m,
                        subject: s.cloned().unwrap_or_else(|| "all".into()),
                        variant: v.name.clone(),
                        alignment: *al,
                        trials: sc.len(),
                        furthest_point_error_m: f(&|x| x.furthest_point_error_m),
                        rmse_m: f(&|x| x.rmse_m),
                        loop_closure_m: f(&|x| x.loop_closure_m),
                        loop_closure_pct: f(&|x| x.loop_closure_pct),
                    });
                }
            }
        }
    }
    out
}

/// The findings from Table II's columns of footmark's INS with the subjects' walking,
/// running and adaptive thresholds (the first variant of each threshold rule, in manifest
/// order; the default variants `gamma_walk`, `gamma_run`, `gamma_adapt`).
fn findings(c: &Campaign, t: &Table2) -> Findings {
    let col = |g: &str| {
        let g = ThresholdSpec::parse(g).ok();
        let j = c.variants.iter().position(|v| v.gamma() == g.as_ref());
        move |b: &Table2Block| j.and_then(|j| b.errors_m.get(j).copied().flatten())
    };
    let (walk, run, adapt) = (col("walk"), col("run"), col("adapt"));
    let rw = [walk(&t.run_walk), run(&t.run_walk), adapt(&t.run_walk)];
    let beats = match rw {
        [Some(w), Some(r), Some(a)] => a < w && a < r,
        _ => false,
    };
    let run = [walk(&t.running), run(&t.running)];
    let fails = match run {
        [Some(w), Some(r)] => w >= 3.0 * r,
        _ => false,
    };
    Findings {
        run_walk_m: rw,
        adaptive_beats_fixed_on_run_walk: beats,
        running_m: run,
        walk_threshold_fails_on_running: fails,
    }
}

/// Writes `results.json`, `table2.{csv,md,tex}` (first alignment),
/// `table2-<alignment>.{csv,md,tex}` for the others and `trials.csv` (one row per trial,
/// variant and alignment) into `dir` (created), atomically.
pub fn write_results(r: &CampaignResult, dir: &Path) -> Result<(), BenchError> {
    std::fs::create_dir_all(dir).map_err(|e| BenchError::write(dir, e))?;
    let put = |name: &str, bytes: &[u8]| -> Result<(), BenchError> {
        let p = dir.join(name);
        footmark_core::atomic::write_atomic(&p, |w| w.write_all(bytes))
            .map_err(|e| BenchError::write(&p, e))
    };
    let json = serde_json::to_vec_pretty(r).map_err(|e| BenchError::Input(e.to_string()))?;
    put("results.json", &json)?;
    for (i, t) in r.table2_by_alignment.iter().enumerate() {
        let stem = match (i, r.alignments.get(i)) {
            (0, _) | (_, None) => "table2".to_string(),
            (_, Some(a)) => format!("table2-{}", alignment_key(*a)),
        };
        put(&format!("{stem}.csv"), t.to_csv().as_bytes())?;
        put(&format!("{stem}.md"), t.to_markdown().as_bytes())?;
        put(&format!("{stem}.tex"), t.to_latex().as_bytes())?;
    }
    if r.table2.metric == Table2Metric::FootprintMean {
        put("trials.csv", footprint_trials_csv(r).as_bytes())?;
        put("footprints.csv", footprints_csv(r).as_bytes())?;
    } else {
        put("trials.csv", trials_csv(r).as_bytes())?;
    }
    if r.table2.metric != Table2Metric::FurthestPoint
        || r.trials.iter().any(|t| t.loop_window.is_some())
    {
        put("loops.csv", loops_csv(r).as_bytes())?;
    }
    Ok(())
}

/// `causal` or `umeyama-2d`, the manifest's spelling.
fn alignment_key(a: FrameAlignment) -> &'static str {
    match a {
        FrameAlignment::Causal => "causal",
        FrameAlignment::Umeyama2d => "umeyama-2d",
    }
}

fn opt6(v: Option<f64>) -> String {
    v.map(|x| format!("{x:.6}")).unwrap_or_default()
}

fn csv_text(s: &str) -> String {
    format!("\"{}\"", s.replace('"', "\"\""))
}

/// One row per trial, variant and alignment (loop trials: one per variant, no alignment).
fn trials_csv(r: &CampaignResult) -> String {
    let mut csv = String::from(
        "trial,subject,motion,variant,alignment,svm_accuracy_pct,furthest_point_error_m,rmse_m,loop_closure_m,loop_closure_pct,zero_velocity_share,error\n",
    );
    for t in &r.trials {
        for v in &t.variants {
            let acc = t
                .svm_accuracy
                .map(|a| format!("{a:.4}"))
                .unwrap_or_default();
            let head = format!("{},{},{},{}", t.id, t.subject, t.motion.name(), v.variant);
            let zv = opt6(v.zero_velocity_share);
            if v.loop_score.as_ref().is_some_and(|l| l.end_point.is_some()) {
                // an end-point trial has no loop closure: its scores are in loops.csv
                csv.push_str(&format!("{head},,{acc},,,,,{zv},\n"));
            } else if let Some(l) = &v.loop_score {
                csv.push_str(&format!(
                    "{head},,{acc},,,{:.6},{:.6},{zv},\n",
                    l.loop_closure_m, l.loop_closure_pct
                ));
            } else if v.scores.is_empty() {
                let e = csv_text(&v.error.clone().unwrap_or_default());
                csv.push_str(&format!("{head},,{acc},,,,,{zv},{e}\n"));
            }
            for s in &v.scores {
                csv.push_str(&format!(
                    "{head},{},{acc},{:.6},{:.6},{:.6},{:.6},{zv},\n",
                    alignment_key(s.alignment),
                    s.furthest_point_error_m,
                    s.rmse_m,
                    s.loop_closure_m,
                    s.loop_closure_pct,
                ));
            }
        }
    }
    csv
}

/// The columns footprint campaigns add to trials.csv (before `error`).
pub const FOOTPRINT_TRIALS_COLUMNS: &str = "footprint_mean_m,footprint_rmse_m,footprint_max_m,footprint_final_m,distance_walked_m,footprint_final_pct,footprints,footprints_in_no_stance,extra_stances,";

/// Footprint campaigns: trials.csv with one row per trial, variant and alignment, the
/// columns of [`trials_csv`] (marker scores empty) and [`FOOTPRINT_TRIALS_COLUMNS`].
fn footprint_trials_csv(r: &CampaignResult) -> String {
    let mut csv = format!(
        "trial,subject,motion,variant,alignment,svm_accuracy_pct,furthest_point_error_m,rmse_m,loop_closure_m,loop_closure_pct,zero_velocity_share,{FOOTPRINT_TRIALS_COLUMNS}error\n"
    );
    for t in &r.trials {
        for v in &t.variants {
            let acc = t
                .svm_accuracy
                .map(|a| format!("{a:.4}"))
                .unwrap_or_default();
            let head = format!("{},{},{},{}", t.id, t.subject, t.motion.name(), v.variant);
            let zv = opt6(v.zero_velocity_share);
            if v.footprint_scores.is_empty() {
                let e = csv_text(&v.error.clone().unwrap_or_default());
                csv.push_str(&format!("{head},,{acc},,,,,{zv},,,,,,,,,,{e}\n"));
            }
            for s in &v.footprint_scores {
                csv.push_str(&format!(
                    "{head},{},{acc},,,,,{zv},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{},{},{},\n",
                    alignment_key(s.alignment),
                    s.mean_error_m,
                    s.rmse_m,
                    s.max_error_m,
                    s.final_error_m,
                    s.distance_walked_m,
                    s.final_error_pct,
                    s.footprints.len(),
                    s.missed_footprints,
                    s.extra_stances,
                ));
            }
        }
    }
    csv
}

/// Footprint campaigns: one row per trial, variant, alignment and footprint.
fn footprints_csv(r: &CampaignResult) -> String {
    let mut csv = String::from(
        "trial,variant,alignment,footprint,t_s,x_m,y_m,ins_x_m,ins_y_m,error_m,distance_m,in_stance\n",
    );
    for t in &r.trials {
        for v in &t.variants {
            for s in &v.footprint_scores {
                for f in &s.footprints {
                    csv.push_str(&format!(
                        "{},{},{},{},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{}\n",
                        t.id,
                        v.variant,
                        alignment_key(s.alignment),
                        f.index,
                        f.t_s,
                        f.p_truth.x,
                        f.p_truth.y,
                        f.p_ins.x,
                        f.p_ins.y,
                        f.error_m,
                        f.distance_m,
                        f.in_stance
                    ));
                }
            }
        }
    }
    csv
}

/// Loop trials: one row per trial and variant with the window and every loop score
/// (end-point campaigns: and the end-point scores, before `error`).
fn loops_csv(r: &CampaignResult) -> String {
    let ends = matches!(
        r.table2.metric,
        Table2Metric::EndPoint | Table2Metric::EndDistance
    );
    let mut csv = String::from(
        "trial,subject,motion,variant,t_start_s,t_end_s,loop_closure_m,loop_closure_3d_m,loop_closure_pct,percent_of,estimated_path_length_m,route_length_m,path_length_error_m,",
    );
    if ends {
        csv.push_str(crate::loops::END_POINT_CSV_HEADER);
    }
    csv.push_str("error\n");
    for t in &r.trials {
        for v in &t.variants {
            let head = format!(
                "{},{},{},{},{},{}",
                t.id,
                t.subject,
                t.motion.name(),
                v.variant,
                opt6(t.loop_window.map(|w| w.t_start_s)),
                opt6(t.loop_window.map(|w| w.t_end_s))
            );
            match &v.loop_score {
                Some(l) => {
                    csv.push_str(&format!(
                        "{head},{:.6},{:.6},{:.6},{},{:.6},{},{},",
                        l.loop_closure_m,
                        l.loop_closure_3d_m,
                        l.loop_closure_pct,
                        match l.percent_of {
                            PercentOf::RouteLength => "route_length",
                            PercentOf::EstimatedPathLength => "estimated_path_length",
                        },
                        l.estimated_path_length_m,
                        opt6(l.route_length_m),
                        opt6(l.path_length_error_m)
                    ));
                    if ends {
                        csv.push_str(&crate::loops::end_point_csv(l.end_point.as_ref()));
                    }
                    csv.push('\n');
                }
                None => {
                    let blank = if ends {
                        crate::loops::END_POINT_CSV_BLANK
                    } else {
                        ""
                    };
                    csv.push_str(&format!(
                        "{head},,,,,,,,{blank}{}\n",
                        csv_text(&v.error.clone().unwrap_or_default())
                    ));
                }
            }
        }
    }
    csv
}

/// The format tag of [`CampaignResult`] files (`format`, `version`).
impl footmark_core::format::Format for CampaignResult {
    const FORMAT: &'static str = "footmark-bench-results";
    const VERSION: u32 = 4;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A finding computed from no data is "not measured", never `false`.
    #[test]
    fn findings_without_data_are_not_measured() {
        let none = Findings {
            run_walk_m: [Some(1.0), None, Some(0.5)],
            adaptive_beats_fixed_on_run_walk: false,
            running_m: [None, None],
            walk_threshold_fails_on_running: false,
        };
        assert_eq!(none.adaptive_beats(), None);
        assert_eq!(none.walk_fails(), None);
        assert_eq!(
            verdict_text(none.adaptive_beats(), "no data"),
            "not measured (no data)"
        );
        let some = Findings {
            run_walk_m: [Some(1.0), Some(2.0), Some(0.5)],
            adaptive_beats_fixed_on_run_walk: true,
            running_m: [Some(3.0), Some(1.0)],
            walk_threshold_fails_on_running: true,
        };
        assert_eq!(some.adaptive_beats(), Some(true));
        assert_eq!(verdict_text(some.walk_fails(), "no data"), "true");
    }
}
