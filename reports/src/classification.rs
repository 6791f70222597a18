//! Paper Fig. 3: unfiltered (top) and mean-filtered (bottom) classifier output against
//! the true motion, over time.

use crate::error::ReportError;
use crate::figure::{de, decimate, require_len, require_same_len, Figure};
use crate::style;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// Input of Fig. 3: per-window class indices into `classes`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClassificationFigure {
    /// Trial shown.
    pub trial: String,
    /// Class names in index order.
    pub classes: Vec<String>,
    /// Time of each window [s].
    pub t: Vec<f64>,
    /// True class of each window.
    pub truth: Vec<usize>,
    /// Raw SVM output of each window.
    pub unfiltered: Vec<usize>,
    /// Output after the mean filter (window w_s).
    pub filtered: Vec<usize>,
}

const NAME: &str = "fig3_classification";
const MAX_POINTS: usize = 4000;

fn steps(t: &[f64], c: &[usize]) -> Vec<(f64, i32)> {
    let mut out = Vec::with_capacity(2 * t.len());
    for (k, (&ti, &ci)) in t.iter().zip(c).enumerate() {
        if k > 0 {
            out.push((ti, c[k - 1] as i32));
        }
        out.push((ti, ci as i32));
    }
    out
}

/// Fraction of windows where `pred` equals `truth`.
pub fn accuracy(truth: &[usize], pred: &[usize]) -> f64 {
    if truth.is_empty() {
        return 0.0;
    }
    truth.iter().zip(pred).filter(|(a, b)| a == b).count() as f64 / truth.len() as f64
}

impl ClassificationFigure {
    fn validate(&self) -> Result<(), ReportError> {
        require_len(NAME, "t", self.t.len(), 2)?;
        for (name, v) in [
            ("truth", &self.truth),
            ("unfiltered", &self.unfiltered),
            ("filtered", &self.filtered),
        ] {
            require_same_len(NAME, ("t", self.t.len()), (name, v.len()))?;
            if let Some((i, c)) = v
                .iter()
                .enumerate()
                .find(|(_, c)| **c >= self.classes.len())
            {
                return Err(ReportError::invalid(
                    NAME,
                    format!(
                        "{name}[{i}] = {c} but there are {} classes",
                        self.classes.len()
                    ),
                ));
            }
        }
        if let Some((i, t)) = self.t.iter().enumerate().find(|(_, t)| !t.is_finite()) {
            return Err(ReportError::invalid(
                NAME,
                format!("t[{i}] = {t} is not finite"),
            ));
        }
        Ok(())
    }

    /// Draws the two panels.
    pub fn render(&self) -> Result<Figure, ReportError> {
        self.validate()?;
        let n = self.classes.len() as i32;
        let (t0, t1) = self
            .t
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &t| {
                (a.min(t), b.max(t))
            });
        let t1 = if t1 > t0 { t1 } else { t0 + 1.0 };
        let title = format!("Motion classification, {}", self.trial);
        let (xl, yl) = ("time [s]".to_string(), "motion class".to_string());
        let truth = decimate(&steps(&self.t, &self.truth), MAX_POINTS);
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (style::WIDTH, style::HEIGHT + 120))
                .into_drawing_area();
            root.fill(&WHITE).map_err(|e| de(NAME, e))?;
            let root = root
                .titled(&title, (style::FONT, style::TITLE_SIZE))
                .map_err(|e| de(NAME, e))?;
            let panels = root.split_evenly((2, 1));
            let parts = [
                ("unfiltered SVM output", &self.unfiltered, style::palette(3)),
                ("mean-filtered output", &self.filtered, style::palette(2)),
            ];
            for (panel, (label, pred, colour)) in panels.iter().zip(parts) {
                let acc = accuracy(&self.truth, pred);
                let classes = self.classes.clone();
                let fmt = move |v: &i32| -> String {
                    if *v >= 0 && (*v as usize) < classes.len() {
                        classes[*v as usize].clone()
                    } else {
                        String::new()
                    }
                };
                let mut chart = ChartBuilder::on(panel)
                    .caption(
                        format!("{label} (accuracy {:.1} %)", 100.0 * acc),
                        (style::FONT, style::LABEL_SIZE),
                    )
                    .margin(8)
                    .x_label_area_size(42)
                    .y_label_area_size(80)
                    .build_cartesian_2d(t0..t1, -1..n)
                    .map_err(|e| de(NAME, e))?;
                chart
                    .configure_mesh()
                    .x_desc(xl.as_str())
                    .y_desc(yl.as_str())
                    .y_labels((n + 2) as usize)
                    .y_label_formatter(&fmt)
                    .label_style((style::FONT, style::TICK_SIZE))
                    .axis_desc_style((style::FONT, style::LABEL_SIZE))
                    .light_line_style(WHITE.mix(0.0))
                    .draw()
                    .map_err(|e| de(NAME, e))?;
                chart
                    .draw_series(LineSeries::new(
                        truth.clone(),
                        style::TRUTH.mix(0.35).stroke_width(6),
                    ))
                    .map_err(|e| de(NAME, e))?
                    .label("true motion")
                    .legend(|(x, y)| {
                        PathElement::new(
                            vec![(x, y), (x + 20, y)],
                            style::TRUTH.mix(0.35).stroke_width(6),
                        )
                    });
                let pts = decimate(&steps(&self.t, pred), MAX_POINTS);
                chart
                    .draw_series(LineSeries::new(pts, colour.stroke_width(style::LINE_WIDTH)))
                    .map_err(|e| de(NAME, e))?
                    .label(label)
                    .legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(3))
                    });
                chart
                    .configure_series_labels()
                    .label_font((style::FONT, style::TICK_SIZE))
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .position(SeriesLabelPosition::UpperRight)
                    .draw()
                    .map_err(|e| de(NAME, e))?;
            }
            root.present().map_err(|e| de(NAME, e))?;
        }
        Ok(Figure {
            name: NAME.into(),
            title,
            axis_labels: vec![xl, yl],
            caption: format!(
                "Classifier output on trial {} against the true motion (grey): unfiltered SVM output \
                 (top) and after the mean filter (bottom), accuracies {:.1} % and {:.1} % (paper Fig. 3).",
                self.trial,
                100.0 * accuracy(&self.truth, &self.unfiltered),
                100.0 * accuracy(&self.truth, &self.filtered)
            ),
            svg,
        })
    }
}
