//! footmark-benchmark: scores foot-mounted INS variants on a surveyed marker course, as
//! the paper's hallway evaluation (Wagstaff et al., IPIN 2017, section IV-C, Table II).
//!
//! Flow: a campaign manifest ([`campaign`]) names trials (IMU file, trigger presses,
//! marker visit sequence, motion), the marker map and per-subject thresholds and
//! classifier models. Trigger presses are mapped onto the IMU clock ([`triggers`]), each
//! INS trajectory is aligned to the map ([`align`]) and scored ([`score`]); [`run`] does
//! variants x trials in parallel and [`tables`] builds Table II.
//!
//! A variant is footmark's own EKF or an external trajectory ([`external`]: another
//! estimator's files, on the IMU clock by a given or estimated offset), scored the same
//! way. A campaign's ground truth is marker visits or loop closure ([`loops`]: the trial
//! ends where it started; start and end are its leading and trailing stand-still).
//!
//! Units: SI (m, s, rad); navigation/map frame z-up; errors are horizontal (x-y) unless
//! named otherwise.

#![warn(missing_docs)]

pub mod align;
pub mod campaign;
pub mod dense;
pub mod error;
pub mod external;
pub mod footprints;
pub mod loops;
pub mod manifest;
pub mod run;
pub mod score;
pub mod score_inputs;
pub mod single;
pub mod tables;
pub mod track;
pub mod triggers;

pub use align::{FrameAlignment, PlanarTransform};
pub use campaign::{Campaign, Motion};
pub use error::BenchError;
pub use run::{run_campaign, write_results, CampaignResult, RunOptions};
pub use score::{score_trajectory, TrialScore, Visit, VisitError};
pub use tables::{Table2, Table2Block, Table2Metric, Table2Row};
