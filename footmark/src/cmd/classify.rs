//! `footmark classify`: label sliding windows of a recording with a trained motion
//! classifier; optionally write per-sample raw and mean-filtered classes.

use super::common::NameFile;
use super::common::{print_json, ImuInput};
use footmark_classify::Model;
use footmark_ins::adaptive::{AdaptiveSchedule, AdaptiveThreshold, MeanFilter};
use serde_json::json;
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
    /// Samples between window starts (default: K / 5)
    #[arg(long)]
    pub hop: Option<usize>,
    /// Mean filter look-ahead W_s [windows]
    #[arg(long, default_value_t = 15)]
    pub w_s: usize,
    /// Mean filter threshold (share of non-walk windows that makes the output non-walk)
    #[arg(long, default_value_t = 0.2)]
    pub threshold: f64,
    /// Name of the walking class (every other class counts as run for the filter)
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

pub fn run(a: Args) -> anyhow::Result<()> {
    let model = Model::load(&a.model)?;
    let log = a.input.read(&a.file)?;
    if !(a.threshold.is_finite() && (0.0..=1.0).contains(&a.threshold)) {
        anyhow::bail!("--threshold {} must be within [0, 1]", a.threshold);
    }
    let k = model.features.window.k;
    let hop = a.hop.unwrap_or((k / 5).max(1));
    if hop == 0 {
        anyhow::bail!("--hop must be at least 1");
    }
    let p = AdaptiveThreshold {
        gamma_walk: 0.0,
        gamma_run: 1.0,
        filter: MeanFilter {
            w_s: a.w_s,
            threshold: a.threshold,
        },
        hop,
        walk_class: a.walk_class.clone(),
    };
    let what = a.file.display().to_string();
    let sched = AdaptiveSchedule::compute(&model, &log, &p, &what)?;
    let run_name = if model.classes.len() == 2 {
        model
            .classes
            .iter()
            .find(|c| **c != a.walk_class)
            .cloned()
            .unwrap_or_else(|| "run".to_string())
    } else {
        "not_walk".to_string()
    };
    let counts: serde_json::Map<String, serde_json::Value> = model
        .classes
        .iter()
        .enumerate()
        .map(|(i, c)| {
            (
                c.clone(),
                json!(sched.windows.class.iter().filter(|&&l| l == i).count()),
            )
        })
        .collect();
    let filtered_run = sched.window_run.iter().filter(|&&b| b).count();
    if let Some(out) = &a.out {
        footmark_core::atomic::write_atomic(out, |w| {
            writeln!(w, "t,raw,filtered")?;
            for ((t, &c), &r) in log
                .t()
                .iter()
                .zip(&sched.sample_class)
                .zip(&sched.sample_run)
            {
                let f = if r {
                    run_name.as_str()
                } else {
                    a.walk_class.as_str()
                };
                writeln!(w, "{t:.6},{},{f}", model.classes[c])?;
            }
            Ok(())
        })
        .name_file(out)?;
    }
    let v = json!({
        "file": what,
        "model": a.model.display().to_string(),
        "classes": model.classes,
        "k": k,
        "hop": hop,
        "windows": sched.windows.class.len(),
        "counts": counts,
        "filtered_counts": { a.walk_class.clone(): sched.window_run.len() - filtered_run, run_name.clone(): filtered_run },
        "lag_s": (k as f64 / 2.0 + (a.w_s * hop) as f64) / model.features.window.rate_hz,
        "out": a.out.as_ref().map(|p| p.display().to_string()),
    });
    if a.json {
        print_json(&v)
    } else {
        println!(
            "{}: {} windows of {k} samples every {hop}",
            what,
            sched.windows.class.len()
        );
        for (c, n) in &counts {
            println!("  {c:<12} {n}");
        }
        Ok(())
    }
}

pub use footmark_study::adaptive::adaptive_threshold;
