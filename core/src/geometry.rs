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
    /// Points closer than this count as one point when a set is judged degenerate \[m\].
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

/// Checks a point set \[m\] for the cases where a 3D rotation is not determined, in
/// time linear in the number of points: fewer than 3 points; the centred set's second
/// principal standard deviation at most `col_tol` \[m\] (all points within `col_tol` of
/// one line, or of one point). Such a set is reported as coincident points when it has
/// fewer than 3 distinct points (points within `dup_tol` \[m\] of each other count as
/// one; the message names the first coinciding pair, 1-based, smallest first index),
/// and as collinear otherwise. Coinciding points in a set that spreads in a plane are
/// accepted (a foot standing still, a point measured twice): they do not leave the
/// rotation undetermined. `what` names the set in the message.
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
    if ev[1].max(0.0).sqrt() > col_tol {
        return Ok(());
    }
    match coinciding_pair(points, dup_tol) {
        Some((i, j)) => Err(format!("{what}: points {} and {} coincide", i + 1, j + 1)),
        None => Err(format!("{what}: points are collinear")),
    }
}

/// For a set of points on one line: when it has at most 2 distinct points (within
/// `tol` \[m\] of the first point of a cluster), the first pair (0-based, smallest first
/// index) of coinciding points; `None` when a third distinct point exists. One pass.
fn coinciding_pair(points: &[Point3<f64>], tol: f64) -> Option<(usize, usize)> {
    let near = |a: usize, b: usize| (points[a] - points[b]).norm() <= tol;
    // first index and second member (if any) of each of at most two clusters
    let mut a = (0usize, None::<usize>);
    let mut b: Option<(usize, Option<usize>)> = None;
    for j in 1..points.len() {
        if near(a.0, j) {
            a.1 = a.1.or(Some(j));
        } else {
            match &mut b {
                None => b = Some((j, None)),
                Some(c) if near(c.0, j) => c.1 = c.1.or(Some(j)),
                Some(_) => return None,
            }
        }
    }
    match (a, b) {
        ((i, Some(j)), _) => Some((i, j)),
        (_, Some((i, Some(j)))) => Some((i, j)),
        // 3+ points in at most two clusters always has a pair
        _ => None,
    }
}

/// The closed-form part of Umeyama's fit: `dst ~ scale * rotation * (src - src_mean) +
/// dst_mean` in the least-squares sense (points \[m\]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct UmeyamaFit {
    /// The rotation matrix `R` (a proper rotation: the reflection is corrected).
    pub rotation_matrix: Matrix3<f64>,
    /// The same rotation as a unit quaternion.
    pub rotation: UnitQuaternion<f64>,
    /// Scale factor (1 for SE(3)).
    pub scale: f64,
    /// Centroid of the source points \[m\], source frame.
    pub src_mean: Vector3<f64>,
    /// Centroid of the destination points \[m\], destination frame.
    pub dst_mean: Vector3<f64>,
}

impl Umeyama {
    /// The fit of `src` onto `dst` (same length, corresponding order) \[m\] after the
    /// degeneracy checks of [`check_geometry`] on both sets; linear in the number of
    /// points. [`Umeyama::align`] composes it into a transform with residuals.
    pub fn fit(
        &self,
        src: &[Point3<f64>],
        dst: &[Point3<f64>],
    ) -> Result<UmeyamaFit, GeometryError> {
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
        Ok(UmeyamaFit {
            rotation_matrix: r,
            rotation: UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(r)),
            scale,
            src_mean: mu_s,
            dst_mean: mu_d,
        })
    }

    /// Aligns `src` onto `dst` (same length, corresponding order) \[m\].
    pub fn align(
        &self,
        src: &[Point3<f64>],
        dst: &[Point3<f64>],
    ) -> Result<Alignment, GeometryError> {
        let f = self.fit(src, dst)?;
        let (rot, scale) = (f.rotation, f.scale);
        let t = f.dst_mean - scale * f.rotation_matrix * f.src_mean;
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

    /// The linear-time degeneracy test: coincident sets, collinear sets (with and
    /// without repeated points) and a planar set with repeated points.
    #[test]
    fn degeneracy_test_names_the_cause() {
        let p = |v: &[[f64; 3]]| -> Vec<Point3<f64>> {
            v.iter().map(|a| Point3::new(a[0], a[1], a[2])).collect()
        };
        let check = |v: &[[f64; 3]]| check_geometry(&p(v), 1e-6, 1e-6, "set");
        // all points coincide: the first pair is named
        let same = [[1.0, 2.0, 3.0]; 5];
        assert_eq!(check(&same).unwrap_err(), "set: points 1 and 2 coincide");
        // within the tolerance counts as coinciding
        let near = [[0.0, 0.0, 0.0], [4e-7, 0.0, 0.0], [0.0, 3e-7, 0.0]];
        assert_eq!(check(&near).unwrap_err(), "set: points 1 and 2 coincide");
        // two distinct points, repeated: the first coinciding pair (smallest first index)
        let two = [[0.0; 3], [1.0, 0.0, 0.0], [0.0; 3], [1.0, 0.0, 0.0]];
        assert_eq!(check(&two).unwrap_err(), "set: points 1 and 3 coincide");
        let two = [[0.0; 3], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]];
        assert_eq!(check(&two).unwrap_err(), "set: points 2 and 3 coincide");
        // three distinct points on a line, with or without repeats: collinear
        let line = [[0.0; 3], [1.0, 1.0, 1.0], [1.0, 1.0, 1.0], [2.0, 2.0, 2.0]];
        assert_eq!(check(&line).unwrap_err(), "set: points are collinear");
        let off = [[0.0; 3], [1.0, 0.0, 5e-7], [2.0, 0.0, 0.0]];
        assert_eq!(check(&off).unwrap_err(), "set: points are collinear");
        // a set spreading in a plane is accepted, repeated points included
        let plane = [[0.0; 3], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]];
        assert_eq!(check(&plane), Ok(()));
        let off = [[0.0; 3], [1.0, 0.0, 1e-5], [2.0, 0.0, 0.0]];
        assert_eq!(check(&off), Ok(()));
        assert_eq!(
            check(&same[..2]).unwrap_err(),
            "set: 2 point(s), at least 3 needed"
        );
        // a fit over a set with repeated points is the fit over its distinct points
        // weighted by multiplicity: an exact motion is recovered
        let src = p(&plane);
        let rot = UnitQuaternion::from_euler_angles(0.1, 0.2, 0.3);
        let dst: Vec<_> = src.iter().map(|q| Point3::from(rot * q.coords)).collect();
        let a = Umeyama::default().align(&src, &dst).unwrap();
        assert!(a.transform.rotation.angle_to(&rot) < 1e-12);
        assert!(a.rms_m() < 1e-12);
    }

    /// In the plane, collinear points determine the yaw (a 3D fit refuses them); only
    /// points that do not spread in xy are an error.
    #[test]
    fn planar_fit_of_collinear_points() {
        let src: Vec<Vector3<f64>> = (0..5).map(|i| Vector3::new(i as f64, 0.0, 0.0)).collect();
        let yaw = 0.7;
        let dst: Vec<_> = src
            .iter()
            .map(|p| {
                let q = Rotation2::new(yaw) * p.xy() + Vector2::new(3.0, -1.0);
                Vector3::new(q.x, q.y, 0.0)
            })
            .collect();
        let fit = umeyama_planar(&src, &dst).unwrap();
        assert!((fit.yaw_rad - yaw).abs() < 1e-12);
        assert!((fit.translation_m - Vector2::new(3.0, -1.0)).norm() < 1e-12);
        // points stacked vertically do not spread in xy
        let column: Vec<Vector3<f64>> = (0..4).map(|i| Vector3::new(1.0, 1.0, i as f64)).collect();
        assert_eq!(
            umeyama_planar(&column, &column).unwrap_err().to_string(),
            "the points do not spread (no unique rotation)"
        );
    }

    #[test]
    fn wrap_angle_is_in_minus_pi_pi() {
        assert_eq!(wrap_angle(0.5), 0.5);
        assert!((wrap_angle(3.0 * std::f64::consts::PI) - std::f64::consts::PI).abs() < 1e-12);
        assert!((wrap_angle(-0.5 - std::f64::consts::TAU) + 0.5).abs() < 1e-12);
    }
}
