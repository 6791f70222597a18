//! An aligned trajectory and its dense truth as a report draws them: both horizontal
//! tracks (decimated) and the error at regular points along the truth's path, with the
//! distance travelled to each. Written into the result files of `footmark vicon-eval` and
//! `footmark score` so that `footmark report` draws the trial figure, the error against
//! distance and the error CDF from the file alone.
//!
//! Units: metres; the frame of the given positions (z-up), horizontal (x-y) components
//! only. Positions are rounded to 0.1 mm and errors to 1 µm to keep the files small.

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Spacing \[m\] of the scored points along the truth's horizontal path (a longer path
/// than [`MAX_POINTS`] times this gets a wider spacing).
pub const STEP_M: f64 = 0.5;
/// The most scored points kept per track.
pub const MAX_POINTS: usize = 400;
/// The most samples kept per drawn track (every k-th finite sample).
pub const MAX_TRACK_SAMPLES: usize = 600;

/// One point of a dense scoring: the aligned estimate and the truth at the same sample.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct DensePoint {
    /// Horizontal path length of the truth from its first finite sample to this one \[m\].
    pub distance_m: f64,
    /// The aligned estimate \[m\], x-y.
    pub estimate: [f64; 2],
    /// The truth \[m\], x-y.
    pub truth: [f64; 2],
    /// Horizontal error \[m\] (distance of the two, before rounding).
    pub error_m: f64,
}

/// An aligned estimate and its truth for the report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DenseTrack {
    /// Spacing of [`DenseTrack::points`] along the truth's path \[m\].
    pub step_m: f64,
    /// The aligned estimate's horizontal track \[m\] (finite samples, decimated).
    pub estimate_xy: Vec<[f64; 2]>,
    /// The truth's horizontal track \[m\] (finite samples, decimated).
    pub truth_xy: Vec<[f64; 2]>,
    /// The error at every `step_m` of the truth's path (the first sample at or past each
    /// multiple of `step_m`, both positions finite), in time order.
    pub points: Vec<DensePoint>,
}

fn round(x: f64, unit: f64) -> f64 {
    (x / unit).round() * unit
}

fn xy(p: &Vector3<f64>) -> [f64; 2] {
    [round(p.x, 1e-4), round(p.y, 1e-4)]
}

fn finite(p: &Vector3<f64>) -> bool {
    p.x.is_finite() && p.y.is_finite()
}

fn decimate(p: &[Vector3<f64>]) -> Vec<[f64; 2]> {
    let f: Vec<&Vector3<f64>> = p.iter().filter(|p| finite(p)).collect();
    let k = f.len().div_ceil(MAX_TRACK_SAMPLES).max(1);
    let mut out: Vec<[f64; 2]> = f.iter().step_by(k).map(|p| xy(p)).collect();
    if let Some(last) = f.last() {
        if !(f.len() - 1).is_multiple_of(k) {
            out.push(xy(last));
        }
    }
    out
}

impl DenseTrack {
    /// The track of `estimate` against `truth`, sample by sample (the same length; the
    /// estimate already aligned to the truth's frame; NaN rows are dropouts, skipped).
    /// The truth's path length adds up the horizontal steps between consecutive finite
    /// samples.
    pub fn new(estimate: &[Vector3<f64>], truth: &[Vector3<f64>]) -> Self {
        let n = estimate.len().min(truth.len());
        let mut dist = Vec::with_capacity(n);
        let (mut d, mut last): (f64, Option<Vector3<f64>>) = (0.0, None);
        for p in &truth[..n] {
            if finite(p) {
                if let Some(q) = last {
                    d += (p.xy() - q.xy()).norm();
                }
                last = Some(*p);
            }
            dist.push(d);
        }
        let step_m = STEP_M.max(d / MAX_POINTS as f64);
        let mut points = Vec::new();
        let mut next = 0.0;
        for i in 0..n {
            let (e, t) = (&estimate[i], &truth[i]);
            // 1 nm slack: the sums of many small steps fall just short of a multiple
            if !(finite(e) && finite(t)) || dist[i] < next - 1e-9 {
                continue;
            }
            points.push(DensePoint {
                distance_m: round(dist[i], 1e-4),
                estimate: xy(e),
                truth: xy(t),
                error_m: round((e.xy() - t.xy()).norm(), 1e-6),
            });
            next = ((dist[i] / step_m + 1e-9).floor() + 1.0) * step_m;
        }
        Self {
            step_m,
            estimate_xy: decimate(&estimate[..n]),
            truth_xy: decimate(&truth[..n]),
            points,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A straight 10 m truth at 1 cm spacing and an estimate 0.3 m to its side: points
    /// every 0.5 m (21 of them, the first at 0), each with error 0.3 m; a NaN dropout is
    /// skipped and does not add distance.
    #[test]
    fn points_every_step_along_the_truth() {
        let truth: Vec<Vector3<f64>> = (0..=1000)
            .map(|i| Vector3::new(i as f64 * 0.01, 0.0, 0.0))
            .collect();
        let mut est: Vec<Vector3<f64>> = truth.iter().map(|p| p + Vector3::y() * 0.3).collect();
        let mut truth_gap = truth.clone();
        truth_gap[120] = Vector3::repeat(f64::NAN);
        est[300] = Vector3::repeat(f64::NAN);
        let t = DenseTrack::new(&est, &truth_gap);
        assert_eq!(t.step_m, 0.5);
        assert_eq!(t.points.len(), 21);
        for (k, p) in t.points.iter().enumerate() {
            assert!((p.error_m - 0.3).abs() < 1e-6, "{p:?}");
            // sample 300 (3.0 m) has no estimate: the point is the next sample, 3.01 m
            let want = if k == 6 { 3.01 } else { 0.5 * k as f64 };
            assert!((p.distance_m - want).abs() < 1e-9, "{k}: {p:?}");
            assert_eq!(p.truth[1], 0.0);
        }
        // 1001 samples, 1000 finite truth samples: every 2nd kept, and the last
        assert_eq!(t.truth_xy.len(), 500 + 1);
        assert_eq!(t.truth_xy.last(), Some(&[10.0, 0.0]));
        assert_eq!(t.estimate_xy.len(), 501);
    }

    /// A 400 m path: the spacing widens to 1 m (MAX_POINTS points plus the one at 0).
    #[test]
    fn long_paths_widen_the_spacing() {
        let truth: Vec<Vector3<f64>> = (0..=4000)
            .map(|i| Vector3::new(i as f64 * 0.1, 0.0, 0.0))
            .collect();
        let t = DenseTrack::new(&truth, &truth);
        assert_eq!(t.step_m, 1.0);
        assert_eq!(t.points.len(), 401);
        assert!(t.points.iter().all(|p| p.error_m == 0.0));
        assert!(t.estimate_xy.len() <= MAX_TRACK_SAMPLES + 1);
    }
}
