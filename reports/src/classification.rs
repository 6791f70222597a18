//! Paper Fig. 3: unfiltered (top) and mean-filtered (bottom) classifier output against
//! the true motion, over time.

use crate::error::ReportError;
use crate::figure::{
    data_line, decimate, require_finite, require_len, require_same_len, span, Figure, Frame, Plot,
};
use crate::style;
use plotters::prelude::{Color, SeriesLabelPosition};
use serde::{Deserialize, Serialize};

/// Input of Fig. 3: per-window class indices into `classes`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClassificationFigure {
    /// Trial shown.
    pub trial: String,
    /// Class names in index order.
    pub classes: Vec<String>,
    /// Time of each window \[s\].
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
        require_finite(NAME, "t", &self.t)?;
        Ok(())
    }

    /// Draws the two panels.
    pub fn render(&self) -> Result<Figure, ReportError> {
        self.validate()?;
        let n = self.classes.len() as i32;
        let (t0, t1) = span(self.t.iter().copied());
        let plot = Plot::new(
            NAME,
            format!("Motion classification, {}", self.trial),
            "time [s]",
            "motion class",
        );
        let truth = decimate(&steps(&self.t, &self.truth), MAX_POINTS);
        let class_name = |v: &i32| -> String {
            usize::try_from(*v)
                .ok()
                .and_then(|i| self.classes.get(i).cloned())
                .unwrap_or_default()
        };
        let parts = [
            ("unfiltered SVM output", &self.unfiltered, style::palette(1)),
            ("mean-filtered output", &self.filtered, style::palette(0)),
        ];
        let svg = plot.draw((style::WIDTH, style::HEIGHT + 120), true, |root| {
            for (panel, (label, pred, colour)) in root.split_evenly((2, 1)).iter().zip(parts) {
                let acc = accuracy(&self.truth, pred);
                let caption = format!("{label} (accuracy {:.1} %)", 100.0 * acc);
                let mut chart = plot.chart(panel, Frame::panel(&caption, 80), t0..t1, -1..n)?;
                plot.mesh(&mut chart)
                    .y_labels((n + 2) as usize)
                    .y_label_formatter(&class_name)
                    .draw()
                    .map_err(|e| plot.err(e))?;
                let wide = style::TRUTH.mix(0.35).stroke_width(6);
                plot.lines(&mut chart, vec![truth.clone()], wide, Some("true motion"))?;
                let pts = decimate(&steps(&self.t, pred), MAX_POINTS);
                plot.lines(&mut chart, vec![pts], data_line(colour), Some(label))?;
                plot.legend(&mut chart, SeriesLabelPosition::UpperRight, false)?;
            }
            Ok(())
        })?;
        let caption = format!(
            "Classifier output on trial {} against the true motion (grey): unfiltered SVM output \
             (top) and after the mean filter (bottom), accuracies {:.1} % and {:.1} % (paper Fig. 3).",
            self.trial,
            100.0 * accuracy(&self.truth, &self.unfiltered),
            100.0 * accuracy(&self.truth, &self.filtered)
        );
        Ok(plot.finish(caption, svg))
    }
}
