//! Footprint ground truth: where the foot landed at every stride (floor tiles, tape, or
//! the stances of a motion-capture truth), with the time of the stance on the IMU clock.
//!
//! A trajectory is scored at every footprint: its position during the detected stance
//! that contains the footprint's time (the mean of its samples in that stance), or, when
//! no detected stance contains it, its sample nearest in time (the footprint is then
//! counted as *missed* by the stance detection). Frame alignment ([`FrameAlignment`]):
//! `causal` puts the position at footprint 0 on footprint 0 and turns the heading so the
//! displacement from footprint 0 to footprint `align_footprint` points the same way in
//! both; `umeyama-2d` is the least-squares planar rigid fit over every footprint
//! (optimistic: it uses the answers).
//!
//! Units: SI; positions in metres, horizontal errors (x-y) in the map frame (z-up).

use crate::align::{align, FrameAlignment, PlanarTransform};
use crate::error::BenchError;
use footmark_core::Trajectory;
use footmark_ins::tune::{foot_speed, FootSpeed, Smoothing};
use nalgebra::Vector3;
use std::path::Path;

/// The default footprint the causal heading is taken to (footprint 0 to footprint 3).
pub const DEFAULT_ALIGN_FOOTPRINT: usize = 3;

/// Two zero-velocity runs separated by fewer moving samples than this are one stance
/// (detector chatter inside a stance).
pub const STANCE_MERGE_SAMPLES: usize = 3;

/// One footprint: when the foot stood there and where.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Footprint {
    /// Time within the stance \[s\], IMU clock.
    pub t_s: f64,
    /// Footprint position \[m\], map frame (z-up); z is 0 when the file gives none.
    pub p: Vector3<f64>,
}

/// Reads a footprint CSV: a header naming `t,x,y` and optionally `z` (in any order, any
/// case; other columns ignored), then one footprint per line; `#` comments and blank
/// lines are skipped. Times must increase. Errors name the file, the line and the column.
pub fn read_footprints(path: &Path) -> Result<Vec<Footprint>, BenchError> {
    let text = std::fs::read_to_string(path).map_err(|e| BenchError::io(path, e))?;
    parse_footprints(&text, path)
}

/// [`read_footprints`] on text; `path` names it in errors.
pub fn parse_footprints(text: &str, path: &Path) -> Result<Vec<Footprint>, BenchError> {
    let bad = |line: usize, msg: String| {
        BenchError::Input(format!("{}: line {line}: {msg}", path.display()))
    };
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim()))
        .filter(|(_, l)| !l.is_empty() && !l.starts_with('#'));
    let (hl, header) = lines.next().ok_or_else(|| {
        BenchError::Input(format!("{}: no header and no footprints", path.display()))
    })?;
    let names: Vec<String> = header
        .split(',')
        .map(|s| s.trim().to_ascii_lowercase())
        .collect();
    let col = |n: &str| names.iter().position(|x| x == n);
    let (Some(it), Some(ix), Some(iy)) = (col("t"), col("x"), col("y")) else {
        return Err(bad(
            hl,
            format!("the header must name t, x and y (found \"{header}\")"),
        ));
    };
    let iz = col("z");
    let mut out: Vec<Footprint> = Vec::new();
    for (ln, l) in lines {
        let fields: Vec<&str> = l.split(',').map(str::trim).collect();
        let num = |i: usize| -> Result<f64, BenchError> {
            let s = fields
                .get(i)
                .ok_or_else(|| bad(ln, format!("column {} ({}): missing", i + 1, names[i])))?;
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    bad(
                        ln,
                        format!(
                            "column {} ({}): not a finite number: \"{s}\"",
                            i + 1,
                            names[i]
                        ),
                    )
                })
        };
        let t = num(it)?;
        let p = Vector3::new(num(ix)?, num(iy)?, iz.map(num).transpose()?.unwrap_or(0.0));
        if let Some(prev) = out.last() {
            if t <= prev.t_s {
                return Err(bad(
                    ln,
                    format!(
                        "column {} (t): {t} s is not after the previous footprint's {} s",
                        it + 1,
                        prev.t_s
                    ),
                ));
            }
        }
        out.push(Footprint { t_s: t, p });
    }
    if out.len() < 2 {
        return Err(BenchError::Input(format!(
            "{}: needs at least 2 footprints, found {}",
            path.display(),
            out.len()
        )));
    }
    Ok(out)
}

/// Footprint CSV text (`t,x,y,z`, 6 decimals), as [`read_footprints`] reads it.
pub fn footprints_csv(fps: &[Footprint]) -> String {
    let mut s = String::from("t,x,y,z\n");
    for f in fps {
        s.push_str(&format!(
            "{:.6},{:.6},{:.6},{:.6}\n",
            f.t_s, f.p.x, f.p.y, f.p.z
        ));
    }
    s
}

/// A stance: the time span \[s\] of a run of zero-velocity samples (first and last
/// sample's times, inclusive).
pub type Stance = (f64, f64);

/// The stances of per-sample zero-velocity flags `zv` at times `t` \[s\]: maximal runs of
/// flagged samples, runs separated by fewer than [`STANCE_MERGE_SAMPLES`] moving samples
/// merged.
pub fn stances(t: &[f64], zv: &[bool]) -> Vec<Stance> {
    let mut runs: Vec<(usize, usize)> = Vec::new();
    let mut i = 0;
    let n = t.len().min(zv.len());
    while i < n {
        if !zv[i] {
            i += 1;
            continue;
        }
        let a = i;
        while i < n && zv[i] {
            i += 1;
        }
        match runs.last_mut() {
            Some(last) if a - last.1 - 1 < STANCE_MERGE_SAMPLES => last.1 = i - 1,
            _ => runs.push((a, i - 1)),
        }
    }
    runs.into_iter().map(|(a, b)| (t[a], t[b])).collect()
}

/// Options of [`footprints_from_truth`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TruthStanceOptions {
    /// The foot is standing while its speed (3D, [`foot_speed`]) is below this \[m/s\].
    pub speed_threshold_mps: f64,
    /// Shortest stance kept \[s\].
    pub min_stance_s: f64,
    /// Half-width of the central difference the speed is taken over \[s\].
    pub half_window_s: f64,
    /// Still runs separated by a shorter movement than this \[s\] are one stance (a foot
    /// rolling or a marker jittering above the speed threshold mid-stance; a real swing
    /// takes 0.25 s or more when walking or running).
    pub min_swing_s: f64,
}

impl Default for TruthStanceOptions {
    fn default() -> Self {
        Self {
            speed_threshold_mps: 0.2,
            min_stance_s: 0.08,
            half_window_s: 0.02,
            min_swing_s: 0.15,
        }
    }
}

/// One footprint per stance of a dense truth's own foot: the runs of samples whose
/// speed (the suite's one [`foot_speed`], 3D: a foot going up or down a stair, or lifting
/// in place, moves though its horizontal position does not; over `half_window_s` either
/// side, never across a dropout) is below the threshold, runs separated by less than
/// `min_swing_s` of movement joined, that last at least `min_stance_s`. The footprint is
/// the mean position of the still samples, at the time of the stance's middle sample.
/// Runs are broken at a NaN position (and joined again across a short one).
pub fn footprints_from_truth(
    t: &[f64],
    p: &[Vector3<f64>],
    o: &TruthStanceOptions,
) -> Vec<Footprint> {
    let speed = foot_speed(
        t,
        p,
        &[],
        &FootSpeed {
            horizontal: false,
            half_window_s: o.half_window_s,
            smoothing: Smoothing::None,
        },
    );
    let still: Vec<bool> = speed
        .iter()
        .zip(p)
        .map(|(s, q)| *s < o.speed_threshold_mps && q.iter().all(|v| v.is_finite()))
        .collect();
    // the still runs, as (first, last) sample, joined across short movements
    let mut runs: Vec<(usize, usize)> = Vec::new();
    let mut i = 0;
    while i < still.len() {
        if !still[i] {
            i += 1;
            continue;
        }
        let a = i;
        while i < still.len() && still[i] {
            i += 1;
        }
        let b = i - 1;
        match runs.last_mut() {
            Some(last) if t[a] - t[last.1] < o.min_swing_s => last.1 = b,
            _ => runs.push((a, b)),
        }
    }
    let mut out = Vec::new();
    for (a, b) in runs {
        if t[b] - t[a] < o.min_stance_s {
            continue;
        }
        let (sum, n) = (a..=b)
            .filter(|&k| still[k])
            .fold((Vector3::zeros(), 0usize), |(s, n), k| (s + p[k], n + 1));
        out.push(Footprint {
            t_s: t[(a + b) / 2],
            p: sum / n as f64,
        });
    }
    out
}

/// The error at one footprint.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FootprintError {
    /// Footprint number (0-based, in time order).
    pub index: usize,
    /// Footprint time \[s\], IMU clock.
    pub t_s: f64,
    /// The footprint \[m\], map frame.
    pub p_truth: Vector3<f64>,
    /// The aligned INS position at the footprint \[m\], map frame.
    pub p_ins: Vector3<f64>,
    /// Horizontal error \[m\].
    pub error_m: f64,
    /// Distance walked to this footprint \[m\]: the horizontal path along the footprints.
    pub distance_m: f64,
    /// A detected stance contains the footprint's time (else the nearest sample is used).
    pub in_stance: bool,
}

/// The scores of one trajectory at the footprints of a trial with one alignment.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FootprintScore {
    /// Frame alignment.
    pub alignment: FrameAlignment,
    /// For `causal`: the footprint the heading is taken to.
    pub align_footprint: usize,
    /// INS-to-map transform found.
    pub transform: PlanarTransform,
    /// Mean horizontal error over the footprints \[m\].
    pub mean_error_m: f64,
    /// RMS horizontal error \[m\].
    pub rmse_m: f64,
    /// Largest error \[m\].
    pub max_error_m: f64,
    /// Error at the last footprint \[m\].
    pub final_error_m: f64,
    /// Distance walked from the first to the last footprint \[m\].
    pub distance_walked_m: f64,
    /// Final error in % of the distance walked.
    pub final_error_pct: f64,
    /// Detected stances overlapping the span of the footprints.
    pub stances: usize,
    /// Footprints whose time falls in no detected stance (stance recall: `footprints -
    /// missed` of `footprints` found).
    pub missed_footprints: usize,
    /// Detected stances between the first and last footprint that contain no footprint.
    pub extra_stances: usize,
    /// Per footprint, in time order.
    pub footprints: Vec<FootprintError>,
}

/// The INS positions \[m\] (trajectory frame) at the footprints, and whether each lay in a
/// stance: the mean of the trajectory's samples within the stance containing the
/// footprint's time, else its sample nearest in time.
pub fn positions_at_footprints(
    traj: &Trajectory,
    stances: &[Stance],
    fps: &[Footprint],
) -> Vec<(Vector3<f64>, bool)> {
    fps.iter()
        .map(|f| {
            let st = stances.iter().find(|s| s.0 <= f.t_s && f.t_s <= s.1);
            if let Some(&(a, b)) = st {
                let lo = traj.t.partition_point(|&x| x < a);
                let hi = traj.t.partition_point(|&x| x <= b);
                if hi > lo {
                    let sum: Vector3<f64> = traj.states[lo..hi].iter().map(|s| s.p).sum();
                    return (sum / (hi - lo) as f64, true);
                }
                return (nearest(traj, f.t_s), true);
            }
            (nearest(traj, f.t_s), false)
        })
        .collect()
}

/// The position of the trajectory sample nearest in time to `t` \[s\].
fn nearest(traj: &Trajectory, t: f64) -> Vector3<f64> {
    let k = traj.t.partition_point(|&x| x < t);
    let k = match (k.checked_sub(1), traj.t.get(k)) {
        (Some(j), Some(&tk)) if t - traj.t[j] <= tk - t => j,
        (Some(j), None) => j,
        _ => k,
    };
    traj.states[k].p
}

/// Scores `traj` at the footprints `fps` with the detected `stances` (IMU clock).
/// `align_footprint` is the causal alignment's heading footprint (at least 1, fewer than
/// the footprints).
pub fn score_footprints(
    traj: &Trajectory,
    stances: &[Stance],
    fps: &[Footprint],
    alignment: FrameAlignment,
    align_footprint: usize,
) -> Result<FootprintScore, String> {
    if traj.is_empty() {
        return Err("the trajectory is empty".into());
    }
    if fps.len() < 2 || align_footprint == 0 || align_footprint >= fps.len() {
        return Err(format!(
            "causal alignment to footprint {align_footprint} needs at least {} footprints, found {}",
            align_footprint.max(1) + 1,
            fps.len()
        ));
    }
    let at = positions_at_footprints(traj, stances, fps);
    let ins: Vec<Vector3<f64>> = at.iter().map(|a| a.0).collect();
    let truth: Vec<Vector3<f64>> = fps.iter().map(|f| f.p).collect();
    let k = align_footprint;
    let transform = match alignment {
        FrameAlignment::Causal => {
            if (ins[k].xy() - ins[0].xy()).norm() < 1e-9 {
                return Err(format!(
                    "causal alignment: the trajectory does not move from footprint 0 to footprint {k} \
                     (no heading; is every sample zero-velocity?)"
                ));
            }
            align(alignment, &[ins[0], ins[k]], &[truth[0], truth[k]])
        }
        FrameAlignment::Umeyama2d => align(alignment, &ins, &truth),
    }
    .map_err(|e| e.to_string())?;
    if let Some(j) = ins.iter().position(|p| !p.iter().all(|v| v.is_finite())) {
        return Err(format!(
            "the position at footprint {j} is not finite (the filter diverged)"
        ));
    }
    let mut distance = 0.0;
    let mut errs = Vec::with_capacity(fps.len());
    for (j, f) in fps.iter().enumerate() {
        if j > 0 {
            distance += (f.p.xy() - fps[j - 1].p.xy()).norm();
        }
        let q = transform.apply(&ins[j]);
        errs.push(FootprintError {
            index: j,
            t_s: f.t_s,
            p_truth: f.p,
            p_ins: q,
            error_m: (q.xy() - f.p.xy()).norm(),
            distance_m: distance,
            in_stance: at[j].1,
        });
    }
    let n = errs.len() as f64;
    let e: Vec<f64> = errs.iter().map(|x| x.error_m).collect();
    let (t0, t1) = (fps[0].t_s, fps[fps.len() - 1].t_s);
    let span: Vec<&Stance> = stances.iter().filter(|s| s.1 >= t0 && s.0 <= t1).collect();
    let extra = span
        .iter()
        .filter(|s| !fps.iter().any(|f| s.0 <= f.t_s && f.t_s <= s.1))
        .count();
    let final_e = *e.last().unwrap_or(&f64::NAN);
    Ok(FootprintScore {
        alignment,
        align_footprint: k,
        transform,
        mean_error_m: e.iter().sum::<f64>() / n,
        rmse_m: (e.iter().map(|x| x * x).sum::<f64>() / n).sqrt(),
        max_error_m: e.iter().copied().fold(0.0, f64::max),
        final_error_m: final_e,
        distance_walked_m: distance,
        final_error_pct: if distance > 0.0 {
            100.0 * final_e / distance
        } else {
            f64::NAN
        },
        stances: span.len(),
        missed_footprints: errs.iter().filter(|x| !x.in_stance).count(),
        extra_stances: extra,
        footprints: errs,
    })
}

/// The label of a footprint alignment in tables.
pub fn alignment_label(a: FrameAlignment, align_footprint: usize) -> String {
    match a {
        FrameAlignment::Causal => format!(
            "causal (footprint 0 on the first position, heading to footprint {align_footprint})"
        ),
        FrameAlignment::Umeyama2d => "optimistic (2D Umeyama over all footprints)".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use footmark_core::NavState;
    use nalgebra::Rotation2;

    /// A walk of 8 strides of 1.5 m along x, then 8 along y; stances of 0.4 s every 1 s.
    fn walk() -> (Vec<Footprint>, Vec<Stance>) {
        let mut fps = Vec::new();
        let mut p = Vector3::zeros();
        for k in 0..16 {
            fps.push(Footprint {
                t_s: k as f64 + 0.2,
                p,
            });
            p += if k < 8 {
                Vector3::new(1.5, 0.0, 0.0)
            } else {
                Vector3::new(0.0, 1.5, 0.0)
            };
        }
        let st = (0..16).map(|k| (k as f64, k as f64 + 0.4)).collect();
        (fps, st)
    }

    /// A trajectory standing on `place(k)` during stance k, moving linearly between.
    fn traj_of(place: &dyn Fn(usize) -> Vector3<f64>) -> Trajectory {
        let mut tr = Trajectory::default();
        for i in 0..1600 {
            let t = i as f64 * 0.01;
            let k = t.floor() as usize;
            let f = t - k as f64;
            let p = if f <= 0.4 || k == 15 {
                place(k)
            } else {
                place(k) + (place(k + 1) - place(k)) * ((f - 0.4) / 0.6)
            };
            tr.t.push(t);
            tr.states.push(NavState {
                p,
                ..Default::default()
            });
        }
        tr
    }

    /// Steps 10 % short in a frame turned by 0.5 rad: causal alignment to footprint 3
    /// recovers the heading exactly, and every error is 0.1 of the distance from
    /// footprint 0.
    #[test]
    fn short_steps_closed_form() {
        let (fps, st) = walk();
        let r = Rotation2::new(0.5);
        let tr = traj_of(&|k| {
            let q = r * (fps[k].p.xy() * 0.9);
            Vector3::new(q.x, q.y, 0.0)
        });
        let s = score_footprints(&tr, &st, &fps, FrameAlignment::Causal, 3).unwrap();
        assert!((s.transform.yaw_rad + 0.5).abs() < 1e-12);
        for e in &s.footprints {
            assert!((e.error_m - 0.1 * e.p_truth.xy().norm()).abs() < 1e-9);
            assert!(e.in_stance);
        }
        let last = (12.0f64 * 12.0 + 10.5 * 10.5).sqrt();
        assert!((s.final_error_m - 0.1 * last).abs() < 1e-9);
        assert!((s.distance_walked_m - 22.5).abs() < 1e-12);
        assert!((s.final_error_pct - 100.0 * 0.1 * last / 22.5).abs() < 1e-9);
        assert_eq!(
            (s.missed_footprints, s.extra_stances, s.stances),
            (0, 0, 16)
        );
        let mean: f64 = s.footprints.iter().map(|e| e.error_m).sum::<f64>() / 16.0;
        assert!((s.mean_error_m - mean).abs() < 1e-12);
        // Umeyama fits better or as well
        let u = score_footprints(&tr, &st, &fps, FrameAlignment::Umeyama2d, 3).unwrap();
        assert!(u.rmse_m <= s.rmse_m + 1e-12);
    }

    /// A footprint outside every stance takes the nearest sample and counts as missed;
    /// a stance without a footprint is extra.
    #[test]
    fn recall_is_counted() {
        let (fps, mut st) = walk();
        let tr = traj_of(&|k| fps[k].p);
        st.remove(5);
        st.insert(5, (5.5, 5.7));
        let s = score_footprints(&tr, &st, &fps, FrameAlignment::Causal, 3).unwrap();
        assert_eq!((s.missed_footprints, s.extra_stances), (1, 1));
        assert!(!s.footprints[5].in_stance);
        // at t = 5.2 the trajectory still stands on footprint 5: no error
        assert!(s.footprints[5].error_m < 1e-9);
        assert!(s.max_error_m < 1e-9);
    }

    #[test]
    fn stances_merge_chatter() {
        let t: Vec<f64> = (0..12).map(|i| i as f64 * 0.1).collect();
        let zv = [
            true, true, false, true, true, false, false, false, true, true, false, true,
        ];
        let s = stances(&t, &zv);
        assert_eq!(s.len(), 2);
        assert!((s[0].0 - 0.0).abs() < 1e-12 && (s[0].1 - 0.4).abs() < 1e-12);
        assert!((s[1].0 - 0.8).abs() < 1e-12 && (s[1].1 - 1.1).abs() < 1e-12);
    }

    /// A foot that rolls 2 cm mid-stance (0.05 s at 0.4 m/s, above the speed threshold)
    /// stands once: one footprint between its two still places, not two; a real swing
    /// (0.4 s) still separates two footprints. Without the joining, three.
    #[test]
    fn a_roll_mid_stance_is_one_footprint() {
        let (mut t, mut p) = (Vec::new(), Vec::new());
        for i in 0..=200 {
            let ti = i as f64 * 0.01;
            let x = match ti {
                x if x <= 0.5 => 0.0,
                x if x <= 0.55 => 0.4 * (x - 0.5),
                x if x <= 1.0 => 0.02,
                x if x <= 1.4 => 0.02 + (x - 1.0) / 0.4 * 0.98,
                _ => 1.0,
            };
            t.push(ti);
            p.push(Vector3::new(x, 0.0, 0.0));
        }
        let o = TruthStanceOptions::default();
        let f = footprints_from_truth(&t, &p, &o);
        assert_eq!(f.len(), 2, "{f:?}");
        assert!(f[0].p.x > 0.005 && f[0].p.x < 0.015, "{f:?}");
        assert!(f[0].t_s > 0.4 && f[0].t_s < 0.6, "{f:?}");
        assert!((f[1].p.x - 1.0).abs() < 1e-12, "{f:?}");
        let split = TruthStanceOptions {
            min_swing_s: 0.0,
            ..o
        };
        assert_eq!(footprints_from_truth(&t, &p, &split).len(), 3);
    }

    #[test]
    fn footprints_from_a_dense_truth() {
        let (fps, _) = walk();
        let tr = traj_of(&|k| fps[k].p);
        let found = footprints_from_truth(&tr.t, &tr.positions(), &TruthStanceOptions::default());
        assert_eq!(found.len(), 16);
        // each footprint exactly where the foot stood, at a time inside that stance
        for (k, (f, g)) in found.iter().zip(&fps).enumerate() {
            assert!((f.p - g.p).norm() < 1e-9, "{f:?} {g:?}");
            let end = if k == 15 { 16.0 } else { k as f64 + 0.4 };
            assert!(f.t_s > k as f64 && f.t_s < end, "{f:?} {g:?}");
        }
        let csv = footprints_csv(&found);
        let back = parse_footprints(&csv, Path::new("f.csv")).unwrap();
        for (a, b) in back.iter().zip(&found) {
            assert!((a.t_s - b.t_s).abs() < 1e-6 && (a.p - b.p).norm() < 1e-5);
        }
    }

    #[test]
    fn bad_files_name_line_and_column() {
        let p = Path::new("fp.csv");
        let e = |text: &str| parse_footprints(text, p).unwrap_err().to_string();
        assert_eq!(
            e("t,x\n0,1\n"),
            "fp.csv: line 1: the header must name t, x and y (found \"t,x\")"
        );
        assert_eq!(
            e("# c\nt,x,y\n0,0,0\n1,abc,0\n"),
            "fp.csv: line 4: column 2 (x): not a finite number: \"abc\""
        );
        assert_eq!(
            e("t,x,y\n1,0,0\n1,1,0\n"),
            "fp.csv: line 3: column 1 (t): 1 s is not after the previous footprint's 1 s"
        );
        assert_eq!(
            e("t,x,y\n1,0,0\n"),
            "fp.csv: needs at least 2 footprints, found 1"
        );
        let ok = parse_footprints("Y,X,t,z\n2,1,0.5,0.1\n4,3,1.5,0.2\n", p).unwrap();
        assert_eq!(ok[1].p, Vector3::new(3.0, 4.0, 0.2));
    }
}
