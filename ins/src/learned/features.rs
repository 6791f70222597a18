//! The learned detector's inputs per sample, from the IMU samples alone (no truth), and
//! their normaliser.
//!
//! [`InputSet::Invariant`] (3 inputs, independent of how the sensor is mounted):
//! `|a_k| / g - 1` (g = 9.80665 m/s^2; specific force \[m/s^2\]), `|w_k|` \[rad/s\], and
//! `log10` of the paper's sliding SHOE statistic at `k` ([`Detector::paper`]: W = 5,
//! dimensionless; a statistic of 0 is taken as 1e-12). [`InputSet::Axes`] adds the six
//! sensor-frame channels `a_k / g` and `w_k` \[rad/s\] (9 inputs).

use crate::adaptive::{AutoThreshold, AutoThresholdCentredStream, AutoThresholdError};
use crate::detect::{DetectError, Detector, StreamingDetector};
use crate::ImuLog;
use footmark_core::units::STANDARD_GRAVITY;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// Why the inputs of a recording cannot be computed.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// The SHOE statistic (a recording shorter than its window).
    #[error(transparent)]
    Detect(#[from] DetectError),
    /// The 1 s neighbourhood (a statistic with no valid value).
    #[error(transparent)]
    Auto(#[from] AutoThresholdError),
}

/// Which inputs the net reads per sample (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum InputSet {
    /// `|a|/g - 1`, `|w|`, `log10` SHOE: independent of the sensor's mounting.
    Invariant,
    /// The invariant inputs and the six sensor-frame channels.
    Axes,
    /// The invariant inputs and the statistic's place in its 1 s neighbourhood: `log10 s -
    /// log10 gamma_auto` (the automatic threshold's margin, [`AutoThreshold::default`]),
    /// `log10 s - lo` and `hi - lo` (lo, hi: least and greatest `log10 s` within the
    /// centred 1 s window).
    Context,
    /// [`InputSet::Context`] without the statistic's own level (`log10 s`): only where it
    /// sits against its neighbourhood, so the same for a sensor that is noisier or quieter
    /// by a constant factor.
    Relative,
}

impl InputSet {
    /// Inputs per sample.
    pub fn len(self) -> usize {
        match self {
            Self::Invariant => 3,
            Self::Axes => 9,
            Self::Context => 6,
            Self::Relative => 5,
        }
    }

    /// Never empty (for clippy's `len` without `is_empty`).
    pub fn is_empty(self) -> bool {
        false
    }

    /// Appends the inputs of one sample (`a` \[m/s^2\], `w` \[rad/s\], sensor frame; `shoe`
    /// = the paper's SHOE statistic of the sample) to `out`.
    pub fn push(self, a: &Vector3<f64>, w: &Vector3<f64>, shoe: f64, out: &mut Vec<f32>) {
        let g = STANDARD_GRAVITY;
        out.push((a.norm() / g - 1.0) as f32);
        out.push(w.norm() as f32);
        if self != Self::Relative {
            out.push(shoe.max(1e-12).log10() as f32);
        }
        if self == Self::Axes {
            out.extend(a.iter().map(|v| (v / g) as f32));
            out.extend(w.iter().map(|v| *v as f32));
        }
    }

    /// The inputs of every sample of `log`, row by row (`len()` values per sample); the 1 s
    /// windows of [`InputSet::Context`] are sized at `rate_hz` \[Hz\] (the model's).
    pub fn of_log(self, log: &ImuLog, rate_hz: f64) -> Result<Vec<f32>, InputError> {
        let shoe = Detector::paper().statistic(log)?;
        let mut out = Vec::with_capacity(log.len() * self.len());
        let ctx = if matches!(self, Self::Context | Self::Relative) {
            let [g, lo, hi] = neighbourhood();
            Some((
                g.thresholds(&shoe, rate_hz)?,
                lo.thresholds(&shoe, rate_hz)?,
                hi.thresholds(&shoe, rate_hz)?,
            ))
        } else {
            None
        };
        for (k, ((a, w), s)) in log.accel().iter().zip(log.gyro()).zip(&shoe).enumerate() {
            self.push(a, w, *s, &mut out);
            if let Some((g, lo, hi)) = &ctx {
                push_neighbourhood(*s, g[k], lo[k], hi[k], &mut out);
            }
        }
        Ok(out)
    }
}

/// The three automatic-threshold curves of the neighbourhood inputs: the default
/// threshold, the floor (fraction 0) and the ceiling (fraction 1).
fn neighbourhood() -> [AutoThreshold; 3] {
    let bound = |fraction| AutoThreshold {
        fraction,
        min_range_dec: 0.0,
        gentle: None,
        ..AutoThreshold::default()
    };
    [AutoThreshold::default(), bound(0.0), bound(1.0)]
}

/// The inputs sample by sample, in constant memory: the same values as
/// [`InputSet::of_log`], each known [`InputStream::lag_samples`] samples after its sample.
pub struct InputStream {
    set: InputSet,
    shoe: StreamingDetector,
    /// The neighbourhood's curves (threshold, floor, ceiling) for Context and Relative.
    auto: Option<[AutoThresholdCentredStream; 3]>,
    /// Samples whose inputs are not complete yet.
    pending: VecDeque<(Vector3<f64>, Vector3<f64>)>,
    /// Statistics whose neighbourhood is not complete yet.
    stats: VecDeque<f64>,
    fresh: Vec<f64>,
    curves: [Vec<f64>; 3],
}

impl InputStream {
    /// A stream of the inputs `set`, the neighbourhood's 1 s windows sized at `rate_hz`
    /// \[Hz\] (the model's rate, as [`InputSet::of_log`]).
    pub fn new(set: InputSet, rate_hz: f64) -> Result<Self, InputError> {
        let auto = match set {
            InputSet::Context | InputSet::Relative => {
                let [a, b, c] = neighbourhood();
                Some([
                    AutoThresholdCentredStream::new(a, rate_hz)?,
                    AutoThresholdCentredStream::new(b, rate_hz)?,
                    AutoThresholdCentredStream::new(c, rate_hz)?,
                ])
            }
            _ => None,
        };
        Ok(Self {
            set,
            // the paper's detector has a window in samples: never refused
            shoe: StreamingDetector::new(Detector::paper())?,
            auto,
            pending: VecDeque::new(),
            stats: VecDeque::new(),
            fresh: Vec::new(),
            curves: [Vec::new(), Vec::new(), Vec::new()],
        })
    }

    /// Samples between a sample's arrival and its inputs (the SHOE window's lag, and the
    /// neighbourhood's half window).
    pub fn lag_samples(&self) -> usize {
        self.shoe.lag_samples() + self.auto.as_ref().map_or(0, |a| a[0].lag_samples())
    }

    /// Feeds one sample; appends the inputs of every sample now complete to `out`.
    pub fn push(&mut self, a: Vector3<f64>, w: Vector3<f64>, out: &mut Vec<f32>) {
        self.pending.push_back((a, w));
        self.fresh.clear();
        self.shoe.push(a, w, &mut self.fresh);
        self.feed();
        self.emit(out);
    }

    /// Ends the input: appends the inputs of the samples still pending.
    pub fn finish(&mut self, out: &mut Vec<f32>) -> Result<(), InputError> {
        self.fresh.clear();
        self.shoe.finish(&mut self.fresh)?;
        self.feed();
        if let Some(auto) = &mut self.auto {
            for (s, c) in auto.iter_mut().zip(&mut self.curves) {
                s.finish(c)?;
            }
        }
        self.emit(out);
        Ok(())
    }

    /// Passes the new statistics on to the neighbourhood's curves.
    fn feed(&mut self) {
        for &s in &self.fresh {
            self.stats.push_back(s);
            if let Some(auto) = &mut self.auto {
                for (st, c) in auto.iter_mut().zip(&mut self.curves) {
                    st.push(s, c);
                }
            }
        }
    }

    fn emit(&mut self, out: &mut Vec<f32>) {
        match &self.auto {
            None => {
                while let Some(s) = self.stats.pop_front() {
                    let (a, w) = self.pending.pop_front().expect("one statistic per sample");
                    self.set.push(&a, &w, s, out);
                }
            }
            Some(_) => {
                // the three curves have the same lag: their values come out together
                let n = self.curves[0].len();
                for k in 0..n {
                    let s = self.stats.pop_front().expect("one threshold per statistic");
                    let (a, w) = self.pending.pop_front().expect("one statistic per sample");
                    let (g, lo, hi) = (self.curves[0][k], self.curves[1][k], self.curves[2][k]);
                    self.set.push(&a, &w, s, out);
                    push_neighbourhood(s, g, lo, hi, out);
                }
                for c in &mut self.curves {
                    c.clear();
                }
            }
        }
    }
}

/// The neighbourhood inputs of a statistic `s`: its margin over the threshold `g`, its
/// height over the floor `lo` and the range `hi - lo` (log10 units).
fn push_neighbourhood(s: f64, g: f64, lo: f64, hi: f64, out: &mut Vec<f32>) {
    let ls = s.max(1e-12).log10();
    let (g, lo, hi) = (g.log10(), lo.log10(), hi.log10());
    out.push((ls - g) as f32);
    out.push((ls - lo) as f32);
    out.push((hi - lo) as f32);
}

/// Per-input standardisation `(x - mean) / scale`, fitted on the training samples.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Normaliser {
    /// Mean of each input over the training samples.
    pub mean: Vec<f32>,
    /// Standard deviation of each input (1 where it is 0).
    pub scale: Vec<f32>,
}

impl Normaliser {
    /// Fits the mean and standard deviation of each of `n` inputs over the rows of `data`
    /// (sums in f64).
    pub fn fit(data: &[&[f32]], n: usize) -> Self {
        let mut s = vec![0.0f64; n];
        let mut s2 = vec![0.0f64; n];
        let mut count = 0usize;
        for d in data {
            for row in d.chunks_exact(n) {
                for (j, v) in row.iter().enumerate() {
                    s[j] += *v as f64;
                    s2[j] += (*v as f64) * (*v as f64);
                }
                count += 1;
            }
        }
        let c = count.max(1) as f64;
        let mean: Vec<f32> = s.iter().map(|v| (v / c) as f32).collect();
        let scale = (s.iter().zip(&s2))
            .map(|(a, b)| {
                let var = (b / c - (a / c) * (a / c)).max(0.0);
                let sd = var.sqrt() as f32;
                if sd > 0.0 {
                    sd
                } else {
                    1.0
                }
            })
            .collect();
        Self { mean, scale }
    }

    /// Standardises rows of inputs in place.
    pub fn apply(&self, data: &mut [f32]) {
        let n = self.mean.len();
        for row in data.chunks_exact_mut(n) {
            for ((v, m), s) in row.iter_mut().zip(&self.mean).zip(&self.scale) {
                *v = (*v - m) / s;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inputs_by_hand() {
        let mut out = Vec::new();
        let a = Vector3::new(0.0, 0.0, 2.0 * STANDARD_GRAVITY);
        let w = Vector3::new(3.0, 4.0, 0.0);
        InputSet::Axes.push(&a, &w, 1e5, &mut out);
        assert_eq!(out, vec![1.0, 5.0, 5.0, 0.0, 0.0, 2.0, 3.0, 4.0, 0.0]);
        out.clear();
        InputSet::Invariant.push(&a, &w, 0.0, &mut out);
        assert_eq!(out, vec![1.0, 5.0, -12.0]);
    }

    #[test]
    fn normaliser_standardises() {
        let d = [1.0f32, 10.0, 3.0, 10.0];
        let n = Normaliser::fit(&[&d], 2);
        assert_eq!(n.mean, vec![2.0, 10.0]);
        assert_eq!(n.scale, vec![1.0, 1.0]); // sd 1; the constant input keeps scale 1
        let mut x = d;
        n.apply(&mut x);
        assert_eq!(x, [-1.0, 0.0, 1.0, 0.0]);
    }
}
