//! Features of one window and their normalisation.
//!
//! - [`FeatureKind::Paper`]: the paper's `d_i = [a_k, w_k, ..., a_(k+K-1), w_(k+K-1)]`
//!   (specific force \[m/s^2\] then angular rate \[rad/s\], sensor frame), 6K values, each
//!   channel z-scored by a [`Normaliser`] fitted on the training windows.
//! - [`FeatureKind::UnitVectors`]: pyshoe's variant: each 3-vector a_k and w_k scaled to
//!   unit length (dimensionless), 6K values, no further normalisation.
//! - [`FeatureKind::Stats`]: rotation-invariant statistics and spectral band energies of
//!   |a| \[m/s^2\] and |w| \[rad/s\] (independent of how the sensor is mounted), z-scored.
//! - [`FeatureKind::Gait`]: three walk/run cues of the gait, rotation-invariant and z-scored
//!   (see [`GAIT_FEATURES`]): the impact (largest |a|), the swing time (how long the foot
//!   turns between two stances) and how fast |w| changes.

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
    /// Three gait cues: log peak |a|, median swing time, log mean rate of change of |omega|.
    Gait,
}

/// Names of [`FeatureKind::Gait`]'s features, in order:
/// - `ln_peak_accel`: `ln max |a|` over the window (|a| in m/s^2; running lands harder);
/// - `swing_s`: the median duration \[s\] of the window's complete swings (see
///   [`gait_swings`]); without a complete swing, the longest moving stretch (0 when the
///   foot never moves): running swings are shorter;
/// - `ln_gyro_change`: `ln` of the mean `|d|omega|/dt|` (rad/s^2) over the window.
///
/// Logarithms of values below 1e-6 take `ln 1e-6`.
pub const GAIT_FEATURES: [&str; 3] = ["ln_peak_accel", "swing_s", "ln_gyro_change"];

/// |omega| \[rad/s\] below which the (smoothed) foot counts as in stance for
/// [`gait_swings`].
pub const GAIT_STILL_RAD_S: f64 = 1.0;

/// Width \[s\] of the centred moving average of |omega| in [`gait_swings`].
pub const GAIT_SMOOTHING_S: f64 = 0.05;

/// Stances shorter than this \[s\] are taken as part of the swing in [`gait_swings`].
pub const GAIT_MIN_STANCE_S: f64 = 0.05;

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
            Self::Gait => "gait",
        }
    }

    /// Parses [`FeatureKind::name`].
    pub fn from_name(s: &str) -> Option<Self> {
        match s {
            "paper" => Some(Self::Paper),
            "unit_vectors" | "unit-vectors" => Some(Self::UnitVectors),
            "stats" => Some(Self::Stats),
            "gait" => Some(Self::Gait),
            _ => None,
        }
    }

    /// Length of the feature vector of a window of `k` samples.
    pub fn dim(self, k: usize) -> usize {
        match self {
            Self::Paper | Self::UnitVectors => 6 * k,
            Self::Stats => 2 * STATS_PER_SERIES + 2,
            Self::Gait => GAIT_FEATURES.len(),
        }
    }

    /// Period of the normalisation channels: feature `j` is scaled with channel
    /// `j % period` (6 for the flattened kinds, one per feature for statistics).
    fn norm_period(self, k: usize) -> usize {
        match self {
            Self::Paper | Self::UnitVectors => 6,
            Self::Stats | Self::Gait => self.dim(k),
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
            Self::Gait => gait_features(accel, gyro, rate_hz, out),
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

/// `ln max(x, 1e-6)`.
fn ln_floor(x: f64) -> f64 {
    x.max(1e-6).ln()
}

/// Appends [`GAIT_FEATURES`] of one window.
fn gait_features(accel: &[Vector3<f64>], gyro: &[Vector3<f64>], rate_hz: f64, out: &mut Vec<f64>) {
    let peak = accel.iter().map(|v| v.norm()).fold(0.0, f64::max);
    let wm: Vec<f64> = gyro.iter().map(|v| v.norm()).collect();
    let swings = gait_swings(&wm, rate_hz);
    let swing_s = if swings.complete_s.is_empty() {
        swings.longest_moving_s
    } else {
        median(&swings.complete_s)
    };
    let change = if wm.len() > 1 {
        wm.windows(2).map(|w| (w[1] - w[0]).abs()).sum::<f64>() / (wm.len() - 1) as f64 * rate_hz
    } else {
        0.0
    };
    out.extend_from_slice(&[ln_floor(peak), swing_s, ln_floor(change)]);
}

/// Median of a non-empty slice (mean of the middle two for an even count).
fn median(v: &[f64]) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    }
}

/// The swings of a window, from its |omega| series.
#[derive(Debug, Clone, PartialEq)]
pub struct GaitSwings {
    /// Durations \[s\] of the swings that start and end inside the window.
    pub complete_s: Vec<f64>,
    /// Duration \[s\] of the longest moving stretch, complete or cut by the window's ends
    /// (0 when the foot never moves).
    pub longest_moving_s: f64,
}

/// Swings in `wm` (|omega| \[rad/s\] at `rate_hz`): |omega| is smoothed by a centred
/// moving average `2 round(GAIT_SMOOTHING_S rate / 2) + 1` samples wide (shortened at the
/// ends); a sample is in stance while the average is below [`GAIT_STILL_RAD_S`]; stances of
/// fewer than `round(GAIT_MIN_STANCE_S rate)` samples join the swing around them. A
/// swing is a maximal moving stretch; it is complete when it neither starts at the
/// window's first sample nor ends at its last. Durations are sample counts / rate.
pub fn gait_swings(wm: &[f64], rate_hz: f64) -> GaitSwings {
    let n = wm.len();
    let h = (GAIT_SMOOTHING_S * rate_hz / 2.0).round() as usize;
    let min_stance = (GAIT_MIN_STANCE_S * rate_hz).round() as usize;
    let mut prefix = Vec::with_capacity(n + 1);
    prefix.push(0.0);
    for v in wm {
        prefix.push(prefix.last().copied().unwrap_or(0.0) + v);
    }
    let still: Vec<bool> = (0..n)
        .map(|i| {
            let (lo, hi) = (i.saturating_sub(h), (i + h + 1).min(n));
            (prefix[hi] - prefix[lo]) / ((hi - lo) as f64) < GAIT_STILL_RAD_S
        })
        .collect();
    // Maximal runs (still, begin, end), short stances turned into motion, neighbours merged.
    let mut runs: Vec<(bool, usize, usize)> = Vec::new();
    let mut begin = 0;
    for i in 1..=n {
        if i == n || still[i] != still[begin] {
            let s = still[begin] && i - begin >= min_stance;
            match runs.last_mut() {
                Some(last) if last.0 == s => last.2 = i,
                _ => runs.push((s, begin, i)),
            }
            begin = i;
        }
    }
    let dur = |r: &(bool, usize, usize)| (r.2 - r.1) as f64 / rate_hz;
    GaitSwings {
        complete_s: (runs.iter())
            .filter(|r| !r.0 && r.1 > 0 && r.2 < n)
            .map(dur)
            .collect(),
        longest_moving_s: runs.iter().filter(|r| !r.0).map(dur).fold(0.0, f64::max),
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

#[cfg(test)]
mod tests {
    use super::*;

    /// |omega| of `(value, samples)` pieces.
    fn series(pieces: &[(f64, usize)]) -> Vec<f64> {
        pieces
            .iter()
            .flat_map(|&(v, n)| std::iter::repeat_n(v, n))
            .collect()
    }

    #[test]
    fn swings_by_hand() {
        // 200 Hz: an 11-sample moving average (5 either side), stances of >= 10 samples.
        // Stance 40, swing 60 (samples 40..100), stance 40, swing 60, stance 40. Near a
        // step from 0 to 5 rad/s the average is 5 m / 11 with m swing samples in the
        // window: below 1 for m <= 2, so each swing reads from 3 samples before its first
        // sample to 3 after its last: 37..=102, 66 samples = 0.33 s.
        let w = series(&[(0.0, 40), (5.0, 60), (0.0, 40), (5.0, 60), (0.0, 40)]);
        let s = gait_swings(&w, 200.0);
        assert_eq!(s.complete_s.len(), 2);
        for d in &s.complete_s {
            assert!((d - 0.33).abs() < 1e-12, "{d}");
        }
        assert!((s.longest_moving_s - 0.33).abs() < 1e-12);
        // A 14-sample pause inside a swing reads still for only 8 samples (m <= 2 from 3
        // into the pause to 3 before its end): shorter than 10, so it joins the swing.
        let w = series(&[(0.0, 40), (5.0, 30), (0.0, 14), (5.0, 30), (0.0, 40)]);
        let s = gait_swings(&w, 200.0);
        assert_eq!(s.complete_s.len(), 1);
        // 37 ..= 116: the 60 moving samples and the pause, plus 3 before and 3 after.
        assert!((s.complete_s[0] - 0.4).abs() < 1e-12, "{:?}", s.complete_s);
        // A window that starts in a swing: that swing is not complete.
        let w = series(&[(5.0, 50), (0.0, 40), (5.0, 30), (0.0, 40)]);
        let s = gait_swings(&w, 200.0);
        assert_eq!(s.complete_s.len(), 1);
        // 87 ..= 122: 30 samples and 3 either side.
        assert!((s.complete_s[0] - 0.18).abs() < 1e-12, "{:?}", s.complete_s);
        // 0 ..= 52 (the first 50 samples and 3 after): 53 samples.
        assert!((s.longest_moving_s - 0.265).abs() < 1e-12);
        // Standing: no swing at all.
        let s = gait_swings(&vec![0.01; 400], 200.0);
        assert!(s.complete_s.is_empty());
        assert_eq!(s.longest_moving_s, 0.0);
    }

    #[test]
    fn gait_features_by_hand() {
        // |a| = 9.81 except one sample of norm 20; |omega| alternates 0, 1 rad/s (a swing
        // never completes: the smoothed |omega| stays near 0.5 < 1, so the whole window
        // is stance and the swing time is 0).
        let n = 400;
        let rate = 200.0;
        let mut accel = vec![Vector3::new(0.0, 0.0, 9.81); n];
        accel[123] = Vector3::new(12.0, 0.0, 16.0);
        let gyro: Vec<Vector3<f64>> = (0..n)
            .map(|i| Vector3::new(0.0, (i % 2) as f64, 0.0))
            .collect();
        let mut out = Vec::new();
        FeatureKind::Gait.extract_into(&accel, &gyro, rate, &mut out);
        assert_eq!(out.len(), FeatureKind::Gait.dim(n));
        assert!((out[0] - 20f64.ln()).abs() < 1e-12, "{}", out[0]);
        assert_eq!(out[1], 0.0);
        // mean |d|omega|/dt| = 1 rad/s per sample x 200 Hz.
        assert!((out[2] - 200f64.ln()).abs() < 1e-12, "{}", out[2]);
        // Still sensor: the logarithms floor at ln 1e-6.
        let mut out = Vec::new();
        FeatureKind::Gait.extract_into(
            &vec![Vector3::zeros(); 10],
            &vec![Vector3::zeros(); 10],
            rate,
            &mut out,
        );
        assert_eq!(out, vec![1e-6f64.ln(), 0.0, 1e-6f64.ln()]);
        // Rotation-invariant: the same window in another sensor frame.
        let r = nalgebra::Rotation3::from_euler_angles(0.3, -1.1, 2.0);
        let ra: Vec<_> = accel.iter().map(|v| r * v).collect();
        let rg: Vec<_> = gyro.iter().map(|v| r * v).collect();
        let (mut a, mut b) = (Vec::new(), Vec::new());
        FeatureKind::Gait.extract_into(&accel, &gyro, rate, &mut a);
        FeatureKind::Gait.extract_into(&ra, &rg, rate, &mut b);
        for (x, y) in a.iter().zip(&b) {
            assert!((x - y).abs() < 1e-9);
        }
        assert_eq!(FeatureKind::from_name("gait"), Some(FeatureKind::Gait));
        assert_eq!(FeatureKind::Gait.name(), "gait");
    }

    #[test]
    fn median_of_even_and_odd_counts() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 3.0, 2.0]), 2.5);
    }
}
