//! The adaptive INS trained on labelled trials only (`footmark vicon-eval --adaptive loo`):
//! a walk/run classifier trained on the labelled trials, and each class's zero-velocity
//! threshold taken from that class's labelled trials, leaving the scored trial out when
//! it is one of them. No trial's own truth is used for its own thresholds.
//!
//! The classifier (issue #28): the gait features ([`FeatureKind::Gait`]) of 2 s windows,
//! sliding every 0.2 s over each whole trial, with a third class `stand` for the windows in
//! which the capture's foot stands ([`StandRule`]; the adaptive threshold gives standing
//! the walking gamma). Held out trial by trial it classifies 95 % of the 9 labelled
//! trials' windows right, standing included (docs/results/real-thresholds.md).
//!
//! Per-class gammas ([`ClassGammaRule`]):
//! - [`ClassGammaRule::Fscore`]: the mean over the class's trials of each trial's
//!   F-beta-optimal gamma against its motion-capture zero-velocity truth, with the paper's
//!   speed threshold and beta^2 per class ([`Motion::defaults`]): the paper's Table I.
//! - [`ClassGammaRule::ErrorOptimal`]: the gamma of a log grid with the least mean 2D
//!   ARMSE (pyshoe's alignment) of the INS over the class's trials.

use super::{per_trial, MocapDetector, Motion, Search, TrialScores, TuneError};
use crate::adaptive::{AdaptiveSchedule, AdaptiveThreshold, MeanFilter};
use crate::detect::{decide, DetectError, Detector, Threshold};
use crate::ekf::{self, EkfConfig, InsError};
use crate::eval::{score, EvalError};
use crate::ImuLog;
use footmark_classify::{
    sliding_starts, FeatureKind, FeatureMatrix, FeatureSpec, Model, ModelError, PaperProtocol,
    StandRule, SvmParams, WindowConfig, WindowError, STAND_CLASS,
};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// How each class's threshold is taken from its labelled trials.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ClassGammaRule {
    /// Mean of the trials' F-beta optima (the paper's Table I).
    Fscore,
    /// The grid gamma of least mean 2D ARMSE over the trials.
    ErrorOptimal,
}

/// Errors of the leave-one-out adaptive INS.
#[derive(Debug, thiserror::Error)]
pub enum LooError {
    /// Tuning a trial's threshold failed.
    #[error("trial {trial}: {source}")]
    Tune {
        /// The trial's name.
        trial: String,
        /// The cause.
        #[source]
        source: TuneError,
    },
    /// A trial too short for the classifier's windows.
    #[error("trial {trial}: {source}")]
    Window {
        /// The trial's name.
        trial: String,
        /// The cause.
        #[source]
        source: WindowError,
    },
    /// Scoring a trial failed.
    #[error("trial {trial}: {source}")]
    Eval {
        /// The trial's name.
        trial: String,
        /// The cause.
        #[source]
        source: EvalError,
    },
    /// Training or running the classifier failed.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The detector failed.
    #[error(transparent)]
    Detect(#[from] DetectError),
    /// The filter failed.
    #[error(transparent)]
    Ins(#[from] InsError),
    /// The labelled trials are unusable (too few, one class only).
    #[error("labelled trials: {0}")]
    Labels(String),
}

/// Settings of the leave-one-out adaptive INS.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LooOptions {
    /// The zero-velocity detector whose threshold adapts.
    pub detector: Detector,
    /// The EKF (for [`ClassGammaRule::ErrorOptimal`]).
    pub ekf: EkfConfig,
    /// Classifier features.
    pub features: FeatureKind,
    /// Classifier window \[s\] (paper: 1 s).
    pub window_s: f64,
    /// Training windows per trial: both halves of the paper's protocol; `None`: sliding
    /// windows over the whole trial every 0.2 s ([`WindowConfig::default_hop`]).
    pub protocol: Option<PaperProtocol>,
    /// The standing class: windows in which the capture's foot stands are labelled
    /// `stand` (`None`: every window takes its trial's class).
    pub stand: Option<StandRule>,
    /// SVM parameters (`gamma` 0: 1 / number of features).
    pub svm: SvmParams,
    /// How each class's gamma is chosen from the training trials.
    pub rule: ClassGammaRule,
    /// Candidate gammas of [`ClassGammaRule::ErrorOptimal`].
    pub grid: Vec<f64>,
    /// The mean filter of the classes.
    pub filter: MeanFilter,
}

impl Default for LooOptions {
    /// pyshoe's block SHOE, footmark's EKF, the gait features of 2 s windows sliding over
    /// the whole trials with a standing class (issue #28; before: the paper's features,
    /// 1 s, 100 windows per half of the paper's protocol, no standing class), the paper's
    /// mean filter, Table I's rule, and a grid of 1e6 .. 1e9 at 4 points per decade.
    fn default() -> Self {
        Self {
            detector: Detector::pyshoe(),
            ekf: EkfConfig::footmark(),
            features: FeatureKind::Gait,
            window_s: 2.0,
            protocol: None,
            stand: Some(StandRule::default()),
            svm: SvmParams {
                c: 1.0,
                gamma: 0.0,
                ..SvmParams::default()
            },
            rule: ClassGammaRule::Fscore,
            grid: (0..=12).map(|i| 10f64.powf(6.0 + i as f64 / 4.0)).collect(),
            filter: MeanFilter::default(),
        }
    }
}

/// One labelled trial, prepared: its windows' features, its F-beta optimum and its error at
/// every grid gamma.
pub struct LabelledTrial {
    /// The trial's name (file stem).
    pub name: String,
    /// Its labelled motion.
    pub motion: Motion,
    features: FeatureMatrix,
    /// Class of each window of `features` (walk 0, run 1, stand 2).
    labels: Vec<usize>,
    /// The trial's own F-beta-optimal gamma (used only for the *other* trials).
    pub fscore_gamma: f64,
    /// 2D ARMSE \[m\] at each gamma of [`LooOptions::grid`].
    pub grid_armse: Vec<f64>,
}

/// The labelled trials, prepared once.
pub struct LabelledSet {
    /// The trials, in the order given.
    pub trials: Vec<LabelledTrial>,
    spec: FeatureSpec,
    options: LooOptions,
}

/// A classifier and per-class gammas fitted without some trial.
pub struct FittedAdaptive {
    /// The classifier.
    pub model: Model,
    /// The walking class's gamma (units of the detector's statistic).
    pub gamma_walk: f64,
    /// The other class's gamma.
    pub gamma_run: f64,
    /// Names of the trials it was fitted on.
    pub trained_on: Vec<String>,
}

impl LabelledSet {
    /// Prepares `(name, motion, log with truth)` triples (all at one rate).
    pub fn prepare(
        trials: Vec<(String, Motion, ImuLog)>,
        options: LooOptions,
    ) -> Result<Self, LooError> {
        let first = trials
            .first()
            .ok_or_else(|| LooError::Labels("no labelled trial".into()))?;
        for (name, m, _) in &trials {
            super::tuned(*m).map_err(|e| LooError::Labels(format!("trial {name}: {e}")))?;
        }
        for m in super::TUNED {
            if !trials.iter().any(|t| t.1 == m) {
                return Err(LooError::Labels(format!(
                    "no trial labelled {}",
                    m.short_name()
                )));
            }
        }
        let rate = first.2.rate_hz();
        let window =
            WindowConfig::from_rate(rate, options.window_s).map_err(|source| LooError::Window {
                trial: first.0.clone(),
                source,
            })?;
        let spec = FeatureSpec {
            kind: options.features,
            window,
        };
        let prepared: Result<Vec<LabelledTrial>, LooError> = trials
            .into_par_iter()
            .map(|(name, motion, log)| prepare_one(name, motion, &log, &spec, &options))
            .collect();
        Ok(Self {
            trials: prepared?,
            spec,
            options,
        })
    }

    /// Fits the classifier and the per-class gammas on every labelled trial but `exclude`.
    pub fn fit(&self, exclude: Option<&str>) -> Result<FittedAdaptive, LooError> {
        self.fit_without(exclude.as_slice())
    }

    /// Fits the classifier and the per-class gammas on every labelled trial not named in
    /// `exclude` (e.g. all trials of one recording day). Fails when a class has no trial
    /// left.
    pub fn fit_without(&self, exclude: &[&str]) -> Result<FittedAdaptive, LooError> {
        let used: Vec<&LabelledTrial> = self
            .trials
            .iter()
            .filter(|t| !exclude.contains(&t.name.as_str()))
            .collect();
        let mut classes = vec![
            Motion::Walking.short_name().to_string(),
            Motion::Running.short_name().to_string(),
        ];
        if self.options.stand.is_some() {
            classes.push(STAND_CLASS.to_string());
        }
        let mut x = FeatureMatrix::new(self.spec.dim());
        let mut y = Vec::new();
        for t in &used {
            x.append(&t.features);
            y.extend_from_slice(&t.labels);
        }
        if classes.len() > 2 && !y.contains(&2) {
            classes.pop(); // no standing window to learn from
        }
        for m in super::TUNED {
            if !used.iter().any(|t| t.motion == m) {
                return Err(LooError::Labels(format!(
                    "no {} trial left once {} are left out",
                    m.short_name(),
                    if exclude.is_empty() {
                        "none".to_string()
                    } else {
                        exclude.join(", ")
                    }
                )));
            }
        }
        let mut params = self.options.svm;
        if params.gamma <= 0.0 {
            params.gamma = 1.0 / self.spec.dim() as f64;
        }
        let model = Model::train(classes, self.spec, &x, &y, &params)?;
        let gamma_of = |m: Motion| -> Result<f64, LooError> {
            let of: Vec<&&LabelledTrial> = used.iter().filter(|t| t.motion == m).collect();
            if of.is_empty() {
                return Err(LooError::Labels(format!(
                    "no {} trial left once {} are left out",
                    m.short_name(),
                    exclude.join(", ")
                )));
            }
            Ok(match self.options.rule {
                ClassGammaRule::Fscore => {
                    of.iter().map(|t| t.fscore_gamma).sum::<f64>() / of.len() as f64
                }
                ClassGammaRule::ErrorOptimal => {
                    let mean = |i: usize| of.iter().map(|t| t.grid_armse[i]).sum::<f64>();
                    let best = (0..self.options.grid.len())
                        .min_by(|&a, &b| mean(a).total_cmp(&mean(b)))
                        .ok_or_else(|| LooError::Labels("empty gamma grid".into()))?;
                    self.options.grid[best]
                }
            })
        };
        Ok(FittedAdaptive {
            model,
            gamma_walk: gamma_of(Motion::Walking)?,
            gamma_run: gamma_of(Motion::Running)?,
            trained_on: used.iter().map(|t| t.name.clone()).collect(),
        })
    }

    /// The options the set was prepared with.
    pub fn options(&self) -> &LooOptions {
        &self.options
    }
}

impl FittedAdaptive {
    /// The per-sample threshold of `log` (batch schedule, windows every 0.2 s, walking
    /// class "walk"; standing takes the walking gamma).
    pub fn thresholds(
        &self,
        log: &ImuLog,
        filter: MeanFilter,
        what: &str,
    ) -> Result<Threshold, ModelError> {
        Ok(Threshold::PerSample(
            self.schedule(log, filter, what)?.gamma,
        ))
    }

    /// The batch adaptive schedule of `log` with this fit's classifier and gammas.
    pub fn schedule(
        &self,
        log: &ImuLog,
        filter: MeanFilter,
        what: &str,
    ) -> Result<AdaptiveSchedule, ModelError> {
        let p = AdaptiveThreshold {
            gamma_walk: self.gamma_walk,
            gamma_run: self.gamma_run,
            filter,
            hop: self.model.features.window.default_hop(),
            walk_class: Motion::Walking.short_name().to_string(),
        };
        AdaptiveSchedule::compute(&self.model, log, &p, what)
    }
}

fn prepare_one(
    name: String,
    motion: Motion,
    log: &ImuLog,
    spec: &FeatureSpec,
    o: &LooOptions,
) -> Result<LabelledTrial, LooError> {
    let k = spec.window.k;
    let starts: Vec<usize> = match &o.protocol {
        Some(p) => {
            let (train, test) =
                p.split(log.len(), k, &name)
                    .map_err(|source| LooError::Window {
                        trial: name.clone(),
                        source,
                    })?;
            train.into_iter().chain(test).collect()
        }
        None => sliding_starts(log.len(), k, spec.window.default_hop()),
    };
    if starts.is_empty() {
        return Err(LooError::Window {
            trial: name.clone(),
            source: WindowError::SegmentTooShort {
                what: name.clone(),
                len: log.len(),
                k,
            },
        });
    }
    let features = spec.extract(log, &starts);
    let class = usize::from(motion == Motion::Running);
    let labels = match o.stand {
        Some(rule) => rule.labels(log, &starts, k, class, 2),
        None => vec![class; starts.len()],
    };
    let stat = o.detector.statistic(log)?;
    let tune_err = |source| LooError::Tune {
        trial: name.clone(),
        source,
    };
    // checked in LabelledSet::prepare
    let d = super::defaults(motion).map_err(|e| LooError::Labels(format!("trial {name}: {e}")))?;
    let truth = MocapDetector::new(d.speed_threshold_mps)
        .and_then(|m| m.truth(log))
        .map_err(tune_err)?;
    let scores = TrialScores {
        name: name.clone(),
        statistic: stat.clone(),
        truth: truth.zv,
    };
    let fscore_gamma = per_trial(std::slice::from_ref(&scores), d.beta2, Search::Exact)
        .map_err(tune_err)?[0]
        .gamma;
    let truth_p = log.truth().ok_or(LooError::Tune {
        trial: name.clone(),
        source: TuneError::NoTruth,
    })?;
    let mut grid_armse = Vec::with_capacity(o.grid.len());
    for &g in &o.grid {
        let zv = decide(&stat, &Threshold::Fixed(g))?;
        let traj = ekf::run(log, &zv, &o.ekf)?;
        let e = score(&traj.positions(), truth_p).map_err(|source| LooError::Eval {
            trial: name.clone(),
            source,
        })?;
        grid_armse.push(e.armse_2d);
    }
    Ok(LabelledTrial {
        name,
        motion,
        features,
        labels,
        fscore_gamma,
        grid_armse,
    })
}
