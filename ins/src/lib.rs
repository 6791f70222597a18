//! footmark-ins: a zero-velocity-aided inertial navigation system for a foot-mounted IMU.
//!
//! Pure Rust, no system library. Conventions used throughout:
//! - SI units (m, s, rad, m/s^2); time stamps in seconds as `f64`.
//! - Navigation frame z-up, gravity along -z; body frame = the sensor's axes.
//! - Hamilton quaternions; `q` rotates body-frame vectors into the navigation frame.
//!
//! The shortest path, read a file, detect, filter, write:
//!
//! ```
//! use footmark_ins::detect::{Detector, Threshold};
//! use footmark_ins::{ekf, io};
//! # fn main() -> Result<(), Box<dyn std::error::Error>> {
//! # let shared = footmark_ins::shared::shared_dir();
//! # let out = tempfile::tempdir()?;
//! // a pyshoe .mat or a CSV (t, ax, ay, az [m/s^2], gx, gy, gz [rad/s], body frame)
//! let file = shared.join("data/pyshoe-vicon/2017-11-22-11-22-03.mat");
//! let log = io::read_imu(&file, &io::CsvOptions::default())?;
//! // the paper's SHOE (W = 5 samples) against gamma = 1e7: statistic and flags per sample
//! let found = Detector::paper().detect(&log, &Threshold::Fixed(1e7))?;
//! // footmark's EKF with a zero-velocity update at every flagged sample
//! let traj = ekf::run(&log, &found.zv, &ekf::EkfConfig::default())?;
//! // t, position [m], velocity [m/s] (navigation frame, z-up), attitude quaternion
//! io::write_trajectory(&out.path().join("traj.csv"), &traj)?;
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
// classify, io and sim leave ins for crates of their own (issue #15, the crate split);
// their public items are documented there, not here.

pub mod adaptive;
#[allow(missing_docs)]
pub mod classify;
pub mod detect;
pub mod ekf;
pub mod eval;
pub mod imu;
#[allow(missing_docs)]
pub mod io;
pub mod shared;
#[allow(missing_docs)]
pub mod sim;
pub mod stream;
pub mod traj;
pub mod tune;

pub use imu::{Gap, ImuError, ImuLog};
pub use traj::{NavState, Trajectory};
