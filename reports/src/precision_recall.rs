//! Paper Fig. 5d: precision-recall curves of the zero-velocity detector, with the point
//! of the optimal threshold (largest F_beta) marked.

use crate::error::ReportError;
use crate::figure::{de, Figure};
use crate::fscore::{motion_marker, ThresholdSweep};
use crate::style;
use plotters::prelude::*;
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
        if self.sweeps.is_empty() {
            return Err(ReportError::invalid(NAME, "sweeps is empty"));
        }
        for s in &self.sweeps {
            s.validate(NAME)?;
        }
        let title = "Precision-recall of zero-velocity detection".to_string();
        let (xl, yl) = ("recall".to_string(), "precision".to_string());
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (style::WIDTH, style::HEIGHT))
                .into_drawing_area();
            root.fill(&WHITE).map_err(|e| de(NAME, e))?;
            let mut chart = ChartBuilder::on(&root)
                .caption(&title, (style::FONT, style::TITLE_SIZE))
                .margin(12)
                .x_label_area_size(45)
                .y_label_area_size(60)
                .build_cartesian_2d(0.0..1.02, 0.0..1.02)
                .map_err(|e| de(NAME, e))?;
            chart
                .configure_mesh()
                .x_desc(xl.as_str())
                .y_desc(yl.as_str())
                .label_style((style::FONT, style::TICK_SIZE))
                .axis_desc_style((style::FONT, style::LABEL_SIZE))
                .light_line_style(WHITE.mix(0.0))
                .draw()
                .map_err(|e| de(NAME, e))?;
            for (k, s) in self.sweeps.iter().enumerate() {
                let colour = style::palette(k);
                let mut idx: Vec<usize> = (0..s.gamma.len()).collect();
                idx.sort_by(|&a, &b| s.gamma[a].total_cmp(&s.gamma[b]));
                let pts: Vec<(f64, f64)> = idx
                    .iter()
                    .map(|&i| (s.recall[i], s.precision[i]))
                    .filter(|(r, p)| r.is_finite() && p.is_finite())
                    .collect();
                chart
                    .draw_series(LineSeries::new(pts, colour.stroke_width(style::LINE_WIDTH)))
                    .map_err(|e| de(NAME, e))?
                    .label(s.label())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(3))
                    });
                if let Some(i) = s.best_index() {
                    if s.recall[i].is_finite() && s.precision[i].is_finite() {
                        chart
                            .draw_series(std::iter::once(motion_marker(
                                s.motion,
                                (s.recall[i], s.precision[i]),
                                colour,
                            )))
                            .map_err(|e| de(NAME, e))?;
                    }
                }
            }
            chart
                .configure_series_labels()
                .label_font((style::FONT, style::TICK_SIZE - 2))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::LowerLeft)
                .draw()
                .map_err(|e| de(NAME, e))?;
            root.present().map_err(|e| de(NAME, e))?;
        }
        Ok(Figure {
            name: NAME.into(),
            title,
            axis_labels: vec![xl, yl],
            caption: "Precision-recall curves of zero-velocity detection for every subject's walking and \
                      running trials as γ varies; the marked points are the optimal γ (largest F_β; circle: \
                      walk, triangle: run) (paper Fig. 5d)."
                .into(),
            svg,
        })
    }
}
