//! One module per subcommand. Shared helpers for argument types and JSON output.

pub mod bench;
#[cfg(feature = "vision")]
pub mod camera_gt;
pub mod classify;
pub mod common;
pub mod demo;
pub mod detect;
#[cfg(feature = "vision")]
pub mod detect_tags;
pub mod info;
pub mod ins;
pub mod report;
pub mod simulate;
pub mod survey;
#[cfg(feature = "vision")]
pub mod tags;
pub mod train;
pub mod tune;
pub mod vicon_eval;
