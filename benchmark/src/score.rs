//! Scores of one INS trajectory against the marker map: the paper's furthest-point 2D
//! error, the error at every marker visit, the RMSE over visits and the loop closure.

use crate::align::{align, FrameAlignment, PlanarTransform};
use crate::error::BenchError;
use crate::triggers::interp;
use footmark_core::Trajectory;
use nalgebra::Vector3;

/// One marker visit: which marker, when (IMU clock), and where it is in the map.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Visit {
    /// Marker id in the map.
    pub marker: u32,
    /// Time of the visit \[s\], IMU clock.
    pub t_s: f64,
    /// Marker position \[m\], map (navigation) frame, z-up.
    pub p_map: Vector3<f64>,
}

/// The 2D error at one visit.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct VisitError {
    /// Marker id.
    pub marker: u32,
    /// Time of the visit \[s\], IMU clock.
    pub t_s: f64,
    /// Aligned INS position at the visit \[m\], map frame.
    pub p_ins: Vector3<f64>,
    /// Horizontal (x-y) Euclidean error \[m\].
    pub error_m: f64,
}

/// Scores of one trajectory.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TrialScore {
    /// The frame alignment used.
    pub alignment: FrameAlignment,
    /// The INS-to-map transform found.
    pub transform: PlanarTransform,
    /// The paper's metric: the 2D error \[m\] at the visit of the marker furthest (in the
    /// map's xy plane) from the first visited marker.
    pub furthest_point_error_m: f64,
    /// The marker id of the furthest point.
    pub furthest_marker: u32,
    /// Root mean square of the 2D errors over all visits \[m\].
    pub rmse_m: f64,
    /// Mean of the 2D errors over all visits \[m\].
    pub mean_error_m: f64,
    /// Largest 2D error over the visits \[m\].
    pub max_error_m: f64,
    /// Loop closure \[m\]: the horizontal distance between the INS displacement from the
    /// first to the last visit and the map's (0 for a closed loop); frame-independent.
    pub loop_closure_m: f64,
    /// Route length between the first and last visit \[m\].
    pub path_length_m: f64,
    /// Loop closure as a percentage of the path length.
    pub loop_closure_pct: f64,
    /// Per visit, in visit order.
    pub visits: Vec<VisitError>,
}

/// Navigation-frame position \[m\] of `traj` at time `t` \[s\], linearly interpolated
/// (clamped to the first and last state).
pub fn position_at(traj: &Trajectory, t: f64) -> Vector3<f64> {
    let xs: Vec<f64> = traj.states.iter().map(|s| s.p.x).collect();
    let ys: Vec<f64> = traj.states.iter().map(|s| s.p.y).collect();
    let zs: Vec<f64> = traj.states.iter().map(|s| s.p.z).collect();
    Vector3::new(
        interp(&traj.t, &xs, t),
        interp(&traj.t, &ys, t),
        interp(&traj.t, &zs, t),
    )
}

/// Positions \[m\] of `traj` at several increasing or arbitrary times \[s\].
pub fn positions_at(traj: &Trajectory, t: &[f64]) -> Vec<Vector3<f64>> {
    t.iter().map(|&ti| position_at(traj, ti)).collect()
}

/// Scores INS positions at the visits (`ins`, INS frame, one per visit) against the
/// visits, after aligning them with `alignment`. `path_length_m` is the route length.
pub fn score_positions(
    ins: &[Vector3<f64>],
    visits: &[Visit],
    alignment: FrameAlignment,
    path_length_m: f64,
) -> Result<TrialScore, BenchError> {
    let map: Vec<Vector3<f64>> = visits.iter().map(|v| v.p_map).collect();
    let transform = align(alignment, ins, &map)?;
    let aligned: Vec<Vector3<f64>> = ins.iter().map(|p| transform.apply(p)).collect();
    let errs: Vec<VisitError> = visits
        .iter()
        .zip(&aligned)
        .map(|(v, p)| VisitError {
            marker: v.marker,
            t_s: v.t_s,
            p_ins: *p,
            error_m: (p.xy() - v.p_map.xy()).norm(),
        })
        .collect();
    let origin = map[0].xy();
    let mut far = 0;
    for (k, m) in map.iter().enumerate() {
        if (m.xy() - origin).norm() > (map[far].xy() - origin).norm() {
            far = k;
        }
    }
    let n = errs.len() as f64;
    let rmse = (errs.iter().map(|e| e.error_m * e.error_m).sum::<f64>() / n).sqrt();
    let mean = errs.iter().map(|e| e.error_m).sum::<f64>() / n;
    let max = errs.iter().map(|e| e.error_m).fold(0.0, f64::max);
    let last = map.len() - 1;
    let d_ins = ins[last].xy() - ins[0].xy();
    let d_map = map[last].xy() - map[0].xy();
    let loop_closure = if (map[last].xy() - map[0].xy()).norm() == 0.0 {
        d_ins.norm()
    } else {
        (aligned[last].xy() - aligned[0].xy() - d_map).norm()
    };
    Ok(TrialScore {
        alignment,
        transform,
        furthest_point_error_m: errs[far].error_m,
        furthest_marker: visits[far].marker,
        rmse_m: rmse,
        mean_error_m: mean,
        max_error_m: max,
        loop_closure_m: loop_closure,
        path_length_m,
        loop_closure_pct: if path_length_m > 0.0 {
            100.0 * loop_closure / path_length_m
        } else {
            f64::NAN
        },
        visits: errs,
    })
}

/// Scores a trajectory at the visits (times on the IMU clock).
pub fn score_trajectory(
    traj: &Trajectory,
    visits: &[Visit],
    alignment: FrameAlignment,
    path_length_m: f64,
) -> Result<TrialScore, BenchError> {
    if traj.is_empty() {
        return Err(BenchError::Alignment("the trajectory is empty".into()));
    }
    let t: Vec<f64> = visits.iter().map(|v| v.t_s).collect();
    score_positions(&positions_at(traj, &t), visits, alignment, path_length_m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use footmark_core::NavState;
    use nalgebra::Rotation2;

    fn hallway_visits() -> Vec<Visit> {
        let m = footmark_core::hallway::MARKERS;
        [0usize, 1, 2, 3, 4, 5, 4, 3, 2, 1, 0]
            .iter()
            .enumerate()
            .map(|(k, &i)| Visit {
                marker: i as u32 + 1,
                t_s: 10.0 * k as f64,
                p_map: m[i],
            })
            .collect()
    }

    /// A trajectory whose step length is 10 % short (a too-high threshold): scores match
    /// the closed form.
    #[test]
    fn short_steps_closed_form() {
        let visits = hallway_visits();
        // INS frame rotated by 0.7 rad; positions are 0.9 x the truth about marker 1
        let r = Rotation2::new(-0.7);
        let mut traj = Trajectory::default();
        for v in &visits {
            let q = r * (v.p_map.xy() * 0.9);
            traj.t.push(v.t_s);
            traj.states.push(NavState {
                p: Vector3::new(q.x, q.y, 0.0),
                ..Default::default()
            });
        }
        let s = score_trajectory(&traj, &visits, FrameAlignment::Causal, 140.0).unwrap();
        // causal: start on M1, heading exact (scaling keeps directions): error = 0.1 |m|
        assert!((s.transform.yaw_rad - 0.7).abs() < 1e-12);
        assert_eq!(s.furthest_marker, 6);
        let far: f64 = (50.0f64 * 50.0 + 20.0 * 20.0).sqrt();
        assert!((s.furthest_point_error_m - 0.1 * far).abs() < 1e-9);
        let expect_rmse = (visits
            .iter()
            .map(|v| (0.1 * v.p_map.xy().norm()).powi(2))
            .sum::<f64>()
            / 11.0)
            .sqrt();
        assert!((s.rmse_m - expect_rmse).abs() < 1e-9);
        // the loop closes exactly: the underestimate cancels (the paper's point)
        assert!(s.loop_closure_m < 1e-9);
        assert!(s.loop_closure_pct < 1e-9);
        // interpolation halfway between two visits
        let p = position_at(&traj, 5.0);
        let q = r * (Vector3::new(7.5, 0.0, 0.0).xy() * 0.9);
        assert!((p.xy() - q).norm() < 1e-12);
    }

    /// A drift at the end: loop closure is the end-point offset, independent of frame.
    #[test]
    fn loop_closure_is_frame_independent() {
        let visits = hallway_visits();
        let ins: Vec<Vector3<f64>> = visits
            .iter()
            .enumerate()
            .map(|(k, v)| v.p_map + Vector3::new(0.03 * k as f64, 0.04 * k as f64, 0.0))
            .collect();
        for a in [FrameAlignment::Causal, FrameAlignment::Umeyama2d] {
            let s = score_positions(&ins, &visits, a, 140.0).unwrap();
            assert!((s.loop_closure_m - 0.5).abs() < 1e-12);
            assert!((s.loop_closure_pct - 50.0 / 140.0).abs() < 1e-12);
            assert_eq!(s.alignment, a);
        }
        let s = score_positions(&ins, &visits, FrameAlignment::Umeyama2d, 140.0).unwrap();
        let c = score_positions(&ins, &visits, FrameAlignment::Causal, 140.0).unwrap();
        assert!(s.rmse_m <= c.rmse_m);
    }
}
