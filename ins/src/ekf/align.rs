//! Initial attitude from the specific force at rest (any mounting), yaw 0.

use super::{Alignment, EkfConfig};
use crate::{ImuLog, NavState};
use nalgebra::{UnitQuaternion, Vector3};

/// The attitude (body to navigation, z-up) whose roll and pitch make the mean specific
/// force `accel_mean` [m/s^2, body frame] point up (+z), with yaw 0:
/// `R = Ry(pitch) Rx(roll)`, `roll = atan2(f_y, f_z)`, `pitch = atan2(-f_x, sqrt(f_y^2 + f_z^2))`.
/// Valid for any mounting, upside down included (roll near ±180°); a zero vector gives
/// the identity.
pub fn initial_attitude(accel_mean: Vector3<f64>) -> UnitQuaternion<f64> {
    let f = accel_mean;
    let roll = f.y.atan2(f.z);
    let pitch = (-f.x).atan2((f.y * f.y + f.z * f.z).sqrt());
    UnitQuaternion::from_euler_angles(roll, pitch, 0.0)
}

/// The initial state of [`super::run`]: origin, at rest, attitude from the mean specific
/// force of the samples chosen by `cfg.alignment` (leading stance uses `zv`).
pub fn initial_state(log: &ImuLog, zv: &[bool], cfg: &EkfConfig) -> NavState {
    let a = log.accel();
    let n = match cfg.alignment {
        Alignment::FirstSamples(n) => n,
        Alignment::LeadingStance(max) => zv.iter().take(max).take_while(|&&z| z).count(),
    }
    .clamp(1, a.len());
    let mean = a[..n].iter().fold(Vector3::zeros(), |s, x| s + x) / n as f64;
    NavState {
        q: initial_attitude(mean),
        ..NavState::default()
    }
}
