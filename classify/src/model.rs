//! `Model`: a trained classifier (window length, features, normaliser, SVM, class names)
//! and its versioned JSON file.

use super::features::{FeatureKind, Normaliser};
use super::matrix::FeatureMatrix;
use super::svm::{Svm, SvmError, SvmParams};
use super::window::{sliding_starts, WindowConfig};
use footmark_core::ImuLog;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// [`Model`]'s format tag, for messages.
const MODEL_TAG_FORMAT: &str = <crate::model::Model as footmark_core::format::Format>::FORMAT;

/// Why a model cannot be trained, saved, loaded or applied.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// Reading or writing the model file failed.
    #[error("{path}: {cause}")]
    Io {
        /// The model file, as given.
        path: PathBuf,
        /// The I/O error (in the message, not repeated as a source).
        cause: std::io::Error,
    },
    /// The file is not JSON or lacks a field.
    #[error("{path}: not a footmark classifier model: {msg}")]
    Parse {
        /// The model file, as given.
        path: PathBuf,
        /// The JSON parser's message (position and missing or malformed field).
        msg: String,
    },
    /// A model of another version.
    #[error(
        "{path}: model version {found} is not supported (this build reads versions 1 to {expected})"
    )]
    Version {
        /// The model file, as given.
        path: PathBuf,
        /// The `version` the file declares.
        found: u64,
        /// The newest version this build reads ([`Model`]'s `VERSION`, 2).
        expected: u32,
    },
    /// The model's features do not fit its SVM, or the data do not fit the model.
    #[error("feature mismatch: {0}")]
    FeatureMismatch(String),
    /// Training or prediction failed.
    #[error(transparent)]
    Svm(#[from] SvmError),
    /// Class names are empty or repeated, or do not match the labels.
    #[error("classes: {0}")]
    Classes(String),
    /// A model file whose content is broken (a field out of range or inconsistent).
    #[error("{path}: {field}: {msg}")]
    Invalid {
        /// The model file, as given.
        path: PathBuf,
        /// The offending field of the model (e.g. `classes`).
        field: String,
        /// What is out of range or inconsistent.
        msg: String,
    },
}

/// How a model turns a window of samples into features.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct FeatureSpec {
    /// Feature kind.
    pub kind: FeatureKind,
    /// Window length K \[samples\] and the rate \[Hz\] it was derived for.
    pub window: WindowConfig,
}

impl FeatureSpec {
    /// Length of a feature vector.
    pub fn dim(&self) -> usize {
        self.kind.dim(self.window.k)
    }

    /// Raw (unnormalised) features of windows of `log` starting at `starts`.
    pub fn extract(&self, log: &ImuLog, starts: &[usize]) -> FeatureMatrix {
        self.kind.extract(
            log.accel(),
            log.gyro(),
            self.window.rate_hz,
            self.window.k,
            starts,
        )
    }

    /// Checks that `log`'s median rate is within 2 % of the rate the window was made for.
    pub fn check_rate(&self, log: &ImuLog, what: &str) -> Result<(), ModelError> {
        let r = log.rate_hz();
        if (r - self.window.rate_hz).abs() > 0.02 * self.window.rate_hz {
            return Err(ModelError::FeatureMismatch(format!(
                "{what} is sampled at {r:.3} Hz but the model's windows of {} samples were made for {:.3} Hz",
                self.window.k, self.window.rate_hz
            )));
        }
        Ok(())
    }
}

/// A trained motion classifier. Serialised as JSON with `format` and `version` fields.
///
/// Versions: 1, the paper, unit-vector and statistics features; 2 (this build writes it)
/// adds the `gait` features and the `stand` class ([`crate::STAND_CLASS`], a class the
/// adaptive threshold treats as walking). Both read; a version-1 file never holds either.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Model {
    /// Always `footmark-classifier`.
    pub format: String,
    /// Model-file version (`2`; files of version `1` are read as well).
    pub version: u32,
    /// Class names; label `i` is `classes[i]`.
    pub classes: Vec<String>,
    /// Features and window.
    pub features: FeatureSpec,
    /// Per-channel normalisation fitted on the training windows.
    pub normaliser: Normaliser,
    /// SVM parameters used in training.
    pub params: SvmParams,
    /// The trained one-vs-one SVM.
    pub svm: Svm,
}

/// Classes of sliding windows over a log.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WindowClasses {
    /// Window length K \[samples\].
    pub k: usize,
    /// Samples between window starts.
    pub hop: usize,
    /// First sample of each window.
    pub starts: Vec<usize>,
    /// Predicted label of each window (index into the model's classes).
    pub class: Vec<usize>,
}

impl Model {
    /// Fits the normaliser on `raw` (raw features of `spec`), trains the SVM on the
    /// normalised rows with labels `y` (indices into `classes`).
    pub fn train(
        classes: Vec<String>,
        spec: FeatureSpec,
        raw: &FeatureMatrix,
        y: &[usize],
        params: &SvmParams,
    ) -> Result<Self, ModelError> {
        check_classes(&classes)?;
        if raw.dim() != spec.dim() {
            return Err(ModelError::FeatureMismatch(format!(
                "training rows have {} values, {} features of {} samples have {}",
                raw.dim(),
                spec.kind.name(),
                spec.window.k,
                spec.dim()
            )));
        }
        let normaliser = Normaliser::fit(spec.kind, spec.window.k, raw);
        let mut x = raw.clone();
        normaliser.apply(&mut x);
        let svm = Svm::train(&x, y, classes.len(), params)?;
        Ok(Self {
            format: <crate::model::Model as footmark_core::format::Format>::FORMAT.to_string(),
            version: <crate::model::Model as footmark_core::format::Format>::VERSION,
            classes,
            features: spec,
            normaliser,
            params: *params,
            svm,
        })
    }

    /// Predicted labels of raw feature rows (normalised here).
    pub fn predict(&self, raw: &FeatureMatrix) -> Result<Vec<usize>, ModelError> {
        if raw.dim() != self.features.dim() {
            return Err(ModelError::FeatureMismatch(format!(
                "rows have {} values, the model expects {}",
                raw.dim(),
                self.features.dim()
            )));
        }
        let mut x = raw.clone();
        self.normaliser.apply(&mut x);
        Ok(self.svm.predict(&x)?)
    }

    /// Predicted label of one window of K samples (`accel`, `gyro` of equal length K).
    pub fn predict_window(
        &self,
        accel: &[nalgebra::Vector3<f64>],
        gyro: &[nalgebra::Vector3<f64>],
    ) -> Result<usize, ModelError> {
        let k = self.features.window.k;
        if accel.len() != k || gyro.len() != k {
            return Err(ModelError::FeatureMismatch(format!(
                "window has {} samples, the model expects {k}",
                accel.len().min(gyro.len())
            )));
        }
        let mut v = Vec::with_capacity(self.features.dim());
        self.features
            .kind
            .extract_into(accel, gyro, self.features.window.rate_hz, &mut v);
        self.normaliser.apply_row(&mut v);
        Ok(self.svm.predict_one(&v)?)
    }

    /// Classifies sliding windows of `log` every `hop` samples (`what` names the log in
    /// errors). Checks the sample rate against the model's.
    pub fn classify_log(
        &self,
        log: &ImuLog,
        hop: usize,
        what: &str,
    ) -> Result<WindowClasses, ModelError> {
        self.features.check_rate(log, what)?;
        let k = self.features.window.k;
        let starts = sliding_starts(log.len(), k, hop);
        if starts.is_empty() {
            return Err(ModelError::FeatureMismatch(format!(
                "{what} has {} samples, fewer than one window of {k}",
                log.len()
            )));
        }
        let raw = self.features.extract(log, &starts);
        let class = self.predict(&raw)?;
        Ok(WindowClasses {
            k,
            hop: hop.max(1),
            starts,
            class,
        })
    }

    /// Whether class `class` is the standing class ([`crate::STAND_CLASS`]) of a model of
    /// version 2 or later (in a version-1 file a class of that name is an ordinary one).
    pub fn is_stand_class(&self, class: usize) -> bool {
        self.version >= 2
            && self
                .classes
                .get(class)
                .is_some_and(|c| c == crate::STAND_CLASS)
    }

    /// Label of a class name.
    pub fn class_index(&self, name: &str) -> Option<usize> {
        self.classes.iter().position(|c| c == name)
    }

    /// Writes the model as JSON (atomically).
    pub fn save(&self, path: &Path) -> Result<(), ModelError> {
        footmark_core::atomic::write_atomic(path, |w| {
            serde_json::to_writer(&mut *w, self).map_err(std::io::Error::other)?;
            w.write_all(b"\n")
        })
        .map_err(|cause| ModelError::Io {
            path: path.to_path_buf(),
            cause,
        })
    }

    /// Reads a model file, checking its format, version and internal consistency.
    pub fn load(path: &Path) -> Result<Self, ModelError> {
        let text = std::fs::read_to_string(path).map_err(|cause| ModelError::Io {
            path: path.to_path_buf(),
            cause,
        })?;
        Self::from_json(text.strip_prefix('\u{feff}').unwrap_or(&text), path)
    }

    /// Parses model JSON (`path` only names the source in errors).
    pub fn from_json(text: &str, path: &Path) -> Result<Self, ModelError> {
        let parse = |msg: String| ModelError::Parse {
            path: path.to_path_buf(),
            msg,
        };
        let v: serde_json::Value = serde_json::from_str(text).map_err(|e| parse(e.to_string()))?;
        match v.get("format").and_then(|f| f.as_str()) {
            Some(<crate::model::Model as footmark_core::format::Format>::FORMAT) => {}
            Some(other) => {
                return Err(parse(format!(
                    "format is '{other}', expected '{MODEL_TAG_FORMAT}'"
                )))
            }
            None => return Err(parse("no 'format' field".to_string())),
        }
        let version = v
            .get("version")
            .and_then(|x| x.as_u64())
            .ok_or_else(|| parse("no integer 'version' field".to_string()))?;
        if !(1..=u64::from(<crate::model::Model as footmark_core::format::Format>::VERSION))
            .contains(&version)
        {
            return Err(ModelError::Version {
                path: path.to_path_buf(),
                found: version,
                expected: <crate::model::Model as footmark_core::format::Format>::VERSION,
            });
        }
        let m: Model = serde_json::from_value(v).map_err(|e| parse(e.to_string()))?;
        if m.version < 2 && m.features.kind == FeatureKind::Gait {
            return Err(ModelError::Invalid {
                path: path.to_path_buf(),
                field: "features.kind".into(),
                msg: "gait features need model version 2 (the file says 1)".into(),
            });
        }
        m.check().map_err(|e| match e {
            ModelError::FeatureMismatch(s) => {
                ModelError::FeatureMismatch(format!("{}: {s}", path.display()))
            }
            ModelError::Classes(s) => ModelError::Invalid {
                path: path.to_path_buf(),
                field: "classes".into(),
                msg: s,
            },
            ModelError::Invalid { field, msg, .. } => ModelError::Invalid {
                path: path.to_path_buf(),
                field,
                msg,
            },
            other => other,
        })?;
        Ok(m)
    }

    /// Internal consistency of a deserialised model.
    fn check(&self) -> Result<(), ModelError> {
        check_classes(&self.classes)?;
        self.check_shapes()?;
        self.check_numbers()?;
        self.check_machines()
    }

    /// The SVM's dimension and classes match the features and names, and the support
    /// vectors, coefficients and normaliser have consistent sizes.
    fn check_shapes(&self) -> Result<(), ModelError> {
        let dim = self.features.dim();
        let svm = &self.svm;
        if svm.dim != dim {
            return Err(ModelError::FeatureMismatch(format!(
                "{} features of {} samples have {dim} values but the SVM was trained on {}",
                self.features.kind.name(),
                self.features.window.k,
                svm.dim
            )));
        }
        if svm.n_classes != self.classes.len() {
            return Err(ModelError::Classes(format!(
                "{} class names but the SVM has {} classes",
                self.classes.len(),
                svm.n_classes
            )));
        }
        let n_sv = svm.sv_class.len();
        let ok = svm.support.len() == n_sv * dim
            && svm.sv_norm2.len() == n_sv
            && self.normaliser.mean.len() == self.normaliser.scale.len()
            && !self.normaliser.mean.is_empty()
            && svm.pairs.iter().all(|p| {
                p.a < svm.n_classes
                    && p.b < svm.n_classes
                    && p.sv.len() == p.coef.len()
                    && p.sv.iter().all(|&i| i < n_sv)
            });
        if !ok {
            return Err(ModelError::FeatureMismatch(
                "support vectors, coefficients or normaliser have inconsistent sizes".to_string(),
            ));
        }
        Ok(())
    }

    /// The kernel width, C and the normaliser are finite (and positive where they must be).
    fn check_numbers(&self) -> Result<(), ModelError> {
        let svm = &self.svm;
        if !(svm.gamma.is_finite() && svm.gamma > 0.0) {
            return Err(invalid(
                "svm.gamma",
                format!("kernel width {} is not finite and > 0", svm.gamma),
            ));
        }
        let p = &self.params;
        if !(p.gamma.is_finite() && p.gamma > 0.0 && p.c.is_finite() && p.c > 0.0) {
            return Err(invalid(
                "params",
                format!("C = {} and gamma = {} must be finite and > 0", p.c, p.gamma),
            ));
        }
        if let Some(i) = self
            .normaliser
            .scale
            .iter()
            .position(|s| !(s.is_finite() && *s > 0.0))
        {
            return Err(invalid(
                "normaliser.scale",
                format!(
                    "element {i} is {}, not finite and > 0",
                    self.normaliser.scale[i]
                ),
            ));
        }
        if let Some(i) = self.normaliser.mean.iter().position(|m| !m.is_finite()) {
            return Err(invalid(
                "normaliser.mean",
                format!("element {i} is not finite"),
            ));
        }
        Ok(())
    }

    /// Every support vector has a class of the model, every class pair a machine, every
    /// machine finite coefficients, every support vector finite values.
    fn check_machines(&self) -> Result<(), ModelError> {
        let svm = &self.svm;
        if let Some(i) = svm.sv_class.iter().position(|&c| c >= svm.n_classes) {
            return Err(invalid(
                "svm.sv_class",
                format!(
                    "support vector {i} has class {}, but the model has {} classes",
                    svm.sv_class[i], svm.n_classes
                ),
            ));
        }
        let n = svm.n_classes;
        for a in 0..n {
            for b in a + 1..n {
                if !svm.pairs.iter().any(|q| q.a == a && q.b == b) {
                    return Err(invalid(
                        "svm.pairs",
                        format!(
                            "no machine for classes {a} and {b} ({} pairs for {n} classes, {} needed)",
                            svm.pairs.len(),
                            n * (n - 1) / 2
                        ),
                    ));
                }
            }
        }
        for (k, q) in svm.pairs.iter().enumerate() {
            if q.a == q.b || !q.rho.is_finite() || q.coef.iter().any(|c| !c.is_finite()) {
                return Err(invalid(
                    "svm.pairs",
                    format!("pair {k} ({} vs {}) is degenerate or not finite", q.a, q.b),
                ));
            }
            // The decision sum(coef_i K) - rho with 0 < K <= 1 is within sum|coef| of
            // -rho; a trained machine's support vectors on the margin (decision +-1) put
            // |rho| within sum|coef| + 1. Beyond that one class wins for every input.
            let reach: f64 = q.coef.iter().map(|c| c.abs()).sum();
            if q.rho.abs() > reach + 1.0 {
                return Err(invalid(
                    "svm.pairs",
                    format!(
                        "pair {k} ({} vs {}): rho = {:e} is beyond what its coefficients reach \
                         (|rho| <= sum |coef| + 1 = {}): it would decide class {} for every input",
                        q.a,
                        q.b,
                        q.rho,
                        reach + 1.0,
                        if q.rho > 0.0 { q.b } else { q.a }
                    ),
                ));
            }
        }
        if svm.support.iter().any(|x| !x.is_finite()) || svm.sv_norm2.iter().any(|x| !x.is_finite())
        {
            return Err(invalid(
                "svm.support",
                "a support vector is not finite".into(),
            ));
        }
        Ok(())
    }
}

/// The error of a model field `field` that holds a bad value.
fn invalid(field: &str, msg: String) -> ModelError {
    ModelError::Invalid {
        path: PathBuf::new(),
        field: field.to_string(),
        msg,
    }
}

fn check_classes(classes: &[String]) -> Result<(), ModelError> {
    if classes.len() < 2 {
        return Err(ModelError::Classes(format!(
            "at least 2 classes are needed, found {}",
            classes.len()
        )));
    }
    for (i, c) in classes.iter().enumerate() {
        if c.is_empty() {
            return Err(ModelError::Classes(format!("class {i} has an empty name")));
        }
        if classes[..i].contains(c) {
            return Err(ModelError::Classes(format!("class '{c}' is given twice")));
        }
    }
    Ok(())
}

/// Trains a [`Model`] (see [`Model::train`]).
pub fn train(
    classes: Vec<String>,
    spec: FeatureSpec,
    raw: &FeatureMatrix,
    y: &[usize],
    params: &SvmParams,
) -> Result<Model, ModelError> {
    Model::train(classes, spec, raw, y, params)
}

/// Predicts labels of raw feature rows with `model` (see [`Model::predict`]).
pub fn predict(model: &Model, raw: &FeatureMatrix) -> Result<Vec<usize>, ModelError> {
    model.predict(raw)
}

/// The format tag of [`Model`] files (`format`, `version`).
impl footmark_core::format::Format for Model {
    const FORMAT: &'static str = "footmark-classifier";
    const VERSION: u32 = 2;
}
