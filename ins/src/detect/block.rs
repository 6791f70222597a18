//! pyshoe's non-overlapping blocks of W samples (same arithmetic order as pyshoe).

use super::{mbgtd, DetectorKind, Params};
use nalgebra::Vector3;

pub(super) fn statistic(d: &Params, a: &[Vector3<f64>], w: &[Vector3<f64>]) -> Vec<f64> {
    let n = a.len();
    let win = d.window;
    let mut out = vec![0.0; n];
    let mut k = 0;
    while k + win <= n {
        let t = block_value(d, &a[k..k + win], &w[k..k + win]);
        out[k..k + win].fill(t);
        k += win;
    }
    out
}

/// The statistic of one block (`ab`, `wb`: its W samples), written to all its samples.
pub(super) fn block_value(d: &Params, ab: &[Vector3<f64>], wb: &[Vector3<f64>]) -> f64 {
    let inv_a = 1.0 / (d.sigma_a * d.sigma_a);
    let inv_w = 1.0 / (d.sigma_w * d.sigma_w);
    let wf = ab.len() as f64;
    let t = match d.kind {
        DetectorKind::Shoe => {
            let mean = ab.iter().fold(Vector3::zeros(), |s, x| s + x) / wf;
            let u = mean * (d.gravity / mean.norm());
            let mut t = 0.0;
            for (ai, wi) in ab.iter().zip(wb) {
                t += inv_a * (ai - u).norm_squared();
                t += inv_w * wi.norm_squared();
            }
            t
        }
        DetectorKind::Ared => wb.iter().map(|x| x.norm_squared()).sum(),
        DetectorKind::Amvd => {
            let mean = ab.iter().fold(Vector3::zeros(), |s, x| s + x) / wf;
            ab.iter().map(|x| (x - mean).norm_squared()).sum()
        }
        DetectorKind::Mbgtd => wf * mbgtd::window_statistic(ab),
    };
    t / wf
}
