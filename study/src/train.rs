//! The paper's classifier training protocol (section III-B): per trial, 1000 samples
//! dropped at each end, the first half of the rest for training and the second half for
//! testing, evenly spaced windows of 1 s; an RBF SVM on normalised features, optionally
//! cross-validated over a (C, gamma) grid with trials kept whole within a fold
//! (`footmark train`, and the demo's six-class classifier).
//!
//! Two additions for classifying whole recordings (issue #28): a standing class
//! ([`StandRule`]: windows in which the motion capture's foot hardly moves are labelled
//! `stand`, whatever the trial's class), and a leave-one-trial-out score: every trial
//! classified, over all of it (standing included, nothing cropped), by a model trained on
//! the other trials only.

use crate::error::NameWrite;
use crate::{Inputs, Result, StudyError};
use footmark_classify::{
    leave_one_trial_out, sliding_starts, spaced_starts, ConfusionMatrix, FeatureKind,
    FeatureMatrix, FeatureSpec, GridSearch, LotoResult, Model, Normaliser, PaperProtocol,
    StandRule, SvmParams, TrialWindows, WindowConfig, STAND_CLASS,
};
use footmark_core::format::Format;
use footmark_core::ImuLog;
use footmark_io::MatValue;
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Training and test windows of a set of trials under the paper's protocol.
#[derive(Debug, Clone)]
pub struct WindowSets {
    /// The features of every window.
    pub spec: FeatureSpec,
    /// Raw training windows.
    pub train: FeatureMatrix,
    /// Their classes.
    pub train_y: Vec<usize>,
    /// Their trial index (cross-validation keeps trials whole).
    pub train_trial: Vec<usize>,
    /// Raw test windows.
    pub test: FeatureMatrix,
    /// Their classes.
    pub test_y: Vec<usize>,
    trials: usize,
}

impl WindowSets {
    /// No windows yet.
    pub fn new(spec: FeatureSpec) -> Self {
        Self {
            spec,
            train: FeatureMatrix::new(spec.dim()),
            train_y: Vec::new(),
            train_trial: Vec::new(),
            test: FeatureMatrix::new(spec.dim()),
            test_y: Vec::new(),
            trials: 0,
        }
    }

    /// Adds the training and test windows of one trial of class `class` (`what` names it
    /// in errors).
    pub fn add(
        &mut self,
        log: &ImuLog,
        class: usize,
        protocol: &PaperProtocol,
        what: &str,
    ) -> Result<()> {
        self.add_labelled(log, class, None, protocol, what)
    }

    /// [`WindowSets::add`], with the windows in which the foot stands (by `stand`'s rule,
    /// from `log`'s truth) labelled with the class `stand.1` instead.
    pub fn add_labelled(
        &mut self,
        log: &ImuLog,
        class: usize,
        stand: Option<(StandRule, usize)>,
        protocol: &PaperProtocol,
        what: &str,
    ) -> Result<()> {
        let k = self.spec.window.k;
        let (s_train, s_test) = protocol.split(log.len(), k, what)?;
        let labels = |starts: &[usize]| match stand {
            Some((rule, sc)) => rule.labels(log, starts, k, class, sc),
            None => vec![class; starts.len()],
        };
        self.train.append(&self.spec.extract(log, &s_train));
        self.test.append(&self.spec.extract(log, &s_test));
        self.train_y.extend(labels(&s_train));
        self.train_trial
            .extend(std::iter::repeat_n(self.trials, s_train.len()));
        self.test_y.extend(labels(&s_test));
        self.trials += 1;
        Ok(())
    }
}

/// A class and its recordings.
#[derive(Debug, Clone, PartialEq)]
pub struct ClassFiles {
    /// Class name (the model's label).
    pub name: String,
    /// Its recordings.
    pub files: Vec<PathBuf>,
}

/// A training run.
#[derive(Debug, Clone, PartialEq)]
pub struct TrainConfig {
    /// Classes and their recordings (at least two classes, names distinct).
    pub classes: Vec<ClassFiles>,
    /// Extra recordings used only for testing (whole trials), named by training class.
    pub test_classes: Vec<ClassFiles>,
    /// Where to write the model (JSON).
    pub out: PathBuf,
    /// Features.
    pub features: FeatureKind,
    /// Window length \[s\].
    pub window_s: f64,
    /// SVM parameters; `gamma` None = 1 / number of features.
    pub c: f64,
    /// RBF kernel width.
    pub gamma: Option<f64>,
    /// Grid of C values (empty = `c` alone).
    pub grid_c: Vec<f64>,
    /// Grid of gamma values (empty = `gamma` alone).
    pub grid_gamma: Vec<f64>,
    /// Cross-validation folds; below 2 skips it.
    pub folds: usize,
    /// Seed of the fold shuffle.
    pub seed: u64,
    /// Samples dropped at each end, windows per half trial.
    pub protocol: PaperProtocol,
    /// Kernel storage per binary problem \[MiB\].
    pub cache_mib: usize,
    /// Also write the normalised windows and test predictions to this MATLAB file.
    pub export: Option<PathBuf>,
    /// Label standing windows (from each recording's motion-capture truth) as a class
    /// `stand` of their own.
    pub stand: Option<StandRule>,
    /// Also score the classifier leave-one-trial-out ([`LotoSummary`]).
    pub leave_one_trial_out: bool,
}

/// Accuracy and confusion counts (rows: truth, columns: prediction).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConfusionSummary {
    /// Share of windows classified right.
    pub accuracy: f64,
    /// Mean over classes of the per-class accuracy.
    pub mean_accuracy: f64,
    /// Per class (null: no window of the class).
    pub per_class_accuracy: Vec<Option<f64>>,
    /// Counts.
    pub confusion: Vec<Vec<usize>>,
}

impl From<&ConfusionMatrix> for ConfusionSummary {
    fn from(cm: &ConfusionMatrix) -> Self {
        Self {
            accuracy: cm.accuracy(),
            mean_accuracy: cm.mean_accuracy(),
            per_class_accuracy: cm.per_class_accuracy(),
            confusion: cm.counts.clone(),
        }
    }
}

/// Windows per class name.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WindowCounts {
    /// Training windows per class.
    pub train: BTreeMap<String, usize>,
    /// Test windows per class.
    pub test: BTreeMap<String, usize>,
}

/// The result of a training run (`footmark train --json`), format `footmark-train`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainResult {
    /// `footmark-train`.
    pub format: String,
    /// Format version.
    pub version: u32,
    /// The model file.
    pub model: String,
    /// Class names.
    pub classes: Vec<String>,
    /// Feature kind name.
    pub features: String,
    /// Window length K \[samples\].
    pub k: usize,
    /// Sample rate \[Hz\].
    pub rate_hz: f64,
    /// Features per window.
    pub dim: usize,
    /// SVM C used.
    pub c: f64,
    /// RBF gamma used.
    pub gamma: f64,
    /// Windows per class.
    pub windows: WindowCounts,
    /// Cross-validated accuracy of the chosen cell.
    pub cv_accuracy: Option<f64>,
    /// Folds.
    pub folds: usize,
    /// The grid search (null when not run).
    pub grid: serde_json::Value,
    /// Test half of the training trials.
    pub test: ConfusionSummary,
    /// The test-only trials, when given.
    pub other_trials: Option<ConfusionSummary>,
    /// Support vectors.
    pub n_support: usize,
    /// Training time \[s\] (not deterministic).
    pub train_s: f64,
    /// Prediction time per window \[s\] (not deterministic).
    pub predict_s_per_window: f64,
    /// The leave-one-trial-out score, when asked for (absent otherwise).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub leave_one_trial_out: Option<Box<LotoSummary>>,
}

/// One trial's leave-one-trial-out score.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LotoTrialSummary {
    /// The recording.
    pub trial: String,
    /// Its class.
    pub class: String,
    /// Its windows.
    pub windows: usize,
    /// Share of its windows classified right.
    pub accuracy: f64,
    /// Counts (rows: truth, columns: prediction).
    pub confusion: Vec<Vec<usize>>,
}

/// The leave-one-trial-out score (`--leave-one-trial-out`): each recording's sliding
/// windows (every `hop` samples over the whole recording: nothing cropped, standing
/// included) classified by a model trained, with the run's features and SVM parameters,
/// on the sliding windows of all the other recordings. With a standing class, a window's
/// truth is `stand` where the foot stands ([`StandRule`]) and the recording's class
/// elsewhere; without one, always the recording's class.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LotoSummary {
    /// Samples between window starts.
    pub hop: usize,
    /// The standing rule, when there is a standing class.
    pub stand: Option<StandRule>,
    /// All windows of all recordings pooled.
    pub pooled: ConfusionSummary,
    /// Windows whose truth is not `stand`: the share classified as their recording's
    /// class (the walk/run accuracy of the moving windows).
    pub motion_accuracy: f64,
    /// Mean over recordings of each recording's accuracy.
    pub mean_trial_accuracy: f64,
    /// Per recording, in the order given.
    pub trials: Vec<LotoTrialSummary>,
}

/// A recording read for training.
struct Recording {
    path: PathBuf,
    class: usize,
    log: ImuLog,
}

fn read_class_files(
    sets: &[ClassFiles],
    classes: &[String],
    inputs: &dyn Inputs,
) -> Result<Vec<Recording>> {
    let mut out = Vec::new();
    for set in sets {
        let class = (classes.iter().position(|c| *c == set.name)).ok_or_else(|| {
            StudyError::UnknownClass {
                class: set.name.clone(),
            }
        })?;
        for f in &set.files {
            let log = inputs.read_imu(f)?;
            out.push(Recording {
                path: f.clone(),
                class,
                log,
            });
        }
    }
    Ok(out)
}

fn check_rate(log: &ImuLog, path: &Path, rate: f64) -> Result<()> {
    let r = log.rate_hz();
    if (r - rate).abs() > 0.02 * rate {
        return Err(StudyError::RateMismatch {
            path: path.to_path_buf(),
            rate_hz: r,
            first_hz: rate,
        });
    }
    Ok(())
}

/// Windows of whole test-only trials: `2 x windows_per_half` evenly spaced windows each
/// (standing windows labelled by `stand` when given).
fn whole_trial_windows(
    trials: &[Recording],
    spec: FeatureSpec,
    p: &PaperProtocol,
    stand: Option<(StandRule, usize)>,
) -> Result<(FeatureMatrix, Vec<usize>)> {
    let (mut x, mut y) = (FeatureMatrix::new(spec.dim()), Vec::new());
    for t in trials {
        let begin = p.crop.min(t.log.len());
        let end = t.log.len().saturating_sub(p.crop).max(begin);
        let what = t.path.display().to_string();
        let s = spaced_starts(begin, end, spec.window.k, 2 * p.windows_per_half, &what)?;
        x.append(&spec.extract(&t.log, &s));
        match stand {
            Some((rule, sc)) => y.extend(rule.labels(&t.log, &s, spec.window.k, t.class, sc)),
            None => y.extend(std::iter::repeat_n(t.class, s.len())),
        }
    }
    Ok((x, y))
}

impl TrainConfig {
    /// The grid search (or the single cell) on the normalised training windows: the
    /// chosen parameters, the cross-validated accuracy and the grid as JSON.
    fn cross_validate(
        &self,
        w: &WindowSets,
        classes: usize,
        params: &mut SvmParams,
    ) -> Result<(Option<f64>, serde_json::Value)> {
        if self.folds < 2 {
            return Ok((None, serde_json::Value::Null));
        }
        let norm = Normaliser::fit(w.spec.kind, w.spec.window.k, &w.train);
        let mut x = w.train.clone();
        norm.apply(&mut x);
        let or = |v: &Vec<f64>, d: f64| if v.is_empty() { vec![d] } else { v.clone() };
        let grid = GridSearch {
            c: or(&self.grid_c, params.c),
            gamma: or(&self.grid_gamma, params.gamma),
            folds: self.folds,
            seed: self.seed,
        };
        crate::log_line(format_args!(
            "cross-validating {} x {} grid cells with {} folds on {} windows",
            grid.c.len(),
            grid.gamma.len(),
            grid.folds,
            x.rows()
        ));
        let r = grid.run(&x, &w.train_y, classes, Some(&w.train_trial), params)?;
        params.c = r.best.c;
        params.gamma = r.best.gamma;
        Ok((r.best.accuracy, serde_json::to_value(&r)?))
    }
}

fn count(classes: &[String], y: &[usize]) -> BTreeMap<String, usize> {
    (classes.iter().enumerate())
        .map(|(i, c)| (c.clone(), y.iter().filter(|&&l| l == i).count()))
        .collect()
}

/// The windows of a training run: training classes' halves and the test-only trials.
struct Windows {
    classes: Vec<String>,
    rate_hz: f64,
    sets: WindowSets,
    /// Windows of the test-only trials and their classes (None: no such trials).
    other: Option<(FeatureMatrix, Vec<usize>)>,
    /// The training recordings.
    trials: Vec<Recording>,
    /// The standing rule and the standing class's label, when there is one.
    stand: Option<(StandRule, usize)>,
}

impl TrainConfig {
    /// Reads the recordings (one rate for all) and cuts their windows.
    fn windows(&self, inputs: &dyn Inputs) -> Result<Windows> {
        let mut classes: Vec<String> = self.classes.iter().map(|s| s.name.clone()).collect();
        let trials = read_class_files(&self.classes, &classes, inputs)?;
        if classes.len() < 2 {
            return Err(StudyError::TooFewClasses);
        }
        let tests = read_class_files(&self.test_classes, &classes, inputs)?;
        let stand = match self.stand {
            Some(rule) => {
                if classes.iter().any(|c| c == STAND_CLASS) {
                    return Err(StudyError::InvalidOption(format!(
                        "--stand-speed adds the class '{STAND_CLASS}': a --class of that name is not allowed with it"
                    )));
                }
                if let Some(t) = trials
                    .iter()
                    .chain(&tests)
                    .find(|t| t.log.truth().is_none())
                {
                    return Err(StudyError::InvalidOption(format!(
                        "--stand-speed labels standing from motion-capture positions, and {} has none",
                        t.path.display()
                    )));
                }
                classes.push(STAND_CLASS.to_string());
                Some((rule, classes.len() - 1))
            }
            None => None,
        };
        let rate_hz = trials[0].log.rate_hz();
        for t in trials.iter().chain(&tests) {
            check_rate(&t.log, &t.path, rate_hz)?;
        }
        let mut sets = WindowSets::new(FeatureSpec {
            kind: self.features,
            window: WindowConfig::from_rate(rate_hz, self.window_s)?,
        });
        for t in &trials {
            let what = t.path.display().to_string();
            sets.add_labelled(&t.log, t.class, stand, &self.protocol, &what)?;
        }
        let other = match tests.is_empty() {
            true => None,
            false => Some(whole_trial_windows(
                &tests,
                sets.spec,
                &self.protocol,
                stand,
            )?),
        };
        Ok(Windows {
            classes,
            rate_hz,
            sets,
            other,
            trials,
            stand,
        })
    }
}

/// The leave-one-trial-out score of `trials` (see [`LotoSummary`]).
fn loto(
    trials: &[Recording],
    classes: &[String],
    spec: FeatureSpec,
    stand: Option<(StandRule, usize)>,
    params: &SvmParams,
) -> Result<LotoSummary> {
    let k = spec.window.k;
    let hop = spec.window.default_hop();
    let mut sets = Vec::with_capacity(trials.len());
    for t in trials {
        let starts = sliding_starts(t.log.len(), k, hop);
        if starts.is_empty() {
            return Err(footmark_classify::WindowError::SegmentTooShort {
                what: t.path.display().to_string(),
                len: t.log.len(),
                k,
            }
            .into());
        }
        let y = match stand {
            Some((rule, sc)) => rule.labels(&t.log, &starts, k, t.class, sc),
            None => vec![t.class; starts.len()],
        };
        sets.push(TrialWindows {
            name: t.path.display().to_string(),
            x: spec.extract(&t.log, &starts),
            y,
        });
    }
    crate::log_line(format_args!(
        "leave-one-trial-out: {} models on {} windows",
        trials.len(),
        sets.iter().map(|s| s.y.len()).sum::<usize>()
    ));
    let r: LotoResult = leave_one_trial_out(classes, spec, &sets, params)?;
    let stand_class = stand.map(|(_, sc)| sc);
    let motion_rows: Vec<&Vec<usize>> = (r.pooled.counts.iter().enumerate())
        .filter(|&(i, _)| Some(i) != stand_class)
        .map(|(_, row)| row)
        .collect();
    let moving: usize = motion_rows
        .iter()
        .map(|row| row.iter().sum::<usize>())
        .sum();
    let right: usize = (r.pooled.counts.iter().enumerate())
        .filter(|&(i, _)| Some(i) != stand_class)
        .map(|(i, row)| row[i])
        .sum();
    Ok(LotoSummary {
        hop,
        stand: stand.map(|(rule, _)| rule),
        pooled: (&r.pooled).into(),
        motion_accuracy: if moving == 0 {
            0.0
        } else {
            right as f64 / moving as f64
        },
        mean_trial_accuracy: r.mean_trial_accuracy(),
        trials: (r.trials.iter().zip(trials))
            .map(|(lt, t)| LotoTrialSummary {
                trial: lt.name.clone(),
                class: classes[t.class].clone(),
                windows: lt.confusion.counts.iter().flatten().sum(),
                accuracy: lt.confusion.accuracy(),
                confusion: lt.confusion.counts.clone(),
            })
            .collect(),
    })
}

/// Reads the recordings, trains, tests, saves the model (and the export) and returns the
/// result.
pub fn train(c: &TrainConfig, inputs: &dyn Inputs) -> Result<TrainResult> {
    let Windows {
        classes,
        rate_hz,
        sets: w,
        other,
        trials,
        stand,
    } = c.windows(inputs)?;
    let dim = w.spec.dim();
    let mut params = SvmParams {
        c: c.c,
        gamma: c.gamma.unwrap_or(1.0 / dim as f64),
        cache_mib: c.cache_mib,
        ..SvmParams::default()
    };
    let (cv_accuracy, grid) = c.cross_validate(&w, classes.len(), &mut params)?;
    crate::log_line(format_args!(
        "training on {} windows of {} features (C = {}, gamma = {})",
        w.train.rows(),
        dim,
        params.c,
        params.gamma
    ));
    let t0 = Instant::now();
    let model = Model::train(classes.clone(), w.spec, &w.train, &w.train_y, &params)?;
    let train_s = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let pred = model.predict(&w.test)?;
    let predict_s = t1.elapsed().as_secs_f64();
    let confusion =
        |y: &[usize], p: &[usize]| (&ConfusionMatrix::new(classes.clone(), y, p)).into();
    let test = confusion(&w.test_y, &pred);
    let other_trials = match &other {
        Some((x, y)) => Some(confusion(y, &model.predict(x)?)),
        None => None,
    };
    let leave_one_trial_out = match c.leave_one_trial_out {
        true => Some(Box::new(loto(&trials, &classes, w.spec, stand, &params)?)),
        false => None,
    };
    model.save(&c.out)?;
    if let Some(path) = &c.export {
        export_mat(path, &model, &w, &pred, &params).name_write(path)?;
    }
    Ok(TrainResult {
        format: TrainResult::FORMAT.into(),
        version: TrainResult::VERSION,
        model: c.out.display().to_string(),
        windows: WindowCounts {
            train: count(&classes, &w.train_y),
            test: count(&classes, &w.test_y),
        },
        features: w.spec.kind.name().to_string(),
        k: w.spec.window.k,
        rate_hz,
        dim,
        c: params.c,
        gamma: params.gamma,
        cv_accuracy,
        folds: c.folds,
        grid,
        test,
        other_trials,
        n_support: model.svm.n_support(),
        train_s,
        predict_s_per_window: predict_s / w.test.rows().max(1) as f64,
        leave_one_trial_out,
        classes,
    })
}

fn mat_matrix(x: &FeatureMatrix) -> MatValue {
    // MATLAB is column-major: element (r, c) at c * rows + r.
    let (rows, cols) = (x.rows(), x.dim());
    let mut data = vec![0.0; rows * cols];
    for r in 0..rows {
        for (c, &v) in x.row(r).iter().enumerate() {
            data[c * rows + r] = v;
        }
    }
    MatValue::Double { rows, cols, data }
}

fn mat_labels(y: &[usize]) -> MatValue {
    MatValue::Int64 {
        rows: y.len(),
        cols: 1,
        data: y.iter().map(|&v| v as i64).collect(),
    }
}

/// The normalised training and test windows, labels, footmark's test predictions and the
/// SVM parameters as a MATLAB file (for the scikit-learn side-by-side).
fn export_mat(
    path: &Path,
    model: &Model,
    w: &WindowSets,
    pred: &[usize],
    p: &SvmParams,
) -> std::io::Result<()> {
    let normalised = |raw: &FeatureMatrix| {
        let mut x = raw.clone();
        model.normaliser.apply(&mut x);
        x
    };
    let scalar = |v: f64| MatValue::Double {
        rows: 1,
        cols: 1,
        data: vec![v],
    };
    footmark_io::write_mat(
        path,
        &[
            ("train_x", mat_matrix(&normalised(&w.train))),
            ("train_y", mat_labels(&w.train_y)),
            ("test_x", mat_matrix(&normalised(&w.test))),
            ("test_y", mat_labels(&w.test_y)),
            ("footmark_pred", mat_labels(pred)),
            ("C", scalar(p.c)),
            ("gamma", scalar(p.gamma)),
        ],
    )
}

impl TrainResult {
    /// The summary `footmark train` prints: model, classes, support vectors, training
    /// windows per class, accuracies \[%\] and training time \[s\] (no trailing newline).
    pub fn text(&self) -> String {
        let counts: serde_json::Map<String, serde_json::Value> = (self.windows.train.iter())
            .map(|(c, n)| (c.clone(), serde_json::json!(n)))
            .collect();
        let mut t = vec![
            format!(
                "model {} ({} classes, {} support vectors)",
                self.model,
                self.classes.len(),
                self.n_support
            ),
            format!("  training windows   {counts:?}"),
        ];
        if let Some(cv) = self.cv_accuracy {
            t.push(format!("  cross-validated    {:.2} %", 100.0 * cv));
        }
        t.push(format!(
            "  test accuracy      {:.2} % (mean per class {:.2} %)",
            100.0 * self.test.accuracy,
            100.0 * self.test.mean_accuracy
        ));
        if let Some(l) = &self.leave_one_trial_out {
            t.push(format!(
                "  leave-one-trial-out {:.2} % of {} windows (moving windows {:.2} %, mean per trial {:.2} %)",
                100.0 * l.pooled.accuracy,
                l.pooled.confusion.iter().flatten().sum::<usize>(),
                100.0 * l.motion_accuracy,
                100.0 * l.mean_trial_accuracy
            ));
            for tr in &l.trials {
                t.push(format!(
                    "    {:<6} {:6.2} %  {}",
                    tr.class,
                    100.0 * tr.accuracy,
                    tr.trial
                ));
            }
        }
        t.push(format!("  training time      {:.2} s", self.train_s));
        t.join("\n")
    }
}

impl Format for TrainResult {
    const FORMAT: &'static str = "footmark-train";
    const VERSION: u32 = 1;
}
