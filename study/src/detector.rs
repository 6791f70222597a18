//! Detector settings given by the user on top of a preset.

use anyhow::Context;
use footmark_ins::detect::{Detector, DetectorKind, WindowMode};

/// Detector options that override a preset's; `None` keeps the preset's value.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DetectorOverrides {
    /// Detector kind.
    pub kind: Option<DetectorKind>,
    /// Window mode (sliding or block).
    pub mode: Option<WindowMode>,
    /// Window length W [samples].
    pub window: Option<usize>,
    /// Accelerometer noise std sigma_a [m/s^2] (SHOE).
    pub sigma_a: Option<f64>,
    /// Gyroscope noise std sigma_w [rad/s] (SHOE).
    pub sigma_w: Option<f64>,
    /// Gravity magnitude g [m/s^2] (SHOE).
    pub gravity: Option<f64>,
}

impl DetectorOverrides {
    /// The detector: `base` with the options that were given, validated for `samples`.
    pub fn build(&self, base: Detector, samples: usize) -> anyhow::Result<Detector> {
        let d = Detector {
            kind: self.kind.unwrap_or(base.kind),
            mode: self.mode.unwrap_or(base.mode),
            window: self.window.unwrap_or(base.window),
            sigma_a: self.sigma_a.unwrap_or(base.sigma_a),
            sigma_w: self.sigma_w.unwrap_or(base.sigma_w),
            gravity: self.gravity.unwrap_or(base.gravity),
        };
        d.validate(samples).context("detector options")?;
        Ok(d)
    }
}
