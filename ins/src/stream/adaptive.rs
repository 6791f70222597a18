//! The adaptive threshold sample by sample, equal to the batch schedule
//! ([`crate::adaptive::AdaptiveSchedule::compute`]) bit for bit.
//!
//! The batch schedule looks ahead: window `w` (samples `w hop .. w hop + K`) is classified
//! when its last sample arrives; its filtered flag needs the raw classes of windows `w ..=
//! w + w_s` (the paper's mean filter); and sample `n` takes the flag of the window whose
//! centre `w hop + K/2` is nearest. So `gamma[n]` is known once window `w(n) + w_s` has been
//! classified, about `K/2 + w_s hop + hop/2` samples after `n` (at 200 Hz with K = 200,
//! hop = 40, w_s = 15: 720 samples, 3.6 s). Here the samples wait for it instead of the
//! filter being made causal (as [`crate::adaptive::StreamingClassifier`] does), so the
//! result is the batch one. At the end of the input the last windows are filtered over
//! what exists, as the batch filter does.

use crate::adaptive::{run_classes, AdaptiveThreshold};
use crate::window_feed::WindowFeed;
use footmark_classify::{Model, ModelError};
use nalgebra::Vector3;
use std::collections::VecDeque;

/// Online form of the batch adaptive schedule (see the module documentation).
pub struct StreamingSchedule<'m> {
    feed: WindowFeed<'m>,
    p: AdaptiveThreshold,
    k: usize,
    /// Samples pushed.
    seen: usize,
    /// Windows classified.
    windows: usize,
    /// Raw run flags of windows `raw_base ..windows`.
    raw: VecDeque<bool>,
    raw_base: usize,
    /// Filtered flags of windows `filt_base ..filt_base + filtered.len()`.
    filtered: VecDeque<bool>,
    filt_base: usize,
    /// Total number of windows, once the input has ended.
    total: Option<usize>,
    /// Next sample to receive its threshold, and its window.
    next_sample: usize,
    w: usize,
}

impl<'m> StreamingSchedule<'m> {
    /// A schedule with `model` (its class `p.walk_class` is walking; `hop` 0 counts as 1).
    pub fn new(model: &'m Model, p: &AdaptiveThreshold) -> Result<Self, ModelError> {
        let is_run = run_classes(model, &p.walk_class)?;
        let feed = WindowFeed::new(model, is_run, p.hop);
        Ok(Self {
            k: feed.k(),
            feed,
            p: AdaptiveThreshold {
                hop: p.hop.max(1),
                ..p.clone()
            },
            seen: 0,
            windows: 0,
            raw: VecDeque::new(),
            raw_base: 0,
            filtered: VecDeque::new(),
            filt_base: 0,
            total: None,
            next_sample: 0,
            w: 0,
        })
    }

    /// Window length K \[samples\].
    pub fn window_samples(&self) -> usize {
        self.k
    }

    /// Largest number of samples between a sample and the last one its threshold needs
    /// (before the end of the input): `K/2 + w_s hop + hop/2`, rounded up.
    pub fn lag_samples(&self) -> usize {
        let hop = self.p.hop;
        self.k.div_ceil(2) + self.p.filter.w_s * hop + hop.div_ceil(2)
    }

    /// Feeds one sample (specific force \[m/s^2\], angular rate \[rad/s\], sensor frame) and
    /// appends to `out` the thresholds (units of the detector's statistic) that became
    /// known, in sample order.
    pub fn push(
        &mut self,
        a: Vector3<f64>,
        w: Vector3<f64>,
        out: &mut impl Extend<f64>,
    ) -> Result<(), ModelError> {
        self.seen += 1;
        if let Some(window) = self.feed.push(a, w)? {
            self.raw.push_back(window.is_run);
            self.windows += 1;
            self.filter_ready();
        }
        self.assign(out);
        Ok(())
    }

    /// The end of the input: appends the thresholds of the remaining samples. Fails as
    /// the batch classification does when the input is shorter than one window (`what`
    /// names the input).
    pub fn finish(&mut self, what: &str, out: &mut impl Extend<f64>) -> Result<(), ModelError> {
        if self.windows == 0 {
            return Err(ModelError::FeatureMismatch(format!(
                "{what} has {} samples, fewer than one window of {}",
                self.seen, self.k
            )));
        }
        self.total = Some(self.windows);
        self.filter_ready();
        self.assign(out);
        Ok(())
    }

    /// Filters the windows whose look-ahead is complete (or all, at the end).
    fn filter_ready(&mut self) {
        let w_s = self.p.filter.w_s;
        loop {
            let i = self.filt_base + self.filtered.len();
            let end = match self.total {
                Some(n) if i < n => (i + w_s).min(n - 1),
                Some(_) => break,
                None if i + w_s < self.windows => i + w_s,
                None => break,
            };
            let count = end - i + 1;
            let from = i - self.raw_base;
            let runs = self.raw.range(from..from + count).filter(|&&b| b).count();
            self.filtered
                .push_back(runs as f64 >= self.p.filter.threshold * count as f64);
            // raw flags before the next window to filter are no longer needed
            while self.raw_base < i + 1 && !self.raw.is_empty() {
                self.raw.pop_front();
                self.raw_base += 1;
            }
        }
    }

    /// Gives the samples whose window and its filtered flag are known their threshold
    /// (the batch rule: the nearest window centre, ties to the earlier window).
    fn assign(&mut self, out: &mut impl Extend<f64>) {
        let (hop, k) = (self.p.hop, self.k);
        while self.next_sample < self.seen {
            let n2 = 2 * self.next_sample;
            // move to the nearest window centre (2x coordinates: centre2 = 2 start + K)
            loop {
                let c0 = 2 * self.w * hop + k;
                let c1 = 2 * (self.w + 1) * hop + k;
                if n2.abs_diff(c1) < n2.abs_diff(c0) {
                    if self.w + 1 < self.windows {
                        self.w += 1;
                        continue;
                    }
                    if self.total.is_none() {
                        return; // window w + 1 may yet come
                    }
                }
                break;
            }
            if self.w >= self.filt_base + self.filtered.len() {
                return; // its filtered flag needs windows still to come
            }
            while self.filt_base < self.w {
                self.filtered.pop_front();
                self.filt_base += 1;
            }
            let run = self.filtered[0];
            out.extend([if run {
                self.p.gamma_run
            } else {
                self.p.gamma_walk
            }]);
            self.next_sample += 1;
        }
    }
}
