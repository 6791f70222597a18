//! `footmark detect-tags`: AprilTag (tag36h11) detections in a JPEG or PNG image.

use crate::json_out::print_json;
use anyhow::Context;
use footmark_tags::{DetectorConfig, GrayImage, TagDetector, TagsError};
use serde_json::json;
use std::path::PathBuf;

/// Detector options shared by `detect-tags` and `camera-gt`.
#[derive(clap::Args, Debug, Clone)]
pub struct DetectorArgs {
    /// Quad detection on the image decimated by this factor (1 = full resolution)
    #[arg(long, default_value_t = 1.0)]
    pub decimation: f32,
    /// Snap quad edges to image gradients (AprilTag `refine_edges`; useful with decimation > 1)
    #[arg(long)]
    pub refine_edges: bool,
    /// Gaussian blur sigma \[px\] before quad detection
    #[arg(long, default_value_t = 0.0)]
    pub sigma: f32,
    /// Refine corners with OpenCV cornerSubPix after the library's fit (camera-gt: on by default)
    #[arg(long, overrides_with = "no_subpixel")]
    pub subpixel: bool,
    /// Keep the library's corners (detect-tags: the default)
    #[arg(long)]
    pub no_subpixel: bool,
    /// Bit errors corrected (0-3)
    #[arg(long, default_value_t = 2)]
    pub max_hamming: usize,
    /// Pixel budget of one image (width x height, read from the file header before
    /// decoding); larger images are refused. The default fits a 50 MP photo.
    #[arg(long, default_value_t = footmark_tags::image::DEFAULT_MAX_PIXELS)]
    pub max_pixels: u64,
}

impl DetectorArgs {
    /// The detector; `subpixel_default` applies when neither --subpixel nor --no-subpixel is given.
    pub fn build(&self, subpixel_default: bool) -> anyhow::Result<TagDetector> {
        let subpixel = if self.subpixel {
            true
        } else if self.no_subpixel {
            false
        } else {
            subpixel_default
        };
        Ok(TagDetector::new(DetectorConfig {
            subpixel,
            decimation: self.decimation,
            refine_edges: self.refine_edges,
            sigma: self.sigma,
            max_hamming: self.max_hamming,
            ..DetectorConfig::default()
        })?)
    }
}

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Example:\n  footmark detect-tags ../shared/data/apriltag-photos/33369213973_9d9bb4cc96_c.jpg --decimation 1 --json\n\nCorners are in pixels (x right, y down, pixel centres at integers), in the AprilTag\nlibrary's order: bottom-left, bottom-right, top-right, top-left of the upright tag."
)]
pub struct Args {
    /// Image file (JPEG or PNG)
    pub image: PathBuf,
    #[command(flatten)]
    pub detector: DetectorArgs,
    /// Succeed with an empty list when no tag is found (default: an error)
    #[arg(long)]
    pub allow_none: bool,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let img = GrayImage::read_limited(&a.image, a.detector.max_pixels)?;
    let mut det = a.detector.build(false)?;
    let found = det
        .detect(&img)
        .with_context(|| format!("detecting tags in {}", a.image.display()))?;
    if found.is_empty() && !a.allow_none {
        return Err(TagsError::NoTagFound {
            frame: a.image.display().to_string(),
        }
        .into());
    }
    if a.json {
        let dets: Vec<_> = found
            .iter()
            .map(|d| {
                json!({
                    "id": d.id,
                    "corners": d.corners.iter().map(|p| [p.x, p.y]).collect::<Vec<_>>(),
                    "center": [d.center.x, d.center.y],
                    "decision_margin": d.decision_margin,
                    "hamming": d.hamming,
                })
            })
            .collect();
        print_json(&json!({
            "image": a.image.display().to_string(),
            "width": img.width,
            "height": img.height,
            "detector": det.config(),
            "detections": dets,
        }))
    } else {
        outln!("{}: {} tag(s)", a.image.display(), found.len())?;
        for d in &found {
            let c: Vec<String> = d
                .corners
                .iter()
                .map(|p| format!("({:.2}, {:.2})", p.x, p.y))
                .collect();
            outln!(
                "  id {:>3}  margin {:>6.1}  hamming {}  corners {}",
                d.id,
                d.decision_margin,
                d.hamming,
                c.join(" ")
            )?;
        }
        Ok(())
    }
}
