//! `footmark info` as a pipeline: an IMU file summarised (samples, duration, rate, gaps,
//! ground truth, and for a ROS bag its topic, clock and frame), and the summary as text.
//!
//! A CSV or a ROS bag is read in blocks in constant memory (the median period and the
//! gaps from a count of the distinct periods, `footmark_ins::stream::PeriodStats`, equal
//! to the in-memory figures); a `.mat` file is read whole (the format is not streamable).

use crate::ins_run::{warn_findings, InsRunError, RunLog};
use crate::summaries::{Gaps, InfoSummary};
use footmark_core::imu::Strictness;
use footmark_ins::stream::PeriodStats;
use footmark_io::{CsvOptions, CsvStream, ReadError};
use std::path::Path;

/// The summary of the IMU file at `path` read with `csv` (plausibility warnings to
/// `log`, errors under `strict`).
pub fn summarise(
    path: &Path,
    csv: &CsvOptions,
    strict: Strictness,
    log: &mut dyn RunLog,
) -> Result<InfoSummary, InsRunError> {
    // the layout first: a file that cannot be opened is named by the reader's error
    let layout = footmark_io::layout_of(path, csv).ok();
    let mut v = InfoSummary {
        format: InfoSummary::format(),
        version: InfoSummary::version(),
        file: path.display().to_string(),
        layout: layout.map_or("unknown", |l| l.name()).to_string(),
        samples: 0,
        duration_s: 0.0,
        rate_hz: 0.0,
        gaps: Gaps {
            count: 0,
            largest_s: 0.0,
        },
        has_ground_truth: false,
        bag: None,
    };
    if matches!(layout, Some(footmark_io::Layout::Bag(_))) {
        // a bag's Imu topic, validated as every IMU file is: the plausibility block by
        // block, then the reader's own findings (the clocks) at the end
        let mut bag = CsvStream::open(path, csv)?;
        stream(&mut v, path, &mut bag, strict, log)?;
        let findings = footmark_io::check_findings(path, bag.findings(), strict)?;
        warn_findings(log, path, &findings);
        v.bag = Some(bag.bag_report().ok_or_else(|| InsRunError::Input {
            what: path.display().to_string(),
            msg: "the bag was not read to its end".into(),
        })?);
        return Ok(v);
    }
    let is_mat = (path.extension()).is_some_and(|e| e.eq_ignore_ascii_case("mat"));
    let streamed = if is_mat {
        None
    } else {
        match CsvStream::open(path, csv) {
            // lines ending in CR alone, or a vendor's export: the file is read whole instead
            Err(ReadError::BareCr { .. } | ReadError::VendorLayout { .. }) => None,
            r => Some(r?),
        }
    };
    match streamed {
        Some(mut s) => stream(&mut v, path, &mut s, strict, log)?,
        None => {
            let (imu, findings) = footmark_io::read_imu_checked(path, csv, strict)?;
            warn_findings(log, path, &findings);
            let gaps = imu.gaps();
            v.samples = imu.len();
            v.duration_s = imu.duration_s();
            v.rate_hz = imu.rate_hz();
            v.gaps = Gaps {
                count: gaps.len(),
                largest_s: gaps.iter().map(|g| g.duration_s).fold(0.0, f64::max),
            };
            v.has_ground_truth = imu.truth().is_some();
        }
    }
    Ok(v)
}

/// The samples of `csv`, read block by block to its end, into `v` (the errors name the
/// file and the place themselves).
fn stream<R: std::io::BufRead>(
    v: &mut InfoSummary,
    path: &Path,
    csv: &mut CsvStream<R>,
    strict: Strictness,
    log: &mut dyn RunLog,
) -> Result<(), InsRunError> {
    let mut p = PeriodStats::new();
    let (mut prev, mut warnings) = (None, Vec::new());
    while let Some(b) = csv.next_block(4 << 20)? {
        footmark_ins::stream::check_block(path, prev, &b, strict, &mut warnings).map_err(|e| {
            match e {
                footmark_ins::stream::StreamError::Read(e) => InsRunError::Read(e),
                e => InsRunError::Input {
                    what: path.display().to_string(),
                    msg: e.to_string(),
                },
            }
        })?;
        if let Some(i) = b.len().checked_sub(1) {
            prev = Some((b.t[i], b.accel[i], b.gyro[i]));
        }
        for &t in &b.t {
            p.push(t);
        }
    }
    csv.finish()?;
    warn_findings(log, path, &warnings);
    let (count, largest_s) = p.gaps();
    v.samples = csv.samples();
    v.duration_s = p.duration_s();
    v.rate_hz = p.rate_hz();
    v.gaps = Gaps { count, largest_s };
    v.has_ground_truth = csv.has_truth();
    Ok(())
}

/// The topics of a bag (type, count, rate \[Hz\], span \[s\]) as `footmark info` lists them.
pub fn topics_text(topics: &[footmark_io::TopicInfo]) -> String {
    let mut t = vec!["  topics".to_string()];
    for x in topics {
        t.push(format!(
            "    {:<28} {:<32} {:>8} msgs  {:>9.3} Hz  {:>9.3} s",
            x.topic, x.type_name, x.count, x.rate_hz, x.span_s
        ));
    }
    t.join("\n")
}

impl InfoSummary {
    /// The summary as `footmark info` prints it: for a bag, the topic read, its clock and
    /// what is not read (the file and its topics come first, [`topics_text`]); else the
    /// file; then layout, samples, duration \[s\], median rate \[Hz\], gaps and ground truth.
    pub fn text(&self) -> String {
        let mut t = Vec::new();
        match &self.bag {
            Some(b) => {
                t.push(format!(
                    "  reads topic      {} (frame '{}')",
                    b.topic, b.frame_id
                ));
                t.push(format!(
                    "  time             {} (from {} s since 1970; log - stamp {:.6} to {:.6} s)",
                    match b.time {
                        footmark_io::BagTime::Stamp => "header.stamp",
                        footmark_io::BagTime::Log => "log time",
                    },
                    b.time_origin_s,
                    b.log_minus_stamp_s[0],
                    b.log_minus_stamp_s[1]
                ));
                t.push(format!("  not read         {}", b.ignored));
            }
            None => t.push(self.file.clone()),
        }
        t.push(format!("  layout           {}", self.layout));
        t.push(format!("  samples          {}", self.samples));
        t.push(format!("  duration         {:.3} s", self.duration_s));
        t.push(format!("  rate (median)    {:.3} Hz", self.rate_hz));
        t.push(format!(
            "  gaps (>1.5 T)    {} (largest {:.4} s)",
            self.gaps.count, self.gaps.largest_s
        ));
        t.push(format!(
            "  ground truth     {}",
            if self.has_ground_truth { "yes" } else { "no" }
        ));
        t.join("\n")
    }
}
