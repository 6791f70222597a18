//! The suite's one foot speed from a dense truth ([`foot_speed`]) and the ground-truth
//! zero-velocity statistic built on it ([`truth_speed`]).

use super::DetectError;
use crate::ImuLog;
use nalgebra::Vector3;
use serde::Serialize;

/// Optional smoothing of the motion-capture positions before differentiation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Smoothing {
    /// Raw positions (the paper's choice).
    #[default]
    None,
    /// Centred moving average over `window` samples (odd). It never reaches across a
    /// dropout or a time gap: near the edge of a contiguous run the window shrinks
    /// symmetrically, so it stays centred (a straight line is left unchanged).
    MovingAverage {
        /// Window \[samples\], odd.
        window: usize,
    },
}

/// Speed \[m/s\] of the truth positions of `log` ([`ImuLog::truth`]) smoothed by a
/// centred moving average of `window` samples (made odd: `2 (window / 2) + 1`; shrunk
/// symmetrically at the ends of a run): [`foot_speed`], 3D, central differences between
/// neighbours, runs cut at dropouts and at the log's time gaps. NaN (unknown) at a
/// dropout sample: never stationary nor moving. Compare with a threshold in m/s.
pub fn truth_speed(log: &ImuLog, window: usize) -> Result<Vec<f64>, DetectError> {
    let p = log.truth().ok_or(DetectError::NoTruth)?;
    let half = window.max(1) / 2;
    let gaps: Vec<usize> = log.gaps().iter().map(|g| g.index).collect();
    Ok(foot_speed(
        log.t(),
        p,
        &gaps,
        &FootSpeed {
            horizontal: false,
            half_window_s: 0.0,
            smoothing: if half == 0 {
                Smoothing::None
            } else {
                Smoothing::MovingAverage {
                    window: 2 * half + 1,
                }
            },
        },
    ))
}

/// How [`foot_speed`] differentiates a dense truth.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct FootSpeed {
    /// The horizontal (x, y) speed instead of the 3D speed.
    pub horizontal: bool,
    /// Half-width \[s\] of the central difference: the difference is taken between the
    /// first and last samples of the run within `half_window_s` either side; when that
    /// is the sample itself (always when 0), between its two neighbours.
    pub half_window_s: f64,
    /// Smoothing of the positions before differentiation (within each run).
    pub smoothing: Smoothing,
}

/// The foot speed \[m/s\] of a dense truth at each sample: time stamps `t` \[s\],
/// positions `p` \[m\] (NaN rows = capture dropouts), `gap_after` the sorted indices of
/// samples that follow a time gap (as in [`ImuLog::gaps`]; empty: none). The suite's one
/// foot speed (motion-capture truth for tuning, dense-truth footprints).
///
/// The track is cut into contiguous runs (no NaN row, no gap between consecutive
/// samples); within each run, a central difference over [`FootSpeed::half_window_s`]
/// (one-sided at the run's two ends) of the optionally smoothed positions, using the
/// actual time stamps. Nothing reaches across a dropout or a gap: a sample next to a
/// dropout gets the difference on its own side.
///
/// **NaN means unknown speed**: a dropout sample, a run of a single sample, a zero or
/// negative time step. A NaN speed is never counted as stance nor as motion
/// ([`crate::tune::MocapTruth::zv`] is `None` there; a dense-truth stance is broken there). The
/// output has `min(t.len(), p.len())` samples.
pub fn foot_speed(t: &[f64], p: &[Vector3<f64>], gap_after: &[usize], o: &FootSpeed) -> Vec<f64> {
    let n = t.len().min(p.len());
    let mut speed = vec![f64::NAN; n];
    let valid = |i: usize| p[i].iter().all(|c| c.is_finite());
    let mut gi = 0;
    let mut i = 0;
    while i < n {
        if !valid(i) {
            i += 1;
            continue;
        }
        // A contiguous run [i, j): valid rows, no gap between consecutive samples.
        let mut j = i + 1;
        while gi < gap_after.len() && gap_after[gi] <= i {
            gi += 1;
        }
        while j < n && valid(j) && !(gi < gap_after.len() && gap_after[gi] == j) {
            j += 1;
        }
        run_speed(&t[i..j], &p[i..j], o, &mut speed[i..j]);
        i = j;
    }
    speed
}

/// Speeds of one contiguous run (left NaN when the run has a single sample).
fn run_speed(t: &[f64], p: &[Vector3<f64>], o: &FootSpeed, out: &mut [f64]) {
    let m = t.len();
    if m < 2 {
        return;
    }
    let smoothed: Vec<Vector3<f64>> = match o.smoothing {
        Smoothing::None => p.to_vec(),
        Smoothing::MovingAverage { window } => {
            let half = window / 2;
            // Prefix sums for O(m) averaging.
            let mut pre = Vec::with_capacity(m + 1);
            pre.push(Vector3::zeros());
            for (k, x) in p.iter().enumerate() {
                let next = pre[k] + x;
                pre.push(next);
            }
            (0..m)
                .map(|k| {
                    let h = half.min(k).min(m - 1 - k);
                    (pre[k + h + 1] - pre[k - h]) / (2 * h + 1) as f64
                })
                .collect()
        }
    };
    let hw = o.half_window_s;
    let (mut lo, mut hi) = (0usize, 0usize);
    for (k, out) in out.iter_mut().enumerate().take(m) {
        if hw > 0.0 {
            while t[k] - t[lo] > hw && lo < k {
                lo += 1;
            }
            while hi + 1 < m && t[hi + 1] - t[k] <= hw {
                hi += 1;
            }
        } else {
            (lo, hi) = (k, k);
        }
        let (a, b) = if lo == hi {
            (k.saturating_sub(1), (k + 1).min(m - 1))
        } else {
            (lo, hi)
        };
        let dt = t[b] - t[a];
        if dt > 0.0 {
            let d = smoothed[b] - smoothed[a];
            let dist = if o.horizontal {
                d.xy().norm()
            } else {
                d.norm()
            };
            *out = dist / dt;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// At a dropout the speed is NaN (unknown); its neighbours take the difference on
    /// their own side, never across it; a run of one sample and a zero time step are
    /// unknown too. Hand-computed values.
    #[test]
    fn dropouts_are_unknown_speed() {
        let nan = Vector3::repeat(f64::NAN);
        let t = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 7.0];
        let p = [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(3.0, 0.0, 4.0),
            nan,
            Vector3::new(9.0, 0.0, 0.0),
            nan,
            Vector3::new(0.0, 2.0, 0.0),
            Vector3::new(0.0, 5.0, 0.0),
            Vector3::new(0.0, 5.0, 0.0),
        ];
        let o = FootSpeed::default();
        let v = foot_speed(&t, &p, &[], &o);
        assert_eq!(v[0], 1.0);
        assert_eq!(v[1], 2.5); // |(3, 0, 4)| / 2 s
        assert_eq!(v[2], 20f64.sqrt()); // |(2, 0, 4)| / 1 s: one-sided, not across
        assert!(v[3].is_nan()); // the dropout
        assert!(v[4].is_nan()); // a run of one sample
        assert!(v[5].is_nan());
        assert_eq!(v[6], 3.0);
        assert_eq!(v[7], 3.0);
        assert!(v[8].is_nan()); // zero time step
                                // horizontal: the z step of sample 2 does not count
        let h = foot_speed(
            &t,
            &p,
            &[],
            &FootSpeed {
                horizontal: true,
                ..o
            },
        );
        assert_eq!(h[2], 2.0);
        // a time gap cuts the run like a dropout
        let g = foot_speed(&t[..3], &p[..3], &[2], &o);
        assert_eq!((g[0], g[1]), (1.0, 1.0));
        assert!(g[2].is_nan());
    }
}
