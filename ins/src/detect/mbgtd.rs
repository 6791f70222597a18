//! pyshoe's memory-based graph theoretic detector on one window.

use nalgebra::Vector3;

/// The largest, over splits `s < t` of the window, of the sum of distances \[m/s^2\]
/// between `a[0..=s]` and `a[t..W]`, divided by `(t - s) (W - t + 1)` (pyshoe's
/// normalisation). 0 for a constant window.
pub(super) fn window_statistic(a: &[Vector3<f64>]) -> f64 {
    let win = a.len();
    let mut best = 0.0f64;
    for s in 0..win.saturating_sub(1) {
        for t in (s + 1)..win {
            let mut dist = 0.0;
            for ai in &a[..=s] {
                for aj in &a[t..] {
                    dist += (ai - aj).norm();
                }
            }
            best = best.max(dist / ((t - s) * (win - t + 1)) as f64);
        }
    }
    best
}
