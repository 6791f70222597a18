//! One trajectory against a dense ground truth (motion capture, a reference trajectory):
//! time association with an optional estimated clock offset, the alignments evo users
//! know, absolute position errors and the drift over travelled distance.
//!
//! No file access: the caller reads both trajectories (e.g. with
//! `footmark_io::read_trajectory`) into footmark's navigation frame (z-up) first.
//!
//! # Time association
//! The estimate's sample at `t` \[s\] is compared with the truth at `t + offset_s`, the
//! truth linearly interpolated between its two neighbouring samples (a sample whose time
//! equals a truth time takes that truth sample as it is). Estimate samples outside the
//! truth's time span are left out; samples whose truth neighbours are NaN (capture
//! dropouts) are kept in order but contribute to no statistic.
//!
//! # Alignments ([`DenseAlignment`])
//! `none`; `first-pose` (the first associated estimate position put on the truth's, and
//! its attitude turned onto the truth's when both have attitudes); `se3` and `sim3`
//! (Umeyama 1991 over all associated samples, without and with scale); `planar` (a
//! rotation about z and a 3D translation, 4 degrees of freedom: the INS frame is z-up,
//! only its heading and origin are unknown); `pyshoe` (pyshoe's heading alignment:
//! both tracks from their first sample, the estimate rotated about z by the angle between
//! the two xy displacements at the first sample 0.8 m from the start).

use crate::error::BenchError;
use footmark_core::geometry::{umeyama_planar, Umeyama};
use footmark_core::Trajectory;
use footmark_ins::eval::{armse, pyshoe_align, Dims};
use nalgebra::{Point3, UnitQuaternion, Vector3};

/// How the estimate is put into the truth's frame before its errors are measured.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DenseAlignment {
    /// No alignment: both are in the same frame already.
    None,
    /// The first associated pose: translation (and rotation when both have attitudes).
    FirstPose,
    /// Least-squares rotation and translation (Umeyama, no scale).
    Se3,
    /// Least-squares similarity: rotation, translation and scale (Umeyama).
    Sim3,
    /// Least-squares rotation about z and 3D translation (the default: the INS frame is
    /// z-up, its heading and origin are unknown).
    #[default]
    Planar,
    /// pyshoe's causal heading alignment (the number pyshoe and `footmark vicon-eval`
    /// report as ARMSE).
    Pyshoe,
}

impl DenseAlignment {
    /// All alignments, in the order of the documentation.
    pub const ALL: [DenseAlignment; 6] = [
        Self::None,
        Self::FirstPose,
        Self::Se3,
        Self::Sim3,
        Self::Planar,
        Self::Pyshoe,
    ];

    /// The name on the command line and in results.
    pub fn name(&self) -> &'static str {
        match self {
            Self::None => "none",
            Self::FirstPose => "first-pose",
            Self::Se3 => "se3",
            Self::Sim3 => "sim3",
            Self::Planar => "planar",
            Self::Pyshoe => "pyshoe",
        }
    }

    /// What the alignment does, for tables and logs.
    pub fn label(&self) -> &'static str {
        match self {
            Self::None => "none (same frame)",
            Self::FirstPose => "first pose (causal)",
            Self::Se3 => "SE(3) Umeyama over all samples (uses the truth)",
            Self::Sim3 => "Sim(3) Umeyama over all samples, with scale (uses the truth)",
            Self::Planar => {
                "planar: yaw + 3D translation, least squares over all samples (uses the truth)"
            }
            Self::Pyshoe => "pyshoe: start points, heading at 0.8 m (causal)",
        }
    }

    /// Parses a name of [`DenseAlignment::name`] (also `origin`, `umeyama`, `4dof`).
    pub fn parse(s: &str) -> Option<Self> {
        match s.to_ascii_lowercase().as_str() {
            "none" => Some(Self::None),
            "first-pose" | "first" | "origin" => Some(Self::FirstPose),
            "se3" | "umeyama" => Some(Self::Se3),
            "sim3" => Some(Self::Sim3),
            "planar" | "4dof" | "yaw" => Some(Self::Planar),
            "pyshoe" => Some(Self::Pyshoe),
            _ => None,
        }
    }
}

/// The estimate's clock against the truth's: `t_truth = t_estimate + offset_s`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TimeOffset {
    /// A known offset \[s\] (0: the same clock).
    Given(f64),
    /// Estimated, within `max_abs_s` \[s\] of the initial guess (0 when the two time spans
    /// overlap, else the difference of their start times).
    Estimate {
        /// The search half-width \[s\] around the initial guess.
        max_abs_s: f64,
    },
}

/// Options of [`score_dense`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenseOptions {
    /// The alignment.
    pub alignment: DenseAlignment,
    /// The clock relation.
    pub time_offset: TimeOffset,
    /// The travelled distance \[m\] of the relative-error segments (evo's RPE by distance).
    pub rpe_delta_m: f64,
}

impl Default for DenseOptions {
    fn default() -> Self {
        Self {
            alignment: DenseAlignment::default(),
            time_offset: TimeOffset::Given(0.0),
            rpe_delta_m: 10.0,
        }
    }
}

/// A similarity transform `p -> rotation * (scale * p) + translation_m` from the
/// estimate's frame to the truth's.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct SimTransform {
    /// The rotation as a Hamilton unit quaternion (w, x, y, z).
    pub rotation_wxyz: [f64; 4],
    /// Rotation about z of the rotation's heading \[deg\] (the yaw of a planar alignment).
    pub yaw_deg: f64,
    /// Translation \[m\], truth frame.
    pub translation_m: Vector3<f64>,
    /// Scale (1 except Sim(3)).
    pub scale: f64,
    #[serde(skip)]
    q: UnitQuaternion<f64>,
}

/// The serialised fields of [`SimTransform`] (its rotation is rebuilt from them).
#[derive(serde::Deserialize)]
struct SimTransformFields {
    rotation_wxyz: [f64; 4],
    translation_m: Vector3<f64>,
    scale: f64,
}

impl<'de> serde::Deserialize<'de> for SimTransform {
    /// Reads the fields [`SimTransform`] writes; the rotation (and its yaw) come from
    /// `rotation_wxyz` (normalised when it is not a unit quaternion).
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let f = SimTransformFields::deserialize(d)?;
        let [w, x, y, z] = f.rotation_wxyz;
        let raw = nalgebra::Quaternion::new(w, x, y, z);
        // a written unit quaternion reads back bit for bit; another one is normalised
        let q = if (raw.norm() - 1.0).abs() < 1e-12 {
            UnitQuaternion::new_unchecked(raw)
        } else {
            UnitQuaternion::from_quaternion(raw)
        };
        Ok(Self::new(q, f.translation_m, f.scale))
    }
}

impl SimTransform {
    /// `rotation * (scale * p) + translation`.
    pub fn new(q: UnitQuaternion<f64>, translation_m: Vector3<f64>, scale: f64) -> Self {
        let c = q.quaternion().coords;
        let x = q * Vector3::x();
        Self {
            rotation_wxyz: [c.w, c.x, c.y, c.z],
            yaw_deg: x.y.atan2(x.x).to_degrees(),
            translation_m,
            scale,
            q,
        }
    }

    /// The identity.
    pub fn identity() -> Self {
        Self::new(UnitQuaternion::identity(), Vector3::zeros(), 1.0)
    }

    /// The rotation.
    pub fn rotation(&self) -> UnitQuaternion<f64> {
        self.q
    }

    /// Applies the transform to a position \[m\].
    pub fn apply(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.q * (p * self.scale) + self.translation_m
    }
}

/// Statistics of error magnitudes \[m\].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ErrorStats {
    /// Root mean square \[m\].
    pub rmse_m: f64,
    /// Mean \[m\].
    pub mean_m: f64,
    /// Median \[m\] (mean of the two middle values for an even count).
    pub median_m: f64,
    /// Largest \[m\].
    pub max_m: f64,
    /// Number of values.
    pub n: usize,
}

impl ErrorStats {
    /// The statistics of `e` (finite values; NaN when empty).
    pub fn of(e: &[f64]) -> Self {
        let n = e.len();
        if n == 0 {
            return Self {
                rmse_m: f64::NAN,
                mean_m: f64::NAN,
                median_m: f64::NAN,
                max_m: f64::NAN,
                n,
            };
        }
        let mut s = e.to_vec();
        s.sort_by(f64::total_cmp);
        let median = if n % 2 == 1 {
            s[n / 2]
        } else {
            0.5 * (s[n / 2 - 1] + s[n / 2])
        };
        Self {
            rmse_m: (e.iter().map(|x| x * x).sum::<f64>() / n as f64).sqrt(),
            mean_m: e.iter().sum::<f64>() / n as f64,
            median_m: median,
            max_m: s[n - 1],
            n,
        }
    }
}

/// Relative error over segments of travelled distance (evo's RPE by distance, for
/// positions): for every associated sample `i`, `j` is the first later sample at which
/// the truth's 3D path length from `i` reaches `delta_m`, and the error is
/// `|(a_j - a_i) - (g_j - g_i)|` with `a` the aligned estimate and `g` the truth.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RelativeError {
    /// The segment length \[m\] (travelled distance of the truth).
    pub delta_m: f64,
    /// The error statistics over the segments [m per `delta_m`].
    pub stats: ErrorStats,
    /// The mean error as a percentage of the segment length (drift \[%\]).
    pub drift_pct: f64,
}

/// How the estimate's clock was related to the truth's.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TimeAssociation {
    /// `t_truth = t_estimate + offset_s` \[s\].
    pub offset_s: f64,
    /// The offset was estimated (else given).
    pub estimated: bool,
    /// The search range \[s\] around the initial guess when estimated.
    pub search_s: Option<[f64; 2]>,
    /// Estimate samples associated with a truth time.
    pub associated: usize,
    /// Of those, samples whose truth is a dropout (NaN): in no statistic.
    pub truth_dropouts: usize,
    /// Estimate samples outside the truth's time span (left out).
    pub outside: usize,
    /// Share of the estimate's samples associated with a finite truth (0 to 1): below
    /// [`MIN_COVERAGE`] the score describes a part of the estimate only (see
    /// [`DenseScore::coverage_warning`]).
    pub coverage: f64,
}

/// The smallest share of the estimate's samples associated with a finite truth that
/// scores the estimate as a whole ([`TimeAssociation::coverage`]); below it a warning
/// ([`DenseScore::coverage_warning`]), an error under `footmark score --strict`.
pub const MIN_COVERAGE: f64 = 0.5;

/// The fewest associated samples with a finite truth a score is computed from: fewer
/// are an error (a mean over 2 samples is no trajectory error).
pub const MIN_ASSOCIATED: usize = 10;

/// The scores of one trajectory against a dense truth.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DenseScore {
    /// The alignment used.
    pub alignment: DenseAlignment,
    /// What it does.
    pub alignment_label: String,
    /// The estimate-to-truth transform found.
    pub transform: SimTransform,
    /// The time association.
    pub time: TimeAssociation,
    /// Absolute position error, 3D Euclidean \[m\].
    pub ape_3d: ErrorStats,
    /// Absolute position error, horizontal (x, y) \[m\].
    pub ape_2d: ErrorStats,
    /// pyshoe's "ARMSE" in 2D \[m\]: mean over samples of sqrt(mean over x, y of the squared
    /// error), i.e. the mean 2D error / sqrt(2). Not an RMSE.
    pub armse_2d_m: f64,
    /// pyshoe's "ARMSE" in 3D \[m\]: the mean 3D error / sqrt(3).
    pub armse_3d_m: f64,
    /// Relative error per travelled distance; `None` when the truth travels less than
    /// one segment.
    pub rpe: Option<RelativeError>,
    /// 3D path length of the truth over the associated samples \[m\].
    pub truth_path_length_m: f64,
    /// 3D path length of the aligned estimate over the same samples \[m\].
    pub estimate_path_length_m: f64,
    /// Times \[s\] of the associated samples (estimate clock), for plots.
    #[serde(skip)]
    pub t: Vec<f64>,
    /// The aligned estimate at the associated samples \[m\], truth frame, for plots.
    #[serde(skip)]
    pub estimate: Vec<Vector3<f64>>,
    /// The truth at the associated samples \[m\] (NaN rows: dropouts), for plots.
    #[serde(skip)]
    pub truth: Vec<Vector3<f64>>,
}

fn finite(p: &Vector3<f64>) -> bool {
    p.iter().all(|x| x.is_finite())
}

/// The truth associated with the estimate's times: (estimate index, truth position,
/// truth attitude) for every estimate time within the truth's span.
struct Associated {
    idx: Vec<usize>,
    p: Vec<Vector3<f64>>,
    q: Vec<UnitQuaternion<f64>>,
}

fn associate(est: &Trajectory, truth: &Trajectory, offset: f64) -> Associated {
    let (tt, n) = (&truth.t, truth.len());
    let mut a = Associated {
        idx: Vec::new(),
        p: Vec::new(),
        q: Vec::new(),
    };
    if n == 0 {
        return a;
    }
    let mut k = 0usize; // truth index with tt[k] <= x
    for (i, &te) in est.t.iter().enumerate() {
        let x = te + offset;
        if x < tt[0] || x > tt[n - 1] {
            continue;
        }
        while k + 1 < n && tt[k + 1] <= x {
            k += 1;
        }
        let (p, q) = if tt[k] == x || k + 1 == n {
            (truth.states[k].p, truth.states[k].q)
        } else {
            let (s0, s1) = (&truth.states[k], &truth.states[k + 1]);
            let u = (x - tt[k]) / (tt[k + 1] - tt[k]);
            let p = s0.p + (s1.p - s0.p) * u;
            let q = s0.q.try_slerp(&s1.q, u, 1e-12).unwrap_or(s0.q);
            (p, q)
        };
        a.idx.push(i);
        a.p.push(p);
        a.q.push(q);
    }
    a
}

/// Fits `alignment` taking `est` (estimate positions at the associated samples) onto
/// `truth` (NaN rows skipped).
fn fit(
    alignment: DenseAlignment,
    est: &[Vector3<f64>],
    truth: &[Vector3<f64>],
    first_attitudes: Option<(UnitQuaternion<f64>, UnitQuaternion<f64>)>,
) -> Result<SimTransform, BenchError> {
    let pairs: Vec<(Vector3<f64>, Vector3<f64>)> = est
        .iter()
        .zip(truth)
        .filter(|(_, t)| finite(t))
        .map(|(e, t)| (*e, *t))
        .collect();
    if pairs.is_empty() {
        return Err(BenchError::Alignment(
            "no associated sample has a finite truth".into(),
        ));
    }
    let err = |e: String| BenchError::Alignment(format!("{} alignment: {e}", alignment.name()));
    match alignment {
        DenseAlignment::None => Ok(SimTransform::identity()),
        DenseAlignment::FirstPose => {
            let (e0, t0) = pairs[0];
            let q = match first_attitudes {
                Some((qe, qt)) => qt * qe.inverse(),
                None => UnitQuaternion::identity(),
            };
            Ok(SimTransform::new(q, t0 - q * e0, 1.0))
        }
        DenseAlignment::Se3 | DenseAlignment::Sim3 => {
            umeyama_3d(&pairs, alignment == DenseAlignment::Sim3).map_err(err)
        }
        DenseAlignment::Planar => {
            let (e, t): (Vec<_>, Vec<_>) = pairs.iter().copied().unzip();
            let u = umeyama_planar(&e, &t).map_err(|e| err(e.to_string()))?;
            let dz = pairs.iter().map(|(e, t)| t.z - e.z).sum::<f64>() / pairs.len() as f64;
            let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), u.yaw_rad);
            Ok(SimTransform::new(
                q,
                Vector3::new(u.translation_m.x, u.translation_m.y, dz),
                1.0,
            ))
        }
        DenseAlignment::Pyshoe => {
            // pyshoe's own index rule counts samples, dropouts included
            let a = pyshoe_align(est, truth).map_err(|e| err(e.to_string()))?;
            let i0 = truth.iter().position(finite).unwrap_or(0);
            let q = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a.angle_rad);
            Ok(SimTransform::new(q, truth[i0] - q * est[i0], 1.0))
        }
    }
}

/// Umeyama's fit ([`Umeyama::fit`], the suite's one) taking the first of each pair onto
/// the second, with scale for Sim(3). Its degeneracy test is linear in the number of
/// samples and accepts coinciding samples (a foot standing still produces them by the
/// hundred) as long as each track spreads beyond a line.
fn umeyama_3d(
    pairs: &[(Vector3<f64>, Vector3<f64>)],
    with_scale: bool,
) -> Result<SimTransform, String> {
    let (src, dst): (Vec<Point3<f64>>, Vec<Point3<f64>>) = pairs
        .iter()
        .map(|(e, t)| (Point3::from(*e), Point3::from(*t)))
        .unzip();
    let u = Umeyama {
        with_scale,
        ..Umeyama::default()
    };
    let f = u.fit(&src, &dst).map_err(|e| e.to_string())?;
    let q = f.rotation;
    Ok(SimTransform::new(
        q,
        f.dst_mean - q * (f.src_mean * f.scale),
        f.scale,
    ))
}

/// Cumulative 3D path length \[m\] of `p`, NaN rows adding nothing.
fn path_length(p: &[Vector3<f64>]) -> Vec<f64> {
    let mut s = Vec::with_capacity(p.len());
    let mut acc = 0.0;
    let mut last: Option<Vector3<f64>> = None;
    for q in p {
        if finite(q) {
            if let Some(l) = last {
                acc += (q - l).norm();
            }
            last = Some(*q);
        }
        s.push(acc);
    }
    s
}

fn relative_error(a: &[Vector3<f64>], g: &[Vector3<f64>], delta: f64) -> Option<RelativeError> {
    let s = path_length(g);
    let mut errs = Vec::new();
    let mut j = 0;
    for i in 0..g.len() {
        if !finite(&g[i]) {
            continue;
        }
        j = j.max(i + 1);
        while j < g.len() && (s[j] - s[i] < delta || !finite(&g[j])) {
            j += 1;
        }
        if j >= g.len() {
            break;
        }
        errs.push(((a[j] - a[i]) - (g[j] - g[i])).norm());
    }
    if errs.is_empty() {
        return None;
    }
    let stats = ErrorStats::of(&errs);
    Some(RelativeError {
        delta_m: delta,
        stats,
        drift_pct: 100.0 * stats.mean_m / delta,
    })
}

/// The estimate's median sample period \[s\].
fn median_period(t: &[f64]) -> f64 {
    let mut d: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    if d.is_empty() {
        return f64::NAN;
    }
    d.sort_by(f64::total_cmp);
    d[d.len() / 2]
}

/// Positions of `est` at the associated indices.
fn est_at(est: &Trajectory, idx: &[usize]) -> Vec<Vector3<f64>> {
    idx.iter().map(|&i| est.states[i].p).collect()
}

/// RMS 3D error after `alignment` at `offset`, with the number of associated samples
/// with a finite truth; `None` when the alignment fails.
fn offset_cost(
    est: &Trajectory,
    truth: &Trajectory,
    offset: f64,
    alignment: DenseAlignment,
) -> Option<(f64, usize)> {
    let a = associate(est, truth, offset);
    let e = est_at(est, &a.idx);
    let tr = fit(alignment, &e, &a.p, None).ok()?;
    let (mut s, mut n) = (0.0, 0usize);
    for (e, t) in e.iter().zip(&a.p).filter(|(_, t)| finite(t)) {
        s += (tr.apply(e) - t).norm_squared();
        n += 1;
    }
    (n > 0).then(|| ((s / n as f64).sqrt(), n))
}

/// Estimates the offset \[s\] minimising the RMS 3D error after `alignment` (`se3` for
/// the alignments anchored on one or two samples): a grid over `guess +- max_abs`
/// (clipped to where the time spans overlap) of at most 2000 points on at most 600 of
/// the estimate's samples, among offsets associating at least half as many samples as
/// the best-covered offset, refined tenfold a level around the best point down to the
/// estimate's median sample period; then that period's grid on all samples within 3
/// periods of the best; then a golden-section refinement within one period of the best
/// grid point. Time and memory do not grow with `max_abs`.
fn estimate_offset(
    est: &Trajectory,
    truth: &Trajectory,
    guess: f64,
    max_abs: f64,
    alignment: DenseAlignment,
) -> Result<f64, BenchError> {
    let search = OffsetSearch::new(est, truth, alignment)?;
    let (best, most) = search.grid_best(guess, max_abs)?;
    Ok(search.golden(best, most))
}

/// Costs of candidate offsets \[s\]: (offset, RMS 3D error and associated samples).
type OffsetGrid = Vec<(f64, Option<(f64, usize)>)>;

/// A time-offset search of [`estimate_offset`]: both trajectories, the alignment whose
/// RMS error it minimises and the grid step (the estimate's median period \[s\]).
struct OffsetSearch<'a> {
    est: &'a Trajectory,
    truth: &'a Trajectory,
    alignment: DenseAlignment,
    dt: f64,
}

impl<'a> OffsetSearch<'a> {
    /// `se3` stands in for the alignments anchored on one or two samples; an error when
    /// the estimate has no sample period.
    fn new(
        est: &'a Trajectory,
        truth: &'a Trajectory,
        alignment: DenseAlignment,
    ) -> Result<Self, BenchError> {
        let alignment = match alignment {
            DenseAlignment::FirstPose | DenseAlignment::Pyshoe => DenseAlignment::Se3,
            a => a,
        };
        let dt = median_period(&est.t);
        if !(dt.is_finite() && dt > 0.0) {
            return Err(BenchError::Input(
                "estimating a time offset needs at least two estimate samples".into(),
            ));
        }
        Ok(Self {
            est,
            truth,
            alignment,
            dt,
        })
    }

    /// The cost of every offset of `offsets` with `traj` as the estimate.
    fn grid(&self, traj: &Trajectory, offsets: impl Iterator<Item = f64>) -> OffsetGrid {
        offsets
            .map(|off| (off, offset_cost(traj, self.truth, off, self.alignment)))
            .collect()
    }

    /// The best grid offset and the most samples any grid offset associates: coarse over
    /// `guess +- max_abs` (clipped to the offsets at which the two time spans overlap at
    /// all) on at most `COARSE_SAMPLES` samples, at most `COARSE_POINTS` grid points a
    /// level, the step shrinking tenfold a level around the best point until it is one
    /// estimate period; then fine on all samples within 3 periods of the coarse optimum.
    /// Memory and time are bounded whatever the range: at most
    /// `COARSE_POINTS + 21 * levels` costs on the subsampled estimate.
    fn grid_best(&self, guess: f64, max_abs: f64) -> Result<(f64, usize), BenchError> {
        let (est, dt) = (self.est, self.dt);
        const COARSE_SAMPLES: usize = 600;
        /// Grid points of the first level; the grid step is the range / this, or one
        /// estimate period when that is larger.
        const COARSE_POINTS: f64 = 2000.0;
        let every = est.len().div_ceil(COARSE_SAMPLES).max(1);
        let coarse = Trajectory {
            t: est.t.iter().step_by(every).copied().collect(),
            states: est.states.iter().step_by(every).copied().collect(),
        };
        let none = || {
            BenchError::Alignment(format!(
                "no time offset within {guess} +- {max_abs} s associates the estimate with the truth"
            ))
        };
        // offsets outside [g0 - e1, g1 - e0] associate no sample at all
        let (e0, e1) = (est.t[0], est.t[est.len() - 1]);
        let (g0, g1) = (self.truth.t[0], self.truth.t[self.truth.len() - 1]);
        let lo = (guess - max_abs).max(g0 - e1);
        let hi = (guess + max_abs).min(g1 - e0);
        if lo > hi {
            return Err(none());
        }
        let mut step = ((hi - lo) / COARSE_POINTS).max(dt);
        let n = ((hi - lo) / step).ceil() as i64;
        let at = |k: i64| (lo + k as f64 * step).min(hi);
        let g = self.grid(&coarse, (0..=n).map(at));
        let (mut coarse_best, _) = pick_offset(&g).ok_or_else(none)?;
        while step > dt {
            let s = (step / 10.0).max(dt);
            let g = self.grid(
                &coarse,
                (-10..=10).map(|k| (coarse_best + k as f64 * s).clamp(lo, hi)),
            );
            if let Some((b, _)) = pick_offset(&g) {
                coarse_best = b;
            }
            step = s;
        }
        // fine: the full estimate, 3 periods either side of the coarse optimum
        let g = self.grid(est, (-3..=3).map(|k| coarse_best + k as f64 * dt));
        let (best, most) = pick_offset(&g).ok_or_else(|| {
            BenchError::Alignment("the time offset search found no associated samples".into())
        })?;
        if most < 3 {
            return Err(BenchError::Alignment(format!(
                "no time offset within {guess} +- {max_abs} s associates 3 estimate samples with the truth"
            )));
        }
        Ok((best, most))
    }

    /// RMS 3D error at offset `o` \[s\]; infinite when it associates fewer than half of
    /// `most` samples.
    fn cost(&self, o: f64, most: usize) -> f64 {
        offset_cost(self.est, self.truth, o, self.alignment)
            .filter(|c| 2 * c.1 >= most)
            .map_or(f64::INFINITY, |c| c.0)
    }

    /// Golden-section refinement on `[best - dt, best + dt]`; `best` when the refined
    /// offset is worse.
    fn golden(&self, best: f64, most: usize) -> f64 {
        let cost = |o: f64| self.cost(o, most);
        let (mut lo, mut hi) = (best - self.dt, best + self.dt);
        let r = 0.5 * (5f64.sqrt() - 1.0);
        let (mut x1, mut x2) = (hi - r * (hi - lo), lo + r * (hi - lo));
        let (mut f1, mut f2) = (cost(x1), cost(x2));
        for _ in 0..40 {
            if f1 <= f2 {
                hi = x2;
                x2 = x1;
                f2 = f1;
                x1 = hi - r * (hi - lo);
                f1 = cost(x1);
            } else {
                lo = x1;
                x1 = x2;
                f1 = f2;
                x2 = lo + r * (hi - lo);
                f2 = cost(x2);
            }
        }
        let refined = 0.5 * (lo + hi);
        if cost(refined) <= cost(best) {
            refined
        } else {
            best
        }
    }
}

/// The grid offset of least cost among those associating at least half as many samples
/// as the best-covered one, with that largest count.
fn pick_offset(grid: &[(f64, Option<(f64, usize)>)]) -> Option<(f64, usize)> {
    let most = grid.iter().filter_map(|(_, c)| c.map(|c| c.1)).max()?;
    grid.iter()
        .filter_map(|(o, c)| c.filter(|c| 2 * c.1 >= most).map(|c| (*o, c.0)))
        .fold(None, |b: Option<(f64, f64)>, (o, c)| match b {
            Some((_, bc)) if bc <= c => b,
            _ => Some((o, c)),
        })
        .map(|(o, _)| (o, most))
}

/// Scores `est` against `truth` (both in footmark's navigation frame, z-up; times \[s\] on
/// their own clocks). `est_attitude` / `truth_attitude`: whether their attitudes are data
/// (used by the first-pose alignment only).
pub fn score_dense(
    est: &Trajectory,
    est_attitude: bool,
    truth: &Trajectory,
    truth_attitude: bool,
    opts: &DenseOptions,
) -> Result<DenseScore, BenchError> {
    check_dense_inputs(est, truth, opts)?;
    let clock = clock_offset(est, truth, opts)?;
    let offset = clock.offset_s;
    let a = associate(est, truth, offset);
    if a.idx.is_empty() {
        let (e0, e1) = (est.t[0], est.t[est.len() - 1]);
        let (g0, g1) = (truth.t[0], truth.t[truth.len() - 1]);
        return Err(BenchError::Input(format!(
            "no estimate time (from {e0} to {e1} s, offset {offset} s) falls within the truth's \
             times ({g0} to {g1} s): give the clock offset, or have it estimated"
        )));
    }
    let with_truth = a.p.iter().filter(|p| finite(p)).count();
    if with_truth < MIN_ASSOCIATED {
        return Err(BenchError::Input(format!(
            "only {with_truth} of the estimate's {} samples fall on a finite truth (offset {offset} s): \
             at least {MIN_ASSOCIATED} are needed to score (times in another unit? too short?)",
            est.len()
        )));
    }
    let e = est_at(est, &a.idx);
    let first_att = (opts.alignment == DenseAlignment::FirstPose && est_attitude && truth_attitude)
        .then(|| {
            let k = a.p.iter().position(finite).unwrap_or(0);
            (est.states[a.idx[k]].q, a.q[k])
        });
    let transform = fit(opts.alignment, &e, &a.p, first_att)?;
    let aligned: Vec<Vector3<f64>> = e.iter().map(|p| transform.apply(p)).collect();
    let ape = Ape::of(&aligned, &a.p);
    // pyshoe's ARMSE, the one of footmark_ins::eval (the reference checked against
    // pyshoe's numbers); `with_truth` > 0 samples have a finite truth, so it is defined
    let armse = |dims| {
        armse(&aligned, &a.p, dims).map_err(|e| BenchError::Alignment(format!("ARMSE: {e}")))
    };
    let (armse_2d_m, armse_3d_m) = (armse(Dims::Two)?, armse(Dims::Three)?);
    let rpe = relative_error(&aligned, &a.p, opts.rpe_delta_m);
    let tl = path_length(&a.p).last().copied().unwrap_or(0.0);
    let el = path_length(&aligned).last().copied().unwrap_or(0.0);
    Ok(DenseScore {
        alignment: opts.alignment,
        alignment_label: opts.alignment.label().to_string(),
        transform,
        time: TimeAssociation {
            associated: a.idx.len(),
            truth_dropouts: a.idx.len() - ape.d3.len(),
            outside: est.len() - a.idx.len(),
            coverage: ape.d3.len() as f64 / est.len() as f64,
            ..clock
        },
        ape_3d: ErrorStats::of(&ape.d3),
        ape_2d: ErrorStats::of(&ape.d2),
        armse_2d_m,
        armse_3d_m,
        rpe,
        truth_path_length_m: tl,
        estimate_path_length_m: el,
        t: a.idx.iter().map(|&i| est.t[i]).collect(),
        estimate: aligned,
        truth: a.p,
    })
}

/// Refuses an empty trajectory, a diverged estimate and a relative-error segment that
/// is not a positive length.
fn check_dense_inputs(
    est: &Trajectory,
    truth: &Trajectory,
    opts: &DenseOptions,
) -> Result<(), BenchError> {
    if est.is_empty() || truth.is_empty() {
        return Err(BenchError::Input(format!(
            "the {} has no samples",
            if est.is_empty() { "estimate" } else { "truth" }
        )));
    }
    if let Some(i) = est.states.iter().position(|s| !finite(&s.p)) {
        return Err(BenchError::Input(format!(
            "estimate sample {i} (t = {} s) is not finite (the filter diverged)",
            est.t[i]
        )));
    }
    if !(opts.rpe_delta_m.is_finite() && opts.rpe_delta_m > 0.0) {
        return Err(BenchError::Input(format!(
            "the relative-error segment {} m is not a finite length above 0",
            opts.rpe_delta_m
        )));
    }
    Ok(())
}

/// The clock offset of `opts` (given, or estimated around 0 when the time spans overlap,
/// else around the difference of the start times); the counts of the returned
/// association are 0, to be filled in.
fn clock_offset(
    est: &Trajectory,
    truth: &Trajectory,
    opts: &DenseOptions,
) -> Result<TimeAssociation, BenchError> {
    let (e0, e1) = (est.t[0], est.t[est.len() - 1]);
    let (g0, g1) = (truth.t[0], truth.t[truth.len() - 1]);
    let (offset_s, estimated, search_s) = match opts.time_offset {
        TimeOffset::Given(o) => (o, false, None),
        TimeOffset::Estimate { max_abs_s } => {
            if !(max_abs_s.is_finite() && max_abs_s >= 0.0) {
                return Err(BenchError::Input(format!(
                    "the time offset search range {max_abs_s} s is not finite and >= 0"
                )));
            }
            let guess = if e1 >= g0 && e0 <= g1 { 0.0 } else { g0 - e0 };
            let o = estimate_offset(est, truth, guess, max_abs_s, opts.alignment)?;
            (o, true, Some([guess - max_abs_s, guess + max_abs_s]))
        }
    };
    Ok(TimeAssociation {
        offset_s,
        estimated,
        search_s,
        associated: 0,
        truth_dropouts: 0,
        outside: 0,
        coverage: 0.0,
    })
}

impl DenseScore {
    /// The warning of a coverage below [`MIN_COVERAGE`]: the share of the estimate that
    /// was scored, and what the rest was.
    pub fn coverage_warning(&self) -> Option<String> {
        let t = &self.time;
        (t.coverage < MIN_COVERAGE).then(|| {
            format!(
                "only {:.1} % of the estimate's samples were scored ({} associated, {} outside the truth's times, {} on truth dropouts), below the {:.0} % that score a whole trajectory",
                100.0 * t.coverage,
                t.associated - t.truth_dropouts,
                t.outside,
                t.truth_dropouts,
                100.0 * MIN_COVERAGE
            )
        })
    }
}

/// Absolute position errors of aligned estimate positions against their truth (NaN
/// truth rows left out): per sample 3D and 2D \[m\], and the sums of pyshoe's per-sample
/// RMS over the axes (2D and 3D) \[m\].
struct Ape {
    d3: Vec<f64>,
    d2: Vec<f64>,
}

impl Ape {
    fn of(aligned: &[Vector3<f64>], truth: &[Vector3<f64>]) -> Self {
        let (mut d3, mut d2) = (Vec::new(), Vec::new());
        for (p, g) in aligned.iter().zip(truth).filter(|(_, g)| finite(g)) {
            let d = p - g;
            d2.push((d.x * d.x + d.y * d.y).sqrt());
            d3.push(d.norm_squared().sqrt());
        }
        Self { d3, d2 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use footmark_core::NavState;

    /// A wandering 3D track sampled at 100 Hz for 30 s.
    fn track(t: &[f64]) -> Trajectory {
        Trajectory {
            t: t.to_vec(),
            states: t
                .iter()
                .map(|&t| NavState {
                    p: Vector3::new(
                        3.0 * (0.21 * t).sin() + 0.4 * t,
                        2.0 * (0.13 * t).cos() + 0.1 * (1.7 * t).sin(),
                        0.05 * (2.3 * t).sin() + 0.01 * t,
                    ),
                    ..NavState::default()
                })
                .collect(),
        }
    }

    fn times(n: usize, dt: f64, t0: f64) -> Vec<f64> {
        (0..n).map(|i| t0 + i as f64 * dt).collect()
    }

    #[test]
    fn stats_closed_form() {
        let s = ErrorStats::of(&[3.0, 1.0, 4.0, 2.0]);
        assert_eq!(s.median_m, 2.5);
        assert_eq!(s.max_m, 4.0);
        assert_eq!(s.mean_m, 2.5);
        assert!((s.rmse_m - (30.0f64 / 4.0).sqrt()).abs() < 1e-15);
        assert_eq!(ErrorStats::of(&[5.0, 1.0, 2.0]).median_m, 2.0);
    }

    /// The identical track scores zero; a constant 3-4-0 offset scores 5 m without
    /// alignment, zero with every fitted alignment; a straight 20 m line drifting 1 %
    /// sideways has a relative error of 0.1 m per 10 m.
    #[test]
    fn offsets_and_drift_closed_form() {
        let t = times(3000, 0.01, 0.0);
        let g = track(&t);
        let mut e = g.clone();
        for s in &mut e.states {
            s.p += Vector3::new(3.0, 4.0, 0.0);
        }
        let o = |a| DenseOptions {
            alignment: a,
            ..DenseOptions::default()
        };
        let s = score_dense(&e, false, &g, false, &o(DenseAlignment::None)).unwrap();
        assert!((s.ape_3d.rmse_m - 5.0).abs() < 1e-12);
        assert!((s.ape_2d.max_m - 5.0).abs() < 1e-12);
        assert!((s.armse_2d_m - 5.0 / 2f64.sqrt()).abs() < 1e-12);
        assert!((s.armse_3d_m - 5.0 / 3f64.sqrt()).abs() < 1e-12);
        for a in DenseAlignment::ALL.into_iter().skip(1) {
            let s = score_dense(&e, false, &g, false, &o(a)).unwrap();
            assert!(s.ape_3d.max_m < 1e-9, "{a:?}: {}", s.ape_3d.max_m);
        }
        // drift: a 20 m straight line, the estimate 1 % to the side
        let t = times(2001, 0.01, 0.0);
        let line = |k: f64| Trajectory {
            t: t.clone(),
            states: t
                .iter()
                .map(|&t| NavState {
                    p: Vector3::new(t, k * t, 0.0),
                    ..NavState::default()
                })
                .collect(),
        };
        let s = score_dense(
            &line(0.01),
            false,
            &line(0.0),
            false,
            &o(DenseAlignment::None),
        )
        .unwrap();
        let r = s.rpe.unwrap();
        // a segment ends at the first sample at least 10 m on (10.00 or 10.01 m: rounding)
        assert!((r.stats.median_m - 0.1).abs() < 1e-9, "{r:?}");
        assert!((r.stats.max_m - 0.1001).abs() < 1e-9, "{r:?}");
        assert!((r.drift_pct - 1.0).abs() < 1e-2);
        assert_eq!(r.stats.n, 1001);
        assert!((s.truth_path_length_m - 20.0).abs() < 1e-9);
    }

    /// Interpolation to the estimate's times: the truth at 100 Hz, the estimate at 30 Hz
    /// on a clock 0.4 s behind, recovered and scored near zero (a piecewise-linear truth
    /// is exact only at its samples: the interpolation error of this smooth track).
    #[test]
    fn offset_recovered_within_one_sample() {
        let g = track(&times(3000, 0.01, 100.0));
        let te = times(800, 1.0 / 30.0, 100.0 + 1.0);
        let mut e = track(&te);
        for t in &mut e.t {
            *t -= 0.4; // the estimate's clock reads 0.4 s less
        }
        let o = DenseOptions {
            time_offset: TimeOffset::Estimate { max_abs_s: 2.0 },
            ..DenseOptions::default()
        };
        let s = score_dense(&e, false, &g, false, &o).unwrap();
        assert!((s.time.offset_s - 0.4).abs() < 1.0 / 30.0, "{:?}", s.time);
        assert!((s.time.offset_s - 0.4).abs() < 1e-3, "{:?}", s.time);
        assert!(s.ape_3d.max_m < 1e-3, "{}", s.ape_3d.max_m);
        // the same clock assumed: the error is that of 0.4 s of motion
        let s0 = score_dense(&e, false, &g, false, &DenseOptions::default()).unwrap();
        assert!(s0.ape_3d.rmse_m > 0.05);
    }

    #[test]
    fn disjoint_clocks_are_an_error_unless_estimated() {
        let e = track(&times(500, 0.01, 0.0));
        let mut g = e.clone();
        for t in &mut g.t {
            *t += 1.7e9; // the truth on a Unix clock
        }
        let err = score_dense(&e, false, &g, false, &DenseOptions::default()).unwrap_err();
        assert!(err
            .to_string()
            .contains("falls within the truth's times (1700000000 to 1700000004.99 s)"));
        let o = DenseOptions {
            time_offset: TimeOffset::Estimate { max_abs_s: 0.5 },
            alignment: DenseAlignment::None,
            ..DenseOptions::default()
        };
        let s = score_dense(&e, false, &g, false, &o).unwrap();
        assert!((s.time.offset_s - 1.7e9).abs() < 1e-5, "{:?}", s.time);
    }

    /// A known transform (truth = scale R est + t) recovered by each alignment that can
    /// represent it, the errors then zero.
    #[test]
    fn each_alignment_recovers_its_transform() {
        let t = times(3000, 0.01, 0.0);
        let mut e = track(&t);
        for (k, s) in e.states.iter_mut().enumerate() {
            s.q = UnitQuaternion::from_euler_angles(0.01 * k as f64, 0.2, -0.3);
        }
        let yaw = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 2.1);
        let tilt = UnitQuaternion::from_euler_angles(0.4, -0.25, 2.1);
        let tr = Vector3::new(12.0, -3.5, 0.7);
        let cases = [
            (DenseAlignment::FirstPose, tilt, 1.0),
            (DenseAlignment::Se3, tilt, 1.0),
            (DenseAlignment::Sim3, tilt, 1.3),
            (DenseAlignment::Planar, yaw, 1.0),
            (DenseAlignment::Pyshoe, yaw, 1.0),
        ];
        for (a, r, scale) in cases {
            let mut g = e.clone();
            for s in &mut g.states {
                s.p = r * (s.p * scale) + tr;
                s.q = r * s.q;
            }
            let o = DenseOptions {
                alignment: a,
                ..DenseOptions::default()
            };
            let s = score_dense(&e, true, &g, true, &o).unwrap();
            let x = &s.transform;
            assert!(x.rotation().angle_to(&r) < 1e-9, "{a:?} {x:?}");
            assert!((x.translation_m - tr).norm() < 1e-8, "{a:?} {x:?}");
            assert!((x.scale - scale).abs() < 1e-12, "{a:?}");
            assert!(s.ape_3d.max_m < 1e-8, "{a:?}");
            assert!(
                (x.yaw_deg
                    - (r * Vector3::x())
                        .y
                        .atan2((r * Vector3::x()).x)
                        .to_degrees())
                .abs()
                    < 1e-9
            );
        }
    }

    /// The SE(3)/Sim(3) fit is core's: samples standing still (coinciding positions by
    /// the hundred) are accepted and the transform recovered; a track that is a line
    /// leaves the rotation undetermined and is refused with core's message.
    #[test]
    fn se3_accepts_standing_still_and_refuses_a_line() {
        let t = times(3000, 0.01, 0.0);
        let mut e = track(&t);
        let still = e.states[0].p;
        for s in &mut e.states[..500] {
            s.p = still;
        }
        let r = UnitQuaternion::from_euler_angles(0.4, -0.25, 2.1);
        let tr = Vector3::new(12.0, -3.5, 0.7);
        let mut g = e.clone();
        for s in &mut g.states {
            s.p = r * s.p + tr;
        }
        let o = DenseOptions {
            alignment: DenseAlignment::Se3,
            ..DenseOptions::default()
        };
        let s = score_dense(&e, false, &g, false, &o).unwrap();
        assert!(s.transform.rotation().angle_to(&r) < 1e-9);
        assert!((s.transform.translation_m - tr).norm() < 1e-8);
        assert!(s.ape_3d.max_m < 1e-8);
        for s in e.states.iter_mut().chain(g.states.iter_mut()) {
            s.p = Vector3::new(s.p.x, 0.0, 0.0);
        }
        for a in [DenseAlignment::Se3, DenseAlignment::Sim3] {
            let o = DenseOptions {
                alignment: a,
                ..DenseOptions::default()
            };
            assert_eq!(
                score_dense(&e, false, &g, false, &o)
                    .unwrap_err()
                    .to_string(),
                format!(
                    "alignment: {} alignment: source: points are collinear",
                    a.name()
                )
            );
        }
    }
}
