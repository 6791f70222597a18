//! The footmark study pipelines: what the `footmark` commands compute, as library
//! functions over the navigation, survey, benchmark and report libraries.
//!
//! Each pipeline takes one configuration value (the commands build it from their flags in
//! one place) and returns a typed result, which is also the JSON the command prints or
//! writes. Every result file carries a `format` name and a `version` ([`results`]), and
//! [`collect`] reads a folder of them back into a report input by those tags, never by
//! sniffing fields or file names.
//!
//! - [`vicon`]: the INS on every pyshoe-vicon trial of a folder, pyshoe's ARMSE and RMSE.
//! - [`fscore`]: F-beta-tuned thresholds of such trials (`vicon-eval --gamma fscore*`).
//! - [`tune`]: the F-beta-optimal threshold of files with motion-capture truth (`tune`).
//! - [`train`]: the paper's classifier training protocol (`train`, and the demo's).
//! - [`train_zv`]: the learned zero-velocity detector, trained with its held-out scores
//!   (`train-zv`).
//! - [`table1`]: the simulated motion-capture Table I sweep (demo).
//! - [`demo`]: the demo's steps (simulate, tune, survey, train, benchmark, report).
//! - [`classify_run`]: a recording's windows labelled by a trained classifier (`classify`).
//! - [`simulate`]: `footmark simulate`'s campaigns and their typed index files.
//! - [`summaries`]: the typed `--json` objects of `info`, `detect`, `ins`, `classify` and
//!   `simulate`.
//!
//! Units are SI (m, s, rad, m/s^2), the navigation frame is z-up; time is in s.
//! Errors are [`StudyError`] values that name the file first, then the place, then the
//! cause ([`error`]).

#![warn(missing_docs)]

pub mod adaptive;
pub mod classify_run;
pub mod collect;
pub mod demo;
pub mod error;
pub mod footprints_run;
pub mod fscore;
pub mod info_run;
pub mod inputs;
pub mod ins_run;
pub mod results;
pub mod run_summaries;
pub mod simulate;
pub mod simulated_campaign;
pub mod study_figures;
pub mod summaries;
pub mod table1;
pub mod train;
pub mod train_zv;
pub mod tune;
pub mod vicon;

pub use error::{Result, StudyError};
pub use inputs::Inputs;
pub use results::ResultFile;

/// Writes one log line on stderr. A failing stderr (closed, a full disk) drops the line:
/// a log is never worth a panic (`eprintln!` panics), and the run's outputs are unharmed.
pub(crate) fn log_line(args: std::fmt::Arguments<'_>) {
    use std::io::Write;
    let mut err = std::io::stderr().lock();
    let _ = writeln!(err, "{args}").and_then(|()| err.flush());
}
