//! Per-trial position error on the motion-capture trials (real data): the 2D ARMSE of each
//! `footmark vicon-eval` run (e.g. pyshoe's stored zero-velocity flags, F-beta-tuned
//! thresholds) next to pyshoe's own published ARMSE, trial by trial.

use crate::error::ReportError;
use crate::figure::{Bounds, Figure, Plot};
use crate::style;
use crate::tables::ViconEvalSet;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// Input of the per-trial ARMSE figure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ArmseFigure {
    /// One evaluation run each (at least one); trials are matched by name.
    pub sets: Vec<ViconEvalSet>,
}

const NAME: &str = "vicon_armse_per_trial";

/// A scatter marker at `at` (data or pixel coordinates): filled circle, filled triangle
/// or hollow circle by series index, a cross for pyshoe.
fn marker<DB: DrawingBackend, C: Clone + 'static>(
    k: Option<usize>,
    at: C,
    colour: RGBColor,
) -> DynElement<'static, DB, C> {
    match k.map(|k| k % 3) {
        Some(0) => Circle::new(at, 5, colour.filled()).into_dyn(),
        Some(1) => TriangleMarker::new(at, 6, colour.filled()).into_dyn(),
        Some(_) => Circle::new(at, 5, colour.stroke_width(2)).into_dyn(),
        None => Cross::new(at, 5, colour.stroke_width(2)).into_dyn(),
    }
}

impl ArmseFigure {
    /// Trial names in plotting order (sorted by pyshoe's ARMSE when every trial of the
    /// first run has it, otherwise by the first run's ARMSE) and the pyshoe values.
    fn order(&self) -> (Vec<String>, Vec<Option<f64>>, String) {
        let first = &self.sets[0].trials;
        let all_ref = first.iter().all(|r| r.pyshoe_armse_2d.is_some());
        let mut rows: Vec<_> = first.iter().collect();
        let key = |r: &crate::tables::ViconEvalRow| {
            if all_ref {
                r.pyshoe_armse_2d.unwrap_or(r.armse_2d)
            } else {
                r.armse_2d
            }
        };
        rows.sort_by(|a, b| key(a).total_cmp(&key(b)).then(a.name.cmp(&b.name)));
        let by = if all_ref {
            "pyshoe ARMSE".to_string()
        } else {
            format!("ARMSE of {}", self.sets[0].label)
        };
        (
            rows.iter().map(|r| r.name.clone()).collect(),
            rows.iter().map(|r| r.pyshoe_armse_2d).collect(),
            by,
        )
    }

    /// Draws the scatter on a logarithmic error axis.
    pub fn render(&self) -> Result<Figure, ReportError> {
        let Some(first) = self.sets.first() else {
            return Err(ReportError::invalid(NAME, "sets is empty"));
        };
        if first.trials.is_empty() {
            return Err(ReportError::invalid(
                NAME,
                format!("set '{}' has no trials", first.label),
            ));
        }
        let (names, pyshoe, by) = self.order();
        let at = |name: &str| names.iter().position(|n| n == name).map(|i| i as f64 + 1.0);
        // (legend label, marker index (None: pyshoe), colour, points)
        type Series = (String, Option<usize>, RGBColor, Vec<(f64, f64)>);
        let mut series: Vec<Series> = Vec::new();
        for (k, s) in self.sets.iter().enumerate() {
            let pts = s
                .trials
                .iter()
                .filter_map(|r| at(&r.name).map(|x| (x, r.armse_2d)))
                .collect();
            series.push((s.label.clone(), Some(k), style::palette(k), pts));
        }
        let ref_pts: Vec<(f64, f64)> = pyshoe
            .iter()
            .enumerate()
            .filter_map(|(i, v)| v.map(|v| (i as f64 + 1.0, v)))
            .collect();
        if !ref_pts.is_empty() {
            series.push(("pyshoe (published)".into(), None, style::TRUTH, ref_pts));
        }
        let mut b = Bounds::empty();
        for (_, _, _, pts) in &mut series {
            pts.retain(|(_, y)| y.is_finite() && *y > 0.0);
            pts.iter().for_each(|(x, y)| b.add(*x, *y));
        }
        if b.is_empty() {
            return Err(ReportError::invalid(NAME, "no finite ARMSE > 0"));
        }
        let plot = Plot::new(
            NAME,
            format!("2D ARMSE per motion-capture trial ({} trials)", names.len()),
            format!("trial (sorted by {by})"),
            "2D ARMSE [m] (log scale)",
        );
        let (y0, y1) = (b.y0 / 1.5, b.y1 * 1.5);
        let x1 = names.len() as f64 + 1.0;
        let svg = plot.single(0.0..x1, (y0..y1).log_scale(), |chart| {
            plot.mesh(chart)
                .x_label_formatter(&|v| format!("{v:.0}"))
                .y_label_formatter(&|v| format!("{v:.2}"))
                .draw()
                .map_err(|e| plot.err(e))?;
            for (label, k, colour, pts) in series {
                chart
                    .draw_series(pts.into_iter().map(|p| marker(k, p, colour)))
                    .map_err(|e| plot.err(e))?
                    .label(label)
                    .legend(move |(x, y)| marker(k, (x + 10, y), colour));
            }
            plot.legend(chart, SeriesLabelPosition::UpperLeft, false)
        })?;
        let labels: Vec<&str> = self.sets.iter().map(|s| s.label.as_str()).collect();
        let caption = format!(
            "2D ARMSE (pyshoe's alignment and error) of the zero-velocity-aided INS on each \
             motion-capture trial for {}, with pyshoe's own published ARMSE (crosses) where known; \
             trials sorted by {by}.",
            labels.join(", ")
        );
        Ok(plot.finish(caption, svg))
    }
}
