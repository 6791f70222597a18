//! Stance recall: how many of the strides the motion capture sees standing a detector's
//! zero-velocity flags miss or split, and how many flagged runs stand nowhere (issue #28).
//!
//! **A truth stance** ([`truth_stances`]) is a span of samples in which the foot stands,
//! from the motion capture's own foot speed ([`foot_speed`], 3D, a central difference over
//! [`StanceRecallOptions::half_window_s`] either side, never across a dropout or a time
//! gap). A capture *hold* (the same position, bit for bit, for at least
//! [`StanceRecallOptions::hold_s`]: the capture repeating its last value while it lost the
//! marker; a real marker at rest jitters) counts as a dropout: unknown speed. Then:
//! 1. a sample is *still* when its speed is known and strictly below
//!    [`StanceRecallOptions::speed_threshold_mps`] \[m/s\];
//! 2. maximal runs of still samples are joined when the movement between them (from the
//!    last still sample of one to the first of the next, moving or unknown samples) lasts
//!    less than [`StanceRecallOptions::min_swing_s`] \[s\]: a foot rolling, or a marker
//!    jittering above the threshold mid-stance (a real swing takes 0.25 s or more);
//! 3. a joined run is a stance when it lasts at least [`StanceRecallOptions::min_stance_s`]
//!    \[s\] (first to last sample).
//!
//! This is how `footmark footprints` forms its footprints (there with 0.2 m/s).
//!
//! **Against the detector's flags** ([`stance_recall`]), per truth stance `[a, b]`:
//! - *missed* when the flagged time inside it (flagged samples x the median sample
//!   period) is below [`StanceRecallOptions::min_overlap_s`] \[s\] (in particular no flag);
//! - else *split* when its flagged samples form two or more separate runs (a run is
//!   counted inside the stance only, so a run that starts before `a` counts once);
//! - a *false stance* is a maximal run of flags, over the whole trial, that has no sample in
//!   any truth stance and none of unknown speed (a dropout might hide a stance).

use super::TuneError;
use crate::detect::{foot_speed, FootSpeed, Smoothing};
use crate::ImuLog;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// The definition of a truth stance and of a missed one (see the module documentation).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StanceRecallOptions {
    /// A sample is still when its foot speed is strictly below this \[m/s\].
    pub speed_threshold_mps: f64,
    /// Half-width of the central difference the speed is taken over \[s\] (0: between a
    /// sample's two neighbours).
    pub half_window_s: f64,
    /// Shortest truth stance, first to last sample \[s\].
    pub min_stance_s: f64,
    /// Still runs separated by a shorter movement than this are one stance \[s\].
    pub min_swing_s: f64,
    /// A stance with less flagged time than this inside it is missed \[s\] (flagged samples
    /// x the median sample period).
    pub min_overlap_s: f64,
    /// Bit-identical positions lasting at least this long (first to last sample) are a
    /// capture hold, unknown speed \[s\]; `None`: no hold is recognised.
    #[serde(default)]
    pub hold_s: Option<f64>,
}

impl Default for StanceRecallOptions {
    /// 0.1 m/s (the paper's walking truth speed), over +-0.02 s, stances of at least 0.08 s
    /// joined across movements shorter than 0.15 s (as `footmark footprints`), and a stance
    /// is found when at least 0.02 s of it is flagged (4 samples at 200 Hz); a position held
    /// for 0.05 s or more is a capture hold (the shared Vicon trials repeat a value for 1
    /// to 4 samples where 100 Hz capture meets 200 Hz, and for 0.3 s and more when the
    /// marker was lost).
    fn default() -> Self {
        Self {
            speed_threshold_mps: 0.1,
            half_window_s: 0.02,
            min_stance_s: 0.08,
            min_swing_s: 0.15,
            min_overlap_s: 0.02,
            hold_s: Some(0.05),
        }
    }
}

impl StanceRecallOptions {
    fn validate(&self) -> Result<(), TuneError> {
        if !(self.speed_threshold_mps.is_finite() && self.speed_threshold_mps > 0.0) {
            return Err(TuneError::BadSpeedThreshold(self.speed_threshold_mps));
        }
        for (name, v) in [
            ("half_window_s", self.half_window_s),
            ("min_stance_s", self.min_stance_s),
            ("min_swing_s", self.min_swing_s),
            ("min_overlap_s", self.min_overlap_s),
            ("hold_s", self.hold_s.unwrap_or(0.0)),
        ] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(TuneError::BadStanceOption { name, value: v });
            }
        }
        Ok(())
    }
}

/// One trial's stance recall (counts of truth stances, see the module documentation).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct StanceRecall {
    /// Truth stances.
    pub stances: usize,
    /// Truth stances with less flagged time than the minimum overlap.
    pub missed: usize,
    /// Truth stances found whose flags form two or more separate runs.
    pub split: usize,
    /// Runs of flags with no sample in any truth stance (and none of unknown speed).
    pub false_stances: usize,
    /// Start times of the missed stances \[s\], on the log's clock.
    #[serde(default)]
    pub missed_at_s: Vec<f64>,
}

impl StanceRecall {
    /// The counts of `self` and `other` added (the missed times concatenated).
    pub fn add(&mut self, other: &StanceRecall) {
        self.stances += other.stances;
        self.missed += other.missed;
        self.split += other.split;
        self.false_stances += other.false_stances;
        self.missed_at_s.extend_from_slice(&other.missed_at_s);
    }

    /// Share of truth stances found (not missed), 1 when there is none.
    pub fn recall(&self) -> f64 {
        if self.stances == 0 {
            1.0
        } else {
            (self.stances - self.missed) as f64 / self.stances as f64
        }
    }
}

/// Maximal runs of `true` in `x`, as inclusive `(first, last)` index pairs.
fn runs(x: impl Iterator<Item = bool>) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut start = None;
    let mut n = 0;
    for (k, v) in x.enumerate() {
        match (v, start) {
            (true, None) => start = Some(k),
            (false, Some(a)) => {
                out.push((a, k - 1));
                start = None;
            }
            _ => {}
        }
        n = k + 1;
    }
    if let Some(a) = start {
        out.push((a, n - 1));
    }
    out
}

/// The truth stances of a foot speed `speed` \[m/s\] (NaN = unknown) at times `t` \[s\], as
/// inclusive `(first, last)` sample ranges in time order (steps 1 to 3 of the module
/// documentation; `o.min_overlap_s` is not used).
pub fn truth_stances(t: &[f64], speed: &[f64], o: &StanceRecallOptions) -> Vec<(usize, usize)> {
    let n = t.len().min(speed.len());
    let mut joined: Vec<(usize, usize)> = Vec::new();
    for (a, b) in runs(speed[..n].iter().map(|s| *s < o.speed_threshold_mps)) {
        match joined.last_mut() {
            Some(last) if t[a] - t[last.1] < o.min_swing_s => last.1 = b,
            _ => joined.push((a, b)),
        }
    }
    joined.retain(|&(a, b)| t[b] - t[a] >= o.min_stance_s);
    joined
}

/// Median of the positive time steps of `t` \[s\] (0 with none).
fn median_period(t: &[f64]) -> f64 {
    let mut dt: Vec<f64> = t
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 0.0)
        .collect();
    if dt.is_empty() {
        return 0.0;
    }
    dt.sort_by(f64::total_cmp);
    dt[dt.len() / 2]
}

/// The stance recall of the zero-velocity flags `zv` against the foot speed `speed` \[m/s\]
/// (NaN = unknown), both one per sample at times `t` \[s\] (see the module
/// documentation). Fails on options out of range or on lengths that differ.
pub fn stance_recall(
    t: &[f64],
    speed: &[f64],
    zv: &[bool],
    o: &StanceRecallOptions,
) -> Result<StanceRecall, TuneError> {
    o.validate()?;
    for len in [speed.len(), zv.len()] {
        if len != t.len() {
            return Err(TuneError::LengthMismatch {
                statistic: len,
                truth: t.len(),
            });
        }
    }
    let stances = truth_stances(t, speed, o);
    let period = median_period(t);
    let mut r = StanceRecall {
        stances: stances.len(),
        ..StanceRecall::default()
    };
    let mut in_stance = vec![false; t.len()];
    for &(a, b) in &stances {
        in_stance[a..=b].iter_mut().for_each(|x| *x = true);
        let inside = &zv[a..=b];
        let flagged = inside.iter().filter(|z| **z).count();
        // the tolerance keeps 4 samples x 0.005 s >= 0.02 s despite rounding
        if (flagged as f64) * period < o.min_overlap_s * (1.0 - 1e-9) || flagged == 0 {
            r.missed += 1;
            r.missed_at_s.push(t[a]);
        } else if runs(inside.iter().copied()).len() >= 2 {
            r.split += 1;
        }
    }
    r.false_stances = runs(zv.iter().copied())
        .into_iter()
        .filter(|&(a, b)| (a..=b).all(|k| !in_stance[k] && !speed[k].is_nan()))
        .count();
    Ok(r)
}

/// The samples of `p` in a capture hold: maximal runs of bit-identical positions that last
/// at least `hold_s` \[s\] (first to last sample at times `t`).
pub fn capture_holds(t: &[f64], p: &[Vector3<f64>], hold_s: f64) -> Vec<bool> {
    let n = t.len().min(p.len());
    let mut held = vec![false; n];
    let mut a = 0;
    while a < n {
        let mut b = a;
        while b + 1 < n && p[b + 1] == p[a] && p[a].iter().all(|x| x.is_finite()) {
            b += 1;
        }
        if b > a && t[b] - t[a] >= hold_s {
            held[a..=b].iter_mut().for_each(|h| *h = true);
        }
        a = b + 1;
    }
    held
}

/// The foot speed [`stance_recall`] uses: [`foot_speed`] of positions `p` \[m\] at times
/// `t` \[s\] (3D, over `o.half_window_s`, runs cut at NaN rows, at capture holds
/// ([`capture_holds`] with `o.hold_s`) and at the samples listed in `gap_after`, as
/// [`ImuLog::gaps`] gives them). Held samples have an unknown (NaN) speed.
pub fn stance_speed(
    t: &[f64],
    p: &[Vector3<f64>],
    gap_after: &[usize],
    o: &StanceRecallOptions,
) -> Vec<f64> {
    let held: Vec<Vector3<f64>>;
    let p = match o.hold_s {
        Some(h) => {
            let mask = capture_holds(t, p, h);
            held = (p.iter().zip(&mask))
                .map(|(q, m)| if *m { Vector3::repeat(f64::NAN) } else { *q })
                .collect();
            &held[..]
        }
        None => p,
    };
    foot_speed(
        t,
        p,
        gap_after,
        &FootSpeed {
            horizontal: false,
            half_window_s: o.half_window_s,
            smoothing: Smoothing::None,
        },
    )
}

/// [`stance_recall`] of the flags `zv` against the motion-capture positions of `log`
/// ([`ImuLog::truth`]), its speed from [`stance_speed`] with the log's time gaps.
pub fn stance_recall_of_log(
    log: &ImuLog,
    zv: &[bool],
    o: &StanceRecallOptions,
) -> Result<StanceRecall, TuneError> {
    let p = log.truth().ok_or(TuneError::NoTruth)?;
    let gaps: Vec<usize> = log.gaps().iter().map(|g| g.index).collect();
    let speed = stance_speed(log.t(), p, &gaps, o);
    stance_recall(log.t(), &speed, zv, o)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// 100 Hz; speeds given per sample, so the counts are exact by reading the sequence.
    fn t(n: usize) -> Vec<f64> {
        (0..n).map(|i| i as f64 * 0.01).collect()
    }

    /// A speed per sample \[m/s\] from `(value, samples)` parts, in order.
    fn speed_of(parts: &[(f64, usize)]) -> Vec<f64> {
        parts
            .iter()
            .flat_map(|&(v, n)| std::iter::repeat_n(v, n))
            .collect()
    }

    fn flags_of(parts: &[(bool, usize)]) -> Vec<bool> {
        parts
            .iter()
            .flat_map(|&(v, n)| std::iter::repeat_n(v, n))
            .collect()
    }

    /// Three stances of 20 samples (0.19 s) with 30-sample swings (0.31 s): stance 1 found
    /// in one run, stance 2 flagged in two runs (split), stance 3 with one flag only
    /// (0.01 s < 0.02 s: missed), and one flagged run in the last swing (false).
    #[test]
    fn found_split_missed_and_false() {
        let sp = speed_of(&[
            (1.0, 10),
            (0.0, 20), // 10..=29
            (1.0, 30),
            (0.0, 20), // 60..=79
            (1.0, 30),
            (0.0, 20), // 110..=129
            (1.0, 30),
        ]);
        let zv = flags_of(&[
            (false, 12),
            (true, 15), // 12..=26 inside stance 1
            (false, 35),
            (true, 5), // 62..=66
            (false, 3),
            (true, 5), // 70..=74
            (false, 40),
            (true, 1), // 115: one sample
            (false, 19),
            (true, 6), // 135..=140, in the swing
            (false, 19),
        ]);
        assert_eq!(zv.len(), sp.len());
        let o = StanceRecallOptions::default();
        assert_eq!(
            truth_stances(&t(sp.len()), &sp, &o),
            vec![(10, 29), (60, 79), (110, 129)]
        );
        let r = stance_recall(&t(sp.len()), &sp, &zv, &o).unwrap();
        assert_eq!(
            r,
            StanceRecall {
                stances: 3,
                missed: 1,
                split: 1,
                false_stances: 1,
                missed_at_s: vec![110.0 * 0.01],
            }
        );
        assert!((r.recall() - 2.0 / 3.0).abs() < 1e-15);
        // two flagged samples are 0.02 s at 100 Hz: no longer missed
        let mut zv2 = zv.clone();
        zv2[116] = true;
        let r2 = stance_recall(&t(sp.len()), &sp, &zv2, &o).unwrap();
        assert_eq!((r2.missed, r2.split), (0, 1));
    }

    /// A movement of 0.1 s (< 0.15 s) mid-stance joins two still runs into one stance; a
    /// still run of 0.05 s (< 0.08 s) is no stance; a flag run overlapping a stance's edge
    /// is not false; a flag run over an unknown speed is not false either.
    #[test]
    fn joins_short_movements_and_drops_short_stances() {
        let sp = speed_of(&[
            (1.0, 10),
            (0.0, 10), // 10..=19
            (0.5, 10), // 20..=29: a roll of 0.1 s
            (0.0, 10), // 30..=39
            (1.0, 30),
            (0.0, 6), // 70..=75: 0.05 s, too short
            (1.0, 30),
            (f64::NAN, 5), // 106..=110
            (1.0, 20),
        ]);
        let o = StanceRecallOptions::default();
        let tt = t(sp.len());
        assert_eq!(truth_stances(&tt, &sp, &o), vec![(10, 39)]);
        let zv = flags_of(&[
            (false, 5),
            (true, 10), // 5..=14: over the stance's start
            (false, 20),
            (true, 3), // 35..=37
            (false, 32),
            (true, 4), // 70..=73: the short still run, no truth stance
            (false, 34),
            (true, 2), // 108..=109: unknown speed
            (false, 21),
        ]);
        assert_eq!(zv.len(), sp.len());
        let r = stance_recall(&tt, &sp, &zv, &o).unwrap();
        assert_eq!(
            (r.stances, r.missed, r.split, r.false_stances),
            (1, 0, 1, 1)
        );
        // with a shorter join (0.05 s) the roll separates two stances, each found once
        let o2 = StanceRecallOptions {
            min_swing_s: 0.05,
            ..o
        };
        assert_eq!(truth_stances(&tt, &sp, &o2), vec![(10, 19), (30, 39)]);
        let r2 = stance_recall(&tt, &sp, &zv, &o2).unwrap();
        assert_eq!(
            (r2.stances, r2.missed, r2.split, r2.false_stances),
            (2, 0, 0, 1)
        );
    }

    /// The speed is 3D over +-half window, from positions (a step of 1/128 s and a half
    /// window of 2 steps, exact in binary, so the values below are exact): standing at
    /// x = 0 to sample 40, walking 1 m/s to sample 100, standing to sample 140.
    #[test]
    fn from_positions_and_totals() {
        let dt = 1.0 / 128.0;
        let tt: Vec<f64> = (0..141).map(|i| i as f64 * dt).collect();
        let p: Vec<Vector3<f64>> = tt
            .iter()
            .map(|&s| Vector3::new((s - 40.0 * dt).clamp(0.0, 60.0 * dt), 0.0, 0.0))
            .collect();
        // a simulated foot at rest is exact: no capture hold recognised
        let o = StanceRecallOptions {
            half_window_s: 2.0 * dt,
            hold_s: None,
            ..StanceRecallOptions::default()
        };
        let sp = stance_speed(&tt, &p, &[], &o);
        // samples 0..=38 see no movement within +-2 steps; 39 sees 1 step in 4
        assert_eq!(sp[38], 0.0);
        assert_eq!(sp[39], 0.25);
        assert_eq!(sp[70], 1.0);
        assert_eq!(sp[101], 0.25);
        assert_eq!(sp[102], 0.0);
        assert_eq!(truth_stances(&tt, &sp, &o), vec![(0, 38), (102, 140)]);
        let none = vec![false; tt.len()];
        let mut total = stance_recall(&tt, &sp, &none, &o).unwrap();
        assert_eq!((total.stances, total.missed), (2, 2));
        assert_eq!(total.missed_at_s, vec![0.0, 102.0 * dt]);
        let all = vec![true; tt.len()];
        let r = stance_recall(&tt, &sp, &all, &o).unwrap();
        assert_eq!(
            (r.stances, r.missed, r.split, r.false_stances),
            (2, 0, 0, 0)
        );
        // 3 flagged samples (0.0234 s) find a stance, 2 (0.0156 s) do not
        let mut few = none.clone();
        few[10..13].iter_mut().for_each(|z| *z = true);
        few[110..112].iter_mut().for_each(|z| *z = true);
        let r3 = stance_recall(&tt, &sp, &few, &o).unwrap();
        assert_eq!((r3.missed, r3.missed_at_s.clone()), (1, vec![102.0 * dt]));
        total.add(&r);
        assert_eq!((total.stances, total.missed), (4, 2));
        assert_eq!(total.recall(), 0.5);
    }

    /// A position held bit for bit for 0.078 s (>= 0.05 s) is a capture hold: unknown speed,
    /// no stance there, and a flag run over it is not false; a repeat of 2 samples (0.008 s)
    /// is not a hold. Without hold detection the held span is a stance of speed 0.
    #[test]
    fn a_capture_hold_is_unknown_not_a_stance() {
        let dt = 1.0 / 128.0;
        let tt: Vec<f64> = (0..60).map(|i| i as f64 * dt).collect();
        // moving at 1 m/s, except: x held at sample 20's for samples 20..=30 (10 steps) and
        // repeated once at 45..=46
        let mut p: Vec<Vector3<f64>> = tt.iter().map(|&s| Vector3::new(s, 0.0, 0.0)).collect();
        for k in 21..=30 {
            p[k] = p[20];
        }
        p[46] = p[45];
        let held = capture_holds(&tt, &p, 0.05);
        let held_at: Vec<usize> = (0..tt.len()).filter(|&k| held[k]).collect();
        assert_eq!(held_at, (20..=30).collect::<Vec<_>>());
        let o = StanceRecallOptions {
            half_window_s: 0.0,
            ..StanceRecallOptions::default()
        };
        let sp = stance_speed(&tt, &p, &[], &o);
        assert!(sp[20..=30].iter().all(|s| s.is_nan()));
        // the neighbours take the difference on their own side: 1 m/s
        assert_eq!((sp[19], sp[31]), (1.0, 1.0));
        assert_eq!(truth_stances(&tt, &sp, &o), vec![]);
        let mut zv = vec![false; tt.len()];
        zv[22..28].iter_mut().for_each(|z| *z = true);
        let r = stance_recall(&tt, &sp, &zv, &o).unwrap();
        assert_eq!((r.stances, r.false_stances), (0, 0));
        // not recognised, the hold's inside (21..=29: speed 0; 20 and 30 see the motion
        // beside them) is a stance of 8 steps (0.0625 s): one, found, with a 0.05 s minimum
        let o2 = StanceRecallOptions {
            hold_s: None,
            min_stance_s: 0.05,
            ..o
        };
        let sp2 = stance_speed(&tt, &p, &[], &o2);
        assert_eq!(truth_stances(&tt, &sp2, &o2), vec![(21, 29)]);
        let r2 = stance_recall(&tt, &sp2, &zv, &o2).unwrap();
        assert_eq!((r2.stances, r2.missed, r2.false_stances), (1, 0, 0));
    }

    #[test]
    fn rejects_bad_input() {
        let o = StanceRecallOptions {
            min_overlap_s: -1.0,
            ..StanceRecallOptions::default()
        };
        assert_eq!(
            stance_recall(&[0.0], &[0.0], &[true], &o),
            Err(TuneError::BadStanceOption {
                name: "min_overlap_s",
                value: -1.0
            })
        );
        assert_eq!(
            stance_recall(
                &[0.0, 0.1],
                &[0.0],
                &[true, true],
                &StanceRecallOptions::default()
            ),
            Err(TuneError::LengthMismatch {
                statistic: 1,
                truth: 2
            })
        );
    }
}
