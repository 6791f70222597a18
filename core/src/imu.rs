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
    /// A value no sensor of its kind can produce (see [`ACCEL_LIMIT`], [`GYRO_LIMIT`]).
    #[error(
        "sample {index}: {channel} {value:e} {unit} is beyond any sensor (limit {limit:e} {unit})"
    )]
    Impossible {
        index: usize,
        channel: &'static str,
        value: f64,
        unit: &'static str,
        limit: f64,
    },
}

/// Largest specific-force component any accelerometer reports [m/s^2] (about 1,000 g;
/// shock sensors aside, MEMS ranges end at 400 g). Larger values are rejected.
pub const ACCEL_LIMIT: f64 = 1e4;

/// Largest angular-rate component any gyroscope reports [rad/s] (MEMS ranges end near
/// 70 rad/s; this leaves room for deg/s read as rad/s, which is flagged as a warning).
pub const GYRO_LIMIT: f64 = 1e4;

/// Lowest and highest plausible sample rates of an IMU recording [Hz].
pub const RATE_RANGE_HZ: (f64, f64) = (5.0, 1e5);

/// Longest interval between two samples accepted in a recording [s]: across a longer
/// one the filter would integrate the last reading for hours.
pub const MAX_GAP_S: f64 = 3600.0;

/// How bad a [`Finding`] is: an error stops a command; a warning is printed (stderr and
/// JSON) and becomes an error under `--strict`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    Error,
    Warning,
}

/// One result of [`ImuLog::plausibility`]: a property of the data no IMU recording has
/// (error) or that usually means a unit mistake (warning), with the sample it was found at.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Finding {
    pub severity: Severity,
    /// 0-based sample index, when the finding is about one sample.
    pub sample: Option<usize>,
    /// The cause, with the remedy when there is one.
    pub message: String,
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
        check_magnitude(&accel, "accel", "m/s^2", ACCEL_LIMIT)?;
        check_magnitude(&gyro, "gyro", "rad/s", GYRO_LIMIT)?;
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

    /// Physical plausibility of the recording as a whole, beyond what [`ImuLog::new`]
    /// enforces (finite values within sensor limits, increasing time):
    ///
    /// - errors: a median rate outside [`RATE_RANGE_HZ`] (time stamps in ms or ns read as
    ///   s), an interval longer than [`MAX_GAP_S`], a specific force that is exactly zero
    ///   throughout (no accelerometer records that: gravity is always there);
    /// - warnings (a unit mistake a user may still mean): a median specific-force
    ///   magnitude near 1 (the unit is g) or far from 9.81 m/s^2 otherwise, angular rates
    ///   above 35 rad/s (the unit is deg/s), intervals longer than 1 s.
    pub fn plausibility(&self) -> Vec<Finding> {
        let mut out = Vec::new();
        let err = |sample, message| Finding {
            severity: Severity::Error,
            sample,
            message,
        };
        let warn = |sample, message| Finding {
            severity: Severity::Warning,
            sample,
            message,
        };
        let rate = self.rate_hz();
        let (lo, hi) = RATE_RANGE_HZ;
        if !(lo..=hi).contains(&rate) {
            let hint = if rate < lo && (lo..=hi).contains(&(rate * 1e3)) {
                " (time stamps in ms? CSV: give --time-unit ms or `time [ms]` in the header; .mat: store ts in s)"
            } else if rate < lo && (lo..=hi).contains(&(rate * 1e6)) {
                " (time stamps in us? CSV: give --time-unit us; .mat: store ts in s)"
            } else if rate < lo && (lo..=hi).contains(&(rate * 1e9)) {
                " (time stamps in ns? CSV: give --time-unit ns; .mat: store ts in s)"
            } else {
                ""
            };
            out.push(err(
                None,
                format!(
                    "median sample rate {rate:.6} Hz is outside the {lo}-{hi} Hz of an IMU{hint}"
                ),
            ));
        }
        let mut worst: Option<(usize, f64)> = None;
        let mut longest = 1.0;
        for (i, w) in self.t.windows(2).enumerate() {
            let d = w[1] - w[0];
            if d > longest {
                longest = d;
                worst = Some((i + 1, d));
            }
        }
        if let Some((i, d)) = worst {
            if d > MAX_GAP_S {
                out.push(err(
                    Some(i),
                    format!(
                        "a gap of {d} s in the time stamps (longer than {MAX_GAP_S} s): the \
                         filter would integrate across it; split the recording"
                    ),
                ));
            } else {
                out.push(warn(
                    Some(i),
                    format!(
                        "a gap of {d:.3} s in the time stamps: the filter integrates across it"
                    ),
                ));
            }
        }
        if self.accel.iter().all(|a| *a == Vector3::zeros()) {
            out.push(err(
                None,
                "the specific force is zero in every sample: no accelerometer at rest or in \
                 motion reads that (gravity is always there)"
                    .into(),
            ));
        } else {
            let mut m: Vec<f64> = self.accel.iter().map(|a| a.norm()).collect();
            let mid = m.len() / 2;
            let (_, med, _) = m.select_nth_unstable_by(mid, f64::total_cmp);
            let med = *med;
            if (0.5..=2.0).contains(&med) {
                out.push(warn(
                    None,
                    format!(
                        "median specific-force magnitude {med:.3} is near 1: the unit looks \
                         like g, not m/s^2 (give --accel-unit g, or `ax [g]` in the header)"
                    ),
                ));
            } else if !(4.0..=25.0).contains(&med) {
                out.push(warn(
                    None,
                    format!(
                        "median specific-force magnitude {med:.3} m/s^2 is far from gravity \
                         (9.81 m/s^2): check the unit and the data"
                    ),
                ));
            }
        }
        if let Some((i, w)) = self
            .gyro
            .iter()
            .enumerate()
            .map(|(i, g)| (i, g.amax()))
            .max_by(|a, b| a.1.total_cmp(&b.1))
        {
            if w > 35.0 {
                out.push(warn(
                    Some(i),
                    format!(
                        "angular rate {w:.1} rad/s is beyond a human foot (about 35 rad/s): \
                         the unit looks like deg/s (give --gyro-unit deg, or `gx [deg/s]`)"
                    ),
                ));
            }
        }
        out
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

fn check_magnitude(
    v: &[Vector3<f64>],
    channel: &'static str,
    unit: &'static str,
    limit: f64,
) -> Result<(), ImuError> {
    for (i, x) in v.iter().enumerate() {
        if let Some(&c) = x.iter().find(|c| c.abs() > limit) {
            return Err(ImuError::Impossible {
                index: i,
                channel,
                value: c,
                unit,
                limit,
            });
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

    fn walk(n: usize, dt: f64, a: f64, w: f64) -> ImuLog {
        ImuLog::new(
            (0..n).map(|i| i as f64 * dt).collect(),
            (0..n)
                .map(|i| Vector3::new(0.1 * (i as f64).sin(), 0.0, a))
                .collect(),
            (0..n).map(|_| Vector3::new(w, 0.0, 0.0)).collect(),
            None,
        )
        .unwrap()
    }

    fn severities(l: &ImuLog) -> Vec<(Severity, String)> {
        l.plausibility()
            .into_iter()
            .map(|f| (f.severity, f.message))
            .collect()
    }

    #[test]
    fn plausible_recording_has_no_findings() {
        assert!(walk(400, 0.005, 9.81, 1.0).plausibility().is_empty());
    }

    #[test]
    fn impossible_magnitudes_are_errors_at_construction() {
        let t = vec![0.0, 0.005];
        let z = vec![Vector3::zeros(); 2];
        let g = vec![Vector3::zeros(), Vector3::new(0.0, 1e308, 0.0)];
        assert!(matches!(
            ImuLog::new(t, z.clone(), g, None),
            Err(ImuError::Impossible {
                index: 1,
                channel: "gyro",
                ..
            })
        ));
    }

    #[test]
    fn unit_mistakes_are_found() {
        // time in ms read as s: 0.2 Hz
        let f = severities(&walk(100, 5.0, 9.81, 1.0));
        assert!(f
            .iter()
            .any(|(s, m)| *s == Severity::Error && m.contains("--time-unit ms")));
        // ns read as s
        let f = severities(&walk(100, 5e6, 9.81, 1.0));
        assert!(f.iter().any(|(_, m)| m.contains("--time-unit ns")), "{f:?}");
        // accel in g
        let f = severities(&walk(400, 0.005, 1.0, 1.0));
        assert_eq!(f.len(), 1);
        assert_eq!(f[0].0, Severity::Warning);
        assert!(f[0].1.contains("looks like g"));
        // gyro in deg/s
        let f = severities(&walk(400, 0.005, 9.81, 200.0));
        assert!(f[0].1.contains("deg/s"), "{f:?}");
        // all-zero IMU
        let n = 400;
        let zero = ImuLog::new(
            (0..n).map(|i| i as f64 * 0.005).collect(),
            vec![Vector3::zeros(); n],
            vec![Vector3::zeros(); n],
            None,
        )
        .unwrap();
        let f = severities(&zero);
        assert!(f
            .iter()
            .any(|(s, m)| *s == Severity::Error && m.contains("zero")));
    }

    #[test]
    fn long_gap_is_an_error_short_one_a_warning() {
        let mut l = walk(400, 0.005, 9.81, 1.0);
        for x in l.t.iter_mut().skip(200) {
            *x += 1e6;
        }
        let f = l.plausibility();
        assert_eq!(f.len(), 1);
        assert_eq!(f[0].severity, Severity::Error);
        assert_eq!(f[0].sample, Some(200));
        let mut l = walk(400, 0.005, 9.81, 1.0);
        for x in l.t.iter_mut().skip(200) {
            *x += 2.0;
        }
        assert_eq!(l.plausibility()[0].severity, Severity::Warning);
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
