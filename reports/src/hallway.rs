//! Paper Fig. 4b-d: the hallway map with its surveyed markers and the trajectory of each
//! INS variant, one panel per variant, seen from above (x-y plane of the nav frame).

use crate::error::ReportError;
use crate::figure::{de, decimate, finite_runs, Bounds, Figure};
use crate::style::{self, InsVariant};
use nalgebra::Vector3;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// A surveyed marker [m, nav frame].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MapMarker {
    /// Marker (tag) id.
    pub id: u32,
    /// Marker position [m] in the navigation frame.
    pub p_nav: Vector3<f64>,
}

/// The trajectory of one INS variant on one trial [m, nav frame, aligned to the map].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VariantTrack {
    /// Which INS variant produced it.
    pub variant: InsVariant,
    /// Positions [m] in the navigation frame, in time order (NaN rows are skipped).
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
        let b = b
            .padded(0.06, 1.0)
            .equal_aspect(f64::from(pw - 80), f64::from(ph - 110));
        let title = format!("Hallway trajectories ({})", self.trial);
        let (xl, yl) = ("x [m]".to_string(), "y [m]".to_string());
        let mut svg = String::new();
        {
            let root =
                SVGBackend::with_string(&mut svg, (pw * n as u32, ph + 40)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| de(NAME, e))?;
            let root = root
                .titled(&title, (style::FONT, style::TITLE_SIZE))
                .map_err(|e| de(NAME, e))?;
            let panels = root.split_evenly((1, n));
            for (panel, track) in panels.iter().zip(&self.tracks) {
                let mut chart = ChartBuilder::on(panel)
                    .caption(track.variant.label(), (style::FONT, style::LABEL_SIZE))
                    .margin(8)
                    .x_label_area_size(42)
                    .y_label_area_size(52)
                    .build_cartesian_2d(b.x0..b.x1, b.y0..b.y1)
                    .map_err(|e| de(NAME, e))?;
                chart
                    .configure_mesh()
                    .x_desc(xl.as_str())
                    .y_desc(yl.as_str())
                    .label_style((style::FONT, style::TICK_SIZE))
                    .axis_desc_style((style::FONT, style::LABEL_SIZE))
                    .light_line_style(WHITE.mix(0.0))
                    .draw()
                    .map_err(|e| de(NAME, e))?;
                let colour = track.variant.colour();
                let pts = decimate(&track.positions, MAX_POINTS);
                for (i, run) in finite_runs(pts.iter().map(|p| (p.x, p.y)))
                    .into_iter()
                    .enumerate()
                {
                    let s = chart
                        .draw_series(LineSeries::new(run, colour.stroke_width(style::LINE_WIDTH)))
                        .map_err(|e| de(NAME, e))?;
                    if i == 0 {
                        s.label(track.variant.label()).legend(move |(x, y)| {
                            PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(3))
                        });
                    }
                }
                chart
                    .draw_series(
                        self.markers
                            .iter()
                            .filter(|m| m.p_nav.x.is_finite() && m.p_nav.y.is_finite())
                            .map(|m| {
                                EmptyElement::at((m.p_nav.x, m.p_nav.y))
                                    + Rectangle::new([(-5, -5), (5, 5)], style::TRUTH.filled())
                                    + Text::new(
                                        format!("{}", m.id),
                                        (7, -18),
                                        (style::FONT, style::TICK_SIZE).into_font(),
                                    )
                            }),
                    )
                    .map_err(|e| de(NAME, e))?
                    .label("surveyed marker")
                    .legend(|(x, y)| {
                        Rectangle::new([(x + 5, y - 5), (x + 15, y + 5)], style::TRUTH.filled())
                    });
                chart
                    .configure_series_labels()
                    .label_font((style::FONT, style::TICK_SIZE))
                    .background_style(WHITE.mix(0.85))
                    .border_style(BLACK)
                    .position(SeriesLabelPosition::LowerRight)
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
                "Hallway course seen from above with the surveyed ground-truth markers (black squares, \
                 labelled by id) and the trajectory of each INS variant on {} (paper Fig. 4b-d).",
                self.trial
            ),
            svg,
        })
    }
}
