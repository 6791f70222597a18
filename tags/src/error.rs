//! The error type of footmark-tags: every failure names the file, field or marker involved.

use std::path::PathBuf;

/// Everything that can go wrong in sheets, detection, intrinsics and camera poses.
#[derive(Debug, thiserror::Error)]
pub enum TagsError {
    /// A tag id outside the family (tag36h11 has ids 0..=586).
    #[error("tag id {id} is not in tag36h11 (valid ids: 0-{max})")]
    BadTagId {
        /// The requested id.
        id: u32,
        /// The largest valid id.
        max: u32,
    },
    /// An id list such as `0-5,7` that does not parse.
    #[error("bad tag id list '{text}': {reason}")]
    BadIdList {
        /// The text given.
        text: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A physical size, decimation or other parameter out of range.
    #[error("bad parameter {name} = {value}: {reason}")]
    BadParameter {
        /// Parameter name.
        name: &'static str,
        /// Value given (as text).
        value: String,
        /// The constraint it breaks.
        reason: &'static str,
    },
    /// An image file that could not be read or decoded.
    #[error("{path}: cannot read the image: {reason}")]
    UnreadableImage {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// No tag of the family was found in a frame.
    #[error("no tag36h11 tag found in {frame}")]
    NoTagFound {
        /// File name or `video.mp4 frame 12`.
        frame: String,
    },
    /// Tags were found, but none of their ids is in the marker map.
    #[error(
        "tag id(s) {ids:?} seen in {frame} are missing from the marker map (map ids: {map_ids:?})"
    )]
    MarkerNotInMap {
        /// Where the tags were seen.
        frame: String,
        /// The ids detected.
        ids: Vec<usize>,
        /// The ids the map holds.
        map_ids: Vec<u32>,
    },
    /// Camera intrinsics that do not parse or make no sense.
    #[error("bad camera intrinsics in {path}: {reason}")]
    BadIntrinsics {
        /// The intrinsics file (or `<memory>`).
        path: PathBuf,
        /// What is wrong.
        reason: String,
    },
    /// A pose could not be computed (degenerate corners, solver failure).
    #[error("pose estimation failed in {frame}: {reason}")]
    PoseFailed {
        /// Where.
        frame: String,
        /// Why.
        reason: String,
    },
    /// A video or image folder that could not be opened.
    #[error("cannot open input {path}: {reason}")]
    BadInput {
        /// The path.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// Writing an output file failed.
    #[error("cannot write {path}: {cause}")]
    Write {
        /// The output path.
        path: PathBuf,
        /// The I/O error (in the message, not repeated as a source).
        cause: std::io::Error,
    },
    /// SVG to PDF conversion failed.
    #[error("cannot convert sheet of tag {id} to PDF: {reason}")]
    Pdf {
        /// The tag id.
        id: u32,
        /// Why.
        reason: String,
    },
    /// The AprilTag library failed (allocation of a detector or image).
    #[error("AprilTag library: {0}")]
    AprilTag(String),
    /// An OpenCV call failed.
    #[error("OpenCV {context}: {cause}")]
    OpenCv {
        /// What was being done.
        context: String,
        /// The OpenCV error (in the message, not repeated as a source).
        cause: opencv::Error,
    },
}

impl TagsError {
    /// The [`TagsError::Write`] of an output `path`, for `map_err` (e.g. around
    /// `footmark_core::atomic::write_bytes_atomic`).
    pub fn write(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> TagsError + '_ {
        move |cause| TagsError::Write {
            path: path.to_path_buf(),
            cause,
        }
    }
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, TagsError>;

/// Attach context to an OpenCV error.
pub(crate) fn cv<T>(r: opencv::Result<T>, context: impl Into<String>) -> Result<T> {
    r.map_err(|cause| TagsError::OpenCv {
        context: context.into(),
        cause,
    })
}
