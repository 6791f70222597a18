//! The report's figures and findings of a benchmark campaign: a `bench` results.json
//! ([`CampaignResult`], every ground truth) as the data the report draws
//! ([`CampaignFigures`]): aligned tracks, the truth points, each scored point with its
//! truth and the distance travelled to it, closures, per-trial scores, and the findings
//! stated in words from the rows.

use crate::vicon::ViconEvalResult;
use footmark_benchmark::loops::PercentOf;
use footmark_benchmark::run::{CampaignResult, TrialResult, VariantResult};
use footmark_benchmark::single::ScoreReport;
use footmark_benchmark::track::DenseTrack;
use footmark_benchmark::Table2Metric;
use footmark_reports::campaign::{CampaignFigures, ScoredPoint, StudyTrial, TrialVariant};

/// The report data of campaign result `r`.
pub fn campaign_figures(r: &CampaignResult) -> CampaignFigures {
    let metric = r.table2.metric;
    let (ground_truth, distance_label) = match metric {
        Table2Metric::FurthestPoint => {
            ("markers", "route distance between the visited markers [m]")
        }
        Table2Metric::LoopClosure => ("loop", "estimated path length [m]"),
        Table2Metric::EndPoint | Table2Metric::EndDistance => {
            ("end-point", "estimated path length [m]")
        }
        Table2Metric::FootprintMean => ("footprints", "distance walked along the footprints [m]"),
    };
    let trials = r.trials.iter().map(|t| trial(t, metric)).collect();
    CampaignFigures {
        name: r.name.clone(),
        ground_truth: ground_truth.into(),
        distance_label: distance_label.into(),
        variants: r.variants.iter().map(|v| v.name.clone()).collect(),
        trials,
        findings: findings(r),
        absent: Vec::new(),
    }
}

fn xy(p: &nalgebra::Vector3<f64>) -> [f64; 2] {
    [p.x, p.y]
}

fn trial(t: &TrialResult, metric: Table2Metric) -> StudyTrial {
    let (truth, truth_label) = match metric {
        Table2Metric::FurthestPoint => {
            let mut pts: Vec<[f64; 2]> = Vec::new();
            for v in &t.visits {
                let p = xy(&v.p_map);
                if !pts.contains(&p) {
                    pts.push(p);
                }
            }
            (pts, "surveyed markers")
        }
        Table2Metric::FootprintMean => (
            t.footprints.iter().map(|f| xy(&f.p)).collect(),
            "footprints",
        ),
        Table2Metric::LoopClosure => (vec![[0.0, 0.0]], "start (= end)"),
        Table2Metric::EndPoint | Table2Metric::EndDistance => {
            let end = t.variants.iter().find_map(|v| {
                v.loop_score
                    .as_ref()
                    .and_then(|l| l.end_point.as_ref())
                    .and_then(|e| e.end_offset_m)
            });
            let mut pts = vec![[0.0, 0.0]];
            pts.extend(end);
            (pts, "start and end point")
        }
    };
    StudyTrial {
        id: t.id.clone(),
        motion: t.motion.name().to_string(),
        truth,
        truth_label: truth_label.into(),
        truth_track: Vec::new(),
        variants: t.variants.iter().map(|v| variant(t, v, metric)).collect(),
        error: t.error.clone(),
    }
}

fn variant(t: &TrialResult, v: &VariantResult, metric: Table2Metric) -> TrialVariant {
    let mut out = TrialVariant {
        variant: v.variant.clone(),
        track_xy: v.track_xy.clone(),
        points: Vec::new(),
        closure_m: None,
        closure_pct: None,
        scores: Vec::new(),
        error: v.error.clone(),
    };
    match metric {
        Table2Metric::FurthestPoint => {
            if let Some(s) = v.scores.first() {
                let mut d = 0.0;
                for (k, e) in s.visits.iter().enumerate() {
                    let truth = t.visits.get(k).map(|x| x.p_map).unwrap_or(e.p_ins);
                    if k > 0 {
                        if let Some(prev) = t.visits.get(k - 1) {
                            d += (truth.xy() - prev.p_map.xy()).norm();
                        }
                    }
                    out.points.push(ScoredPoint {
                        estimate: xy(&e.p_ins),
                        truth: xy(&truth),
                        error_m: e.error_m,
                        distance_m: d,
                    });
                }
                out.closure_m = Some(s.loop_closure_m);
                out.closure_pct = s.loop_closure_pct.is_finite().then_some(s.loop_closure_pct);
                out.scores = vec![
                    ("furthest-point error [m]".into(), s.furthest_point_error_m),
                    ("RMSE [m]".into(), s.rmse_m),
                    ("mean [m]".into(), s.mean_error_m),
                    ("max [m]".into(), s.max_error_m),
                    ("loop closure [m]".into(), s.loop_closure_m),
                ];
            }
        }
        Table2Metric::FootprintMean => {
            if let Some(s) = v.footprint_scores.first() {
                out.points = s
                    .footprints
                    .iter()
                    .map(|f| ScoredPoint {
                        estimate: xy(&f.p_ins),
                        truth: xy(&f.p_truth),
                        error_m: f.error_m,
                        distance_m: f.distance_m,
                    })
                    .collect();
                out.scores = vec![
                    ("mean [m]".into(), s.mean_error_m),
                    ("RMSE [m]".into(), s.rmse_m),
                    ("max [m]".into(), s.max_error_m),
                    ("final [m]".into(), s.final_error_m),
                    ("final [% of distance]".into(), s.final_error_pct),
                    ("footprints".into(), s.footprints.len() as f64),
                    ("in no stance".into(), s.missed_footprints as f64),
                    ("extra stances".into(), s.extra_stances as f64),
                ];
            }
        }
        Table2Metric::LoopClosure => {
            if let Some(l) = &v.loop_score {
                let d = l.p_end.xy() - l.p_start.xy();
                out.points.push(ScoredPoint {
                    estimate: [d.x, d.y],
                    truth: [0.0, 0.0],
                    error_m: l.loop_closure_m,
                    distance_m: l.estimated_path_length_m,
                });
                out.closure_m = Some(l.loop_closure_m);
                out.closure_pct =
                    (l.percent_of == PercentOf::RouteLength).then_some(l.loop_closure_pct);
                out.scores = vec![
                    ("loop closure [m]".into(), l.loop_closure_m),
                    ("loop closure 3D [m]".into(), l.loop_closure_3d_m),
                    ("loop closure [%]".into(), l.loop_closure_pct),
                    ("path length [m]".into(), l.estimated_path_length_m),
                ];
            }
        }
        Table2Metric::EndPoint | Table2Metric::EndDistance => {
            if let Some((l, e)) = v
                .loop_score
                .as_ref()
                .and_then(|l| l.end_point.as_ref().map(|e| (l, e)))
            {
                let by_route = l.percent_of == PercentOf::RouteLength;
                match (
                    e.end_offset_m,
                    e.estimated_offset_m,
                    e.initial_heading_rad,
                    e.end_error_m,
                ) {
                    (Some(r), Some(est), Some(psi), Some(err)) => {
                        // the track in the start's frame, as the end point is given
                        let (c, s) = (psi.cos(), psi.sin());
                        out.track_xy = v
                            .track_xy
                            .iter()
                            .map(|p| [c * p[0] + s * p[1], -s * p[0] + c * p[1]])
                            .collect();
                        out.points.push(ScoredPoint {
                            estimate: est,
                            truth: r,
                            error_m: err,
                            distance_m: l.estimated_path_length_m,
                        });
                        out.closure_m = Some(err);
                        out.closure_pct = by_route.then_some(e.end_error_pct).flatten();
                    }
                    _ => {
                        out.closure_m = Some(e.end_error_lower_bound_m);
                        out.closure_pct = by_route.then_some(e.end_error_lower_bound_pct);
                    }
                }
                out.scores = vec![
                    (
                        "end-point error [m]".into(),
                        e.end_error_m.unwrap_or(f64::NAN),
                    ),
                    ("lower bound [m]".into(), e.end_error_lower_bound_m),
                    ("path length [m]".into(), l.estimated_path_length_m),
                ];
            }
        }
    }
    out
}

/// The findings in words: per motion of Table II, the best variant and its margin over
/// the next; how many trials and variants failed and why; for footprints, the stance
/// recall.
pub fn findings(r: &CampaignResult) -> Vec<String> {
    let t = &r.table2;
    let what = t.metric.caption();
    let mut out = Vec::new();
    for (m, b) in t.blocks() {
        let mut cols: Vec<(usize, f64)> = b
            .errors_m
            .iter()
            .enumerate()
            .filter_map(|(j, e)| e.filter(|x| x.is_finite()).map(|e| (j, e)))
            .collect();
        if cols.is_empty() {
            continue;
        }
        cols.sort_by(|a, b| a.1.total_cmp(&b.1));
        let n: usize = b.per_subject.iter().map(|s| s.trials).sum();
        let motion = match m.name() {
            "run_walk" => "run/walk",
            other => other,
        };
        let (j, best) = cols[0];
        let s = match cols.get(1) {
            Some(&(k, next)) => format!(
                "{motion} ({n} trials): {} has the lowest mean {what}, {best:.3} m, {:.3} m ({:.0} %) below {} ({next:.3} m).",
                t.variants[j],
                next - best,
                if next > 0.0 { 100.0 * (next - best) / next } else { 0.0 },
                t.variants[k]
            ),
            None => format!(
                "{motion} ({n} trials): {} has a mean {what} of {best:.3} m.",
                t.variants[j]
            ),
        };
        out.push(s);
    }
    let failed_trials: Vec<&TrialResult> = r.trials.iter().filter(|t| t.error.is_some()).collect();
    let mut reasons: Vec<String> = Vec::new();
    for t in &failed_trials {
        reasons.push(format!("{}: {}", t.id, t.error.clone().unwrap_or_default()));
    }
    let failed_variants: Vec<String> = r
        .trials
        .iter()
        .filter(|t| t.error.is_none())
        .flat_map(|t| {
            t.variants.iter().filter_map(move |v| {
                v.error
                    .as_ref()
                    .map(|e| format!("{} {}: {e}", t.id, v.variant))
            })
        })
        .collect();
    if failed_trials.is_empty() && failed_variants.is_empty() {
        out.push(format!(
            "All {} trials were scored with every variant.",
            r.trials.len()
        ));
    } else {
        out.push(format!(
            "{} of {} trials could not be scored and {} variant runs failed on the others.",
            failed_trials.len(),
            r.trials.len(),
            failed_variants.len()
        ));
        for x in reasons.iter().chain(&failed_variants).take(12) {
            out.push(format!("Failed: {x}"));
        }
    }
    if t.metric == Table2Metric::FootprintMean {
        for (j, name) in t.variants.iter().enumerate() {
            let (mut missed, mut total, mut extra) = (0usize, 0usize, 0usize);
            for tr in &r.trials {
                if let Some(s) = tr.variants.get(j).and_then(|v| v.footprint_scores.first()) {
                    missed += s.missed_footprints;
                    extra += s.extra_stances;
                    total += s.footprints.len();
                }
            }
            if total > 0 {
                out.push(format!(
                    "{name}: {missed} of {total} footprints ({:.1} %) fall in no detected stance; {extra} detected stances between footprints hold none.",
                    100.0 * missed as f64 / total as f64
                ));
            }
        }
    }
    out
}

fn dense_points(t: &DenseTrack) -> Vec<ScoredPoint> {
    t.points
        .iter()
        .map(|p| ScoredPoint {
            estimate: p.estimate,
            truth: p.truth,
            error_m: p.error_m,
            distance_m: p.distance_m,
        })
        .collect()
}

/// One variant's value per trial of a group (None: not scored), for [`best_by_group`].
struct Rows<'a> {
    /// Variant names.
    variants: &'a [String],
    /// Per trial: its group (motion or trial id) and per variant the value.
    trials: Vec<(String, Vec<Option<f64>>)>,
}

/// Per group (in first-seen order): over the trials every variant scored, the variant of
/// the lowest mean `what` and its margin over the next.
fn best_by_group(rows: &Rows, what: &str) -> Vec<String> {
    let mut groups: Vec<&str> = Vec::new();
    for (g, _) in &rows.trials {
        if !groups.contains(&g.as_str()) {
            groups.push(g);
        }
    }
    let mut out = Vec::new();
    for g in groups {
        let full: Vec<&Vec<Option<f64>>> = rows
            .trials
            .iter()
            .filter(|(tg, v)| tg == g && v.iter().all(|x| x.is_some_and(f64::is_finite)))
            .map(|(_, v)| v)
            .collect();
        let all = rows.trials.iter().filter(|(tg, _)| tg == g).count();
        if full.is_empty() {
            out.push(format!(
                "{g}: none of its {all} trials was scored by every variant."
            ));
            continue;
        }
        let n = full.len() as f64;
        let mut means: Vec<(usize, f64)> = (0..rows.variants.len())
            .map(|j| (j, full.iter().map(|v| v[j].unwrap_or(0.0)).sum::<f64>() / n))
            .collect();
        means.sort_by(|a, b| a.1.total_cmp(&b.1));
        let trials = if full.len() == all {
            format!("{all} trials")
        } else {
            format!("{} of {all} trials, those every variant scored", full.len())
        };
        let (j, best) = means[0];
        out.push(match means.get(1) {
            Some(&(k, next)) => format!(
                "{g} ({trials}): {} has the lowest mean {what}, {best:.3} m, {:.3} m ({:.0} %) below {} ({next:.3} m).",
                rows.variants[j],
                next - best,
                if next > 0.0 { 100.0 * (next - best) / next } else { 0.0 },
                rows.variants[k]
            ),
            None => format!("{g} ({trials}): {} has a mean {what} of {best:.3} m.", rows.variants[j]),
        });
    }
    out
}

/// The report data of the `footmark vicon-eval` results `runs` (label, result), one
/// study per trial folder (`dir`), each run a variant: per trial the Vicon truth and
/// every run's track after pyshoe's alignment with the 2D error every
/// [`footmark_benchmark::track::STEP_M`] of the truth's path, the per-trial scores, and
/// the findings (per labelled motion the run of the lowest mean 2D ARMSE and its margin;
/// the trials a run could not score and why).
pub fn vicon_figures(runs: &[(String, &ViconEvalResult)]) -> Vec<CampaignFigures> {
    let mut dirs: Vec<&str> = Vec::new();
    for (_, r) in runs {
        if !dirs.contains(&r.dir.as_str()) {
            dirs.push(&r.dir);
        }
    }
    let mut out: Vec<CampaignFigures> = Vec::new();
    for dir in dirs {
        let mine: Vec<&(String, &ViconEvalResult)> =
            runs.iter().filter(|(_, r)| r.dir == dir).collect();
        let base = std::path::Path::new(dir)
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| dir.to_string());
        let mut name = format!("vicon-eval {base}");
        if out.iter().any(|c| c.name == name) {
            name = format!("{name} ({})", out.len() + 1);
        }
        out.push(vicon_study(name, dir, &mine));
    }
    out
}

fn vicon_study(name: String, dir: &str, runs: &[&(String, &ViconEvalResult)]) -> CampaignFigures {
    let variants: Vec<String> = runs.iter().map(|(l, _)| l.clone()).collect();
    let mut ids: Vec<String> = Vec::new();
    for (_, r) in runs {
        for n in r
            .trials
            .iter()
            .map(|t| &t.name)
            .chain(r.failed.iter().map(|f| &f.name))
        {
            if !ids.contains(n) {
                ids.push(n.clone());
            }
        }
    }
    ids.sort();
    let motion_of = |id: &str| -> String {
        let m = runs.iter().find_map(|(_, r)| {
            r.trials
                .iter()
                .find(|t| t.name == id)
                .and_then(|t| t.motion.clone())
        });
        match m.as_deref() {
            Some("walk") => "walking".into(),
            Some("run") => "running".into(),
            Some(other) => other.into(),
            None => "unlabelled".into(),
        }
    };
    let mut trials = Vec::new();
    let mut rows = Rows {
        variants: &variants,
        trials: Vec::new(),
    };
    let mut without_track = 0usize;
    for id in &ids {
        let motion = motion_of(id);
        let mut truth_track = Vec::new();
        let mut vs = Vec::new();
        let mut vals = Vec::new();
        for (label, r) in runs {
            let mut v = TrialVariant {
                variant: label.clone(),
                track_xy: Vec::new(),
                points: Vec::new(),
                closure_m: None,
                closure_pct: None,
                scores: Vec::new(),
                error: None,
            };
            match r.trials.iter().find(|t| &t.name == id) {
                Some(t) => {
                    if let Some(tr) = &t.track {
                        if truth_track.is_empty() {
                            truth_track = tr.truth_xy.clone();
                        }
                        v.track_xy = tr.estimate_xy.clone();
                        v.points = dense_points(tr);
                    } else {
                        without_track += 1;
                    }
                    v.scores = vec![
                        ("ARMSE 2D [m]".into(), t.armse_2d),
                        ("ARMSE 3D [m]".into(), t.armse_3d),
                        ("RMSE 2D [m]".into(), t.rmse_2d),
                        ("RMSE 3D [m]".into(), t.rmse_3d),
                        ("Umeyama RMSE 2D [m]".into(), t.rmse_2d_umeyama),
                    ];
                    if let Some(p) = t.pyshoe_armse_2d {
                        v.scores.push(("pyshoe ARMSE 2D [m]".into(), p));
                    }
                    vals.push(Some(t.armse_2d));
                }
                None => {
                    v.error = Some(match r.failed.iter().find(|f| &f.name == id) {
                        Some(f) => f.reason.clone(),
                        None => "not in this run".into(),
                    });
                    vals.push(None);
                }
            }
            vs.push(v);
        }
        rows.trials.push((motion.clone(), vals));
        trials.push(StudyTrial {
            id: id.clone(),
            motion,
            truth: Vec::new(),
            truth_label: "Vicon truth".into(),
            truth_track,
            variants: vs,
            error: None,
        });
    }
    let mut findings = best_by_group(&rows, "2D ARMSE (pyshoe's alignment)");
    for (label, r) in runs {
        if r.failed.is_empty() {
            continue;
        }
        findings.push(format!(
            "{label}: {} of {} trials could not be scored.",
            r.failed.len(),
            r.failed.len() + r.trials.len()
        ));
        for f in r.failed.iter().take(12) {
            findings.push(format!("Failed: {label} {}: {}", f.name, f.reason));
        }
    }
    if runs.iter().all(|(_, r)| r.failed.is_empty()) {
        findings.push(format!(
            "Every run scored all {} trials of {dir}.",
            ids.len()
        ));
    }
    let absent = if without_track > 0 {
        vec![format!(
            "tracks of {without_track} trial runs of {name} (vicon-eval version 1 results hold no tracks: re-run footmark vicon-eval for their figures)"
        )]
    } else {
        Vec::new()
    };
    CampaignFigures {
        name,
        ground_truth: "dense".into(),
        distance_label: "distance travelled along the Vicon truth [m]".into(),
        variants,
        trials,
        findings,
        absent,
    }
}

fn file_name(p: &str) -> String {
    std::path::Path::new(p)
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| p.to_string())
}

/// The report data of the `footmark score` results `reports`: one study of those scored
/// against a dense truth and one of those scored at markers. A trial is a truth file (or
/// trigger file), a variant an estimate file; per trial the truth, every estimate's
/// aligned track, the errors (every [`footmark_benchmark::track::STEP_M`] of the truth's
/// path, or at every visit), the per-trial scores and the findings (per trial the
/// estimate of the lowest error and its margin; estimates scored over less than
/// [`footmark_benchmark::dense::MIN_COVERAGE`] of their samples).
pub fn score_figures(reports: &[&ScoreReport]) -> Vec<CampaignFigures> {
    let dense: Vec<&ScoreReport> = reports
        .iter()
        .copied()
        .filter(|r| r.dense.is_some())
        .collect();
    let markers: Vec<&ScoreReport> = (reports.iter().copied())
        .filter(|r| r.marker_score.is_some())
        .collect();
    let mut out = Vec::new();
    if !dense.is_empty() {
        out.push(score_study(&dense, true));
    }
    if !markers.is_empty() {
        out.push(score_study(&markers, false));
    }
    out
}

fn score_study(reports: &[&ScoreReport], dense: bool) -> CampaignFigures {
    let trial_of = |r: &ScoreReport| -> String {
        match (dense, &r.truth, &r.markers) {
            (true, Some(t), _) => file_name(&t.path),
            (false, _, Some(m)) => file_name(&m.triggers),
            _ => "?".into(),
        }
    };
    let mut variants: Vec<String> = Vec::new();
    let mut ids: Vec<String> = Vec::new();
    for r in reports {
        let v = file_name(&r.estimate.path);
        if !variants.contains(&v) {
            variants.push(v);
        }
        let id = trial_of(r);
        if !ids.contains(&id) {
            ids.push(id);
        }
    }
    let mut rows = Rows {
        variants: &variants,
        trials: Vec::new(),
    };
    let mut trials = Vec::new();
    let mut findings = Vec::new();
    let mut without_track = 0usize;
    for id in &ids {
        let mine: Vec<&ScoreReport> = reports
            .iter()
            .copied()
            .filter(|r| &trial_of(r) == id)
            .collect();
        let mut truth_track = Vec::new();
        let mut truth = Vec::new();
        let mut vs = Vec::new();
        let mut vals = vec![None; variants.len()];
        for r in &mine {
            let name = file_name(&r.estimate.path);
            let mut v = TrialVariant {
                variant: name.clone(),
                track_xy: Vec::new(),
                points: Vec::new(),
                closure_m: None,
                closure_pct: None,
                scores: Vec::new(),
                error: None,
            };
            match &r.track {
                Some(tr) => {
                    if dense && truth_track.is_empty() {
                        truth_track = tr.truth_xy.clone();
                    }
                    if !dense && truth.is_empty() {
                        truth = tr.truth_xy.clone();
                    }
                    v.track_xy = tr.estimate_xy.clone();
                    v.points = dense_points(tr);
                }
                None => without_track += 1,
            }
            let j = variants.iter().position(|n| n == &name).unwrap_or(0);
            if let Some(s) = &r.dense {
                v.scores = vec![
                    ("APE 2D RMSE [m]".into(), s.ape_2d.rmse_m),
                    ("APE 2D mean [m]".into(), s.ape_2d.mean_m),
                    ("APE 2D max [m]".into(), s.ape_2d.max_m),
                    ("APE 3D RMSE [m]".into(), s.ape_3d.rmse_m),
                    ("ARMSE 2D [m]".into(), s.armse_2d_m),
                    ("scored [% of samples]".into(), 100.0 * s.time.coverage),
                ];
                if let Some(rpe) = &s.rpe {
                    v.scores
                        .push((format!("drift per {} m [%]", rpe.delta_m), rpe.drift_pct));
                }
                vals[j] = Some(s.ape_2d.rmse_m);
                if s.time.coverage < footmark_benchmark::dense::MIN_COVERAGE {
                    findings.push(format!(
                        "{id} {name}: only {:.1} % of the estimate's samples were scored (truth dropouts or a shorter truth).",
                        100.0 * s.time.coverage
                    ));
                }
            }
            if let Some(m) = &r.marker_score {
                let s = &m.score;
                v.scores = vec![
                    ("furthest-point error [m]".into(), s.furthest_point_error_m),
                    ("RMSE [m]".into(), s.rmse_m),
                    ("mean [m]".into(), s.mean_error_m),
                    ("max [m]".into(), s.max_error_m),
                    ("loop closure [m]".into(), s.loop_closure_m),
                ];
                v.closure_m = Some(s.loop_closure_m);
                v.closure_pct = s.loop_closure_pct.is_finite().then_some(s.loop_closure_pct);
                vals[j] = Some(s.rmse_m);
            }
            vs.push(v);
        }
        rows.trials.push((format!("trial {id}"), vals));
        trials.push(StudyTrial {
            id: id.clone(),
            motion: if dense { "dense truth" } else { "markers" }.into(),
            truth,
            truth_label: if dense { "truth" } else { "visited markers" }.into(),
            truth_track,
            variants: vs,
            error: None,
        });
    }
    // per trial, over the estimates scored against it
    let mut best = Vec::new();
    for (g, vals) in &rows.trials {
        let scored: Vec<(usize, f64)> = vals
            .iter()
            .enumerate()
            .filter_map(|(j, v)| v.filter(|x| x.is_finite()).map(|x| (j, x)))
            .collect();
        let sub: Vec<String> = scored.iter().map(|(j, _)| variants[*j].clone()).collect();
        let r = Rows {
            variants: &sub,
            trials: vec![(g.clone(), scored.iter().map(|x| Some(x.1)).collect())],
        };
        best.extend(best_by_group(
            &r,
            if dense {
                "2D APE RMSE"
            } else {
                "RMSE at the markers"
            },
        ));
    }
    best.extend(findings);
    let name = "footmark score".to_string();
    let absent = if without_track > 0 {
        vec![format!(
            "tracks of {without_track} score results (footmark score version 1 results hold no tracks: re-run footmark score for their figures)"
        )]
    } else {
        Vec::new()
    };
    CampaignFigures {
        name,
        ground_truth: if dense { "dense" } else { "markers" }.into(),
        distance_label: if dense {
            "distance travelled along the truth [m]"
        } else {
            "route distance between the visited markers [m]"
        }
        .into(),
        variants,
        trials,
        findings: best,
        absent,
    }
}
