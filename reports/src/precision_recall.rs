//! Paper Fig. 5d: precision-recall curves of the zero-velocity detector, with the point
//! of the optimal threshold (largest F_beta) marked.

use crate::error::ReportError;
use crate::figure::{Figure, Plot};
use crate::fscore::{draw_sweeps, validate_sweeps, ThresholdSweep};
use plotters::prelude::SeriesLabelPosition;
use serde::{Deserialize, Serialize};

/// Input of Fig. 5d.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PrecisionRecallFigure {
    /// One sweep per subject and motion.
    pub sweeps: Vec<ThresholdSweep>,
}

const NAME: &str = "fig5d_precision_recall";

impl PrecisionRecallFigure {
    /// Draws recall (x) against precision (y), ordered by gamma, optimum marked.
    pub fn render(&self) -> Result<Figure, ReportError> {
        validate_sweeps(NAME, &self.sweeps)?;
        let plot = Plot::new(
            NAME,
            "Precision-recall of zero-velocity detection",
            "recall",
            "precision",
        );
        let svg = plot.single(0.0..1.02, 0.0..1.02, |chart| {
            plot.axes(chart)?;
            draw_sweeps(&plot, chart, &self.sweeps, |s, i| {
                (s.recall[i], s.precision[i])
            })?;
            plot.legend(chart, SeriesLabelPosition::LowerLeft, true)
        })?;
        let caption = "Precision-recall curves of zero-velocity detection for every subject's walking \
                       (solid) and running (dashed) trials as γ varies; the marked points are the optimal \
                       γ (largest F_β; circle: walk, triangle: run) (paper Fig. 5d)."
            .to_string();
        Ok(plot.finish(caption, svg))
    }
}
