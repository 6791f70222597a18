//! The figures and tables of a real study: one benchmark campaign (markers, loop,
//! end-point or footprint ground truth) or one dense scoring, as the data they need
//! ([`CampaignFigures`], filled from a result file by footmark-study):
//! - per trial, a top-down figure of every variant's aligned track with the truth points
//!   (markers, footprints, the loop's start, the end point) and each scored point joined
//!   to its truth by an error segment;
//! - per campaign, the error against distance travelled per variant, the error CDF per
//!   variant, and the loop / end-point closure per trial as bars (in % of the route when
//!   it is known, else in metres);
//! - the per-trial scores table and the findings in words.
//!
//! Units: metres, horizontal (x-y) errors; the map frame of the campaign, z-up.

use crate::error::ReportError;
use crate::figure::{data_line, finite_runs, span, Figure, Frame, Plot};
use crate::style;
use crate::tables::{Cell, Table};
use plotters::prelude::*;
use serde::{Deserialize, Serialize};

/// One scored point: where a variant was and where the truth says it should be.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ScoredPoint {
    /// The variant's aligned position \[m\], map frame x-y.
    pub estimate: [f64; 2],
    /// The truth \[m\] (marker, footprint, start or end point), map frame x-y.
    pub truth: [f64; 2],
    /// Horizontal error \[m\] (the distance of the two, or the score's own error).
    pub error_m: f64,
    /// Distance travelled to this point \[m\] (along the route, the footprints, or the
    /// estimated path).
    pub distance_m: f64,
}

/// One variant on one trial.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrialVariant {
    /// Variant name.
    pub variant: String,
    /// Aligned horizontal track \[m\], map frame, decimated.
    pub track_xy: Vec<[f64; 2]>,
    /// The scored points, in time order.
    pub points: Vec<ScoredPoint>,
    /// Loop or end-point closure of the trial \[m\], when the study has one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub closure_m: Option<f64>,
    /// The closure in % of the route length (None when the route length is unknown).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub closure_pct: Option<f64>,
    /// The per-trial scores shown in the table, as (column, value) pairs.
    pub scores: Vec<(String, f64)>,
    /// Why the variant was not scored.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// One trial of a study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyTrial {
    /// Trial id.
    pub id: String,
    /// Motion (`walking`, `running`, `run_walk`, ...).
    pub motion: String,
    /// Truth points to draw \[m\], map frame x-y (markers, footprints, start and end).
    pub truth: Vec<[f64; 2]>,
    /// What the truth points are (`surveyed markers`, `footprints`, ...), or the dense
    /// truth's name when `truth_track` is drawn.
    pub truth_label: String,
    /// A dense truth's horizontal track \[m\], map frame x-y (drawn as a black line),
    /// empty when the truth is points only.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub truth_track: Vec<[f64; 2]>,
    /// Per variant, in the study's order.
    pub variants: Vec<TrialVariant>,
    /// Why the trial was not scored.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
}

/// Everything the figures of one study need.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CampaignFigures {
    /// Study name (the campaign's name, or the scored file).
    pub name: String,
    /// The ground truth: `markers`, `loop`, `end-point`, `footprints` or `dense`.
    pub ground_truth: String,
    /// What `ScoredPoint::distance_m` measures, for the axis label.
    pub distance_label: String,
    /// Variant names, in order (colours follow this order).
    pub variants: Vec<String>,
    /// The trials.
    pub trials: Vec<StudyTrial>,
    /// Findings stated in words (from the result rows).
    #[serde(default)]
    pub findings: Vec<String>,
    /// Figures the result files hold no data for (old file versions), with the reason;
    /// listed among the report's absent parts.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub absent: Vec<String>,
}

/// The colour of variant `j` of `names` (the paper's variants keep theirs).
fn colour(names: &[String], j: usize) -> RGBColor {
    match footmark_core::table2::Table2::symbol(&names[j]) {
        Some("walk") => style::InsVariant::Walk.colour(),
        Some("run") => style::InsVariant::Run.colour(),
        Some("adapt") => style::InsVariant::Adaptive.colour(),
        _ => {
            let k = (0..j)
                .filter(|&i| footmark_core::table2::Table2::symbol(&names[i]).is_none())
                .count();
            style::palette(k)
        }
    }
}

/// One trial's closure bars: its id and, per variant, the value (None: not scored).
pub type BarRow = (String, Vec<Option<f64>>);

/// A file-name-safe form of `s`: letters, digits, `-` and `_`; others become `_`.
pub fn slug(s: &str) -> String {
    s.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

const TRACK: &str = "study_trial_track";
const GROWTH: &str = "study_error_vs_distance";
const CDF: &str = "study_error_cdf";
const BARS: &str = "study_closure_bars";

impl CampaignFigures {
    /// The figure stem prefix of this study.
    fn prefix(&self) -> String {
        format!("{}_{}", slug(&self.ground_truth), slug(&self.name))
    }

    /// Every figure of the study, and the names of those its kind has no input for.
    pub fn render(&self) -> Result<(Vec<Figure>, Vec<String>), ReportError> {
        if self.variants.is_empty() {
            return Err(ReportError::invalid(TRACK, "variants is empty"));
        }
        let mut figs = Vec::new();
        let mut missing = self.absent.clone();
        for t in &self.trials {
            if t.variants.iter().any(|v| !v.track_xy.is_empty())
                || !t.truth.is_empty()
                || !t.truth_track.is_empty()
            {
                figs.push(self.trial_figure(t)?);
            }
        }
        let has_points = self
            .trials
            .iter()
            .any(|t| t.variants.iter().any(|v| !v.points.is_empty()));
        if has_points {
            figs.push(self.growth_figure()?);
            figs.push(self.cdf_figure()?);
        }
        let closures = self
            .trials
            .iter()
            .any(|t| t.variants.iter().any(|v| v.closure_m.is_some()));
        if closures {
            figs.push(self.bars_figure()?);
        } else {
            missing.push(format!(
                "closure bars of {} ({} ground truth: no loop or end-point closure)",
                self.name, self.ground_truth
            ));
        }
        Ok((figs, missing))
    }

    fn trial_figure(&self, t: &StudyTrial) -> Result<Figure, ReportError> {
        let mut xs = Vec::new();
        let mut ys = Vec::new();
        for p in t.truth.iter().chain(&t.truth_track) {
            xs.push(p[0]);
            ys.push(p[1]);
        }
        for v in &t.variants {
            for p in v
                .track_xy
                .iter()
                .chain(v.points.iter().map(|q| &q.estimate))
            {
                xs.push(p[0]);
                ys.push(p[1]);
            }
        }
        let (x0, x1) = span(xs.into_iter());
        let (y0, y1) = span(ys.into_iter());
        // equal aspect on a 640 x 560 canvas (plot area about 520 x 420)
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        let half = ((x1 - x0) / 520.0).max((y1 - y0) / 420.0) * 1.12 / 2.0;
        let (hx, hy) = (half * 520.0, half * 420.0);
        let title = format!("Trial {} ({})", t.id, t.motion);
        let plot = Plot::map(TRACK, title.clone());
        let names = &self.variants;
        let svg = plot.draw((style::WIDTH, 560), false, |root| {
            let mut chart = plot.chart(
                root,
                Frame::titled(&title),
                (cx - hx)..(cx + hx),
                (cy - hy)..(cy + hy),
            )?;
            plot.axes(&mut chart)?;
            if !t.truth_track.is_empty() {
                let runs = finite_runs(t.truth_track.iter().map(|p| (p[0], p[1])));
                let truth_line = style::TRUTH.stroke_width(style::LINE_WIDTH);
                plot.lines(&mut chart, runs, truth_line, Some(t.truth_label.as_str()))?;
            }
            for (j, v) in t.variants.iter().enumerate() {
                let c = colour(names, j.min(names.len() - 1));
                let seg = c.mix(0.55).stroke_width(1);
                for p in &v.points {
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            vec![(p.estimate[0], p.estimate[1]), (p.truth[0], p.truth[1])],
                            seg,
                        )))
                        .map_err(|e| plot.err(e))?;
                }
                let runs = finite_runs(v.track_xy.iter().map(|p| (p[0], p[1])));
                if runs.is_empty() {
                    // named in the legend all the same, as not scored
                    let style = data_line(c);
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            vec![(cx - hx, cy - hy), (cx - hx, cy - hy)],
                            style,
                        )))
                        .map_err(|e| plot.err(e))?
                        .label(format!("{} (not scored)", v.variant))
                        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
                    continue;
                }
                plot.lines(&mut chart, runs, data_line(c), Some(v.variant.as_str()))?;
            }
            if !t.truth.is_empty() {
                let fill = style::TRUTH.filled();
                chart
                    .draw_series(
                        t.truth
                            .iter()
                            .filter(|p| p[0].is_finite() && p[1].is_finite())
                            .map(|p| Circle::new((p[0], p[1]), 3, fill)),
                    )
                    .map_err(|e| plot.err(e))?
                    .label(t.truth_label.as_str())
                    .legend(move |(x, y)| Circle::new((x + 10, y), 3, fill));
            }
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(cx - hx, cy - hy), (cx - hx, cy - hy)],
                    style::REFERENCE.stroke_width(1),
                )))
                .map_err(|e| plot.err(e))?
                .label("error (estimate to truth)")
                .legend(|(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], style::REFERENCE.stroke_width(1))
                });
            plot.legend(&mut chart, SeriesLabelPosition::UpperRight, true)
        })?;
        let caption = format!(
            "Trial {} of {} seen from above: every variant's aligned track, the {} ({}) and, \
             for each scored point, a thin segment from the variant's position to its truth.",
            t.id,
            self.name,
            t.truth_label,
            if t.truth_track.is_empty() {
                "black dots"
            } else {
                "black line"
            }
        );
        let mut f = plot.finish(caption, svg);
        f.name = format!("{}_trial_{}", self.prefix(), slug(&t.id));
        Ok(f)
    }

    fn growth_figure(&self) -> Result<Figure, ReportError> {
        let pts: Vec<(usize, f64, f64)> = self.points().collect();
        let (_, x1) = span(pts.iter().map(|p| p.1).chain(std::iter::once(0.0)));
        let (_, y1) = span(pts.iter().map(|p| p.2).chain(std::iter::once(0.0)));
        let title = format!("Error against distance ({})", self.name);
        let plot = Plot::new(GROWTH, title, self.distance_label.clone(), "error [m]");
        let names = &self.variants;
        let svg = plot.single(0.0..x1 * 1.05, 0.0..y1 * 1.1, |chart| {
            plot.axes(chart)?;
            for j in 0..names.len() {
                let c = colour(names, j);
                let mine: Vec<(f64, f64)> = pts
                    .iter()
                    .filter(|p| p.0 == j)
                    .map(|p| (p.1, p.2))
                    .collect();
                if mine.is_empty() {
                    continue;
                }
                chart
                    .draw_series(
                        mine.iter()
                            .map(|&(x, y)| Circle::new((x, y), 2, c.mix(0.5).filled())),
                    )
                    .map_err(|e| plot.err(e))?;
                // the mean error per tenth of the distance range, as a line
                let bins = binned_means(&mine, x1, 10);
                plot.lines(chart, vec![bins], data_line(c), Some(names[j].as_str()))?;
            }
            plot.legend(chart, SeriesLabelPosition::UpperLeft, true)
        })?;
        let caption = format!(
            "Error at every scored point of {} against the {}: dots are points, lines the mean \
             per tenth of the distance range, one colour per variant.",
            self.name, self.distance_label
        );
        let mut f = plot.finish(caption, svg);
        f.name = format!("{}_error_vs_distance", self.prefix());
        Ok(f)
    }

    /// (variant index, distance, error) of every finite scored point.
    fn points(&self) -> impl Iterator<Item = (usize, f64, f64)> + '_ {
        self.trials.iter().flat_map(move |t| {
            t.variants.iter().flat_map(move |v| {
                let j = self.variants.iter().position(|n| n == &v.variant);
                v.points
                    .iter()
                    .filter(|p| p.error_m.is_finite() && p.distance_m.is_finite())
                    .filter_map(move |p| j.map(|j| (j, p.distance_m, p.error_m)))
            })
        })
    }

    /// Per variant, the sorted errors of every scored point (the CDF's data).
    pub fn cdf_data(&self) -> Vec<Vec<f64>> {
        let mut out = vec![Vec::new(); self.variants.len()];
        for (j, _, e) in self.points() {
            out[j].push(e);
        }
        for v in &mut out {
            v.sort_by(f64::total_cmp);
        }
        out
    }

    fn cdf_figure(&self) -> Result<Figure, ReportError> {
        let data = self.cdf_data();
        let (_, x1) = span(data.iter().flatten().copied().chain(std::iter::once(0.0)));
        let title = format!("Error CDF ({})", self.name);
        let plot = Plot::new(CDF, title, "error [m]", "share of scored points");
        let names = &self.variants;
        let svg = plot.single(0.0..x1 * 1.05, 0.0..1.0, |chart| {
            plot.axes(chart)?;
            for (j, e) in data.iter().enumerate() {
                if e.is_empty() {
                    continue;
                }
                let n = e.len() as f64;
                let mut line = vec![(0.0, 0.0)];
                for (k, &x) in e.iter().enumerate() {
                    line.push((x, k as f64 / n));
                    line.push((x, (k + 1) as f64 / n));
                }
                plot.lines(
                    chart,
                    vec![line],
                    data_line(colour(names, j)),
                    Some(names[j].as_str()),
                )?;
            }
            plot.legend(chart, SeriesLabelPosition::LowerRight, true)
        })?;
        let caption = format!(
            "Cumulative distribution of the errors at every scored point of {}, one step line \
             per variant (higher and further left is better).",
            self.name
        );
        let mut f = plot.finish(caption, svg);
        f.name = format!("{}_error_cdf", self.prefix());
        Ok(f)
    }

    /// The closure bars' values: per trial with a closure, per variant, the value (% of
    /// the route when every closure has one, else metres) and whether it is a percentage.
    pub fn bar_data(&self) -> (Vec<BarRow>, bool) {
        let rows: Vec<&StudyTrial> = self
            .trials
            .iter()
            .filter(|t| t.variants.iter().any(|v| v.closure_m.is_some()))
            .collect();
        let pct = rows
            .iter()
            .flat_map(|t| &t.variants)
            .filter(|v| v.closure_m.is_some())
            .all(|v| v.closure_pct.is_some());
        let data = rows
            .iter()
            .map(|t| {
                let vals = self
                    .variants
                    .iter()
                    .map(|n| {
                        let v = t.variants.iter().find(|v| &v.variant == n)?;
                        if pct {
                            v.closure_pct
                        } else {
                            v.closure_m
                        }
                    })
                    .collect();
                (t.id.clone(), vals)
            })
            .collect();
        (data, pct)
    }

    fn bars_figure(&self) -> Result<Figure, ReportError> {
        let (data, pct) = self.bar_data();
        let nv = self.variants.len();
        let (_, y1) = span(
            data.iter()
                .flat_map(|d| d.1.iter().flatten().copied())
                .chain(std::iter::once(0.0)),
        );
        let unit = if pct {
            "closure [% of route]"
        } else {
            "closure [m]"
        };
        let title = format!("Closure per trial ({})", self.name);
        let plot = Plot::new(BARS, title, "trial", unit);
        let names = &self.variants;
        let n = data.len() as f64;
        let svg = plot.single(0.0..n, 0.0..y1 * 1.15, |chart| {
            plot.mesh(chart)
                .disable_x_mesh()
                .x_labels(0)
                .draw()
                .map_err(|e| plot.err(e))?;
            let w = 0.8 / nv as f64;
            for j in 0..nv {
                let c = colour(names, j);
                let bars: Vec<Rectangle<(f64, f64)>> = data
                    .iter()
                    .enumerate()
                    .filter_map(|(i, d)| {
                        let v = d.1[j]?;
                        let x = i as f64 + 0.1 + w * j as f64;
                        Some(Rectangle::new([(x, 0.0), (x + w, v)], c.filled()))
                    })
                    .collect();
                chart
                    .draw_series(bars)
                    .map_err(|e| plot.err(e))?
                    .label(names[j].as_str())
                    .legend(move |(x, y)| {
                        Rectangle::new([(x, y - 5), (x + 14, y + 5)], c.filled())
                    });
            }
            plot.legend(chart, SeriesLabelPosition::UpperRight, true)
        })?;
        let order: Vec<String> = data
            .iter()
            .enumerate()
            .map(|(i, d)| format!("{}: {}", i + 1, d.0))
            .collect();
        let caption = format!(
            "{} per trial of {} in {}, one bar per variant; trials left to right: {}.",
            if self.ground_truth == "end-point" {
                "End-point error"
            } else {
                "Loop closure"
            },
            self.name,
            if pct {
                "% of the route length"
            } else {
                "metres"
            },
            order.join(", ")
        );
        let mut f = plot.finish(caption, svg);
        f.name = format!("{}_closures", self.prefix());
        Ok(f)
    }

    /// The per-trial scores: one row per trial and variant.
    pub fn trials_table(&self) -> Result<Table, ReportError> {
        let mut cols: Vec<String> = Vec::new();
        for t in &self.trials {
            for v in &t.variants {
                for (c, _) in &v.scores {
                    if !cols.contains(c) {
                        cols.push(c.clone());
                    }
                }
            }
        }
        // a column without a unit whose values are all whole numbers is a count
        let decimals: Vec<usize> = (cols.iter())
            .map(|c| {
                let whole = (self.trials.iter().flat_map(|t| &t.variants))
                    .flat_map(|v| v.scores.iter().filter(|s| &s.0 == c))
                    .all(|(_, x)| !x.is_finite() || x.fract() == 0.0);
                if whole && !c.contains('[') {
                    0
                } else {
                    3
                }
            })
            .collect();
        let mut header = vec!["Trial".to_string(), "Motion".into(), "Variant".into()];
        header.extend(cols.iter().cloned());
        header.push("Error".into());
        let mut rows = Vec::new();
        for t in &self.trials {
            for v in &t.variants {
                let mut r = vec![
                    Cell::Text(t.id.clone()),
                    Cell::Text(t.motion.clone()),
                    Cell::Text(v.variant.clone()),
                ];
                for (c, &decimals) in cols.iter().zip(&decimals) {
                    r.push(match v.scores.iter().find(|s| &s.0 == c) {
                        Some((_, x)) if x.is_finite() => Cell::Num {
                            value: *x,
                            decimals,
                        },
                        _ => Cell::Empty,
                    });
                }
                r.push(match v.error.as_ref().or(t.error.as_ref()) {
                    Some(e) => Cell::Text(e.clone()),
                    None => Cell::Empty,
                });
                rows.push(r);
            }
        }
        if rows.is_empty() {
            return Err(ReportError::invalid("study_trials", "no trials"));
        }
        Ok(Table {
            name: format!("{}_trials", self.prefix()),
            caption: format!(
                "Per-trial scores of {} ({} ground truth), one row per trial and variant [m unless named].",
                self.name, self.ground_truth
            ),
            header,
            rows,
        })
    }

    /// The findings as a one-column table (one sentence per row).
    pub fn findings_table(&self) -> Option<Table> {
        (!self.findings.is_empty()).then(|| Table {
            name: format!("{}_findings", self.prefix()),
            caption: format!("What the results of {} show, from their rows.", self.name),
            header: vec!["Finding".into()],
            rows: self
                .findings
                .iter()
                .map(|f| vec![Cell::Text(f.clone())])
                .collect(),
        })
    }
}

/// The mean of `y` per bin of `x` over `[0, x_max]` (`bins` bins), at the bins' mean x.
fn binned_means(pts: &[(f64, f64)], x_max: f64, bins: usize) -> Vec<(f64, f64)> {
    let w = (x_max / bins as f64).max(f64::MIN_POSITIVE);
    let mut acc = vec![(0.0, 0.0, 0usize); bins];
    for &(x, y) in pts {
        let k = ((x / w) as usize).min(bins - 1);
        acc[k].0 += x;
        acc[k].1 += y;
        acc[k].2 += 1;
    }
    acc.into_iter()
        .filter(|a| a.2 > 0)
        .map(|(sx, sy, n)| (sx / n as f64, sy / n as f64))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn study() -> CampaignFigures {
        let pt = |e: f64, d: f64| ScoredPoint {
            estimate: [d, e],
            truth: [d, 0.0],
            error_m: e,
            distance_m: d,
        };
        let v = |name: &str, k: f64| TrialVariant {
            variant: name.into(),
            track_xy: vec![[0.0, 0.0], [10.0, k]],
            points: vec![pt(0.1 * k, 0.0), pt(0.3 * k, 5.0), pt(0.2 * k, 10.0)],
            closure_m: Some(k),
            closure_pct: None,
            scores: vec![("mean [m]".into(), 0.2 * k)],
            error: None,
        };
        CampaignFigures {
            name: "test".into(),
            ground_truth: "loop".into(),
            distance_label: "distance walked [m]".into(),
            variants: vec![
                "gamma_walk".into(),
                "a very long external variant name".into(),
            ],
            trials: vec![StudyTrial {
                id: "t1".into(),
                motion: "walking".into(),
                truth: vec![[0.0, 0.0]],
                truth_label: "start".into(),
                truth_track: Vec::new(),
                variants: vec![
                    v("gamma_walk", 1.0),
                    v("a very long external variant name", 2.0),
                ],
                error: None,
            }],
            findings: vec!["gamma_walk is best.".into()],
            absent: Vec::new(),
        }
    }

    #[test]
    fn count_columns_have_no_decimals() {
        let mut c = study();
        for (k, v) in c.trials[0].variants.iter_mut().enumerate() {
            v.scores.push(("footprints".into(), 24.0 + k as f64));
        }
        let t = c.trials_table().unwrap();
        let col = |name: &str| t.header.iter().position(|h| h == name).unwrap();
        let (fp, mean) = (col("footprints"), col("mean [m]"));
        for r in &t.rows {
            assert!(
                matches!(r[fp], Cell::Num { decimals: 0, .. }),
                "{:?}",
                r[fp]
            );
            assert!(
                matches!(r[mean], Cell::Num { decimals: 3, .. }),
                "{:?}",
                r[mean]
            );
        }
    }

    #[test]
    fn figures_data_are_the_inputs() {
        let s = study();
        assert_eq!(s.cdf_data(), vec![vec![0.1, 0.2, 0.3], vec![0.2, 0.4, 0.6]]);
        let (bars, pct) = s.bar_data();
        assert!(!pct);
        assert_eq!(bars, vec![("t1".to_string(), vec![Some(1.0), Some(2.0)])]);
        let (figs, missing) = s.render().unwrap();
        let names: Vec<&str> = figs.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "loop_test_trial_t1",
                "loop_test_error_vs_distance",
                "loop_test_error_cdf",
                "loop_test_closures"
            ]
        );
        assert!(missing.is_empty());
        assert!(figs[0].svg.contains("a very long external variant name"));
        let t = s.trials_table().unwrap();
        assert_eq!(
            t.header,
            ["Trial", "Motion", "Variant", "mean [m]", "Error"]
        );
        assert_eq!(t.rows.len(), 2);
        assert_eq!(
            binned_means(&[(0.0, 1.0), (1.0, 3.0), (9.0, 5.0)], 10.0, 2),
            vec![(0.5, 2.0), (9.0, 5.0)]
        );
    }
}
