//! Motion classification (paper section III-B / IV-B): windows of K samples, features,
//! an RBF-kernel SVM (one-vs-one), models saved as versioned JSON, and evaluation
//! (confusion matrix, cross-validation, grid search).
//!
//! Typical use: [`WindowConfig::paper`] gives K from the rate; [`PaperProtocol::split`]
//! places training and test windows in a trial; [`FeatureSpec::extract`] makes raw
//! features; [`train`] fits the normaliser and the SVM; [`Model::classify_log`] labels
//! sliding windows of a new recording. [`StandRule`] labels the windows in which the
//! foot stands still (from motion capture) as their own class, and
//! [`leave_one_trial_out`] scores a classifier on trials it was not trained on.

#![warn(missing_docs)]

mod eval;
mod features;
mod labels;
mod loto;
mod matrix;
mod model;
mod svm;
mod window;

pub use eval::{
    cross_validate, fold_assignment, ConfusionMatrix, GridCell, GridResult, GridSearch,
};
pub use features::{
    gait_swings, FeatureKind, GaitSwings, Normaliser, GAIT_FEATURES, GAIT_MIN_STANCE_S,
    GAIT_SMOOTHING_S, GAIT_STILL_RAD_S, STATS_BANDS_HZ,
};
pub use labels::{mean_speed, StandRule, STAND_CLASS};
pub use loto::{leave_one_trial_out, LotoResult, LotoTrial, TrialWindows};
pub use matrix::FeatureMatrix;
pub use model::{predict, train, FeatureSpec, Model, ModelError, WindowClasses};
pub use svm::{PairMachine, Svm, SvmError, SvmParams};
pub use window::{
    sliding_starts, spaced_starts, PaperProtocol, WindowConfig, WindowError, DEFAULT_HOP_S,
};
