//! Paper Fig. 5c: F_beta against the zero-velocity threshold gamma, per subject and
//! motion, with each curve's maximum marked. Also holds [`ThresholdSweep`], the input
//! shared with Fig. 5d and Table I.

use crate::error::ReportError;
use crate::figure::{
    data_line, line_key, require_len, require_same_len, Bounds, Chart, Figure, Plot,
};
use crate::style::{self, Motion};
use plotters::coord::ranged1d::Ranged;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// One subject's sweep of the detector threshold gamma (dimensionless detector
/// statistic) against the motion-capture zero-velocity truth.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ThresholdSweep {
    /// Subject label, e.g. `1`.
    pub subject: String,
    /// Motion of the trials swept: walking or running (spelled `walk`, `run`).
    #[serde(with = "footmark_core::motion::short")]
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
        let id = format!("sweep {} {}", self.subject, self.motion.short_name());
        self.motion
            .expect_one_of(&style::SWEPT, &id)
            .map_err(|e| ReportError::invalid(figure, e.to_string()))?;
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

    /// Legend label: `subject 1, walk` for a numbered subject, else `<subject>, walk`.
    pub fn label(&self) -> String {
        if !self.subject.is_empty() && self.subject.chars().all(|c| c.is_ascii_digit()) {
            format!("subject {}, {}", self.subject, self.motion.short_name())
        } else {
            format!("{}, {}", self.subject, self.motion.short_name())
        }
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
fn motion_marker<DB: DrawingBackend>(
    motion: Motion,
    at: (f64, f64),
    colour: RGBColor,
) -> DynElement<'static, DB, (f64, f64)> {
    match motion {
        // ThresholdSweep::validate admits walking and running only
        Motion::Running => TriangleMarker::new(at, 8, colour.filled()).into_dyn(),
        _ => Circle::new(at, 6, colour.filled()).into_dyn(),
    }
}

/// Draws every sweep as a line through `point(sweep, i)` in gamma order (solid: walk,
/// dashed: run; one colour per subject), its optimum (largest F_beta) marked.
pub(crate) fn draw_sweeps<X, Y>(
    plot: &Plot,
    chart: &mut Chart<'_, X, Y>,
    sweeps: &[ThresholdSweep],
    point: impl Fn(&ThresholdSweep, usize) -> (f64, f64),
) -> Result<(), ReportError>
where
    X: Ranged<ValueType = f64>,
    Y: Ranged<ValueType = f64>,
{
    let mut subjects: Vec<&str> = Vec::new();
    for s in sweeps {
        let k = match subjects.iter().position(|x| *x == s.subject) {
            Some(k) => k,
            None => {
                subjects.push(&s.subject);
                subjects.len() - 1
            }
        };
        let colour = style::palette(k);
        let line = data_line(colour);
        let mut idx: Vec<usize> = (0..s.gamma.len()).collect();
        idx.sort_by(|&a, &b| s.gamma[a].total_cmp(&s.gamma[b]));
        let pts: Vec<(f64, f64)> = idx
            .iter()
            .map(|&i| point(s, i))
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .collect();
        let anno = match s.motion {
            Motion::Running => chart.draw_series(DashedLineSeries::new(pts, 10, 6, line)),
            _ => chart.draw_series(LineSeries::new(pts, line)),
        };
        anno.map_err(|e| plot.err(e))?
            .label(s.label())
            .legend(line_key(line));
        if let Some(at) = s.best_index().map(|i| point(s, i)) {
            if at.0.is_finite() && at.1.is_finite() {
                chart
                    .draw_series(std::iter::once(motion_marker(s.motion, at, colour)))
                    .map_err(|e| plot.err(e))?;
            }
        }
    }
    Ok(())
}

/// Checks every sweep of a figure (at least one).
pub(crate) fn validate_sweeps(figure: &str, sweeps: &[ThresholdSweep]) -> Result<(), ReportError> {
    if sweeps.is_empty() {
        return Err(ReportError::invalid(figure, "sweeps is empty"));
    }
    sweeps.iter().try_for_each(|s| s.validate(figure))
}

impl FscoreFigure {
    /// Draws one line per sweep on a logarithmic gamma axis, the maximum of each marked.
    pub fn render(&self) -> Result<Figure, ReportError> {
        validate_sweeps(NAME, &self.sweeps)?;
        let mut b = Bounds::empty();
        for s in &self.sweeps {
            for (g, f) in s.gamma.iter().zip(&s.f_beta) {
                b.add(*g, *f);
            }
        }
        if b.is_empty() {
            return Err(ReportError::invalid(NAME, "no finite F_beta value"));
        }
        let (g0, g1) = (b.x0 / 1.2, b.x1 * 1.2);
        let plot = Plot::new(
            NAME,
            "F_β score against zero-velocity threshold",
            "threshold γ (log scale)",
            "F_β score",
        );
        let svg = plot.single((g0..g1).log_scale(), 0.0..1.05, |chart| {
            plot.mesh(chart)
                .x_label_formatter(&|v| format!("{v:.0e}"))
                .draw()
                .map_err(|e| plot.err(e))?;
            draw_sweeps(&plot, chart, &self.sweeps, |s, i| (s.gamma[i], s.f_beta[i]))?;
            plot.legend(chart, SeriesLabelPosition::LowerLeft, true)
        })?;
        let caption = "F_β scores over a range of thresholds γ for every subject's walking (solid) and \
                       running (dashed) trials; the maximum of each curve (circle: walk, triangle: run) \
                       gives the optimal γ of Table I (paper Fig. 5c)."
            .to_string();
        Ok(plot.finish(caption, svg))
    }
}

/// A threshold-sweep curve from its operating points (as `footmark tune --curves` writes
/// them, read by `footmark_io::read_curves_csv`): `points` are (gamma, precision, recall,
/// f_beta); `what` names the file in errors.
pub fn sweep_of_points(
    what: &str,
    subject: &str,
    motion: Motion,
    beta2: f64,
    points: impl IntoIterator<Item = [f64; 4]>,
) -> Result<ThresholdSweep, ReportError> {
    let mut s = ThresholdSweep {
        subject: subject.to_string(),
        motion,
        beta2,
        gamma: Vec::new(),
        precision: Vec::new(),
        recall: Vec::new(),
        f_beta: Vec::new(),
    };
    for [g, p, r, f] in points {
        s.gamma.push(g);
        s.precision.push(p);
        s.recall.push(r);
        s.f_beta.push(f);
    }
    s.validate(what)?;
    Ok(s)
}
