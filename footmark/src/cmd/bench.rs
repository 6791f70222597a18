//! `footmark bench`: the hallway benchmark of a campaign manifest (Table II).

use super::common::print_json;
use super::common::NameFile;
use footmark_benchmark::{run_campaign, write_results, RunOptions};
use footmark_study::run_summaries::BenchSummary;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Runs every INS variant (gamma_walk, gamma_run, gamma_adapt, or the manifest's) on every trial,\naligns triggers and trajectories to the marker map and scores them (docs/campaign.md).\n\nExample:\n  footmark bench out/sim/hallway/campaign.toml --out out/bench --json"
)]
pub struct Args {
    /// Campaign manifest (TOML, docs/campaign.md)
    pub campaign: PathBuf,
    /// Output folder: results.json, table2.{csv,md,tex}, table2-umeyama-2d.*, trials.csv,
    /// loops.csv (loop-closure campaigns)
    #[arg(long)]
    pub out: PathBuf,
    /// Do not keep the decimated aligned tracks in results.json
    #[arg(long)]
    pub no_tracks: bool,
    #[command(flatten)]
    pub plausibility: super::common::Strict,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let opts = RunOptions {
        tracks: !a.no_tracks,
        strict: a.plausibility.strict,
        ..RunOptions::default()
    };
    let r = run_campaign(&a.campaign, &opts)?; // the errors name the file
    for w in r.trials.iter().flat_map(|t| &t.warnings) {
        crate::json_out::warn(w.clone());
    }
    write_results(&r, &a.out).name_file(&a.out)?;
    let summary = BenchSummary::of(&r, &a.out);
    let failed = &summary.failed;
    if a.json {
        print_json(&serde_json::to_value(&summary)?)
    } else {
        crate::json_out::out_text(format_args!("{}", r.table2.to_markdown()))?;
        outln!()?;
        use footmark_benchmark::run::verdict_text;
        outln!(
            "adaptive beats both fixed thresholds on run/walk: {}",
            verdict_text(
                r.findings.adaptive_beats(),
                "no run/walk mean of gamma_walk, gamma_run and gamma_adapt"
            )
        )?;
        outln!(
            "fixed walking threshold fails on running:        {}",
            verdict_text(
                r.findings.walk_fails(),
                "no running mean of gamma_walk and gamma_run"
            )
        )?;
        for f in failed {
            errln!("footmark bench: {f}");
        }
        outln!("results: {}", a.out.join("results.json").display())?;
        Ok(())
    }
}
