//! One module per subcommand. Shared helpers for argument types and JSON output.

pub mod classify;
pub mod common;
pub mod info;
pub mod simulate;
pub mod survey;
pub mod train;
pub mod detect;
pub mod ins;
pub mod vicon_eval;
pub mod tune;
pub mod report;
pub mod demo;
pub mod bench;
#[cfg(feature = "vision")]
pub mod camera_gt;
#[cfg(feature = "vision")]
pub mod detect_tags;
#[cfg(feature = "vision")]
pub mod tags;
