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
//!
//! The shortest path, read a file (with `footmark-io`), detect, filter, write:
//!
//! ```
//! use footmark_ins::detect::{Detector, Threshold};
//! use footmark_ins::ekf;
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! # let shared = footmark_testdata::shared_dir();
//! # let out = tempfile::tempdir()?;
//! // a pyshoe .mat or a CSV (t, ax, ay, az \[m/s^2\], gx, gy, gz \[rad/s\], body frame)
//! let file = shared.join("data/pyshoe-vicon/2017-11-22-11-22-03.mat");
//! let log = footmark_io::read_imu(&file, &footmark_io::CsvOptions::default())?;
//! // the paper's SHOE (W = 5 samples) against gamma = 1e7: statistic and flags per sample
//! let found = Detector::paper().detect(&log, &Threshold::Fixed(1e7))?;
//! // footmark's EKF with a zero-velocity update at every flagged sample
//! let traj = ekf::run(&log, &found.zv, &ekf::EkfConfig::default())?;
//! // t, position \[m\], velocity \[m/s\] (navigation frame, z-up), attitude quaternion
//! footmark_io::write_trajectory(&out.path().join("traj.csv"), &traj)?;
//! # assert_eq!(traj.len(), log.len());
//! # let end = traj.states.last().unwrap().p;
//! # assert!(end.xy().norm() < 5.0, "{end}"); // the walk ends near its start
//! # Ok(())
//! # }
//! ```
//!
//! [`ekf::filter`] also returns the covariance diagonal and the biases per sample;
//! [`stream`] runs the same path in constant memory, block by block.

#![warn(missing_docs)]

#[cfg(feature = "adaptive")]
pub mod adaptive;
pub mod detect;
pub mod ekf;
pub mod eval;
#[cfg(feature = "adaptive")]
pub mod learned;
#[cfg(feature = "adaptive")]
pub mod spec;
#[cfg(feature = "adaptive")]
pub mod stream;
#[cfg(feature = "adaptive")]
pub mod tune;
#[cfg(feature = "adaptive")]
mod window_feed;

pub use footmark_core::{Gap, ImuError, ImuLog, NavState, Trajectory};
