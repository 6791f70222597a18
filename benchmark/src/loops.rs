//! Loop-closure ground truth: a trial that ends where it started, or at a second known
//! point (end-point ground truth). Start and end are the leading and trailing
//! stand-still of the recording (found from the IMU, the same for every variant); the
//! scores are the horizontal distance between the estimated positions there (for a
//! loop, its closure error), that distance in % of the route length (given, else the
//! estimated path length, labelled so), and the estimated path length against the
//! route. An end point known only by its distance `d` from the start gives the lower
//! bound `| |p_end - p_start| - d |` of the end-point error; known by its offset `r` in
//! the start's frame (x along the initial heading, y to its left), the error
//! `|R(-psi) (p_end - p_start) - r|` with the heading `psi` of the estimated
//! displacement over the first [`HEADING_PATH_M`] of path (docs/campaign.md).

use crate::campaign::{EndPoint, TrialSpec};
use crate::score::position_at;
use crate::tables::Table2Metric;
use crate::triggers::PathLength;
use footmark_core::Trajectory;
use nalgebra::{Rotation2, Vector2, Vector3};

/// The shortest stand-still \[s\] taken as the start or end of a loop trial.
pub const MIN_STAND_STILL_S: f64 = 1.0;

/// The loop window: the end of the leading stand-still and the start of the trailing one.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LoopWindow {
    /// Last sample time \[s\] (IMU clock) of the leading stand-still: the start.
    pub t_start_s: f64,
    /// First sample time \[s\] (IMU clock) of the trailing stand-still: the end.
    pub t_end_s: f64,
}

/// The most time \[s\] the recording may run before its leading stand-still begins, and
/// after its trailing stand-still ends: a recording that starts (or ends) walking has its
/// first (last) long stand-still mid-trial, which is no start (end) of the loop.
pub const MAX_EDGE_S: f64 = 3.0;

/// The longest run of moving samples \[s\] inside a stand-still that does not end it: a
/// sensor's noise crosses a threshold for a few samples, a step's swing lasts 0.3 s or more.
pub const BRIDGE_S: f64 = 0.2;

/// What [`find_loop_window`] is told a sample is still by, for its messages.
pub const STAND_STILL_RULE: &str =
    "the campaign detector's statistic below its automatic threshold (footmark ins --gamma auto)";

/// Finds the leading and trailing stand-still: the first and the last run of consecutive
/// samples with `stat < threshold` (a zero-velocity detector statistic and its per-sample
/// threshold) lasting at least [`MIN_STAND_STILL_S`]; the first must begin within
/// [`MAX_EDGE_S`] of the first sample, the last end within [`MAX_EDGE_S`] of the last
/// sample. `rule` says how the threshold was found, for the messages. Errors say which
/// stand-still is missing.
pub fn find_loop_window(
    t: &[f64],
    stat: &[f64],
    threshold: &[f64],
    rule: &str,
) -> Result<LoopWindow, String> {
    let n = t.len().min(stat.len()).min(threshold.len());
    let still = |i: usize| stat[i] < threshold[i];
    let mut runs: Vec<(usize, usize)> = Vec::new();
    let mut i = 0;
    while i < n {
        if still(i) {
            let s = i;
            let mut end = i; // last still sample of the run
            while i < n {
                if still(i) {
                    end = i;
                    i += 1;
                    continue;
                }
                // a blip of motion shorter than BRIDGE_S inside a stand-still is noise
                let mut j = i;
                while j < n && !still(j) && t[j] - t[end] < BRIDGE_S {
                    j += 1;
                }
                if j < n && still(j) && t[j] - t[end] < BRIDGE_S {
                    i = j;
                } else {
                    break;
                }
            }
            if t[end] - t[s] >= MIN_STAND_STILL_S {
                runs.push((s, end));
            }
            i = end + 1;
        } else {
            i += 1;
        }
    }
    let (Some(&first), Some(&last)) = (runs.first(), runs.last()) else {
        return Err(format!(
            "no stand-still of at least {MIN_STAND_STILL_S} s ({rule}): \
             a loop trial must start and end with the foot still"
        ));
    };
    if runs.len() < 2 {
        return Err(format!(
            "one stand-still only ({:.2}-{:.2} s; {rule}): a loop trial must start and end with the foot still",
            t[first.0], t[first.1]
        ));
    }
    let (t0, t1) = (t[0], t[n - 1]);
    if t[first.0] - t0 > MAX_EDGE_S {
        return Err(format!(
            "no leading stand-still: the recording moves for {:.2} s before its first stand-still \
             ({:.2}-{:.2} s; {rule}), more than {MAX_EDGE_S} s (does it start walking?): \
             a loop trial must start with the foot still",
            t[first.0] - t0,
            t[first.0],
            t[first.1]
        ));
    }
    if t1 - t[last.1] > MAX_EDGE_S {
        return Err(format!(
            "no trailing stand-still: the recording moves for {:.2} s after its last stand-still \
             ({:.2}-{:.2} s; {rule}), more than {MAX_EDGE_S} s (is its end cut?): \
             a loop trial must end with the foot still",
            t1 - t[last.1],
            t[last.0],
            t[last.1]
        ));
    }
    Ok(LoopWindow {
        t_start_s: t[first.1],
        t_end_s: t[last.0],
    })
}

/// What the loop closure is a percentage of.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum PercentOf {
    /// The route length given in the manifest (`route_length_m`).
    RouteLength,
    /// The estimated path length (no route length was given).
    EstimatedPathLength,
}

/// Loop-closure scores of one trajectory.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LoopScore {
    /// The window scored.
    pub window: LoopWindow,
    /// Estimated position \[m\] at the start, the trajectory's frame (z-up).
    pub p_start: Vector3<f64>,
    /// Estimated position \[m\] at the end.
    pub p_end: Vector3<f64>,
    /// Loop-closure error \[m\]: horizontal distance between end and start.
    pub loop_closure_m: f64,
    /// Loop-closure error \[m\] in 3D.
    pub loop_closure_3d_m: f64,
    /// Estimated horizontal path length \[m\] from start to end.
    pub estimated_path_length_m: f64,
    /// The route length \[m\] from the manifest, when given.
    pub route_length_m: Option<f64>,
    /// Loop closure in % of [`LoopScore::percent_of`].
    pub loop_closure_pct: f64,
    /// The length the percentage is of.
    pub percent_of: PercentOf,
    /// Estimated path length minus the route length \[m\], when the route length is given.
    pub path_length_error_m: Option<f64>,
    /// End-point scores (end-point ground truth; absent for loops).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_point: Option<EndPointScore>,
}

/// The estimated path length \[m\] over which the initial heading of a trajectory is
/// measured (end points given by their offset): about two strides.
pub const HEADING_PATH_M: f64 = 3.0;

/// End-point scores of one trajectory (horizontal, metres).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EndPointScore {
    /// The given straight-line distance `d` \[m\] from start to end.
    pub end_distance_m: f64,
    /// The estimated straight-line distance `|p_end - p_start|` \[m\] (horizontal).
    pub estimated_distance_m: f64,
    /// `| |p_end - p_start| - d |` \[m\]: a lower bound of the end-point error (the only
    /// error the distance alone shows; a wrong heading does not change it).
    pub end_error_lower_bound_m: f64,
    /// [`EndPointScore::end_error_lower_bound_m`] in % of the route length, or of the
    /// estimated path length (the loop score's `percent_of`).
    pub end_error_lower_bound_pct: f64,
    /// The given end point `r` \[m\] in the start's frame, when known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_offset_m: Option<[f64; 2]>,
    /// The estimated initial heading `psi` \[rad\] (trajectory frame, counter-clockwise
    /// from x): direction of the displacement from the start to the first point
    /// [`HEADING_PATH_M`] of path later; with `end_offset_m` only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_heading_rad: Option<f64>,
    /// The estimated end point `R(-psi) (p_end - p_start)` \[m\] in the start's frame.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub estimated_offset_m: Option<[f64; 2]>,
    /// End-point error `|R(-psi) (p_end - p_start) - r|` \[m\], with `end_offset_m` only.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_error_m: Option<f64>,
    /// [`EndPointScore::end_error_m`] in % (same base as the lower bound's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub end_error_pct: Option<f64>,
}

impl LoopScore {
    /// The value a Table II cell averages for this trajectory: the loop closure, the
    /// end-point error or its lower bound (None when this score has no such value).
    pub fn table2_value(&self, metric: Table2Metric) -> Option<f64> {
        match metric {
            Table2Metric::FurthestPoint | Table2Metric::FootprintMean => None,
            Table2Metric::LoopClosure => self.end_point.is_none().then_some(self.loop_closure_m),
            Table2Metric::EndPoint => self.end_point.as_ref().and_then(|e| e.end_error_m),
            Table2Metric::EndDistance => self.end_point.as_ref().map(|e| e.end_error_lower_bound_m),
        }
    }
}

/// The Table II metric of a campaign whose trials start and end standing still:
/// loop closure for loops; for end points, the end-point error when every trial gives
/// its offset, else the lower bound from the distance (for every trial, so that a
/// mean never mixes the two).
pub fn table2_metric(trials: &[TrialSpec]) -> Table2Metric {
    let ends: Vec<&EndPoint> = trials.iter().filter_map(|t| t.end_point.as_ref()).collect();
    if ends.is_empty() {
        Table2Metric::LoopClosure
    } else if ends.iter().all(|e| e.offset_m.is_some()) && ends.len() == trials.len() {
        Table2Metric::EndPoint
    } else {
        Table2Metric::EndDistance
    }
}

/// The "alignment" label of a stand-still Table II.
pub fn table2_alignment(metric: Table2Metric) -> &'static str {
    match metric {
        Table2Metric::EndPoint => {
            "initial heading (the displacement over the first 3 m of each trajectory)"
        }
        Table2Metric::EndDistance => {
            "none (the end distance does not depend on the frame; a lower bound of the end-point error)"
        }
        _ => "none (the loop closure does not depend on the frame)",
    }
}

/// Scores `traj` on the window of trial `t`: the loop scores, and the end-point scores
/// when the trial has an end point. Errors say why a score cannot be computed.
pub fn score_window(traj: &Trajectory, w: &LoopWindow, t: &TrialSpec) -> Result<LoopScore, String> {
    let mut s = score_loop(traj, w, t.route_length_m);
    if let Some(end) = &t.end_point {
        s.end_point = Some(score_end_point(traj, &s, end)?);
    }
    Ok(s)
}

/// End-point scores of `traj` given its loop scores `s` (window, start and end
/// positions, percentage base).
fn score_end_point(
    traj: &Trajectory,
    s: &LoopScore,
    end: &EndPoint,
) -> Result<EndPointScore, String> {
    let disp: Vector2<f64> = s.p_end.xy() - s.p_start.xy();
    let est = disp.norm();
    let lower = (est - end.distance_m).abs();
    let base = match s.route_length_m {
        Some(r) => r,
        None => s.estimated_path_length_m,
    };
    let pct = |x: f64| {
        if base > 0.0 {
            100.0 * x / base
        } else {
            f64::NAN
        }
    };
    let mut e = EndPointScore {
        end_distance_m: end.distance_m,
        estimated_distance_m: est,
        end_error_lower_bound_m: lower,
        end_error_lower_bound_pct: pct(lower),
        end_offset_m: end.offset_m,
        initial_heading_rad: None,
        estimated_offset_m: None,
        end_error_m: None,
        end_error_pct: None,
    };
    let Some(r) = end.offset_m else {
        return Ok(e);
    };
    let psi = initial_heading(traj, &s.window, s.p_start)?;
    let local = Rotation2::new(-psi) * disp;
    let err = (local - Vector2::from(r)).norm();
    e.initial_heading_rad = Some(psi);
    e.estimated_offset_m = Some([local.x, local.y]);
    e.end_error_m = Some(err);
    e.end_error_pct = Some(pct(err));
    Ok(e)
}

/// The end-point columns of loops.csv (each followed by a comma).
pub(crate) const END_POINT_CSV_HEADER: &str = "end_distance_m,estimated_distance_m,end_error_lower_bound_m,end_error_lower_bound_pct,end_offset_x_m,end_offset_y_m,initial_heading_rad,estimated_offset_x_m,estimated_offset_y_m,end_error_m,end_error_pct,";
/// The end-point cells of a loops.csv row without scores.
pub(crate) const END_POINT_CSV_BLANK: &str = ",,,,,,,,,,,";

/// The end-point cells of one loops.csv row (each followed by a comma; empty when
/// unknown).
pub(crate) fn end_point_csv(e: Option<&EndPointScore>) -> String {
    let Some(e) = e else {
        return END_POINT_CSV_BLANK.to_string();
    };
    let f = |v: Option<f64>| v.map(|x| format!("{x:.6}")).unwrap_or_default();
    let cells = [
        Some(e.end_distance_m),
        Some(e.estimated_distance_m),
        Some(e.end_error_lower_bound_m),
        Some(e.end_error_lower_bound_pct),
        e.end_offset_m.map(|r| r[0]),
        e.end_offset_m.map(|r| r[1]),
        e.initial_heading_rad,
        e.estimated_offset_m.map(|r| r[0]),
        e.estimated_offset_m.map(|r| r[1]),
        e.end_error_m,
        e.end_error_pct,
    ];
    cells.iter().map(|c| format!("{},", f(*c))).collect()
}

/// Heading \[rad\] of the horizontal displacement from `p_start` to the position
/// [`HEADING_PATH_M`] of estimated path after the window's start.
fn initial_heading(
    traj: &Trajectory,
    w: &LoopWindow,
    p_start: Vector3<f64>,
) -> Result<f64, String> {
    let path = PathLength::new(&traj.t, &traj.positions());
    let s0 = path.at(w.t_start_s);
    let walked = path.at(w.t_end_s) - s0;
    if walked.is_nan() || walked < HEADING_PATH_M {
        return Err(format!(
            "the estimated path between start and end is {walked:.2} m, shorter than the {HEADING_PATH_M} m \
             that give the initial heading end_offset_m is relative to"
        ));
    }
    let th = path.time_at(s0 + HEADING_PATH_M);
    let d = position_at(traj, th).xy() - p_start.xy();
    Ok(d.y.atan2(d.x))
}

/// Scores `traj` (positions \[m\], z-up, IMU clock) on the loop window.
pub fn score_loop(traj: &Trajectory, w: &LoopWindow, route_length_m: Option<f64>) -> LoopScore {
    let p_start = position_at(traj, w.t_start_s);
    let p_end = position_at(traj, w.t_end_s);
    let path = PathLength::new(&traj.t, &traj.positions());
    let est = path.at(w.t_end_s) - path.at(w.t_start_s);
    let closure = (p_end.xy() - p_start.xy()).norm();
    let (base, percent_of) = match route_length_m {
        Some(r) => (r, PercentOf::RouteLength),
        None => (est, PercentOf::EstimatedPathLength),
    };
    LoopScore {
        window: *w,
        p_start,
        p_end,
        loop_closure_m: closure,
        loop_closure_3d_m: (p_end - p_start).norm(),
        estimated_path_length_m: est,
        route_length_m,
        loop_closure_pct: if base > 0.0 {
            100.0 * closure / base
        } else {
            f64::NAN
        },
        percent_of,
        path_length_error_m: route_length_m.map(|r| est - r),
        end_point: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use footmark_core::NavState;

    #[test]
    fn window_is_between_the_first_and_last_long_stand_still() {
        let t: Vec<f64> = (0..1000).map(|k| k as f64 * 0.01).collect();
        // still 0-2 s, moving with short stance phases, still 8-10 s
        let stat: Vec<f64> = t
            .iter()
            .map(|&x| {
                if !(2.0..8.0).contains(&x) || (4.0..4.5).contains(&x) {
                    0.0
                } else {
                    1.0
                }
            })
            .collect();
        let g = vec![0.5; 1000];
        let w = find_loop_window(&t, &stat, &g, "test").unwrap();
        assert_eq!(w.t_start_s, t[199]);
        assert_eq!(w.t_end_s, t[800]);
        let e = find_loop_window(&t, &vec![1.0; 1000], &g, "test").unwrap_err();
        assert!(e.contains("no stand-still of at least 1 s (test)"), "{e}");
        // starts walking: the first long stand-still (4-6 s) begins 4 s in, its last
        // (8-10 s) is trailing
        let walk_first: Vec<f64> = t
            .iter()
            .map(|&x| {
                if (4.0..6.0).contains(&x) || x >= 8.0 {
                    0.0
                } else {
                    1.0
                }
            })
            .collect();
        let e = find_loop_window(&t, &walk_first, &g, "test").unwrap_err();
        assert!(
            e.starts_with("no leading stand-still: the recording moves for 4.00 s before its first stand-still (4.00-5.99 s; test)"),
            "{e}"
        );
        // the end cut: still 0-2 s and 3-5 s, moving from 5 s to the end at 9.99 s
        let end_cut: Vec<f64> = t
            .iter()
            .map(|&x| {
                if x < 2.0 || (3.0..5.0).contains(&x) {
                    0.0
                } else {
                    1.0
                }
            })
            .collect();
        let e = find_loop_window(&t, &end_cut, &g, "test").unwrap_err();
        assert!(
            e.starts_with("no trailing stand-still: the recording moves for 5.00 s after its last stand-still (3.00-4.99 s; test)"),
            "{e}"
        );
    }

    #[test]
    fn scores_match_the_closed_form() {
        // out 3 m along x, back 3 m along y-shifted line: ends 0.4 m from the start
        let pts = [(0.0, 0.0), (3.0, 0.0), (3.0, 0.4), (0.0, 0.4)];
        let traj = Trajectory {
            t: vec![0.0, 1.0, 2.0, 3.0],
            states: pts
                .iter()
                .map(|&(x, y)| NavState {
                    p: Vector3::new(x, y, 0.3 * x),
                    ..NavState::default()
                })
                .collect(),
        };
        let w = LoopWindow {
            t_start_s: 0.0,
            t_end_s: 3.0,
        };
        let s = score_loop(&traj, &w, Some(6.0));
        assert!((s.loop_closure_m - 0.4).abs() < 1e-12);
        assert!((s.estimated_path_length_m - 6.4).abs() < 1e-12);
        assert!((s.loop_closure_pct - 100.0 * 0.4 / 6.0).abs() < 1e-12);
        assert_eq!(s.percent_of, PercentOf::RouteLength);
        assert!((s.path_length_error_m.unwrap() - 0.4).abs() < 1e-12);
        let s = score_loop(&traj, &w, None);
        assert_eq!(s.percent_of, PercentOf::EstimatedPathLength);
        assert!((s.loop_closure_pct - 100.0 * 0.4 / 6.4).abs() < 1e-12);
        assert_eq!(s.path_length_error_m, None);
    }

    #[test]
    fn end_point_scores_match_the_closed_form() {
        // out 4 m at 60 degrees from x, a left turn, 3 m: the end is (4, 3) m in the start's
        // frame; the estimate ends 0.2 m short along the second leg
        let h = 60f64.to_radians();
        let (u, v) = (
            Vector2::new(h.cos(), h.sin()),
            Vector2::new(-h.sin(), h.cos()),
        );
        let pts = [Vector2::zeros(), 4.0 * u, 4.0 * u + 2.8 * v];
        let traj = Trajectory {
            t: vec![0.0, 1.0, 2.0],
            states: pts
                .iter()
                .map(|p| NavState {
                    p: Vector3::new(p.x, p.y, 0.0),
                    ..NavState::default()
                })
                .collect(),
        };
        let w = LoopWindow {
            t_start_s: 0.0,
            t_end_s: 2.0,
        };
        let s = score_loop(&traj, &w, Some(10.0));
        let end = EndPoint {
            distance_m: 5.0,
            offset_m: Some([4.0, 3.0]),
        };
        let e = score_end_point(&traj, &s, &end).unwrap();
        assert!((e.initial_heading_rad.unwrap() - h).abs() < 1e-12);
        assert!((e.end_error_m.unwrap() - 0.2).abs() < 1e-12);
        assert!((e.end_error_pct.unwrap() - 2.0).abs() < 1e-10);
        let est = (16.0f64 + 2.8 * 2.8).sqrt();
        assert!((e.estimated_distance_m - est).abs() < 1e-12);
        assert!((e.end_error_lower_bound_m - (5.0 - est)).abs() < 1e-12);
        let off = e.estimated_offset_m.unwrap();
        assert!((off[0] - 4.0).abs() < 1e-12 && (off[1] - 2.8).abs() < 1e-12);
        // the distance alone: only the lower bound
        let e = score_end_point(
            &traj,
            &s,
            &EndPoint {
                offset_m: None,
                ..end
            },
        )
        .unwrap();
        assert_eq!((e.end_error_m, e.initial_heading_rad), (None, None));
        assert!(s.table2_value(Table2Metric::LoopClosure).is_some());
        // a path shorter than the heading's 3 m has no initial heading
        let short = LoopWindow {
            t_start_s: 0.0,
            t_end_s: 0.5,
        };
        let s = score_loop(&traj, &short, None);
        let err = score_end_point(&traj, &s, &end).unwrap_err();
        assert!(err.contains("shorter than the 3 m"), "{err}");
    }
}
