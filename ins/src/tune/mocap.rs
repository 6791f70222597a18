//! Zero-velocity ground truth from motion-capture foot speed.

use super::TuneError;
use crate::detect::{foot_speed, FootSpeed, Smoothing};
use crate::ImuLog;
use nalgebra::Vector3;
use serde::Serialize;

/// Ground-truth zero-velocity detector from motion capture (paper section IV-A): foot
/// speed from numerical differentiation of the capture positions, declared stationary
/// when strictly below `speed_threshold_mps`.
///
/// Differentiation: within each contiguous run of valid positions (no NaN row, no time
/// gap longer than 1.5 median periods, see [`ImuLog::gaps`]), central differences
/// `v_i = (p_{i+1} - p_{i-1}) / (t_{i+1} - t_{i-1})` using the actual time stamps, and
/// one-sided differences at the two ends of the run. Samples in a dropout, and runs of a
/// single sample, have no truth (`None`) and are left out of any scoring.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MocapDetector {
    /// Foot-speed threshold \[m/s\]: 0.1 for walking, 0.25 for running in the paper.
    pub speed_threshold_mps: f64,
    /// Smoothing of the positions before differentiation.
    pub smoothing: Smoothing,
}

/// Per-sample motion-capture truth: foot speed and zero-velocity flag.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MocapTruth {
    /// Foot speed \[m/s\] per sample; NaN where unknown (dropout).
    pub speed_mps: Vec<f64>,
    /// `Some(true)` = zero velocity (stationary), `Some(false)` = moving, `None` = no
    /// truth (dropout), excluded from scoring.
    pub zv: Vec<Option<bool>>,
}

impl MocapTruth {
    /// Number of samples with a known truth.
    pub fn scored(&self) -> usize {
        self.zv.iter().filter(|z| z.is_some()).count()
    }

    /// Number of samples declared stationary.
    pub fn stationary(&self) -> usize {
        self.zv.iter().filter(|z| **z == Some(true)).count()
    }

    /// Flags for an EKF or a comparison that needs one per sample: unknown samples take
    /// `unknown` (`false` = no zero-velocity update during a dropout).
    pub fn flags(&self, unknown: bool) -> Vec<bool> {
        self.zv.iter().map(|z| z.unwrap_or(unknown)).collect()
    }
}

impl MocapDetector {
    /// A detector with raw positions (no smoothing). Fails on a threshold that is not a
    /// positive finite speed \[m/s\].
    pub fn new(speed_threshold_mps: f64) -> Result<Self, TuneError> {
        let d = Self {
            speed_threshold_mps,
            smoothing: Smoothing::None,
        };
        d.validate()?;
        Ok(d)
    }

    /// The paper's walking truth: 0.1 m/s, no smoothing.
    pub fn walk() -> Self {
        Self {
            speed_threshold_mps: 0.1,
            smoothing: Smoothing::None,
        }
    }

    /// The paper's running truth: 0.25 m/s, no smoothing.
    pub fn run() -> Self {
        Self {
            speed_threshold_mps: 0.25,
            smoothing: Smoothing::None,
        }
    }

    /// The same detector with `smoothing`.
    pub fn with_smoothing(mut self, smoothing: Smoothing) -> Self {
        self.smoothing = smoothing;
        self
    }

    fn validate(&self) -> Result<(), TuneError> {
        if !(self.speed_threshold_mps.is_finite() && self.speed_threshold_mps > 0.0) {
            return Err(TuneError::BadSpeedThreshold(self.speed_threshold_mps));
        }
        if let Smoothing::MovingAverage { window } = self.smoothing {
            if window == 0 || window % 2 == 0 {
                return Err(TuneError::BadSmoothingWindow(window));
            }
        }
        Ok(())
    }

    /// Truth for a log with motion-capture positions ([`ImuLog::truth`]).
    pub fn truth(&self, log: &ImuLog) -> Result<MocapTruth, TuneError> {
        let p = log.truth().ok_or(TuneError::NoTruth)?;
        self.truth_from_positions(
            log.t(),
            p,
            &log.gaps().iter().map(|g| g.index).collect::<Vec<_>>(),
        )
    }

    /// Per-sample flags (see [`MocapTruth::flags`]: dropouts are `false`).
    pub fn detect(&self, log: &ImuLog) -> Result<Vec<bool>, TuneError> {
        Ok(self.truth(log)?.flags(false))
    }

    /// Truth from time stamps `t` \[s\], positions `p` \[m\] (NaN rows = dropouts) and the
    /// indices of samples that follow a time gap (`gap_after`, sorted, as in
    /// [`ImuLog::gaps`]). `t` and `p` must have equal lengths.
    pub fn truth_from_positions(
        &self,
        t: &[f64],
        p: &[Vector3<f64>],
        gap_after: &[usize],
    ) -> Result<MocapTruth, TuneError> {
        self.validate()?;
        if t.len() != p.len() {
            return Err(TuneError::LengthMismatch {
                statistic: t.len(),
                truth: p.len(),
            });
        }
        let speed = foot_speed(
            t,
            p,
            gap_after,
            &FootSpeed {
                horizontal: false,
                half_window_s: 0.0,
                smoothing: self.smoothing,
            },
        );
        let zv = speed
            .iter()
            .map(|&s| (!s.is_nan()).then_some(s < self.speed_threshold_mps))
            .collect();
        Ok(MocapTruth {
            speed_mps: speed,
            zv,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dropout_and_gap_split_runs() {
        let t: Vec<f64> = vec![0.0, 1.0, 2.0, 3.0, 4.0, 10.0, 11.0];
        let nan = Vector3::repeat(f64::NAN);
        let p = vec![
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(1.0, 0.0, 0.0),
            Vector3::new(3.0, 0.0, 0.0),
            nan,
            Vector3::new(5.0, 0.0, 0.0),
            Vector3::new(5.0, 0.0, 0.0),
            Vector3::new(5.0, 0.5, 0.0),
        ];
        let d = MocapDetector::new(0.6).unwrap();
        let tr = d.truth_from_positions(&t, &p, &[5]).unwrap();
        assert_eq!(tr.speed_mps[0], 1.0);
        assert_eq!(tr.speed_mps[1], 1.5);
        assert_eq!(tr.speed_mps[2], 2.0);
        assert!(tr.speed_mps[3].is_nan());
        assert!(tr.speed_mps[4].is_nan()); // single-sample run (dropout before, gap after)
        assert_eq!(tr.speed_mps[5], 0.5);
        assert_eq!(tr.speed_mps[6], 0.5);
        assert_eq!(
            tr.zv,
            vec![
                Some(false),
                Some(false),
                Some(false),
                None,
                None,
                Some(true),
                Some(true)
            ]
        );
    }

    #[test]
    fn moving_average_keeps_a_line() {
        let t: Vec<f64> = (0..20).map(|i| i as f64 * 0.01).collect();
        let p: Vec<Vector3<f64>> = t.iter().map(|&x| Vector3::new(2.0 * x, 0.0, 0.0)).collect();
        let d = MocapDetector::walk().with_smoothing(Smoothing::MovingAverage { window: 7 });
        let tr = d.truth_from_positions(&t, &p, &[]).unwrap();
        for s in tr.speed_mps {
            assert!((s - 2.0).abs() < 1e-9, "{s}");
        }
    }

    #[test]
    fn rejects_bad_parameters() {
        assert_eq!(
            MocapDetector::new(-1.0),
            Err(TuneError::BadSpeedThreshold(-1.0))
        );
        let d = MocapDetector::walk().with_smoothing(Smoothing::MovingAverage { window: 4 });
        assert_eq!(
            d.truth_from_positions(&[0.0], &[Vector3::zeros()], &[]),
            Err(TuneError::BadSmoothingWindow(4))
        );
    }
}
