//! Loop-closure ground truth: a trial that ends where it started. Start and end are the
//! leading and trailing stand-still of the recording (found from the IMU, the same for
//! every variant); the scores are the horizontal distance between the estimated
//! positions there, that distance in % of the route length (given, else the estimated
//! path length, labelled so), and the estimated path length against the route.

use crate::score::position_at;
use crate::triggers::PathLength;
use footmark_core::Trajectory;
use nalgebra::Vector3;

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

/// Finds the leading and trailing stand-still: the first and the last run of consecutive
/// samples with `stat < gamma` (a zero-velocity detector statistic and threshold) lasting
/// at least [`MIN_STAND_STILL_S`]. Errors say which one is missing.
pub fn find_loop_window(t: &[f64], stat: &[f64], gamma: f64) -> Result<LoopWindow, String> {
    let n = t.len().min(stat.len());
    let mut runs: Vec<(usize, usize)> = Vec::new();
    let mut i = 0;
    while i < n {
        if stat[i] < gamma {
            let s = i;
            while i < n && stat[i] < gamma {
                i += 1;
            }
            if t[i - 1] - t[s] >= MIN_STAND_STILL_S {
                runs.push((s, i - 1));
            }
        } else {
            i += 1;
        }
    }
    let (Some(&first), Some(&last)) = (runs.first(), runs.last()) else {
        return Err(format!(
            "no stand-still of at least {MIN_STAND_STILL_S} s (detector statistic below {gamma}): \
             a loop trial must start and end with the foot still"
        ));
    };
    if runs.len() < 2 {
        return Err(format!(
            "one stand-still only ({:.2}-{:.2} s): a loop trial must start and end with the foot still",
            t[first.0], t[first.1]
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
        let w = find_loop_window(&t, &stat, 0.5).unwrap();
        assert_eq!(w.t_start_s, t[199]);
        assert_eq!(w.t_end_s, t[800]);
        let e = find_loop_window(&t, &vec![1.0; 1000], 0.5).unwrap_err();
        assert!(e.contains("no stand-still of at least 1 s"), "{e}");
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
}
