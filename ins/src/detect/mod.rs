//! Zero-velocity detectors: SHOE, ARED, AMVD, MBGTD (sliding and block windows), and a
//! ground-truth detector from motion-capture speed.
//!
//! A [`Detector`] turns an [`ImuLog`] into one statistic per sample ([`Detector::statistic`]);
//! [`decide`] compares it with a threshold `gamma` ([`Threshold`], one number or one per
//! sample): `true` = zero velocity, when `statistic < gamma`.
//!
//! Statistics (window of `W` samples `i`, specific force `a_i` [m/s^2], angular rate
//! `w_i` [rad/s], window mean `ā`):
//! - SHOE (Skog et al., the paper's equation 1): `1/W Σ ( |a_i - g ā/|ā||^2 / sigma_a^2
//!   + |w_i|^2 / sigma_w^2 )` (dimensionless).
//! - ARED, as pyshoe: `1/W Σ |w_i|^2` [rad^2/s^2] (no `sigma_w` scaling, so pyshoe's
//!   stored `G_ared_opt` apply).
//! - AMVD, as pyshoe: `1/W Σ |a_i - ā|^2` [m^2/s^4].
//! - MBGTD, as pyshoe: the largest mean distance [m/s^2] between the specific forces on the
//!   two sides of any split of the window (pyshoe's normalisation).

mod block;
mod mbgtd;
mod sliding;
mod stream;
mod truth;

pub use stream::StreamingDetector;
pub use truth::truth_speed;

use crate::ImuLog;

/// Which statistic a [`Detector`] computes (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DetectorKind {
    /// Stance hypothesis optimal estimator (accelerometer and gyroscope).
    Shoe,
    /// Angular rate energy detector.
    Ared,
    /// Acceleration moving variance detector.
    Amvd,
    /// Memory-based graph theoretic detector (pyshoe's variant).
    Mbgtd,
}

impl DetectorKind {
    /// Lower-case name (`shoe`, `ared`, `amvd`, `mbgtd`), as pyshoe's field names use it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Shoe => "shoe",
            Self::Ared => "ared",
            Self::Amvd => "amvd",
            Self::Mbgtd => "mbgtd",
        }
    }
}

impl std::str::FromStr for DetectorKind {
    type Err = DetectError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "shoe" => Ok(Self::Shoe),
            "ared" => Ok(Self::Ared),
            "amvd" => Ok(Self::Amvd),
            "mbgtd" => Ok(Self::Mbgtd),
            _ => Err(DetectError::UnknownDetector(s.to_string())),
        }
    }
}

/// How windows are laid over the samples.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum WindowMode {
    /// Sample `k` gets the statistic of the window `k .. k+W` (running sums, O(1) per
    /// sample). The last `W-1` samples, whose window would run past the end, get the
    /// statistic of the last full window `N-W .. N`.
    Sliding,
    /// pyshoe's non-overlapping blocks `jW .. (j+1)W`: each block's statistic is written
    /// to its `W` samples; the last `N mod W` samples keep statistic 0 (so they count as
    /// stationary for any positive threshold), exactly as pyshoe.
    Block,
}

impl std::str::FromStr for WindowMode {
    type Err = DetectError;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "sliding" => Ok(Self::Sliding),
            "block" => Ok(Self::Block),
            _ => Err(DetectError::UnknownMode(s.to_string())),
        }
    }
}

/// Errors of the detectors and of [`decide`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DetectError {
    #[error("unknown detector '{0}' (expected shoe, ared, amvd or mbgtd)")]
    UnknownDetector(String),
    #[error("unknown window mode '{0}' (expected sliding or block)")]
    UnknownMode(String),
    #[error("window W = {window} is invalid for {samples} samples (need 1 <= W <= samples; MBGTD needs W >= 2)")]
    BadWindow { window: usize, samples: usize },
    #[error("parameter {name} = {value} must be finite and positive")]
    BadParameter { name: &'static str, value: f64 },
    #[error("threshold has {found} values for {expected} samples")]
    ThresholdLength { expected: usize, found: usize },
    #[error("threshold gamma at sample {index} is not a number")]
    ThresholdNan { index: usize },
    #[error("the log has no ground-truth positions (needed by the ground-truth detector)")]
    NoTruth,
}

/// A zero-velocity threshold `gamma`: one value, or one per sample (adaptive INS).
#[derive(Debug, Clone, PartialEq)]
pub enum Threshold {
    /// The same `gamma` for every sample (units of the statistic).
    Fixed(f64),
    /// `gamma[k]` for sample `k`.
    PerSample(Vec<f64>),
}

/// A zero-velocity detector: its statistic and window parameters.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Detector {
    pub kind: DetectorKind,
    /// Window length W [samples].
    pub window: usize,
    /// Accelerometer noise standard deviation [m/s^2] (SHOE).
    pub sigma_a: f64,
    /// Gyroscope noise standard deviation [rad/s] (SHOE).
    pub sigma_w: f64,
    /// Magnitude of gravity [m/s^2] (SHOE).
    pub gravity: f64,
    pub mode: WindowMode,
}

/// pyshoe's value of gravity [m/s^2], used by every preset here (footmark-core's
/// [`footmark_core::units::PYSHOE_GRAVITY`]).
pub use footmark_core::units::PYSHOE_GRAVITY;

impl Detector {
    /// The paper's SHOE: W = 5, sigma_a = 0.01 m/s^2, sigma_w = 0.00174 rad/s (0.1 deg/s),
    /// g = 9.8029 m/s^2 (pyshoe's value for Toronto), sliding windows.
    pub fn paper() -> Self {
        Self {
            kind: DetectorKind::Shoe,
            window: 5,
            sigma_a: 0.01,
            sigma_w: 0.00174,
            gravity: PYSHOE_GRAVITY,
            mode: WindowMode::Sliding,
        }
    }

    /// pyshoe's SHOE on the vicon data: W = 5, sigma_a = 0.00098 m/s^2,
    /// sigma_w = 8.7266463e-5 rad/s, g = 9.8029 m/s^2, block windows.
    pub fn pyshoe() -> Self {
        Self {
            kind: DetectorKind::Shoe,
            window: 5,
            sigma_a: 0.00098,
            sigma_w: 8.7266463e-5,
            gravity: PYSHOE_GRAVITY,
            mode: WindowMode::Block,
        }
    }

    /// The same settings with another statistic.
    pub fn with_kind(self, kind: DetectorKind) -> Self {
        Self { kind, ..self }
    }

    /// Checks the parameters against a log of `samples` samples.
    pub fn validate(&self, samples: usize) -> Result<(), DetectError> {
        let min_w = if self.kind == DetectorKind::Mbgtd {
            2
        } else {
            1
        };
        if self.window < min_w || self.window > samples {
            return Err(DetectError::BadWindow {
                window: self.window,
                samples,
            });
        }
        for (name, value) in [
            ("sigma_a", self.sigma_a),
            ("sigma_w", self.sigma_w),
            ("gravity", self.gravity),
        ] {
            if !(value.is_finite() && value > 0.0) {
                return Err(DetectError::BadParameter { name, value });
            }
        }
        Ok(())
    }

    /// The statistic, one value per sample of `log` (units: see the module documentation).
    ///
    /// Infallible: a window outside `[1, N]` (`[2, N]` for MBGTD) is clamped into it; use
    /// [`Detector::try_statistic`] to reject invalid parameters instead.
    pub fn statistic(&self, log: &ImuLog) -> Vec<f64> {
        let min_w = if self.kind == DetectorKind::Mbgtd {
            2
        } else {
            1
        };
        let d = Self {
            window: self.window.clamp(min_w, log.len()),
            ..*self
        };
        let (a, w) = (log.accel(), log.gyro());
        match d.mode {
            WindowMode::Sliding => sliding::statistic(&d, a, w),
            WindowMode::Block => block::statistic(&d, a, w),
        }
    }

    /// [`Detector::statistic`] after [`Detector::validate`].
    pub fn try_statistic(&self, log: &ImuLog) -> Result<Vec<f64>, DetectError> {
        self.validate(log.len())?;
        Ok(self.statistic(log))
    }

    /// [`decide`] as an associated function (`Detector::decide(&stat, &gamma)`).
    pub fn decide(statistic: &[f64], gamma: &Threshold) -> Result<Vec<bool>, DetectError> {
        decide(statistic, gamma)
    }

    /// Statistic and decisions in one call.
    pub fn detect(&self, log: &ImuLog, gamma: &Threshold) -> Result<Detection, DetectError> {
        let statistic = self.try_statistic(log)?;
        let zv = decide(&statistic, gamma)?;
        Ok(Detection { statistic, zv })
    }
}

/// A detector's output: the statistic and the zero-velocity flags, one per sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Detection {
    pub statistic: Vec<f64>,
    /// `true` = zero velocity (`statistic < gamma`).
    pub zv: Vec<bool>,
}

/// Zero-velocity decisions: `statistic[k] < gamma[k]`. A per-sample threshold must have
/// one value per sample and no NaN (an infinite gamma is allowed).
pub fn decide(statistic: &[f64], gamma: &Threshold) -> Result<Vec<bool>, DetectError> {
    match gamma {
        Threshold::Fixed(g) => {
            if g.is_nan() {
                return Err(DetectError::ThresholdNan { index: 0 });
            }
            Ok(statistic.iter().map(|&s| s < *g).collect())
        }
        Threshold::PerSample(g) => {
            if g.len() != statistic.len() {
                return Err(DetectError::ThresholdLength {
                    expected: statistic.len(),
                    found: g.len(),
                });
            }
            if let Some(index) = g.iter().position(|x| x.is_nan()) {
                return Err(DetectError::ThresholdNan { index });
            }
            Ok(statistic.iter().zip(g).map(|(&s, &g)| s < g).collect())
        }
    }
}
