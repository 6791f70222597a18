//! Ground-truth zero-velocity statistic: the speed of the motion-capture track.

use super::DetectError;
use crate::ImuLog;

/// Speed \[m/s\] of the truth positions smoothed by a centred moving average of `window`
/// samples (shrunk symmetrically at the ends), by forward differences over the time stamps; the last
/// sample repeats the previous speed. A sample next to a dropout (NaN truth row) gets
/// `+inf` (never stationary). Compare with a threshold in m/s.
pub fn truth_speed(log: &ImuLog, window: usize) -> Result<Vec<f64>, DetectError> {
    let p = log.truth().ok_or(DetectError::NoTruth)?;
    let t = log.t();
    let n = p.len();
    let half = window.max(1) / 2;
    let smooth: Vec<_> = (0..n)
        .map(|i| {
            let h = half.min(i).min(n - 1 - i);
            let (lo, hi) = (i - h, i + h + 1);
            let s = p[lo..hi]
                .iter()
                .fold(nalgebra::Vector3::zeros(), |s, x| s + x);
            s / (hi - lo) as f64
        })
        .collect();
    let mut v: Vec<f64> = (0..n - 1)
        .map(|i| {
            let d = (smooth[i + 1] - smooth[i]).norm() / (t[i + 1] - t[i]);
            if d.is_nan() {
                f64::INFINITY
            } else {
                d
            }
        })
        .collect();
    let last = v.last().copied().unwrap_or(f64::INFINITY);
    v.push(last);
    Ok(v)
}
