//! [`ZvModel`]: a trained learned zero-velocity detector (inputs, normaliser, net, lag,
//! probability threshold, the sample rate it was trained at) and its versioned JSON file.

use super::features::{InputError, InputSet, InputStream, Normaliser};
use super::net::{LstmLayer, LstmNet, LstmState};
use crate::ImuLog;
use footmark_core::format::Format;
use nalgebra::{DMatrix, DVector, Vector3};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// How far (relative) a recording's sample rate may be from the model's training rate.
pub const RATE_TOLERANCE: f64 = 0.05;

/// The longest look-ahead a model file may state \[s\].
pub const MAX_LAG_S: f64 = 10.0;

/// Why a model cannot be read, written or applied.
#[derive(Debug, thiserror::Error)]
pub enum ZvModelError {
    /// Reading or writing the file failed.
    #[error("{path}: {cause}")]
    Io {
        /// The model file, as given.
        path: PathBuf,
        /// The I/O error.
        cause: std::io::Error,
    },
    /// Not JSON, or a field is missing or malformed.
    #[error("{path}: not a footmark zero-velocity model: {msg}")]
    Parse {
        /// The model file, as given.
        path: PathBuf,
        /// The parser's message (with line and column).
        msg: String,
    },
    /// Another format or version.
    #[error("{path}: {found} is not supported (this build reads {expected})")]
    Version {
        /// The model file, as given.
        path: PathBuf,
        /// The format and version the file declares.
        found: String,
        /// What this build reads.
        expected: String,
    },
    /// A field inconsistent with the others (shapes, ranges).
    #[error("{path}: {field}: {msg}")]
    Invalid {
        /// The model file, as given.
        path: PathBuf,
        /// The offending field.
        field: String,
        /// What is wrong.
        msg: String,
    },
    /// The recording's rate is not the model's.
    #[error(
        "the zero-velocity model was trained at {model_hz:.1} Hz and the recording is sampled at {log_hz:.1} Hz (more than {:.0} % apart): use another detector or a model trained at this rate (`footmark train-zv`)",
        RATE_TOLERANCE * 100.0
    )]
    Rate {
        /// The model's rate \[Hz\].
        model_hz: f64,
        /// The recording's rate \[Hz\].
        log_hz: f64,
    },
    /// Computing the inputs failed (a recording too short for the SHOE window).
    #[error(transparent)]
    Inputs(#[from] InputError),
    /// A probability threshold outside (0, 1).
    #[error("probability {0} is not in (0, 1)")]
    Probability(f64),
    /// Training could not start (no data, bad options).
    #[error("training: {0}")]
    Training(String),
}

/// A learned zero-velocity detector: `p_k` = the net's probability that sample `k` is a
/// stance, from the inputs of samples `0 ..= k + lag_samples`; zero velocity where
/// `p_k > probability`.
#[derive(Debug, Clone, PartialEq)]
pub struct ZvModel {
    /// The inputs per sample.
    pub inputs: InputSet,
    /// The sample rate \[Hz\] of the training recordings (the net's time scale).
    pub rate_hz: f64,
    /// Samples the net reads past the sample it decides (its look-ahead).
    pub lag_samples: usize,
    /// Zero velocity where the probability exceeds this (0..1).
    pub probability: f64,
    /// Standardisation of the inputs.
    pub normaliser: Normaliser,
    /// The recurrent net.
    pub net: LstmNet,
    /// How the model was trained (command, trials, options, held-out scores): free-form.
    pub training: serde_json::Value,
}

impl Format for ZvModel {
    const FORMAT: &'static str = "footmark-zv-model";
    const VERSION: u32 = 1;
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct LayerFile {
    inputs: usize,
    hidden: usize,
    /// 4H x I, column-major.
    w: Vec<f32>,
    /// 4H x H, column-major.
    u: Vec<f32>,
    b: Vec<f32>,
}

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelFile {
    format: String,
    version: u32,
    inputs: InputSet,
    rate_hz: f64,
    lag_samples: usize,
    probability: f64,
    normaliser: Normaliser,
    layers: Vec<LayerFile>,
    w_out: Vec<f32>,
    b_out: f32,
    training: serde_json::Value,
}

impl ZvModel {
    /// The model shipped with footmark (data/zv-lstm.json): trained on the 44 pyshoe-vicon
    /// trials (200 Hz VN-100), see its `training` record.
    pub fn embedded() -> Self {
        Self::from_json(
            include_str!("../../../data/zv-lstm.json"),
            Path::new("data/zv-lstm.json"),
        )
        .expect("the embedded zero-velocity model is valid (tested)")
    }

    /// Reads a model file.
    pub fn load(path: &Path) -> Result<Self, ZvModelError> {
        let s = std::fs::read_to_string(path).map_err(|cause| ZvModelError::Io {
            path: path.into(),
            cause,
        })?;
        Self::from_json(&s, path)
    }

    /// Parses a model's JSON (`path` names it in errors).
    pub fn from_json(s: &str, path: &Path) -> Result<Self, ZvModelError> {
        let parse = |msg: String| ZvModelError::Parse {
            path: path.into(),
            msg,
        };
        let v: serde_json::Value = serde_json::from_str(s).map_err(|e| parse(e.to_string()))?;
        let (fmt, ver) = (v.get("format"), v.get("version"));
        if fmt.and_then(|f| f.as_str()) != Some(Self::FORMAT)
            || ver.and_then(|v| v.as_u64()) != Some(Self::VERSION as u64)
        {
            return Err(ZvModelError::Version {
                path: path.into(),
                found: format!(
                    "format {} version {}",
                    fmt.map_or("(none)".into(), |f| f.to_string()),
                    ver.map_or("(none)".into(), |f| f.to_string())
                ),
                expected: format!("format \"{}\" version {}", Self::FORMAT, Self::VERSION),
            });
        }
        let f: ModelFile = serde_json::from_value(v).map_err(|e| parse(e.to_string()))?;
        let bad = |field: &str, msg: String| ZvModelError::Invalid {
            path: path.into(),
            field: field.into(),
            msg,
        };
        if !(f.rate_hz.is_finite() && f.rate_hz > 0.0) {
            return Err(bad(
                "rate_hz",
                format!("{} is not a positive rate", f.rate_hz),
            ));
        }
        if !(f.probability > 0.0 && f.probability < 1.0) {
            return Err(bad(
                "probability",
                format!("{} is not in (0, 1)", f.probability),
            ));
        }
        let n_in = f.inputs.len();
        if f.normaliser.mean.len() != n_in || f.normaliser.scale.len() != n_in {
            return Err(bad("normaliser", format!("expected {n_in} inputs")));
        }
        let n = &f.normaliser;
        if !(n.mean.iter().all(|m| m.is_finite())
            && n.scale.iter().all(|s| s.is_finite() && *s > 0.0))
        {
            return Err(bad(
                "normaliser",
                "means must be finite and scales positive".into(),
            ));
        }
        // the look-ahead is a fraction of a second: more than 10 s is not a model's
        if f.lag_samples as f64 > MAX_LAG_S * f.rate_hz {
            return Err(bad(
                "lag_samples",
                format!(
                    "{} samples is more than {MAX_LAG_S} s at {} Hz",
                    f.lag_samples, f.rate_hz
                ),
            ));
        }
        if f.layers.is_empty() {
            return Err(bad("layers", "no layer".into()));
        }
        let mut layers = Vec::new();
        let mut expect_in = n_in;
        for (k, l) in f.layers.into_iter().enumerate() {
            let h = l.hidden;
            let field = format!("layers[{k}]");
            if l.inputs != expect_in || h == 0 {
                return Err(bad(
                    &field,
                    format!("{} inputs, expected {expect_in}", l.inputs),
                ));
            }
            if l.w.len() != 4 * h * l.inputs || l.u.len() != 4 * h * h || l.b.len() != 4 * h {
                return Err(bad(&field, format!("weights do not fit {h} hidden units")));
            }
            layers.push(LstmLayer {
                w: DMatrix::from_vec(4 * h, l.inputs, l.w),
                u: DMatrix::from_vec(4 * h, h, l.u),
                b: DVector::from_vec(l.b),
            });
            expect_in = h;
        }
        if f.w_out.len() != expect_in {
            return Err(bad("w_out", format!("expected {expect_in} weights")));
        }
        let finite = layers.iter().all(|l| {
            l.w.iter()
                .chain(l.u.iter())
                .chain(l.b.iter())
                .all(|v| v.is_finite())
        }) && f.w_out.iter().all(|v| v.is_finite())
            && f.b_out.is_finite();
        if !finite {
            return Err(bad("layers", "a weight is not finite".into()));
        }
        Ok(Self {
            inputs: f.inputs,
            rate_hz: f.rate_hz,
            lag_samples: f.lag_samples,
            probability: f.probability,
            normaliser: f.normaliser,
            net: LstmNet {
                layers,
                w_out: DVector::from_vec(f.w_out),
                b_out: f.b_out,
            },
            training: f.training,
        })
    }

    /// The model's JSON (pretty, deterministic).
    pub fn to_json(&self) -> String {
        let f = ModelFile {
            format: Self::FORMAT.into(),
            version: Self::VERSION,
            inputs: self.inputs,
            rate_hz: self.rate_hz,
            lag_samples: self.lag_samples,
            probability: self.probability,
            normaliser: self.normaliser.clone(),
            layers: (self.net.layers.iter())
                .map(|l| LayerFile {
                    inputs: l.inputs(),
                    hidden: l.hidden(),
                    w: l.w.as_slice().to_vec(),
                    u: l.u.as_slice().to_vec(),
                    b: l.b.as_slice().to_vec(),
                })
                .collect(),
            w_out: self.net.w_out.as_slice().to_vec(),
            b_out: self.net.b_out,
            training: self.training.clone(),
        };
        let mut s = serde_json::to_string(&f).expect("a model serialises");
        s.push('\n');
        s
    }

    /// Writes the model atomically.
    pub fn save(&self, path: &Path) -> Result<(), ZvModelError> {
        footmark_core::atomic::write_bytes_atomic(path, self.to_json().as_bytes()).map_err(
            |cause| ZvModelError::Io {
                path: path.into(),
                cause,
            },
        )
    }

    /// Refuses a recording sampled at another rate than the model's.
    pub fn check_rate(&self, rate_hz: f64) -> Result<(), ZvModelError> {
        if (rate_hz - self.rate_hz).abs() > RATE_TOLERANCE * self.rate_hz {
            return Err(ZvModelError::Rate {
                model_hz: self.rate_hz,
                log_hz: rate_hz,
            });
        }
        Ok(())
    }

    /// Probabilities of zero velocity from inputs already computed (`inputs.len()` values
    /// per sample, not standardised): the net run over the samples, the last input held
    /// for the `lag_samples` steps past the end.
    pub fn probabilities_of_inputs(&self, raw: &[f32]) -> Vec<f32> {
        let n_in = self.inputs.len();
        let mut x = raw.to_vec();
        self.normaliser.apply(&mut x);
        let n = x.len() / n_in;
        if n == 0 {
            return Vec::new();
        }
        let mut st = self.net.state();
        let mut out = Vec::with_capacity(n);
        for k in 0..n + self.lag_samples {
            let j = k.min(n - 1);
            let p = self.net.step(&x[j * n_in..(j + 1) * n_in], &mut st);
            if k >= self.lag_samples {
                out.push(p);
            }
        }
        out
    }

    /// Probability of zero velocity per sample of `log` (rate checked).
    pub fn probabilities(&self, log: &ImuLog) -> Result<Vec<f32>, ZvModelError> {
        self.check_rate(log.rate_hz())?;
        Ok(self.probabilities_of_inputs(&self.inputs.of_log(log, self.rate_hz)?))
    }

    /// Zero-velocity flags per sample of `log`: `p_k > probability`.
    pub fn detect(&self, log: &ImuLog) -> Result<Vec<bool>, ZvModelError> {
        let p = self.probabilities(log)?;
        Ok(p.iter().map(|p| *p as f64 > self.probability).collect())
    }

    /// The detector sample by sample ([`ZvStream`]), for a recording at `rate_hz` \[Hz\]
    /// (checked against the model's).
    pub fn stream(&self, rate_hz: f64) -> Result<ZvStream<'_>, ZvModelError> {
        self.check_rate(rate_hz)?;
        Ok(ZvStream {
            model: self,
            inputs: InputStream::new(self.inputs, self.rate_hz)?,
            state: self.net.state(),
            x: Vec::new(),
            last: Vec::new(),
            steps: 0,
            fed: 0,
            emitted: 0,
        })
    }
}

/// [`ZvModel::detect`] in constant memory: each sample's flag is known
/// [`ZvStream::lag_samples`] samples after it arrives, and equal to the batch flag.
pub struct ZvStream<'a> {
    model: &'a ZvModel,
    inputs: InputStream,
    state: LstmState,
    x: Vec<f32>,
    last: Vec<f32>,
    /// Net steps taken.
    steps: usize,
    /// Input rows fed to the net.
    fed: usize,
    /// Flags given out.
    emitted: usize,
}

impl ZvStream<'_> {
    /// Samples between a sample's arrival and its flag.
    pub fn lag_samples(&self) -> usize {
        self.inputs.lag_samples() + self.model.lag_samples
    }

    /// Feeds one sample (specific force \[m/s^2\], angular rate \[rad/s\], sensor frame);
    /// appends the flags now decided to `out`.
    pub fn push(&mut self, a: Vector3<f64>, w: Vector3<f64>, out: &mut Vec<bool>) {
        self.x.clear();
        self.inputs.push(a, w, &mut self.x);
        self.run(out);
    }

    /// Ends the input; appends the remaining flags (the last input held, as the batch
    /// detector does).
    pub fn finish(&mut self, out: &mut Vec<bool>) -> Result<(), ZvModelError> {
        self.x.clear();
        self.inputs.finish(&mut self.x)?;
        self.run(out);
        let last = std::mem::take(&mut self.last);
        while self.emitted < self.fed {
            self.step(&last, out);
        }
        self.last = last;
        Ok(())
    }

    fn run(&mut self, out: &mut Vec<bool>) {
        let n_in = self.model.inputs.len();
        let mut x = std::mem::take(&mut self.x);
        self.model.normaliser.apply(&mut x);
        for row in x.chunks_exact(n_in) {
            self.fed += 1;
            self.step(row, out);
            self.last.clear();
            self.last.extend_from_slice(row);
        }
        self.x = x;
    }

    fn step(&mut self, row: &[f32], out: &mut Vec<bool>) {
        let p = self.model.net.step(row, &mut self.state);
        if self.steps >= self.model.lag_samples {
            out.push(p as f64 > self.model.probability);
            self.emitted += 1;
        }
        self.steps += 1;
    }
}
