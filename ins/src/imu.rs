//! `ImuLog`: validated inertial samples (and optional motion-capture truth).

use nalgebra::Vector3;

/// Why a set of samples is not a valid [`ImuLog`]. Indices are 0-based sample indices.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ImuError {
    /// Fewer than two samples.
    #[error("at least 2 samples are needed, found {0}")]
    TooFewSamples(usize),
    /// The channel vectors have different lengths.
    #[error("channel '{channel}' has {found} samples, expected {expected}")]
    LengthMismatch {
        channel: &'static str,
        expected: usize,
        found: usize,
    },
    /// A NaN or infinite value in a channel (truth positions may be NaN: capture dropout).
    #[error("sample {index}: {channel} is not finite ({value})")]
    NonFinite {
        index: usize,
        channel: &'static str,
        value: f64,
    },
    /// Time stamps must be strictly increasing.
    #[error("sample {index}: time {t} s is not after the previous time {prev} s")]
    NonIncreasingTime { index: usize, prev: f64, t: f64 },
}

/// A gap in the time stamps: an interval longer than 1.5 times the median sample period.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Gap {
    /// Index of the sample after the gap.
    pub index: usize,
    /// Length of the interval [s].
    pub duration_s: f64,
}

/// Inertial samples of one sensor, validated on construction.
///
/// - `t`: time stamps [s], strictly increasing, finite.
/// - `accel`: specific force [m/s^2] in the sensor (body) frame, finite.
/// - `gyro`: angular rate [rad/s] in the sensor (body) frame, finite.
/// - `truth`: optional motion-capture positions [m] of the foot, one per sample, in the
///   capture system's frame; a NaN row marks a capture dropout (never infinite).
#[derive(Debug, Clone, PartialEq)]
pub struct ImuLog {
    t: Vec<f64>,
    accel: Vec<Vector3<f64>>,
    gyro: Vec<Vector3<f64>>,
    truth: Option<Vec<Vector3<f64>>>,
}

impl ImuLog {
    /// Validates and builds a log. See the type's documentation for units and frames.
    pub fn new(
        t: Vec<f64>,
        accel: Vec<Vector3<f64>>,
        gyro: Vec<Vector3<f64>>,
        truth: Option<Vec<Vector3<f64>>>,
    ) -> Result<Self, ImuError> {
        let n = t.len();
        if n < 2 {
            return Err(ImuError::TooFewSamples(n));
        }
        let check_len = |channel, found| {
            if found != n {
                Err(ImuError::LengthMismatch {
                    channel,
                    expected: n,
                    found,
                })
            } else {
                Ok(())
            }
        };
        check_len("accel", accel.len())?;
        check_len("gyro", gyro.len())?;
        if let Some(p) = &truth {
            check_len("truth", p.len())?;
        }
        for (i, &ti) in t.iter().enumerate() {
            if !ti.is_finite() {
                return Err(ImuError::NonFinite {
                    index: i,
                    channel: "time",
                    value: ti,
                });
            }
            if i > 0 && ti <= t[i - 1] {
                return Err(ImuError::NonIncreasingTime {
                    index: i,
                    prev: t[i - 1],
                    t: ti,
                });
            }
        }
        check_finite(&accel, "accel", false)?;
        check_finite(&gyro, "gyro", false)?;
        if let Some(p) = &truth {
            check_finite(p, "truth", true)?;
        }
        Ok(Self {
            t,
            accel,
            gyro,
            truth,
        })
    }

    /// Number of samples (at least 2).
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// Always false: a valid log has at least 2 samples.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Time stamps [s].
    pub fn t(&self) -> &[f64] {
        &self.t
    }

    /// Specific force [m/s^2], sensor frame.
    pub fn accel(&self) -> &[Vector3<f64>] {
        &self.accel
    }

    /// Angular rate [rad/s], sensor frame.
    pub fn gyro(&self) -> &[Vector3<f64>] {
        &self.gyro
    }

    /// Motion-capture foot positions [m] (capture frame), NaN rows for dropouts.
    pub fn truth(&self) -> Option<&[Vector3<f64>]> {
        self.truth.as_deref()
    }

    /// Duration from the first to the last time stamp [s].
    pub fn duration_s(&self) -> f64 {
        self.t[self.t.len() - 1] - self.t[0]
    }

    /// Median sample period [s].
    pub fn median_period_s(&self) -> f64 {
        let mut dt: Vec<f64> = self.t.windows(2).map(|w| w[1] - w[0]).collect();
        let mid = dt.len() / 2;
        let (_, m, _) = dt.select_nth_unstable_by(mid, f64::total_cmp);
        let upper = *m;
        if dt.len() % 2 == 1 {
            upper
        } else {
            let lower = dt[..mid].iter().copied().fold(f64::NEG_INFINITY, f64::max);
            0.5 * (lower + upper)
        }
    }

    /// Sample-rate estimate [Hz]: the inverse of the median period.
    pub fn rate_hz(&self) -> f64 {
        1.0 / self.median_period_s()
    }

    /// Intervals longer than 1.5 times the median period, in time order.
    pub fn gaps(&self) -> Vec<Gap> {
        let limit = 1.5 * self.median_period_s();
        self.t
            .windows(2)
            .enumerate()
            .filter_map(|(i, w)| {
                let d = w[1] - w[0];
                (d > limit).then_some(Gap {
                    index: i + 1,
                    duration_s: d,
                })
            })
            .collect()
    }

    /// A copy of samples `range` (truth included), for windows and train/test splits.
    pub fn slice(&self, range: std::ops::Range<usize>) -> Result<Self, ImuError> {
        let r = range.start.min(self.len())..range.end.min(self.len());
        Self::new(
            self.t[r.clone()].to_vec(),
            self.accel[r.clone()].to_vec(),
            self.gyro[r.clone()].to_vec(),
            self.truth.as_ref().map(|p| p[r].to_vec()),
        )
    }

    /// The same log with the truth positions replaced (or removed).
    pub fn with_truth(self, truth: Option<Vec<Vector3<f64>>>) -> Result<Self, ImuError> {
        Self::new(self.t, self.accel, self.gyro, truth)
    }
}

fn check_finite(v: &[Vector3<f64>], channel: &'static str, nan_ok: bool) -> Result<(), ImuError> {
    for (i, x) in v.iter().enumerate() {
        for &c in x.iter() {
            let bad = if nan_ok {
                c.is_infinite() || (c.is_nan() && !x.iter().all(|e| e.is_nan()))
            } else {
                !c.is_finite()
            };
            if bad {
                return Err(ImuError::NonFinite {
                    index: i,
                    channel,
                    value: c,
                });
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn log(t: Vec<f64>) -> Result<ImuLog, ImuError> {
        let n = t.len();
        ImuLog::new(
            t,
            vec![Vector3::zeros(); n],
            vec![Vector3::zeros(); n],
            None,
        )
    }

    #[test]
    fn rate_and_gaps() {
        let mut t: Vec<f64> = (0..100).map(|i| i as f64 * 0.005).collect();
        for x in t.iter_mut().skip(50) {
            *x += 0.02;
        }
        let l = log(t).unwrap();
        assert!((l.rate_hz() - 200.0).abs() < 1e-6);
        let g = l.gaps();
        assert_eq!(g.len(), 1);
        assert_eq!(g[0].index, 50);
        assert!((g[0].duration_s - 0.025).abs() < 1e-12);
    }

    #[test]
    fn rejects_bad_time() {
        assert_eq!(log(vec![0.0]), Err(ImuError::TooFewSamples(1)));
        assert!(matches!(
            log(vec![0.0, 1.0, 1.0]),
            Err(ImuError::NonIncreasingTime { index: 2, .. })
        ));
    }

    #[test]
    fn truth_nan_row_is_a_dropout_but_partial_nan_is_not() {
        let t = vec![0.0, 1.0];
        let z = vec![Vector3::zeros(); 2];
        let ok = vec![Vector3::zeros(), Vector3::repeat(f64::NAN)];
        assert!(ImuLog::new(t.clone(), z.clone(), z.clone(), Some(ok)).is_ok());
        let bad = vec![Vector3::zeros(), Vector3::new(0.0, f64::NAN, 1.0)];
        assert!(ImuLog::new(t, z.clone(), z, Some(bad)).is_err());
    }
}
