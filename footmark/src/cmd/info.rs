//! `footmark info`: a summary of an IMU file.
//!
//! A CSV or a ROS bag is read in blocks in constant memory (the median period and the
//! gaps from a count of the distinct periods, `footmark_ins::stream::PeriodStats`, equal
//! to the in-memory figures); a `.mat` file is read whole (the format is not streamable).

use super::common::{print_json, ImuInput};
use footmark_ins::stream::PeriodStats;
use footmark_io::CsvStream;
use footmark_study::summaries::{Gaps, InfoSummary};
use std::path::PathBuf;

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Example:\n  footmark info ../shared/data/pyshoe-vicon/2017-11-22-11-22-03.mat --json\n  footmark info walk.csv --accel-unit g --gyro-unit deg --rate 125\n  footmark info MT_012005D6-000.txt    (an Xsens MT Manager export, as it comes)"
)]
pub struct Args {
    /// IMU file: pyshoe .mat, CSV with a header (t, ax, ay, az, gx, gy, gz[, px, py, pz]),
    /// a vendor's export (Xsens MT Manager, MicroStrain SensorConnect, gaitmap), or a ROS
    /// bag (MCAP): its topics are listed, its sensor_msgs/Imu topic read
    pub file: PathBuf,
    #[command(flatten)]
    pub input: ImuInput,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

/// What `info` reports (time \[s\], rate \[Hz\]).
struct Summary {
    samples: usize,
    duration_s: f64,
    rate_hz: f64,
    gaps: usize,
    largest_gap_s: f64,
    has_ground_truth: bool,
}

/// The summary of a ROS bag's Imu topic, streamed in constant memory
/// ([`footmark_io::BagStream`]), validated as every IMU file is: the plausibility block
/// by block, then the reader's own findings (the clocks) at the end.
fn summarise_bag(a: &Args) -> anyhow::Result<(Summary, footmark_io::BagReport)> {
    let mut bag = CsvStream::open(&a.file, &a.input.csv_options())?;
    let s = summarise_stream(a, &mut bag)?;
    let findings = footmark_io::check_findings(&a.file, bag.findings(), a.input.strictness())?;
    super::common::warn_findings(&a.file, &findings);
    let report = bag
        .bag_report()
        .ok_or_else(|| anyhow::anyhow!("{}: the bag was not read to its end", a.file.display()))?;
    Ok((s, report))
}

/// Prints the topics of the bag at `a.file` (type, count, rate, span).
fn print_topics(topics: &[footmark_io::TopicInfo]) -> anyhow::Result<()> {
    outln!("  topics")?;
    for t in topics {
        outln!(
            "    {:<28} {:<32} {:>8} msgs  {:>9.3} Hz  {:>9.3} s",
            t.topic,
            t.type_name,
            t.count,
            t.rate_hz,
            t.span_s
        )?;
    }
    Ok(())
}

fn summarise(a: &Args) -> anyhow::Result<Summary> {
    let is_mat = a
        .file
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("mat"));
    let streamed = if is_mat {
        None
    } else {
        match CsvStream::open(&a.file, &a.input.csv_options()) {
            // lines ending in CR alone, or a vendor's export: the file is read whole instead
            Err(
                footmark_io::ReadError::BareCr { .. } | footmark_io::ReadError::VendorLayout { .. },
            ) => None,
            r => Some(r?),
        }
    };
    let Some(mut csv) = streamed else {
        let log = a.input.read(&a.file)?;
        let gaps = log.gaps();
        return Ok(Summary {
            samples: log.len(),
            duration_s: log.duration_s(),
            rate_hz: log.rate_hz(),
            gaps: gaps.len(),
            largest_gap_s: gaps.iter().map(|g| g.duration_s).fold(0.0, f64::max),
            has_ground_truth: log.truth().is_some(),
        });
    };
    summarise_stream(a, &mut csv)
}

/// The summary of the samples of `csv`, read block by block to its end (the errors name
/// the file and the place themselves).
fn summarise_stream<R: std::io::BufRead>(
    a: &Args,
    csv: &mut CsvStream<R>,
) -> anyhow::Result<Summary> {
    let mut p = PeriodStats::new();
    let (mut prev, mut warnings) = (None, Vec::new());
    while let Some(b) = csv.next_block(4 << 20)? {
        footmark_ins::stream::check_block(&a.file, prev, &b, a.input.strictness(), &mut warnings)?;
        if let Some(i) = b.len().checked_sub(1) {
            prev = Some((b.t[i], b.accel[i], b.gyro[i]));
        }
        for &t in &b.t {
            p.push(t);
        }
    }
    csv.finish()?;
    super::common::warn_findings(&a.file, &warnings);
    let (gaps, largest_gap_s) = p.gaps();
    Ok(Summary {
        samples: csv.samples(),
        duration_s: p.duration_s(),
        rate_hz: p.rate_hz(),
        gaps,
        largest_gap_s,
        has_ground_truth: csv.has_truth(),
    })
}

pub fn run(a: Args) -> anyhow::Result<()> {
    // the layout first: a file that cannot be opened is named by the reader's error
    let layout = footmark_io::layout_of(&a.file, &a.input.csv_options()).ok();
    let (s, bag) = if matches!(layout, Some(footmark_io::Layout::Bag(_))) {
        if !a.json {
            // the topics first: they tell what --topic to give when the reading fails
            outln!("{}", a.file.display())?;
            print_topics(&footmark_io::bag_topics(&a.file)?)?;
        }
        let (s, r) = summarise_bag(&a)?;
        (s, Some(r))
    } else {
        (summarise(&a)?, None)
    };
    let layout = layout.map_or("unknown", |l| l.name());
    let v = InfoSummary {
        format: InfoSummary::format(),
        version: InfoSummary::version(),
        file: a.file.display().to_string(),
        layout: layout.to_string(),
        samples: s.samples,
        duration_s: s.duration_s,
        rate_hz: s.rate_hz,
        gaps: Gaps {
            count: s.gaps,
            largest_s: s.largest_gap_s,
        },
        has_ground_truth: s.has_ground_truth,
        bag,
    };
    if a.json {
        print_json(&serde_json::to_value(&v)?)
    } else {
        match &v.bag {
            Some(b) => {
                outln!("  reads topic      {} (frame '{}')", b.topic, b.frame_id)?;
                outln!(
                    "  time             {} (from {} s since 1970; log - stamp {:.6} to {:.6} s)",
                    match b.time {
                        footmark_io::BagTime::Stamp => "header.stamp",
                        footmark_io::BagTime::Log => "log time",
                    },
                    b.time_origin_s,
                    b.log_minus_stamp_s[0],
                    b.log_minus_stamp_s[1]
                )?;
                outln!("  not read         {}", b.ignored)?;
            }
            None => outln!("{}", a.file.display())?,
        }
        outln!("  layout           {layout}")?;
        outln!("  samples          {}", s.samples)?;
        outln!("  duration         {:.3} s", s.duration_s)?;
        outln!("  rate (median)    {:.3} Hz", s.rate_hz)?;
        outln!(
            "  gaps (>1.5 T)    {} (largest {:.4} s)",
            s.gaps,
            s.largest_gap_s
        )?;
        outln!(
            "  ground truth     {}",
            if s.has_ground_truth { "yes" } else { "no" }
        )?;
        Ok(())
    }
}
