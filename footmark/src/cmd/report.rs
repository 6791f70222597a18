//! `footmark report`: figures, tables, report PDF and index.html from a results folder.
//! The folder is read by `footmark_study::collect` (result files by their `format`).

use super::common::print_json;
use super::common::NameFile;
use anyhow::Context;
use footmark_reports::report::write_report;
use footmark_study::collect::{collect, real_trial, Collected};
use footmark_study::run_summaries::ReportSummary;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Reads RESULTS_DIR/report-input.json (the full report input, as `footmark demo` writes it)\n\
                  and every *.json result file by its `format`:\n  \
                  footmark-vicon-eval (`vicon-eval --json`: per-trial error table, the ARMSE chart and,\n    \
                  over all such runs, the real-data findings table real_thresholds),\n  \
                  footmark-tune (`tune --json`: Table I with --table, and the `--curves` CSV it names:\n    \
                  Fig. 5c, 5d, walk or run by the tune's --motion),\n  \
                  footmark-table1 (`tune --table FILE.json`: Table I),\n  \
                  footmark-bench-results (`bench`'s results.json: Table II).\n\
                  --trial FILE.mat adds Fig. 5a and 5b of a real trial: the INS with the detector\n\
                  and gamma of the walking tune result against its Vicon truth.\n\n\
                  Examples:\n  footmark vicon-eval ../shared/data/pyshoe-vicon --zv stored --json > out/real/vicon-eval.json\n  \
                  footmark report out/real --out out/real/report\n  footmark report out/demo/results --out out/demo/report --json"
)]
pub struct Args {
    /// Folder of result JSON (and curve CSV) files
    pub results_dir: PathBuf,
    /// Output folder (figures/, tables/, report.pdf, index.html)
    #[arg(long)]
    pub out: PathBuf,
    /// A pyshoe-vicon trial (.mat) to draw Fig. 5a (Vicon vs INS) and 5b (foot speed) of
    #[arg(long, value_name = "MAT")]
    pub trial: Option<PathBuf>,
    /// Threshold for --trial (default: the walking tune result's gamma)
    #[arg(long, value_name = "G")]
    pub trial_gamma: Option<f64>,
    /// PNG resolution [pixels per pt]
    #[arg(long, default_value_t = 2.0)]
    pub png_scale: f32,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let Collected {
        mut input,
        walk_tune,
    } = collect(&a.results_dir)?;
    if let Some(path) = &a.trial {
        let tune = walk_tune.with_context(|| {
            format!(
                "--trial needs a walking `footmark tune --curves ... --json` result in {} \
                 (its detector and gamma)",
                a.results_dir.display()
            )
        })?;
        let gamma = a.trial_gamma.unwrap_or(tune.gamma);
        real_trial(&mut input, path, &tune, gamma)?;
    }
    let out = write_report(&input, &a.out, a.png_scale).name_file(&a.out)?;
    if a.json {
        return print_json(&serde_json::to_value(ReportSummary::of(&out))?);
    }
    for f in &out.figures {
        errln!("figure  {}", f.svg.display());
    }
    for t in &out.tables {
        errln!("table   {}", t.markdown.display());
    }
    for m in &out.missing {
        errln!("absent  {m}");
    }
    outln!("report: {} ({} pages)", out.pdf.display(), out.pages)?;
    outln!("index:  {}", out.index_html.display())?;
    Ok(())
}
