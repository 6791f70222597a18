//! `footmark footprints`: footprints (one per stance of the foot) from a dense truth, as
//! the footprint CSV a campaign with `ground_truth = "footprints"` reads.

use super::common::{print_json, NameFile};
use super::score::{parse_format, parse_frame};
use footmark_benchmark::footprints::{footprints_csv, footprints_from_truth, TruthStanceOptions};
use footmark_io::{read_trajectory, TrajFrame, TrajInFormat, TrajReadOptions};
use footmark_study::run_summaries::FootprintsSummary;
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
    let o = TrajReadOptions {
        format: a.format,
        frame: a.frame,
        rate_hz: a.rate,
    };
    let truth = read_trajectory(&a.truth, &o)?; // the error names the file
    let opts = TruthStanceOptions {
        speed_threshold_mps: a.speed_threshold,
        min_stance_s: a.min_stance,
        ..TruthStanceOptions::default()
    };
    let t = &truth.traj.t;
    let fps = footprints_from_truth(t, &truth.traj.positions(), &opts);
    if fps.len() < 2 {
        anyhow::bail!(
            "{}: {} stance(s) of at least {} s with a foot speed below {} m/s in {} samples; a footprint campaign needs at least 2 (is this the foot's trajectory?)",
            a.truth.display(),
            fps.len(),
            opts.min_stance_s,
            opts.speed_threshold_mps,
            t.len()
        );
    }
    let text = footprints_csv(&fps);
    footmark_core::atomic::write_atomic(&a.out, |w| w.write_all(text.as_bytes()))
        .name_file(&a.out)?;
    let mut gaps: Vec<f64> = fps.windows(2).map(|w| w[1].t_s - w[0].t_s).collect();
    gaps.sort_by(f64::total_cmp);
    let distance: f64 = fps
        .windows(2)
        .map(|w| (w[1].p.xy() - w[0].p.xy()).norm())
        .sum();
    let s = FootprintsSummary {
        format: FootprintsSummary::format(),
        version: FootprintsSummary::version(),
        truth: a.truth.display().to_string(),
        out: a.out.display().to_string(),
        samples: t.len(),
        footprints: fps.len(),
        speed_threshold_mps: opts.speed_threshold_mps,
        min_stance_s: opts.min_stance_s,
        median_interval_s: gaps.get(gaps.len() / 2).copied(),
        distance_walked_m: distance,
    };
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
