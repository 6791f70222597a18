//! The survey map: marker positions with their 1-sigma horizontal uncertainty ellipses
//! and the loop-closure error of the forward/backward chains.

use crate::error::ReportError;
use crate::figure::{finite_runs, Area, Bounds, Chart, Figure, Frame, Plot, PointShape};
use crate::style;
use nalgebra::{Matrix2, SymmetricEigen, Vector3};
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// One mapped marker.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurveyMarker {
    /// Marker id.
    pub id: u32,
    /// Position \[m\] in the map (navigation) frame.
    pub p_nav: Vector3<f64>,
    /// Covariance of the horizontal (x, y) position \[m^2\].
    pub cov_xy: Matrix2<f64>,
}

/// Input of the survey-map figure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurveyMapFigure {
    /// Campaign name.
    pub campaign: String,
    /// Markers of the final map (forward chain or relaxed graph), in visiting order.
    pub markers: Vec<SurveyMarker>,
    /// The same markers from the backward chain \[m\], if computed (drawn hollow).
    #[serde(default)]
    pub backward: Vec<Vector3<f64>>,
    /// Distance between the start marker and its position after chaining around the loop \[m\].
    pub loop_closure_error_m: f64,
    /// Length of the chained path \[m\].
    pub path_length_m: f64,
}

const NAME: &str = "survey_map";

/// Points \[m\] of the 1-sigma ellipse of `cov` around (cx, cy), scaled by `scale`.
/// Returns `None` when `cov` is not a finite symmetric positive semi-definite matrix.
pub fn ellipse_points(
    cx: f64,
    cy: f64,
    cov: &Matrix2<f64>,
    scale: f64,
    n: usize,
) -> Option<Vec<(f64, f64)>> {
    if !cov.iter().all(|v| v.is_finite())
        || (cov[(0, 1)] - cov[(1, 0)]).abs() > 1e-9 * cov.abs().max().max(1e-30)
    {
        return None;
    }
    let eig = SymmetricEigen::new(*cov);
    if eig.eigenvalues.iter().any(|l| *l < -1e-12) {
        return None;
    }
    let (a, b) = (
        eig.eigenvalues[0].max(0.0).sqrt(),
        eig.eigenvalues[1].max(0.0).sqrt(),
    );
    let (u, v) = (eig.eigenvectors.column(0), eig.eigenvectors.column(1));
    Some(
        (0..=n)
            .map(|k| {
                let th = 2.0 * std::f64::consts::PI * k as f64 / n as f64;
                let (c, s) = (a * th.cos() * scale, b * th.sin() * scale);
                (cx + c * u[0] + s * v[0], cy + c * u[1] + s * v[1])
            })
            .collect(),
    )
}

/// Largest 1-sigma semi-axis \[m\] of `cov` (0 if it is not a valid covariance).
pub fn max_sigma(cov: &Matrix2<f64>) -> f64 {
    let eig = SymmetricEigen::new(*cov);
    eig.eigenvalues
        .iter()
        .fold(0.0f64, |m, l| m.max(l.max(0.0).sqrt()))
}

impl SurveyMapFigure {
    /// The exaggeration applied to the ellipses so the largest is visible: the smallest
    /// power of ten that makes its largest semi-axis at least 3 % of `span_m` (1 when it
    /// already is).
    pub fn ellipse_scale(&self, span_m: f64) -> f64 {
        let s = self
            .markers
            .iter()
            .map(|m| max_sigma(&m.cov_xy))
            .fold(0.0f64, f64::max);
        if s <= 0.0 || !s.is_finite() {
            return 1.0;
        }
        let want = 0.03 * span_m;
        if s >= want {
            1.0
        } else {
            10f64.powf((want / s).log10().ceil().max(0.0))
        }
    }

    /// Draws the map.
    pub fn render(&self) -> Result<Figure, ReportError> {
        let b = self.bounds()?;
        let span = (b.x1 - b.x0).max(b.y1 - b.y0).max(1.0);
        let scale = self.ellipse_scale(span);
        let (w, h) = (style::WIDTH, style::HEIGHT);
        let view = b.map_view(0.08, 1.0, (w, h), (90, 110));
        let plot = Plot::map(NAME, format!("Survey map, {}", self.campaign));
        let ellipses = self.ellipses(scale)?;
        let labels = self.labels(scale);
        let svg = plot.draw((w, h), false, |root| {
            self.draw(&plot, root, view, ellipses, &labels)
        })?;
        Ok(plot.finish(self.caption(scale), svg))
    }

    /// Horizontal bounds \[m\] of the forward and backward markers; an error when there is
    /// no marker or no finite position.
    fn bounds(&self) -> Result<Bounds, ReportError> {
        if self.markers.is_empty() {
            return Err(ReportError::invalid(NAME, "markers is empty"));
        }
        let mut b = Bounds::empty();
        self.markers.iter().for_each(|m| b.add_xy(&m.p_nav));
        self.backward.iter().for_each(|p| b.add_xy(p));
        if b.is_empty() {
            return Err(ReportError::invalid(NAME, "no finite marker position"));
        }
        Ok(b)
    }

    /// The 1-sigma ellipse of every marker \[m\], exaggerated `scale` times.
    fn ellipses(&self, scale: f64) -> Result<Vec<Vec<(f64, f64)>>, ReportError> {
        let mut ellipses = Vec::with_capacity(self.markers.len());
        for m in &self.markers {
            let pts =
                ellipse_points(m.p_nav.x, m.p_nav.y, &m.cov_xy, scale, 72).ok_or_else(|| {
                    ReportError::invalid(
                        NAME,
                        format!(
                            "marker {}: cov_xy is not a symmetric positive semi-definite matrix",
                            m.id
                        ),
                    )
                })?;
            ellipses.push(pts);
        }
        Ok(ellipses)
    }

    /// The legend entry of the ellipses and the loop-closure note.
    fn labels(&self, scale: f64) -> MapLabels {
        let ellipse = if scale > 1.0 {
            format!("1σ ellipse (×{scale:.0})")
        } else {
            "1σ ellipse".to_string()
        };
        let pct = if self.path_length_m > 0.0 {
            100.0 * self.loop_closure_error_m / self.path_length_m
        } else {
            f64::NAN
        };
        let note = format!(
            "loop closure {:.3} m over {:.1} m ({:.2} %)",
            self.loop_closure_error_m, self.path_length_m, pct
        );
        MapLabels { ellipse, note }
    }

    /// Draws the chained path, the ellipses, the markers of both chains, the note and the
    /// legend in `view` \[m\].
    fn draw(
        &self,
        plot: &Plot,
        root: &Area<'_>,
        view: Bounds,
        ellipses: Vec<Vec<(f64, f64)>>,
        labels: &MapLabels,
    ) -> Result<(), ReportError> {
        let b = view;
        let frame = Frame {
            margin: 10,
            ..Frame::titled(&plot.title)
        };
        let mut chart = plot.chart(root, frame, b.x0..b.x1, b.y0..b.y1)?;
        plot.axes(&mut chart)?;
        let path = self.markers.iter().map(|m| (m.p_nav.x, m.p_nav.y));
        let path = finite_runs(path);
        plot.lines(&mut chart, path, style::REFERENCE.stroke_width(1), None)?;
        let ell = style::HIGHLIGHT.stroke_width(2);
        plot.lines(&mut chart, ellipses, ell, Some(&labels.ellipse))?;
        let markers = self.markers.iter().map(|m| (m.id, m.p_nav));
        plot.labelled_points(
            &mut chart,
            markers,
            PointShape::Dot,
            "marker (forward chain)",
        )?;
        self.draw_backward(plot, &mut chart)?;
        let at = (b.x0 + 0.03 * (b.x1 - b.x0), b.y1 - 0.04 * (b.y1 - b.y0));
        let font = (style::FONT, style::TICK_SIZE).into_font();
        chart
            .draw_series(std::iter::once(Text::new(labels.note.clone(), at, font)))
            .map_err(|e| plot.err(e))?;
        plot.legend(&mut chart, SeriesLabelPosition::LowerRight, false)
    }

    /// The backward chain's markers as hollow circles (nothing when it is empty).
    fn draw_backward(
        &self,
        plot: &Plot,
        chart: &mut Chart<'_, RangedCoordf64, RangedCoordf64>,
    ) -> Result<(), ReportError> {
        if self.backward.is_empty() {
            return Ok(());
        }
        let hollow = style::REFERENCE.stroke_width(2);
        let pts = self
            .backward
            .iter()
            .filter(|p| p.x.is_finite() && p.y.is_finite());
        chart
            .draw_series(pts.map(|p| Circle::new((p.x, p.y), 6, hollow)))
            .map_err(|e| plot.err(e))?
            .label("marker (backward chain)")
            .legend(move |(x, y)| Circle::new((x + 10, y), 6, hollow));
        Ok(())
    }

    /// The figure's caption.
    fn caption(&self, scale: f64) -> String {
        format!(
            "Surveyed marker map of {} with 1-sigma horizontal uncertainty ellipses{}; the loop-closure \
             error of the chained transforms is {:.3} m over a {:.1} m path.",
            self.campaign,
            if scale > 1.0 {
                format!(" (exaggerated {scale:.0} times)")
            } else {
                String::new()
            },
            self.loop_closure_error_m,
            self.path_length_m
        )
    }
}

/// Text of the survey map besides its axes.
struct MapLabels {
    /// Legend entry of the ellipses.
    ellipse: String,
    /// The loop-closure note drawn in the upper left.
    note: String,
}
