//! Gait statistics of a log with truth positions, for comparing simulated and real trials.

use footmark_core::ImuLog;
use nalgebra::Vector3;
use serde::Serialize;

/// Percentiles reported by [`GaitStats`] (per cent).
pub const PERCENTILES: [f64; 5] = [5.0, 25.0, 50.0, 75.0, 95.0];

/// Statistics of one trial.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GaitStats {
    /// Steps per minute (both feet): 120 / median interval \[s\] between stance onsets of
    /// the instrumented foot.
    pub cadence_spm: f64,
    /// Fraction of samples whose truth speed is below `speed_threshold_mps`.
    pub stance_fraction: f64,
    /// [`PERCENTILES`] of |specific force| \[m/s^2\].
    pub accel_norm: [f64; 5],
    /// [`PERCENTILES`] of |angular rate| \[rad/s\].
    pub gyro_norm: [f64; 5],
    /// Mean truth speed \[m/s\] over the samples that are not still.
    pub moving_speed_mps: f64,
    /// Per sample: truth speed below the threshold (the stance used here).
    #[serde(skip)]
    pub still: Vec<bool>,
}

/// Speed threshold \[m/s\] that defines stance from truth positions.
pub const STANCE_SPEED_MPS: f64 = 0.1;
/// Half width \[s\] of the central difference giving speed from truth positions.
pub const SPEED_HALF_WINDOW_S: f64 = 0.025;
/// Minimum duration \[s\] of a stance for cadence counting.
pub const MIN_STANCE_S: f64 = 0.03;
/// Minimum duration \[s\] of a swing for cadence counting.
pub const MIN_SWING_S: f64 = 0.15;

/// The `p`-th percentile (linear interpolation between order statistics) of `v`; NaN when empty.
pub fn percentile(v: &[f64], p: f64) -> f64 {
    let mut s: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if s.is_empty() {
        return f64::NAN;
    }
    s.sort_by(f64::total_cmp);
    let x = p / 100.0 * (s.len() - 1) as f64;
    let i = x.floor() as usize;
    let j = (i + 1).min(s.len() - 1);
    s[i] + (s[j] - s[i]) * (x - i as f64)
}

fn pcts(v: &[f64]) -> [f64; 5] {
    PERCENTILES.map(|p| percentile(v, p))
}

impl GaitStats {
    /// Statistics of `log`; `None` when it has no truth positions. Samples whose speed
    /// cannot be computed (dropouts) count as neither still nor moving.
    pub fn of(log: &ImuLog) -> Option<Self> {
        let truth = log.truth()?;
        let n = log.len();
        let t = log.t();
        let h = ((SPEED_HALF_WINDOW_S * log.rate_hz()).round() as usize).max(1);
        let mut speed = vec![f64::NAN; n];
        for i in h..n.saturating_sub(h) {
            let d: Vector3<f64> = truth[i + h] - truth[i - h];
            speed[i] = d.norm() / (t[i + h] - t[i - h]);
        }
        let known: Vec<(usize, bool)> = speed
            .iter()
            .enumerate()
            .filter(|(_, s)| s.is_finite())
            .map(|(i, &s)| (i, s < STANCE_SPEED_MPS))
            .collect();
        let still_count = known.iter().filter(|(_, s)| *s).count();
        let stance_fraction = still_count as f64 / known.len().max(1) as f64;
        let still: Vec<bool> = speed.iter().map(|&s| s < STANCE_SPEED_MPS).collect();
        // Stance onsets: still runs of at least MIN_STANCE_S after moving runs of at least
        // MIN_SWING_S (shorter flickers are merged into their neighbours).
        let mut onsets = Vec::new();
        let mut moving_since: Option<f64> = None;
        let mut still_since: Option<f64> = None;
        let mut armed = false;
        for i in 0..n {
            if !speed[i].is_finite() {
                continue;
            }
            if still[i] {
                moving_since = None;
                let s0 = *still_since.get_or_insert(t[i]);
                if armed && t[i] - s0 >= MIN_STANCE_S {
                    onsets.push(s0);
                    armed = false;
                }
            } else {
                still_since = None;
                let m0 = *moving_since.get_or_insert(t[i]);
                if t[i] - m0 >= MIN_SWING_S {
                    armed = true;
                }
            }
        }
        let intervals: Vec<f64> = onsets.windows(2).map(|w| w[1] - w[0]).collect();
        let moving: Vec<f64> = speed
            .iter()
            .copied()
            .filter(|s| s.is_finite() && *s >= STANCE_SPEED_MPS)
            .collect();
        let moving_speed_mps = moving.iter().sum::<f64>() / moving.len().max(1) as f64;
        let cadence_spm = 120.0 / percentile(&intervals, 50.0);
        let an: Vec<f64> = log.accel().iter().map(|a| a.norm()).collect();
        let gn: Vec<f64> = log.gyro().iter().map(|g| g.norm()).collect();
        Some(Self {
            cadence_spm,
            stance_fraction,
            accel_norm: pcts(&an),
            gyro_norm: pcts(&gn),
            moving_speed_mps,
            still,
        })
    }

    /// [`PERCENTILES`] of a per-sample statistic in the samples this trial counts as
    /// still and as moving (for the SHOE statistic).
    pub fn split_percentiles(&self, values: &[f64]) -> ([f64; 5], [f64; 5]) {
        let (mut s, mut m) = (Vec::new(), Vec::new());
        for (v, &st) in values.iter().zip(&self.still) {
            if st {
                s.push(*v)
            } else {
                m.push(*v)
            }
        }
        (pcts(&s), pcts(&m))
    }
}

/// Drift \[m\] of a zero-velocity-aided INS when its updates stop: for gaps of `gap_s`
/// seconds starting every 3 s, from 4 s after the first sample to 3 s before the last,
/// the horizontal distance at the gap's end between the filter run without the updates
/// of the gap and the same filter with all of `zv`. One value per gap, in time order
/// (empty when the log is too short). A realism probe: how fast a sensor's errors grow
/// without updates (docs/realism.md).
pub fn update_gap_drift(
    log: &ImuLog,
    zv: &[bool],
    gap_s: f64,
    cfg: &footmark_ins::ekf::EkfConfig,
) -> Result<Vec<f64>, footmark_ins::ekf::InsError> {
    let t = log.t();
    let base = footmark_ins::ekf::run(log, zv, cfg)?.positions();
    let (Some(&first), Some(&last)) = (t.first(), t.last()) else {
        return Ok(Vec::new());
    };
    let mut out = Vec::new();
    let mut ta = first + 4.0;
    while ta < last - 3.0 - gap_s {
        let i0 = t.partition_point(|&x| x < ta);
        let i1 = t.partition_point(|&x| x < ta + gap_s);
        let mut z = zv.to_vec();
        z[i0..i1].iter_mut().for_each(|f| *f = false);
        let p = footmark_ins::ekf::run(log, &z, cfg)?.positions();
        out.push((p[i1] - base[i1]).xy().norm());
        ta += 3.0;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{vicon_session, MotionType, SensorModel, SimOptions, Subject};
    use footmark_ins::ekf::EkfConfig;

    #[test]
    fn gap_drift_is_zero_for_empty_gaps_and_small_for_a_perfect_sensor() {
        let s = Subject::seeded(1, 7).smooth();
        let opts = SimOptions {
            sensor: SensorModel::ideal(200.0),
            mocap: None,
        };
        let tr = vicon_session(&s, MotionType::Walking, 7)
            .simulate(&opts)
            .unwrap();
        let cfg = EkfConfig::footmark();
        let none = update_gap_drift(&tr.log, &tr.stance, 0.0, &cfg).unwrap();
        assert!(
            none.len() >= 5 && none.iter().all(|&d| d == 0.0),
            "{none:?}"
        );
        // without errors only the integration rule drifts: millimetres in 2 s
        let cfg = EkfConfig {
            gyro_lag: 0.0,
            ..cfg
        };
        let d = update_gap_drift(&tr.log, &tr.stance, 2.0, &cfg).unwrap();
        assert!(d.iter().all(|&x| x < 0.01), "{d:?}");
        assert!(update_gap_drift(&tr.log, &tr.stance[1..], 2.0, &cfg).is_err());
    }
}
