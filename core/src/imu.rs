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
        /// The channel (`accel`, `gyro`, `truth`).
        channel: &'static str,
        /// Samples of the time stamps.
        expected: usize,
        /// Samples of the channel.
        found: usize,
    },
    /// A NaN or infinite value in a channel (truth positions may be NaN: capture dropout).
    #[error("sample {index}: {channel} is not finite ({value})")]
    NonFinite {
        /// The sample index.
        index: usize,
        /// The channel.
        channel: &'static str,
        /// The value.
        value: f64,
    },
    /// Time stamps must be strictly increasing.
    #[error("sample {index}: time {t} s is not after the previous time {prev} s")]
    NonIncreasingTime {
        /// The sample index.
        index: usize,
        /// The previous sample's time \[s\].
        prev: f64,
        /// This sample's time \[s\].
        t: f64,
    },
    /// A value no sensor of its kind can produce (see [`ACCEL_LIMIT`], [`GYRO_LIMIT`]).
    #[error(
        "sample {index}: {channel} {value:e} {unit} is beyond any sensor (limit {limit:e} {unit})"
    )]
    Impossible {
        /// The sample index.
        index: usize,
        /// The channel.
        channel: &'static str,
        /// The value (in `unit`).
        value: f64,
        /// The channel's unit (`m/s^2`, `rad/s`).
        unit: &'static str,
        /// The limit (in `unit`).
        limit: f64,
    },
}

/// Largest specific-force component any accelerometer reports \[m/s^2\] (about 1,000 g;
/// shock sensors aside, MEMS ranges end at 400 g). Larger values are rejected.
pub const ACCEL_LIMIT: f64 = 1e4;

/// Largest angular-rate component any gyroscope reports \[rad/s\] (MEMS ranges end near
/// 70 rad/s; this leaves room for deg/s read as rad/s, which is flagged as a warning).
pub const GYRO_LIMIT: f64 = 1e4;

/// Lowest and highest plausible sample rates of an IMU recording \[Hz\].
pub const RATE_RANGE_HZ: (f64, f64) = (5.0, 1e5);

/// Longest interval between two samples accepted in a recording \[s\]: across a longer
/// one the filter would integrate the last reading for hours.
pub const MAX_GAP_S: f64 = 3600.0;

/// How bad a [`Finding`] is: an error stops a command; a warning is printed (stderr and
/// JSON) and becomes an error under `--strict`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// No IMU recording has this property: the command stops.
    Error,
    /// Usually a unit mistake: printed, an error under `--strict`.
    Warning,
}

/// What a [`Finding`] is about: the units of a channel (the check `--strict-units` makes
/// an error) or the time stamps and the data as a whole.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FindingKind {
    /// The median sample rate (time stamps in ms, us or ns read as s).
    Rate,
    /// An interval between samples.
    Gap,
    /// The specific-force unit (g or mg read as m/s^2), from the magnitude at rest.
    AccelUnit,
    /// The angular-rate unit (deg/s read as rad/s).
    GyroUnit,
    /// No accelerometer signal at all.
    NoSignal,
    /// A recording's two clocks disagree (a bag's log times and header stamps).
    Clock,
    /// How the file was read (which of its channels, when it has several families of
    /// them): a note, never an error, not even under `--strict`.
    Source,
}

impl FindingKind {
    /// True for the unit checks (specific force at rest, angular rates).
    pub fn is_unit(self) -> bool {
        matches!(self, FindingKind::AccelUnit | FindingKind::GyroUnit)
    }
}

/// Which plausibility warnings are errors: all of them (`--strict`), or the unit checks
/// only (`--strict-units`). Errors are errors either way. `false`/`true` convert to
/// "none"/"all".
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Strictness {
    /// Every warning is an error (`--strict`).
    pub all: bool,
    /// The unit warnings ([`FindingKind::is_unit`]) are errors (`--strict-units`).
    pub units: bool,
}

impl From<bool> for Strictness {
    fn from(all: bool) -> Self {
        Self { all, units: false }
    }
}

impl Strictness {
    /// Whether `f` stops the run under this strictness.
    pub fn is_error(&self, f: &Finding) -> bool {
        f.severity == Severity::Error
            || (self.all && f.kind != FindingKind::Source)
            || (self.units && f.kind.is_unit())
    }

    /// The flag that made the warning `f` an error, for its message.
    pub fn flag_for(&self, f: &Finding) -> &'static str {
        if self.units && f.kind.is_unit() {
            "--strict-units"
        } else {
            "--strict"
        }
    }
}

/// One result of [`ImuLog::plausibility`]: a property of the data no IMU recording has
/// (error) or that usually means a unit mistake (warning), with the sample it was found at.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Finding {
    /// Error or warning.
    pub severity: Severity,
    /// What the finding is about (units, rate, gaps).
    pub kind: FindingKind,
    /// 0-based sample index, when the finding is about one sample.
    pub sample: Option<usize>,
    /// The cause, with the remedy when there is one.
    pub message: String,
}

impl Finding {
    /// An error finding (the command stops).
    pub fn error(kind: FindingKind, sample: Option<usize>, message: String) -> Self {
        Self {
            severity: Severity::Error,
            kind,
            sample,
            message,
        }
    }

    /// A warning finding (printed; an error under `--strict`, unless of kind
    /// [`FindingKind::Source`]).
    pub fn warning(kind: FindingKind, sample: Option<usize>, message: String) -> Self {
        Self {
            severity: Severity::Warning,
            kind,
            sample,
            message,
        }
    }
}

/// A gap in the time stamps: an interval longer than 1.5 times the median sample period.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Gap {
    /// Index of the sample after the gap.
    pub index: usize,
    /// Length of the interval \[s\].
    pub duration_s: f64,
}

/// The specific force of the still periods of a recording
/// ([`ImuLog::specific_force_at_rest`]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct RestForce {
    /// Median magnitude of the specific force over the still samples, in the unit the
    /// log holds (m/s^2 when the units were read right; about 1 when the file is in g).
    pub magnitude: f64,
    /// Number of still samples.
    pub samples: usize,
    /// First still sample (0-based).
    pub first_sample: usize,
}

/// Inertial samples of one sensor, validated on construction.
///
/// - `t`: time stamps \[s\], strictly increasing, finite.
/// - `accel`: specific force \[m/s^2\] in the sensor (body) frame, finite.
/// - `gyro`: angular rate \[rad/s\] in the sensor (body) frame, finite.
/// - `truth`: optional motion-capture positions \[m\] of the foot, one per sample, in the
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

    /// Time stamps \[s\].
    pub fn t(&self) -> &[f64] {
        &self.t
    }

    /// Specific force \[m/s^2\], sensor frame.
    pub fn accel(&self) -> &[Vector3<f64>] {
        &self.accel
    }

    /// Angular rate \[rad/s\], sensor frame.
    pub fn gyro(&self) -> &[Vector3<f64>] {
        &self.gyro
    }

    /// Motion-capture foot positions \[m\] (capture frame), NaN rows for dropouts.
    pub fn truth(&self) -> Option<&[Vector3<f64>]> {
        self.truth.as_deref()
    }

    /// Duration from the first to the last time stamp \[s\].
    pub fn duration_s(&self) -> f64 {
        self.t[self.t.len() - 1] - self.t[0]
    }

    /// Median sample period \[s\].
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

    /// Sample-rate estimate \[Hz\]: the inverse of the median period.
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
    /// - warnings (a unit mistake a user may still mean): a specific-force magnitude at
    ///   rest ([`ImuLog::specific_force_at_rest`]; the median over all samples when no
    ///   still period is found) near 1 (the unit is g), near 1000 (mg) or far from
    ///   9.81 m/s^2 otherwise, angular rates above 35 rad/s (the unit is deg/s), intervals
    ///   longer than 1 s. The unit warnings are errors under `--strict-units`
    ///   ([`Strictness`]), all of them under `--strict`.
    pub fn plausibility(&self) -> Vec<Finding> {
        [
            self.rate_finding(),
            self.gap_finding(),
            self.accel_unit_finding(),
            self.gyro_unit_finding(),
        ]
        .into_iter()
        .flatten()
        .collect()
    }

    /// The error of a median rate outside [`RATE_RANGE_HZ`], with a hint when the time
    /// stamps look like ms, us or ns read as s.
    fn rate_finding(&self) -> Option<Finding> {
        let rate = self.rate_hz();
        let (lo, hi) = RATE_RANGE_HZ;
        if (lo..=hi).contains(&rate) {
            return None;
        }
        let hint = if rate < lo && (lo..=hi).contains(&(rate * 1e3)) {
            " (time stamps in ms? CSV: give --time-unit ms or `time [ms]` in the header; .mat: store ts in s)"
        } else if rate < lo && (lo..=hi).contains(&(rate * 1e6)) {
            " (time stamps in us? CSV: give --time-unit us; .mat: store ts in s)"
        } else if rate < lo && (lo..=hi).contains(&(rate * 1e9)) {
            " (time stamps in ns? CSV: give --time-unit ns; .mat: store ts in s)"
        } else {
            ""
        };
        Some(Finding::error(
            FindingKind::Rate,
            None,
            format!("median sample rate {rate:.6} Hz is outside the {lo}-{hi} Hz of an IMU{hint}"),
        ))
    }

    /// The longest interval over 1 s: an error beyond [`MAX_GAP_S`], else a warning.
    fn gap_finding(&self) -> Option<Finding> {
        let mut worst: Option<(usize, f64)> = None;
        let mut longest = 1.0;
        for (i, w) in self.t.windows(2).enumerate() {
            let d = w[1] - w[0];
            if d > longest {
                longest = d;
                worst = Some((i + 1, d));
            }
        }
        let (i, d) = worst?;
        Some(if d > MAX_GAP_S {
            Finding::error(
                FindingKind::Gap,
                Some(i),
                format!(
                    "a gap of {d} s in the time stamps (longer than {MAX_GAP_S} s): the \
                     filter would integrate across it; split the recording"
                ),
            )
        } else {
            Finding::warning(
                FindingKind::Gap,
                Some(i),
                format!("a gap of {d:.3} s in the time stamps: the filter integrates across it"),
            )
        })
    }

    /// The error of a specific force zero throughout, or the warning of a magnitude at
    /// rest that looks like g, mg or no unit of gravity.
    fn accel_unit_finding(&self) -> Option<Finding> {
        if self.accel.iter().all(|a| *a == Vector3::zeros()) {
            return Some(Finding::error(
                FindingKind::NoSignal,
                None,
                "the specific force is zero in every sample: no accelerometer at rest or in \
                 motion reads that (gravity is always there)"
                    .into(),
            ));
        }
        let (med, what) = self.rest_magnitude();
        let message = if (0.5..=2.0).contains(&med) {
            format!(
                "{what}, near 1: the unit looks like g, not m/s^2 (give --accel-unit g, \
                 or `ax [g]` in the header)"
            )
        } else if (500.0..=2000.0).contains(&med) {
            format!(
                "{what}, near 1000: the unit looks like mg (milli-g), not m/s^2: \
                 convert the columns to g or m/s^2"
            )
        } else if !(4.0..=25.0).contains(&med) {
            format!("{what} m/s^2, far from gravity (9.81 m/s^2): check the unit and the data")
        } else {
            return None;
        };
        Some(Finding::warning(FindingKind::AccelUnit, None, message))
    }

    /// The specific-force magnitude the unit check judges [file's unit] and how it was
    /// found, for the message: at rest, else the median over all samples.
    fn rest_magnitude(&self) -> (f64, String) {
        match self.specific_force_at_rest() {
            Some(r) => (
                r.magnitude,
                format!(
                    "specific force at rest ({} still samples from sample {}) has magnitude {:.3}",
                    r.samples, r.first_sample, r.magnitude
                ),
            ),
            None => {
                let mut m: Vec<f64> = self.accel.iter().map(|a| a.norm()).collect();
                let mid = m.len() / 2;
                let (_, med, _) = m.select_nth_unstable_by(mid, f64::total_cmp);
                let med = *med;
                (
                    med,
                    format!(
                        "no still period found; the median specific-force magnitude is {med:.3}"
                    ),
                )
            }
        }
    }

    /// The warning of an angular rate beyond a human foot (deg/s read as rad/s).
    fn gyro_unit_finding(&self) -> Option<Finding> {
        let (i, w) = self
            .gyro
            .iter()
            .enumerate()
            .map(|(i, g)| (i, g.amax()))
            .max_by(|a, b| a.1.total_cmp(&b.1))?;
        (w > 35.0).then(|| {
            Finding::warning(
                FindingKind::GyroUnit,
                Some(i),
                format!(
                    "angular rate {w:.1} rad/s is beyond a human foot (about 35 rad/s): \
                     the unit looks like deg/s (give --gyro-unit deg, or `gx [deg/s]`; \
                     gaitmap files: --convention gaitmap)"
                ),
            )
        })
    }

    /// The specific force while the sensor is still, for the unit check of
    /// [`ImuLog::plausibility`]: the median magnitude [in the file's unit] over the
    /// still windows, `None` when there is none.
    ///
    /// The recording is cut into windows of about 0.1 s (5 to 200 samples); a window is
    /// still when its specific force varies by less than 2 % of its mean magnitude (the
    /// RMS deviation from the window's mean vector; a ratio, so the test needs no unit)
    /// and its mean angular-rate magnitude is at most the recording's median (a still
    /// foot turns less than a typical sample). Foot-mounted recordings are still in
    /// every stance phase.
    pub fn specific_force_at_rest(&self) -> Option<RestForce> {
        let rate = self.rate_hz();
        let w = if rate.is_finite() {
            ((0.1 * rate).round() as usize).clamp(5, 200)
        } else {
            5
        };
        if self.len() < w {
            return None;
        }
        let mut gyro_norms: Vec<f64> = self.gyro.iter().map(|g| g.norm()).collect();
        let mid = gyro_norms.len() / 2;
        let (_, gmed, _) = gyro_norms.select_nth_unstable_by(mid, f64::total_cmp);
        let gyro_median = *gmed;
        let mut norms = Vec::new();
        let mut first = None;
        for (k, (acc, gyr)) in self
            .accel
            .chunks_exact(w)
            .zip(self.gyro.chunks_exact(w))
            .enumerate()
        {
            let mean: Vector3<f64> = acc.iter().sum::<Vector3<f64>>() / w as f64;
            let m = mean.norm();
            let var = acc.iter().map(|a| (a - mean).norm_squared()).sum::<f64>() / w as f64;
            let turn = gyr.iter().map(|g| g.norm()).sum::<f64>() / w as f64;
            if m > 0.0 && var.sqrt() < 0.02 * m && turn <= gyro_median {
                first.get_or_insert(k * w);
                norms.extend(acc.iter().map(|a| a.norm()));
            }
        }
        let first_sample = first?;
        let n = norms.len();
        let (_, med, _) = norms.select_nth_unstable_by(n / 2, f64::total_cmp);
        Some(RestForce {
            magnitude: *med,
            samples: n,
            first_sample,
        })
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

    /// Still stance phases (specific force `rest` exactly, no rotation) between swings
    /// whose magnitude is `swing` (with a sway and a fast rotation): a foot at 200 Hz.
    fn stance_and_swing(rest: f64, swing: f64, still_share: f64) -> ImuLog {
        let n = 4000;
        let period = 200; // 1 s strides
        let still = (still_share * period as f64) as usize;
        let (mut a, mut g) = (Vec::new(), Vec::new());
        for i in 0..n {
            if i % period < still {
                a.push(Vector3::new(0.0, 0.0, rest));
                g.push(Vector3::zeros());
            } else {
                let x = (i as f64 * 0.3).sin();
                a.push(Vector3::new(swing * 0.6 + x, swing * 0.8, 0.3 * x));
                g.push(Vector3::new(3.0 + x, 0.0, 0.0));
            }
        }
        ImuLog::new((0..n).map(|i| i as f64 * 0.005).collect(), a, g, None).unwrap()
    }

    #[test]
    fn the_specific_force_check_uses_the_still_periods() {
        // a run: moving 75 % of the time with a large specific force; the median of all
        // samples (about 30) is far from gravity, the stance phases read 9.81
        let run = stance_and_swing(9.81, 30.0, 0.25);
        let r = run.specific_force_at_rest().unwrap();
        assert_eq!(r.magnitude, 9.81);
        assert_eq!(r.first_sample, 0);
        // whole windows of 20 samples inside the 50 still samples of each stride
        assert_eq!(r.samples, 20 * 2 * 20);
        assert!(run.plausibility().is_empty(), "{:?}", run.plausibility());
        // the same run in g: the still periods read 1.0 though the median of all is 3
        let in_g = stance_and_swing(1.0, 3.0, 0.25);
        let f = in_g.plausibility();
        assert_eq!(f.len(), 1, "{f:?}");
        assert_eq!(f[0].kind, FindingKind::AccelUnit);
        assert!(
            f[0].message
                .contains("at rest (800 still samples from sample 0) has magnitude 1.000")
                && f[0].message.contains("looks like g"),
            "{}",
            f[0].message
        );
        // in mg
        let f = stance_and_swing(1000.0, 3000.0, 0.25).plausibility();
        assert!(f[0].message.contains("looks like mg"), "{f:?}");
        // no still period: the median of all samples, said so
        let f = walk(400, 0.005, 1.0, 1.0).plausibility();
        assert!(
            f[0].message
                .starts_with("no still period found; the median specific-force magnitude is 1.00"),
            "{f:?}"
        );
    }

    #[test]
    fn strict_units_makes_only_unit_warnings_errors() {
        let unit = Finding {
            severity: Severity::Warning,
            kind: FindingKind::GyroUnit,
            sample: Some(3),
            message: String::new(),
        };
        let gap = Finding {
            kind: FindingKind::Gap,
            ..unit.clone()
        };
        let units = Strictness {
            all: false,
            units: true,
        };
        assert!(units.is_error(&unit) && !units.is_error(&gap));
        assert_eq!(units.flag_for(&unit), "--strict-units");
        let all = Strictness::from(true);
        assert!(all.is_error(&unit) && all.is_error(&gap));
        assert_eq!(all.flag_for(&gap), "--strict");
        let none = Strictness::from(false);
        assert!(!none.is_error(&unit) && !none.is_error(&gap));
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
