//! Synthetic camera views of a tag (for validation): the tag pattern is warped into a
//! pinhole camera with a known pose (OpenCV warpPerspective, 4x supersampled, then
//! area-averaged), on a mid-grey background.

use crate::camera::CameraIntrinsics;
use crate::error::{cv, Result, TagsError};
use crate::family::{tag36h11_pattern, BLACK_CELLS, TOTAL_CELLS};
use crate::image::GrayImage;
use nalgebra::{Isometry3, Matrix3};
use opencv::core::{Mat, Scalar, Size, BORDER_CONSTANT, CV_8U};
use opencv::imgproc;

/// Texture pixels per tag cell.
const PPC: usize = 64;
/// Supersampling factor.
const SS: f64 = 4.0;

/// Render tag `id` (black square edge `size_m` \[m\]) seen by a distortion-free camera
/// `intr` at `t_cam_marker` (marker frame -> camera frame), `width` x `height` px.
pub fn render_tag_view(
    id: u32,
    size_m: f64,
    intr: &CameraIntrinsics,
    t_cam_marker: &Isometry3<f64>,
    width: usize,
    height: usize,
) -> Result<GrayImage> {
    if !intr.distortion.iter().all(|d| *d == 0.0) {
        return Err(TagsError::BadParameter {
            name: "distortion",
            value: format!("{:?}", intr.distortion),
            reason: "rendering supports distortion-free cameras only",
        });
    }
    let tex = texture(id)?;
    let h = homography(size_m, intr, t_cam_marker);
    let hm = cv(
        Mat::from_slice_2d(&[
            [h[(0, 0)], h[(0, 1)], h[(0, 2)]],
            [h[(1, 0)], h[(1, 1)], h[(1, 2)]],
            [h[(2, 0)], h[(2, 1)], h[(2, 2)]],
        ]),
        "homography",
    )?;
    let small = warp_area_averaged(&tex, &hm, width, height)?;
    GrayImage::from_mat(&small)
}

/// The pattern of tag `id` as a texture of `PPC` pixels per cell (white quiet border
/// included; 255 white, 0 black).
fn texture(id: u32) -> Result<Mat> {
    let pattern = tag36h11_pattern(id)?;
    let n = TOTAL_CELLS * PPC;
    let mut tex = vec![255u8; n * n];
    for (r, row) in pattern.cells.iter().enumerate() {
        for (c, black) in row.iter().enumerate() {
            if *black {
                for y in r * PPC..(r + 1) * PPC {
                    tex[y * n + c * PPC..y * n + (c + 1) * PPC].fill(0);
                }
            }
        }
    }
    GrayImage {
        width: n,
        height: n,
        data: tex,
    }
    .to_mat()
}

/// Texture pixel -> supersampled image pixel for a tag of black-square edge `size_m` \[m\]
/// at `t_cam_marker` in the pinhole camera `intr`.
fn homography(size_m: f64, intr: &CameraIntrinsics, t_cam_marker: &Isometry3<f64>) -> Matrix3<f64> {
    // texture pixel (u, v) (centres at integers) -> marker (x, y, 1) [m]
    let k = size_m / (BLACK_CELLS * PPC) as f64;
    let u0 = PPC as f64 - 0.5;
    let v0 = ((1 + BLACK_CELLS) * PPC) as f64 - 0.5;
    let a = Matrix3::new(k, 0.0, -k * u0, 0.0, -k, k * v0, 0.0, 0.0, 1.0);
    let r = t_cam_marker.rotation.to_rotation_matrix();
    let t = t_cam_marker.translation.vector;
    let rt = Matrix3::from_columns(&[r.matrix().column(0).into(), r.matrix().column(1).into(), t]);
    // supersampled pixel centres: u_ss = SS * u + (SS - 1) / 2
    let o = (SS - 1.0) / 2.0;
    let s = Matrix3::new(SS, 0.0, o, 0.0, SS, o, 0.0, 0.0, 1.0);
    s * intr.k() * rt * a
}

/// `tex` warped by `hm` into an image `SS` times `width` x `height` on mid grey, then
/// area-averaged down to `width` x `height` px.
fn warp_area_averaged(tex: &Mat, hm: &Mat, width: usize, height: usize) -> Result<Mat> {
    let mut big = Mat::default();
    let big_size = Size::new((width as f64 * SS) as i32, (height as f64 * SS) as i32);
    cv(
        imgproc::warp_perspective(
            tex,
            &mut big,
            hm,
            big_size,
            imgproc::INTER_LINEAR,
            BORDER_CONSTANT,
            Scalar::all(128.0),
        ),
        "warpPerspective",
    )?;
    let mut small = Mat::default();
    cv(
        imgproc::resize(
            &big,
            &mut small,
            Size::new(width as i32, height as i32),
            0.0,
            0.0,
            imgproc::INTER_AREA,
        ),
        "resize",
    )?;
    let _ = CV_8U;
    Ok(small)
}
