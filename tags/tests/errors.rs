//! Bad input gives clear errors: unreadable image, no tag, unmapped marker, bad intrinsics.

mod common;

use footmark_tags::frames::FrameSource;
use footmark_tags::gt::CameraGroundTruth;
use footmark_tags::{CameraIntrinsics, DetectorConfig, GrayImage, PoseEstimator, TagDetector};
use nalgebra::Isometry3;
use std::collections::BTreeMap;
use std::path::Path;

fn photo() -> std::path::PathBuf {
    common::shared_dir().join("data/apriltag-photos/33369213973_9d9bb4cc96_c.jpg")
}

#[test]
fn unreadable_images() {
    let dir = tempfile::tempdir().unwrap();
    let fake = dir.path().join("fake.jpg");
    std::fs::write(&fake, b"this is not a JPEG").unwrap();
    let e = GrayImage::read(&fake).unwrap_err().to_string();
    assert_eq!(
        e,
        format!(
            "{}: cannot read the image: not a decodable image (JPEG or PNG expected)",
            fake.display()
        )
    );
    let missing = dir.path().join("missing.png");
    let e = GrayImage::read(&missing).unwrap_err().to_string();
    assert!(
        e.starts_with(&format!("{}: cannot read the image: ", missing.display())),
        "{e}"
    );
}

#[test]
fn a_cut_photo_is_refused_as_truncated_and_a_trailer_is_not() {
    let whole = std::fs::read(photo()).unwrap();
    let (w, h) = {
        let img = GrayImage::read(&photo()).unwrap();
        (img.width, img.height)
    };
    let dir = tempfile::tempdir().unwrap();
    for cut in [whole.len() / 2, 1500] {
        let f = dir.path().join(format!("cut{cut}.jpg"));
        std::fs::write(&f, &whole[..cut]).unwrap();
        let e = GrayImage::read(&f).unwrap_err().to_string();
        assert_eq!(
            e,
            format!(
                "{}: cannot read the image: its header says {w} x {h} px, but the file ends \
                 early (truncated: the JPEG has no end-of-image marker after its last scan; \
                 {cut} bytes)",
                f.display()
            )
        );
    }
    // bytes a camera appends after the end-of-image marker: still a whole photo
    let mut trailer = whole.clone();
    trailer.extend_from_slice(b"SEFHtrailer data\x00\x01");
    let f = dir.path().join("trailer.jpg");
    std::fs::write(&f, &trailer).unwrap();
    let img = GrayImage::read(&f).unwrap();
    assert_eq!((img.width, img.height), (w, h));
}

fn gt_for(ids: &[u32]) -> CameraGroundTruth {
    CameraGroundTruth {
        estimator: PoseEstimator::new(0.28).unwrap(),
        t_nav_marker: ids
            .iter()
            .map(|&i| (i, Isometry3::identity()))
            .collect::<BTreeMap<_, _>>(),
        max_reprojection_px: footmark_tags::gt::DEFAULT_MAX_REPROJECTION_PX,
        max_pixels: footmark_tags::image::DEFAULT_MAX_PIXELS,
    }
}

#[test]
fn no_tag_and_unmapped_marker() {
    let intr = CameraIntrinsics::pinhole(600.0, 600.0, 400.0, 266.0);
    let mut det = TagDetector::new(DetectorConfig::default()).unwrap();
    // a blank image: no tag
    let dir = tempfile::tempdir().unwrap();
    let blank = GrayImage {
        width: 64,
        height: 48,
        data: vec![200; 64 * 48],
    };
    assert!(det.detect(&blank).unwrap().is_empty());
    let e = gt_for(&[0])
        .frame_pose(0.0, "blank.png", &[], &intr)
        .unwrap_err();
    assert_eq!(e.to_string(), "no tag36h11 tag found in blank.png");
    // the photo holds only tag 0 (several times): a map without 0
    let img = GrayImage::read(&photo()).unwrap();
    let found = det.detect(&img).unwrap();
    assert!(!found.is_empty() && found.iter().all(|d| d.id == 0));
    let e = gt_for(&[3, 4])
        .frame_pose(0.0, "photo.jpg", &found, &intr)
        .unwrap_err();
    let ids = vec![0usize; found.len()];
    assert_eq!(
        e.to_string(),
        format!(
            "tag id(s) {ids:?} seen in photo.jpg are missing from the marker map (map ids: [3, 4])"
        )
    );
    // through a frame source: a folder with one photo
    std::fs::copy(photo(), dir.path().join("a.jpg")).unwrap();
    let mut src = FrameSource::open(dir.path(), 30.0).unwrap();
    let e = gt_for(&[5])
        .run(&mut src, &mut det, &intr, |_| {})
        .unwrap_err();
    assert!(e.to_string().starts_with("tag id(s) [0"), "{e}");
    let mut src = FrameSource::open(dir.path(), 30.0).unwrap();
    // the photo's many tags 0 are different physical tags: ambiguous, rejected
    let e = gt_for(&[0])
        .run(&mut src, &mut det, &intr, |_| {})
        .unwrap_err();
    assert_eq!(
        e.to_string(),
        "pose estimation failed in all 1 frames: a.jpg: tag id(s) [0] seen more than once: a marker id must be unique"
    );
    // an empty folder and a file that is neither image nor video
    let empty = tempfile::tempdir().unwrap();
    let e = FrameSource::open(empty.path(), 30.0)
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        format!(
            "cannot open input {}: folder holds no .jpg, .jpeg or .png image",
            empty.path().display()
        )
    );
}

fn write(dir: &Path, name: &str, text: &str) -> std::path::PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn intrinsics_formats_and_bad_values() {
    let dir = tempfile::tempdir().unwrap();
    // OpenCV's calibration sample output format
    let yaml = write(
        dir.path(),
        "cam.yaml",
        "%YAML:1.0\n---\nimage_width: 1280\nimage_height: 720\ncamera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 910.5, 0., 640.25, 0., 905.75, 360.5, 0., 0., 1. ]\ndistortion_coefficients: !!opencv-matrix\n   rows: 1\n   cols: 5\n   dt: d\n   data: [ -0.1, 0.02, 0.001, -0.002, 0.003 ]\n",
    );
    let c = CameraIntrinsics::read(&yaml).unwrap();
    assert_eq!((c.fx, c.fy, c.cx, c.cy), (910.5, 905.75, 640.25, 360.5));
    assert_eq!(c.distortion, vec![-0.1, 0.02, 0.001, -0.002, 0.003]);
    assert_eq!((c.width, c.height), (Some(1280), Some(720)));
    let json = write(
        dir.path(),
        "cam.json",
        r#"{"fx": 910.5, "fy": 905.75, "cx": 640.25, "cy": 360.5, "distortion": [-0.1, 0.02, 0.001, -0.002, 0.003], "width": 1280, "height": 720}"#,
    );
    assert_eq!(CameraIntrinsics::read(&json).unwrap(), c);

    let bad = write(
        dir.path(),
        "neg.json",
        r#"{"fx": -1, "fy": 900, "cx": 640, "cy": 360}"#,
    );
    assert_eq!(
        CameraIntrinsics::read(&bad).unwrap_err().to_string(),
        format!(
            "bad camera intrinsics in {}: fx = -1 must be a positive number of pixels",
            bad.display()
        )
    );
    let bad = write(
        dir.path(),
        "d3.json",
        r#"{"fx": 900, "fy": 900, "cx": 640, "cy": 360, "distortion": [0.1, 0.2, 0.3]}"#,
    );
    assert_eq!(
        CameraIntrinsics::read(&bad).unwrap_err().to_string(),
        format!(
            "bad camera intrinsics in {}: distortion has 3 coefficients; OpenCV takes 4, 5, 8, 12 or 14",
            bad.display()
        )
    );
    let bad = write(
        dir.path(),
        "nok.yaml",
        "%YAML:1.0\n---\nimage_width: 1280\n",
    );
    assert_eq!(
        CameraIntrinsics::read(&bad).unwrap_err().to_string(),
        format!(
            "bad camera intrinsics in {}: no camera_matrix",
            bad.display()
        )
    );
    let bad = write(
        dir.path(),
        "missing_fy.json",
        r#"{"fx": 900, "cx": 640, "cy": 360}"#,
    );
    let e = CameraIntrinsics::read(&bad).unwrap_err().to_string();
    assert!(e.contains("missing field `fy`"), "{e}");
    let bad = write(dir.path(), "cam.txt", "fx 1");
    assert!(CameraIntrinsics::read(&bad)
        .unwrap_err()
        .to_string()
        .contains("unknown extension"));
}
