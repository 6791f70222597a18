//! Camera intrinsics: pinhole matrix and OpenCV distortion coefficients, read from
//! OpenCV's calibration YAML/XML (`camera_matrix`, `distortion_coefficients`,
//! `image_width`, `image_height`) or from a plain JSON object.

use crate::error::{cv, Result, TagsError};
use nalgebra::Matrix3;
use opencv::core::{FileNodeTraitConst, FileStorage, FileStorageTraitConst, Mat, MatTraitConst};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Pinhole intrinsics \[px\] with OpenCV's distortion model (k1, k2, p1, p2[, k3[, k4, k5, k6 ...]]).
/// Camera frame: OpenCV's, x right, y down, z along the optical axis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CameraIntrinsics {
    /// Focal length along x \[px\].
    pub fx: f64,
    /// Focal length along y \[px\].
    pub fy: f64,
    /// Principal point x \[px\].
    pub cx: f64,
    /// Principal point y \[px\].
    pub cy: f64,
    /// Distortion coefficients (0, 4, 5, 8, 12 or 14 of them), dimensionless.
    #[serde(default)]
    pub distortion: Vec<f64>,
    /// Image width \[px\], if known.
    #[serde(default)]
    pub width: Option<u32>,
    /// Image height \[px\], if known.
    #[serde(default)]
    pub height: Option<u32>,
}

impl CameraIntrinsics {
    /// Intrinsics without distortion.
    pub fn pinhole(fx: f64, fy: f64, cx: f64, cy: f64) -> Self {
        Self {
            fx,
            fy,
            cx,
            cy,
            distortion: Vec::new(),
            width: None,
            height: None,
        }
    }

    /// The camera matrix K \[px\].
    pub fn k(&self) -> Matrix3<f64> {
        Matrix3::new(self.fx, 0.0, self.cx, 0.0, self.fy, self.cy, 0.0, 0.0, 1.0)
    }

    /// Check the values; `path` names the source in the error.
    pub fn validate(&self, path: &Path) -> Result<()> {
        let bad = |reason: String| TagsError::BadIntrinsics {
            path: path.to_path_buf(),
            reason,
        };
        for (name, v) in [("fx", self.fx), ("fy", self.fy)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(bad(format!(
                    "{name} = {v} must be a positive number of pixels"
                )));
            }
        }
        for (name, v) in [("cx", self.cx), ("cy", self.cy)] {
            if !v.is_finite() {
                return Err(bad(format!("{name} = {v} must be finite")));
            }
        }
        if ![0, 4, 5, 8, 12, 14].contains(&self.distortion.len()) {
            return Err(bad(format!(
                "distortion has {} coefficients; OpenCV takes 4, 5, 8, 12 or 14",
                self.distortion.len()
            )));
        }
        if let Some(i) = self.distortion.iter().position(|v| !v.is_finite()) {
            return Err(bad(format!("distortion coefficient {i} is not finite")));
        }
        if self.width == Some(0) || self.height == Some(0) {
            return Err(bad("image width and height must be positive".into()));
        }
        Ok(())
    }

    /// Read intrinsics: `.json` as the JSON form of this type, `.yaml`/`.yml`/`.xml` as
    /// OpenCV calibration output.
    pub fn read(path: &Path) -> Result<Self> {
        let bad = |reason: String| TagsError::BadIntrinsics {
            path: path.to_path_buf(),
            reason,
        };
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase())
            .unwrap_or_default();
        let intr = match ext.as_str() {
            "json" => {
                let text = std::fs::read_to_string(path).map_err(|e| bad(e.to_string()))?;
                serde_json::from_str::<Self>(&text).map_err(|e| bad(e.to_string()))?
            }
            "yaml" | "yml" | "xml" => Self::read_opencv(path)?,
            _ => {
                return Err(bad(
                    "unknown extension: expected .json, or .yaml/.yml/.xml (OpenCV)".into(),
                ))
            }
        };
        intr.validate(path)?;
        Ok(intr)
    }

    fn read_opencv(path: &Path) -> Result<Self> {
        let bad = |reason: String| bad_intrinsics(path, reason);
        let fs = open_storage(path)?;
        let k = storage_mat(&fs, path, &["camera_matrix", "cameraMatrix", "K"])?
            .ok_or_else(|| bad("no camera_matrix".into()))?;
        if k.rows() != 3 || k.cols() != 3 {
            return Err(bad(format!(
                "camera_matrix is {}x{}, expected 3x3",
                k.rows(),
                k.cols()
            )));
        }
        let kv = mat_values(&k, path, "camera_matrix")?;
        let keys = ["distortion_coefficients", "dist_coeffs", "distCoeffs", "D"];
        let distortion = match storage_mat(&fs, path, &keys)? {
            Some(d) => mat_values(&d, path, "distortion_coefficients")?,
            None => Vec::new(),
        };
        if kv[1].abs() > 1e-9
            || kv[3].abs() > 1e-12
            || kv[6].abs() > 1e-12
            || kv[7].abs() > 1e-12
            || (kv[8] - 1.0).abs() > 1e-9
        {
            return Err(bad(
                "camera_matrix is not of the form [fx 0 cx; 0 fy cy; 0 0 1]".into(),
            ));
        }
        Ok(Self {
            fx: kv[0],
            fy: kv[4],
            cx: kv[2],
            cy: kv[5],
            distortion,
            width: storage_u32(&fs, "image_width"),
            height: storage_u32(&fs, "image_height"),
        })
    }
}

/// [`TagsError::BadIntrinsics`] of the file `path`.
fn bad_intrinsics(path: &Path, reason: String) -> TagsError {
    TagsError::BadIntrinsics {
        path: path.to_path_buf(),
        reason,
    }
}

/// Opens `path` as OpenCV FileStorage, checking first that it is readable and not empty.
fn open_storage(path: &Path) -> Result<FileStorage> {
    let bad = |reason: String| bad_intrinsics(path, reason);
    // FileStorage aborts loudly on some malformed input; check readability first.
    let text = std::fs::read(path).map_err(|e| bad(e.to_string()))?;
    if text.is_empty() {
        return Err(bad("file is empty".into()));
    }
    let name = path
        .to_str()
        .ok_or_else(|| bad("path is not valid UTF-8".into()))?;
    let fs = FileStorage::new_def(name, opencv::core::FileStorage_Mode::READ as i32)
        .map_err(|e| bad(format!("not OpenCV FileStorage: {e}")))?;
    if !fs.is_opened().unwrap_or(false) {
        return Err(bad("OpenCV cannot open it as FileStorage".into()));
    }
    Ok(fs)
}

/// The matrix under the first of `keys` that `fs` holds (`path` names the file in errors).
fn storage_mat(fs: &FileStorage, path: &Path, keys: &[&str]) -> Result<Option<Mat>> {
    for k in keys {
        let node = cv(fs.get(k), "reading intrinsics")?;
        if !node.empty().unwrap_or(true) {
            let m = node
                .mat()
                .map_err(|e| bad_intrinsics(path, format!("{k}: {e}")))?;
            return Ok(Some(m));
        }
    }
    Ok(None)
}

/// The entries of `m` as f64, row by row (`key` and `path` name it in errors).
fn mat_values(m: &Mat, path: &Path, key: &str) -> Result<Vec<f64>> {
    let bad = |e: opencv::Error| bad_intrinsics(path, format!("{key}: {e}"));
    let mut f = Mat::default();
    m.convert_to_def(&mut f, opencv::core::CV_64F)
        .map_err(bad)?;
    let mut out = Vec::new();
    for r in 0..f.rows() {
        for c in 0..f.cols() {
            out.push(*f.at_2d::<f64>(r, c).map_err(bad)?);
        }
    }
    Ok(out)
}

/// The non-negative integer under `key`, if `fs` holds one.
fn storage_u32(fs: &FileStorage, key: &str) -> Option<u32> {
    let node = fs.get(key).ok()?;
    if node.empty().unwrap_or(true) {
        return None;
    }
    let v = node.to_i32().ok()?;
    u32::try_from(v).ok()
}
