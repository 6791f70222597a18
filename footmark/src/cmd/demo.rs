//! `footmark demo`: the whole pipeline on simulated data (no files needed): motion-capture
//! sessions -> threshold tuning (Fig. 5a-d, Table I) -> classifier training (Fig. 3, 6)
//! -> survey (map, summary) -> hallway benchmark (Fig. 4, Table II) -> report. The steps
//! are `footmark_study::demo`'s; results are seeded and deterministic.

use super::common::print_json;
use footmark_study::demo::{run_demo, DemoConfig};
use footmark_study::run_summaries::{DemoSummary, ReportFiles};
use std::path::PathBuf;
use std::time::Instant;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Example:\n  footmark demo --out out/demo\n  footmark demo --out out/demo --subjects 2 --trials 1 --seed 7 --json"
)]
pub struct Args {
    /// Output folder: results/ (JSON) and report/ (figures, tables, report.pdf, index.html)
    #[arg(long)]
    pub out: PathBuf,
    /// Simulated subjects (the paper's campaign: 5)
    #[arg(long, default_value_t = 5, value_parser = clap::value_parser!(u32).range(1..=5))]
    pub subjects: u32,
    /// Hallway trials per subject and kind (walking, running, run/walk; the paper's: 3)
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=3))]
    pub trials: u32,
    /// Seed of every random step
    #[arg(long, default_value_t = 2017)]
    pub seed: u64,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

/// The flags as the library configuration, in one place.
pub fn config(a: &Args) -> DemoConfig {
    DemoConfig {
        out: a.out.clone(),
        subjects: a.subjects,
        trials: a.trials,
        seed: a.seed,
        png_scale: 2.0,
    }
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let mut step = |name: &str, t0: Instant| {
        errln!("demo: {name} done ({:.1} s)", t0.elapsed().as_secs_f64());
    };
    let d = run_demo(&config(&a), &mut step)?;
    if a.json {
        let summary = DemoSummary {
            format: DemoSummary::format(),
            version: DemoSummary::version(),
            files: ReportFiles::of(&d.report),
            results: d.input_path.display().to_string(),
            elapsed_s: d.elapsed_s,
            table1: d.input.table1.clone(),
            table2: d.bench.table2.clone(),
            findings: d.bench.findings.clone(),
            six_class_mean_accuracy: d.six_class_mean_accuracy,
        };
        print_json(&serde_json::to_value(&summary)?)
    } else {
        outln!(
            "report: {} ({} pages)",
            d.report.pdf.display(),
            d.report.pages
        )?;
        outln!("index:  {}", d.report.index_html.display())?;
        outln!("demo took {:.1} s", d.elapsed_s)?;
        Ok(())
    }
}
