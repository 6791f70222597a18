//! The typed `--json` objects of the commands that run a study or a campaign: `bench`
//! (`footmark-bench`), `report` (`footmark-report`) and `demo` (`footmark-demo`). Like
//! [`crate::summaries`], each carries `format` and `version`; the commands print them
//! through `serde_json::to_value`, so keys are sorted. Paths are as given on the command
//! line (or joined to it).

use footmark_benchmark::run::Findings;
use footmark_benchmark::CampaignResult;
use footmark_core::table2::Table2;
use footmark_reports::report::ReportOutput;
use footmark_reports::tables::SubjectGamma;
use serde::Serialize;
use std::path::Path;

/// One figure the report wrote.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FigureEntry {
    /// File stem, e.g. `fig5a_mocap_trajectory`.
    pub name: String,
    /// Title.
    pub title: String,
    /// SVG file.
    pub svg: String,
    /// PDF file.
    pub pdf: String,
    /// PNG preview.
    pub png: String,
}

/// One table the report wrote.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TableEntry {
    /// File stem.
    pub name: String,
    /// Markdown file.
    pub markdown: String,
    /// CSV file.
    pub csv: String,
    /// LaTeX file.
    pub latex: String,
}

/// What a report consists of (shared by `report` and `demo`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReportFiles {
    /// The report PDF.
    pub report_pdf: String,
    /// The HTML index.
    pub index_html: String,
    /// Pages of the PDF.
    pub pages: usize,
    /// Figures, in report order.
    pub figures: Vec<FigureEntry>,
    /// Tables, in report order.
    pub tables: Vec<TableEntry>,
    /// Parts of the input that were absent.
    pub missing: Vec<String>,
}

impl ReportFiles {
    /// The files of `out`.
    pub fn of(out: &ReportOutput) -> Self {
        let s = |p: &Path| p.display().to_string();
        Self {
            report_pdf: s(&out.pdf),
            index_html: s(&out.index_html),
            pages: out.pages,
            figures: (out.figures.iter())
                .map(|f| FigureEntry {
                    name: f.figure.name.clone(),
                    title: f.figure.title.clone(),
                    svg: s(&f.svg),
                    pdf: s(&f.pdf),
                    png: s(&f.png),
                })
                .collect(),
            tables: (out.tables.iter())
                .map(|t| TableEntry {
                    name: t.name.clone(),
                    markdown: s(&t.markdown),
                    csv: s(&t.csv),
                    latex: s(&t.latex),
                })
                .collect(),
            missing: out.missing.clone(),
        }
    }
}

/// `footmark report --json` (format `footmark-report`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReportSummary {
    /// `footmark-report`.
    pub format: String,
    /// Format version.
    pub version: u32,
    /// What the report consists of.
    #[serde(flatten)]
    pub files: ReportFiles,
}
crate::summaries::summary_format!(ReportSummary, "footmark-report");

impl ReportSummary {
    /// The summary of the report `out`.
    pub fn of(out: &ReportOutput) -> Self {
        Self {
            format: Self::format(),
            version: Self::version(),
            files: ReportFiles::of(out),
        }
    }
}

/// `footmark demo --json` (format `footmark-demo`): the report's files and the study's
/// headline results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DemoSummary {
    /// `footmark-demo`.
    pub format: String,
    /// Format version.
    pub version: u32,
    /// The report's files.
    #[serde(flatten)]
    pub files: ReportFiles,
    /// The report input file (report-input.json).
    pub results: String,
    /// Wall-clock time of the demo \[s\].
    pub elapsed_s: f64,
    /// Table I: each subject's tuned thresholds.
    pub table1: Vec<SubjectGamma>,
    /// Table II of the simulated campaign.
    pub table2: Table2,
    /// The paper's findings, checked on Table II.
    pub findings: Findings,
    /// Mean accuracy of the six-class classifier \[%\].
    pub six_class_mean_accuracy: f64,
}
crate::summaries::summary_format!(DemoSummary, "footmark-demo");

/// `footmark bench --json` (format `footmark-bench`): where the campaign's results went,
/// its Table II and findings. The full results are results.json (`footmark-bench-results`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BenchSummary {
    /// `footmark-bench`.
    pub format: String,
    /// Format version.
    pub version: u32,
    /// The campaign's name.
    pub campaign: String,
    /// The manifest file.
    pub manifest: String,
    /// The output folder.
    pub out: String,
    /// results.json in it.
    pub results: String,
    /// Trials run.
    pub trials: usize,
    /// The variants, in manifest order.
    pub variants: Vec<String>,
    /// The alignment of `table2`.
    pub alignment: String,
    /// Table II with the campaign's first alignment.
    pub table2: Table2,
    /// Table II with each alignment.
    pub table2_by_alignment: Vec<Table2>,
    /// The paper's findings, checked on `table2`.
    pub findings: Findings,
    /// Trials and variants that could not be scored, each with its reason.
    pub failed: Vec<String>,
}
crate::summaries::summary_format!(BenchSummary, "footmark-bench");

impl BenchSummary {
    /// The summary of campaign result `r` written to `out`.
    pub fn of(r: &CampaignResult, out: &Path) -> Self {
        Self {
            format: Self::format(),
            version: Self::version(),
            campaign: r.name.clone(),
            manifest: r.manifest.clone(),
            out: out.display().to_string(),
            results: out.join("results.json").display().to_string(),
            trials: r.trials.len(),
            variants: r.variants.iter().map(|v| v.name.clone()).collect(),
            alignment: r.table2.alignment.clone(),
            table2: r.table2.clone(),
            table2_by_alignment: r.table2_by_alignment.clone(),
            findings: r.findings.clone(),
            failed: failed(r),
        }
    }
}

/// The trials that could not be scored at all (once each) and the variants that could
/// not be scored on the others: `trial: reason`, `trial variant: reason`.
pub fn failed(r: &CampaignResult) -> Vec<String> {
    (r.trials.iter())
        .flat_map(|t| {
            let whole = t.error.as_ref().map(|e| format!("{}: {e}", t.id));
            let each = t.variants.iter().filter(move |_| t.error.is_none());
            whole.into_iter().chain(each.filter_map(move |v| {
                v.error
                    .as_ref()
                    .map(|e| format!("{} {}: {e}", t.id, v.variant))
            }))
        })
        .collect()
}

/// `footmark footprints --json` (format `footmark-footprints`): the footprints found in a
/// dense truth, one per stance of the truth's own foot speed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FootprintsSummary {
    /// `footmark-footprints`.
    pub format: String,
    /// Format version.
    pub version: u32,
    /// The dense truth read.
    pub truth: String,
    /// The footprint CSV written (`t,x,y,z`).
    pub out: String,
    /// Truth samples read.
    pub samples: usize,
    /// Footprints found.
    pub footprints: usize,
    /// Foot-speed threshold of a stance \[m/s\].
    pub speed_threshold_mps: f64,
    /// Shortest stance kept \[s\].
    pub min_stance_s: f64,
    /// Median interval between footprints \[s\] (None with fewer than 2).
    pub median_interval_s: Option<f64>,
    /// Horizontal distance walked along the footprints \[m\].
    pub distance_walked_m: f64,
}
crate::summaries::summary_format!(FootprintsSummary, "footmark-footprints");
