//! Compare the two per-tag pose estimators on rendered views with known poses:
//! OpenCV `solvePnP(SOLVEPNP_IPPE_SQUARE)` (what footmark-tags uses) and the AprilTag
//! library's `estimate_tag_pose` (orthogonal iteration). Prints median and max errors.
//!
//! `cargo run --release -p footmark-tags --example pose_methods`

use footmark_tags::render::render_tag_view;
use footmark_tags::{CameraIntrinsics, DetectorConfig, PoseEstimator, TagDetector};
use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};

fn look_at(eye: Point3<f64>, target: Point3<f64>, up: Vector3<f64>) -> Isometry3<f64> {
    let z = (target - eye).normalize();
    let x = z.cross(&up).normalize();
    let y = z.cross(&x);
    let r = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]));
    Isometry3::from_parts(
        Translation3::from(eye.coords),
        UnitQuaternion::from_rotation_matrix(&r),
    )
    .inverse()
}

extern "C" {
    fn free(p: *mut std::ffi::c_void);
}

/// The AprilTag library's `estimate_tag_pose` (tag-centred frame -> camera). Debian's
/// libapriltag does not export `matd_destroy` (so the apriltag crate's `Pose` cannot link);
/// a matd_t is one calloc block, freed here with `free`.
fn apriltag_pose(
    det: apriltag::Detection,
    p: &(f64, f64, f64, f64, f64),
) -> Option<Isometry3<f64>> {
    let raw = det.into_raw().as_ptr();
    let mut info = apriltag_sys::apriltag_detection_info_t {
        det: raw,
        tagsize: p.0,
        fx: p.1,
        fy: p.2,
        cx: p.3,
        cy: p.4,
    };
    let mut pose = apriltag_sys::apriltag_pose_t {
        R: std::ptr::null_mut(),
        t: std::ptr::null_mut(),
    };
    // SAFETY: info points at a live detection; R and t are allocated by the library.
    unsafe {
        apriltag_sys::estimate_tag_pose(&mut info, &mut pose);
        let out = if pose.R.is_null() || pose.t.is_null() {
            None
        } else {
            let r = std::slice::from_raw_parts((*pose.R).data.as_ptr(), 9);
            let t = std::slice::from_raw_parts((*pose.t).data.as_ptr(), 3);
            Some(Isometry3::from_parts(
                Translation3::new(t[0], t[1], t[2]),
                UnitQuaternion::from_matrix(&Matrix3::from_row_slice(r)),
            ))
        };
        free(pose.R.cast());
        free(pose.t.cast());
        apriltag_sys::apriltag_detection_destroy(raw);
        out
    }
}

fn stats(mut v: Vec<f64>) -> (f64, f64) {
    v.sort_by(f64::total_cmp);
    (v[v.len() / 2], v[v.len() - 1])
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let size = 0.28;
    let intr = CameraIntrinsics::pinhole(1400.0, 1400.0, 959.5, 539.5);
    let c = Point3::new(size / 2.0, size / 2.0, 0.0);
    let est = PoseEstimator::new(size)?;
    let mut det = TagDetector::new(DetectorConfig::default())?;
    let mut raw = apriltag::DetectorBuilder::new()
        .add_family_bits(apriltag::Family::tag_36h11(), 2)
        .build()?;
    raw.set_decimation(1.0);
    // the library's pixel origin is the corner of the first pixel: shift the principal point
    let params = (size, intr.fx, intr.fy, intr.cx + 0.5, intr.cy + 0.5);
    let mut det_sub = TagDetector::new(DetectorConfig {
        subpixel: true,
        ..DetectorConfig::default()
    })?;
    // marker frame -> AprilTag's tag-centred frame (x right, y down, z into the tag)
    let t_tag_marker = Isometry3::from_parts(
        Translation3::new(-size / 2.0, size / 2.0, 0.0),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI),
    );
    for dist in [1.0, 2.0, 3.0] {
        let (mut ip_t, mut ip_r, mut at_t, mut at_r) = (vec![], vec![], vec![], vec![]);
        let (mut sp_t, mut sp_r) = (vec![], vec![]);
        for tilt in [0.0_f64, 15.0, 30.0, 45.0, 60.0] {
            for azim in [0.0_f64, 72.0, 144.0, 216.0, 288.0] {
                let (tr, ar) = (tilt.to_radians(), azim.to_radians());
                let dir = Vector3::new(tr.sin() * ar.cos(), tr.sin() * ar.sin(), tr.cos());
                let up = if tilt == 0.0 {
                    Vector3::y()
                } else {
                    Vector3::z()
                };
                let truth = look_at(c + dist * dir, c, up);
                let img = render_tag_view(1, size, &intr, &truth, 1920, 1080)?;
                let d = det.detect(&img)?;
                let Some(d) = d.first() else { continue };
                let p = est.marker_pose(d, &intr)?;
                ip_t.push((p.t_cam_marker.translation.vector - truth.translation.vector).norm());
                ip_r.push(
                    p.t_cam_marker
                        .rotation
                        .angle_to(&truth.rotation)
                        .to_degrees(),
                );
                if let Some(d) = det_sub.detect(&img)?.first() {
                    let p = est.marker_pose(d, &intr)?;
                    sp_t.push(
                        (p.t_cam_marker.translation.vector - truth.translation.vector).norm(),
                    );
                    sp_r.push(
                        p.t_cam_marker
                            .rotation
                            .angle_to(&truth.rotation)
                            .to_degrees(),
                    );
                }
                let mut im = apriltag::Image::zeros_with_alignment(img.width, img.height, 96)?;
                let stride = im.stride();
                for (y, row) in img.data.chunks_exact(img.width).enumerate() {
                    im.as_slice_mut()[y * stride..y * stride + img.width].copy_from_slice(row);
                }
                let dets = raw.detect(&im);
                let Some(d) = dets.into_iter().next() else {
                    continue;
                };
                let Some(t_cam_tag) = apriltag_pose(d, &params) else {
                    continue;
                };
                let at = t_cam_tag * t_tag_marker;
                at_t.push((at.translation.vector - truth.translation.vector).norm());
                at_r.push(at.rotation.angle_to(&truth.rotation).to_degrees());
            }
        }
        for (name, t, r) in [
            ("IPPE_SQUARE, library corners", ip_t, ip_r),
            ("IPPE_SQUARE, cornerSubPix corners", sp_t, sp_r),
            ("AprilTag estimate_tag_pose", at_t, at_r),
        ] {
            let n = t.len();
            let (tm, tx) = stats(t);
            let (rm, rx) = stats(r);
            println!(
                "{dist} m, {name} ({n} views): position median {:.2} mm, max {:.2} mm; rotation median {rm:.3} deg, max {rx:.3} deg",
                tm * 1e3,
                tx * 1e3
            );
        }
    }
    Ok(())
}
