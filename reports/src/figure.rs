//! The rendered figure and helpers shared by the figure modules.

use crate::error::ReportError;
use nalgebra::Vector3;
use serde::Serialize;

/// One rendered figure: the SVG text and the words a reader (or a test) looks for.
#[derive(Debug, Clone, Serialize)]
pub struct Figure {
    /// File stem, e.g. `fig5a_mocap_trajectory`.
    pub name: String,
    /// Title drawn above the plot.
    pub title: String,
    /// Axis descriptions drawn on the plot (with units).
    pub axis_labels: Vec<String>,
    /// Caption for the report (not drawn into the SVG).
    pub caption: String,
    /// The SVG document.
    #[serde(skip)]
    pub svg: String,
}

/// Maps a plotters error of figure `name` to [`ReportError::Draw`].
pub(crate) fn de<E: std::fmt::Debug>(name: &str, e: E) -> ReportError {
    ReportError::Draw {
        figure: name.to_string(),
        message: format!("{e:?}"),
    }
}

/// Axis-aligned bounds [m or the plotted unit] of finite points.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bounds {
    pub x0: f64,
    pub x1: f64,
    pub y0: f64,
    pub y1: f64,
}

impl Bounds {
    pub fn empty() -> Self {
        Bounds {
            x0: f64::INFINITY,
            x1: f64::NEG_INFINITY,
            y0: f64::INFINITY,
            y1: f64::NEG_INFINITY,
        }
    }

    pub fn add(&mut self, x: f64, y: f64) {
        if x.is_finite() && y.is_finite() {
            self.x0 = self.x0.min(x);
            self.x1 = self.x1.max(x);
            self.y0 = self.y0.min(y);
            self.y1 = self.y1.max(y);
        }
    }

    pub fn add_xy(&mut self, p: &Vector3<f64>) {
        self.add(p.x, p.y);
    }

    pub fn is_empty(&self) -> bool {
        !(self.x0 <= self.x1 && self.y0 <= self.y1)
    }

    /// Pads by `frac` of the span (at least `min_pad`) on every side.
    pub fn padded(self, frac: f64, min_pad: f64) -> Self {
        let px = ((self.x1 - self.x0) * frac).max(min_pad);
        let py = ((self.y1 - self.y0) * frac).max(min_pad);
        Bounds {
            x0: self.x0 - px,
            x1: self.x1 + px,
            y0: self.y0 - py,
            y1: self.y1 + py,
        }
    }

    /// Widens one axis so that one unit has the same length on both axes in a plot
    /// area of `w` x `h` pixels (an undistorted map).
    pub fn equal_aspect(self, w: f64, h: f64) -> Self {
        let (sx, sy) = (self.x1 - self.x0, self.y1 - self.y0);
        let scale = (sx / w).max(sy / h);
        let (nx, ny) = (scale * w, scale * h);
        let (cx, cy) = ((self.x0 + self.x1) / 2.0, (self.y0 + self.y1) / 2.0);
        Bounds {
            x0: cx - nx / 2.0,
            x1: cx + nx / 2.0,
            y0: cy - ny / 2.0,
            y1: cy + ny / 2.0,
        }
    }
}

/// Checks that `series` has at least `min` samples; names the field otherwise.
pub(crate) fn require_len(
    figure: &str,
    field: &str,
    len: usize,
    min: usize,
) -> Result<(), ReportError> {
    if len < min {
        return Err(ReportError::invalid(
            figure,
            format!("{field} has {len} samples, need at least {min}"),
        ));
    }
    Ok(())
}

/// Checks that two parallel series have the same length.
pub(crate) fn require_same_len(
    figure: &str,
    a: (&str, usize),
    b: (&str, usize),
) -> Result<(), ReportError> {
    if a.1 != b.1 {
        return Err(ReportError::invalid(
            figure,
            format!("{} has {} samples but {} has {}", a.0, a.1, b.0, b.1),
        ));
    }
    Ok(())
}

/// Splits a sequence of xy points into runs of finite points (NaN rows = dropouts break
/// the line instead of drawing a spurious segment).
pub(crate) fn finite_runs(points: impl Iterator<Item = (f64, f64)>) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut cur = Vec::new();
    for (x, y) in points {
        if x.is_finite() && y.is_finite() {
            cur.push((x, y));
        } else if !cur.is_empty() {
            runs.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        runs.push(cur);
    }
    runs
}

/// Reduces a polyline to at most about `max` points by striding (keeps the last point);
/// figures of 100 000-sample trajectories stay small and fast.
pub(crate) fn decimate<T: Copy>(v: &[T], max: usize) -> Vec<T> {
    if v.len() <= max || max < 2 {
        return v.to_vec();
    }
    let step = v.len().div_ceil(max);
    let mut out: Vec<T> = v.iter().step_by(step).copied().collect();
    if !(v.len() - 1).is_multiple_of(step) {
        out.push(v[v.len() - 1]);
    }
    out
}
