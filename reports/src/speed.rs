//! Paper Fig. 5b: foot speed from motion capture with the zero-velocity threshold.

use crate::error::ReportError;
use crate::figure::{
    data_line, decimate, finite_runs, line_key, require_len, require_same_len, Bounds, Figure,
    Frame, Plot,
};
use crate::style;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// Input of Fig. 5b.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpeedFigure {
    /// Trial shown.
    pub trial: String,
    /// Sample times \[s\].
    pub t: Vec<f64>,
    /// Foot speed \[m/s\] (NaN = no truth at that sample).
    pub speed_mps: Vec<f64>,
    /// Zero-velocity (midstance) threshold \[m/s\]: below it the foot is stationary.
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
        let plot = Plot::new(
            NAME,
            format!("Foot speed, {}", self.trial),
            "time [s]",
            "foot speed [m/s]",
        );
        let thr = self.speed_threshold_mps;
        let pairs: Vec<(f64, f64)> = self
            .t
            .iter()
            .copied()
            .zip(self.speed_mps.iter().copied())
            .collect();
        let pairs = decimate(&pairs, MAX_POINTS);
        let svg = plot.draw((style::WIDTH, style::HEIGHT), false, |root| {
            let frame = Frame {
                margin: 10,
                ..Frame::titled(&plot.title)
            };
            let mut chart = plot.chart(root, frame, x0..x1, 0.0..y1)?;
            plot.axes(&mut chart)?;
            let runs = finite_runs(pairs.iter().copied());
            let line = data_line(style::MEASURED);
            plot.lines(&mut chart, runs, line, Some("foot speed (motion capture)"))?;
            let dashed = style::REFERENCE.stroke_width(2);
            chart
                .draw_series(DashedLineSeries::new(
                    vec![(x0, thr), (x1, thr)],
                    8,
                    5,
                    dashed,
                ))
                .map_err(|e| plot.err(e))?
                .label(format!("zero-velocity threshold {thr:.2} m/s"))
                .legend(line_key(dashed));
            let stationary = style::HIGHLIGHT.filled();
            let still = pairs
                .iter()
                .filter(|(t, v)| t.is_finite() && v.is_finite() && *v < thr);
            chart
                .draw_series(still.map(|&p| Circle::new(p, 2, stationary)))
                .map_err(|e| plot.err(e))?
                .label("stationary (below threshold)")
                .legend(move |(x, y)| Circle::new((x + 10, y), 3, stationary));
            plot.legend(&mut chart, SeriesLabelPosition::UpperRight, false)
        })?;
        let caption = format!(
            "Foot speed from numerically differentiated motion-capture positions on trial {}; \
             samples below the {:.2} m/s threshold count as midstance (paper Fig. 5b).",
            self.trial, self.speed_threshold_mps
        );
        Ok(plot.finish(caption, svg))
    }
}
