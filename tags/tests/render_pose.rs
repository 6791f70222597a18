//! Rendered views with known poses: recover the camera pose within 1 cm and 0.5 deg at 2 m.

use footmark_tags::gt::CameraGroundTruth;
use footmark_tags::render::render_tag_view;
use footmark_tags::{CameraIntrinsics, DetectorConfig, PoseEstimator, TagDetector};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use std::collections::BTreeMap;

/// A camera at `eye` (marker frame) looking at `target`, image y along -`up` as far as possible.
fn look_at(eye: Point3<f64>, target: Point3<f64>, up: Vector3<f64>) -> Isometry3<f64> {
    let z = (target - eye).normalize();
    let x = z.cross(&up).normalize(); // right: y down = z x x
    let y = z.cross(&x);
    let r = nalgebra::Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_columns(&[x, y, z]));
    let t_marker_cam = Isometry3::from_parts(
        Translation3::from(eye.coords),
        UnitQuaternion::from_rotation_matrix(&r),
    );
    t_marker_cam.inverse()
}

fn camera() -> CameraIntrinsics {
    CameraIntrinsics::pinhole(1400.0, 1400.0, 959.5, 539.5)
}

#[test]
fn rendered_views_at_two_metres_give_the_pose() {
    let size = 0.28;
    let intr = camera();
    let c = Point3::new(size / 2.0, size / 2.0, 0.0);
    // eyes 2 m from the tag centre, 0 to 50 deg off the normal
    let views = [
        (0.0_f64, 0.0_f64),
        (5.0_f64, 0.0_f64),
        (10.0_f64, 45.0_f64),
        (20.0, 30.0),
        (35.0, 120.0),
        (50.0, 200.0),
        (45.0, 300.0),
    ];
    let mut det = TagDetector::new(DetectorConfig {
        subpixel: true,
        ..DetectorConfig::default()
    })
    .unwrap();
    let est = PoseEstimator::new(size).unwrap();
    for (k, (tilt, azim)) in views.iter().enumerate() {
        let (tr, ar) = (tilt.to_radians(), azim.to_radians());
        let dir = Vector3::new(tr.sin() * ar.cos(), tr.sin() * ar.sin(), tr.cos());
        let eye = c + 2.0 * dir;
        let up = if *tilt == 0.0 {
            Vector3::y()
        } else {
            Vector3::z()
        };
        let t_cam_marker = look_at(eye, c, up);
        let id = k as u32;
        let img = render_tag_view(id, size, &intr, &t_cam_marker, 1920, 1080).unwrap();
        let found = det.detect(&img).unwrap();
        assert_eq!(found.len(), 1, "view {k}");
        assert_eq!(found[0].id, id);
        let mp = est.marker_pose(&found[0], &intr).unwrap();
        let dt = (mp.t_cam_marker.translation.vector - t_cam_marker.translation.vector).norm();
        let da = mp
            .t_cam_marker
            .rotation
            .angle_to(&t_cam_marker.rotation)
            .to_degrees();
        eprintln!(
            "view {k} (tilt {tilt}, azimuth {azim}): {dt:.5} m, {da:.4} deg, rms {:.3} px",
            mp.reprojection_rms_px
        );
        assert!(dt < 0.01, "view {k}: position error {dt} m");
        assert!(da < 0.5, "view {k}: rotation error {da} deg");
        assert!(mp.reprojection_rms_px < 0.1);

        // Through the map: marker placed at an arbitrary pose in the navigation frame.
        let t_nav_marker = Isometry3::from_parts(
            Translation3::new(15.0, -2.0, 0.01),
            UnitQuaternion::from_euler_angles(0.0, 0.0, -0.3 * k as f64),
        );
        let gt = CameraGroundTruth {
            estimator: est.clone(),
            t_nav_marker: BTreeMap::from([(id, t_nav_marker)]),
            max_reprojection_px: footmark_tags::gt::DEFAULT_MAX_REPROJECTION_PX,
            max_pixels: footmark_tags::image::DEFAULT_MAX_PIXELS,
        };
        let pose = gt.frame_pose(0.0, "render", &found, &intr).unwrap();
        let truth = t_nav_marker * t_cam_marker.inverse();
        let dp = (pose.t_nav_cam.translation.vector - truth.translation.vector).norm();
        assert!(dp < 0.01, "view {k}: nav position error {dp}");
        assert!(
            pose.t_nav_cam
                .rotation
                .angle_to(&truth.rotation)
                .to_degrees()
                < 0.5
        );
    }
}

#[test]
fn corners_follow_the_library_order() {
    // Straight-on view, tag upright in the image: corner 0 bottom-left, then counter-clockwise.
    let size = 0.28;
    let intr = camera();
    let c = Point3::new(size / 2.0, size / 2.0, 0.0);
    let t_cam_marker = look_at(c + Vector3::new(0.0, 0.0, 1.0), c, Vector3::y());
    let img = render_tag_view(7, size, &intr, &t_cam_marker, 1920, 1080).unwrap();
    let mut det = TagDetector::new(DetectorConfig::default()).unwrap();
    let d = &det.detect(&img).unwrap()[0];
    let p = &d.corners;
    assert!(p[0].x < p[1].x && p[0].y > p[3].y, "{p:?}"); // bottom-left
    assert!(p[2].x > p[3].x && p[2].y < p[1].y, "{p:?}"); // top-right
                                                          // 0.28 m at 1 m with f = 1400 px: 392 px edges
    assert!(((p[1] - p[0]).norm() - 392.0).abs() < 1.0, "{p:?}");
}
