//! Camera ground truth: per frame, the camera pose in the navigation frame from the
//! detected tags, the camera intrinsics and the surveyed marker map; written as TUM.

use crate::camera::CameraIntrinsics;
use crate::detect::{TagDetection, TagDetector};
use crate::error::{Result, TagsError};
use crate::frames::FrameSource;
use crate::pose::{marker_corners, reprojection_rms, PoseEstimator};
use footmark_core::atomic::write_bytes_atomic;
use nalgebra::{Isometry3, Point2, Point3};
use serde::Serialize;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::path::Path;

/// Default largest accepted RMS reprojection error of a frame \[px\].
pub const DEFAULT_MAX_REPROJECTION_PX: f64 = 5.0;

/// Camera pose of one frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CameraPose {
    /// Time \[s\].
    pub t: f64,
    /// Frame label (file name or `video frame k`).
    pub label: String,
    /// Camera frame (OpenCV: x right, y down, z forward) -> navigation frame \[m\].
    pub t_nav_cam: Isometry3<f64>,
    /// Mapped tag ids used.
    pub ids: Vec<u32>,
    /// RMS reprojection error of all used corners \[px\].
    pub reprojection_rms_px: f64,
}

/// Result of a run over many frames.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CameraTrajectory {
    /// One pose per frame with at least one mapped tag, in time order.
    pub poses: Vec<CameraPose>,
    /// Frames read.
    pub frames: usize,
    /// Labels of frames without any tag.
    pub frames_without_tags: Vec<String>,
    /// Ids seen that the map does not hold.
    pub unmapped_ids: BTreeSet<u32>,
    /// Frames whose pose was rejected, with the reason (duplicate ids, reprojection error).
    pub rejected_frames: Vec<String>,
    /// Frames that could not be read (corrupt, smaller than a tag, above the pixel
    /// budget), with the reason; skipped.
    pub unreadable_frames: Vec<String>,
}

/// Camera pose from tags: the tag size and the map, one call per frame or sequence.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraGroundTruth {
    /// Per-marker pose estimator (tag size).
    pub estimator: PoseEstimator,
    /// Marker frame -> navigation frame, per tag id \[m\].
    pub t_nav_marker: BTreeMap<u32, Isometry3<f64>>,
    /// Largest accepted RMS reprojection error of a frame's corners \[px\].
    pub max_reprojection_px: f64,
    /// Pixel budget of one frame (width x height); larger frames are skipped unread.
    pub max_pixels: u64,
}

impl CameraGroundTruth {
    /// Pose of the camera from one frame's detections.
    ///
    /// Ids seen more than once in the frame are ambiguous and left out; a pose whose
    /// reprojection RMS exceeds `max_reprojection_px` is rejected (`PoseFailed`).
    /// Every mapped tag gets an IPPE pose; the one with the smallest reprojection error
    /// starts a joint Levenberg-Marquardt refinement over all mapped corners.
    pub fn frame_pose(
        &self,
        t: f64,
        label: &str,
        detections: &[TagDetection],
        intr: &CameraIntrinsics,
    ) -> Result<CameraPose> {
        let mapped = self.mapped_detections(label, detections)?;
        let c = self.correspondences(label, &mapped, intr)?;
        let (t_cam_nav, rms) = self.refined_pose(label, &c, mapped.len(), intr)?;
        if rms.is_nan() || rms > self.max_reprojection_px {
            return Err(TagsError::PoseFailed {
                frame: label.to_string(),
                reason: format!(
                    "reprojection RMS {rms:.2} px exceeds {:.2} px (wrong map, size or intrinsics?)",
                    self.max_reprojection_px
                ),
            });
        }
        let mut ids: Vec<u32> = mapped.iter().map(|(d, _)| d.id).collect();
        ids.sort_unstable();
        ids.dedup();
        Ok(CameraPose {
            t,
            label: label.to_string(),
            t_nav_cam: t_cam_nav.inverse(),
            ids,
            reprojection_rms_px: rms,
        })
    }

    /// The detections of frame `label` seen once and held by the map, each with its
    /// marker -> navigation transform; an error when there are none.
    fn mapped_detections<'a>(
        &'a self,
        label: &str,
        detections: &'a [TagDetection],
    ) -> Result<Vec<(&'a TagDetection, &'a Isometry3<f64>)>> {
        if detections.is_empty() {
            return Err(TagsError::NoTagFound {
                frame: label.to_string(),
            });
        }
        let mut count: BTreeMap<u32, usize> = BTreeMap::new();
        for d in detections {
            *count.entry(d.id).or_default() += 1;
        }
        let mapped: Vec<(&TagDetection, &Isometry3<f64>)> = detections
            .iter()
            .filter(|d| count.get(&d.id) == Some(&1))
            .filter_map(|d| self.t_nav_marker.get(&d.id).map(|m| (d, m)))
            .collect();
        let duplicated: Vec<u32> = count
            .iter()
            .filter(|(id, n)| **n > 1 && self.t_nav_marker.contains_key(id))
            .map(|(id, _)| *id)
            .collect();
        if mapped.is_empty() && !duplicated.is_empty() {
            return Err(TagsError::PoseFailed {
                frame: label.to_string(),
                reason: format!(
                    "tag id(s) {duplicated:?} seen more than once: a marker id must be unique"
                ),
            });
        }
        if mapped.is_empty() {
            return Err(TagsError::MarkerNotInMap {
                frame: label.to_string(),
                ids: detections.iter().map(|d| d.id as usize).collect(),
                map_ids: self.t_nav_marker.keys().copied().collect(),
            });
        }
        Ok(mapped)
    }

    /// Every mapped corner in the navigation frame with its pixel, and the camera pose of
    /// the single-marker (IPPE) pose with the smallest reprojection error.
    fn correspondences(
        &self,
        label: &str,
        mapped: &[(&TagDetection, &Isometry3<f64>)],
        intr: &CameraIntrinsics,
    ) -> Result<Correspondences> {
        let mut best: Option<(f64, Isometry3<f64>)> = None;
        let mut points: Vec<Point3<f64>> = Vec::new();
        let mut pixels: Vec<Point2<f64>> = Vec::new();
        for (d, t_nav_marker) in mapped {
            let mp = self
                .estimator
                .marker_pose(d, intr)
                .map_err(with_frame(label))?;
            let t_cam_nav = mp.t_cam_marker * t_nav_marker.inverse();
            let better = match &best {
                None => true,
                Some(b) => mp.reprojection_rms_px < b.0,
            };
            if better {
                best = Some((mp.reprojection_rms_px, t_cam_nav));
            }
            for (c, px) in marker_corners(self.estimator.size_m)
                .iter()
                .zip(&d.corners_cv())
            {
                points.push(*t_nav_marker * c);
                pixels.push(*px);
            }
        }
        let (_, t_cam_nav) = best.ok_or_else(|| TagsError::PoseFailed {
            frame: label.to_string(),
            reason: "no marker pose".into(),
        })?;
        Ok(Correspondences {
            points,
            pixels,
            t_cam_nav,
        })
    }

    /// The best single-marker pose, refined jointly over all corners when `markers` > 1
    /// and the refinement lowers the reprojection RMS; with that RMS \[px\].
    fn refined_pose(
        &self,
        label: &str,
        c: &Correspondences,
        markers: usize,
        intr: &CameraIntrinsics,
    ) -> Result<(Isometry3<f64>, f64)> {
        let mut t_cam_nav = c.t_cam_nav;
        let mut rms = reprojection_rms(&c.points, &c.pixels, &t_cam_nav, intr)?;
        if markers > 1 {
            let refined = self
                .estimator
                .refine(&c.points, &c.pixels, &t_cam_nav, intr)
                .map_err(with_frame(label))?;
            let r = reprojection_rms(&c.points, &c.pixels, &refined, intr)?;
            if r <= rms {
                t_cam_nav = refined;
                rms = r;
            }
        }
        Ok((t_cam_nav, rms))
    }

    /// Run over every frame of `source`. Frames without tags are skipped and listed;
    /// a frame whose tags are all missing from the map is an error, as is a sequence
    /// that yields no pose; frames whose pose fails are listed in `rejected_frames`. `progress` is called after each frame with (done, total hint).
    pub fn run(
        &self,
        source: &mut FrameSource,
        detector: &mut TagDetector,
        intr: &CameraIntrinsics,
        mut progress: impl FnMut(usize),
    ) -> Result<CameraTrajectory> {
        let mut out = CameraTrajectory {
            poses: Vec::new(),
            frames: 0,
            frames_without_tags: Vec::new(),
            unmapped_ids: BTreeSet::new(),
            rejected_frames: Vec::new(),
            unreadable_frames: Vec::new(),
        };
        let mut last_label = String::new();
        let mut first_bad: Option<TagsError> = None;
        source.for_each_checked(self.max_pixels, |frame| {
            out.frames += 1;
            let frame = match frame {
                Ok(frame) => frame,
                Err(bad) => {
                    out.unreadable_frames
                        .push(format!("{}: {}", bad.label, bad.error));
                    first_bad.get_or_insert(bad.error);
                    progress(out.frames);
                    return Ok(());
                }
            };
            last_label.clone_from(&frame.label);
            let dets = detector.detect(&frame.image)?;
            self.add_frame(&mut out, frame.t, frame.label, &dets, intr)?;
            progress(out.frames);
            Ok(())
        })?;
        finish(out, first_bad, last_label)
    }

    /// Adds one read frame's detections to `out`: its unmapped ids, then its pose, its
    /// rejection (pose failures) or its label among the frames without tags.
    fn add_frame(
        &self,
        out: &mut CameraTrajectory,
        t: f64,
        label: String,
        dets: &[TagDetection],
        intr: &CameraIntrinsics,
    ) -> Result<()> {
        for d in dets {
            if !self.t_nav_marker.contains_key(&d.id) {
                out.unmapped_ids.insert(d.id);
            }
        }
        if dets.is_empty() {
            out.frames_without_tags.push(label);
        } else {
            match self.frame_pose(t, &label, dets, intr) {
                Ok(p) => out.poses.push(p),
                Err(TagsError::PoseFailed { frame, reason }) => {
                    out.rejected_frames.push(format!("{frame}: {reason}"))
                }
                Err(e) => return Err(e),
            }
        }
        Ok(())
    }
}

/// The run's result once every frame is read: the first read error when no frame could
/// be read, an error when no frame gave a pose (the rejections, or `last_label`'s lack of
/// tags), else the poses in time order.
fn finish(
    mut out: CameraTrajectory,
    first_bad: Option<TagsError>,
    last_label: String,
) -> Result<CameraTrajectory> {
    if out.unreadable_frames.len() == out.frames {
        if let Some(e) = first_bad {
            return Err(e);
        }
    }
    if out.poses.is_empty() && !out.rejected_frames.is_empty() {
        return Err(TagsError::PoseFailed {
            frame: format!("all {} frames", out.frames),
            reason: out.rejected_frames.join("; "),
        });
    }
    if out.poses.is_empty() {
        return Err(TagsError::NoTagFound {
            frame: if out.frames == 1 {
                last_label
            } else {
                format!("any of the {} frames", out.frames)
            },
        });
    }
    out.poses.sort_by(|a, b| a.t.total_cmp(&b.t));
    Ok(out)
}

/// The mapped corners of one frame and the starting camera pose of their refinement.
struct Correspondences {
    /// Corners in the navigation frame \[m\].
    points: Vec<Point3<f64>>,
    /// Their pixels \[px\] (OpenCV corner order).
    pixels: Vec<Point2<f64>>,
    /// Navigation -> camera frame of the best single-marker pose \[m\].
    t_cam_nav: Isometry3<f64>,
}

/// Names frame `label` in a pose failure (other errors pass unchanged).
fn with_frame(label: &str) -> impl Fn(TagsError) -> TagsError + '_ {
    move |e| match e {
        TagsError::PoseFailed { reason, .. } => TagsError::PoseFailed {
            frame: label.to_string(),
            reason,
        },
        e => e,
    }
}

impl CameraTrajectory {
    /// The poses as TUM text: `t x y z qx qy qz qw` per line (camera in the navigation
    /// frame, Hamilton quaternion camera -> navigation).
    pub fn to_tum(&self) -> String {
        let mut s = String::from("# timestamp tx ty tz qx qy qz qw (camera in navigation frame)\n");
        for p in &self.poses {
            let t = p.t_nav_cam.translation.vector;
            let q = p.t_nav_cam.rotation;
            let _ = writeln!(
                s,
                "{:.6} {:.9} {:.9} {:.9} {:.9} {:.9} {:.9} {:.9}",
                p.t, t.x, t.y, t.z, q.i, q.j, q.k, q.w
            );
        }
        s
    }

    /// Write [`Self::to_tum`] atomically.
    pub fn write_tum(&self, path: &Path) -> Result<()> {
        write_bytes_atomic(path, self.to_tum().as_bytes()).map_err(TagsError::write(path))
    }
}

impl CameraGroundTruth {
    /// From a surveyed marker map (footmark-survey) and the tag size \[m\].
    pub fn from_map(map: &footmark_survey::MarkerMap, size_m: f64) -> Result<Self> {
        Ok(Self {
            estimator: PoseEstimator::new(size_m)?,
            t_nav_marker: map.markers.iter().map(|m| (m.id, m.t_nav_marker)).collect(),
            max_reprojection_px: DEFAULT_MAX_REPROJECTION_PX,
            max_pixels: crate::image::DEFAULT_MAX_PIXELS,
        })
    }
}
