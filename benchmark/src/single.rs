//! One trajectory scored without a manifest (`footmark score`): against a marker map with
//! trigger presses (the campaign's scoring, [`crate::score`]) or against a dense truth
//! ([`crate::dense`]); and the typed result the command prints.
//!
//! No file access: the caller reads the trajectory, the map, the presses and the truth.

use crate::align::FrameAlignment;
use crate::dense::DenseScore;
use crate::error::BenchError;
use crate::score::{score_trajectory, TrialScore, Visit};
use crate::track::{DensePoint, DenseTrack};
use crate::triggers::{
    check_count, estimate_clock, route_distances, ClockMode, ClockModel, PathLength,
};
use footmark_core::Trajectory;
use nalgebra::Vector3;

/// A trajectory scored against surveyed markers.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MarkerScore {
    /// How the trigger clock was related to the trajectory's clock.
    pub clock_mode: ClockMode,
    /// The clock model `t_traj = offset + (1 + drift) t_trigger`.
    pub clock: ClockModel,
    /// The scores (the campaign's, [`crate::score::TrialScore`]).
    pub score: TrialScore,
}

/// Scores `traj` (navigation frame z-up, its own clock) at the marker visits: `presses`
/// \[s\] on the trigger clock, one per visited marker (`visited`: id and map position \[m\],
/// z-up, in visit order). The route length is the straight lines between consecutive
/// visited markers, or along `route` (an xy polyline \[m\]) when given. With
/// `clock != Same` the trigger clock is estimated from the trajectory itself
/// ([`estimate_clock`]). Every visit must fall within the trajectory's time span (1 s
/// slack).
pub fn score_markers(
    traj: &Trajectory,
    presses: &[f64],
    visited: &[(u32, Vector3<f64>)],
    route: Option<&[[f64; 2]]>,
    clock_mode: ClockMode,
    alignment: FrameAlignment,
) -> Result<MarkerScore, BenchError> {
    if traj.is_empty() {
        return Err(BenchError::Input("the trajectory is empty".into()));
    }
    check_count(presses, visited.len())?;
    let visited_p: Vec<Vector3<f64>> = visited.iter().map(|v| v.1).collect();
    let route_m = route_distances(&visited_p, route);
    let path_length = route_m.last().copied().unwrap_or(0.0);
    let clock = match clock_mode {
        ClockMode::Same => ClockModel::identity(),
        mode => {
            let path = PathLength::new(&traj.t, &traj.positions());
            estimate_clock(presses, &route_m, &path, mode)?
        }
    };
    let visits: Vec<Visit> = visited
        .iter()
        .zip(presses)
        .map(|(&(marker, p_map), &tp)| Visit {
            marker,
            t_s: clock.apply(tp),
            p_map,
        })
        .collect();
    let (t0, t1) = (traj.t[0], traj.t[traj.len() - 1]);
    const SLACK_S: f64 = 1.0;
    if let Some((k, v)) = visits
        .iter()
        .enumerate()
        .find(|(_, v)| !(v.t_s >= t0 - SLACK_S && v.t_s <= t1 + SLACK_S))
    {
        return Err(BenchError::Alignment(format!(
            "press {} (marker {}) falls at {:.3} s on the trajectory's clock, outside the \
             trajectory ({t0:.3} to {t1:.3} s): another recording's presses, or another clock \
             (have the trigger clock estimated)",
            k + 1,
            v.marker,
            v.t_s
        )));
    }
    let score = score_trajectory(traj, &visits, alignment, path_length)?;
    Ok(MarkerScore {
        clock_mode,
        clock,
        score,
    })
}

/// Where a scored trajectory came from.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TrajectorySource {
    /// The file.
    pub path: String,
    /// Its layout (`tum`, `csv`, `pyshoe-mat`).
    pub format: String,
    /// The frame it was declared in (`z-up`, `z-down`, `pyshoe`), converted to z-up.
    pub frame: String,
    /// Number of samples.
    pub samples: usize,
    /// Where its times came from (a column, `ts`, or a rate).
    pub time_source: String,
    /// First and last time \[s\], its own clock.
    pub span_s: [f64; 2],
}

/// The markers and presses scored against.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct MarkerSource {
    /// The marker map file.
    pub map: String,
    /// The trigger file.
    pub triggers: String,
    /// Visited marker ids, in order.
    pub visits: Vec<u32>,
}

/// The result of `footmark score`: one JSON object, `format` and `version` first.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ScoreReport {
    /// Always `footmark-score`.
    pub format: String,
    /// Always `2`.
    pub version: u32,
    /// The scored trajectory.
    pub estimate: TrajectorySource,
    /// The dense truth, when scored against one.
    pub truth: Option<TrajectorySource>,
    /// The markers, when scored against them.
    pub markers: Option<MarkerSource>,
    /// Scores against the dense truth.
    pub dense: Option<DenseScore>,
    /// Scores against the markers.
    pub marker_score: Option<MarkerScore>,
    /// The plot written, when one was asked for.
    pub plot: Option<String>,
    /// The aligned estimate and the truth for the report's figures: against a dense
    /// truth, both tracks and the error every [`crate::track::STEP_M`] of the truth's path;
    /// against markers, the aligned estimate's track and the error at every visit (the
    /// visited markers as the truth track). Set by [`ScoreReport::set_dense`] and
    /// [`ScoreReport::set_markers`].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub track: Option<DenseTrack>,
}

impl ScoreReport {
    /// An empty report of `estimate` (format and version set).
    pub fn new(estimate: TrajectorySource) -> Self {
        Self {
            format: <crate::single::ScoreReport as footmark_core::format::Format>::FORMAT.into(),
            version: <crate::single::ScoreReport as footmark_core::format::Format>::VERSION,
            estimate,
            truth: None,
            markers: None,
            dense: None,
            marker_score: None,
            plot: None,
            track: None,
        }
    }

    /// Records the score against the dense truth `truth` and its track
    /// ([`DenseTrack::new`] of the score's aligned estimate and truth).
    pub fn set_dense(&mut self, truth: TrajectorySource, score: DenseScore) {
        self.track = Some(DenseTrack::new(&score.estimate, &score.truth));
        self.truth = Some(truth);
        self.dense = Some(score);
    }

    /// Records the score at the markers of `markers` and its track: `traj` under the
    /// score's transform, and one point per visit at the route distance of the visit
    /// (`visited`: the map positions in visit order; `route`: as given to
    /// [`score_markers`]).
    pub fn set_markers(
        &mut self,
        markers: MarkerSource,
        score: MarkerScore,
        traj: &Trajectory,
        visited: &[(u32, Vector3<f64>)],
        route: Option<&[[f64; 2]]>,
    ) {
        let tr = score.score.transform;
        let aligned: Vec<Vector3<f64>> = traj.states.iter().map(|s| tr.apply(&s.p)).collect();
        let map: Vec<Vector3<f64>> = visited.iter().map(|v| v.1).collect();
        let route_m = route_distances(&map, route);
        let mut track = DenseTrack::new(&aligned, &aligned);
        track.truth_xy = map.iter().map(|p| [p.x, p.y]).collect();
        track.step_m = 0.0;
        track.points = (score.score.visits.iter().zip(&map).zip(&route_m))
            .map(|((v, m), d)| DensePoint {
                distance_m: *d,
                estimate: [v.p_ins.x, v.p_ins.y],
                truth: [m.x, m.y],
                error_m: v.error_m,
            })
            .collect();
        self.track = Some(track);
        self.markers = Some(markers);
        self.marker_score = Some(score);
    }
}

impl ScoreReport {
    /// The report as the text `footmark score` prints (one line per fact, no trailing
    /// newline).
    pub fn text(&self) -> String {
        let e = &self.estimate;
        let mut out = vec![format!(
            "estimate: {} ({}, {} frame, {} samples)",
            e.path, e.format, e.frame, e.samples
        )];
        if let (Some(t), Some(s)) = (&self.truth, &self.dense) {
            dense_text(&mut out, t, s);
        }
        if let Some(m) = &self.marker_score {
            markers_text(&mut out, m);
        }
        if let Some(p) = &self.plot {
            out.push(format!("plot:     {p}"));
        }
        out.join("\n")
    }
}

/// The dense score against the truth `t`, as text lines.
fn dense_text(out: &mut Vec<String>, t: &TrajectorySource, s: &DenseScore) {
    out.push(format!(
        "truth:    {} ({}, {} frame, {} samples)",
        t.path, t.format, t.frame, t.samples
    ));
    out.push(format!(
        "time:     offset {:.4} s ({}), {} samples associated, {} outside the truth, {} truth dropouts ({:.1} % of the estimate scored)",
        s.time.offset_s,
        if s.time.estimated { "estimated" } else { "given" },
        s.time.associated,
        s.time.outside,
        s.time.truth_dropouts,
        100.0 * s.time.coverage
    ));
    out.push(format!("align:    {}", s.alignment_label));
    out.push(format!(
        "          yaw {:.3} deg, translation ({:.3}, {:.3}, {:.3}) m, scale {:.6}",
        s.transform.yaw_deg,
        s.transform.translation_m.x,
        s.transform.translation_m.y,
        s.transform.translation_m.z,
        s.transform.scale
    ));
    out.push(format!(
        "{:<10} {:>9} {:>9} {:>9} {:>9}",
        "APE [m]", "rmse", "mean", "median", "max"
    ));
    for (name, e) in [("3D", &s.ape_3d), ("2D", &s.ape_2d)] {
        out.push(format!(
            "{name:<10} {:>9.4} {:>9.4} {:>9.4} {:>9.4}",
            e.rmse_m, e.mean_m, e.median_m, e.max_m
        ));
    }
    out.push(format!(
        "ARMSE (pyshoe's definition) [m]: 2D {:.4}, 3D {:.4}",
        s.armse_2d_m, s.armse_3d_m
    ));
    out.push(match &s.rpe {
        Some(r) => format!(
            "drift per {} m: mean {:.4} m ({:.2} %), median {:.4} m, max {:.4} m, {} segments",
            r.delta_m, r.stats.mean_m, r.drift_pct, r.stats.median_m, r.stats.max_m, r.stats.n
        ),
        None => format!(
            "drift: the truth travels {:.2} m, less than one segment",
            s.truth_path_length_m
        ),
    });
    out.push(format!(
        "path length: truth {:.3} m, estimate {:.3} m",
        s.truth_path_length_m, s.estimate_path_length_m
    ));
}

/// The marker score, as text lines.
fn markers_text(out: &mut Vec<String>, m: &MarkerScore) {
    let s = &m.score;
    out.push(format!(
        "clock:    offset {:.3} s, drift {:.2e} ({:?})",
        m.clock.offset_s, m.clock.drift, m.clock_mode
    ));
    out.push(format!("align:    {}", s.alignment.label()));
    out.push(format!(
        "furthest-point error {:.3} m (marker {}), rmse {:.3} m, mean {:.3} m, max {:.3} m",
        s.furthest_point_error_m, s.furthest_marker, s.rmse_m, s.mean_error_m, s.max_error_m
    ));
    out.push(format!(
        "loop closure {:.3} m ({:.2} % of {:.1} m)",
        s.loop_closure_m, s.loop_closure_pct, s.path_length_m
    ));
}

/// The format tag of [`ScoreReport`] files (`format`, `version`).
impl footmark_core::format::Format for ScoreReport {
    const FORMAT: &'static str = "footmark-score";
    const VERSION: u32 = 2;
}

#[cfg(test)]
mod tests {
    use super::*;
    use footmark_core::NavState;
    use nalgebra::Rotation2;

    /// A trajectory along the hallway markers in an INS frame turned by 0.5 rad, on a clock
    /// 3 s ahead of the triggers: scored exactly with the clock estimated, refused with the
    /// same clock assumed when presses fall outside.
    #[test]
    fn markers_with_an_estimated_clock() {
        let m = footmark_core::hallway::MARKERS;
        let seq = [0usize, 1, 2, 3, 4, 5, 4, 3, 2, 1, 0];
        let visited: Vec<(u32, Vector3<f64>)> = seq.iter().map(|&i| (i as u32 + 1, m[i])).collect();
        // walk at 1 m/s along straight lines, 200 Hz
        let mut traj = Trajectory::default();
        let mut presses = Vec::new();
        let r = Rotation2::new(-0.5);
        let mut t = 3.0;
        for w in visited.windows(2) {
            let (a, b) = (w[0].1, w[1].1);
            let len = (b - a).xy().norm();
            presses.push(t - 3.0);
            let n = (len * 200.0).round() as usize;
            for k in 0..n {
                let p = a + (b - a) * (k as f64 / n as f64);
                let q = r * p.xy();
                traj.t.push(t + k as f64 / 200.0);
                traj.states.push(NavState {
                    p: Vector3::new(q.x, q.y, 0.0),
                    ..NavState::default()
                });
            }
            t += n as f64 / 200.0;
        }
        presses.push(t - 3.0);
        let q = r * visited[10].1.xy();
        traj.t.push(t);
        traj.states.push(NavState {
            p: Vector3::new(q.x, q.y, 0.0),
            ..NavState::default()
        });
        let s = score_markers(
            &traj,
            &presses,
            &visited,
            None,
            ClockMode::EstimateOffset,
            FrameAlignment::Causal,
        )
        .unwrap();
        assert!((s.clock.offset_s - 3.0).abs() < 0.011, "{:?}", s.clock);
        assert!(s.score.rmse_m < 0.02, "{:?}", s.score);
        assert!((s.score.transform.yaw_rad - 0.5).abs() < 1e-3);
        let e = score_markers(
            &traj,
            &presses,
            &visited,
            None,
            ClockMode::Same,
            FrameAlignment::Causal,
        );
        // the last press falls 3 s before the end: inside; the first at 0 s, 3 s early
        let e = e.unwrap_err().to_string();
        assert!(e.contains("press 1 (marker 1) falls at 0.000 s"), "{e}");
        let e = score_markers(
            &traj,
            &presses[1..],
            &visited,
            None,
            ClockMode::Same,
            FrameAlignment::Causal,
        )
        .unwrap_err();
        assert!(e.to_string().contains("10"), "{e}");
    }
}
