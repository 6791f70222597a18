//! `footmark info`: a summary of an IMU file.

use super::common::{print_json, ImuInput};
use serde_json::json;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Example:\n  footmark info ../shared/data/pyshoe-vicon/2017-11-22-11-22-03.mat --json\n  footmark info walk.csv --accel-unit g --gyro-unit deg --rate 125"
)]
pub struct Args {
    /// IMU file: pyshoe .mat, or CSV with a header (t, ax, ay, az, gx, gy, gz[, px, py, pz])
    pub file: PathBuf,
    #[command(flatten)]
    pub input: ImuInput,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let log = a.input.read(&a.file)?;
    let gaps = log.gaps();
    let largest = gaps.iter().map(|g| g.duration_s).fold(0.0, f64::max);
    let v = json!({
        "file": a.file.display().to_string(),
        "samples": log.len(),
        "duration_s": log.duration_s(),
        "rate_hz": log.rate_hz(),
        "gaps": { "count": gaps.len(), "largest_s": largest },
        "has_ground_truth": log.truth().is_some(),
    });
    if a.json {
        print_json(&v)
    } else {
        println!("{}", a.file.display());
        println!("  samples          {}", log.len());
        println!("  duration         {:.3} s", log.duration_s());
        println!("  rate (median)    {:.3} Hz", log.rate_hz());
        println!(
            "  gaps (>1.5 T)    {} (largest {:.4} s)",
            gaps.len(),
            largest
        );
        println!(
            "  ground truth     {}",
            if log.truth().is_some() { "yes" } else { "no" }
        );
        Ok(())
    }
}
