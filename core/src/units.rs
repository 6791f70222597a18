//! Physical constants shared by more than one crate (SI units).

/// Standard gravity \[m/s^2\] (CGPM 1901): the unit of accelerometer readings in `g`, and
/// the scale of accelerometer ranges given in `g`.
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// pyshoe's value of local gravity \[m/s^2\] (Toronto), used by the detector presets, the
/// filter presets and the simulated sensor, so that simulated and real pyshoe data agree.
pub const PYSHOE_GRAVITY: f64 = 9.8029;
