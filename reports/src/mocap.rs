//! Paper Fig. 5a: a motion-capture trajectory against the INS, top-down (x-y plane).

use crate::error::ReportError;
use crate::figure::{data_line, xy_runs, Bounds, Figure, Frame, Plot};
use crate::style::{self, InsVariant};
use nalgebra::Vector3;
use plotters::prelude::{RGBColor, SeriesLabelPosition};
use serde::{Deserialize, Serialize};

/// Input of Fig. 5a: ground truth and one INS estimate of the same trial, both in the
/// same (aligned) navigation frame \[m\].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MocapFigure {
    /// Trial shown, e.g. the pyshoe trial name.
    pub trial: String,
    /// Motion-capture positions \[m\] (NaN rows = capture dropouts, skipped).
    pub truth: Vec<Vector3<f64>>,
    /// INS positions \[m\], aligned to the truth.
    pub estimate: Vec<Vector3<f64>>,
    /// Which INS variant produced the estimate (sets its colour).
    pub variant: InsVariant,
}

const NAME: &str = "fig5a_mocap_trajectory";
const MAX_POINTS: usize = 5000;

impl MocapFigure {
    /// Draws the figure with equal-aspect axes.
    pub fn render(&self) -> Result<Figure, ReportError> {
        let mut b = Bounds::empty();
        self.truth
            .iter()
            .chain(&self.estimate)
            .for_each(|p| b.add_xy(p));
        if b.is_empty() {
            return Err(ReportError::invalid(
                NAME,
                "truth and estimate hold no finite position",
            ));
        }
        let (w, h) = (style::WIDTH, style::HEIGHT);
        let b = b.map_view(0.05, 0.1, (w, h), (90, 110));
        let plot = Plot::map(NAME, format!("Top-down trajectory, {}", self.trial));
        let svg = plot.draw((w, h), false, |root| {
            let mut chart = plot.chart(root, Frame::titled(&plot.title), b.x0..b.x1, b.y0..b.y1)?;
            plot.axes(&mut chart)?;
            let series: [(&[Vector3<f64>], RGBColor, &str); 2] = [
                (&self.truth, style::TRUTH, "motion capture (truth)"),
                (&self.estimate, self.variant.colour(), self.variant.label()),
            ];
            for (pts, colour, label) in series {
                let runs = xy_runs(pts, MAX_POINTS);
                plot.lines(&mut chart, runs, data_line(colour), Some(label))?;
            }
            plot.legend(&mut chart, SeriesLabelPosition::UpperRight, false)
        })?;
        let caption = format!(
            "Top-down projection of trial {} in the motion-capture volume: ground truth (black) \
             and the zero-velocity-aided INS ({}) after alignment (paper Fig. 5a).",
            self.trial,
            self.variant.label()
        );
        Ok(plot.finish(caption, svg))
    }
}
