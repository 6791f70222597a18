//! 8-bit grey images: loading JPEG/PNG (OpenCV imgcodecs) and conversion from OpenCV matrices.

use crate::error::{cv, Result, TagsError};
use opencv::core::{Mat, MatTraitConst, MatTraitConstManual};
use opencv::{imgcodecs, imgproc};
use std::path::Path;

/// A grey image, row-major, one byte per pixel, `data.len() == width * height`.
/// Pixel (x, y) has its centre at (x, y) in image coordinates \[px\], x right, y down.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GrayImage {
    /// Width \[px\].
    pub width: usize,
    /// Height \[px\].
    pub height: usize,
    /// Pixels, `data[y * width + x]`.
    pub data: Vec<u8>,
}

/// Smallest width and height of a frame that can hold a tag36h11 marker \[px\]: its
/// 8 x 8 cells (black border included) need at least one pixel each. Smaller frames are
/// refused (the AprilTag library crashes on images 2 px high or less).
pub const MIN_FRAME_PX: usize = 8;

/// Default pixel budget of one image: width x height above this is refused before the
/// image is decoded (a 50 MP photo fits; 20000 x 20000 would need 400 MB of grey pixels).
pub const DEFAULT_MAX_PIXELS: u64 = 64_000_000;

/// Checks `width x height` against [`MIN_FRAME_PX`] and `max_pixels`; the reason if not.
pub fn check_frame_size(
    width: u64,
    height: u64,
    max_pixels: u64,
) -> std::result::Result<(), String> {
    let min = MIN_FRAME_PX as u64;
    if width < min || height < min {
        return Err(format!(
            "{width} x {height} px is smaller than a tag could be ({min} x {min} px at least)"
        ));
    }
    if width.saturating_mul(height) > max_pixels {
        return Err(format!(
            "{width} x {height} px = {} pixels is above the pixel budget of {max_pixels} \
             (raise it with --max-pixels)",
            width.saturating_mul(height)
        ));
    }
    Ok(())
}

/// Why a file with a readable header does not decode, from its bytes: a JPEG whose last
/// scan (the last SOS marker, FF DA) is followed by no end-of-image marker (FF D9) or a PNG
/// without its IEND chunk is truncated. Entropy-coded data never hold FF DA or FF D9 (an FF
/// there is stuffed as FF 00), and an EXIF thumbnail's markers come before the main scan,
/// so bytes a camera appends after the end-of-image marker do not count as truncation.
fn truncation(bytes: &[u8]) -> Option<&'static str> {
    let find_last = |pat: &[u8]| bytes.windows(pat.len()).rposition(|w| w == pat);
    if bytes.starts_with(&[0xFF, 0xD8]) {
        let scan = find_last(&[0xFF, 0xDA]).unwrap_or(0);
        let eoi = find_last(&[0xFF, 0xD9]);
        match eoi {
            Some(e) if e > scan => None,
            _ => Some("truncated: the JPEG has no end-of-image marker after its last scan"),
        }
    } else if bytes.starts_with(b"\x89PNG") {
        match find_last(b"IEND") {
            Some(_) => None,
            None => Some("truncated: the PNG has no IEND chunk"),
        }
    } else {
        None
    }
}

/// [`truncation`] or, for a file that is whole, why its data may not decode.
fn undecodable(bytes: &[u8]) -> &'static str {
    truncation(bytes).unwrap_or(if bytes.starts_with(&[0xFF, 0xD8]) {
        "corrupt JPEG data"
    } else if bytes.starts_with(b"\x89PNG") {
        "corrupt PNG data"
    } else {
        "corrupt image data"
    })
}

impl GrayImage {
    /// Read a JPEG or PNG file (anything OpenCV's imgcodecs decodes) as grey, within the
    /// default pixel budget ([`DEFAULT_MAX_PIXELS`]).
    pub fn read(path: &Path) -> Result<Self> {
        Self::read_limited(path, DEFAULT_MAX_PIXELS)
    }

    /// Read a JPEG or PNG file as grey. The dimensions are read from the file header
    /// first: an image smaller than [`MIN_FRAME_PX`] or with more than `max_pixels`
    /// pixels is refused before it is decoded.
    pub fn read_limited(path: &Path, max_pixels: u64) -> Result<Self> {
        let bad = |reason: String| TagsError::UnreadableImage {
            path: path.to_path_buf(),
            reason,
        };
        let meta = std::fs::metadata(path).map_err(|e| bad(e.to_string()))?;
        if !meta.is_file() {
            return Err(bad("not a file".into()));
        }
        let dims = imagesize::size(path)
            .map_err(|_| bad("not a decodable image (JPEG or PNG expected)".into()))?;
        check_frame_size(dims.width as u64, dims.height as u64, max_pixels).map_err(bad)?;
        let name = path
            .to_str()
            .ok_or_else(|| bad("path is not valid UTF-8".into()))?;
        // a cut file is refused before the decoder sees it: libjpeg decodes what is there,
        // fills the rest with grey and only warns
        let bytes = std::fs::read(path).map_err(|e| bad(e.to_string()))?;
        if let Some(why) = truncation(&bytes) {
            return Err(bad(format!(
                "its header says {} x {} px, but the file ends early ({why}; {} bytes)",
                dims.width,
                dims.height,
                bytes.len()
            )));
        }
        let mat =
            imgcodecs::imread(name, imgcodecs::IMREAD_GRAYSCALE).map_err(|e| bad(e.to_string()))?;
        if mat.empty() {
            // the header was read: the image data are what is broken
            return Err(bad(format!(
                "its header says {} x {} px, but the image data do not decode ({}; {} bytes)",
                dims.width,
                dims.height,
                undecodable(&bytes),
                meta.len()
            )));
        }
        let img = Self::from_mat(&mat).map_err(|e| bad(e.to_string()))?;
        check_frame_size(img.width as u64, img.height as u64, max_pixels).map_err(bad)?;
        Ok(img)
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
