//! Frame sources for camera ground truth: one image, a folder of images (sorted by name),
//! or a video file (OpenCV VideoCapture).

use crate::error::{cv, Result, TagsError};
use crate::image::GrayImage;
use opencv::core::{Mat, MatTraitConst};
use opencv::videoio::{self, VideoCapture, VideoCaptureTrait, VideoCaptureTraitConst};
use std::path::{Path, PathBuf};

/// Extensions read as still images.
pub const IMAGE_EXTENSIONS: [&str; 3] = ["jpg", "jpeg", "png"];

fn is_image(p: &Path) -> bool {
    p.extension()
        .and_then(|e| e.to_str())
        .map(|e| IMAGE_EXTENSIONS.contains(&e.to_ascii_lowercase().as_str()))
        .unwrap_or(false)
}

/// One frame: its time \[s\], a label for messages, and the grey pixels.
#[derive(Debug, Clone)]
pub struct Frame {
    /// Time stamp \[s\]: the file stem when every stem of a folder is a number (seconds),
    /// else index / fps; for a video, frame index / the container's frame rate.
    pub t: f64,
    /// `file.jpg` or `video.mp4 frame 12`.
    pub label: String,
    /// Pixels.
    pub image: GrayImage,
}

/// Where the frames come from.
#[derive(Debug)]
pub enum FrameSource {
    /// Still images in time order, with their time stamps \[s\].
    Images(Vec<(f64, PathBuf)>),
    /// A video file.
    Video {
        /// The file.
        path: PathBuf,
        /// The open capture.
        capture: VideoCapture,
        /// Frames per second of the container.
        fps: f64,
        /// Next frame index.
        index: usize,
    },
}

/// A frame that could not be used: its label and why.
#[derive(Debug)]
pub struct BadFrame {
    /// File name, or "video frame N".
    pub label: String,
    /// The cause (names the file).
    pub error: TagsError,
}

impl FrameSource {
    /// Open `path`: a folder of JPEG/PNG images, one image, or a video. `fps` \[Hz\] times
    /// image folders whose names are not numbers.
    pub fn open(path: &Path, fps: f64) -> Result<Self> {
        let bad = |reason: String| TagsError::BadInput {
            path: path.to_path_buf(),
            reason,
        };
        if !(fps.is_finite() && fps > 0.0) {
            return Err(TagsError::BadParameter {
                name: "fps",
                value: fps.to_string(),
                reason: "must be positive",
            });
        }
        let meta = std::fs::metadata(path).map_err(|e| bad(e.to_string()))?;
        if meta.is_dir() {
            let mut files: Vec<PathBuf> = std::fs::read_dir(path)
                .map_err(|e| bad(e.to_string()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_file() && is_image(p))
                .collect();
            files.sort();
            if files.is_empty() {
                return Err(bad("folder holds no .jpg, .jpeg or .png image".into()));
            }
            let stems: Option<Vec<f64>> = files
                .iter()
                .map(|p| {
                    p.file_stem()?
                        .to_str()?
                        .parse::<f64>()
                        .ok()
                        .filter(|v| v.is_finite())
                })
                .collect();
            let timed = match stems {
                Some(ts) => {
                    let mut v: Vec<(f64, PathBuf)> = ts.into_iter().zip(files).collect();
                    v.sort_by(|a, b| a.0.total_cmp(&b.0));
                    v
                }
                None => files
                    .into_iter()
                    .enumerate()
                    .map(|(i, p)| (i as f64 / fps, p))
                    .collect(),
            };
            return Ok(Self::Images(timed));
        }
        if is_image(path) {
            return Ok(Self::Images(vec![(0.0, path.to_path_buf())]));
        }
        let name = path
            .to_str()
            .ok_or_else(|| bad("path is not valid UTF-8".into()))?;
        let capture =
            VideoCapture::from_file(name, videoio::CAP_ANY).map_err(|e| bad(e.to_string()))?;
        if !capture.is_opened().unwrap_or(false) {
            return Err(bad(
                "not an image, an image folder or a video OpenCV can open".into(),
            ));
        }
        let vfps = capture.get(videoio::CAP_PROP_FPS).unwrap_or(0.0);
        let fps = if vfps.is_finite() && vfps > 0.0 {
            vfps
        } else {
            fps
        };
        Ok(Self::Video {
            path: path.to_path_buf(),
            capture,
            fps,
            index: 0,
        })
    }

    /// Number of frames if known (image folders; videos as reported by the container).
    pub fn len_hint(&self) -> Option<usize> {
        match self {
            Self::Images(v) => Some(v.len()),
            Self::Video { capture, .. } => capture
                .get(videoio::CAP_PROP_FRAME_COUNT)
                .ok()
                .filter(|n| n.is_finite() && *n > 0.0)
                .map(|n| n as usize),
        }
    }

    /// Visit every frame in order; `f` may stop early by returning an error. An
    /// unreadable frame ends the visit with its error (see [`FrameSource::for_each_checked`]).
    pub fn for_each(&mut self, mut f: impl FnMut(Frame) -> Result<()>) -> Result<()> {
        self.for_each_checked(crate::image::DEFAULT_MAX_PIXELS, |r| match r {
            Ok(frame) => f(frame),
            Err(BadFrame { error, .. }) => Err(error),
        })
    }

    /// Visit every frame in order, each decoded within `max_pixels` (and at least
    /// [`crate::image::MIN_FRAME_PX`] in both dimensions); a frame that cannot be read or
    /// is out of those bounds is passed to `f` as a [`BadFrame`], so that the caller can
    /// report and skip it. `f` may stop early by returning an error.
    pub fn for_each_checked(
        &mut self,
        max_pixels: u64,
        mut f: impl FnMut(std::result::Result<Frame, BadFrame>) -> Result<()>,
    ) -> Result<()> {
        match self {
            Self::Images(v) => {
                for (t, p) in v.iter() {
                    let label = p
                        .file_name()
                        .map(|n| n.to_string_lossy().into_owned())
                        .unwrap_or_else(|| p.display().to_string());
                    match GrayImage::read_limited(p, max_pixels) {
                        Ok(image) => f(Ok(Frame {
                            t: *t,
                            label,
                            image,
                        }))?,
                        Err(error) => f(Err(BadFrame { label, error }))?,
                    }
                }
                Ok(())
            }
            Self::Video {
                path,
                capture,
                fps,
                index,
            } => {
                let name = path
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default();
                loop {
                    let mut m = Mat::default();
                    let ok = cv(capture.read(&mut m), format!("reading {}", path.display()))?;
                    if !ok || m.empty() {
                        return Ok(());
                    }
                    let t = *index as f64 / *fps;
                    let label = format!("{name} frame {index}");
                    *index += 1;
                    let checked = GrayImage::from_mat(&m).and_then(|image| {
                        crate::image::check_frame_size(
                            image.width as u64,
                            image.height as u64,
                            max_pixels,
                        )
                        .map(|()| image)
                        .map_err(|reason| TagsError::UnreadableImage {
                            path: path.clone(),
                            reason: format!("{label}: {reason}"),
                        })
                    });
                    match checked {
                        Ok(image) => f(Ok(Frame { t, label, image }))?,
                        Err(error) => f(Err(BadFrame { label, error }))?,
                    }
                }
            }
        }
    }
}
