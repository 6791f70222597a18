//! footmark-benchmark: scores foot-mounted INS variants on a surveyed marker course, as
//! the paper's hallway evaluation (Wagstaff et al., IPIN 2017, section IV-C, Table II).
//!
//! Flow: a campaign manifest ([`campaign`]) names trials (IMU file, trigger presses,
//! marker visit sequence, motion), the marker map and per-subject thresholds and
//! classifier models. Trigger presses are mapped onto the IMU clock ([`triggers`]), each
//! INS trajectory is aligned to the map ([`align`]) and scored ([`score`]); [`run`] does
//! variants x trials in parallel and [`tables`] builds Table II.
//!
//! Units: SI (m, s, rad); navigation/map frame z-up; errors are horizontal (x-y) unless
//! named otherwise.

pub mod align;
pub mod campaign;
pub mod error;
pub mod run;
pub mod score;
pub mod simulated;
pub mod tables;
pub mod triggers;

pub use align::{FrameAlignment, PlanarTransform};
pub use campaign::{Campaign, Motion};
pub use error::BenchError;
pub use run::{
    run_campaign, write_results, CampaignResult, RunOptions, RESULTS_FORMAT, RESULTS_VERSION,
};
pub use score::{score_trajectory, TrialScore, Visit, VisitError};
pub use simulated::SimulatedCampaign;
pub use tables::{Table2, Table2Block, Table2Row};
