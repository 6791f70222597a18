//! Motion classification (paper section III-B / IV-B): windows of K samples, features,
//! an RBF-kernel SVM (one-vs-one), models saved as versioned JSON, and evaluation
//! (confusion matrix, cross-validation, grid search).
//!
//! Typical use: [`WindowConfig::paper`] gives K from the rate; [`PaperProtocol::split`]
//! places training and test windows in a trial; [`FeatureSpec::extract`] makes raw
//! features; [`train`] fits the normaliser and the SVM; [`Model::classify_log`] labels
//! sliding windows of a new recording.

#![warn(missing_docs)]

mod eval;
mod features;
mod matrix;
mod model;
mod svm;
mod window;

pub use eval::{
    cross_validate, fold_assignment, ConfusionMatrix, GridCell, GridResult, GridSearch,
};
pub use features::{FeatureKind, Normaliser, STATS_BANDS_HZ};
pub use matrix::FeatureMatrix;
pub use model::{predict, train, FeatureSpec, Model, ModelError, WindowClasses};
pub use svm::{PairMachine, Svm, SvmError, SvmParams};
pub use window::{sliding_starts, spaced_starts, PaperProtocol, WindowConfig, WindowError};
