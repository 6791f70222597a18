//! Features of one window and their normalisation.
//!
//! - [`FeatureKind::Paper`]: the paper's `d_i = [a_k, w_k, ..., a_(k+K-1), w_(k+K-1)]`
//!   (specific force \[m/s^2\] then angular rate \[rad/s\], sensor frame), 6K values, each
//!   channel z-scored by a [`Normaliser`] fitted on the training windows.
//! - [`FeatureKind::UnitVectors`]: pyshoe's variant: each 3-vector a_k and w_k scaled to
//!   unit length (dimensionless), 6K values, no further normalisation.
//! - [`FeatureKind::Stats`]: rotation-invariant statistics and spectral band energies of
//!   |a| \[m/s^2\] and |w| \[rad/s\] (independent of how the sensor is mounted), z-scored.

use super::matrix::FeatureMatrix;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Which features a window is described by (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FeatureKind {
    /// The paper's flattened `[a, omega]` samples, per-channel z-scored.
    Paper,
    /// pyshoe's flattened unit-length `a` and `omega` samples.
    UnitVectors,
    /// Rotation-invariant statistics and band energies of |a| and |omega|.
    Stats,
}

/// Frequency bands \[Hz\] whose share of the spectral energy [`FeatureKind::Stats`] reports.
pub const STATS_BANDS_HZ: [(f64, f64); 6] = [
    (0.5, 1.5),
    (1.5, 2.5),
    (2.5, 4.0),
    (4.0, 6.0),
    (6.0, 10.0),
    (10.0, 20.0),
];

/// Statistics per magnitude series in [`FeatureKind::Stats`].
const STATS_PER_SERIES: usize = 10 + STATS_BANDS_HZ.len();

impl FeatureKind {
    /// Name used on the command line and in model files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Paper => "paper",
            Self::UnitVectors => "unit_vectors",
            Self::Stats => "stats",
        }
    }

    /// Parses [`FeatureKind::name`].
    pub fn from_name(s: &str) -> Option<Self> {
        match s {
            "paper" => Some(Self::Paper),
            "unit_vectors" | "unit-vectors" => Some(Self::UnitVectors),
            "stats" => Some(Self::Stats),
            _ => None,
        }
    }

    /// Length of the feature vector of a window of `k` samples.
    pub fn dim(self, k: usize) -> usize {
        match self {
            Self::Paper | Self::UnitVectors => 6 * k,
            Self::Stats => 2 * STATS_PER_SERIES + 2,
        }
    }

    /// Period of the normalisation channels: feature `j` is scaled with channel
    /// `j % period` (6 for the flattened kinds, one per feature for statistics).
    fn norm_period(self, k: usize) -> usize {
        match self {
            Self::Paper | Self::UnitVectors => 6,
            Self::Stats => self.dim(k),
        }
    }

    /// Whether a normaliser is fitted (false for [`FeatureKind::UnitVectors`]).
    pub fn normalised(self) -> bool {
        !matches!(self, Self::UnitVectors)
    }

    /// Appends the features of the window `accel[..]`, `gyro[..]` (equal lengths, the
    /// window's K samples at `rate_hz`) to `out`.
    pub fn extract_into(
        self,
        accel: &[Vector3<f64>],
        gyro: &[Vector3<f64>],
        rate_hz: f64,
        out: &mut Vec<f64>,
    ) {
        match self {
            Self::Paper => {
                for (a, w) in accel.iter().zip(gyro) {
                    out.extend_from_slice(&[a.x, a.y, a.z, w.x, w.y, w.z]);
                }
            }
            Self::UnitVectors => {
                let unit = |v: &Vector3<f64>| {
                    let n = v.norm();
                    if n > 0.0 {
                        v / n
                    } else {
                        *v
                    }
                };
                for (a, w) in accel.iter().zip(gyro) {
                    let (a, w) = (unit(a), unit(w));
                    out.extend_from_slice(&[a.x, a.y, a.z, w.x, w.y, w.z]);
                }
            }
            Self::Stats => {
                let am: Vec<f64> = accel.iter().map(|v| v.norm()).collect();
                let wm: Vec<f64> = gyro.iter().map(|v| v.norm()).collect();
                series_stats(&am, rate_hz, out);
                series_stats(&wm, rate_hz, out);
                // Variation of the specific-force direction (gravity direction while
                // still): mean angle [rad] from the window's mean direction, and the
                // share of samples with |omega| < 0.5 rad/s (a stance proxy).
                let mean_dir = accel
                    .iter()
                    .fold(Vector3::zeros(), |s, v| s + v)
                    .try_normalize(1e-12)
                    .unwrap_or_else(Vector3::z);
                let n = accel.len().max(1) as f64;
                let ang = accel
                    .iter()
                    .map(|v| {
                        let c = v.try_normalize(1e-12).map_or(1.0, |u| u.dot(&mean_dir));
                        c.clamp(-1.0, 1.0).acos()
                    })
                    .sum::<f64>()
                    / n;
                let still = wm.iter().filter(|&&w| w < 0.5).count() as f64 / n;
                out.push(ang);
                out.push(still);
            }
        }
    }

    /// Features of the windows of `k` samples starting at `starts` (each must fit).
    pub fn extract(
        self,
        accel: &[Vector3<f64>],
        gyro: &[Vector3<f64>],
        rate_hz: f64,
        k: usize,
        starts: &[usize],
    ) -> FeatureMatrix {
        let dim = self.dim(k);
        let mut data = Vec::with_capacity(dim * starts.len());
        for &s in starts {
            let e = (s + k).min(accel.len()).min(gyro.len());
            self.extract_into(&accel[s..e], &gyro[s..e], rate_hz, &mut data);
        }
        FeatureMatrix::from_data(dim, data).unwrap_or_else(|| FeatureMatrix::new(dim))
    }
}

/// Mean, std, min, max, 10/50/90th percentiles, mean |difference| [unit/sample], RMS,
/// dominant frequency \[Hz\], and the share of the (mean-removed) spectral energy in each
/// of [`STATS_BANDS_HZ`] (plain DFT).
fn series_stats(x: &[f64], rate_hz: f64, out: &mut Vec<f64>) {
    let n = x.len();
    let nf = n.max(1) as f64;
    let mean = x.iter().sum::<f64>() / nf;
    let var = x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / nf;
    let mut sorted = x.to_vec();
    sorted.sort_by(f64::total_cmp);
    let pct = |p: f64| {
        if sorted.is_empty() {
            0.0
        } else {
            sorted[((p * (n - 1) as f64).round() as usize).min(n - 1)]
        }
    };
    let mad = x.windows(2).map(|w| (w[1] - w[0]).abs()).sum::<f64>() / nf;
    let rms = (x.iter().map(|v| v * v).sum::<f64>() / nf).sqrt();
    // One-sided power spectrum of the mean-removed series.
    let half = n / 2;
    let mut power = vec![0.0; half + 1];
    let twiddle: Vec<(f64, f64)> = (0..n)
        .map(|q| (2.0 * std::f64::consts::PI * q as f64 / nf).sin_cos())
        .collect();
    for (m, p) in power.iter_mut().enumerate().skip(1) {
        let (mut re, mut im) = (0.0, 0.0);
        let mut q = 0usize;
        for v in x {
            let (s, c) = twiddle[q];
            re += (v - mean) * c;
            im -= (v - mean) * s;
            q += m;
            if q >= n {
                q -= n;
            }
        }
        *p = re * re + im * im;
    }
    let total: f64 = power.iter().sum::<f64>().max(1e-300);
    let df = rate_hz / nf;
    let dominant = power
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .map_or(0.0, |(m, _)| m as f64 * df);
    out.extend_from_slice(&[
        mean,
        var.sqrt(),
        pct(0.0),
        pct(1.0),
        pct(0.1),
        pct(0.5),
        pct(0.9),
        mad,
        rms,
        dominant,
    ]);
    for &(lo, hi) in &STATS_BANDS_HZ {
        let e: f64 = power
            .iter()
            .enumerate()
            .filter(|(m, _)| {
                let f = *m as f64 * df;
                f >= lo && f < hi
            })
            .map(|(_, p)| p)
            .sum();
        out.push(e / total);
    }
}

/// Per-channel affine normalisation `(x - mean) / scale`, fitted on training features.
/// Feature `j` uses channel `j % mean.len()`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Normaliser {
    /// Channel means (feature units).
    pub mean: Vec<f64>,
    /// Channel standard deviations (feature units; 1 where a channel is constant).
    pub scale: Vec<f64>,
}

impl Normaliser {
    /// The identity (for features that are not normalised), with `period` channels.
    pub fn identity(period: usize) -> Self {
        Self {
            mean: vec![0.0; period.max(1)],
            scale: vec![1.0; period.max(1)],
        }
    }

    /// Fits channel means and standard deviations on `x` for features of `kind` with
    /// windows of `k` samples (identity for kinds that are not normalised).
    pub fn fit(kind: FeatureKind, k: usize, x: &FeatureMatrix) -> Self {
        let period = kind.norm_period(k);
        if !kind.normalised() {
            return Self::identity(period);
        }
        let mut sum = vec![0.0; period];
        let mut sum2 = vec![0.0; period];
        let mut count = vec![0usize; period];
        for r in 0..x.rows() {
            for (j, &v) in x.row(r).iter().enumerate() {
                let c = j % period;
                sum[c] += v;
                count[c] += 1;
            }
        }
        let mean: Vec<f64> = sum
            .iter()
            .zip(&count)
            .map(|(s, &n)| if n > 0 { s / n as f64 } else { 0.0 })
            .collect();
        for r in 0..x.rows() {
            for (j, &v) in x.row(r).iter().enumerate() {
                let c = j % period;
                sum2[c] += (v - mean[c]).powi(2);
            }
        }
        let scale = sum2
            .iter()
            .zip(&count)
            .map(|(s, &n)| {
                let sd = if n > 0 { (s / n as f64).sqrt() } else { 0.0 };
                if sd > 1e-12 && sd.is_finite() {
                    sd
                } else {
                    1.0
                }
            })
            .collect();
        Self { mean, scale }
    }

    /// Normalises one feature vector in place.
    pub fn apply_row(&self, row: &mut [f64]) {
        let p = self.mean.len().max(1);
        for (j, v) in row.iter_mut().enumerate() {
            let c = j % p;
            *v = (*v - self.mean.get(c).copied().unwrap_or(0.0))
                / self.scale.get(c).copied().unwrap_or(1.0);
        }
    }

    /// Normalises every row of `x` in place.
    pub fn apply(&self, x: &mut FeatureMatrix) {
        for r in 0..x.rows() {
            self.apply_row(x.row_mut(r));
        }
    }
}
