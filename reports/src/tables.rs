//! The paper's Tables I and II and the survey summary, as Markdown, CSV and LaTeX (and
//! as an SVG page for the report PDF).
//!
//! CSV cells hold numbers at full precision (shortest round-trip form) so that they equal
//! the result JSON they came from; Markdown, LaTeX and SVG round them for reading.

use crate::error::ReportError;
use crate::fscore::ThresholdSweep;
use crate::style::Motion;
use crate::survey_map::SurveyMapFigure;
use footmark_core::table::{
    csv_field, latex_escape, markdown_table, Align, LatexGroup, LatexTable,
};
use footmark_core::table2::{Table2, Table2Metric};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A table cell.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Cell {
    /// Text.
    Text(String),
    /// A number shown with `decimals` digits after the point (full precision in CSV).
    Num {
        /// The value.
        value: f64,
        /// Digits after the decimal point in Markdown, LaTeX and SVG.
        decimals: usize,
    },
    /// No value.
    Empty,
}

impl Cell {
    fn num(value: f64, decimals: usize) -> Cell {
        Cell::Num { value, decimals }
    }

    fn opt(value: Option<f64>, decimals: usize) -> Cell {
        value.map_or(Cell::Empty, |v| Cell::num(v, decimals))
    }

    /// Rounded text of the cell.
    pub fn display(&self) -> String {
        match self {
            Cell::Text(s) => s.clone(),
            Cell::Num { value, decimals } => format!("{value:.decimals$}"),
            Cell::Empty => "–".into(),
        }
    }

    /// Full-precision text of the cell (CSV).
    pub fn exact(&self) -> String {
        match self {
            Cell::Text(s) => s.clone(),
            Cell::Num { value, .. } => format!("{value}"),
            Cell::Empty => String::new(),
        }
    }
}

/// A rendered table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Table {
    /// File stem, e.g. `table1_optimal_gamma`.
    pub name: String,
    /// Caption.
    pub caption: String,
    /// Column headers (may contain γ, σ, β, which LaTeX gets as math).
    pub header: Vec<String>,
    /// Rows of cells, each as long as the header.
    pub rows: Vec<Vec<Cell>>,
}

/// The items joined by `sep`.
fn join(items: impl Iterator<Item = String>, sep: &str) -> String {
    items.collect::<Vec<_>>().join(sep)
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

impl Table {
    /// GitHub-flavoured Markdown, caption as a leading bold line.
    pub fn to_markdown(&self) -> String {
        let rows: Vec<Vec<String>> = self
            .rows
            .iter()
            .map(|row| row.iter().map(Cell::display).collect())
            .collect();
        let align = vec![Align::Default; self.header.len()];
        format!(
            "**{}**\n\n{}",
            self.caption,
            markdown_table(&self.header, &align, &rows)
        )
    }

    /// CSV with a header row; numbers at full precision.
    pub fn to_csv(&self) -> String {
        let mut s = join(self.header.iter().map(|h| csv_field(h)), ",");
        s.push('\n');
        for row in &self.rows {
            s.push_str(&join(row.iter().map(|c| csv_field(&c.exact())), ","));
            s.push('\n');
        }
        s
    }

    /// A LaTeX `table` in the one layout ([`LatexTable`]): placement `t`, label
    /// `tab:<name>`, the first column left-aligned and the others right-aligned.
    pub fn to_latex(&self) -> String {
        let esc =
            |cells: Vec<String>| -> Vec<String> { cells.iter().map(|c| latex_escape(c)).collect() };
        LatexTable {
            placement: "t".into(),
            caption: latex_escape(&self.caption),
            label: format!("tab:{}", self.name),
            columns: format!("l{}", "r".repeat(self.header.len().saturating_sub(1))),
            header: vec![(
                join(self.header.iter().map(|h| latex_escape(h)), " & "),
                "\\midrule".into(),
            )],
            groups: vec![LatexGroup {
                title: None,
                rows: (self.rows.iter())
                    .map(|r| esc(r.iter().map(Cell::display).collect()))
                    .collect(),
            }],
        }
        .render()
    }

    /// The table drawn as an SVG of `width` user units (pt), for the report PDF.
    /// Returns the SVG and its height. See [`Table::to_svg_pages`].
    pub fn to_svg(&self, width: f64) -> (String, f64) {
        self.to_svg_pages(width, f64::INFINITY)
            .into_iter()
            .next()
            .unwrap_or_default()
    }

    /// The table drawn as SVGs of `width` user units (pt), each at most `max_height` tall
    /// (the rows split between them, the header repeated): column widths follow their
    /// content, long headers and cells wrap at word boundaries (a word too long for its
    /// column is broken), and the font shrinks (to 5 pt at least) only when the columns'
    /// longest words do not fit the width. Text widths are estimated at 0.62 em per
    /// character (wider than DejaVu Sans' letters and digits), so no text overlaps its
    /// neighbour or runs off the table. Returns each part and its height.
    pub fn to_svg_pages(&self, width: f64, max_height: f64) -> Vec<(String, f64)> {
        let ncol = self.header.len().max(1);
        let cells: Vec<Vec<String>> = self
            .rows
            .iter()
            .map(|r| r.iter().map(Cell::display).collect())
            .collect();
        let chars = |t: &str| t.chars().count();
        let longest_word = |t: &str| t.split_whitespace().map(chars).max().unwrap_or(0);
        // natural (one line) and least (longest word) widths per column, in characters
        let mut natural = vec![1usize; ncol];
        let mut least = vec![1usize; ncol];
        for j in 0..ncol {
            let h = self.header.get(j).map(String::as_str).unwrap_or("");
            natural[j] = natural[j].max(chars(h));
            least[j] = least[j].max(longest_word(h).min(14));
            for r in &cells {
                let c = r.get(j).map(String::as_str).unwrap_or("");
                natural[j] = natural[j].max(chars(c));
                least[j] = least[j].max(longest_word(c).min(40));
            }
        }
        const EM: f64 = 0.62;
        const PAD: f64 = 8.0;
        let mut font = 10.0f64;
        let need = |f: f64, w: &[usize]| w.iter().map(|&c| c as f64 * EM * f + PAD).sum::<f64>();
        if need(font, &least) > width {
            font = ((width - PAD * ncol as f64) / (least.iter().sum::<usize>() as f64 * EM))
                .clamp(5.0, font);
        }
        let nat_w = need(font, &natural);
        let least_w = need(font, &least);
        let colw: Vec<f64> = (0..ncol)
            .map(|j| {
                let n = natural[j] as f64 * EM * font + PAD;
                let l = least[j] as f64 * EM * font + PAD;
                if nat_w <= width {
                    n * width / nat_w
                } else if nat_w > least_w {
                    l + (n - l) * ((width - least_w).max(0.0) / (nat_w - least_w))
                } else {
                    l
                }
            })
            .collect();
        let fit = |t: &str, w: f64| -> Vec<String> {
            let max = (((w - PAD) / (EM * font)).floor() as usize).max(1);
            wrap_chars(t, max)
        };
        let line_h = font * 1.3;
        let head: Vec<Vec<String>> = (0..ncol)
            .map(|j| {
                fit(
                    self.header.get(j).map(String::as_str).unwrap_or(""),
                    colw[j],
                )
            })
            .collect();
        let head_h = head.iter().map(Vec::len).max().unwrap_or(1) as f64 * line_h + 6.0;
        let body: Vec<Vec<Vec<String>>> = cells
            .iter()
            .map(|r| {
                (0..ncol)
                    .map(|j| fit(r.get(j).map(String::as_str).unwrap_or(""), colw[j]))
                    .collect()
            })
            .collect();
        let row_hs: Vec<f64> = body
            .iter()
            .map(|r| r.iter().map(Vec::len).max().unwrap_or(1) as f64 * line_h + 3.0)
            .collect();
        // split the rows into parts that fit max_height
        let mut parts: Vec<(usize, usize)> = Vec::new();
        let mut a = 0;
        while a < body.len() || parts.is_empty() {
            let mut h = head_h + 6.0;
            let mut b = a;
            while b < body.len() && (b == a || h + row_hs[b] <= max_height) {
                h += row_hs[b];
                b += 1;
            }
            parts.push((a, b));
            if b == a {
                break;
            }
            a = b;
        }
        let x0: Vec<f64> = colw
            .iter()
            .scan(0.0, |x, w| {
                let here = *x;
                *x += w;
                Some(here)
            })
            .collect();
        let text = |s: &mut String, x: f64, y: f64, t: &str, bold: bool| {
            s.push_str(&format!(
                "<text x=\"{x:.1}\" y=\"{y:.1}\" font-family=\"sans-serif\" font-size=\"{font:.2}\"{}>{}</text>\n",
                if bold { " fill=\"#1f3a68\"" } else { "" },
                xml_escape(t)
            ));
        };
        parts
            .into_iter()
            .map(|(a, b)| {
                let h = head_h + 6.0 + row_hs[a..b].iter().sum::<f64>();
                let mut s = format!(
                    "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{h:.1}\" viewBox=\"0 0 {width} {h:.1}\">\n<rect width=\"{width}\" height=\"{h:.1}\" fill=\"white\"/>\n"
                );
                for (j, lines) in head.iter().enumerate() {
                    for (k, l) in lines.iter().enumerate() {
                        text(&mut s, x0[j] + PAD / 2.0, line_h * (k + 1) as f64, l, true);
                    }
                }
                s.push_str(&format!(
                    "<line x1=\"0\" y1=\"{y:.1}\" x2=\"{width}\" y2=\"{y:.1}\" stroke=\"black\" stroke-width=\"0.8\"/>\n",
                    y = head_h
                ));
                let mut y = head_h;
                for i in a..b {
                    for (j, lines) in body[i].iter().enumerate() {
                        for (k, l) in lines.iter().enumerate() {
                            text(&mut s, x0[j] + PAD / 2.0, y + line_h * (k + 1) as f64, l, false);
                        }
                    }
                    y += row_hs[i];
                }
                s.push_str("</svg>\n");
                (s, h)
            })
            .collect()
    }
}

/// `text` in lines of at most `max` characters, broken at spaces; a word longer than
/// `max` is broken inside.
pub(crate) fn wrap_chars(text: &str, max: usize) -> Vec<String> {
    let mut lines = Vec::new();
    let mut cur = String::new();
    for word in text.split_whitespace() {
        let mut w: Vec<char> = word.chars().collect();
        while w.len() > max {
            if !cur.is_empty() {
                lines.push(std::mem::take(&mut cur));
            }
            lines.push(w[..max].iter().collect());
            w.drain(..max);
        }
        let w: String = w.into_iter().collect();
        if w.is_empty() {
            continue;
        }
        if !cur.is_empty() && cur.chars().count() + 1 + w.chars().count() > max {
            lines.push(std::mem::take(&mut cur));
        }
        if !cur.is_empty() {
            cur.push(' ');
        }
        cur.push_str(&w);
    }
    if !cur.is_empty() || lines.is_empty() {
        lines.push(cur);
    }
    lines
}

fn mean(v: &[f64]) -> Option<f64> {
    let f: Vec<f64> = v.iter().copied().filter(|x| x.is_finite()).collect();
    if f.is_empty() {
        None
    } else {
        Some(f.iter().sum::<f64>() / f.len() as f64)
    }
}

/// Table I: the optimal walking and running gamma of each subject (argmax of F_beta of
/// its sweeps) and their means. Gamma is the dimensionless detector threshold, shown
/// in units of 10^5 as in the paper.
pub fn table1_optimal_gamma(sweeps: &[ThresholdSweep]) -> Result<Table, ReportError> {
    let mut by_subject: BTreeMap<String, SubjectGamma> = BTreeMap::new();
    for s in sweeps {
        s.validate(TABLE1)?;
        let e = by_subject
            .entry(s.subject.clone())
            .or_insert_with(|| SubjectGamma {
                subject: s.subject.clone(),
                walk: None,
                run: None,
            });
        let g = s.best_gamma();
        match s.motion {
            Motion::Walking => e.walk = g,
            Motion::Running => e.run = g,
            // validate() admits walking and running only
            other => {
                return Err(ReportError::invalid(
                    TABLE1,
                    format!("sweep {}: motion {other} has no column", s.subject),
                ))
            }
        }
    }
    table1_from_gammas(&by_subject.into_values().collect::<Vec<_>>())
}

/// The name of a Table II in the report: `table2_furthest_point_error` (marker campaigns)
/// or `table2_loop_closure_error` (loop campaigns).
pub fn table2_name(t: &Table2) -> &'static str {
    match t.metric {
        Table2Metric::FurthestPoint => "table2_furthest_point_error",
        Table2Metric::LoopClosure => "table2_loop_closure_error",
        Table2Metric::EndPoint => "table2_end_point_error",
        Table2Metric::EndDistance => "table2_end_distance_error",
        Table2Metric::FootprintMean => "table2_footprint_mean_error",
    }
}

/// A variant's short label: `γ_walk`, `γ_run`, `γ_adapt` for the paper's variants
/// ([`PAPER_VARIANTS`](footmark_core::table2::PAPER_VARIANTS)), else its name.
fn variant_label(name: &str) -> String {
    match Table2::symbol(name) {
        Some(s) => format!("γ_{s}"),
        None => name.to_string(),
    }
}

/// A variant in the caption's list: `fixed γ_walk`, `fixed γ_run`, `adaptive γ` for the
/// paper's variants, else its name.
fn variant_phrase(name: &str) -> String {
    match Table2::symbol(name) {
        Some("adapt") => "adaptive γ".into(),
        Some(s) => format!("fixed γ_{s}"),
        None => name.to_string(),
    }
}

/// `a`, `a and b`, `a, b and c`.
fn and_list(items: &[String]) -> String {
    match items {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    }
}

/// Table II (the benchmark's [`Table2`]): per trial type, one row per subject and the
/// mean row, with the accuracy and one error column per variant (in the table's order);
/// trial types without trials are left out.
pub fn table2_errors(t: &Table2) -> Result<Table, ReportError> {
    let name = table2_name(t);
    t.validate().map_err(|e| ReportError::invalid(name, e))?;
    if t.variants.is_empty() {
        return Err(ReportError::invalid(name, "variants is empty"));
    }
    let mut out = Vec::new();
    for (m, b) in t.blocks() {
        if b.per_subject.is_empty() {
            continue;
        }
        let trial = match m {
            Motion::RunWalk => "run/walk",
            other => other.name(),
        };
        let row = |subject: &str, acc: Option<f64>, e: &[Option<f64>]| {
            let mut r = vec![
                Cell::Text(trial.into()),
                Cell::Text(subject.into()),
                Cell::opt(acc, 2),
            ];
            r.extend(e.iter().map(|v| Cell::opt(*v, 2)));
            r
        };
        for r in &b.per_subject {
            out.push(row(&r.subject, r.svm_accuracy, &r.errors_m));
        }
        out.push(row("Mean", b.svm_accuracy, &b.errors_m));
    }
    if out.is_empty() {
        return Err(ReportError::invalid(name, "no rows"));
    }
    let (what, unit) = match t.metric {
        Table2Metric::FurthestPoint => ("furthest-point position error", "error"),
        Table2Metric::LoopClosure => ("loop-closure error", "loop closure"),
        Table2Metric::EndPoint => ("end-point error", "end-point error"),
        Table2Metric::EndDistance => (
            "end-distance error (a lower bound of the end-point error)",
            "end-distance error",
        ),
        Table2Metric::FootprintMean => ("mean error at the footprints", "footprint error"),
    };
    let phrases: Vec<String> = t.variants.iter().map(|v| variant_phrase(v)).collect();
    let mut header: Vec<String> = vec!["Trial".into(), "Subject".into(), "SVM accuracy [%]".into()];
    header.extend((t.variants.iter()).map(|v| format!("{unit} {} [m]", variant_label(v))));
    Ok(Table {
        name: name.into(),
        caption: format!(
            "Table II. SVM classification accuracy and {what} for walking, running and combined \
             trials, for the INS with {}.",
            and_list(&phrases)
        ),
        header,
        rows: out,
    })
}

/// The survey summary: each marker's position and 1-sigma horizontal uncertainty, and
/// the loop closure.
pub fn survey_summary(map: &SurveyMapFigure) -> Result<Table, ReportError> {
    const NAME: &str = "survey_summary";
    if map.markers.is_empty() {
        return Err(ReportError::invalid(NAME, "markers is empty"));
    }
    let mut rows: Vec<Vec<Cell>> = map
        .markers
        .iter()
        .map(|m| {
            vec![
                Cell::Text(m.id.to_string()),
                Cell::num(m.p_nav.x, 3),
                Cell::num(m.p_nav.y, 3),
                Cell::num(m.p_nav.z, 3),
                Cell::num(m.cov_xy[(0, 0)].max(0.0).sqrt(), 4),
                Cell::num(m.cov_xy[(1, 1)].max(0.0).sqrt(), 4),
            ]
        })
        .collect();
    rows.push(vec![
        Cell::Text("loop closure".into()),
        Cell::num(map.loop_closure_error_m, 3),
        Cell::Text(format!("over {:.1} m", map.path_length_m)),
        Cell::Empty,
        Cell::Empty,
        Cell::Empty,
    ]);
    Ok(Table {
        name: NAME.into(),
        caption: format!(
            "Survey of {}: marker positions in the map frame and their 1-sigma horizontal uncertainty; \
             last row: loop-closure error [m] of the chained transforms.",
            map.campaign
        ),
        header: vec![
            "Marker".into(),
            "x [m]".into(),
            "y [m]".into(),
            "z [m]".into(),
            "σx [m]".into(),
            "σy [m]".into(),
        ],
        rows,
    })
}

/// One trial of a motion-capture evaluation (the `trials` entries of
/// `footmark vicon-eval --json`): errors \[m\] after pyshoe's alignment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ViconEvalRow {
    /// Trial name.
    pub name: String,
    /// pyshoe's 2D ARMSE \[m\] (mean over samples of the RMS over x, y).
    pub armse_2d: f64,
    /// pyshoe's 3D ARMSE \[m\].
    pub armse_3d: f64,
    /// Usual 2D RMSE \[m\].
    pub rmse_2d: f64,
    /// Usual 3D RMSE \[m\].
    pub rmse_3d: f64,
    /// pyshoe's own 2D ARMSE \[m\] of the same trial, when known: `footmark vicon-eval`
    /// takes it from column `pyshoe_process_armse2d` of reference-pyshoe.csv (pyshoe's
    /// pipeline as it is, against the translated truth; mean 0.0558 m over the 44 trials).
    #[serde(default)]
    pub pyshoe_armse_2d: Option<f64>,
    /// The trial's labelled motion (`walk`, `run`) when the folder's labels.csv names it.
    #[serde(default)]
    pub motion: Option<String>,
}

/// One `footmark vicon-eval` run: how its zero-velocity flags were chosen and its trials.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ViconEvalSet {
    /// Short name of the run, e.g. `stored zv_shoe_opt` or `fscore` (legend, table name).
    pub label: String,
    /// Per-trial errors.
    pub trials: Vec<ViconEvalRow>,
    /// Where the thresholds came from (vicon-eval's `threshold_source`: `fixed`, `auto`,
    /// `adaptive-loo`, `stored flags (oracle)`, ...), when known.
    #[serde(default)]
    pub threshold_source: Option<String>,
    /// True when each trial's thresholds used that trial's own truth (an oracle).
    #[serde(default)]
    pub oracle: bool,
}

impl ViconEvalSet {
    /// The label as a file-name part: lower-case letters, digits and `_`.
    pub fn slug(&self) -> String {
        let words: Vec<String> = self
            .label
            .split(|c: char| !c.is_ascii_alphanumeric())
            .filter(|w| !w.is_empty())
            .map(str::to_ascii_lowercase)
            .collect();
        words.join("_")
    }
}

/// Per-trial motion-capture errors of one evaluation run and their mean.
pub fn vicon_eval_table(set: &ViconEvalSet) -> Result<Table, ReportError> {
    let name = match set.slug() {
        s if s.is_empty() => "vicon_eval_errors".to_string(),
        s => format!("vicon_eval_errors_{s}"),
    };
    let rows = &set.trials;
    if rows.is_empty() {
        return Err(ReportError::invalid(&name, "no trials"));
    }
    let mut out: Vec<Vec<Cell>> = rows
        .iter()
        .map(|r| {
            vec![
                Cell::Text(r.name.clone()),
                Cell::num(r.armse_2d, 4),
                Cell::num(r.armse_3d, 4),
                Cell::num(r.rmse_2d, 4),
                Cell::num(r.rmse_3d, 4),
                Cell::opt(r.pyshoe_armse_2d, 3),
            ]
        })
        .collect();
    let col = |f: fn(&ViconEvalRow) -> Option<f64>| {
        let v: Vec<f64> = rows.iter().filter_map(f).collect();
        if v.len() == rows.len() {
            mean(&v)
        } else {
            None
        }
    };
    out.push(vec![
        Cell::Text("Mean".into()),
        Cell::opt(col(|r| Some(r.armse_2d)), 4),
        Cell::opt(col(|r| Some(r.armse_3d)), 4),
        Cell::opt(col(|r| Some(r.rmse_2d)), 4),
        Cell::opt(col(|r| Some(r.rmse_3d)), 4),
        Cell::opt(col(|r| r.pyshoe_armse_2d), 4),
    ]);
    Ok(Table {
        name,
        caption: format!(
            "Position error of the INS ({}) on {} motion-capture trials after pyshoe's alignment: \
             pyshoe's ARMSE (mean over samples of the RMS over axes) and the usual RMSE, 2D and 3D, \
             with pyshoe's own 2D ARMSE where known.",
            set.label,
            rows.len()
        ),
        header: vec![
            "Trial".into(),
            "ARMSE 2D [m]".into(),
            "ARMSE 3D [m]".into(),
            "RMSE 2D [m]".into(),
            "RMSE 3D [m]".into(),
            "pyshoe ARMSE 2D [m]".into(),
        ],
        rows: out,
    })
}

/// One subject's optimal thresholds as the tuning step reports them (the `subjects`
/// entries of the tune JSON): gamma is the dimensionless detector threshold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SubjectGamma {
    /// Subject (or trial) label.
    pub subject: String,
    /// Optimal walking gamma, if tuned.
    #[serde(default)]
    pub walk: Option<f64>,
    /// Optimal running gamma, if tuned.
    #[serde(default)]
    pub run: Option<f64>,
}

/// Table I from already-tuned thresholds (same layout as [`table1_optimal_gamma`]).
pub fn table1_from_gammas(subjects: &[SubjectGamma]) -> Result<Table, ReportError> {
    if subjects.is_empty() {
        return Err(ReportError::invalid(TABLE1, "no subject"));
    }
    let scale = 1e-5;
    let row = |name: String, w: Option<f64>, r: Option<f64>| {
        vec![
            Cell::Text(name),
            Cell::opt(w.map(|g| g * scale), 2),
            Cell::opt(r.map(|g| g * scale), 2),
        ]
    };
    let mut rows: Vec<Vec<Cell>> = subjects
        .iter()
        .map(|s| row(s.subject.clone(), s.walk, s.run))
        .collect();
    let walks: Vec<f64> = subjects.iter().filter_map(|s| s.walk).collect();
    let runs: Vec<f64> = subjects.iter().filter_map(|s| s.run).collect();
    rows.push(row("Mean".into(), mean(&walks), mean(&runs)));
    Ok(Table {
        name: TABLE1.into(),
        caption:
            "Table I. Optimal walking and running zero-velocity thresholds γ (×10^5), found by \
                  maximising the F_β score against the motion-capture zero-velocity truth."
                .into(),
        header: vec![
            "Subject".into(),
            "γ_walk (×10^5)".into(),
            "γ_run (×10^5)".into(),
        ],
        rows,
    })
}

const TABLE1: &str = "table1_optimal_gamma";
