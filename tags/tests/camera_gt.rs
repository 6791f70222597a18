//! Camera ground truth end to end on rendered frames: two mapped markers in one view
//! (joint refinement), and a video file read back through OpenCV VideoCapture.

use footmark_tags::frames::FrameSource;
use footmark_tags::gt::CameraGroundTruth;
use footmark_tags::render::render_tag_view;
use footmark_tags::{CameraIntrinsics, DetectorConfig, GrayImage, PoseEstimator, TagDetector};
use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use opencv::core::{MatTraitConst, Size};
use opencv::videoio::{VideoWriter, VideoWriterTrait, VideoWriterTraitConst};
use std::collections::BTreeMap;

const SIZE: f64 = 0.28;

/// Camera at `eye` looking at `target` (navigation frame, z up), as camera -> nav.
fn t_nav_cam(eye: Point3<f64>, target: Point3<f64>) -> Isometry3<f64> {
    let z = (target - eye).normalize();
    let x = z.cross(&Vector3::z()).normalize();
    let y = z.cross(&x);
    let r = Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z]));
    Isometry3::from_parts(
        Translation3::from(eye.coords),
        UnitQuaternion::from_rotation_matrix(&r),
    )
}

fn map() -> BTreeMap<u32, Isometry3<f64>> {
    BTreeMap::from([
        (
            1,
            Isometry3::from_parts(Translation3::new(2.0, 1.0, 0.0), UnitQuaternion::identity()),
        ),
        (
            2,
            Isometry3::from_parts(
                Translation3::new(2.6, 1.1, 0.0),
                UnitQuaternion::from_euler_angles(0.0, 0.0, 0.2),
            ),
        ),
    ])
}

/// Both floor markers seen by the camera `t_nav_cam`, composited on grey.
fn render_frame(intr: &CameraIntrinsics, cam: &Isometry3<f64>) -> GrayImage {
    let mut out: Option<GrayImage> = None;
    for (id, t_nav_marker) in map() {
        let t_cam_marker = cam.inverse() * t_nav_marker;
        let img = render_tag_view(id, SIZE, intr, &t_cam_marker, 1280, 960).unwrap();
        out = Some(match out {
            None => img,
            Some(mut acc) => {
                for (a, b) in acc.data.iter_mut().zip(&img.data) {
                    if *b != 128 {
                        *a = *b;
                    }
                }
                acc
            }
        });
    }
    out.unwrap()
}

fn errors(a: &Isometry3<f64>, b: &Isometry3<f64>) -> (f64, f64) {
    (
        (a.translation.vector - b.translation.vector).norm(),
        a.rotation.angle_to(&b.rotation).to_degrees(),
    )
}

#[test]
fn two_markers_in_one_view_give_the_camera_pose() {
    let intr = CameraIntrinsics::pinhole(1000.0, 1000.0, 639.5, 479.5);
    let gt = CameraGroundTruth {
        estimator: PoseEstimator::new(SIZE).unwrap(),
        t_nav_marker: map(),
        max_reprojection_px: footmark_tags::gt::DEFAULT_MAX_REPROJECTION_PX,
        max_pixels: footmark_tags::image::DEFAULT_MAX_PIXELS,
    };
    let mut det = TagDetector::new(DetectorConfig {
        subpixel: true,
        ..DetectorConfig::default()
    })
    .unwrap();
    let truth = t_nav_cam(Point3::new(1.2, -0.3, 1.5), Point3::new(2.45, 1.2, 0.0));
    let img = render_frame(&intr, &truth);
    let dets = det.detect(&img).unwrap();
    assert_eq!(dets.iter().map(|d| d.id).collect::<Vec<_>>(), vec![1, 2]);
    let pose = gt.frame_pose(0.5, "render", &dets, &intr).unwrap();
    assert_eq!(pose.ids, vec![1, 2]);
    let (dp, da) = errors(&pose.t_nav_cam, &truth);
    eprintln!(
        "two markers: {dp:.5} m, {da:.4} deg, rms {:.3} px",
        pose.reprojection_rms_px
    );
    assert!(dp < 0.01 && da < 0.5, "{dp} m {da} deg");
    assert!(pose.reprojection_rms_px < 0.2);
}

#[test]
fn video_file_round_trip_gives_a_tum_trajectory() {
    let intr = CameraIntrinsics::pinhole(1000.0, 1000.0, 639.5, 479.5);
    let dir = tempfile::tempdir().unwrap();
    let video = dir.path().join("walk.avi");
    let fourcc = VideoWriter::fourcc('M', 'J', 'P', 'G').unwrap();
    let mut w = VideoWriter::new(
        video.to_str().unwrap(),
        fourcc,
        10.0,
        Size::new(1280, 960),
        false,
    )
    .unwrap();
    assert!(w.is_opened().unwrap(), "OpenCV cannot write MJPG AVI");
    let truths: Vec<Isometry3<f64>> = (0..3)
        .map(|k| {
            t_nav_cam(
                Point3::new(1.0 + 0.2 * k as f64, -0.4, 1.6),
                Point3::new(2.4, 1.1, 0.0),
            )
        })
        .collect();
    for t in &truths {
        let m = render_frame(&intr, t).to_mat().unwrap();
        assert_eq!(m.channels(), 1);
        w.write(&m).unwrap();
    }
    // one frame without tags
    let blank = GrayImage {
        width: 1280,
        height: 960,
        data: vec![128; 1280 * 960],
    };
    w.write(&blank.to_mat().unwrap()).unwrap();
    w.release().unwrap();

    let gt = CameraGroundTruth {
        estimator: PoseEstimator::new(SIZE).unwrap(),
        t_nav_marker: map(),
        max_reprojection_px: footmark_tags::gt::DEFAULT_MAX_REPROJECTION_PX,
        max_pixels: footmark_tags::image::DEFAULT_MAX_PIXELS,
    };
    let mut det = TagDetector::new(DetectorConfig {
        subpixel: true,
        ..DetectorConfig::default()
    })
    .unwrap();
    let mut src = FrameSource::open(&video, 30.0).unwrap();
    let traj = gt.run(&mut src, &mut det, &intr, |_| {}).unwrap();
    assert_eq!(traj.frames, 4);
    assert_eq!(
        traj.frames_without_tags,
        vec!["walk.avi frame 3".to_string()]
    );
    assert_eq!(traj.poses.len(), 3);
    for (k, (p, t)) in traj.poses.iter().zip(&truths).enumerate() {
        assert!((p.t - k as f64 / 10.0).abs() < 1e-9);
        let (dp, da) = errors(&p.t_nav_cam, t);
        eprintln!("video frame {k}: {dp:.5} m, {da:.4} deg");
        assert!(dp < 0.02 && da < 1.0, "frame {k}: {dp} m {da} deg");
    }
    let out = dir.path().join("cam.tum");
    traj.write_tum(&out).unwrap();
    let text = std::fs::read_to_string(&out).unwrap();
    let lines: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
    assert_eq!(lines.len(), 3);
    let v: Vec<f64> = lines[1].split(' ').map(|s| s.parse().unwrap()).collect();
    assert_eq!(v.len(), 8);
    let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(v[7], v[4], v[5], v[6]));
    let (dp, da) = errors(
        &Isometry3::from_parts(Translation3::new(v[1], v[2], v[3]), q),
        &truths[1],
    );
    assert!(dp < 0.02 && da < 1.0);
}

/// A PNG of `w x h` grey pixels.
fn write_png(path: &std::path::Path, w: u32, h: u32) {
    let m = GrayImage {
        width: w as usize,
        height: h as usize,
        data: vec![128; (w * h) as usize],
    }
    .to_mat()
    .unwrap();
    let ok = opencv::imgcodecs::imwrite_def(path.to_str().unwrap(), &m).unwrap();
    assert!(ok);
}

#[test]
fn bad_frames_in_a_folder_are_reported_and_skipped() {
    let intr = CameraIntrinsics::pinhole(1000.0, 1000.0, 639.5, 479.5);
    let dir = tempfile::tempdir().unwrap();
    let truth = t_nav_cam(Point3::new(1.2, -0.3, 1.5), Point3::new(2.45, 1.2, 0.0));
    let m = render_frame(&intr, &truth).to_mat().unwrap();
    for name in ["0.0.png", "0.2.png"] {
        let p = dir.path().join(name);
        assert!(opencv::imgcodecs::imwrite_def(p.to_str().unwrap(), &m).unwrap());
    }
    // 2 px high: crashed the AprilTag library (SIGSEGV) before
    write_png(&dir.path().join("0.1.png"), 100, 2);
    // not an image at all
    std::fs::write(dir.path().join("0.3.png"), b"not a png").unwrap();
    let mut gt = CameraGroundTruth {
        estimator: PoseEstimator::new(SIZE).unwrap(),
        t_nav_marker: map(),
        max_reprojection_px: footmark_tags::gt::DEFAULT_MAX_REPROJECTION_PX,
        max_pixels: 2_000_000,
    };
    let mut det = TagDetector::new(DetectorConfig::default()).unwrap();
    let mut src = FrameSource::open(dir.path(), 30.0).unwrap();
    let traj = gt.run(&mut src, &mut det, &intr, |_| {}).unwrap();
    assert_eq!(traj.frames, 4);
    assert_eq!(traj.poses.len(), 2);
    assert_eq!(
        traj.unreadable_frames.len(),
        2,
        "{:?}",
        traj.unreadable_frames
    );
    assert!(traj.unreadable_frames[0].starts_with("0.1.png: "));
    assert!(traj.unreadable_frames[0].contains("100 x 2 px is smaller than a tag"));
    assert!(traj.unreadable_frames[1].starts_with("0.3.png: "));

    // a frame above the pixel budget is refused from its header, before decoding
    gt.max_pixels = 1_000_000;
    let mut src = FrameSource::open(dir.path(), 30.0).unwrap();
    let err = gt
        .run(&mut src, &mut det, &intr, |_| {})
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("0.0.png") && err.contains("pixel budget"),
        "{err}"
    );
}
