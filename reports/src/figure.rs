//! The rendered figure and the chart builder shared by every figure module: canvas,
//! title, axes, mesh, series and legend styling live here, so a figure module holds only
//! its data, its ranges and what it draws.

use crate::error::ReportError;
use crate::style;
use nalgebra::Vector3;
use plotters::chart::MeshStyle;
use plotters::coord::ranged1d::{AsRangedCoord, Ranged, ValueFormatter};
use plotters::coord::Shift;
use plotters::prelude::*;
use serde::Serialize;

/// One rendered figure: the SVG text and the words a reader (or a test) looks for.
#[derive(Debug, Clone, Serialize)]
pub struct Figure {
    /// File stem, e.g. `fig5a_mocap_trajectory`.
    pub name: String,
    /// Title drawn above the plot.
    pub title: String,
    /// Axis descriptions drawn on the plot (with units).
    pub axis_labels: Vec<String>,
    /// Caption for the report (not drawn into the SVG).
    pub caption: String,
    /// The SVG document.
    #[serde(skip)]
    pub svg: String,
}

/// Maps a plotters error of figure `name` to [`ReportError::Draw`].
pub(crate) fn de<E: std::fmt::Debug>(name: &str, e: E) -> ReportError {
    ReportError::Draw {
        figure: name.to_string(),
        message: format!("{e:?}"),
    }
}

/// A drawing area of an SVG canvas.
pub(crate) type Area<'a> = DrawingArea<SVGBackend<'a>, Shift>;
/// A 2-D chart on an SVG canvas.
pub(crate) type Chart<'a, X, Y> = ChartContext<'a, SVGBackend<'a>, Cartesian2d<X, Y>>;

/// Where a chart's caption goes and how much room its tick labels get [SVG units].
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame<'c> {
    /// Caption above the chart and its font size (`None`: no caption).
    pub caption: Option<(&'c str, u32)>,
    /// Margin around the chart.
    pub margin: u32,
    /// Height of the x tick-label area.
    pub x_area: u32,
    /// Width of the y tick-label area.
    pub y_area: u32,
}

impl<'c> Frame<'c> {
    /// A single chart with the figure title as its caption.
    pub fn titled(title: &'c str) -> Self {
        Frame {
            caption: Some((title, style::TITLE_SIZE)),
            margin: 12,
            x_area: 45,
            y_area: 60,
        }
    }

    /// A panel of a multi-panel figure with its own (smaller) caption.
    pub fn panel(caption: &'c str, y_area: u32) -> Self {
        Frame {
            caption: Some((caption, style::LABEL_SIZE)),
            margin: 8,
            x_area: 42,
            y_area,
        }
    }
}

/// The figure being drawn: name (for errors and files), title and axis descriptions.
/// [`Plot::draw`] makes the canvas, [`Plot::chart`] / [`Plot::mesh`] / [`Plot::lines`] /
/// [`Plot::legend`] draw in the shared style, [`Plot::finish`] gives the [`Figure`].
#[derive(Debug, Clone)]
pub(crate) struct Plot {
    pub name: &'static str,
    pub title: String,
    pub x_label: String,
    pub y_label: String,
}

impl Plot {
    pub fn new(
        name: &'static str,
        title: impl Into<String>,
        x_label: impl Into<String>,
        y_label: impl Into<String>,
    ) -> Self {
        Plot {
            name,
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
        }
    }

    /// A top-down map in the navigation frame: axes `x [m]` and `y [m]`.
    pub fn map(name: &'static str, title: impl Into<String>) -> Self {
        Plot::new(name, title, "x [m]", "y [m]")
    }

    /// A single chart on the standard [`style::WIDTH`] x [`style::HEIGHT`] canvas:
    /// `draw` gets the chart area below the title.
    pub fn single<X: AsRangedCoord, Y: AsRangedCoord>(
        &self,
        x: X,
        y: Y,
        draw: impl FnOnce(&mut Chart<'_, X::CoordDescType, Y::CoordDescType>) -> Result<(), ReportError>,
    ) -> Result<String, ReportError> {
        self.draw((style::WIDTH, style::HEIGHT), false, |root| {
            let mut chart = self.chart(root, Frame::titled(&self.title), x, y)?;
            draw(&mut chart)
        })
    }

    /// Maps a plotters error to [`ReportError::Draw`] naming this figure.
    pub fn err<E: std::fmt::Debug>(&self, e: E) -> ReportError {
        de(self.name, e)
    }

    /// Draws on a white `size` canvas [SVG units]; with `titled` the title is drawn
    /// across the top and `draw` gets the area below it (multi-panel figures), otherwise
    /// the whole canvas. Returns the SVG text.
    pub fn draw(
        &self,
        size: (u32, u32),
        titled: bool,
        draw: impl FnOnce(&Area<'_>) -> Result<(), ReportError>,
    ) -> Result<String, ReportError> {
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
            root.fill(&WHITE).map_err(|e| self.err(e))?;
            if titled {
                let area = root
                    .titled(&self.title, (style::FONT, style::TITLE_SIZE))
                    .map_err(|e| self.err(e))?;
                draw(&area)?;
            } else {
                draw(&root)?;
            }
            root.present().map_err(|e| self.err(e))?;
        }
        Ok(svg)
    }

    /// A Cartesian chart on `area` over the ranges `x`, `y`.
    pub fn chart<'a, X: AsRangedCoord, Y: AsRangedCoord>(
        &self,
        area: &Area<'a>,
        frame: Frame<'_>,
        x: X,
        y: Y,
    ) -> Result<Chart<'a, X::CoordDescType, Y::CoordDescType>, ReportError> {
        let mut b = ChartBuilder::on(area);
        if let Some((text, size)) = frame.caption {
            b.caption(text, (style::FONT, size));
        }
        b.margin(frame.margin)
            .x_label_area_size(frame.x_area)
            .y_label_area_size(frame.y_area)
            .build_cartesian_2d(x, y)
            .map_err(|e| self.err(e))
    }

    /// The mesh with this figure's axis descriptions, the shared fonts and no light grid;
    /// the caller may add formatters before `.draw()`.
    pub fn mesh<'a, 'b, X, Y, XT, YT>(
        &'b self,
        chart: &'b mut Chart<'a, X, Y>,
    ) -> MeshStyle<'a, 'b, X, Y, SVGBackend<'a>>
    where
        X: Ranged<ValueType = XT> + ValueFormatter<XT>,
        Y: Ranged<ValueType = YT> + ValueFormatter<YT>,
    {
        let mut m = chart.configure_mesh();
        m.x_desc(self.x_label.as_str())
            .y_desc(self.y_label.as_str())
            .label_style((style::FONT, style::TICK_SIZE))
            .axis_desc_style((style::FONT, style::LABEL_SIZE))
            .light_line_style(WHITE.mix(0.0));
        m
    }

    /// Draws the default mesh ([`Plot::mesh`] as it is).
    pub fn axes<X, Y, XT, YT>(&self, chart: &mut Chart<'_, X, Y>) -> Result<(), ReportError>
    where
        X: Ranged<ValueType = XT> + ValueFormatter<XT>,
        Y: Ranged<ValueType = YT> + ValueFormatter<YT>,
    {
        self.mesh(chart).draw().map_err(|e| self.err(e))
    }

    /// Draws each run of points as a polyline of `style`; the first run carries the
    /// legend entry `label` (a short line of the same colour).
    pub fn lines<X, Y, XT, YT>(
        &self,
        chart: &mut Chart<'_, X, Y>,
        runs: Vec<Vec<(XT, YT)>>,
        style: ShapeStyle,
        label: Option<&str>,
    ) -> Result<(), ReportError>
    where
        X: Ranged<ValueType = XT>,
        Y: Ranged<ValueType = YT>,
        XT: Clone + 'static,
        YT: Clone + 'static,
    {
        for (i, run) in runs.into_iter().enumerate() {
            let s = chart
                .draw_series(LineSeries::new(run, style))
                .map_err(|e| self.err(e))?;
            if let (0, Some(l)) = (i, label) {
                s.label(l).legend(line_key(style));
            }
        }
        Ok(())
    }

    /// The legend box at `pos` with tick-size text (`smaller`: 2 units less).
    pub fn legend<X: Ranged, Y: Ranged>(
        &self,
        chart: &mut Chart<'_, X, Y>,
        pos: SeriesLabelPosition,
        smaller: bool,
    ) -> Result<(), ReportError> {
        let size = if smaller {
            style::TICK_SIZE - 2
        } else {
            style::TICK_SIZE
        };
        chart
            .configure_series_labels()
            .label_font((style::FONT, size))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .position(pos)
            .draw()
            .map_err(|e| self.err(e))
    }

    /// The finished figure.
    pub fn finish(self, caption: String, svg: String) -> Figure {
        Figure {
            name: self.name.to_string(),
            title: self.title,
            axis_labels: vec![self.x_label, self.y_label],
            caption,
            svg,
        }
    }
}

/// Legend key of a line series: a short line in the series' colour, 1 unit thicker.
pub(crate) fn line_key(style: ShapeStyle) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    let key = ShapeStyle {
        stroke_width: style.stroke_width + 1,
        ..style
    };
    move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], key)
}

/// The series style of a data line of `colour` (shared width).
pub(crate) fn data_line(colour: RGBColor) -> ShapeStyle {
    colour.stroke_width(style::LINE_WIDTH)
}

/// `(min, max)` of the finite values; a degenerate or empty span is widened to
/// `[min, min + 1]` (or `[0, 1]`).
pub(crate) fn span(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (a, b) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
    if !a.is_finite() {
        (0.0, 1.0)
    } else if b > a {
        (a, b)
    } else {
        (a, a + 1.0)
    }
}

/// The first entry of `values` that is not finite, as a message naming `field`.
pub(crate) fn require_finite(figure: &str, field: &str, values: &[f64]) -> Result<(), ReportError> {
    match values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        Some((i, v)) => Err(ReportError::invalid(
            figure,
            format!("{field}[{i}] = {v} is not finite"),
        )),
        None => Ok(()),
    }
}

/// Polyline runs of the x-y projection of `points` (NaN rows break the line), decimated
/// to about `max` points.
pub(crate) fn xy_runs(points: &[Vector3<f64>], max: usize) -> Vec<Vec<(f64, f64)>> {
    finite_runs(decimate(points, max).iter().map(|p| (p.x, p.y)))
}

/// Axis-aligned bounds [m or the plotted unit] of finite points.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bounds {
    pub x0: f64,
    pub x1: f64,
    pub y0: f64,
    pub y1: f64,
}

impl Bounds {
    pub fn empty() -> Self {
        Bounds {
            x0: f64::INFINITY,
            x1: f64::NEG_INFINITY,
            y0: f64::INFINITY,
            y1: f64::NEG_INFINITY,
        }
    }

    pub fn add(&mut self, x: f64, y: f64) {
        if x.is_finite() && y.is_finite() {
            self.x0 = self.x0.min(x);
            self.x1 = self.x1.max(x);
            self.y0 = self.y0.min(y);
            self.y1 = self.y1.max(y);
        }
    }

    pub fn add_xy(&mut self, p: &Vector3<f64>) {
        self.add(p.x, p.y);
    }

    pub fn is_empty(&self) -> bool {
        !(self.x0 <= self.x1 && self.y0 <= self.y1)
    }

    /// Pads by `frac` of the span (at least `min_pad`) on every side.
    pub fn padded(self, frac: f64, min_pad: f64) -> Self {
        let px = ((self.x1 - self.x0) * frac).max(min_pad);
        let py = ((self.y1 - self.y0) * frac).max(min_pad);
        Bounds {
            x0: self.x0 - px,
            x1: self.x1 + px,
            y0: self.y0 - py,
            y1: self.y1 + py,
        }
    }

    /// The view of a top-down map: padded by `frac` (at least `min_pad` \[m\]) and widened
    /// to equal aspect in a `size` canvas less the axis areas and title.
    pub fn map_view(self, frac: f64, min_pad: f64, size: (u32, u32), axes: (u32, u32)) -> Self {
        let (w, h) = (size.0.saturating_sub(axes.0), size.1.saturating_sub(axes.1));
        self.padded(frac, min_pad)
            .equal_aspect(f64::from(w.max(1)), f64::from(h.max(1)))
    }

    /// Widens one axis so that one unit has the same length on both axes in a plot
    /// area of `w` x `h` pixels (an undistorted map).
    pub fn equal_aspect(self, w: f64, h: f64) -> Self {
        let (sx, sy) = (self.x1 - self.x0, self.y1 - self.y0);
        let scale = (sx / w).max(sy / h);
        let (nx, ny) = (scale * w, scale * h);
        let (cx, cy) = ((self.x0 + self.x1) / 2.0, (self.y0 + self.y1) / 2.0);
        Bounds {
            x0: cx - nx / 2.0,
            x1: cx + nx / 2.0,
            y0: cy - ny / 2.0,
            y1: cy + ny / 2.0,
        }
    }
}

/// Checks that `series` has at least `min` samples; names the field otherwise.
pub(crate) fn require_len(
    figure: &str,
    field: &str,
    len: usize,
    min: usize,
) -> Result<(), ReportError> {
    if len < min {
        return Err(ReportError::invalid(
            figure,
            format!("{field} has {len} samples, need at least {min}"),
        ));
    }
    Ok(())
}

/// Checks that two parallel series have the same length.
pub(crate) fn require_same_len(
    figure: &str,
    a: (&str, usize),
    b: (&str, usize),
) -> Result<(), ReportError> {
    if a.1 != b.1 {
        return Err(ReportError::invalid(
            figure,
            format!("{} has {} samples but {} has {}", a.0, a.1, b.0, b.1),
        ));
    }
    Ok(())
}

/// Splits a sequence of xy points into runs of finite points (NaN rows = dropouts break
/// the line instead of drawing a spurious segment).
pub(crate) fn finite_runs(points: impl Iterator<Item = (f64, f64)>) -> Vec<Vec<(f64, f64)>> {
    let mut runs = Vec::new();
    let mut cur = Vec::new();
    for (x, y) in points {
        if x.is_finite() && y.is_finite() {
            cur.push((x, y));
        } else if !cur.is_empty() {
            runs.push(std::mem::take(&mut cur));
        }
    }
    if !cur.is_empty() {
        runs.push(cur);
    }
    runs
}

/// Reduces a polyline to at most about `max` points by striding (keeps the last point);
/// figures of 100 000-sample trajectories stay small and fast.
pub(crate) fn decimate<T: Copy>(v: &[T], max: usize) -> Vec<T> {
    if v.len() <= max || max < 2 {
        return v.to_vec();
    }
    let step = v.len().div_ceil(max);
    let mut out: Vec<T> = v.iter().step_by(step).copied().collect();
    if !(v.len() - 1).is_multiple_of(step) {
        out.push(v[v.len() - 1]);
    }
    out
}

/// Shape of a labelled map point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum PointShape {
    /// Filled square (surveyed hallway markers).
    Square,
    /// Filled circle (survey map markers).
    Dot,
}

impl PointShape {
    /// The black mark centred at `at` [pixels].
    fn mark<DB: DrawingBackend>(self, at: (i32, i32)) -> DynElement<'static, DB, (i32, i32)> {
        let fill = style::TRUTH.filled();
        match self {
            PointShape::Square => {
                Rectangle::new([(at.0 - 5, at.1 - 5), (at.0 + 5, at.1 + 5)], fill).into_dyn()
            }
            PointShape::Dot => Circle::new(at, 4, fill).into_dyn(),
        }
    }
}

impl Plot {
    /// Draws a black point of `shape` at each finite `(x, y)` \[m\] with its id beside it;
    /// one legend entry `label`.
    pub fn labelled_points<X, Y>(
        &self,
        chart: &mut Chart<'_, X, Y>,
        points: impl Iterator<Item = (u32, Vector3<f64>)>,
        shape: PointShape,
        label: &str,
    ) -> Result<(), ReportError>
    where
        X: Ranged<ValueType = f64>,
        Y: Ranged<ValueType = f64>,
    {
        let font = (style::FONT, style::TICK_SIZE).into_font();
        chart
            .draw_series(
                points
                    .filter(|(_, p)| p.x.is_finite() && p.y.is_finite())
                    .map(|(id, p)| {
                        EmptyElement::at((p.x, p.y))
                            + shape.mark((0, 0))
                            + Text::new(id.to_string(), (7, -19), font.clone())
                    }),
            )
            .map_err(|e| self.err(e))?
            .label(label)
            .legend(move |(x, y)| shape.mark((x + 10, y)));
        Ok(())
    }
}
