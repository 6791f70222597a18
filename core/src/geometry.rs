//! Geometry: the one Umeyama fit of the suite (SE(3), Sim(3) and planar) and the one
//! planar transform type.
//!
//! S. Umeyama, "Least-squares estimation of transformation parameters between two point
//! patterns", IEEE TPAMI 13(4), 1991. Units: metres for points and translations, radians
//! for angles; the planar variant works in the xy plane of a z-up frame and leaves z alone.

use nalgebra::{
    Isometry3, Matrix3, Point3, Rotation2, Rotation3, Translation3, UnitQuaternion, Vector2,
    Vector3,
};

/// Why a fit has no unique answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GeometryError {
    /// The two point sets differ in length.
    #[error("{src} source points but {dst} destination points")]
    Length {
        /// Number of source points.
        src: usize,
        /// Number of destination points.
        dst: usize,
    },
    /// A point set is degenerate (too few, duplicate or collinear points, or no spread);
    /// the text says which set and why.
    #[error("{0}")]
    Degenerate(String),
}

/// The 3D fit: finds `dst ~ scale * R * src + t` (Umeyama 1991).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Umeyama {
    /// Estimate a scale too (Sim(3)); otherwise the scale is 1 (SE(3)).
    pub with_scale: bool,
    /// Points closer than this are duplicates \[m\].
    pub duplicate_tol_m: f64,
    /// Point sets whose second principal extent is below this are collinear \[m\].
    pub collinear_tol_m: f64,
}

impl Default for Umeyama {
    /// SE(3) (no scale), tolerances 1e-6 m.
    fn default() -> Self {
        Umeyama {
            with_scale: false,
            duplicate_tol_m: 1e-6,
            collinear_tol_m: 1e-6,
        }
    }
}

/// Result of a 3D alignment.
#[derive(Debug, Clone, PartialEq)]
pub struct Alignment {
    /// Rigid part: maps `src` coordinates into the `dst` frame (after scaling) \[m\].
    pub transform: Isometry3<f64>,
    /// Scale factor (1 for SE(3)).
    pub scale: f64,
    /// Per point, `dst - (scale * R * src + t)` \[m\], dst frame.
    pub residuals: Vec<Vector3<f64>>,
}

impl Alignment {
    /// Root-mean-square residual norm \[m\].
    pub fn rms_m(&self) -> f64 {
        let n = self.residuals.len().max(1) as f64;
        (self.residuals.iter().map(|r| r.norm_squared()).sum::<f64>() / n).sqrt()
    }

    /// Applies the alignment to a point \[m\].
    pub fn apply(&self, p: &Point3<f64>) -> Point3<f64> {
        Point3::from(
            self.transform.rotation * (p.coords * self.scale) + self.transform.translation.vector,
        )
    }
}

/// Checks a point set \[m\] for the degenerate cases: fewer than 3 points, duplicates
/// (closer than `dup_tol` \[m\]), collinear points (second principal standard deviation at
/// most `col_tol` \[m\]). `what` names the set in the message.
pub fn check_geometry(
    points: &[Point3<f64>],
    dup_tol: f64,
    col_tol: f64,
    what: &str,
) -> Result<(), String> {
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
    /// Aligns `src` onto `dst` (same length, corresponding order) \[m\].
    pub fn align(
        &self,
        src: &[Point3<f64>],
        dst: &[Point3<f64>],
    ) -> Result<Alignment, GeometryError> {
        if src.len() != dst.len() {
            return Err(GeometryError::Length {
                src: src.len(),
                dst: dst.len(),
            });
        }
        check_geometry(src, self.duplicate_tol_m, self.collinear_tol_m, "source")
            .map_err(GeometryError::Degenerate)?;
        check_geometry(
            dst,
            self.duplicate_tol_m,
            self.collinear_tol_m,
            "destination",
        )
        .map_err(GeometryError::Degenerate)?;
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
            return Err(GeometryError::Degenerate(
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

/// A planar rigid transform of a z-up frame: `q.xy = R(yaw_rad) p.xy + translation_m`,
/// z unchanged.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PlanarTransform {
    /// Rotation about z \[rad\], counter-clockwise positive (z-up).
    pub yaw_rad: f64,
    /// Translation \[m\] in the xy plane.
    pub translation_m: Vector2<f64>,
}

impl PlanarTransform {
    /// Applies the transform to a position \[m\].
    pub fn apply(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let q = Rotation2::new(self.yaw_rad) * p.xy() + self.translation_m;
        Vector3::new(q.x, q.y, p.z)
    }

    /// Applies the transform to every position \[m\].
    pub fn apply_all(&self, p: &[Vector3<f64>]) -> Vec<Vector3<f64>> {
        p.iter().map(|p| self.apply(p)).collect()
    }
}

/// The planar Umeyama fit (no scale): the rotation about z and the xy translation that
/// take `src` onto `dst` (same length, corresponding order, positions \[m\]) in the
/// least-squares sense; z is ignored. The optimal yaw is
/// `atan2(sum a_i x b_i, sum a_i . b_i)` over the centred xy points `a_i` (src) and
/// `b_i` (dst). An error when the lengths differ, the sets are empty, or the centred
/// points do not spread (both sums zero: no unique yaw).
pub fn umeyama_planar(
    src: &[Vector3<f64>],
    dst: &[Vector3<f64>],
) -> Result<PlanarTransform, GeometryError> {
    if src.len() != dst.len() {
        return Err(GeometryError::Length {
            src: src.len(),
            dst: dst.len(),
        });
    }
    if src.is_empty() {
        return Err(GeometryError::Degenerate("no points to align".into()));
    }
    let n = src.len() as f64;
    let cs = src.iter().map(|p| p.xy()).sum::<Vector2<f64>>() / n;
    let cd = dst.iter().map(|p| p.xy()).sum::<Vector2<f64>>() / n;
    // maximise sum (R a_i) . b_i: yaw = atan2(sum a x b, sum a . b)
    let (mut s_cross, mut s_dot) = (0.0, 0.0);
    for (p, q) in src.iter().zip(dst) {
        let a = p.xy() - cs;
        let b = q.xy() - cd;
        s_cross += a.x * b.y - a.y * b.x;
        s_dot += a.dot(&b);
    }
    if s_cross == 0.0 && s_dot == 0.0 {
        return Err(GeometryError::Degenerate(
            "the points do not spread (no unique rotation)".into(),
        ));
    }
    let yaw = s_cross.atan2(s_dot);
    Ok(PlanarTransform {
        yaw_rad: yaw,
        translation_m: cd - Rotation2::new(yaw) * cs,
    })
}

/// An angle \[rad\] wrapped into `(-pi, pi]`.
pub fn wrap_angle(a: f64) -> f64 {
    let t = std::f64::consts::TAU;
    let r = a.rem_euclid(t);
    if r > std::f64::consts::PI {
        r - t
    } else {
        r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn points() -> Vec<Vector3<f64>> {
        (0..9)
            .map(|i| {
                let i = i as f64;
                Vector3::new(3.0 * i.cos() + i, 2.0 * (1.7 * i).sin(), 0.3 * i)
            })
            .collect()
    }

    /// A known planar motion is recovered exactly; z is left alone.
    #[test]
    fn planar_recovers_a_rigid_motion() {
        let truth = PlanarTransform {
            yaw_rad: 1.234,
            translation_m: Vector2::new(-3.0, 7.5),
        };
        let src = points();
        let dst = truth.apply_all(&src);
        let fit = umeyama_planar(&src, &dst).unwrap();
        assert!((fit.yaw_rad - truth.yaw_rad).abs() < 1e-12, "{fit:?}");
        assert!((fit.translation_m - truth.translation_m).norm() < 1e-12);
        for (p, q) in fit.apply_all(&src).iter().zip(&src) {
            assert_eq!(p.z, q.z);
        }
    }

    /// Least squares: a brute-force search over yaw (with the centroid-matching
    /// translation) finds no smaller sum of squares.
    #[test]
    fn planar_is_least_squares() {
        let src = points();
        let dst: Vec<_> = src
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let q = Rotation2::new(0.3) * p.xy()
                    + Vector2::new((i as f64 * 1.7).sin(), (i as f64 * 0.9).cos());
                Vector3::new(q.x, q.y, 0.0)
            })
            .collect();
        let fit = umeyama_planar(&src, &dst).unwrap();
        let n = src.len() as f64;
        let cs = src.iter().map(|p| p.xy()).sum::<Vector2<f64>>() / n;
        let cd = dst.iter().map(|p| p.xy()).sum::<Vector2<f64>>() / n;
        let sse = |yaw: f64| {
            let t = PlanarTransform {
                yaw_rad: yaw,
                translation_m: cd - Rotation2::new(yaw) * cs,
            };
            src.iter()
                .zip(&dst)
                .map(|(p, q)| (t.apply(p).xy() - q.xy()).norm_squared())
                .sum::<f64>()
        };
        let best = sse(fit.yaw_rad);
        for i in 0..3600 {
            let y = -std::f64::consts::PI + i as f64 * std::f64::consts::TAU / 3600.0;
            assert!(sse(y) >= best - 1e-9);
        }
    }

    #[test]
    fn planar_degenerate_inputs_are_errors() {
        let p = vec![Vector3::new(1.0, 2.0, 0.0); 4];
        assert_eq!(
            umeyama_planar(&p, &p).unwrap_err().to_string(),
            "the points do not spread (no unique rotation)"
        );
        assert_eq!(
            umeyama_planar(&p[..2], &p).unwrap_err(),
            GeometryError::Length { src: 2, dst: 4 }
        );
        assert!(umeyama_planar(&[], &[]).is_err());
    }

    /// SE(3) and Sim(3) recover a known similarity exactly.
    #[test]
    fn spatial_recovers_se3_and_sim3() {
        let src: Vec<Point3<f64>> = points().into_iter().map(Point3::from).collect();
        let rot = UnitQuaternion::from_euler_angles(0.2, -0.4, 1.1);
        let t = Vector3::new(1.0, -2.0, 0.5);
        for (with_scale, scale) in [(false, 1.0), (true, 2.5)] {
            let dst: Vec<_> = src
                .iter()
                .map(|p| Point3::from(rot * (p.coords * scale) + t))
                .collect();
            let u = Umeyama {
                with_scale,
                ..Umeyama::default()
            };
            let a = u.align(&src, &dst).unwrap();
            assert!((a.scale - scale).abs() < 1e-12);
            assert!(a.transform.rotation.angle_to(&rot) < 1e-12);
            assert!((a.transform.translation.vector - t).norm() < 1e-12);
            assert!(a.rms_m() < 1e-12);
            assert!((a.apply(&src[3]) - dst[3]).norm() < 1e-12);
        }
    }

    #[test]
    fn spatial_degenerate_inputs_are_errors() {
        let line: Vec<Point3<f64>> = (0..4).map(|i| Point3::new(i as f64, 0.0, 0.0)).collect();
        let e = Umeyama::default().align(&line, &line).unwrap_err();
        assert_eq!(e.to_string(), "source: points are collinear");
        let e = Umeyama::default().align(&line[..3], &line).unwrap_err();
        assert_eq!(e.to_string(), "3 source points but 4 destination points");
    }

    #[test]
    fn wrap_angle_is_in_minus_pi_pi() {
        assert_eq!(wrap_angle(0.5), 0.5);
        assert!((wrap_angle(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
        assert!((wrap_angle(-0.5 - std::f64::consts::TAU) + 0.5).abs() < 1e-12);
    }
}
