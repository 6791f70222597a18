//! `footmark classify`: label sliding windows of a recording with a trained motion
//! classifier; optionally write per-sample raw and mean-filtered classes.

use super::common::{print_json, ImuInput};
use footmark_study::classify_run::{classify, ClassifyConfig};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Example:\n  footmark classify model.json ../shared/data/pyshoe-vicon/2017-11-22-11-22-03.mat --json --out classes.csv"
)]
pub struct Args {
    /// Model file written by `footmark train`
    pub model: PathBuf,
    /// IMU file: pyshoe .mat, or CSV with a header
    pub file: PathBuf,
    /// Samples between window starts (default: 0.2 s, i.e. K / 5 of a 1 s window)
    #[arg(long)]
    pub hop: Option<usize>,
    /// Mean filter look-ahead W_s \[windows\]
    #[arg(long, default_value_t = 15)]
    pub w_s: usize,
    /// Mean filter threshold (share of non-walk windows that makes the output non-walk)
    #[arg(long, default_value_t = 0.2)]
    pub threshold: f64,
    /// Name of the walking class (every other class but `stand` counts as run for the filter)
    #[arg(long, default_value = "walk")]
    pub walk_class: String,
    /// Write per-sample classes here (CSV: t, raw, filtered)
    #[arg(long)]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub input: ImuInput,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

/// The flags as the library's configuration (the one place they meet).
pub fn config(a: &Args) -> ClassifyConfig {
    ClassifyConfig {
        model: a.model.clone(),
        file: a.file.clone(),
        hop: a.hop,
        w_s: a.w_s,
        threshold: a.threshold,
        walk_class: a.walk_class.clone(),
        out: a.out.clone(),
    }
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let r = classify(&config(&a), &a.input)?;
    if a.json {
        return print_json(&serde_json::to_value(&r)?);
    }
    outln!(
        "{}: {} windows of {} samples every {}",
        r.file,
        r.windows,
        r.k,
        r.hop
    )?;
    for (c, n) in &r.counts {
        outln!("  {c:<12} {n}")?;
    }
    Ok(())
}
