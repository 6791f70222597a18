//! Paper Fig. 5a: a motion-capture trajectory against the INS, top-down (x-y plane).

use crate::error::ReportError;
use crate::figure::{de, decimate, finite_runs, Bounds, Figure};
use crate::style::{self, InsVariant};
use nalgebra::Vector3;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// Input of Fig. 5a: ground truth and one INS estimate of the same trial, both in the
/// same (aligned) navigation frame [m].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MocapFigure {
    /// Trial shown, e.g. the pyshoe trial name.
    pub trial: String,
    /// Motion-capture positions [m] (NaN rows = capture dropouts, skipped).
    pub truth: Vec<Vector3<f64>>,
    /// INS positions [m], aligned to the truth.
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
        let b = b
            .padded(0.05, 0.1)
            .equal_aspect(f64::from(w - 90), f64::from(h - 110));
        let title = format!("Top-down trajectory, {}", self.trial);
        let (xl, yl) = ("x [m]".to_string(), "y [m]".to_string());
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| de(NAME, e))?;
            let mut chart = ChartBuilder::on(&root)
                .caption(&title, (style::FONT, style::TITLE_SIZE))
                .margin(10)
                .x_label_area_size(45)
                .y_label_area_size(60)
                .build_cartesian_2d(b.x0..b.x1, b.y0..b.y1)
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
            let series: [(&[Vector3<f64>], RGBColor, &str); 2] = [
                (&self.truth, style::TRUTH, "motion capture (truth)"),
                (&self.estimate, self.variant.colour(), self.variant.label()),
            ];
            for (pts, colour, label) in series {
                let pts = decimate(pts, MAX_POINTS);
                for (i, run) in finite_runs(pts.iter().map(|p| (p.x, p.y)))
                    .into_iter()
                    .enumerate()
                {
                    let s = chart
                        .draw_series(LineSeries::new(run, colour.stroke_width(style::LINE_WIDTH)))
                        .map_err(|e| de(NAME, e))?;
                    if i == 0 {
                        s.label(label).legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(3))
                        });
                    }
                }
            }
            chart
                .configure_series_labels()
                .label_font((style::FONT, style::TICK_SIZE))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::UpperRight)
                .draw()
                .map_err(|e| de(NAME, e))?;
            root.present().map_err(|e| de(NAME, e))?;
        }
        Ok(Figure {
            name: NAME.into(),
            title,
            axis_labels: vec![xl, yl],
            caption: format!(
                "Top-down projection of trial {} in the motion-capture volume: ground truth (black) \
                 and the zero-velocity-aided INS ({}) after alignment (paper Fig. 5a).",
                self.trial,
                self.variant.label()
            ),
            svg,
        })
    }
}
