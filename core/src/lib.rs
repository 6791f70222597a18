//! footmark-core: the vocabulary every footmark crate shares.
//!
//! - [`ImuLog`] (module [`imu`]): validated inertial samples, SI units (m/s^2, rad/s),
//!   time stamps in seconds as `f64`, body frame = the sensor's axes.
//! - [`Trajectory`], [`NavState`] (module [`traj`]): navigation states; navigation frame
//!   z-up, gravity along -z; Hamilton quaternions rotating body vectors into the
//!   navigation frame.
//! - [`atomic`]: the one atomic file writer (temporary file beside the target, then a
//!   rename; removed on failure, panic and every terminating signal (ignored ones stay ignored); ordinary file mode,
//!   0666 less the umask).
//! - [`geometry`]: the one Umeyama fit (SE(3), Sim(3), planar) and [`geometry::PlanarTransform`].
//! - [`progress`]: the one progress helper (stderr, hidden off a terminal).
//! - [`units`]: constants shared by several crates (standard and pyshoe gravity).
//! - [`table`]: the one table writer (CSV fields, Markdown tables, LaTeX escaping, the
//!   one LaTeX table layout).
//! - [`table2`]: the paper's Table II (one error column per INS variant), written by the
//!   benchmark and read by the report.
//! - [`hallway`]: the paper's hallway (markers, corner, visit sequence; marker ids `u32`).
//! - [`Motion`] (module [`motion`]): the one motion-class enum (the six gaits of the
//!   paper's Fig. 1b and the run/walk trial kind), with each format's spelling.

#![warn(missing_docs)]

pub mod atomic;
pub mod format;
pub mod geometry;
pub mod hallway;
pub mod imu;
pub mod motion;
pub mod progress;
pub mod table;
pub mod table2;
pub mod traj;
pub mod units;

pub use imu::{Gap, ImuError, ImuLog};
pub use motion::{Motion, MotionNotAllowed, UnknownMotion};
pub use traj::{NavState, Trajectory};
