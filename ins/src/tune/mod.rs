//! Zero-velocity truth from motion capture, precision/recall and F-beta threshold sweeps
//! (paper section IV-A).
//!
//! - [`MocapDetector`]: zero-velocity ground truth from motion-capture foot speed
//!   (central differences of positions, optional smoothing, a speed threshold \[m/s\]).
//!   Capture dropouts and time gaps are left out of the scoring (`None`), never guessed.
//! - [`Confusion`], [`f_beta`]: precision, recall and F-beta of detector decisions against
//!   that truth, sample by sample. Positive = zero velocity (stationary).
//! - [`Sweep`]: detector statistic and truth of one or several trials (pooled sample-wise),
//!   sorted once; precision and recall at every distinct threshold ([`Sweep::exact`]) or on a
//!   log grid ([`Sweep::grid`], [`LogGrid`]) and the F-beta-optimal `gamma` ([`Sweep::optimum`]).
//! - [`stance_recall`]: per trial, the motion capture's stances a detector's flags miss or
//!   split, and its flagged runs that stand nowhere ([`StanceRecallOptions`]: the definition).
//! - [`GammaTable`]: Table I of the paper (optimal gamma per subject for walking and running,
//!   and their means) with JSON, CSV and Markdown writers.
//!
//! The decision rule is the paper's: a sample is declared stationary when its detector
//! statistic is strictly below `gamma` (`T_n < gamma`).

mod error;
mod labels;
mod loo;
mod mocap;
mod motion;
mod recall;
mod score;
mod sweep;
mod table;
mod trials;

pub use crate::detect::{foot_speed, FootSpeed, Smoothing};
pub use error::TuneError;
pub use labels::{parse_labels, read_labels, LabelsError};
pub use loo::{ClassGammaRule, FittedAdaptive, LabelledSet, LabelledTrial, LooError, LooOptions};
pub use mocap::{MocapDetector, MocapTruth};
pub use motion::{defaults, parse_motion, tuned, Motion, TuneDefaults, TUNED};
pub use recall::{
    capture_holds, stance_recall, stance_recall_of_log, stance_speed, truth_stances, StanceRecall,
    StanceRecallOptions,
};
pub use score::{f_beta, Confusion, OperatingPoint};
pub use sweep::{write_curve_csv, LogGrid, Sweep};
pub use table::{GammaTable, SubjectGammas};
pub use trials::{leave_one_out, per_trial, pooled, Search, TrialScores};
