//! The automatic threshold ([`AutoThreshold`], `footmark ins`'s default) in a stream: the
//! rate that sizes its window is [`auto_rate_hz`] of the first
//! [`AUTO_RATE_PERIODS`] periods, known after that many
//! samples plus one (or at the end of a shorter input); until then the statistic is held,
//! then [`AutoThresholdCentredStream`] gives the batch thresholds bit for bit with a lag of
//! `w - 1 - w/2` samples.

use crate::adaptive::{
    auto_rate_hz, AutoThreshold, AutoThresholdCentredStream, AutoThresholdError, AUTO_RATE_PERIODS,
};

/// The automatic threshold of a stream of samples (see the module documentation).
#[derive(Debug, Clone)]
pub struct AutoStream {
    p: AutoThreshold,
    /// The first `AUTO_RATE_PERIODS + 1` time stamps \[s\] (emptied once the rate is known).
    times: Vec<f64>,
    /// Statistic values pushed before the rate was known.
    held: Vec<f64>,
    inner: Option<AutoThresholdCentredStream>,
}

impl AutoStream {
    /// A stream with parameters `p` (checked here).
    pub fn new(p: AutoThreshold) -> Result<Self, AutoThresholdError> {
        p.validate()?;
        Ok(Self {
            p,
            times: Vec::new(),
            held: Vec::new(),
            inner: None,
        })
    }

    /// The window's rate \[Hz\] once known ([`auto_rate_hz`]).
    fn start(&mut self, out: &mut impl Extend<f64>) -> Result<(), AutoThresholdError> {
        let rate = auto_rate_hz(&self.times);
        let mut s = AutoThresholdCentredStream::new(self.p, rate)?;
        for x in self.held.drain(..) {
            s.push(x, out);
        }
        self.held = Vec::new();
        self.times = Vec::new();
        self.inner = Some(s);
        Ok(())
    }

    /// Lag of a threshold behind the newest statistic \[samples\], once the rate is known.
    pub fn lag_samples(&self) -> Option<usize> {
        self.inner.as_ref().map(|s| s.lag_samples())
    }

    /// The time stamp \[s\] of the next sample (one call per sample, in order).
    pub fn push_time(
        &mut self,
        t: f64,
        out: &mut impl Extend<f64>,
    ) -> Result<(), AutoThresholdError> {
        if self.inner.is_none() {
            self.times.push(t);
            if self.times.len() > AUTO_RATE_PERIODS {
                self.start(out)?;
            }
        }
        Ok(())
    }

    /// The next sample's statistic (units of the statistic); the thresholds that became
    /// known are appended to `out` in sample order.
    pub fn push_statistic(&mut self, s: f64, out: &mut impl Extend<f64>) {
        match &mut self.inner {
            Some(inner) => inner.push(s, out),
            None => self.held.push(s),
        }
    }

    /// The end of the input: the remaining thresholds. Fails as the batch path does (no
    /// valid statistic, fewer than two samples).
    pub fn finish(&mut self, out: &mut impl Extend<f64>) -> Result<(), AutoThresholdError> {
        if self.inner.is_none() {
            self.start(out)?;
        }
        match &mut self.inner {
            Some(s) => s.finish(out),
            None => Err(AutoThresholdError::NoStatistic),
        }
    }
}
