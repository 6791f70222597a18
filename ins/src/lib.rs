//! footmark-ins: a zero-velocity-aided inertial navigation system for a foot-mounted IMU.
//!
//! Pure Rust, no system library. Conventions used throughout:
//! - SI units (m, s, rad, m/s^2); time stamps in seconds as `f64`.
//! - Navigation frame z-up, gravity along -z; body frame = the sensor's axes.
//! - Hamilton quaternions; `q` rotates body-frame vectors into the navigation frame.

#![warn(missing_docs)]

pub mod adaptive;
pub mod classify;
pub mod detect;
pub mod ekf;
pub mod eval;
pub mod imu;
pub mod io;
pub mod shared;
pub mod sim;
pub mod stream;
pub mod traj;
pub mod tune;

pub use imu::{Gap, ImuError, ImuLog};
pub use traj::{NavState, Trajectory};
