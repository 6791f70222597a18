//! footmark-tags: AprilTag markers for ground truth.
//!
//! - [`sheet`]: printable tag36h11 sheets (SVG in exact millimetres, PDF) with the survey
//!   points, marker axes, id and a scale bar.
//! - [`detect`]: tag detection in grey images ([`image`] reads JPEG/PNG).
//! - [`camera`]: intrinsics from OpenCV calibration YAML/XML or JSON.
//! - [`pose`], [`gt`]: camera pose per frame from the marker map, TUM output; [`frames`]
//!   reads image folders and videos.
//! - [`render`]: synthetic views of a tag with a known pose, for validation.
//!
//! System libraries: Debian's AprilTag 3.3 is split into `libapriltag` and
//! `libapriltag-utils` (image and matrix helpers); `apriltag-sys` links the first via
//! pkg-config and this crate's `build.rs` adds the second. OpenCV 4.6 through the
//! `opencv` crate (modules core, calib3d, imgproc, imgcodecs, videoio).

#![warn(missing_docs)]

pub mod camera;
pub mod detect;
pub mod error;
pub mod family;
pub mod frames;
pub mod gt;
pub mod image;
pub mod pose;
pub mod render;
pub mod sheet;

pub use camera::CameraIntrinsics;
pub use detect::{DetectorConfig, TagDetection, TagDetector};
pub use error::{Result, TagsError};
pub use gt::{CameraGroundTruth, CameraPose, CameraTrajectory};
pub use image::GrayImage;
pub use pose::{MarkerPose, PoseEstimator};
pub use sheet::SheetSpec;
