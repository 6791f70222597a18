//! `footmark footprints` as a pipeline: a dense truth read, one footprint per stance of
//! the truth's own foot speed, the footprint CSV written atomically, and its summary.

use crate::error::NameWrite;
use crate::run_summaries::FootprintsSummary;
use crate::{Result, StudyError};
use footmark_benchmark::footprints::{footprints_csv, footprints_from_truth, TruthStanceOptions};
use footmark_io::{read_trajectory, TrajReadOptions};
use std::path::Path;

/// Reads the truth at `truth` (`read` says its layout, frame and rate), finds its
/// footprints with `opts` (a foot speed \[m/s\] below which, for at least a time \[s\], the
/// foot stands) and writes them to `out` (header `t,x,y,z`: s on the truth's clock, m).
/// Fewer than two footprints is an error saying why.
pub fn footprints_file(
    truth: &Path,
    read: &TrajReadOptions,
    opts: &TruthStanceOptions,
    out: &Path,
) -> Result<FootprintsSummary> {
    let tr = read_trajectory(truth, read)?; // the error names the file
    let t = &tr.traj.t;
    let fps = footprints_from_truth(t, &tr.traj.positions(), opts);
    if fps.len() < 2 {
        return Err(StudyError::ThresholdNotHere(format!(
            "{}: {} stance(s) of at least {} s with a foot speed below {} m/s in {} samples; a footprint campaign needs at least 2 (is this the foot's trajectory?)",
            truth.display(),
            fps.len(),
            opts.min_stance_s,
            opts.speed_threshold_mps,
            t.len()
        )));
    }
    let text = footprints_csv(&fps);
    footmark_core::atomic::write_atomic(out, |w| w.write_all(text.as_bytes())).name_write(out)?;
    let mut gaps: Vec<f64> = fps.windows(2).map(|w| w[1].t_s - w[0].t_s).collect();
    gaps.sort_by(f64::total_cmp);
    let distance: f64 = (fps.windows(2))
        .map(|w| (w[1].p.xy() - w[0].p.xy()).norm())
        .sum();
    Ok(FootprintsSummary {
        format: FootprintsSummary::format(),
        version: FootprintsSummary::version(),
        truth: truth.display().to_string(),
        out: out.display().to_string(),
        samples: t.len(),
        footprints: fps.len(),
        speed_threshold_mps: opts.speed_threshold_mps,
        min_stance_s: opts.min_stance_s,
        median_interval_s: gaps.get(gaps.len() / 2).copied(),
        distance_walked_m: distance,
    })
}
