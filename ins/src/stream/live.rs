//! Live navigation: each line of a CSV is filtered as soon as it is read (a sensor
//! driver's pipe, standard input) and each state is handed on as soon as it is known, as
//! `footmark ins --stream` runs it.

use super::{check_block, check_rate, InsStream, InsSummary, PeriodStats, StreamError};
use footmark_classify::Model;
use footmark_core::imu::{Finding, Strictness};
use footmark_io::{CsvStream, SampleBlock, StateBlock};
use nalgebra::Vector3;
use std::io::BufRead;
use std::path::Path;

/// Samples held back before the first one enters the filter, so that the batch path's
/// plausibility checks ([`footmark_core::ImuLog::plausibility`]: time unit, gaps,
/// all-zero specific force, g or deg/s units) refuse a stream before any state comes out
/// (2 s at 200 Hz; a shorter input is checked whole at its end).
pub const FIRST_CHECK_SAMPLES: usize = 400;

/// Samples of each later check block: the samples go through the filter as they come,
/// and every block of this many (with the last sample before it, so the interval between
/// blocks counts too) is checked as the batch path checks a whole file; an error stops
/// the run at the end of the block.
pub const CHECK_SAMPLES: usize = 4096;

/// What a live run measured besides the filter's summary.
#[derive(Debug, Clone)]
pub struct LiveRun {
    /// The filter's summary (samples, path, lag).
    pub summary: InsSummary,
    /// The periods of the time stamps read (median rate \[Hz\], gaps).
    pub periods: PeriodStats,
    /// Plausibility warnings of the data (one per kind, the first found; sample indices
    /// in the whole input).
    pub warnings: Vec<Finding>,
}

/// The samples of the block being gathered for the next plausibility check.
struct Pending {
    block: SampleBlock,
    prev: Option<(f64, Vector3<f64>, Vector3<f64>)>,
}

impl Pending {
    fn push(&mut self, b: &SampleBlock, i: usize) {
        if self.block.is_empty() {
            self.block.first_index = b.first_index + i;
        }
        self.block.t.push(b.t[i]);
        self.block.accel.push(b.accel[i]);
        self.block.gyro.push(b.gyro[i]);
    }

    /// Checks the block gathered so far (nothing when empty) and starts the next one.
    fn check(
        &mut self,
        path: &Path,
        strict: Strictness,
        warnings: &mut Vec<Finding>,
    ) -> Result<(), StreamError> {
        let b = std::mem::take(&mut self.block);
        if b.is_empty() {
            return Ok(());
        }
        check_block(path, self.prev, &b, strict, warnings)?;
        let i = b.len() - 1;
        self.prev = Some((b.t[i], b.accel[i], b.gyro[i]));
        Ok(())
    }
}

/// Filters every sample of `csv` through `ins` as its line arrives and hands the finished
/// states to `sink` (times \[s\], states in the navigation frame, z-up). With an adaptive
/// threshold, `model` is checked against the input's rate as soon as one window of samples
/// is in (a model made for another rate fails fast) and again at the end; `what` names
/// the input in errors. A `sink` error is [`StreamError::Write`].
///
/// The data are checked as the batch path checks a whole file, under `strict`: the first
/// [`FIRST_CHECK_SAMPLES`] samples before any enters the filter, then every block of
/// [`CHECK_SAMPLES`] (see there); an error (or a warning under `strict`) fails the run
/// ([`StreamError::Read`], naming the input and the sample), the warnings are returned.
pub fn run_live<R: BufRead>(
    csv: &mut CsvStream<R>,
    ins: &mut InsStream<'_>,
    model: Option<&Model>,
    what: &str,
    strict: Strictness,
    sink: &mut dyn FnMut(&StateBlock) -> std::io::Result<()>,
) -> Result<LiveRun, StreamError> {
    let mut periods = PeriodStats::new();
    let mut rate_checked = false;
    let mut out = StateBlock::default();
    let path = Path::new(what);
    let mut warnings = Vec::new();
    let mut pending = Pending {
        block: SampleBlock::default(),
        prev: None,
    };
    // the first samples, held until they are checked
    let mut held: Option<SampleBlock> = Some(SampleBlock::default());
    while let Some(b) = csv.next_line()? {
        for i in 0..b.len() {
            pending.push(&b, i);
            if let Some(h) = &mut held {
                h.t.push(b.t[i]);
                h.accel.push(b.accel[i]);
                h.gyro.push(b.gyro[i]);
                if h.len() < FIRST_CHECK_SAMPLES {
                    continue;
                }
                pending.check(path, strict, &mut warnings)?;
                let h = held.take().unwrap_or_default();
                for k in 0..h.len() {
                    periods.push(h.t[k]);
                    ins.push(h.t[k], h.accel[k], h.gyro[k], None, &mut out)?;
                }
                continue;
            }
            periods.push(b.t[i]);
            ins.push(b.t[i], b.accel[i], b.gyro[i], None, &mut out)?;
            if pending.block.len() >= CHECK_SAMPLES {
                pending.check(path, strict, &mut warnings)?;
            }
        }
        if let (Some(m), false) = (model, rate_checked) {
            if periods.samples() as usize > m.features.window.k {
                check_rate(m, periods.rate_hz(), what)?;
                rate_checked = true;
            }
        }
        if !out.is_empty() {
            sink(&out)?;
            out.t.clear();
            out.states.clear();
        }
    }
    csv.finish()?;
    if let Some(h) = held.take() {
        // a short input: checked whole, then filtered
        pending.check(path, strict, &mut warnings)?;
        for k in 0..h.len() {
            periods.push(h.t[k]);
            ins.push(h.t[k], h.accel[k], h.gyro[k], None, &mut out)?;
        }
    }
    pending.check(path, strict, &mut warnings)?;
    if let Some(m) = model {
        check_rate(m, periods.rate_hz(), what)?;
    }
    let summary = ins.finish(&mut out)?;
    sink(&out)?;
    Ok(LiveRun {
        summary,
        periods,
        warnings,
    })
}
