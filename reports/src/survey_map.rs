//! The survey map: marker positions with their 1-sigma horizontal uncertainty ellipses
//! and the loop-closure error of the forward/backward chains.

use crate::error::ReportError;
use crate::figure::{de, Bounds, Figure};
use crate::style;
use nalgebra::{Matrix2, SymmetricEigen, Vector3};
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// One mapped marker.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurveyMarker {
    /// Marker id.
    pub id: u32,
    /// Position [m] in the map (navigation) frame.
    pub p_nav: Vector3<f64>,
    /// Covariance of the horizontal (x, y) position [m^2].
    pub cov_xy: Matrix2<f64>,
}

/// Input of the survey-map figure.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SurveyMapFigure {
    /// Campaign name.
    pub campaign: String,
    /// Markers of the final map (forward chain or relaxed graph), in visiting order.
    pub markers: Vec<SurveyMarker>,
    /// The same markers from the backward chain [m], if computed (drawn hollow).
    #[serde(default)]
    pub backward: Vec<Vector3<f64>>,
    /// Distance between the start marker and its position after chaining around the loop [m].
    pub loop_closure_error_m: f64,
    /// Length of the chained path [m].
    pub path_length_m: f64,
}

const NAME: &str = "survey_map";

/// Points [m] of the 1-sigma ellipse of `cov` around (cx, cy), scaled by `scale`.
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

/// Largest 1-sigma semi-axis [m] of `cov` (0 if it is not a valid covariance).
pub fn max_sigma(cov: &Matrix2<f64>) -> f64 {
    let eig = SymmetricEigen::new(*cov);
    eig.eigenvalues
        .iter()
        .fold(0.0f64, |m, l| m.max(l.max(0.0).sqrt()))
}

impl SurveyMapFigure {
    /// The exaggeration applied to the ellipses so the largest is visible (a power of
    /// ten, 1 when they are already large enough).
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
            10f64.powf((want / s).log10().floor().max(0.0))
        }
    }

    /// Draws the map.
    pub fn render(&self) -> Result<Figure, ReportError> {
        if self.markers.is_empty() {
            return Err(ReportError::invalid(NAME, "markers is empty"));
        }
        let mut b = Bounds::empty();
        self.markers.iter().for_each(|m| b.add_xy(&m.p_nav));
        self.backward.iter().for_each(|p| b.add_xy(p));
        if b.is_empty() {
            return Err(ReportError::invalid(NAME, "no finite marker position"));
        }
        let span = (b.x1 - b.x0).max(b.y1 - b.y0).max(1.0);
        let scale = self.ellipse_scale(span);
        let (w, h) = (style::WIDTH, style::HEIGHT);
        let b = b
            .padded(0.08, 1.0)
            .equal_aspect(f64::from(w - 90), f64::from(h - 110));
        let title = format!("Survey map, {}", self.campaign);
        let (xl, yl) = ("x [m]".to_string(), "y [m]".to_string());
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (w, h)).into_drawing_area();
            root.fill(&WHITE).map_err(|e| de(NAME, e))?;
            let mut chart = ChartBuilder::on(&root)
                .caption(&title, (style::FONT, style::TITLE_SIZE))
                .margin(10)
                .x_label_area_size(45)
                .y_label_area_size(60)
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
            let path: Vec<(f64, f64)> = self
                .markers
                .iter()
                .map(|m| (m.p_nav.x, m.p_nav.y))
                .filter(|(x, y)| x.is_finite() && y.is_finite())
                .collect();
            chart
                .draw_series(LineSeries::new(path, style::REFERENCE.stroke_width(1)))
                .map_err(|e| de(NAME, e))?;
            let ell = RGBColor(213, 94, 0);
            let mut first = true;
            for m in &self.markers {
                let Some(pts) = ellipse_points(m.p_nav.x, m.p_nav.y, &m.cov_xy, scale, 72) else {
                    return Err(ReportError::invalid(
                        NAME,
                        format!(
                            "marker {}: cov_xy is not a symmetric positive semi-definite matrix",
                            m.id
                        ),
                    ));
                };
                let s = chart
                    .draw_series(LineSeries::new(pts, ell.stroke_width(2)))
                    .map_err(|e| de(NAME, e))?;
                if first {
                    let label = if scale > 1.0 {
                        format!("1σ ellipse (×{scale:.0})")
                    } else {
                        "1σ ellipse".to_string()
                    };
                    s.label(label).legend(move |(x, y)| {
                        PathElement::new(vec![(x, y), (x + 20, y)], ell.stroke_width(2))
                    });
                    first = false;
                }
            }
            chart
                .draw_series(
                    self.markers
                        .iter()
                        .filter(|m| m.p_nav.x.is_finite() && m.p_nav.y.is_finite())
                        .map(|m| {
                            EmptyElement::at((m.p_nav.x, m.p_nav.y))
                                + Circle::new((0, 0), 4, style::TRUTH.filled())
                                + Text::new(
                                    format!("{}", m.id),
                                    (7, -20),
                                    (style::FONT, style::TICK_SIZE).into_font(),
                                )
                        }),
                )
                .map_err(|e| de(NAME, e))?
                .label("marker (forward chain)")
                .legend(|(x, y)| Circle::new((x + 10, y), 4, style::TRUTH.filled()));
            if !self.backward.is_empty() {
                chart
                    .draw_series(
                        self.backward
                            .iter()
                            .filter(|p| p.x.is_finite() && p.y.is_finite())
                            .map(|p| Circle::new((p.x, p.y), 6, style::REFERENCE.stroke_width(2))),
                    )
                    .map_err(|e| de(NAME, e))?
                    .label("marker (backward chain)")
                    .legend(|(x, y)| Circle::new((x + 10, y), 6, style::REFERENCE.stroke_width(2)));
            }
            let pct = if self.path_length_m > 0.0 {
                100.0 * self.loop_closure_error_m / self.path_length_m
            } else {
                f64::NAN
            };
            chart
                .draw_series(std::iter::once(Text::new(
                    format!(
                        "loop closure {:.3} m over {:.1} m ({:.2} %)",
                        self.loop_closure_error_m, self.path_length_m, pct
                    ),
                    (b.x0 + 0.03 * (b.x1 - b.x0), b.y1 - 0.04 * (b.y1 - b.y0)),
                    (style::FONT, style::TICK_SIZE).into_font(),
                )))
                .map_err(|e| de(NAME, e))?;
            chart
                .configure_series_labels()
                .label_font((style::FONT, style::TICK_SIZE))
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .position(SeriesLabelPosition::LowerRight)
                .draw()
                .map_err(|e| de(NAME, e))?;
            root.present().map_err(|e| de(NAME, e))?;
        }
        Ok(Figure {
            name: NAME.into(),
            title,
            axis_labels: vec![xl, yl],
            caption: format!(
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
            ),
            svg,
        })
    }
}
