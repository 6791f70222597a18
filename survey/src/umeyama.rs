//! Umeyama's closed-form least-squares alignment of two point sets (SE(3) or Sim(3)).
//!
//! S. Umeyama, "Least-squares estimation of transformation parameters between two point
//! patterns", IEEE TPAMI 13(4), 1991.

use crate::error::{Result, SurveyError};
use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// The alignment method: finds `dst ~ scale * R * src + t`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Umeyama {
    /// Estimate a scale too (Sim(3)); otherwise the scale is 1 (SE(3)).
    pub with_scale: bool,
    /// Points closer than this are duplicates [m].
    pub duplicate_tol_m: f64,
    /// Point sets whose second principal extent is below this are collinear [m].
    pub collinear_tol_m: f64,
}

impl Default for Umeyama {
    fn default() -> Self {
        Umeyama {
            with_scale: false,
            duplicate_tol_m: 1e-6,
            collinear_tol_m: 1e-6,
        }
    }
}

/// Result of an alignment.
#[derive(Debug, Clone, PartialEq)]
pub struct Alignment {
    /// Rigid part: maps `src` coordinates into the `dst` frame (after scaling) [m].
    pub transform: Isometry3<f64>,
    /// Scale factor (1 for SE(3)).
    pub scale: f64,
    /// Per point, `dst - (scale * R * src + t)` [m], dst frame.
    pub residuals: Vec<Vector3<f64>>,
}

impl Alignment {
    /// Root-mean-square residual norm [m].
    pub fn rms_m(&self) -> f64 {
        let n = self.residuals.len().max(1) as f64;
        (self.residuals.iter().map(|r| r.norm_squared()).sum::<f64>() / n).sqrt()
    }

    /// Applies the alignment to a point [m].
    pub fn apply(&self, p: &Point3<f64>) -> Point3<f64> {
        Point3::from(
            self.transform.rotation * (p.coords * self.scale) + self.transform.translation.vector,
        )
    }
}

/// Checks a point set for the degenerate cases: fewer than 3 points, duplicates,
/// collinear points. `what` names the set in the message.
pub fn check_geometry(
    points: &[Point3<f64>],
    dup_tol: f64,
    col_tol: f64,
    what: &str,
) -> std::result::Result<(), String> {
    if points.len() < 3 {
        return Err(format!(
            "{what}: {} point(s), at least 3 needed",
            points.len()
        ));
    }
    for i in 0..points.len() {
        for j in i + 1..points.len() {
            if (points[i] - points[j]).norm() <= dup_tol {
                return Err(format!("{what}: points {} and {} coincide", i + 1, j + 1));
            }
        }
    }
    let n = points.len() as f64;
    let mean = points.iter().map(|p| p.coords).sum::<Vector3<f64>>() / n;
    let cov = points
        .iter()
        .map(|p| (p.coords - mean) * (p.coords - mean).transpose())
        .sum::<Matrix3<f64>>()
        / n;
    let mut ev: Vec<f64> = cov.symmetric_eigenvalues().iter().copied().collect();
    ev.sort_by(|a, b| b.total_cmp(a));
    // Second principal standard deviation: zero when all points lie on one line.
    if ev[1].max(0.0).sqrt() <= col_tol {
        return Err(format!("{what}: points are collinear"));
    }
    Ok(())
}

impl Umeyama {
    /// Aligns `src` onto `dst` (same length, corresponding order).
    pub fn align(&self, src: &[Point3<f64>], dst: &[Point3<f64>]) -> Result<Alignment> {
        if src.len() != dst.len() {
            return Err(SurveyError::DegeneratePoints(format!(
                "{} source points but {} destination points",
                src.len(),
                dst.len()
            )));
        }
        check_geometry(src, self.duplicate_tol_m, self.collinear_tol_m, "source")
            .map_err(SurveyError::DegeneratePoints)?;
        check_geometry(
            dst,
            self.duplicate_tol_m,
            self.collinear_tol_m,
            "destination",
        )
        .map_err(SurveyError::DegeneratePoints)?;
        let n = src.len() as f64;
        let mu_s = src.iter().map(|p| p.coords).sum::<Vector3<f64>>() / n;
        let mu_d = dst.iter().map(|p| p.coords).sum::<Vector3<f64>>() / n;
        let var_s = src
            .iter()
            .map(|p| (p.coords - mu_s).norm_squared())
            .sum::<f64>()
            / n;
        let sigma = src
            .iter()
            .zip(dst)
            .map(|(s, d)| (d.coords - mu_d) * (s.coords - mu_s).transpose())
            .sum::<Matrix3<f64>>()
            / n;
        let svd = sigma.svd(true, true);
        let (Some(u), Some(v_t)) = (svd.u, svd.v_t) else {
            return Err(SurveyError::DegeneratePoints(
                "SVD of the cross-covariance failed".to_string(),
            ));
        };
        let mut s = Matrix3::identity();
        if u.determinant() * v_t.determinant() < 0.0 {
            s[(2, 2)] = -1.0;
        }
        let r = u * s * v_t;
        let scale = if self.with_scale {
            (svd.singular_values[0] * s[(0, 0)]
                + svd.singular_values[1] * s[(1, 1)]
                + svd.singular_values[2] * s[(2, 2)])
                / var_s
        } else {
            1.0
        };
        let t = mu_d - scale * r * mu_s;
        let rot = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r));
        let transform = Isometry3::from_parts(Translation3::from(t), rot);
        let residuals = src
            .iter()
            .zip(dst)
            .map(|(p, d)| d.coords - (rot * (p.coords * scale) + t))
            .collect();
        Ok(Alignment {
            transform,
            scale,
            residuals,
        })
    }
}
