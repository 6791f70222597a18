//! Tag detection in grey images with the AprilTag library (tag36h11).

use crate::error::{Result, TagsError};
use crate::image::GrayImage;
use nalgebra::Point2;
use serde::Serialize;

/// Parameters of the AprilTag detector (the library's names in brackets).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DetectorConfig {
    /// Quad detection on an image decimated by this factor (`quad_decimate`), >= 1.
    /// Decoding always uses full resolution. Default 1 (best corner accuracy).
    pub decimation: f32,
    /// Snap quad edges to strong gradients (`refine_edges`). Default false: at decimation 1
    /// it biases corners by up to 0.4 px on rendered views (see docs/tags.md); turn it on
    /// with decimation > 1.
    pub refine_edges: bool,
    /// Gaussian blur sigma \[px\] before quad detection (`quad_sigma`). Default 0.
    pub sigma: f32,
    /// Sharpening of the decoded samples (`decode_sharpening`). Default 0.25.
    pub sharpening: f64,
    /// Bit errors corrected (`bits_corrected` of `add_family_bits`), 0..=3. Default 2.
    pub max_hamming: usize,
    /// Worker threads (`nthreads`). Default 1 (deterministic order).
    pub threads: u8,
    /// Refine the four outer corners with OpenCV `cornerSubPix` after the library's quad
    /// fit (window half-size 1/4 of a cell, 2-10 px). Default false (the library's corners).
    pub subpixel: bool,
}

impl Default for DetectorConfig {
    fn default() -> Self {
        Self {
            decimation: 1.0,
            refine_edges: false,
            sigma: 0.0,
            sharpening: 0.25,
            max_hamming: 2,
            threads: 1,
            subpixel: false,
        }
    }
}

/// One detected tag.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TagDetection {
    /// Tag id in tag36h11.
    pub id: u32,
    /// Corners \[px\] in the AprilTag library's order: for the upright tag, bottom-left,
    /// bottom-right, top-right, top-left (counter-clockwise on screen). Serialised `[x, y]`.
    pub corners: [Point2<f64>; 4],
    /// Centre \[px\].
    pub center: Point2<f64>,
    /// Decision margin of the decoder (larger = more confident).
    pub decision_margin: f32,
    /// Bits corrected.
    pub hamming: u32,
}

impl TagDetection {
    /// The corners in OpenCV's pixel convention (pixel centres at integer coordinates):
    /// the AprilTag library puts the origin at the top-left corner of the first pixel, so
    /// its coordinates are half a pixel larger (measured on rendered views: exactly 0.5 px
    /// with `refine_edges` off). Used for pose estimation with OpenCV intrinsics.
    pub fn corners_cv(&self) -> [Point2<f64>; 4] {
        self.corners.map(|p| Point2::new(p.x - 0.5, p.y - 0.5))
    }
}

/// A ready AprilTag detector: build once ([`TagDetector::new`]), run on many images.
pub struct TagDetector {
    config: DetectorConfig,
    inner: apriltag::Detector,
}

impl std::fmt::Debug for TagDetector {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("TagDetector")
            .field("config", &self.config)
            .finish()
    }
}

impl TagDetector {
    /// Build a tag36h11 detector with these parameters.
    pub fn new(config: DetectorConfig) -> Result<Self> {
        let bad = |name, value: String, reason| TagsError::BadParameter {
            name,
            value,
            reason,
        };
        if !(config.decimation.is_finite() && config.decimation >= 1.0 && config.decimation <= 16.0)
        {
            return Err(bad(
                "decimation",
                config.decimation.to_string(),
                "must be between 1 and 16",
            ));
        }
        if !(config.sigma.is_finite() && config.sigma >= 0.0 && config.sigma <= 10.0) {
            return Err(bad(
                "sigma",
                config.sigma.to_string(),
                "must be between 0 and 10 px",
            ));
        }
        if !(config.sharpening.is_finite() && config.sharpening >= 0.0 && config.sharpening <= 10.0)
        {
            return Err(bad(
                "sharpening",
                config.sharpening.to_string(),
                "must be between 0 and 10",
            ));
        }
        if config.max_hamming > 3 {
            return Err(bad(
                "max_hamming",
                config.max_hamming.to_string(),
                "must be 0..=3",
            ));
        }
        if config.threads == 0 {
            return Err(bad("threads", "0".into(), "must be at least 1"));
        }
        let mut inner = apriltag::DetectorBuilder::new()
            .add_family_bits(apriltag::Family::tag_36h11(), config.max_hamming)
            .build()
            .map_err(|e| TagsError::AprilTag(e.to_string()))?;
        inner.set_decimation(config.decimation);
        inner.set_refine_edges(config.refine_edges);
        inner.set_sigma(config.sigma);
        inner.set_shapening(config.sharpening);
        inner.set_thread_number(config.threads);
        Ok(Self { config, inner })
    }

    /// The parameters in use.
    pub fn config(&self) -> &DetectorConfig {
        &self.config
    }

    /// Detect tags; sorted by id, then by centre (x, y), for a deterministic order.
    pub fn detect(&mut self, img: &GrayImage) -> Result<Vec<TagDetection>> {
        if img.width == 0 || img.height == 0 || img.data.len() != img.width * img.height {
            return Err(TagsError::BadParameter {
                name: "image",
                value: format!("{}x{} with {} bytes", img.width, img.height, img.data.len()),
                reason: "empty image or size mismatch",
            });
        }
        // The AprilTag library crashes (SIGSEGV) on images 2 px high or less.
        if img.width < crate::image::MIN_FRAME_PX || img.height < crate::image::MIN_FRAME_PX {
            return Err(TagsError::BadParameter {
                name: "image",
                value: format!("{}x{}", img.width, img.height),
                reason: "smaller than a tag could be (8 x 8 px at least)",
            });
        }
        let mut im = apriltag::Image::zeros_with_alignment(
            img.width,
            img.height,
            apriltag::image_buf::DEFAULT_ALIGNMENT_U8,
        )
        .map_err(|e| TagsError::AprilTag(e.to_string()))?;
        let stride = im.stride();
        {
            let buf = im.as_slice_mut();
            for (y, row) in img.data.chunks_exact(img.width).enumerate() {
                buf[y * stride..y * stride + img.width].copy_from_slice(row);
            }
        }
        let mut out: Vec<TagDetection> = self
            .inner
            .detect(&im)
            .iter()
            .map(|d| {
                let c = d.corners();
                let ce = d.center();
                TagDetection {
                    id: u32::try_from(d.id()).unwrap_or(u32::MAX),
                    corners: c.map(|p| Point2::new(p[0], p[1])),
                    center: Point2::new(ce[0], ce[1]),
                    decision_margin: d.decision_margin(),
                    hamming: u32::try_from(d.hamming()).unwrap_or(u32::MAX),
                }
            })
            .collect();
        if self.config.subpixel && !out.is_empty() {
            refine_subpixel(img, &mut out)?;
        }
        out.sort_by(|a, b| {
            a.id.cmp(&b.id)
                .then(a.center.x.total_cmp(&b.center.x))
                .then(a.center.y.total_cmp(&b.center.y))
        });
        Ok(out)
    }
}

/// Refine corners in place with `cornerSubPix` (OpenCV pixel convention inside, the
/// library's convention kept in the result).
fn refine_subpixel(img: &GrayImage, dets: &mut [TagDetection]) -> Result<()> {
    use crate::error::cv;
    use opencv::core::{Point2f, Size, TermCriteria, TermCriteria_Type, Vector};
    let mat = img.to_mat()?;
    for d in dets.iter_mut() {
        let c = d.corners_cv();
        let edge = (0..4)
            .map(|i| (c[(i + 1) % 4] - c[i]).norm())
            .fold(f64::INFINITY, f64::min);
        let cell = edge / crate::family::BLACK_CELLS as f64;
        let half = (cell / 4.0).floor().clamp(2.0, 10.0) as i32;
        let mut pts: Vector<Point2f> = c
            .iter()
            .map(|p| Point2f::new(p.x as f32, p.y as f32))
            .collect();
        let crit = cv(
            TermCriteria::new(
                TermCriteria_Type::COUNT as i32 + TermCriteria_Type::EPS as i32,
                50,
                1e-4,
            ),
            "cornerSubPix criteria",
        )?;
        cv(
            opencv::imgproc::corner_sub_pix(
                &mat,
                &mut pts,
                Size::new(half, half),
                Size::new(-1, -1),
                crit,
            ),
            "cornerSubPix",
        )?;
        for (k, p) in pts.iter().enumerate() {
            let (x, y) = (f64::from(p.x) + 0.5, f64::from(p.y) + 0.5);
            // keep the library's corner when the refinement runs away (more than half a cell)
            if x.is_finite()
                && y.is_finite()
                && (Point2::new(x, y) - d.corners[k]).norm() < cell / 2.0
            {
                d.corners[k] = Point2::new(x, y);
            }
        }
    }
    Ok(())
}
