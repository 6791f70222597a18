//! Paper Fig. 5b: foot speed from motion capture with the zero-velocity threshold.

use crate::error::ReportError;
use crate::figure::{de, decimate, finite_runs, require_len, require_same_len, Bounds, Figure};
use crate::style;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// Input of Fig. 5b.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeedFigure {
    /// Trial shown.
    pub trial: String,
    /// Sample times [s].
    pub t: Vec<f64>,
    /// Foot speed [m/s] (NaN = no truth at that sample).
    pub speed_mps: Vec<f64>,
    /// Zero-velocity (midstance) threshold [m/s]: below it the foot is stationary.
    pub speed_threshold_mps: f64,
}

const NAME: &str = "fig5b_foot_speed";
const MAX_POINTS: usize = 6000;

impl SpeedFigure {
    /// Draws the speed trace, the threshold line, and marks the stationary samples.
    pub fn render(&self) -> Result<Figure, ReportError> {
        require_len(NAME, "t", self.t.len(), 2)?;
        require_same_len(
            NAME,
            ("t", self.t.len()),
            ("speed_mps", self.speed_mps.len()),
        )?;
        if !self.speed_threshold_mps.is_finite() || self.speed_threshold_mps < 0.0 {
            return Err(ReportError::invalid(
                NAME,
                format!(
                    "speed_threshold_mps must be finite and >= 0, got {}",
                    self.speed_threshold_mps
                ),
            ));
        }
        let mut b = Bounds::empty();
        for (t, v) in self.t.iter().zip(&self.speed_mps) {
            b.add(*t, *v);
        }
        b.add(self.t[0], self.speed_threshold_mps);
        if b.is_empty() {
            return Err(ReportError::invalid(NAME, "no finite (t, speed) sample"));
        }
        let (x0, x1) = (b.x0, if b.x1 > b.x0 { b.x1 } else { b.x0 + 1.0 });
        let y1 = (b.y1.max(self.speed_threshold_mps) * 1.08).max(0.1);
        let title = format!("Foot speed, {}", self.trial);
        let (xl, yl) = ("time [s]".to_string(), "foot speed [m/s]".to_string());
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (style::WIDTH, style::HEIGHT))
                .into_drawing_area();
            root.fill(&WHITE).map_err(|e| de(NAME, e))?;
            let mut chart = ChartBuilder::on(&root)
                .caption(&title, (style::FONT, style::TITLE_SIZE))
                .margin(10)
                .x_label_area_size(45)
                .y_label_area_size(60)
                .build_cartesian_2d(x0..x1, 0.0..y1)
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
            let pairs: Vec<(f64, f64)> = self
                .t
                .iter()
                .copied()
                .zip(self.speed_mps.iter().copied())
                .collect();
            let pairs = decimate(&pairs, MAX_POINTS);
            let line = RGBColor(0, 114, 178);
            for (i, run) in finite_runs(pairs.iter().copied()).into_iter().enumerate() {
                let s = chart
                    .draw_series(LineSeries::new(run, line.stroke_width(style::LINE_WIDTH)))
                    .map_err(|e| de(NAME, e))?;
                if i == 0 {
                    s.label("foot speed (motion capture)")
                        .legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], line.stroke_width(3))
                        });
                }
            }
            let thr = self.speed_threshold_mps;
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(x0, thr), (x1, thr)],
                    8,
                    5,
                    style::REFERENCE.stroke_width(2),
                ))
                .map_err(|e| de(NAME, e))?
                .label(format!("zero-velocity threshold {thr:.2} m/s"))
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], style::REFERENCE.stroke_width(2))
                });
            let stationary = RGBColor(213, 94, 0);
            chart
                .draw_series(
                    pairs
                        .iter()
                        .filter(|(t, v)| t.is_finite() && v.is_finite() && *v < thr)
                        .map(|&(t, v)| Circle::new((t, v), 2, stationary.filled())),
                )
                .map_err(|e| de(NAME, e))?
                .label("stationary (below threshold)")
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, stationary.filled()));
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
                "Foot speed from numerically differentiated motion-capture positions on trial {}; \
                 samples below the {:.2} m/s threshold count as midstance (paper Fig. 5b).",
                self.trial, self.speed_threshold_mps
            ),
            svg,
        })
    }
}
