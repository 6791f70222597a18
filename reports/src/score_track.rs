//! `footmark score --plot`: one aligned trajectory against its ground truth (a dense
//! truth track, surveyed markers, or both), seen from above (x-y plane, truth frame).

use crate::error::ReportError;
use crate::figure::{data_line, xy_runs, Bounds, Figure, Frame, Plot, PointShape};
use crate::style::{self, InsVariant};
use nalgebra::Vector3;
use plotters::prelude::SeriesLabelPosition;
use serde::{Deserialize, Serialize};

/// Input of the figure: positions \[m\] in the truth's frame (z-up), the estimate aligned.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ScoreTrackFigure {
    /// What is shown, e.g. the estimate's file name (in the title).
    pub title: String,
    /// How the estimate was aligned (in the caption).
    pub alignment: String,
    /// The dense truth \[m\] (empty when scored against markers; NaN rows skipped).
    pub truth: Vec<Vector3<f64>>,
    /// The aligned estimate \[m\] (NaN rows skipped).
    pub estimate: Vec<Vector3<f64>>,
    /// Markers (id, position \[m\]) scored against, when any.
    pub markers: Vec<(u32, Vector3<f64>)>,
}

const NAME: &str = "score_track";
const MAX_POINTS: usize = 5000;

impl ScoreTrackFigure {
    /// Draws the figure with equal-aspect axes.
    pub fn render(&self) -> Result<Figure, ReportError> {
        let mut b = Bounds::empty();
        self.truth
            .iter()
            .chain(&self.estimate)
            .chain(self.markers.iter().map(|m| &m.1))
            .for_each(|p| b.add_xy(p));
        if b.is_empty() {
            return Err(ReportError::invalid(
                NAME,
                "truth, estimate and markers hold no finite position",
            ));
        }
        let (w, h) = (style::WIDTH, style::HEIGHT);
        let b = b.map_view(0.05, 0.1, (w, h), (90, 110));
        let plot = Plot::map(NAME, format!("Aligned trajectory, {}", self.title));
        let svg = plot.draw((w, h), false, |root| {
            let mut chart = plot.chart(root, Frame::titled(&plot.title), b.x0..b.x1, b.y0..b.y1)?;
            plot.axes(&mut chart)?;
            if !self.truth.is_empty() {
                let runs = xy_runs(&self.truth, MAX_POINTS);
                plot.lines(
                    &mut chart,
                    runs,
                    data_line(style::TRUTH),
                    Some("ground truth"),
                )?;
            }
            let runs = xy_runs(&self.estimate, MAX_POINTS);
            let colour = InsVariant::Walk.colour();
            plot.lines(
                &mut chart,
                runs,
                data_line(colour),
                Some("estimate (aligned)"),
            )?;
            if !self.markers.is_empty() {
                let m = self.markers.iter().copied();
                plot.labelled_points(&mut chart, m, PointShape::Square, "surveyed marker")?;
            }
            plot.legend(&mut chart, SeriesLabelPosition::UpperRight, false)
        })?;
        let caption = format!(
            "Top-down view of {} against its ground truth (black{}) after the {} alignment.",
            self.title,
            if self.markers.is_empty() {
                ""
            } else {
                "; squares: surveyed markers"
            },
            self.alignment
        );
        Ok(plot.finish(caption, svg))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn draws_both_tracks_and_markers() {
        let truth: Vec<_> = (0..100)
            .map(|i| Vector3::new(i as f64 * 0.1, (i as f64 * 0.1).sin(), 0.0))
            .collect();
        let estimate: Vec<_> = truth
            .iter()
            .map(|p| p + Vector3::new(0.0, 0.2, 0.0))
            .collect();
        let f = ScoreTrackFigure {
            title: "est.tum".into(),
            alignment: "planar".into(),
            truth,
            estimate,
            markers: vec![(7, Vector3::new(1.0, 1.0, 0.0))],
        };
        let fig = f.render().unwrap();
        assert!(fig.svg.contains("ground truth"));
        assert!(fig.svg.contains("estimate (aligned)"));
        assert!(fig.svg.contains("surveyed marker"));
        assert!(fig.caption.contains("planar alignment"));
        let empty = ScoreTrackFigure {
            truth: vec![],
            estimate: vec![Vector3::new(f64::NAN, 0.0, 0.0)],
            markers: vec![],
            ..f
        };
        assert!(empty.render().is_err());
    }
}
