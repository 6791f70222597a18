//! Sliding windows with running sums: O(1) work per sample.

use super::{mbgtd, Detector, DetectorKind};
use nalgebra::Vector3;

/// Running sums over a window: Σa, Σ|a|^2, Σ|w|^2.
#[derive(Clone, Copy)]
struct Sums {
    sa: Vector3<f64>,
    saa: f64,
    sww: f64,
}

impl Sums {
    fn over(a: &[Vector3<f64>], w: &[Vector3<f64>]) -> Self {
        let mut s = Self {
            sa: Vector3::zeros(),
            saa: 0.0,
            sww: 0.0,
        };
        for (a, w) in a.iter().zip(w) {
            s.sa += a;
            s.saa += a.norm_squared();
            s.sww += w.norm_squared();
        }
        s
    }
}

/// Windows between two exact re-summations (bounds the drift of the running sums).
const REFRESH: usize = 1024;

/// Calls `f(sums)` for every full window `k .. k+W`, `k = 0 ..= N-W`, in order.
fn for_each_window(
    a: &[Vector3<f64>],
    w: &[Vector3<f64>],
    win: usize,
    out: &mut Vec<f64>,
    f: impl Fn(&Sums) -> f64,
) {
    let n = a.len();
    let mut s = Sums::over(&a[..win], &w[..win]);
    for k in 0..=(n - win) {
        if k > 0 && k.is_multiple_of(REFRESH) {
            s = Sums::over(&a[k..k + win], &w[k..k + win]);
        }
        out.push(f(&s));
        if k + win < n {
            let (ao, wo, ai, wi) = (&a[k], &w[k], &a[k + win], &w[k + win]);
            s.sa += ai - ao;
            s.saa += ai.norm_squared() - ao.norm_squared();
            s.sww += wi.norm_squared() - wo.norm_squared();
        }
    }
}

pub(super) fn statistic(d: &Detector, a: &[Vector3<f64>], w: &[Vector3<f64>]) -> Vec<f64> {
    let n = a.len();
    let win = d.window;
    let mut out = Vec::with_capacity(n);
    let inv_w = 1.0 / win as f64;
    match d.kind {
        DetectorKind::Shoe => {
            let g = d.gravity;
            let ia = 1.0 / (d.sigma_a * d.sigma_a);
            let iw = 1.0 / (d.sigma_w * d.sigma_w);
            let wg2 = win as f64 * g * g;
            // Σ|a_i - g u|^2 = Σ|a_i|^2 - 2 g |Σa| + W g^2, u = Σa/|Σa|.
            for_each_window(a, w, win, &mut out, |s| {
                let acc = (s.saa - 2.0 * g * s.sa.norm() + wg2).max(0.0);
                (acc * ia + s.sww * iw) * inv_w
            });
        }
        DetectorKind::Ared => for_each_window(a, w, win, &mut out, |s| s.sww * inv_w),
        DetectorKind::Amvd => for_each_window(a, w, win, &mut out, |s| {
            // 1/W Σ|a_i - ā|^2 = Σ|a|^2/W - |Σa/W|^2
            (s.saa * inv_w - (s.sa * inv_w).norm_squared()).max(0.0)
        }),
        DetectorKind::Mbgtd => {
            for k in 0..=(n - win) {
                out.push(mbgtd::window_statistic(&a[k..k + win]));
            }
        }
    }
    let last = out.last().copied().unwrap_or(0.0);
    out.resize(n, last);
    out
}
