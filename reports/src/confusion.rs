//! Paper Fig. 6: the confusion matrix of the SVM motion classifier.

use crate::error::ReportError;
use crate::figure::{de, Figure};
use crate::style;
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
        let n = self.classes.len();
        let rates = self.rates();
        let title = format!(
            "SVM confusion matrix (mean accuracy {:.1} %)",
            100.0 * self.mean_class_accuracy()
        );
        let (xl, yl) = ("predicted motion".to_string(), "true motion".to_string());
        let ni = n as i32;
        let class_x = self.classes.clone();
        let class_y = self.classes.clone();
        // Segment k of the y axis (counted from the bottom) shows true class n-1-k, so the
        // first class is the top row.
        let label_x = move |v: &SegmentValue<i32>| -> String {
            match v {
                SegmentValue::CenterOf(k) if *k >= 0 && (*k as usize) < class_x.len() => {
                    class_x[*k as usize].clone()
                }
                _ => String::new(),
            }
        };
        let label_y = move |v: &SegmentValue<i32>| -> String {
            match v {
                SegmentValue::CenterOf(k) if *k >= 0 && (*k as usize) < class_y.len() => {
                    class_y[class_y.len() - 1 - *k as usize].clone()
                }
                _ => String::new(),
            }
        };
        let mut svg = String::new();
        {
            let side = style::HEIGHT + 60;
            let root = SVGBackend::with_string(&mut svg, (side + 40, side)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| de(NAME, e))?;
            let mut chart = ChartBuilder::on(&root)
                .caption(&title, (style::FONT, style::TITLE_SIZE))
                .margin(12)
                .x_label_area_size(50)
                .y_label_area_size(80)
                .build_cartesian_2d((0..ni).into_segmented(), (0..ni).into_segmented())
                .map_err(|e| de(NAME, e))?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc(xl.as_str())
                .y_desc(yl.as_str())
                .x_labels(n)
                .y_labels(n)
                .x_label_formatter(&label_x)
                .y_label_formatter(&label_y)
                .label_style((style::FONT, style::TICK_SIZE))
                .axis_desc_style((style::FONT, style::LABEL_SIZE))
                .draw()
                .map_err(|e| de(NAME, e))?;
            for (i, row) in rates.iter().enumerate() {
                for (j, &r) in row.iter().enumerate() {
                    let y = ni - 1 - i as i32;
                    let x = j as i32;
                    let fill = RGBColor(
                        (255.0 * (1.0 - 0.75 * r)) as u8,
                        (255.0 * (1.0 - 0.45 * r)) as u8,
                        255,
                    );
                    chart
                        .draw_series(std::iter::once(Rectangle::new(
                            [
                                (SegmentValue::Exact(x), SegmentValue::Exact(y)),
                                (SegmentValue::Exact(x + 1), SegmentValue::Exact(y + 1)),
                            ],
                            fill.filled(),
                        )))
                        .map_err(|e| de(NAME, e))?;
                    let text_colour = if r > 0.6 { WHITE } else { BLACK };
                    chart
                        .draw_series(std::iter::once(Text::new(
                            format!("{:.1}", 100.0 * r),
                            (SegmentValue::CenterOf(x), SegmentValue::CenterOf(y)),
                            (style::FONT, style::TICK_SIZE)
                                .into_font()
                                .color(&text_colour)
                                .pos(Pos::new(HPos::Center, VPos::Center)),
                        )))
                        .map_err(|e| de(NAME, e))?;
                }
            }
            root.present().map_err(|e| de(NAME, e))?;
        }
        Ok(Figure {
            name: NAME.into(),
            title,
            axis_labels: vec![xl, yl],
            caption: "Confusion matrix of the SVM motion classifier on the test windows: each row is a true \
                      motion, each cell the percentage of its windows given each predicted motion (paper Fig. 6)."
                .into(),
            svg,
        })
    }
}
