//! One module per subcommand. Shared helpers for argument types and JSON output.

pub mod bench;
pub mod classify;
pub mod common;
pub mod demo;
pub mod detect;
pub mod footprints;
pub mod info;
pub mod ins;
pub mod points;
pub mod report;
pub mod score;
pub mod simulate;
pub mod survey;
pub mod train;
pub mod train_zv;
pub mod tune;
pub mod vicon_eval;
