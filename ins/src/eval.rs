//! Evaluation against motion capture: pyshoe's heading alignment and error ("ARMSE"),
//! the usual RMSE, and a 2D Umeyama alignment as a labelled alternative.
//!
//! All functions take positions \[m\] as `&[Vector3<f64>]`, estimate and truth one per
//! sample. Truth rows that are NaN (capture dropouts) are skipped everywhere: they
//! contribute to no mean and are never chosen as an alignment origin or sample.

use crate::detect::{Detector, Threshold};
use crate::ekf::InsError;
#[cfg(feature = "io")]
use crate::ekf::{self, EkfConfig};
use footmark_core::geometry::{umeyama_planar, GeometryError, PlanarTransform};
#[cfg(feature = "io")]
use footmark_io::PyshoeTrial;
use nalgebra::{Rotation2, Vector3};

/// Errors of the evaluation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EvalError {
    /// Estimate and truth of different lengths.
    #[error("estimate has {estimate} positions but truth has {truth}")]
    Length {
        /// Positions of the estimate.
        estimate: usize,
        /// Positions of the truth.
        truth: usize,
    },
    /// A truth track of dropouts only.
    #[error("no truth position is finite (every row is a dropout)")]
    NoTruth,
    /// A pyshoe trial without a truth field `gt` at all.
    #[error("trial has no truth field 'gt' (a pyshoe-vicon trial stores gt, N x 3 [m])")]
    MissingTruth,
    /// A pyshoe trial without the requested `zv_*` field.
    #[error("trial has no zero-velocity field '{0}'")]
    MissingZv(String),
    /// A pyshoe trial without the requested `G_*_opt` field.
    #[error("trial has no threshold field '{0}'")]
    MissingGamma(String),
    /// The detector failed.
    #[error(transparent)]
    Detect(#[from] crate::detect::DetectError),
    /// The filter failed.
    #[error(transparent)]
    Ins(#[from] InsError),
    /// The 2D Umeyama fit failed.
    #[error("2D Umeyama alignment: {0}")]
    Geometry(#[from] GeometryError),
}

fn finite(p: &Vector3<f64>) -> bool {
    p.iter().all(|x| x.is_finite())
}

fn check(est: &[Vector3<f64>], truth: &[Vector3<f64>]) -> Result<(), EvalError> {
    if est.len() != truth.len() {
        return Err(EvalError::Length {
            estimate: est.len(),
            truth: truth.len(),
        });
    }
    if !truth.iter().any(finite) {
        return Err(EvalError::NoTruth);
    }
    Ok(())
}

/// The result of [`pyshoe_align`].
#[derive(Debug, Clone, PartialEq)]
pub struct Aligned {
    /// The estimate, translated to start at the origin and rotated about z \[m\].
    pub estimate: Vec<Vector3<f64>>,
    /// The truth, translated to start at the origin \[m\] (NaN rows kept).
    pub truth: Vec<Vector3<f64>>,
    /// The sample whose xy displacement defined the rotation.
    pub align_index: usize,
    /// The rotation about z applied to the estimate \[rad\].
    pub angle_rad: f64,
}

/// pyshoe's alignment (`align_plots`), exactly: translate estimate and truth to start at
/// the origin; take pyshoe's index `k`: with `d[i]` the xy displacement of sample `i+1`,
/// `k` is the first `i` with `d[i] >= 0.8` m (pyshoe's off-by-one kept: sample `k` is the
/// one *before* the first to reach 0.8 m), or 300 when none does; rotate the estimate's
/// xy track about the origin by the signed angle from its xy position at `k` to the
/// truth's at `k` (0 when their cross product vanishes). z is left alone.
///
/// Dropouts: the origin is the first sample with finite truth; when the truth at `k` is
/// NaN, the next sample with finite truth is used; `k` is clamped to the last sample.
pub fn pyshoe_align(est: &[Vector3<f64>], truth: &[Vector3<f64>]) -> Result<Aligned, EvalError> {
    check(est, truth)?;
    let n = est.len();
    let i0 = truth.iter().position(finite).ok_or(EvalError::NoTruth)?;
    let (e0, t0) = (est[i0], truth[i0]);
    let estimate: Vec<_> = est.iter().map(|p| p - e0).collect();
    let truth: Vec<_> = truth.iter().map(|p| p - t0).collect();
    let first = (i0 + 1..n).find(|&j| estimate[j].xy().norm() >= 0.8);
    let mut k = match first {
        Some(j) => j - 1,
        None => 300,
    }
    .min(n - 1);
    if !finite(&truth[k]) {
        k = (k..n)
            .chain((0..k).rev())
            .find(|&j| finite(&truth[j]))
            .ok_or(EvalError::NoTruth)?;
    }
    let (v1, v2) = (estimate[k].xy(), truth[k].xy());
    let cross = v1.x * v2.y - v1.y * v2.x;
    let cos = (v1.dot(&v2) / (v1.norm() * v2.norm())).clamp(-1.0, 1.0);
    let angle = if cross == 0.0 || !cos.is_finite() {
        0.0
    } else {
        cross.signum() * cos.acos()
    };
    let rot = Rotation2::new(angle);
    let estimate = estimate
        .iter()
        .map(|p| {
            let xy = rot * p.xy();
            Vector3::new(xy.x, xy.y, p.z)
        })
        .collect();
    Ok(Aligned {
        estimate,
        truth,
        align_index: k,
        angle_rad: angle,
    })
}

/// Number of axes compared.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Dims {
    /// x, y.
    Two,
    /// x, y, z.
    Three,
}

impl Dims {
    fn sq(self, e: &Vector3<f64>) -> f64 {
        match self {
            Dims::Two => e.x * e.x + e.y * e.y,
            Dims::Three => e.norm_squared(),
        }
    }
    fn d(self) -> f64 {
        match self {
            Dims::Two => 2.0,
            Dims::Three => 3.0,
        }
    }
}

/// pyshoe's error ("ARMSE", `compute_error`) \[m\]: the mean over samples of
/// `sqrt(mean over the d axes of the squared error)`, i.e. the mean Euclidean error
/// divided by `sqrt(d)`. Unrounded (pyshoe rounds to 3 decimals). Not the usual RMSE.
pub fn armse(est: &[Vector3<f64>], truth: &[Vector3<f64>], dims: Dims) -> Result<f64, EvalError> {
    check(est, truth)?;
    let (mut s, mut n) = (0.0, 0usize);
    for (e, t) in est.iter().zip(truth).filter(|(_, t)| finite(t)) {
        s += (dims.sq(&(e - t)) / dims.d()).sqrt();
        n += 1;
    }
    Ok(s / n as f64)
}

/// The usual root-mean-square position error \[m\]: `sqrt(mean over samples of |e|^2)`,
/// `|e|` the 2D (xy) or 3D Euclidean error.
pub fn rmse(est: &[Vector3<f64>], truth: &[Vector3<f64>], dims: Dims) -> Result<f64, EvalError> {
    check(est, truth)?;
    let (mut s, mut n) = (0.0, 0usize);
    for (e, t) in est.iter().zip(truth).filter(|(_, t)| finite(t)) {
        s += dims.sq(&(e - t));
        n += 1;
    }
    Ok((s / n as f64).sqrt())
}

/// The least-squares rotation about z and xy translation (Umeyama 1991, no scale) taking
/// the estimate onto the truth \[m\], over samples with finite truth
/// ([`footmark_core::geometry::umeyama_planar`]).
pub fn umeyama_2d(
    est: &[Vector3<f64>],
    truth: &[Vector3<f64>],
) -> Result<PlanarTransform, EvalError> {
    check(est, truth)?;
    let (e, t): (Vec<Vector3<f64>>, Vec<Vector3<f64>>) = est
        .iter()
        .zip(truth)
        .filter(|(_, t)| finite(t))
        .map(|(e, t)| (*e, *t))
        .unzip();
    Ok(umeyama_planar(&e, &t)?)
}

/// Errors of one trial \[m\], all after pyshoe's alignment except `rmse_2d_umeyama`.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct TrialErrors {
    /// pyshoe's ARMSE \[m\] in the horizontal plane (mean over samples of the 2D error).
    pub armse_2d: f64,
    /// pyshoe's ARMSE \[m\] in 3D.
    pub armse_3d: f64,
    /// Root mean square 2D error \[m\].
    pub rmse_2d: f64,
    /// Root mean square 3D error \[m\].
    pub rmse_3d: f64,
    /// 2D RMSE after a 2D Umeyama alignment instead (labelled alternative).
    pub rmse_2d_umeyama: f64,
}

/// The estimate's frame as pyshoe reports it: pyshoe navigates z-down and flips only z
/// on output, so its (x, y, z) is (x, -y, z) of footmark's z-up frame. The vicon truth
/// is expressed in that frame, so evaluation maps footmark's estimate into it first.
pub fn to_pyshoe_output_frame(p: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
    p.iter().map(|p| Vector3::new(p.x, -p.y, p.z)).collect()
}

/// Scores an estimate (footmark's z-up frame) against the truth (pyshoe's output frame).
pub fn score(est: &[Vector3<f64>], truth: &[Vector3<f64>]) -> Result<TrialErrors, EvalError> {
    let est = to_pyshoe_output_frame(est);
    let a = pyshoe_align(&est, truth)?;
    let u = umeyama_2d(&est, truth)?;
    Ok(TrialErrors {
        armse_2d: armse(&a.estimate, &a.truth, Dims::Two)?,
        armse_3d: armse(&a.estimate, &a.truth, Dims::Three)?,
        rmse_2d: rmse(&a.estimate, &a.truth, Dims::Two)?,
        rmse_3d: rmse(&a.estimate, &a.truth, Dims::Three)?,
        rmse_2d_umeyama: rmse(&u.apply_all(&est), truth, Dims::Two)?,
    })
}

/// Where the zero-velocity flags of a trial come from.
#[derive(Debug, Clone, PartialEq)]
pub enum ZvSource {
    /// A stored field of the trial (e.g. `zv_shoe_opt`).
    Stored(String),
    /// A detector run on the trial's IMU data with a threshold.
    Detector(Detector, Threshold),
    /// Flags computed elsewhere (the learned detector), one per sample.
    Flags(Vec<bool>),
}

#[cfg(feature = "io")]
/// Runs the EKF on one trial with flags from `zv` and scores it against the trial's truth.
pub fn evaluate_trial(
    trial: &PyshoeTrial,
    zv: &ZvSource,
    cfg: &EkfConfig,
) -> Result<TrialErrors, EvalError> {
    evaluate_trial_with(trial, zv, cfg, ekf::Smoother::None)
}

#[cfg(feature = "io")]
/// [`evaluate_trial`] with the forward filter's or the RTS smoother's estimate.
pub fn evaluate_trial_with(
    trial: &PyshoeTrial,
    zv: &ZvSource,
    cfg: &EkfConfig,
    smoother: ekf::Smoother,
) -> Result<TrialErrors, EvalError> {
    evaluate_trial_aligned(trial, zv, cfg, smoother).map(|(e, _)| e)
}

#[cfg(feature = "io")]
/// [`evaluate_trial_with`], also returning the estimate and truth after pyshoe's
/// alignment (pyshoe's output frame, as [`score`] aligns them; the ARMSE is computed
/// from them).
pub fn evaluate_trial_aligned(
    trial: &PyshoeTrial,
    zv: &ZvSource,
    cfg: &EkfConfig,
    smoother: ekf::Smoother,
) -> Result<(TrialErrors, Aligned), EvalError> {
    evaluate_flags_aligned(trial, &trial_flags(trial, zv)?, cfg, smoother)
}

#[cfg(feature = "io")]
/// The zero-velocity flags of `trial` from `zv` (one per sample).
pub fn trial_flags(trial: &PyshoeTrial, zv: &ZvSource) -> Result<Vec<bool>, EvalError> {
    Ok(match zv {
        ZvSource::Stored(name) => trial
            .zv
            .get(name)
            .cloned()
            .ok_or_else(|| EvalError::MissingZv(name.clone()))?,
        ZvSource::Detector(d, gamma) => d.detect(&trial.log, gamma)?.zv,
        ZvSource::Flags(f) => f.clone(),
    })
}

#[cfg(feature = "io")]
/// [`evaluate_trial_aligned`] with the flags given (one per sample, [`trial_flags`]).
pub fn evaluate_flags_aligned(
    trial: &PyshoeTrial,
    flags: &[bool],
    cfg: &EkfConfig,
    smoother: ekf::Smoother,
) -> Result<(TrialErrors, Aligned), EvalError> {
    let truth = trial.log.truth().ok_or(EvalError::MissingTruth)?;
    let traj = ekf::smoother::run_with(&trial.log, flags, cfg, smoother)?;
    let est = traj.positions();
    let errors = score(&est, truth)?;
    let aligned = pyshoe_align(&to_pyshoe_output_frame(&est), truth)?;
    Ok((errors, aligned))
}

#[cfg(feature = "io")]
/// The stored threshold `G_<detector>_opt` of a trial.
pub fn stored_gamma(trial: &PyshoeTrial, d: &Detector) -> Result<f64, EvalError> {
    let name = format!("G_{}_opt", d.kind().name());
    trial
        .gammas
        .get(&name)
        .copied()
        .ok_or(EvalError::MissingGamma(name))
}
