//! 8-bit grey images: loading JPEG/PNG (OpenCV imgcodecs) and conversion from OpenCV matrices.

use crate::error::{cv, Result, TagsError};
use opencv::core::{Mat, MatTraitConst, MatTraitConstManual};
use opencv::{imgcodecs, imgproc};
use std::path::Path;

/// A grey image, row-major, one byte per pixel, `data.len() == width * height`.
/// Pixel (x, y) has its centre at (x, y) in image coordinates [px], x right, y down.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GrayImage {
    /// Width [px].
    pub width: usize,
    /// Height [px].
    pub height: usize,
    /// Pixels, `data[y * width + x]`.
    pub data: Vec<u8>,
}

impl GrayImage {
    /// Read a JPEG or PNG file (anything OpenCV's imgcodecs decodes) as grey.
    pub fn read(path: &Path) -> Result<Self> {
        let bad = |reason: String| TagsError::UnreadableImage {
            path: path.to_path_buf(),
            reason,
        };
        let meta = std::fs::metadata(path).map_err(|e| bad(e.to_string()))?;
        if !meta.is_file() {
            return Err(bad("not a file".into()));
        }
        let name = path
            .to_str()
            .ok_or_else(|| bad("path is not valid UTF-8".into()))?;
        let mat =
            imgcodecs::imread(name, imgcodecs::IMREAD_GRAYSCALE).map_err(|e| bad(e.to_string()))?;
        if mat.empty() {
            return Err(bad("not a decodable image (JPEG or PNG expected)".into()));
        }
        Self::from_mat(&mat).map_err(|e| bad(e.to_string()))
    }

    /// Convert an OpenCV 8-bit matrix with 1, 3 (BGR) or 4 (BGRA) channels to grey.
    pub fn from_mat(mat: &Mat) -> Result<Self> {
        let grey = match mat.channels() {
            1 => mat.clone(),
            3 | 4 => {
                let mut g = Mat::default();
                let code = if mat.channels() == 3 {
                    imgproc::COLOR_BGR2GRAY
                } else {
                    imgproc::COLOR_BGRA2GRAY
                };
                cv(
                    imgproc::cvt_color_def(mat, &mut g, code),
                    "converting a frame to grey",
                )?;
                g
            }
            n => {
                return Err(TagsError::BadParameter {
                    name: "channels",
                    value: n.to_string(),
                    reason: "expected 1, 3 or 4 channels",
                })
            }
        };
        if grey.depth() != opencv::core::CV_8U {
            return Err(TagsError::BadParameter {
                name: "depth",
                value: grey.depth().to_string(),
                reason: "expected 8-bit pixels",
            });
        }
        let width = usize::try_from(grey.cols()).unwrap_or(0);
        let height = usize::try_from(grey.rows()).unwrap_or(0);
        let mut data = Vec::with_capacity(width * height);
        for r in 0..grey.rows() {
            let row = cv(grey.at_row::<u8>(r), "reading image rows")?;
            data.extend_from_slice(&row[..width]);
        }
        Ok(Self {
            width,
            height,
            data,
        })
    }

    /// An OpenCV single-channel matrix holding a copy of the pixels.
    pub fn to_mat(&self) -> Result<Mat> {
        let rows = i32::try_from(self.height).map_err(|_| TagsError::BadParameter {
            name: "height",
            value: self.height.to_string(),
            reason: "too large",
        })?;
        let m = cv(
            Mat::new_rows_cols_with_data(rows, self.width as i32, &self.data),
            "wrapping an image",
        )?;
        cv(m.try_clone(), "copying an image")
    }
}
