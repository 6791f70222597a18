//! Live navigation: each line of a CSV is filtered as soon as it is read (a sensor
//! driver's pipe, standard input) and each state is handed on as soon as it is known, as
//! `footmark ins --stream` runs it.

use super::{check_rate, InsStream, InsSummary, PeriodStats, StreamError};
use footmark_classify::Model;
use footmark_io::{CsvStream, StateBlock};
use std::io::BufRead;

/// What a live run measured besides the filter's summary.
#[derive(Debug, Clone)]
pub struct LiveRun {
    /// The filter's summary (samples, path, lag).
    pub summary: InsSummary,
    /// The periods of the time stamps read (median rate \[Hz\], gaps).
    pub periods: PeriodStats,
}

/// Filters every sample of `csv` through `ins` as its line arrives and hands the finished
/// states to `sink` (times \[s\], states in the navigation frame, z-up). With an adaptive
/// threshold, `model` is checked against the input's rate as soon as one window of samples
/// is in (a model made for another rate fails fast) and again at the end; `what` names
/// the input in errors. A `sink` error is [`StreamError::Write`].
pub fn run_live<R: BufRead>(
    csv: &mut CsvStream<R>,
    ins: &mut InsStream<'_>,
    model: Option<&Model>,
    what: &str,
    sink: &mut dyn FnMut(&StateBlock) -> std::io::Result<()>,
) -> Result<LiveRun, StreamError> {
    let mut periods = PeriodStats::new();
    let mut rate_checked = false;
    let mut out = StateBlock::default();
    while let Some(b) = csv.next_line()? {
        for i in 0..b.len() {
            periods.push(b.t[i]);
            ins.push(b.t[i], b.accel[i], b.gyro[i], None, &mut out)?;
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
    if let Some(m) = model {
        check_rate(m, periods.rate_hz(), what)?;
    }
    let summary = ins.finish(&mut out)?;
    sink(&out)?;
    Ok(LiveRun { summary, periods })
}
