//! Paper Fig. 6: the confusion matrix of the SVM motion classifier.

use crate::error::ReportError;
use crate::figure::{Area, Chart, Figure, Frame, Plot};
use crate::style;
use plotters::coord::ranged1d::SegmentedCoord;
use plotters::coord::types::RangedCoordi32;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use serde::{Deserialize, Serialize};

/// Input of Fig. 6: counts of test windows, `counts[true][predicted]`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ConfusionFigure {
    /// Class names, in index order (e.g. walk, jog, run, sprint, crouch, ladder).
    pub classes: Vec<String>,
    /// `counts[i][j]` = windows of true class i predicted as class j.
    pub counts: Vec<Vec<u64>>,
}

const NAME: &str = "fig6_confusion_matrix";

impl ConfusionFigure {
    /// Row-normalised rates (each true class sums to 1; an empty row stays 0).
    pub fn rates(&self) -> Vec<Vec<f64>> {
        self.counts
            .iter()
            .map(|row| {
                let n: u64 = row.iter().sum();
                row.iter()
                    .map(|&c| if n == 0 { 0.0 } else { c as f64 / n as f64 })
                    .collect()
            })
            .collect()
    }

    /// Mean of the per-class recall (the diagonal of [`Self::rates`]) over classes with
    /// at least one window, as a fraction.
    pub fn mean_class_accuracy(&self) -> f64 {
        let r = self.rates();
        let rows: Vec<f64> = r
            .iter()
            .enumerate()
            .filter(|(i, _)| self.counts[*i].iter().sum::<u64>() > 0)
            .map(|(i, row)| row[i])
            .collect();
        if rows.is_empty() {
            0.0
        } else {
            rows.iter().sum::<f64>() / rows.len() as f64
        }
    }

    fn validate(&self) -> Result<(), ReportError> {
        let n = self.classes.len();
        if n == 0 {
            return Err(ReportError::invalid(NAME, "classes is empty"));
        }
        if self.counts.len() != n {
            return Err(ReportError::invalid(
                NAME,
                format!(
                    "counts has {} rows but there are {n} classes",
                    self.counts.len()
                ),
            ));
        }
        if let Some((i, row)) = self.counts.iter().enumerate().find(|(_, r)| r.len() != n) {
            return Err(ReportError::invalid(
                NAME,
                format!(
                    "counts row {i} has {} columns but there are {n} classes",
                    row.len()
                ),
            ));
        }
        Ok(())
    }

    /// Draws the matrix: true class down, predicted class across, cell shade and text =
    /// row-normalised rate in percent.
    pub fn render(&self) -> Result<Figure, ReportError> {
        self.validate()?;
        let plot = Plot::new(
            NAME,
            format!(
                "SVM confusion matrix (mean accuracy {:.1} %)",
                100.0 * self.mean_class_accuracy()
            ),
            "predicted motion",
            "true motion",
        );
        let side = style::HEIGHT + 60;
        // Room for the longest class names: on the y axis at the left, and one name per
        // column on the x axis.
        let y_area = 130;
        let svg = plot.draw((side + y_area + 220, side), false, |root| {
            self.draw(&plot, root, y_area)
        })?;
        let caption = "Confusion matrix of the SVM motion classifier on the test windows: each row is a \
                       true motion, each cell the percentage of its windows given each predicted motion \
                       (paper Fig. 6)."
            .to_string();
        Ok(plot.finish(caption, svg))
    }

    /// The class name at axis segment `k` (empty off the classes). Segment k of the y axis
    /// (counted from the bottom, `from_top` false) shows true class n-1-k, so the first
    /// class is the top row.
    fn class_label(&self, k: &SegmentValue<i32>, from_top: bool) -> String {
        let ni = self.classes.len() as i32;
        match k {
            SegmentValue::CenterOf(k) if (0..ni).contains(k) => {
                let k = if from_top { ni - 1 - *k } else { *k };
                self.classes[k as usize].clone()
            }
            _ => String::new(),
        }
    }

    /// Draws the axes with the class names and every cell, the y axis labels `y_area`
    /// wide [SVG units].
    fn draw(&self, plot: &Plot, root: &Area<'_>, y_area: u32) -> Result<(), ReportError> {
        let n = self.classes.len();
        let ni = n as i32;
        let rates = self.rates();
        let (label_x, label_y) = (
            |k: &SegmentValue<i32>| self.class_label(k, false),
            |k: &SegmentValue<i32>| self.class_label(k, true),
        );
        let frame = Frame {
            x_area: 50,
            y_area,
            ..Frame::titled(&plot.title)
        };
        // `a..b` segmented has one segment per value of a..=b: n classes need 0..n-1.
        let axis = || (0..ni - 1).into_segmented();
        let mut chart = plot.chart(root, frame, axis(), axis())?;
        plot.mesh(&mut chart)
            .disable_mesh()
            .x_labels(n)
            .y_labels(n)
            .x_label_formatter(&label_x)
            .y_label_formatter(&label_y)
            .draw()
            .map_err(|e| plot.err(e))?;
        for (i, row) in rates.iter().enumerate() {
            for (j, &r) in row.iter().enumerate() {
                draw_cell(plot, &mut chart, (j as i32, ni - 1 - i as i32), r)?;
            }
        }
        Ok(())
    }
}

/// One cell at segment (x, y), shaded by the rate `r` (0..=1) and labelled in percent.
fn draw_cell(
    plot: &Plot,
    chart: &mut Chart<'_, SegmentedCoord<RangedCoordi32>, SegmentedCoord<RangedCoordi32>>,
    (x, y): (i32, i32),
    r: f64,
) -> Result<(), ReportError> {
    let fill = RGBColor(
        (255.0 * (1.0 - 0.75 * r)) as u8,
        (255.0 * (1.0 - 0.45 * r)) as u8,
        255,
    );
    let cell = [
        (SegmentValue::Exact(x), SegmentValue::Exact(y)),
        (SegmentValue::Exact(x + 1), SegmentValue::Exact(y + 1)),
    ];
    let text_colour = if r > 0.6 { WHITE } else { BLACK };
    let font = (style::FONT, style::TICK_SIZE)
        .into_font()
        .color(&text_colour)
        .pos(Pos::new(HPos::Center, VPos::Center));
    let centre = (SegmentValue::CenterOf(x), SegmentValue::CenterOf(y));
    chart
        .draw_series(std::iter::once(Rectangle::new(cell, fill.filled())))
        .map_err(|e| plot.err(e))?;
    chart
        .draw_series(std::iter::once(Text::new(
            format!("{:.1}", 100.0 * r),
            centre,
            font,
        )))
        .map_err(|e| plot.err(e))?;
    Ok(())
}
