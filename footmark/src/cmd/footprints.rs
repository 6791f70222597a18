//! `footmark footprints`: footprints (one per stance of the foot) from a dense truth, as
//! the footprint CSV a campaign with `ground_truth = "footprints"` reads.

use super::common::print_json;
use super::score::{parse_format, parse_frame};
use footmark_benchmark::footprints::TruthStanceOptions;
use footmark_io::{TrajFrame, TrajInFormat, TrajReadOptions};
use footmark_study::footprints_run::footprints_file;
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "One footprint per stance of the truth's own foot: the runs of samples whose speed (3D)\nis below --speed-threshold, joined across movements shorter than 0.15 s, lasting at least\n--min-stance; the footprint is the mean still position, at the time of the middle sample\n(the truth's clock).\n\nExample:\n  footmark footprints ../shared/data/pyshoe-vicon/2017-11-22-11-22-03.mat --out footprints/t1.csv"
)]
pub struct Args {
    /// Dense truth with the foot's position: a pyshoe .mat (gt), TUM or CSV (x,y,z and t)
    pub truth: PathBuf,
    /// Footprint CSV to write (header t,x,y,z)
    #[arg(long)]
    pub out: PathBuf,
    /// Layout of the truth: tum, csv or mat (default: from the extension and content)
    #[arg(long, value_parser = parse_format)]
    pub format: Option<TrajInFormat>,
    /// Frame of the truth: z-up, z-down (NED) or pyshoe (default: z-up; .mat: pyshoe)
    #[arg(long, value_parser = parse_frame)]
    pub frame: Option<TrajFrame>,
    /// Sample rate \[Hz\] of a truth CSV without a time column
    #[arg(long, value_name = "HZ", value_parser = super::common::parse_positive)]
    pub rate: Option<f64>,
    /// The foot stands while its speed (3D) is below this \[m/s\]
    #[arg(long, value_name = "M/S", default_value_t = TruthStanceOptions::default().speed_threshold_mps, value_parser = super::common::parse_positive)]
    pub speed_threshold: f64,
    /// Shortest stance kept \[s\]
    #[arg(long, value_name = "S", default_value_t = TruthStanceOptions::default().min_stance_s, value_parser = super::common::parse_positive)]
    pub min_stance: f64,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let read = TrajReadOptions {
        format: a.format,
        frame: a.frame,
        rate_hz: a.rate,
    };
    let opts = TruthStanceOptions {
        speed_threshold_mps: a.speed_threshold,
        min_stance_s: a.min_stance,
        ..TruthStanceOptions::default()
    };
    let s = footprints_file(&a.truth, &read, &opts, &a.out)?;
    if a.json {
        print_json(&serde_json::to_value(&s)?)
    } else {
        outln!(
            "{} footprints over {:.1} m walked (median interval {:.2} s): {}",
            s.footprints,
            s.distance_walked_m,
            s.median_interval_s.unwrap_or(f64::NAN),
            a.out.display()
        )?;
        Ok(())
    }
}
