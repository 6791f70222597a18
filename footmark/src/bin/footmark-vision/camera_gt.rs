//! `footmark camera-gt`: camera poses in the navigation frame from AprilTags and a
//! surveyed marker map, written as a TUM trajectory.

use crate::detect_tags::DetectorArgs;
use crate::json_out::print_json;
use anyhow::Context;
use footmark_survey::MarkerMap;
use footmark_tags::frames::FrameSource;
use footmark_tags::{CameraGroundTruth, CameraIntrinsics};
use serde_json::json;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Example:\n  footmark camera-gt --map map.json --intrinsics cam.yaml frames/ --out cam.tum --json\n  footmark camera-gt --map map.json --intrinsics cam.json walk.mp4 --out cam.tum\n\nINPUT is an image, a folder of .jpg/.png images (sorted by name; numeric names are times in\nseconds, else frame index / --fps) or a video file. Each output line is\n`t x y z qx qy qz qw`: the camera (OpenCV frame: x right, y down, z forward) in the\nnavigation frame of the map. Frames without tags are skipped and counted."
)]
pub struct Args {
    /// Image, image folder or video
    pub input: PathBuf,
    /// Marker map JSON (from `footmark survey`)
    #[arg(long)]
    pub map: PathBuf,
    /// Camera intrinsics: OpenCV calibration .yaml/.yml/.xml, or .json {fx, fy, cx, cy, distortion}
    #[arg(long)]
    pub intrinsics: PathBuf,
    /// Output TUM trajectory
    #[arg(long)]
    pub out: PathBuf,
    /// Edge of the tags' black square \[m\]
    #[arg(long, default_value_t = 0.28)]
    pub size: f64,
    /// Largest accepted RMS reprojection error of a frame \[px\]; worse frames are rejected
    #[arg(long, default_value_t = footmark_tags::gt::DEFAULT_MAX_REPROJECTION_PX)]
    pub max_reprojection: f64,
    /// Frame rate \[Hz\] for image folders whose file names are not times
    #[arg(long, default_value_t = 30.0)]
    pub fps: f64,
    #[command(flatten)]
    pub detector: DetectorArgs,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let map = MarkerMap::load(&a.map)?; // the error names the file
    let intr = CameraIntrinsics::read(&a.intrinsics)?;
    let mut gt = CameraGroundTruth::from_map(&map, a.size)?;
    gt.max_reprojection_px = a.max_reprojection;
    gt.max_pixels = a.detector.max_pixels;
    let mut det = a.detector.build(true)?;
    let mut src = FrameSource::open(&a.input, a.fps)?;
    let bar = footmark_core::progress::with_template(
        footmark_core::progress::bar(src.len_hint()),
        "{msg} [{bar:40}] {pos}/{len} ({eta})",
    );
    bar.set_message("camera-gt");
    let traj = gt
        .run(&mut src, &mut det, &intr, |n| bar.set_position(n as u64))
        .with_context(|| format!("camera poses from {}", a.input.display()))?;
    bar.finish_and_clear();
    traj.write_tum(&a.out)?;
    let mut rms: Vec<f64> = traj.poses.iter().map(|p| p.reprojection_rms_px).collect();
    rms.sort_by(f64::total_cmp);
    let median = rms.get(rms.len() / 2).copied().unwrap_or(f64::NAN);
    let max = rms.last().copied().unwrap_or(f64::NAN);
    for r in &traj.rejected_frames {
        errln!("footmark: warning: frame rejected: {r}");
    }
    for r in &traj.unreadable_frames {
        errln!("footmark: warning: frame skipped: {r}");
    }
    if !traj.unmapped_ids.is_empty() {
        errln!(
            "footmark: warning: tag ids not in the map were ignored: {:?}",
            traj.unmapped_ids
        );
    }
    if a.json {
        print_json(&json!({
            "input": a.input.display().to_string(),
            "out": a.out.display().to_string(),
            "frames": traj.frames,
            "poses": traj.poses.len(),
            "frames_without_tags": traj.frames_without_tags.len(),
            "unmapped_ids": traj.unmapped_ids,
            "rejected_frames": traj.rejected_frames,
            "unreadable_frames": traj.unreadable_frames,
            "reprojection_rms_px": { "median": median, "max": max },
        }))
    } else {
        outln!(
            "{}: {} poses from {} frames ({} without tags, {} unreadable), reprojection RMS median {median:.3} px, max {max:.3} px",
            a.out.display(),
            traj.poses.len(),
            traj.frames,
            traj.frames_without_tags.len(),
            traj.unreadable_frames.len()
        )?;
        Ok(())
    }
}
