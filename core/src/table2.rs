//! The paper's Table II, the one type the benchmark writes and the report reads: SVM
//! accuracy and the error of each INS variant (one column per variant of the campaign, in
//! manifest order, labelled by the variant's name), per subject for walking, running and
//! run/walk trials, with means; written as CSV, Markdown and LaTeX.
//!
//! The paper's variants keep the paper's labels: a column named `gamma_walk`,
//! `gamma_run` or `gamma_adapt` ([`PAPER_VARIANTS`]) is headed `$\gamma_{walk}$`, ...
//! in LaTeX and `γ_walk`, ... in the report ([`Table2::symbol`]); any other column is
//! headed by its name.

use crate::motion::Motion;
use crate::table::{csv_field, latex_escape, markdown_table, Align, LatexGroup, LatexTable};
use std::fmt::Write as _;

/// The paper's variant names (the campaign's default variants), in the paper's column
/// order, each with the subscript of its threshold symbol (γ_walk, γ_run, γ_adapt).
pub const PAPER_VARIANTS: [(&str, &str); 3] = [
    ("gamma_walk", "walk"),
    ("gamma_run", "run"),
    ("gamma_adapt", "adapt"),
];

/// One subject's row: means over that subject's trials of one motion.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Table2Row {
    /// Subject id.
    pub subject: String,
    /// Number of trials averaged.
    pub trials: usize,
    /// SVM classification accuracy \[%\] (None without a classifier).
    pub svm_accuracy: Option<f64>,
    /// Mean error \[m\] of each variant ([`Table2::variants`] order; None where no trial of
    /// the subject was scored).
    pub errors_m: Vec<Option<f64>>,
}

/// One motion's block: per-subject rows and their means (the paper's "Mean" row: the
/// mean over subjects of the per-subject means).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Table2Block {
    /// Mean SVM accuracy \[%\].
    pub svm_accuracy: Option<f64>,
    /// Mean error \[m\] of each variant ([`Table2::variants`] order).
    pub errors_m: Vec<Option<f64>>,
    /// Per subject, sorted by id.
    pub per_subject: Vec<Table2Row>,
}

/// The mean of the values present, None when there is none.
fn mean_of(v: impl Iterator<Item = Option<f64>>) -> Option<f64> {
    let v: Vec<f64> = v.flatten().collect();
    (!v.is_empty()).then(|| v.iter().sum::<f64>() / v.len() as f64)
}

impl Table2Block {
    /// Builds the block of `columns` variants from rows, computing the means (over the rows
    /// that have a value).
    pub fn from_rows(per_subject: Vec<Table2Row>, columns: usize) -> Self {
        let errors_m = (0..columns)
            .map(|j| {
                mean_of(
                    per_subject
                        .iter()
                        .map(|r| r.errors_m.get(j).copied().flatten()),
                )
            })
            .collect();
        Self {
            svm_accuracy: mean_of(per_subject.iter().map(|r| r.svm_accuracy)),
            errors_m,
            per_subject,
        }
    }
}

/// What the error cells of a Table II hold.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Table2Metric {
    /// The paper's furthest-point 2D error \[m\] (marker campaigns).
    #[default]
    FurthestPoint,
    /// The horizontal loop-closure error \[m\] (loop campaigns).
    LoopClosure,
    /// The horizontal end-point error \[m\] (end-point campaigns giving every end point's
    /// offset from the start).
    EndPoint,
    /// The end-distance error \[m\], a lower bound of the end-point error (end-point
    /// campaigns giving only the distance of some end points from the start).
    EndDistance,
    /// The mean horizontal error \[m\] over a trial's footprints (footprint campaigns).
    FootprintMean,
}

impl Table2Metric {
    fn is_furthest_point(&self) -> bool {
        *self == Table2Metric::FurthestPoint
    }

    /// The metric's name in captions, e.g. `furthest-point 2D error`.
    pub fn caption(&self) -> &'static str {
        match self {
            Table2Metric::FurthestPoint => "furthest-point 2D error",
            Table2Metric::LoopClosure => "loop-closure error",
            Table2Metric::EndPoint => "end-point error",
            Table2Metric::EndDistance => {
                "end-distance error (a lower bound of the end-point error)"
            }
            Table2Metric::FootprintMean => "mean error at the footprints",
        }
    }

    /// The metric's column-group heading of the LaTeX table.
    fn heading(&self) -> &'static str {
        match self {
            Table2Metric::FurthestPoint => "Furthest Point Error",
            Table2Metric::LoopClosure => "Loop Closure Error",
            Table2Metric::EndPoint => "End Point Error",
            Table2Metric::EndDistance => "End Distance Error",
            Table2Metric::FootprintMean => "Mean Footprint Error",
        }
    }
}

/// Table II: one error column per variant (the campaign's variants in manifest order).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Table2 {
    /// The frame alignment of the errors (its label, e.g. `causal (first marker,
    /// first-segment heading)`).
    pub alignment: String,
    /// What the error cells hold (absent in JSON for the furthest-point error).
    #[serde(default, skip_serializing_if = "Table2Metric::is_furthest_point")]
    pub metric: Table2Metric,
    /// The variants' names: the error columns, in order.
    pub variants: Vec<String>,
    /// Walking trials.
    pub walking: Table2Block,
    /// Running trials.
    pub running: Table2Block,
    /// Run/walk trials.
    pub run_walk: Table2Block,
}

impl Table2 {
    /// The block of a trial kind; `None` for a motion that is not one of
    /// [`Motion::TRIALS`].
    pub fn block(&self, m: Motion) -> Option<&Table2Block> {
        match m {
            Motion::Walking => Some(&self.walking),
            Motion::Running => Some(&self.running),
            Motion::RunWalk => Some(&self.run_walk),
            _ => None,
        }
    }

    /// The three blocks in the paper's row order.
    pub fn blocks(&self) -> [(Motion, &Table2Block); 3] {
        [
            (Motion::Walking, &self.walking),
            (Motion::Running, &self.running),
            (Motion::RunWalk, &self.run_walk),
        ]
    }

    /// The column of the variant named `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.variants.iter().position(|v| v == name)
    }

    /// The threshold subscript of a paper variant's column (`walk` for `gamma_walk`, see
    /// [`PAPER_VARIANTS`]); None for any other name.
    pub fn symbol(name: &str) -> Option<&'static str> {
        PAPER_VARIANTS
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, s)| *s)
    }

    /// Checks that every row and mean has one error per variant; the error names the
    /// block and the subject.
    pub fn validate(&self) -> Result<(), String> {
        let n = self.variants.len();
        for (m, b) in self.blocks() {
            if b.errors_m.len() != n {
                return Err(format!(
                    "{}.errors_m: {} values for {n} variants",
                    m.name(),
                    b.errors_m.len()
                ));
            }
            for r in &b.per_subject {
                if r.errors_m.len() != n {
                    return Err(format!(
                        "{} subject '{}': errors_m has {} values for {n} variants",
                        m.name(),
                        r.subject,
                        r.errors_m.len()
                    ));
                }
            }
        }
        Ok(())
    }

    fn title(m: Motion) -> &'static str {
        match m {
            Motion::Walking => "Walking",
            Motion::Running => "Running",
            Motion::RunWalk => "Run/Walk",
            other => other.name(),
        }
    }

    /// CSV: `motion,subject,trials,svm_accuracy_pct,<variant>_m...` (for the default
    /// variants `gamma_walk_m,gamma_run_m,gamma_adapt_m`), one line per subject and a `mean`
    /// line per motion; empty cells for missing values.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("motion,subject,trials,svm_accuracy_pct");
        for v in &self.variants {
            s.push(',');
            s.push_str(&csv_field(&format!("{v}_m")));
        }
        s.push('\n');
        let c = |v: Option<f64>| v.map(|x| format!("{x:.6}")).unwrap_or_default();
        let errors = |e: &[Option<f64>]| -> String {
            (0..self.variants.len())
                .map(|j| format!(",{}", c(e.get(j).copied().flatten())))
                .collect()
        };
        for (m, b) in self.blocks() {
            for r in &b.per_subject {
                let _ = writeln!(
                    s,
                    "{},{},{},{}{}",
                    m.name(),
                    csv_field(&r.subject),
                    r.trials,
                    c(r.svm_accuracy),
                    errors(&r.errors_m)
                );
            }
            let n: usize = b.per_subject.iter().map(|r| r.trials).sum();
            let _ = writeln!(
                s,
                "{},mean,{},{}{}",
                m.name(),
                n,
                c(b.svm_accuracy),
                errors(&b.errors_m)
            );
        }
        s
    }

    /// Markdown table (accuracy to 2 decimals \[%\], errors to 2 decimals \[m\]; means bold,
    /// the lowest error of each row in italics) with the alignment in the caption.
    pub fn to_markdown(&self) -> String {
        let mut s = format!(
            "Table II: SVM accuracy and {} [m]; frame alignment: {}.\n\n",
            self.metric.caption(),
            self.alignment
        );
        let mut header = vec!["Trial", "Subject", "SVM accuracy (%)"];
        header.extend(self.variants.iter().map(String::as_str));
        let mut align = vec![Align::Default, Align::Default];
        align.resize(header.len(), Align::Right);
        let f = |v: Option<f64>| v.map(|x| format!("{x:.2}")).unwrap_or_else(|| "-".into());
        let fe = |v: Option<f64>, best: bool, bold: bool| -> String {
            let t = f(v);
            match (best && v.is_some(), bold) {
                (true, true) => format!("***{t}***"),
                (true, false) => format!("*{t}*"),
                (false, true) => format!("**{t}**"),
                (false, false) => t,
            }
        };
        let mut cells: Vec<Vec<String>> = Vec::new();
        for (m, b) in self.blocks() {
            let mut rows: Vec<MdRow> = (b.per_subject)
                .iter()
                .map(|r| {
                    (
                        r.subject.as_str(),
                        r.svm_accuracy,
                        self.cells(&r.errors_m),
                        false,
                    )
                })
                .collect();
            rows.push(("Mean", b.svm_accuracy, self.cells(&b.errors_m), true));
            for (i, (sub, acc, e, bold)) in rows.into_iter().enumerate() {
                let best = argmin_opt(&e);
                let acc = if bold {
                    format!("**{}**", f(acc))
                } else {
                    f(acc)
                };
                let mut row = vec![
                    if i == 0 { Self::title(m) } else { "" }.to_string(),
                    sub.to_string(),
                    acc,
                ];
                row.extend((e.iter().enumerate()).map(|(j, v)| fe(*v, best == Some(j), bold)));
                cells.push(row);
            }
        }
        s.push_str(&markdown_table(&header, &align, &cells));
        s
    }

    /// `errors` padded (or cut) to one cell per variant.
    fn cells(&self, errors: &[Option<f64>]) -> Vec<Option<f64>> {
        (0..self.variants.len())
            .map(|j| errors.get(j).copied().flatten())
            .collect()
    }

    /// A variant's LaTeX column heading: `$\gamma_{walk}$` for `gamma_walk`, ..., else
    /// the name.
    fn latex_heading(name: &str) -> String {
        match Self::symbol(name) {
            Some(s) => format!("$\\gamma_{{{s}}}$"),
            None => latex_escape(name),
        }
    }

    /// LaTeX `table` (booktabs and multirow, as the paper's; [`LatexTable`]), with the
    /// alignment in the caption; means bold.
    pub fn to_latex(&self) -> String {
        let f = |v: Option<f64>| v.map(|x| format!("{x:.2}")).unwrap_or_else(|| "--".into());
        let n = self.variants.len();
        let headings: Vec<String> = self
            .variants
            .iter()
            .map(|v| Self::latex_heading(v))
            .collect();
        let header = vec![
            (
                format!(
                    "\\multirow{{2}}{{*}}{{\\textbf{{Trial}}}} & \\multirow{{2}}{{*}}{{\\textbf{{Subject}}}} & \\multirow{{2}}{{*}}{{\\textbf{{SVM Accuracy (\\%)}}}} & \\multicolumn{{{n}}}{{c}}{{\\textbf{{{} (m)}}}}",
                    self.metric.heading()
                ),
                format!("\\cline{{4-{}}}", 3 + n),
            ),
            (
                format!(" & & & {}", headings.join(" & ")),
                "\\midrule".to_string(),
            ),
        ];
        let groups = (self.blocks().into_iter())
            .map(|(m, b)| {
                let mut rows: Vec<Vec<String>> = (b.per_subject.iter())
                    .map(|r| {
                        let mut row = vec![latex_escape(&r.subject), f(r.svm_accuracy)];
                        row.extend(self.cells(&r.errors_m).into_iter().map(f));
                        row
                    })
                    .collect();
                let mut mean = vec![
                    "Mean".to_string(),
                    format!("\\textbf{{{}}}", f(b.svm_accuracy)),
                ];
                mean.extend(
                    (self.cells(&b.errors_m).into_iter()).map(|v| format!("\\textbf{{{}}}", f(v))),
                );
                rows.push(mean);
                LatexGroup {
                    title: Some(Self::title(m).to_string()),
                    rows,
                }
            })
            .collect();
        LatexTable {
            placement: String::new(),
            caption: format!(
                "SVM classification accuracy and {} (m) for walking, running and combined motion trials. Frame alignment: {}.",
                self.metric.caption(),
                latex_escape(&self.alignment)
            ),
            label: "tab:endRMSE".into(),
            columns: "c".repeat(3 + n),
            header,
            groups,
        }
        .render()
    }
}

/// (subject, accuracy, errors, is the mean row)
type MdRow<'a> = (&'a str, Option<f64>, Vec<Option<f64>>, bool);

fn argmin_opt(v: &[Option<f64>]) -> Option<usize> {
    let mut best: Option<usize> = None;
    for (i, x) in v.iter().enumerate() {
        if let Some(x) = x {
            if best.is_none_or(|b| v[b].is_none_or(|y| *x < y)) {
                best = Some(i);
            }
        }
    }
    best
}

/// Table II as results.json version 1 wrote it (three fixed columns `gamma_walk`,
/// `gamma_run`, `gamma_adapt`); read with [`Table2::from`] into [`Table2`] with those
/// three variants.
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
pub struct Table2V1 {
    /// See [`Table2::alignment`].
    pub alignment: String,
    /// See [`Table2::metric`].
    #[serde(default)]
    pub metric: Table2Metric,
    /// Walking trials.
    pub walking: Table2BlockV1,
    /// Running trials.
    pub running: Table2BlockV1,
    /// Run/walk trials.
    pub run_walk: Table2BlockV1,
}

/// A block of [`Table2V1`].
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
pub struct Table2BlockV1 {
    /// Mean SVM accuracy \[%\].
    pub svm_accuracy: Option<f64>,
    /// Mean error \[m\], gamma_walk.
    pub gamma_walk: Option<f64>,
    /// Mean error \[m\], gamma_run.
    pub gamma_run: Option<f64>,
    /// Mean error \[m\], gamma_adapt.
    pub gamma_adapt: Option<f64>,
    /// Per subject.
    pub per_subject: Vec<Table2RowV1>,
}

/// A row of [`Table2V1`].
#[derive(Debug, Clone, PartialEq, serde::Deserialize)]
pub struct Table2RowV1 {
    /// Subject id.
    pub subject: String,
    /// Number of trials averaged.
    pub trials: usize,
    /// SVM classification accuracy \[%\].
    pub svm_accuracy: Option<f64>,
    /// Mean error \[m\], gamma_walk.
    pub gamma_walk: Option<f64>,
    /// Mean error \[m\], gamma_run.
    pub gamma_run: Option<f64>,
    /// Mean error \[m\], gamma_adapt.
    pub gamma_adapt: Option<f64>,
}

impl From<Table2BlockV1> for Table2Block {
    fn from(b: Table2BlockV1) -> Self {
        Table2Block {
            svm_accuracy: b.svm_accuracy,
            errors_m: vec![b.gamma_walk, b.gamma_run, b.gamma_adapt],
            per_subject: (b.per_subject.into_iter())
                .map(|r| Table2Row {
                    subject: r.subject,
                    trials: r.trials,
                    svm_accuracy: r.svm_accuracy,
                    errors_m: vec![r.gamma_walk, r.gamma_run, r.gamma_adapt],
                })
                .collect(),
        }
    }
}

impl From<Table2V1> for Table2 {
    fn from(t: Table2V1) -> Self {
        Table2 {
            alignment: t.alignment,
            metric: t.metric,
            variants: PAPER_VARIANTS.iter().map(|(n, _)| n.to_string()).collect(),
            walking: t.walking.into(),
            running: t.running.into(),
            run_walk: t.run_walk.into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(s: &str, a: f64, e: &[f64]) -> Table2Row {
        Table2Row {
            subject: s.into(),
            trials: 3,
            svm_accuracy: Some(a),
            errors_m: e.iter().map(|x| Some(*x)).collect(),
        }
    }

    fn paper() -> Vec<String> {
        PAPER_VARIANTS.iter().map(|(n, _)| n.to_string()).collect()
    }

    /// The paper's walking block for subjects 1 and 2.
    fn table() -> Table2 {
        let b = Table2Block::from_rows(
            vec![
                row("1", 99.01, &[2.17, 3.68, 2.24]),
                row("2", 97.93, &[1.33, 2.32, 1.26]),
            ],
            3,
        );
        Table2 {
            alignment: "causal (first marker, first-segment heading)".into(),
            metric: Table2Metric::FurthestPoint,
            variants: paper(),
            walking: b.clone(),
            running: b.clone(),
            run_walk: Table2Block::from_rows(vec![], 3),
        }
    }

    #[test]
    fn means_are_over_subjects() {
        let t = table();
        assert!((t.walking.svm_accuracy.unwrap() - 98.47).abs() < 1e-12);
        assert!((t.walking.errors_m[0].unwrap() - 1.75).abs() < 1e-12);
        assert_eq!(t.run_walk.errors_m, vec![None, None, None]);
        assert_eq!(t.validate(), Ok(()));
        let mut bad = t.clone();
        bad.running.per_subject[1].errors_m.pop();
        assert_eq!(
            bad.validate().unwrap_err(),
            "running subject '2': errors_m has 2 values for 3 variants"
        );
    }

    #[test]
    fn writers_agree_with_the_numbers() {
        let t = table();
        let csv = t.to_csv();
        let mut lines = csv.lines();
        assert_eq!(
            lines.next().unwrap(),
            "motion,subject,trials,svm_accuracy_pct,gamma_walk_m,gamma_run_m,gamma_adapt_m"
        );
        assert_eq!(
            lines.next().unwrap(),
            "walking,1,3,99.010000,2.170000,3.680000,2.240000"
        );
        assert!(csv.contains("walking,mean,6,98.470000,1.750000,3.000000,1.750000\n"));
        assert!(csv.contains("run_walk,mean,0,,,,\n"));
        let md = t.to_markdown();
        assert!(md.contains("frame alignment: causal"));
        assert!(
            md.contains("| Walking | 1 | 99.01 | *2.17* | 3.68 | 2.24 |"),
            "{md}"
        );
        assert!(
            md.contains("|  | 2 | 97.93 | 1.33 | 2.32 | *1.26* |"),
            "{md}"
        );
        assert!(
            md.contains("| Run/Walk | Mean | **-** | **-** | **-** | **-** |"),
            "{md}"
        );
        let tex = t.to_latex();
        assert!(tex.contains("\\begin{tabular}{cccccc}\n"), "{tex}");
        assert!(tex.contains(
            "\\multicolumn{3}{c}{\\textbf{Furthest Point Error (m)}} \\\\ \\cline{4-6}\n"
        ));
        assert!(tex.contains(
            "\n & & & $\\gamma_{walk}$ & $\\gamma_{run}$ & $\\gamma_{adapt}$ \\\\ \\midrule\n"
        ));
        assert!(tex.contains("\\multirow{3}{*}{Walking} & 1 & 99.01 & 2.17 & 3.68 & 2.24 \\\\"));
        assert!(tex.contains("& Mean & \\textbf{98.47} & \\textbf{1.75} & \\textbf{3.00} & \\textbf{1.75} \\\\ \\midrule"));
        assert!(tex.contains("\nRun/Walk & Mean & \\textbf{--} & \\textbf{--} & \\textbf{--} & \\textbf{--} \\\\ \\bottomrule\n"));
        assert_eq!(
            tex.matches("\\begin{").count(),
            tex.matches("\\end{").count()
        );
    }

    /// Any variant is a column, labelled by its name, in the writers of every format.
    #[test]
    fn other_variants_are_columns_named_by_the_variant() {
        let b = Table2Block::from_rows(vec![row("1", 90.0, &[2.0, 1.5])], 2);
        let t = Table2 {
            alignment: "none".into(),
            metric: Table2Metric::LoopClosure,
            variants: vec!["gamma_adapt".into(), "my_filter".into()],
            walking: b.clone(),
            running: b,
            run_walk: Table2Block::from_rows(vec![], 2),
        };
        let csv = t.to_csv();
        assert!(csv.starts_with("motion,subject,trials,svm_accuracy_pct,gamma_adapt_m,my_filter_m\nwalking,1,3,90.000000,2.000000,1.500000\n"), "{csv}");
        let md = t.to_markdown();
        assert!(md.contains("| Trial | Subject | SVM accuracy (%) | gamma_adapt | my_filter |\n|---|---|---:|---:|---:|\n"), "{md}");
        assert!(
            md.contains("| Walking | 1 | 90.00 | 2.00 | *1.50* |"),
            "{md}"
        );
        assert!(md.contains("loop-closure error"));
        let tex = t.to_latex();
        assert!(tex.contains("\\begin{tabular}{ccccc}\n"), "{tex}");
        assert!(
            tex.contains("\\multicolumn{2}{c}{\\textbf{Loop Closure Error (m)}} \\\\ \\cline{4-5}")
        );
        assert!(tex.contains(" & & & $\\gamma_{adapt}$ & my\\_filter \\\\ \\midrule"));
        assert!(tex.contains("\\multirow{2}{*}{Walking} & 1 & 90.00 & 2.00 & 1.50 \\\\"));
    }

    #[test]
    fn version_1_reads_as_the_three_paper_columns() {
        let b = |w: f64| Table2BlockV1 {
            svm_accuracy: Some(95.0),
            gamma_walk: Some(w),
            gamma_run: Some(2.0 * w),
            gamma_adapt: None,
            per_subject: vec![Table2RowV1 {
                subject: "1".into(),
                trials: 2,
                svm_accuracy: Some(95.0),
                gamma_walk: Some(w),
                gamma_run: Some(2.0 * w),
                gamma_adapt: None,
            }],
        };
        let t: Table2 = Table2V1 {
            alignment: "causal".into(),
            metric: Table2Metric::FurthestPoint,
            walking: b(1.0),
            running: b(3.0),
            run_walk: b(5.0),
        }
        .into();
        assert_eq!(t.variants, paper());
        assert_eq!(t.running.errors_m, vec![Some(3.0), Some(6.0), None]);
        assert_eq!(t.run_walk.per_subject[0].errors_m[1], Some(10.0));
        assert_eq!(t.run_walk.per_subject[0].trials, 2);
        assert_eq!(t.validate(), Ok(()));
    }
}
