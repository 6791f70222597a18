//! Paper Fig. 4b-d: the hallway map with its surveyed markers and the trajectory of each
//! INS variant, one panel per variant, seen from above (x-y plane of the nav frame).

use crate::error::ReportError;
use crate::figure::{data_line, xy_runs, Bounds, Figure, Frame, Plot, PointShape};
use crate::style::{self, InsVariant};
use nalgebra::Vector3;
use plotters::prelude::SeriesLabelPosition;
use serde::{Deserialize, Serialize};

/// A surveyed marker [m, nav frame].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapMarker {
    /// Marker (tag) id.
    pub id: u32,
    /// Marker position \[m\] in the navigation frame.
    pub p_nav: Vector3<f64>,
}

/// Which INS variant drew a track: one of the paper's three (its colour and legend
/// throughout the report; JSON `"walk"`, `"run"`, `"adaptive"`) or any other variant of
/// a campaign, by name (JSON `{"name": "..."}`; legend = the name, colour from
/// [`style::palette`]).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum TrackVariant {
    /// The paper's fixed walking, fixed running or adaptive threshold.
    Paper(InsVariant),
    /// Another variant (an external trajectory, another detector, ...).
    Named {
        /// The campaign's variant name.
        name: String,
    },
}

impl TrackVariant {
    /// The track style of the campaign variant named `name`: the paper's variants are
    /// `gamma_walk`, `gamma_run` and `gamma_adapt`
    /// ([`PAPER_VARIANTS`](footmark_core::table2::PAPER_VARIANTS)).
    pub fn of_variant(name: &str) -> TrackVariant {
        match footmark_core::table2::Table2::symbol(name) {
            Some("walk") => TrackVariant::Paper(InsVariant::Walk),
            Some("run") => TrackVariant::Paper(InsVariant::Run),
            Some("adapt") => TrackVariant::Paper(InsVariant::Adaptive),
            _ => TrackVariant::Named { name: name.into() },
        }
    }
}

/// The trajectory of one INS variant on one trial [m, nav frame, aligned to the map].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VariantTrack {
    /// Which INS variant produced it.
    pub variant: TrackVariant,
    /// Positions \[m\] in the navigation frame, in time order (NaN rows are skipped).
    pub positions: Vec<Vector3<f64>>,
}

/// Input of Fig. 4b-d.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HallwayFigure {
    /// Trial shown, e.g. `subject 1, run/walk`.
    pub trial: String,
    /// Surveyed markers.
    pub markers: Vec<MapMarker>,
    /// One track per variant (one panel each, in this order).
    pub tracks: Vec<VariantTrack>,
}

const NAME: &str = "fig4_hallway_trajectories";
const MAX_POINTS: usize = 4000;

impl HallwayFigure {
    /// Draws the figure (one panel per track, common equal-aspect axes).
    pub fn render(&self) -> Result<Figure, ReportError> {
        if self.tracks.is_empty() {
            return Err(ReportError::invalid(NAME, "tracks is empty"));
        }
        let mut b = Bounds::empty();
        for m in &self.markers {
            b.add_xy(&m.p_nav);
        }
        for t in &self.tracks {
            for p in &t.positions {
                b.add_xy(p);
            }
        }
        if b.is_empty() {
            return Err(ReportError::invalid(
                NAME,
                "no finite marker or track position to draw",
            ));
        }
        let n = self.tracks.len();
        let (pw, ph) = (400u32, style::HEIGHT);
        let b = b.map_view(0.06, 1.0, (pw, ph), (80, 110));
        let plot = Plot::map(NAME, format!("Hallway trajectories ({})", self.trial));
        let svg = plot.draw((pw * n as u32, ph + 40), true, |root| {
            let mut named = 0;
            for (panel, track) in root.split_evenly((1, n)).iter().zip(&self.tracks) {
                let (label, colour) = match &track.variant {
                    TrackVariant::Paper(v) => (v.label(), v.colour()),
                    TrackVariant::Named { name } => {
                        named += 1;
                        (name.as_str(), style::palette(named - 1))
                    }
                };
                let frame = Frame::panel(label, 52);
                let mut chart = plot.chart(panel, frame, b.x0..b.x1, b.y0..b.y1)?;
                plot.axes(&mut chart)?;
                let runs = xy_runs(&track.positions, MAX_POINTS);
                let line = data_line(colour);
                plot.lines(&mut chart, runs, line, Some(label))?;
                let markers = self.markers.iter().map(|m| (m.id, m.p_nav));
                plot.labelled_points(&mut chart, markers, PointShape::Square, "surveyed marker")?;
                plot.legend(&mut chart, SeriesLabelPosition::LowerRight, false)?;
            }
            Ok(())
        })?;
        let caption = format!(
            "Hallway course seen from above with the surveyed ground-truth markers (black squares, \
             labelled by id) and the trajectory of each INS variant on {} (paper Fig. 4b-d).",
            self.trial
        );
        Ok(plot.finish(caption, svg))
    }
}
