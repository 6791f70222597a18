//! Sliding windows with running sums: O(1) work per sample.

use super::{mbgtd, DetectorKind, Params};
use nalgebra::Vector3;

/// Running sums over a window: Σa, Σ|a|^2, Σ|w|^2.
#[derive(Clone, Copy)]
pub(super) struct Sums {
    sa: Vector3<f64>,
    saa: f64,
    sww: f64,
}

impl Sums {
    pub(super) fn over<'a>(
        a: impl IntoIterator<Item = &'a Vector3<f64>>,
        w: impl IntoIterator<Item = &'a Vector3<f64>>,
    ) -> Self {
        let mut s = Self {
            sa: Vector3::zeros(),
            saa: 0.0,
            sww: 0.0,
        };
        for (a, w) in a.into_iter().zip(w) {
            s.sa += a;
            s.saa += a.norm_squared();
            s.sww += w.norm_squared();
        }
        s
    }

    /// Moves the window one sample on: `ai`, `wi` enter, `ao`, `wo` leave.
    pub(super) fn slide(
        &mut self,
        ai: &Vector3<f64>,
        wi: &Vector3<f64>,
        ao: &Vector3<f64>,
        wo: &Vector3<f64>,
    ) {
        self.sa += ai - ao;
        self.saa += ai.norm_squared() - ao.norm_squared();
        self.sww += wi.norm_squared() - wo.norm_squared();
    }
}

/// Windows between two exact re-summations (bounds the drift of the running sums).
pub(super) const REFRESH: usize = 1024;

/// The statistic of one window from its sums (SHOE, ARED, AMVD; not MBGTD).
pub(super) struct Kernel {
    kind: DetectorKind,
    g: f64,
    ia: f64,
    iw: f64,
    wg2: f64,
    inv_w: f64,
}

impl Kernel {
    pub(super) fn new(d: &Params) -> Self {
        let win = d.window;
        let g = d.gravity;
        Self {
            kind: d.kind,
            g,
            ia: 1.0 / (d.sigma_a * d.sigma_a),
            iw: 1.0 / (d.sigma_w * d.sigma_w),
            wg2: win as f64 * g * g,
            inv_w: 1.0 / win as f64,
        }
    }

    pub(super) fn value(&self, s: &Sums) -> f64 {
        let inv_w = self.inv_w;
        match self.kind {
            // Σ|a_i - g u|^2 = Σ|a_i|^2 - 2 g |Σa| + W g^2, u = Σa/|Σa|.
            DetectorKind::Shoe => {
                let acc = (s.saa - 2.0 * self.g * s.sa.norm() + self.wg2).max(0.0);
                (acc * self.ia + s.sww * self.iw) * inv_w
            }
            DetectorKind::Ared => s.sww * inv_w,
            // 1/W Σ|a_i - ā|^2 = Σ|a|^2/W - |Σa/W|^2
            DetectorKind::Amvd => (s.saa * inv_w - (s.sa * inv_w).norm_squared()).max(0.0),
            DetectorKind::Mbgtd => f64::NAN,
        }
    }
}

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
            s.slide(&a[k + win], &w[k + win], &a[k], &w[k]);
        }
    }
}

pub(super) fn statistic(d: &Params, a: &[Vector3<f64>], w: &[Vector3<f64>]) -> Vec<f64> {
    let n = a.len();
    let win = d.window;
    let mut out = Vec::with_capacity(n);
    match d.kind {
        DetectorKind::Mbgtd => {
            for k in 0..=(n - win) {
                out.push(mbgtd::window_statistic(&a[k..k + win]));
            }
        }
        _ => {
            let kernel = Kernel::new(d);
            for_each_window(a, w, win, &mut out, |s| kernel.value(s));
        }
    }
    let last = out.last().copied().unwrap_or(0.0);
    out.resize(n, last);
    out
}
