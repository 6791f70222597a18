//! Paper Fig. 5c: F_beta against the zero-velocity threshold gamma, per subject and
//! motion, with each curve's maximum marked. Also holds [`ThresholdSweep`], the input
//! shared with Fig. 5d and Table I.

use crate::error::ReportError;
use crate::figure::{de, require_len, require_same_len, Bounds, Figure};
use crate::style::{self, Motion};
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// One subject's sweep of the detector threshold gamma (dimensionless detector
/// statistic) against the motion-capture zero-velocity truth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ThresholdSweep {
    /// Subject label, e.g. `1`.
    pub subject: String,
    /// Motion of the trials swept.
    pub motion: Motion,
    /// beta^2 of the F_beta score.
    pub beta2: f64,
    /// Thresholds swept (> 0, any order).
    pub gamma: Vec<f64>,
    /// Precision (0..1) at each gamma.
    pub precision: Vec<f64>,
    /// Recall (0..1) at each gamma.
    pub recall: Vec<f64>,
    /// F_beta (0..1) at each gamma.
    pub f_beta: Vec<f64>,
}

impl ThresholdSweep {
    /// Index of the largest finite F_beta (the first on ties), `None` if there is none.
    pub fn best_index(&self) -> Option<usize> {
        let mut best: Option<usize> = None;
        for (i, f) in self.f_beta.iter().enumerate() {
            if f.is_finite() && best.is_none_or(|b| *f > self.f_beta[b]) {
                best = Some(i);
            }
        }
        best
    }

    /// The optimal threshold gamma (at the largest F_beta).
    pub fn best_gamma(&self) -> Option<f64> {
        self.best_index().and_then(|i| self.gamma.get(i).copied())
    }

    /// Checks lengths and values; `figure` names the caller in errors.
    pub fn validate(&self, figure: &str) -> Result<(), ReportError> {
        let id = format!("sweep {} {}", self.subject, self.motion.name());
        require_len(figure, &format!("{id}: gamma"), self.gamma.len(), 1)?;
        for (name, len) in [
            ("precision", self.precision.len()),
            ("recall", self.recall.len()),
            ("f_beta", self.f_beta.len()),
        ] {
            require_same_len(
                figure,
                (&format!("{id}: gamma"), self.gamma.len()),
                (&format!("{id}: {name}"), len),
            )?;
        }
        if let Some((i, g)) = self
            .gamma
            .iter()
            .enumerate()
            .find(|(_, g)| !(g.is_finite() && **g > 0.0))
        {
            return Err(ReportError::invalid(
                figure,
                format!("{id}: gamma[{i}] = {g} must be finite and > 0"),
            ));
        }
        Ok(())
    }

    /// Legend label: `subject 1, walk`.
    pub fn label(&self) -> String {
        format!("subject {}, {}", self.subject, self.motion.name())
    }
}

/// Input of Fig. 5c.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FscoreFigure {
    /// One sweep per subject and motion.
    pub sweeps: Vec<ThresholdSweep>,
}

const NAME: &str = "fig5c_fbeta_vs_gamma";

/// Marker of a motion: circles for walking, triangles for running.
pub(crate) fn motion_marker<DB: DrawingBackend>(
    motion: Motion,
    at: (f64, f64),
    colour: RGBColor,
) -> DynElement<'static, DB, (f64, f64)> {
    match motion {
        Motion::Walk => Circle::new(at, 6, colour.filled()).into_dyn(),
        Motion::Run => TriangleMarker::new(at, 8, colour.filled()).into_dyn(),
    }
}

impl FscoreFigure {
    /// Draws one line per sweep on a logarithmic gamma axis, the maximum of each marked.
    pub fn render(&self) -> Result<Figure, ReportError> {
        if self.sweeps.is_empty() {
            return Err(ReportError::invalid(NAME, "sweeps is empty"));
        }
        let mut b = Bounds::empty();
        for s in &self.sweeps {
            s.validate(NAME)?;
            for (g, f) in s.gamma.iter().zip(&s.f_beta) {
                b.add(*g, *f);
            }
        }
        if b.is_empty() {
            return Err(ReportError::invalid(NAME, "no finite F_beta value"));
        }
        let (g0, g1) = (b.x0 / 1.2, b.x1 * 1.2);
        let title = "F_β score against zero-velocity threshold".to_string();
        let (xl, yl) = (
            "threshold γ (log scale)".to_string(),
            "F_β score".to_string(),
        );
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
                .build_cartesian_2d((g0..g1).log_scale(), 0.0..1.05)
                .map_err(|e| de(NAME, e))?;
            chart
                .configure_mesh()
                .x_desc(xl.as_str())
                .y_desc(yl.as_str())
                .x_label_formatter(&|v| format!("{v:.0e}"))
                .label_style((style::FONT, style::TICK_SIZE))
                .axis_desc_style((style::FONT, style::LABEL_SIZE))
                .light_line_style(WHITE.mix(0.0))
                .draw()
                .map_err(|e| de(NAME, e))?;
            for (k, s) in self.sweeps.iter().enumerate() {
                let colour = style::palette(k);
                let mut pts: Vec<(f64, f64)> = s
                    .gamma
                    .iter()
                    .copied()
                    .zip(s.f_beta.iter().copied())
                    .filter(|(_, f)| f.is_finite())
                    .collect();
                pts.sort_by(|a, b| a.0.total_cmp(&b.0));
                let motion = s.motion;
                chart
                    .draw_series(LineSeries::new(pts, colour.stroke_width(style::LINE_WIDTH)))
                    .map_err(|e| de(NAME, e))?
                    .label(s.label())
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(3))
                    });
                if let Some(i) = s.best_index() {
                    let at = (s.gamma[i], s.f_beta[i]);
                    chart
                        .draw_series(std::iter::once(motion_marker(motion, at, colour)))
                        .map_err(|e| de(NAME, e))?;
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
            caption: "F_β scores over a range of thresholds γ for every subject's walking and running \
                      trials; the maximum of each curve (circle: walk, triangle: run) gives the optimal γ \
                      of Table I (paper Fig. 5c)."
                .into(),
            svg,
        })
    }
}
