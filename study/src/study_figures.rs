//! The report's figures and findings of a benchmark campaign: a `bench` results.json
//! ([`CampaignResult`], every ground truth) as the data the report draws
//! ([`CampaignFigures`]): aligned tracks, the truth points, each scored point with its
//! truth and the distance travelled to it, closures, per-trial scores, and the findings
//! stated in words from the rows.

use footmark_benchmark::loops::PercentOf;
use footmark_benchmark::run::{CampaignResult, TrialResult, VariantResult};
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
