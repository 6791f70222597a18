//! Camera pose from tag corners: per marker with OpenCV's `solvePnP(SOLVEPNP_IPPE_SQUARE)`,
//! and for several mapped markers a joint refinement (`SOLVEPNP_ITERATIVE`, Levenberg-
//! Marquardt from the best single-marker pose) over all corners in the navigation frame.
//!
//! Frames: camera = OpenCV's (x right, y down, z forward); marker = footmark-survey's
//! (origin at the bottom-left corner of the black square, x right, y up, z out of the
//! tag); navigation = the marker map's frame (z up). Metres.

use crate::camera::CameraIntrinsics;
use crate::detect::TagDetection;
use crate::error::{cv, Result, TagsError};
use nalgebra::{Isometry3, Point2, Point3, Translation3, UnitQuaternion, Vector3};
use opencv::calib3d;
use opencv::core::{Mat, MatTraitConst, Point2d, Point3d, Vector};

/// The corners of the black square in the marker frame \[m\], in the detector's order
/// (bottom-left, bottom-right, top-right, top-left).
pub fn marker_corners(size_m: f64) -> [Point3<f64>; 4] {
    [
        Point3::new(0.0, 0.0, 0.0),
        Point3::new(size_m, 0.0, 0.0),
        Point3::new(size_m, size_m, 0.0),
        Point3::new(0.0, size_m, 0.0),
    ]
}

/// Pose of one marker in the camera.
#[derive(Debug, Clone, PartialEq)]
pub struct MarkerPose {
    /// Tag id.
    pub id: u32,
    /// Marker frame -> camera frame (`p_cam = t_cam_marker * p_marker`) \[m\].
    pub t_cam_marker: Isometry3<f64>,
    /// RMS reprojection error of the four corners \[px\].
    pub reprojection_rms_px: f64,
}

/// Pose estimation: one value (tag size) with one call per use.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseEstimator {
    /// Edge of the black square \[m\].
    pub size_m: f64,
}

fn to_cv_mat(intr: &CameraIntrinsics) -> Result<(Mat, Mat)> {
    let k = cv(
        Mat::from_slice_2d(&[
            [intr.fx, 0.0, intr.cx],
            [0.0, intr.fy, intr.cy],
            [0.0, 0.0, 1.0],
        ]),
        "camera matrix",
    )?;
    let coeffs: Vec<f64> = if intr.distortion.is_empty() {
        vec![0.0; 4]
    } else {
        intr.distortion.clone()
    };
    let rows: Vec<[f64; 1]> = coeffs.iter().map(|c| [*c]).collect();
    let d = cv(Mat::from_slice_2d(&rows), "distortion")?;
    Ok((k, d))
}

fn iso_from_rt(rvec: &Mat, tvec: &Mat) -> Result<Isometry3<f64>> {
    let g = |m: &Mat, i: i32| -> Result<f64> { cv(m.at::<f64>(i).copied(), "reading pose") };
    let r = Vector3::new(g(rvec, 0)?, g(rvec, 1)?, g(rvec, 2)?);
    let t = Vector3::new(g(tvec, 0)?, g(tvec, 1)?, g(tvec, 2)?);
    if !(r.iter().chain(t.iter()).all(|v| v.is_finite())) {
        return Err(TagsError::PoseFailed {
            frame: String::new(),
            reason: "solver returned a non-finite pose".into(),
        });
    }
    Ok(Isometry3::from_parts(
        Translation3::from(t),
        UnitQuaternion::from_scaled_axis(r),
    ))
}

fn rt_from_iso(t: &Isometry3<f64>) -> Result<(Mat, Mat)> {
    let r = t.rotation.scaled_axis();
    let v = t.translation.vector;
    let rv = cv(Mat::from_slice_2d(&[[r.x], [r.y], [r.z]]), "rvec")?;
    let tv = cv(Mat::from_slice_2d(&[[v.x], [v.y], [v.z]]), "tvec")?;
    Ok((rv, tv))
}

/// RMS reprojection error \[px\] of `points` (world) seen at `pixels` with `t_cam_world`.
pub fn reprojection_rms(
    points: &[Point3<f64>],
    pixels: &[Point2<f64>],
    t_cam_world: &Isometry3<f64>,
    intr: &CameraIntrinsics,
) -> Result<f64> {
    let (k, d) = to_cv_mat(intr)?;
    let (rv, tv) = rt_from_iso(t_cam_world)?;
    let obj: Vector<Point3d> = points.iter().map(|p| Point3d::new(p.x, p.y, p.z)).collect();
    let mut proj: Vector<Point2d> = Vector::new();
    cv(
        calib3d::project_points_def(&obj, &rv, &tv, &k, &d, &mut proj),
        "projectPoints",
    )?;
    let n = pixels.len().max(1) as f64;
    let ss: f64 = proj
        .iter()
        .zip(pixels)
        .map(|(a, b)| (a.x - b.x).powi(2) + (a.y - b.y).powi(2))
        .sum();
    Ok((ss / n).sqrt())
}

impl PoseEstimator {
    /// Estimator for tags whose black square has edge `size_m` \[m\].
    pub fn new(size_m: f64) -> Result<Self> {
        if !(size_m.is_finite() && size_m > 0.0 && size_m <= 10.0) {
            return Err(TagsError::BadParameter {
                name: "size_m",
                value: size_m.to_string(),
                reason: "must be in (0, 10] m",
            });
        }
        Ok(Self { size_m })
    }

    /// Pose of one detected marker in the camera (IPPE for squares).
    pub fn marker_pose(&self, det: &TagDetection, intr: &CameraIntrinsics) -> Result<MarkerPose> {
        let (k, d) = to_cv_mat(intr)?;
        let h = self.size_m / 2.0;
        // IPPE_SQUARE's required object points, in the detector's corner order; this is the
        // tag-centred frame x right, y down, z into the tag.
        let obj: Vector<Point3d> = [(-h, h), (h, h), (h, -h), (-h, -h)]
            .iter()
            .map(|&(x, y)| Point3d::new(x, y, 0.0))
            .collect();
        let img: Vector<Point2d> = det
            .corners_cv()
            .iter()
            .map(|p| Point2d::new(p.x, p.y))
            .collect();
        let mut rv = Mat::default();
        let mut tv = Mat::default();
        let fail = |reason: &str| TagsError::PoseFailed {
            frame: format!("tag {}", det.id),
            reason: reason.to_string(),
        };
        let ok = calib3d::solve_pnp(
            &obj,
            &img,
            &k,
            &d,
            &mut rv,
            &mut tv,
            false,
            calib3d::SOLVEPNP_IPPE_SQUARE,
        )
        .map_err(|e| fail(&e.to_string()))?;
        if !ok {
            return Err(fail("solvePnP(IPPE_SQUARE) found no solution"));
        }
        let t_cam_tag = iso_from_rt(&rv, &tv).map_err(|_| fail("non-finite pose"))?;
        // marker frame -> tag-centred frame: rotate 180 deg about x, shift to the centre.
        let t_tag_marker = Isometry3::from_parts(
            Translation3::new(-h, h, 0.0),
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI),
        );
        let t_cam_marker = t_cam_tag * t_tag_marker;
        let rms = reprojection_rms(
            &marker_corners(self.size_m),
            &det.corners_cv(),
            &t_cam_marker,
            intr,
        )?;
        Ok(MarkerPose {
            id: det.id,
            t_cam_marker,
            reprojection_rms_px: rms,
        })
    }

    /// Refine `t_cam_world` (initial guess) over all `points` (world frame) and their
    /// `pixels` with Levenberg-Marquardt (`SOLVEPNP_ITERATIVE` with extrinsic guess).
    pub fn refine(
        &self,
        points: &[Point3<f64>],
        pixels: &[Point2<f64>],
        t_cam_world: &Isometry3<f64>,
        intr: &CameraIntrinsics,
    ) -> Result<Isometry3<f64>> {
        let (k, d) = to_cv_mat(intr)?;
        let (mut rv, mut tv) = rt_from_iso(t_cam_world)?;
        let obj: Vector<Point3d> = points.iter().map(|p| Point3d::new(p.x, p.y, p.z)).collect();
        let img: Vector<Point2d> = pixels.iter().map(|p| Point2d::new(p.x, p.y)).collect();
        let fail = |reason: String| TagsError::PoseFailed {
            frame: String::new(),
            reason,
        };
        let ok = calib3d::solve_pnp(
            &obj,
            &img,
            &k,
            &d,
            &mut rv,
            &mut tv,
            true,
            calib3d::SOLVEPNP_ITERATIVE,
        )
        .map_err(|e| fail(e.to_string()))?;
        if !ok {
            return Err(fail("solvePnP(ITERATIVE) did not converge".into()));
        }
        iso_from_rt(&rv, &tv)
    }
}
