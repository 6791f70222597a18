//! footmark-ins: a zero-velocity-aided inertial navigation system for a foot-mounted IMU.
//!
//! Pure Rust, no system library. Conventions used throughout:
//! - SI units (m, s, rad, m/s^2); time stamps in seconds as `f64`.
//! - Navigation frame z-up, gravity along -z; body frame = the sensor's axes.
//! - Hamilton quaternions; `q` rotates body-frame vectors into the navigation frame.
//!
//! The IMU log and trajectory types come from `footmark-core` (re-exported here). The
//! navigation core ([`detect`], [`ekf`], [`eval`]'s metrics) needs no reader: with
//! `default-features = false` this crate depends on `footmark-core`, nalgebra, serde and
//! thiserror only. Feature `io` (default) adds the trial evaluation of files read by
//! `footmark-io`; feature `adaptive` (default) adds the motion-adaptive schedule, streaming
//! navigation and threshold tuning, which use the classifier (`footmark-classify`).

#[cfg(feature = "adaptive")]
pub mod adaptive;
pub mod detect;
pub mod ekf;
pub mod eval;
#[cfg(feature = "adaptive")]
pub mod stream;
#[cfg(feature = "adaptive")]
pub mod tune;

pub use footmark_core::{Gap, ImuError, ImuLog, NavState, Trajectory};
