//! Zero-velocity detectors: SHOE, ARED, AMVD, MBGTD (sliding and block windows), and a
//! ground-truth detector from motion-capture speed.
//!
//! A [`Detector`] turns an [`ImuLog`] into one statistic per sample ([`Detector::statistic`]);
//! [`decide`] compares it with a threshold `gamma` ([`Threshold`], one number or one per
//! sample): `true` = zero velocity, when `statistic < gamma`.
//!
//! Statistics (window of `W` samples `i`, specific force `a_i` \[m/s^2\], angular rate
//! `w_i` \[rad/s\], window mean `ā`):
//! - SHOE (Skog et al., the paper's equation 1): `1/W Σ ( |a_i - g ā/|ā||^2 / sigma_a^2
//!   + |w_i|^2 / sigma_w^2 )` (dimensionless).
//! - ARED, as pyshoe: `1/W Σ |w_i|^2` [rad^2/s^2] (no `sigma_w` scaling, so pyshoe's
//!   stored `G_ared_opt` apply).
//! - AMVD, as pyshoe: `1/W Σ |a_i - ā|^2` [m^2/s^4].
//! - MBGTD, as pyshoe: the largest mean distance \[m/s^2\] between the specific forces on the
//!   two sides of any split of the window (pyshoe's normalisation).

mod block;
mod mbgtd;
mod sliding;
mod stream;
mod truth;

pub use stream::StreamingDetector;
pub use truth::{foot_speed, truth_speed, FootSpeed, Smoothing};

use crate::ImuLog;

/// Which statistic a [`Detector`] computes (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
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
    /// Every kind, in the order the error messages list them.
    pub const ALL: [DetectorKind; 4] = [Self::Shoe, Self::Ared, Self::Amvd, Self::Mbgtd];

    /// Lower-case name (`shoe`, `ared`, `amvd`, `mbgtd`), as pyshoe's field names use it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Shoe => "shoe",
            Self::Ared => "ared",
            Self::Amvd => "amvd",
            Self::Mbgtd => "mbgtd",
        }
    }

    /// Smallest window \[samples\] the statistic is defined for (MBGTD splits its window).
    pub fn min_window(self) -> usize {
        if self == Self::Mbgtd {
            2
        } else {
            1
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
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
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

/// The message of [`DetectError::BadWindow`].
fn bad_window_text(window: usize, samples: usize) -> String {
    if samples == usize::MAX {
        format!("window W = {window} samples is invalid (need W >= 1; MBGTD needs W >= 2)")
    } else {
        format!(
            "window W = {window} is invalid for {samples} samples (need 1 <= W <= samples; MBGTD needs W >= 2)"
        )
    }
}

/// Errors of the detectors and of [`decide`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DetectError {
    /// A detector name that is not one of [`DetectorKind`]'s.
    #[error("unknown detector '{0}' (expected shoe, ared, amvd or mbgtd)")]
    UnknownDetector(String),
    /// A window mode name that is not one of [`WindowMode`]'s.
    #[error("unknown window mode '{0}' (expected sliding or block)")]
    UnknownMode(String),
    /// A window \[samples\] outside `[1, samples]` (`[2, samples]` for MBGTD);
    /// `samples` is `usize::MAX` when the window is checked before the log's length is
    /// known (streaming, option parsing), and the message then leaves it out.
    #[error("{}", bad_window_text(*window, *samples))]
    BadWindow {
        /// The window \[samples\].
        window: usize,
        /// The number of samples of the log.
        samples: usize,
    },
    /// A window given in seconds that is not finite and positive, or that is shorter
    /// than one sample at the log's rate.
    #[error("window {seconds} s is invalid at {rate_hz} Hz (need a finite positive length of at least one sample)")]
    BadWindowSeconds {
        /// The window \[s\].
        seconds: f64,
        /// The sample rate \[Hz\] it was converted at (NaN when no rate was known).
        rate_hz: f64,
    },
    /// A window in seconds where no sample rate is known (streaming: call
    /// [`Detector::at_rate`] first).
    #[error("window {seconds} s needs the sample rate (give the window in samples, or the rate)")]
    WindowNeedsRate {
        /// The window \[s\].
        seconds: f64,
    },
    /// A noise figure or gravity that is not finite and positive.
    #[error("parameter {name} = {value} must be finite and positive")]
    BadParameter {
        /// The parameter's name (`sigma_a`, `sigma_w`, `gravity`).
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A per-sample threshold of another length than the statistic.
    #[error("threshold has {found} values for {expected} samples")]
    ThresholdLength {
        /// Samples of the statistic.
        expected: usize,
        /// Values of the threshold.
        found: usize,
    },
    /// A threshold value that is NaN.
    #[error("threshold gamma at sample {index} is not a number")]
    ThresholdNan {
        /// The sample index (0 for a fixed threshold).
        index: usize,
    },
    /// A SHOE parameter given for another statistic (which has no such parameter).
    #[error("{name} is a parameter of the shoe detector, not of {kind}")]
    NotShoe {
        /// The parameter (`sigma_a`, `sigma_w`, `gravity`).
        name: &'static str,
        /// The statistic it was given for (`ared`, `amvd`, `mbgtd`).
        kind: &'static str,
    },
    /// The ground-truth detector on a log without truth positions.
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

/// SHOE's noise figures and gravity (the other statistics have no parameter but the
/// window).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ShoeNoise {
    /// Accelerometer noise standard deviation sigma_a \[m/s^2\].
    pub sigma_a: f64,
    /// Gyroscope noise standard deviation sigma_w \[rad/s\].
    pub sigma_w: f64,
    /// Magnitude of gravity g \[m/s^2\].
    pub gravity: f64,
}

impl ShoeNoise {
    /// The paper's figures: sigma_a = 0.01 m/s^2, sigma_w = 0.00174 rad/s (0.1 deg/s),
    /// g = 9.8029 m/s^2 (pyshoe's value for Toronto).
    pub const PAPER: ShoeNoise = ShoeNoise {
        sigma_a: 0.01,
        sigma_w: 0.00174,
        gravity: PYSHOE_GRAVITY,
    };

    /// pyshoe's figures on the vicon data: sigma_a = 0.00098 m/s^2,
    /// sigma_w = 8.7266463e-5 rad/s, g = 9.8029 m/s^2.
    pub const PYSHOE: ShoeNoise = ShoeNoise {
        sigma_a: 0.00098,
        sigma_w: 8.7266463e-5,
        gravity: PYSHOE_GRAVITY,
    };

    fn validate(&self) -> Result<(), DetectError> {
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
}

/// A detector's statistic with its own parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Statistic {
    /// SHOE, with its noise figures and gravity.
    Shoe(ShoeNoise),
    /// ARED (no parameter).
    Ared,
    /// AMVD (no parameter).
    Amvd,
    /// MBGTD (no parameter; the window needs at least 2 samples).
    Mbgtd,
}

impl Statistic {
    /// Which statistic.
    pub fn kind(&self) -> DetectorKind {
        match self {
            Self::Shoe(_) => DetectorKind::Shoe,
            Self::Ared => DetectorKind::Ared,
            Self::Amvd => DetectorKind::Amvd,
            Self::Mbgtd => DetectorKind::Mbgtd,
        }
    }

    /// The statistic of `kind`; SHOE with the noise figures `noise`.
    pub fn of_kind(kind: DetectorKind, noise: ShoeNoise) -> Self {
        match kind {
            DetectorKind::Shoe => Self::Shoe(noise),
            DetectorKind::Ared => Self::Ared,
            DetectorKind::Amvd => Self::Amvd,
            DetectorKind::Mbgtd => Self::Mbgtd,
        }
    }
}

/// A window length, in samples or in seconds (converted at the log's rate:
/// `round(seconds * rate_hz)` samples).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(untagged)]
pub enum Window {
    /// W samples (serialised as a bare integer).
    Samples(usize),
    /// A duration \[s\] (serialised as `{"seconds": s}`).
    Seconds {
        /// The window's length \[s\].
        seconds: f64,
    },
}

impl Window {
    /// The window in samples at `rate_hz` \[Hz\] (`None`: unknown rate, only a window in
    /// samples converts). The count is not checked against a log's length here.
    pub fn samples(self, rate_hz: Option<f64>) -> Result<usize, DetectError> {
        match self {
            Self::Samples(w) => Ok(w),
            Self::Seconds { seconds } => {
                let rate = rate_hz.ok_or(DetectError::WindowNeedsRate { seconds })?;
                let w = (seconds * rate).round();
                if seconds.is_finite() && seconds > 0.0 && w.is_finite() && w >= 1.0 {
                    Ok(w as usize)
                } else {
                    Err(DetectError::BadWindowSeconds {
                        seconds,
                        rate_hz: rate,
                    })
                }
            }
        }
    }
}

/// A zero-velocity detector as a value: its statistic (with that statistic's own
/// parameters), its window and how windows are laid. [`Detector::detect`] runs it.
///
/// Serialised flat, as footmark has always written it:
/// `{"kind": "shoe", "window": 5, "sigma_a": .., "sigma_w": .., "gravity": .., "mode": "sliding"}`;
/// the noise figures only for SHOE (older files that wrote them for another kind are read,
/// the figures ignored); a window in seconds as `{"seconds": s}`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(into = "FlatDetector", try_from = "FlatDetector")]
pub struct Detector {
    /// The statistic and its parameters.
    pub statistic: Statistic,
    /// The window W (samples or seconds).
    pub window: Window,
    /// Sliding windows or pyshoe's blocks.
    pub mode: WindowMode,
}

/// pyshoe's value of gravity \[m/s^2\], used by every preset here (footmark-core's
/// [`footmark_core::units::PYSHOE_GRAVITY`]).
pub use footmark_core::units::PYSHOE_GRAVITY;

/// The detector presets of the project, by name (clap and serde: `paper`, `pyshoe`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "snake_case")]
pub enum DetectorPreset {
    /// [`Detector::paper`]: sliding SHOE, W = 5, the paper's noise figures.
    #[default]
    Paper,
    /// [`Detector::pyshoe`]: block SHOE, W = 5, pyshoe's noise figures on the vicon data.
    Pyshoe,
}

impl DetectorPreset {
    /// The preset's detector.
    pub fn detector(self) -> Detector {
        match self {
            Self::Paper => Detector::paper(),
            Self::Pyshoe => Detector::pyshoe(),
        }
    }
}

impl Detector {
    /// The paper's SHOE: W = 5, sigma_a = 0.01 m/s^2, sigma_w = 0.00174 rad/s (0.1 deg/s),
    /// g = 9.8029 m/s^2 (pyshoe's value for Toronto), sliding windows.
    pub fn paper() -> Self {
        Self {
            statistic: Statistic::Shoe(ShoeNoise::PAPER),
            window: Window::Samples(5),
            mode: WindowMode::Sliding,
        }
    }

    /// pyshoe's SHOE on the vicon data: W = 5, sigma_a = 0.00098 m/s^2,
    /// sigma_w = 8.7266463e-5 rad/s, g = 9.8029 m/s^2, block windows.
    pub fn pyshoe() -> Self {
        Self {
            statistic: Statistic::Shoe(ShoeNoise::PYSHOE),
            window: Window::Samples(5),
            mode: WindowMode::Block,
        }
    }

    /// Which statistic.
    pub fn kind(&self) -> DetectorKind {
        self.statistic.kind()
    }

    /// SHOE's noise figures, `None` for the other statistics.
    pub fn shoe_noise(&self) -> Option<ShoeNoise> {
        match self.statistic {
            Statistic::Shoe(n) => Some(n),
            _ => None,
        }
    }

    /// The same window and mode with another statistic; SHOE keeps this detector's noise
    /// figures when it has them, else takes the paper's ([`ShoeNoise::PAPER`]).
    pub fn with_kind(self, kind: DetectorKind) -> Self {
        let noise = self.shoe_noise().unwrap_or(ShoeNoise::PAPER);
        Self {
            statistic: Statistic::of_kind(kind, noise),
            ..self
        }
    }

    /// The same detector with a window of `w` samples.
    pub fn with_window(self, w: usize) -> Self {
        Self {
            window: Window::Samples(w),
            ..self
        }
    }

    /// The same detector with its window converted to samples at `rate_hz` \[Hz\] (a
    /// window in samples is unchanged). The streaming detector needs it for a window in
    /// seconds.
    pub fn at_rate(self, rate_hz: f64) -> Result<Self, DetectError> {
        Ok(self.with_window(self.window.samples(Some(rate_hz))?))
    }

    /// Checks the parameters against a log of `samples` samples at `rate_hz` \[Hz\]
    /// (`None` when unknown: a window in seconds is then checked for its sign only).
    pub fn validate_at(&self, samples: usize, rate_hz: Option<f64>) -> Result<(), DetectError> {
        if let Some(n) = self.shoe_noise() {
            n.validate()?;
        }
        let window = match (self.window, rate_hz) {
            (Window::Seconds { seconds }, None) => {
                if seconds.is_finite() && seconds > 0.0 {
                    return Ok(());
                }
                return Err(DetectError::BadWindowSeconds {
                    seconds,
                    rate_hz: f64::NAN,
                });
            }
            (w, rate) => w.samples(rate)?,
        };
        if window < self.kind().min_window() || window > samples {
            return Err(DetectError::BadWindow { window, samples });
        }
        Ok(())
    }

    /// Checks the parameters against a log of `samples` samples (a window in seconds is
    /// checked for its sign only; [`Detector::validate_at`] with the rate checks it all).
    pub fn validate(&self, samples: usize) -> Result<(), DetectError> {
        self.validate_at(samples, None)
    }

    /// The parameters with the window in samples at `log`'s rate, checked against it.
    fn resolve(&self, log: &ImuLog) -> Result<Params, DetectError> {
        let rate = match self.window {
            Window::Samples(_) => None,
            Window::Seconds { .. } => Some(log.rate_hz()),
        };
        self.validate_at(log.len(), rate)?;
        Params::new(self, rate)
    }

    /// The statistic, one value per sample of `log` (units: see the module
    /// documentation), after checking the parameters against the log.
    pub fn statistic(&self, log: &ImuLog) -> Result<Vec<f64>, DetectError> {
        Ok(Self::statistic_of(&self.resolve(log)?, log))
    }

    fn statistic_of(p: &Params, log: &ImuLog) -> Vec<f64> {
        let (a, w) = (log.accel(), log.gyro());
        match p.mode {
            WindowMode::Sliding => sliding::statistic(p, a, w),
            WindowMode::Block => block::statistic(p, a, w),
        }
    }

    /// Runs the detector on `log` with the threshold `gamma`: the statistic and the
    /// zero-velocity decisions (`statistic < gamma`), one per sample.
    pub fn detect(&self, log: &ImuLog, gamma: &Threshold) -> Result<Detection, DetectError> {
        let p = self.resolve(log)?;
        let statistic = Self::statistic_of(&p, log);
        let window_samples = p.window;
        let zv = decide(&statistic, gamma)?;
        Ok(Detection {
            statistic,
            zv,
            window_samples,
        })
    }
}

/// Options a user gives on top of a preset detector (`None` keeps the preset's value):
/// the one place where command-line style options become a [`Detector`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DetectorOverrides {
    /// The statistic.
    pub kind: Option<DetectorKind>,
    /// Sliding windows or blocks.
    pub mode: Option<WindowMode>,
    /// Window W \[samples\] (takes precedence over `window_s`).
    pub window: Option<usize>,
    /// Window W \[s\] (converted at the log's rate).
    pub window_s: Option<f64>,
    /// SHOE's accelerometer noise sigma_a \[m/s^2\].
    pub sigma_a: Option<f64>,
    /// SHOE's gyroscope noise sigma_w \[rad/s\].
    pub sigma_w: Option<f64>,
    /// SHOE's gravity g \[m/s^2\].
    pub gravity: Option<f64>,
}

impl DetectorOverrides {
    /// `base` with the options that were given, checked for a log of `samples` samples.
    /// SHOE keeps `base`'s noise figures unless overridden (the paper's when `base` is
    /// not SHOE); a noise figure given for another statistic is an error
    /// ([`DetectError::NotShoe`]), not silently ignored.
    pub fn build(&self, base: Detector, samples: usize) -> Result<Detector, DetectError> {
        let kind = self.kind.unwrap_or(base.kind());
        let noise = base.shoe_noise().unwrap_or(ShoeNoise::PAPER);
        let statistic = if kind == DetectorKind::Shoe {
            Statistic::Shoe(ShoeNoise {
                sigma_a: self.sigma_a.unwrap_or(noise.sigma_a),
                sigma_w: self.sigma_w.unwrap_or(noise.sigma_w),
                gravity: self.gravity.unwrap_or(noise.gravity),
            })
        } else {
            let given = [
                ("sigma_a", self.sigma_a),
                ("sigma_w", self.sigma_w),
                ("gravity", self.gravity),
            ];
            if let Some((name, _)) = given.iter().find(|(_, v)| v.is_some()) {
                return Err(DetectError::NotShoe {
                    name,
                    kind: kind.name(),
                });
            }
            Statistic::of_kind(kind, noise)
        };
        let window = match (self.window, self.window_s) {
            (Some(w), _) => Window::Samples(w),
            (None, Some(seconds)) => Window::Seconds { seconds },
            (None, None) => base.window,
        };
        let d = Detector {
            statistic,
            window,
            mode: self.mode.unwrap_or(base.mode),
        };
        d.validate(samples)?;
        Ok(d)
    }
}

/// A detector's output: the statistic and the zero-velocity flags, one per sample.
#[derive(Debug, Clone, PartialEq)]
pub struct Detection {
    /// The statistic per sample (units: see the module documentation).
    pub statistic: Vec<f64>,
    /// `true` = zero velocity (`statistic < gamma`).
    pub zv: Vec<bool>,
    /// The window W \[samples\] used (a window in seconds converted at the log's rate).
    pub window_samples: usize,
}

impl Detection {
    /// Share of samples flagged zero velocity, in `[0, 1]` (0 for an empty log).
    pub fn zv_share(&self) -> f64 {
        if self.zv.is_empty() {
            0.0
        } else {
            self.zv.iter().filter(|&&z| z).count() as f64 / self.zv.len() as f64
        }
    }
}

/// A detector's parameters with the window in samples (what the kernels read).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Params {
    pub kind: DetectorKind,
    pub window: usize,
    pub sigma_a: f64,
    pub sigma_w: f64,
    pub gravity: f64,
    pub mode: WindowMode,
}

impl Params {
    /// `d` with its window in samples (at `rate_hz` for a window in seconds).
    pub fn new(d: &Detector, rate_hz: Option<f64>) -> Result<Self, DetectError> {
        // The non-SHOE kernels read no noise figure; 1 keeps their arithmetic finite.
        let n = d.shoe_noise().unwrap_or(ShoeNoise {
            sigma_a: 1.0,
            sigma_w: 1.0,
            gravity: 1.0,
        });
        Ok(Self {
            kind: d.kind(),
            window: d.window.samples(rate_hz)?,
            sigma_a: n.sigma_a,
            sigma_w: n.sigma_w,
            gravity: n.gravity,
            mode: d.mode,
        })
    }
}

/// The serialised form of [`Detector`] (flat, field order as footmark always wrote it).
#[derive(serde::Serialize, serde::Deserialize)]
struct FlatDetector {
    kind: DetectorKind,
    window: Window,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    sigma_a: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    sigma_w: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    gravity: Option<f64>,
    mode: WindowMode,
}

impl From<Detector> for FlatDetector {
    fn from(d: Detector) -> Self {
        let n = d.shoe_noise();
        Self {
            kind: d.kind(),
            window: d.window,
            sigma_a: n.map(|n| n.sigma_a),
            sigma_w: n.map(|n| n.sigma_w),
            gravity: n.map(|n| n.gravity),
            mode: d.mode,
        }
    }
}

impl TryFrom<FlatDetector> for Detector {
    type Error = String;
    fn try_from(f: FlatDetector) -> Result<Self, String> {
        let statistic = match f.kind {
            DetectorKind::Shoe => {
                let need = |name: &str, v: Option<f64>| {
                    v.ok_or_else(|| format!("the shoe detector needs {name}"))
                };
                Statistic::Shoe(ShoeNoise {
                    sigma_a: need("sigma_a", f.sigma_a)?,
                    sigma_w: need("sigma_w", f.sigma_w)?,
                    gravity: need("gravity", f.gravity)?,
                })
            }
            k => Statistic::of_kind(k, ShoeNoise::PAPER),
        };
        Ok(Self {
            statistic,
            window: f.window,
            mode: f.mode,
        })
    }
}

/// Zero-velocity decisions: `statistic[k] < gamma[k]`. A per-sample threshold must have
/// one value per sample and no NaN (an infinite gamma is allowed). Use it for a threshold
/// that depends on the statistic itself (the automatic and adaptive thresholds);
/// [`Detector::detect`] does statistic and decisions in one call.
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
