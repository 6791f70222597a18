//! The paper's Table II: SVM accuracy and furthest-point error with gamma_walk,
//! gamma_run and gamma_adapt, per subject for walking, running and run/walk, with means;
//! written as JSON, CSV, Markdown and LaTeX.

use crate::campaign::Motion;
use footmark_core::table::{csv_field, latex_escape, markdown_table, Align};
use std::fmt::Write as _;

/// One subject's row: means over that subject's trials of one motion.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Table2Row {
    /// Subject id.
    pub subject: String,
    /// Number of trials averaged.
    pub trials: usize,
    /// SVM classification accuracy [%] (None without a classifier).
    pub svm_accuracy: Option<f64>,
    /// Mean furthest-point 2D error \[m\] with the subject's gamma_walk.
    pub gamma_walk: Option<f64>,
    /// Mean furthest-point 2D error \[m\] with the subject's gamma_run.
    pub gamma_run: Option<f64>,
    /// Mean furthest-point 2D error \[m\] with the adaptive threshold.
    pub gamma_adapt: Option<f64>,
}

/// One motion's block: per-subject rows and their means (the paper's "Mean" row: the
/// mean over subjects of the per-subject means).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Table2Block {
    /// Mean SVM accuracy [%].
    pub svm_accuracy: Option<f64>,
    /// Mean furthest-point error \[m\], gamma_walk.
    pub gamma_walk: Option<f64>,
    /// Mean furthest-point error \[m\], gamma_run.
    pub gamma_run: Option<f64>,
    /// Mean furthest-point error \[m\], gamma_adapt.
    pub gamma_adapt: Option<f64>,
    /// Per subject, sorted by id.
    pub per_subject: Vec<Table2Row>,
}

impl Table2Block {
    /// Builds the block from rows, computing the means (over the rows that have a value).
    pub fn from_rows(per_subject: Vec<Table2Row>) -> Self {
        let mean = |f: &dyn Fn(&Table2Row) -> Option<f64>| -> Option<f64> {
            let v: Vec<f64> = per_subject.iter().filter_map(f).collect();
            if v.is_empty() {
                None
            } else {
                Some(v.iter().sum::<f64>() / v.len() as f64)
            }
        };
        Self {
            svm_accuracy: mean(&|r| r.svm_accuracy),
            gamma_walk: mean(&|r| r.gamma_walk),
            gamma_run: mean(&|r| r.gamma_run),
            gamma_adapt: mean(&|r| r.gamma_adapt),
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
}

impl Table2Metric {
    fn is_furthest_point(&self) -> bool {
        *self == Table2Metric::FurthestPoint
    }

    /// The metric's name in captions.
    fn caption(&self) -> &'static str {
        match self {
            Table2Metric::FurthestPoint => "furthest-point 2D error",
            Table2Metric::LoopClosure => "loop-closure error",
        }
    }
}

/// Table II.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Table2 {
    /// The frame alignment of the errors (its label, see `FrameAlignment::label`).
    pub alignment: String,
    /// What the error cells hold (absent in JSON for the furthest-point error).
    #[serde(default, skip_serializing_if = "Table2Metric::is_furthest_point")]
    pub metric: Table2Metric,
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
    fn blocks(&self) -> [(Motion, &Table2Block); 3] {
        [
            (Motion::Walking, &self.walking),
            (Motion::Running, &self.running),
            (Motion::RunWalk, &self.run_walk),
        ]
    }

    fn title(m: Motion) -> &'static str {
        match m {
            Motion::Walking => "Walking",
            Motion::Running => "Running",
            Motion::RunWalk => "Run/Walk",
            other => other.name(),
        }
    }

    /// CSV: `motion,subject,trials,svm_accuracy_pct,gamma_walk_m,gamma_run_m,gamma_adapt_m`,
    /// one line per subject and a `mean` line per motion; empty cells for missing values.
    pub fn to_csv(&self) -> String {
        let mut s = String::from(
            "motion,subject,trials,svm_accuracy_pct,gamma_walk_m,gamma_run_m,gamma_adapt_m\n",
        );
        let c = |v: Option<f64>| v.map(|x| format!("{x:.6}")).unwrap_or_default();
        for (m, b) in self.blocks() {
            for r in &b.per_subject {
                let _ = writeln!(
                    s,
                    "{},{},{},{},{},{},{}",
                    m.name(),
                    csv_field(&r.subject),
                    r.trials,
                    c(r.svm_accuracy),
                    c(r.gamma_walk),
                    c(r.gamma_run),
                    c(r.gamma_adapt)
                );
            }
            let n: usize = b.per_subject.iter().map(|r| r.trials).sum();
            let _ = writeln!(
                s,
                "{},mean,{},{},{},{},{}",
                m.name(),
                n,
                c(b.svm_accuracy),
                c(b.gamma_walk),
                c(b.gamma_run),
                c(b.gamma_adapt)
            );
        }
        s
    }

    /// Markdown table (accuracy to 2 decimals [%], errors to 2 decimals \[m\]; means bold,
    /// the lowest error of each row in italics) with the alignment in the caption.
    pub fn to_markdown(&self) -> String {
        let mut s = format!(
            "Table II: SVM accuracy and {} [m]; frame alignment: {}.\n\n",
            self.metric.caption(),
            self.alignment
        );
        let header = [
            "Trial",
            "Subject",
            "SVM accuracy (%)",
            "gamma_walk",
            "gamma_run",
            "gamma_adapt",
        ];
        let align = [
            Align::Default,
            Align::Default,
            Align::Right,
            Align::Right,
            Align::Right,
            Align::Right,
        ];
        let mut cells: Vec<Vec<String>> = Vec::new();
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
        for (m, b) in self.blocks() {
            let mut rows: Vec<MdRow> = b
                .per_subject
                .iter()
                .map(|r| {
                    (
                        r.subject.clone(),
                        r.svm_accuracy,
                        [r.gamma_walk, r.gamma_run, r.gamma_adapt],
                        false,
                    )
                })
                .collect();
            rows.push((
                "Mean".into(),
                b.svm_accuracy,
                [b.gamma_walk, b.gamma_run, b.gamma_adapt],
                true,
            ));
            for (i, (sub, acc, e, bold)) in rows.iter().enumerate() {
                let best = argmin_opt(e);
                let acc = if *bold {
                    format!("**{}**", f(*acc))
                } else {
                    f(*acc)
                };
                cells.push(vec![
                    if i == 0 { Self::title(m) } else { "" }.to_string(),
                    sub.clone(),
                    acc,
                    fe(e[0], best == Some(0), *bold),
                    fe(e[1], best == Some(1), *bold),
                    fe(e[2], best == Some(2), *bold),
                ]);
            }
        }
        s.push_str(&markdown_table(&header, &align, &cells));
        s
    }

    /// LaTeX `table` (booktabs and multirow, as the paper's), with the alignment in the
    /// caption; means bold.
    pub fn to_latex(&self) -> String {
        let f = |v: Option<f64>| v.map(|x| format!("{x:.2}")).unwrap_or_else(|| "--".into());
        let mut s = String::new();
        s.push_str("\\begin{table}[]\n\\centering\n");
        let _ = writeln!(
            s,
            "\\caption{{SVM classification accuracy and {} (m) for walking, running and combined motion trials. Frame alignment: {}.}}",
            self.metric.caption(),
            latex_escape(&self.alignment)
        );
        s.push_str("\\label{tab:endRMSE}\n\\begin{tabular}{cccccc}\n\\toprule\n");
        let _ = writeln!(
            s,
            "\\multirow{{2}}{{*}}{{\\textbf{{Trial}}}} & \\multirow{{2}}{{*}}{{\\textbf{{Subject}}}} & \\multirow{{2}}{{*}}{{\\textbf{{SVM Accuracy (\\%)}}}} & \\multicolumn{{3}}{{c}}{{\\textbf{{{} (m)}}}} \\\\ \\cline{{4-6}}",
            match self.metric {
                Table2Metric::FurthestPoint => "Furthest Point Error",
                Table2Metric::LoopClosure => "Loop Closure Error",
            }
        );
        s.push_str(
            " & & & $\\gamma_{walk}$ & $\\gamma_{run}$ & $\\gamma_{adapt}$ \\\\ \\midrule\n",
        );
        for (bi, (m, b)) in self.blocks().into_iter().enumerate() {
            let n = b.per_subject.len() + 1;
            for (i, r) in b.per_subject.iter().enumerate() {
                let first = if i == 0 {
                    format!("\\multirow{{{n}}}{{*}}{{{}}}", Self::title(m))
                } else {
                    String::new()
                };
                let _ = writeln!(
                    s,
                    "{first} & {} & {} & {} & {} & {} \\\\",
                    latex_escape(&r.subject),
                    f(r.svm_accuracy),
                    f(r.gamma_walk),
                    f(r.gamma_run),
                    f(r.gamma_adapt)
                );
            }
            let first = if b.per_subject.is_empty() {
                Self::title(m).to_string()
            } else {
                String::new()
            };
            let _ = writeln!(
                s,
                "{first} & Mean & \\textbf{{{}}} & \\textbf{{{}}} & \\textbf{{{}}} & \\textbf{{{}}} \\\\ {}",
                f(b.svm_accuracy),
                f(b.gamma_walk),
                f(b.gamma_run),
                f(b.gamma_adapt),
                if bi < 2 { "\\midrule" } else { "\\bottomrule" }
            );
        }
        s.push_str("\\end{tabular}\n\\end{table}\n");
        s
    }
}

/// (subject, accuracy, errors, is the mean row)
type MdRow = (String, Option<f64>, [Option<f64>; 3], bool);

fn argmin_opt(v: &[Option<f64>; 3]) -> Option<usize> {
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

#[cfg(test)]
mod tests {
    use super::*;

    fn row(s: &str, a: f64, w: f64, r: f64, ad: f64) -> Table2Row {
        Table2Row {
            subject: s.into(),
            trials: 3,
            svm_accuracy: Some(a),
            gamma_walk: Some(w),
            gamma_run: Some(r),
            gamma_adapt: Some(ad),
        }
    }

    /// The paper's walking block for subjects 1 and 2.
    fn table() -> Table2 {
        let b = Table2Block::from_rows(vec![
            row("1", 99.01, 2.17, 3.68, 2.24),
            row("2", 97.93, 1.33, 2.32, 1.26),
        ]);
        Table2 {
            alignment: "causal (first marker, first-segment heading)".into(),
            metric: Table2Metric::FurthestPoint,
            walking: b.clone(),
            running: b.clone(),
            run_walk: Table2Block::from_rows(vec![]),
        }
    }

    #[test]
    fn means_are_over_subjects() {
        let t = table();
        assert!((t.walking.svm_accuracy.unwrap() - 98.47).abs() < 1e-12);
        assert!((t.walking.gamma_walk.unwrap() - 1.75).abs() < 1e-12);
        assert_eq!(t.run_walk.gamma_adapt, None);
        let j = serde_json::to_value(&t).unwrap();
        for k in ["walking", "running", "run_walk"] {
            for f in [
                "svm_accuracy",
                "gamma_walk",
                "gamma_run",
                "gamma_adapt",
                "per_subject",
            ] {
                assert!(j[k].get(f).is_some(), "{k}.{f}");
            }
        }
        let back: Table2 = serde_json::from_value(j).unwrap();
        assert_eq!(back, t);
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
        assert!(tex.contains("\\multirow{3}{*}{Walking} & 1 & 99.01 & 2.17 & 3.68 & 2.24 \\\\"));
        assert!(tex.contains("& Mean & \\textbf{98.47} & \\textbf{1.75} & \\textbf{3.00} & \\textbf{1.75} \\\\ \\midrule"));
        assert!(tex.contains("Run/Walk & Mean & \\textbf{--}"));
        assert_eq!(
            tex.matches("\\begin{").count(),
            tex.matches("\\end{").count()
        );
    }
}
