//! Window labels from motion capture: a window in which the foot hardly moves is
//! "standing", whatever motion the trial was recorded for.
//!
//! A trial labelled "walk" or "run" starts and ends with the subject standing still (5-8 s
//! of a 20-50 s trial in the shared Vicon trials); no classifier can tell a walker's stand
//! from a runner's, so counting those windows as the trial's motion measures nothing. With
//! a [`StandRule`] they get their own class ([`STAND_CLASS`]), decided by the capture's
//! foot positions, never by the IMU: the window's mean foot speed (path length / time)
//! below [`StandRule::max_mean_speed_mps`].

use footmark_core::ImuLog;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// Name of the standing class.
pub const STAND_CLASS: &str = "stand";

/// When a window counts as standing (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StandRule {
    /// Largest mean foot speed \[m/s\] over the window of a standing window (default 0.2:
    /// on the shared trials the 1 s windows' mean speeds have a gap between 0.06 and
    /// 0.4 m/s, standing below, every window with a swing above).
    pub max_mean_speed_mps: f64,
}

impl Default for StandRule {
    fn default() -> Self {
        Self {
            max_mean_speed_mps: 0.2,
        }
    }
}

/// Mean speed \[m/s\] of `p` over samples `begin..end` (path length over the time of the
/// steps whose two ends are known: NaN rows are skipped); `None` when no step is known or
/// the steps take no time.
pub fn mean_speed(t: &[f64], p: &[Vector3<f64>], begin: usize, end: usize) -> Option<f64> {
    let end = end.min(p.len()).min(t.len());
    let (mut path, mut time) = (0.0, 0.0);
    for i in begin + 1..end {
        let d = (p[i] - p[i - 1]).norm();
        if d.is_finite() {
            path += d;
            time += t[i] - t[i - 1];
        }
    }
    (time > 0.0).then(|| path / time)
}

impl StandRule {
    /// Whether the window `start..start + k` of `log` is standing; `None` without truth
    /// positions over it.
    pub fn is_standing(&self, log: &ImuLog, start: usize, k: usize) -> Option<bool> {
        let p = log.truth()?;
        mean_speed(log.t(), p, start, start + k).map(|v| v < self.max_mean_speed_mps)
    }

    /// Labels of the windows of `k` samples at `starts`: `stand` where standing, else
    /// `motion` (the trial's class). Windows without truth take `motion`.
    pub fn labels(
        &self,
        log: &ImuLog,
        starts: &[usize],
        k: usize,
        motion: usize,
        stand: usize,
    ) -> Vec<usize> {
        starts
            .iter()
            .map(|&s| match self.is_standing(log, s, k) {
                Some(true) => stand,
                _ => motion,
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_speed_is_path_over_time_of_known_steps() {
        let t = [0.0, 1.0, 2.0, 3.0, 4.0];
        let nan = Vector3::repeat(f64::NAN);
        let p = [
            Vector3::zeros(),
            Vector3::new(3.0, 4.0, 0.0), // 5 m in 1 s
            nan,                         // two unknown steps
            Vector3::new(0.0, 0.0, 1.0),
            Vector3::new(0.0, 0.0, 2.0), // 1 m in 1 s
        ];
        assert_eq!(mean_speed(&t, &p, 0, 5), Some(3.0));
        assert_eq!(mean_speed(&t, &p, 1, 4), None);
        assert_eq!(mean_speed(&t, &p, 3, 99), Some(1.0));
    }
}
