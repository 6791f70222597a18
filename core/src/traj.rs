//! Navigation states and trajectories.

use nalgebra::{UnitQuaternion, Vector3};

/// One navigation state of the foot-mounted IMU.
///
/// - `p`: position \[m\] in the navigation frame (z-up).
/// - `v`: velocity \[m/s\] in the navigation frame.
/// - `q`: attitude, a Hamilton unit quaternion rotating body (sensor) vectors into the
///   navigation frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NavState {
    /// Position \[m\], navigation frame (z-up).
    pub p: Vector3<f64>,
    /// Velocity \[m/s\], navigation frame.
    pub v: Vector3<f64>,
    /// Attitude: Hamilton unit quaternion, body to navigation frame.
    pub q: UnitQuaternion<f64>,
}

impl Default for NavState {
    fn default() -> Self {
        Self {
            p: Vector3::zeros(),
            v: Vector3::zeros(),
            q: UnitQuaternion::identity(),
        }
    }
}

/// A time series of navigation states; `t[i]` \[s\] is the time of `states[i]`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trajectory {
    /// Time stamps \[s\], increasing.
    pub t: Vec<f64>,
    /// One state per time stamp.
    pub states: Vec<NavState>,
}

impl Trajectory {
    /// Number of states.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True when there are no states.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }

    /// Positions \[m\], navigation frame.
    pub fn positions(&self) -> Vec<Vector3<f64>> {
        self.states.iter().map(|s| s.p).collect()
    }
}
