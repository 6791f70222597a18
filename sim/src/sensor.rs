//! Sensor and motion-capture error models.

use nalgebra::{Matrix3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

/// Error model of a MEMS foot IMU. Angles in rad, rates in rad/s, specific force in m/s^2.
///
/// The default resembles the paper's Osmium MIMU22BTP (four fused MEMS IMUs at 125 Hz):
/// white noise equal to the paper's detector noise (`sigma_a` 0.01 m/s^2, `sigma_w`
/// 0.00174 rad/s = 0.1 deg/s per sample), turn-on biases typical of consumer MEMS
/// (0.05 m/s^2, 0.2 deg/s), slow bias random walks, 0.3 % scale factor, 0.1 deg axis
/// misalignment, ranges of +-16 g and +-2000 deg/s (the MPU-9250 class), and 0.1 ms of
/// time-stamp jitter (Bluetooth packets are re-stamped by the sensor's own clock), and a
/// vibration-rectification bias (0.5 m/s^2 per g^2 above a 1 g knee) calibrated so that
/// 6 s without zero-velocity updates drift as on the real walks and runs.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SensorModel {
    /// Sample rate \[Hz\].
    pub sample_rate_hz: f64,
    /// White noise standard deviation of specific force per sample \[m/s^2\].
    pub sigma_a: f64,
    /// White noise standard deviation of angular rate per sample \[rad/s\].
    pub sigma_w: f64,
    /// Standard deviation of the constant (turn-on) accelerometer bias per axis \[m/s^2\].
    pub accel_bias: f64,
    /// Standard deviation of the constant gyroscope bias per axis \[rad/s\].
    pub gyro_bias: f64,
    /// Accelerometer bias random walk [m/s^2 / sqrt(s)].
    pub accel_bias_walk: f64,
    /// Gyroscope bias random walk [rad/s / sqrt(s)].
    pub gyro_bias_walk: f64,
    /// Standard deviation of the scale-factor error per axis (dimensionless, both sensors).
    pub scale_factor: f64,
    /// Vibration rectification of the accelerometer [m/s^2 per g^2]: a bias of this size
    /// times the recent mean (first-order low pass, 0.5 s) of the squared excess of
    /// | |f| - g | over `vibration_knee_g` (in g), along a direction drawn per sensor.
    /// MEMS accelerometers rectify shocks and vibration into a bias; the impacts of running
    /// make it large, walking barely shows it. The updates of a zero-velocity-aided INS
    /// absorb it into the attitude; without them it drifts as the real running trials do
    /// (docs/realism.md).
    pub vibration_rectification: f64,
    /// Specific-force excursion \[g\] below which motion does not count as vibration.
    pub vibration_knee_g: f64,
    /// Standard deviation of each axis misalignment angle \[rad\] (both sensors).
    pub misalignment_rad: f64,
    /// Accelerometer range \[m/s^2\] per axis (readings saturate there).
    pub accel_range: f64,
    /// Gyroscope range \[rad/s\] per axis.
    pub gyro_range: f64,
    /// Standard deviation of the time-stamp jitter \[s\] (stamps stay increasing).
    pub time_jitter_s: f64,
    /// Mounting: rotation from sensor axes to foot axes (foot x forward, z up).
    pub mounting: UnitQuaternion<f64>,
    /// Magnitude of gravity \[m/s^2\] (the simulated site's; Toronto's, pyshoe's value).
    pub gravity_mps2: f64,
}

impl Default for SensorModel {
    fn default() -> Self {
        Self {
            sample_rate_hz: 125.0,
            sigma_a: 0.01,
            sigma_w: 0.00174,
            accel_bias: 0.05,
            gyro_bias: 0.2f64.to_radians(),
            accel_bias_walk: 2e-4,
            gyro_bias_walk: 2e-5,
            scale_factor: 0.003,
            vibration_rectification: 0.5,
            vibration_knee_g: 1.0,
            misalignment_rad: 0.1f64.to_radians(),
            accel_range: 16.0 * footmark_core::units::STANDARD_GRAVITY,
            gyro_range: 2000f64.to_radians(),
            time_jitter_s: 1e-4,
            mounting: UnitQuaternion::identity(),
            gravity_mps2: footmark_core::units::PYSHOE_GRAVITY,
        }
    }
}

impl SensorModel {
    /// A perfect sensor: no noise, bias, scale, misalignment, jitter or saturation.
    pub fn ideal(sample_rate_hz: f64) -> Self {
        Self {
            sample_rate_hz,
            sigma_a: 0.0,
            sigma_w: 0.0,
            accel_bias: 0.0,
            gyro_bias: 0.0,
            accel_bias_walk: 0.0,
            gyro_bias_walk: 0.0,
            scale_factor: 0.0,
            vibration_rectification: 0.0,
            misalignment_rad: 0.0,
            accel_range: f64::INFINITY,
            gyro_range: f64::INFINITY,
            time_jitter_s: 0.0,
            ..Self::default()
        }
    }

    /// Checks every field; names the first offending one.
    pub fn validate(&self) -> Result<(), super::SimError> {
        let bad = |name: &'static str, value: f64| Err(super::SimError::Parameter { name, value });
        if !(self.sample_rate_hz.is_finite() && self.sample_rate_hz >= 1.0) {
            return bad("sample_rate_hz", self.sample_rate_hz);
        }
        for (name, v) in [
            ("sigma_a", self.sigma_a),
            ("sigma_w", self.sigma_w),
            ("accel_bias", self.accel_bias),
            ("gyro_bias", self.gyro_bias),
            ("accel_bias_walk", self.accel_bias_walk),
            ("gyro_bias_walk", self.gyro_bias_walk),
            ("scale_factor", self.scale_factor),
            ("vibration_rectification", self.vibration_rectification),
            ("vibration_knee_g", self.vibration_knee_g),
            ("misalignment_rad", self.misalignment_rad),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return bad(name, v);
            }
        }
        if self.accel_range.is_nan() || self.accel_range <= 0.0 {
            return bad("accel_range", self.accel_range);
        }
        if self.gyro_range.is_nan() || self.gyro_range <= 0.0 {
            return bad("gyro_range", self.gyro_range);
        }
        if !(self.time_jitter_s >= 0.0 && self.time_jitter_s < 0.25 / self.sample_rate_hz) {
            return bad("time_jitter_s", self.time_jitter_s);
        }
        if !(self.gravity_mps2.is_finite() && self.gravity_mps2 > 0.0) {
            return bad("gravity_mps2", self.gravity_mps2);
        }
        Ok(())
    }
}

/// Error model of a motion-capture system tracking a marker on the sensor.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MocapModel {
    /// Capture rate \[Hz\]; positions are interpolated linearly to the IMU time stamps.
    pub rate_hz: f64,
    /// Standard deviation of the position noise per axis \[m\].
    pub noise_std_m: f64,
    /// Probability per capture frame that a dropout starts.
    pub dropout_prob: f64,
    /// Mean dropout length \[s\] (exponential).
    pub dropout_mean_s: f64,
}

impl Default for MocapModel {
    /// A Vicon-like system: 200 Hz, 0.5 mm noise, no dropouts.
    fn default() -> Self {
        Self {
            rate_hz: 200.0,
            noise_std_m: 5e-4,
            dropout_prob: 0.0,
            dropout_mean_s: 0.1,
        }
    }
}

impl MocapModel {
    /// Checks every field; names the first offending one.
    pub fn validate(&self) -> Result<(), super::SimError> {
        let bad = |name: &'static str, value: f64| Err(super::SimError::Parameter { name, value });
        if !(self.rate_hz.is_finite() && self.rate_hz >= 1.0) {
            return bad("mocap.rate_hz", self.rate_hz);
        }
        if !(self.noise_std_m.is_finite() && self.noise_std_m >= 0.0) {
            return bad("mocap.noise_std_m", self.noise_std_m);
        }
        if !(0.0..1.0).contains(&self.dropout_prob) {
            return bad("mocap.dropout_prob", self.dropout_prob);
        }
        if !(self.dropout_mean_s.is_finite() && self.dropout_mean_s > 0.0) {
            return bad("mocap.dropout_mean_s", self.dropout_mean_s);
        }
        Ok(())
    }
}

/// One draw of a sensor's fixed errors: output = M (input) + bias, with M = I + scale +
/// misalignment.
#[derive(Debug, Clone, Copy)]
pub(crate) struct SensorErrors {
    pub m_accel: Matrix3<f64>,
    pub m_gyro: Matrix3<f64>,
    pub b_accel: Vector3<f64>,
    pub b_gyro: Vector3<f64>,
    pub u_vre: Vector3<f64>,
}
