//! `footmark tune`: the F-beta-optimal zero-velocity threshold `gamma` of a detector
//! against motion-capture zero-velocity truth (paper section IV-A). The pipeline is
//! `footmark_study::tune::tune`; this file turns the flags into its configuration.

use super::common::{print_json, ImuInput};
use super::detect::DetectorArgs;
use anyhow::Context;
use footmark_ins::detect::DetectorPreset;
use footmark_ins::tune::{LogGrid, MocapDetector, Motion, Smoothing};
use footmark_study::tune::{tune, TuneConfig};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(after_help = "Examples:\n  \
  footmark tune ../shared/data/pyshoe-vicon/2017-11-22-11-22-03.mat --speed-threshold 0.1 --beta2 0.16 \\\n    \
    --curves curves.csv --json\n  \
  footmark tune ../shared/data/pyshoe-vicon/*.mat --labels ../shared/data/pyshoe-vicon/labels.csv \\\n    \
    --table table1.md --grid --json")]
pub struct Args {
    /// IMU files with motion-capture positions (pyshoe .mat, or CSV with px, py, pz); all
    /// are pooled sample-wise for the main result
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    #[command(flatten)]
    pub input: ImuInput,
    /// Motion class whose defaults apply: walk (0.1 m/s, beta2 0.16) or run (0.25 m/s, 0.4)
    #[arg(long, default_value = "walk", value_parser = footmark_ins::tune::parse_motion)]
    pub motion: Motion,
    /// Foot speed \[m/s\] below which the motion capture says zero velocity (default: motion's)
    #[arg(long, value_name = "MPS")]
    pub speed_threshold: Option<f64>,
    /// beta^2 of the F-beta score, below 1 favours precision (default: motion's)
    #[arg(long)]
    pub beta2: Option<f64>,
    /// Centred moving average of the capture positions over N samples (odd) before
    /// differentiation (default: none)
    #[arg(long, value_name = "N")]
    pub smoothing: Option<usize>,
    /// Detector settings preset: paper (sliding SHOE, sigma_a 0.01, sigma_w 0.00174) or
    /// pyshoe (block SHOE, sigma_a 0.00098, sigma_w 8.7e-5; the scale of G_shoe_opt)
    #[arg(long, value_enum, default_value_t = DetectorPreset::Paper)]
    pub preset: DetectorPreset,
    #[command(flatten)]
    pub det: DetectorArgs,
    /// Search a log grid (--grid-lo .. --grid-hi) instead of every distinct threshold
    #[arg(long)]
    pub grid: bool,
    /// Smallest threshold of the log grid
    #[arg(long, default_value_t = 1e2)]
    pub grid_lo: f64,
    /// Largest threshold of the log grid
    #[arg(long, default_value_t = 1e8)]
    pub grid_hi: f64,
    /// Thresholds in the log grid
    #[arg(long, default_value_t = 601)]
    pub grid_points: usize,
    /// Write the pooled curve as CSV: gamma,precision,recall,f_beta
    #[arg(long, value_name = "CSV")]
    pub curves: Option<PathBuf>,
    /// labels.csv (trial,motion): each labelled file is also tuned with its motion's defaults
    #[arg(long, value_name = "CSV")]
    pub labels: Option<PathBuf>,
    /// Write Table I (one column per labelled trial, walk/run, means): .json, .csv or .md
    #[arg(long, value_name = "PATH", requires = "labels")]
    pub table: Option<PathBuf>,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

/// The flags as the library configuration, in one place.
pub fn config(a: &Args) -> anyhow::Result<TuneConfig> {
    let d = footmark_ins::tune::defaults(a.motion)?;
    let smoothing = match a.smoothing {
        None => Smoothing::None,
        Some(window) => Smoothing::MovingAverage { window },
    };
    let speed = a.speed_threshold.unwrap_or(d.speed_threshold_mps);
    let mocap = MocapDetector::new(speed)
        .context("--speed-threshold")?
        .with_smoothing(smoothing);
    let grid = LogGrid {
        lo: a.grid_lo,
        hi: a.grid_hi,
        points: a.grid_points,
    };
    if a.grid {
        grid.gammas().context("--grid-lo/--grid-hi/--grid-points")?;
    }
    Ok(TuneConfig {
        files: a.files.clone(),
        motion: a.motion,
        mocap,
        beta2: a.beta2.unwrap_or(d.beta2),
        base: a.preset.detector(),
        detector: a.det.overrides(),
        grid: a.grid.then_some(grid),
        curves: a.curves.clone(),
        labels: a.labels.clone(),
        table: a.table.clone(),
    })
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let config = config(&a)?;
    let r = tune(&config, &a.input)?;
    if a.json {
        return print_json(&serde_json::to_value(&r)?);
    }
    outln!("{}", r.text())
}
