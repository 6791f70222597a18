//! The adaptive INS (paper section IV-C): the classifier's window classes, a mean filter
//! of the binary walk/run output, and the per-sample zero-velocity threshold
//! `gamma_adapt` = `gamma_walk` or `gamma_run`.
//!
//! # Timing and lag
//! Windows of K samples start every `hop` samples; window `w` covers samples
//! `[w hop, w hop + K)` and is attributed to its centre sample `w hop + K/2`.
//! - Batch form ([`AdaptiveSchedule::compute`]): each sample takes the filtered class of
//!   the window whose centre is nearest; the mean filter looks `w_s` windows ahead, so the
//!   class at a sample uses data up to `K/2 + w_s hop` samples in its future (no lag, but
//!   not causal).
//! - Streaming form ([`StreamingClassifier`]): a window is classified when its last
//!   sample arrives, and the filter's look-ahead is replaced by waiting: the value given at
//!   sample `n` is the batch filter's value of the window centred at `n - K/2 - w_s hop`.
//!   The lag is `K/2 + w_s hop` samples (at 200 Hz with K = 200, hop = 40 and w_s = 15:
//!   700 samples = 3.5 s); the paper notes the K-sample part ("classification requires
//!   1 second of data"). A smaller `hop` shortens it.

use crate::window_feed::WindowFeed;
use crate::ImuLog;
use footmark_classify::{Model, ModelError, WindowClasses};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};
use std::collections::VecDeque;

/// The paper's mean filter of the binary classifier output (1 = run):
/// `y_bar_i = 1` when the mean of `y_i .. y_(i + w_s)` (inclusive, `w_s + 1` values) is at
/// least `threshold`. Near the end only the values that exist are averaged.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeanFilter {
    /// Look-ahead in windows (paper: 15).
    pub w_s: usize,
    /// Share of run windows that makes the output run (paper: 0.2).
    pub threshold: f64,
}

impl Default for MeanFilter {
    fn default() -> Self {
        Self {
            w_s: 15,
            threshold: 0.2,
        }
    }
}

impl MeanFilter {
    /// Filters a sequence of binary classes (true = run). Linear time (running sum).
    pub fn apply(&self, y: &[bool]) -> Vec<bool> {
        let n = y.len();
        let mut out = vec![false; n];
        // sum of y[i ..= min(i + w_s, n - 1)]
        let mut sum: usize = y.iter().take(self.w_s + 1).filter(|&&b| b).count();
        for i in 0..n {
            let end = (i + self.w_s).min(n - 1);
            let count = end - i + 1;
            out[i] = sum as f64 >= self.threshold * count as f64;
            if y[i] {
                sum -= 1;
            }
            if let Some(&b) = y.get(i + self.w_s + 1) {
                if b {
                    sum += 1;
                }
            }
        }
        out
    }
}

/// `gamma_adapt` per sample: `gamma_run` where `run` is true, else `gamma_walk`
/// (units of the detector's statistic).
pub fn gamma_schedule(run: &[bool], gamma_walk: f64, gamma_run: f64) -> Vec<f64> {
    run.iter()
        .map(|&r| if r { gamma_run } else { gamma_walk })
        .collect()
}

/// Index of the window attributed to each of `n_samples` samples: the window whose centre
/// `start + k/2` is nearest (ties to the earlier window); samples before the first centre
/// take the first window, after the last centre the last one. Empty when there is no
/// window.
pub fn window_of_sample(starts: &[usize], k: usize, n_samples: usize) -> Vec<usize> {
    if starts.is_empty() {
        return Vec::new();
    }
    let mut out = Vec::with_capacity(n_samples);
    let mut w = 0;
    for n in 0..n_samples {
        // 2x coordinates avoid halves: centre2 = 2 start + k.
        while w + 1 < starts.len() {
            let c0 = 2 * starts[w] + k;
            let c1 = 2 * starts[w + 1] + k;
            let n2 = 2 * n;
            if n2.abs_diff(c1) < n2.abs_diff(c0) {
                w += 1;
            } else {
                break;
            }
        }
        out.push(w);
    }
    out
}

/// Which of a model's classes count as "run": every class but `walk_class` and the
/// standing class (`stand` of a version-2 model, [`Model::is_stand_class`]: standing
/// takes the walking threshold, below which a still foot's statistic lies anyway).
pub fn run_classes(model: &Model, walk_class: &str) -> Result<Vec<bool>, ModelError> {
    let walk = model.class_index(walk_class).ok_or_else(|| {
        ModelError::Classes(format!(
            "the model has no class '{walk_class}' (classes: {})",
            model.classes.join(", ")
        ))
    })?;
    Ok((0..model.classes.len())
        .map(|c| c != walk && !model.is_stand_class(c))
        .collect())
}

/// Per-window and per-sample classes of a recording and the resulting thresholds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AdaptiveSchedule {
    /// The windows and their raw classes.
    pub windows: WindowClasses,
    /// Filtered run flag per window.
    pub window_run: Vec<bool>,
    /// Raw class per sample (label of the attributed window).
    pub sample_class: Vec<usize>,
    /// Filtered run flag per sample.
    pub sample_run: Vec<bool>,
    /// `gamma_adapt` per sample.
    pub gamma: Vec<f64>,
}

/// Parameters of the adaptive threshold.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AdaptiveThreshold {
    /// Detector threshold while walking.
    pub gamma_walk: f64,
    /// Detector threshold while running (or any other non-walk class).
    pub gamma_run: f64,
    /// The mean filter of the binary output.
    pub filter: MeanFilter,
    /// Samples between window starts (>= 1).
    pub hop: usize,
    /// Name of the walking class in the model.
    pub walk_class: String,
}

impl AdaptiveSchedule {
    /// Classifies `log` with `model` and builds the per-sample schedule (batch form; see
    /// the module documentation for the timing).
    pub fn compute(
        model: &Model,
        log: &ImuLog,
        p: &AdaptiveThreshold,
        what: &str,
    ) -> Result<Self, ModelError> {
        let is_run = run_classes(model, &p.walk_class)?;
        let windows = model.classify_log(log, p.hop, what)?;
        let raw_run: Vec<bool> = windows.class.iter().map(|&c| is_run[c]).collect();
        let window_run = p.filter.apply(&raw_run);
        let at = window_of_sample(&windows.starts, windows.k, log.len());
        let sample_class: Vec<usize> = at.iter().map(|&w| windows.class[w]).collect();
        let sample_run: Vec<bool> = at.iter().map(|&w| window_run[w]).collect();
        let gamma = gamma_schedule(&sample_run, p.gamma_walk, p.gamma_run);
        Ok(Self {
            windows,
            window_run,
            sample_class,
            sample_run,
            gamma,
        })
    }
}

/// What the streaming classifier knows after one sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StreamStep {
    /// Class of the window that ended at this sample, if one did.
    pub window_class: Option<usize>,
    /// Current filtered run flag (false until the first window).
    pub run: bool,
    /// Current threshold `gamma_adapt`.
    pub gamma: f64,
}

/// Online classification: feed samples one by one; every `hop` samples once K have
/// arrived, the last K samples are classified and the causal form of the mean filter
/// (the last `w_s + 1` window classes) gives the current run flag and threshold. Lag:
/// see the module documentation.
pub struct StreamingClassifier<'m> {
    feed: WindowFeed<'m>,
    params: AdaptiveThreshold,
    recent: VecDeque<bool>,
    run: bool,
}

impl<'m> StreamingClassifier<'m> {
    /// A classifier using `model` (its class `p.walk_class` is walking).
    pub fn new(model: &'m Model, p: AdaptiveThreshold) -> Result<Self, ModelError> {
        let is_run = run_classes(model, &p.walk_class)?;
        Ok(Self {
            feed: WindowFeed::new(model, is_run, p.hop),
            params: AdaptiveThreshold {
                hop: p.hop.max(1),
                ..p
            },
            recent: VecDeque::new(),
            run: false,
        })
    }

    /// Lag of the filtered output behind the window centres \[samples\]: `K/2 + w_s hop`.
    pub fn lag_samples(&self) -> f64 {
        self.feed.k() as f64 / 2.0 + (self.params.filter.w_s * self.params.hop) as f64
    }

    /// Feeds one sample: specific force \[m/s^2\] and angular rate \[rad/s\], sensor frame,
    /// at the model's rate.
    pub fn push(
        &mut self,
        accel: Vector3<f64>,
        gyro: Vector3<f64>,
    ) -> Result<StreamStep, ModelError> {
        let window = self.feed.push(accel, gyro)?;
        if let Some(w) = &window {
            self.recent.push_back(w.is_run);
            if self.recent.len() > self.params.filter.w_s + 1 {
                self.recent.pop_front();
            }
            let runs = self.recent.iter().filter(|&&b| b).count();
            self.run = runs as f64 >= self.params.filter.threshold * self.recent.len() as f64;
        }
        Ok(StreamStep {
            window_class: window.map(|w| w.class),
            run: self.run,
            gamma: if self.run {
                self.params.gamma_run
            } else {
                self.params.gamma_walk
            },
        })
    }
}

/// Errors of [`AutoThreshold`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum AutoThresholdError {
    /// A parameter outside its range.
    #[error("automatic threshold: parameter {name} = {value} is out of range ({range})")]
    BadParameter {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// The allowed range, in words.
        range: &'static str,
    },
    /// A sample rate \[Hz\] that is not finite and positive.
    #[error("automatic threshold: sample rate {0} Hz is not finite and positive")]
    BadRate(f64),
    /// A statistic with no positive finite value to take a log range of.
    #[error("automatic threshold: the statistic has no positive finite value")]
    NoStatistic,
}

/// Which samples the local range of [`AutoThreshold`] looks at.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AutoWindow {
    /// The `window_s` centred on the sample (batch; lag `window_s / 2` in a stream).
    Centred,
    /// The `window_s` ending at the sample (causal: no lag, usable sample by sample).
    Trailing,
}

/// A zero-velocity threshold chosen from the recording itself, with no motion capture and
/// no training ("thresholds without motion capture"; design in docs/results/real-thresholds.md).
///
/// A zero-velocity statistic (SHOE, any units) swings over several decades within every
/// stride: low in stance, high in swing. Working in `log10` of the statistic, the
/// threshold at each sample sits a fixed `fraction` of the way from the local floor
/// (the minimum over `window_s` seconds, about two strides) to the local ceiling (the
/// maximum over the same window):
/// `log10 gamma_k = lo_k + fraction (max(hi_k, lo_k + min_range_dec) - lo_k)`.
/// Scaling the statistic by any constant (other `sigma_a`, `sigma_w`, a noisier sensor)
/// moves floor, ceiling and threshold together, so the decisions do not depend on the
/// detector's noise figures; running (a higher stance floor, a higher ceiling) raises the
/// threshold as the paper's adaptive INS does, without a classifier. `min_range_dec` keeps
/// long standing periods (floor and ceiling both at the noise level) stationary.
/// Non-positive or non-finite statistic values (pyshoe's block tail) are ignored in the
/// floor and ceiling.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct AutoThreshold {
    /// Length of the local window \[s\] (> 0).
    pub window_s: f64,
    /// Position of the threshold between floor and ceiling in log space (0 to 1).
    pub fraction: f64,
    /// Smallest floor-to-ceiling range used [decades of the statistic] (>= 0).
    pub min_range_dec: f64,
    /// Centred (batch) or trailing (causal) window.
    pub window: AutoWindow,
    /// The cap on the threshold while the foot moves gently (see [`GentleCap`]); `None`
    /// for the plain floor-to-ceiling rule. Absent in JSON = `None`.
    #[serde(default)]
    pub gentle: Option<GentleCap>,
}

/// A cap on [`AutoThreshold`] while the foot moves without a stance (shuffling, sliding,
/// a foot that keeps moving slowly for seconds): there the local floor is the moving
/// foot's own dips, and a threshold a fraction above it flags a foot moving at walking
/// speed as still. Such motion is gentle: its local ceiling `hi_k` stays less than
/// `range_dec` decades above the quietest level seen so far, `q_k` = the least local
/// ceiling of samples `0 ..= k` (standing: the sensor's noise level, measured on the
/// recording, so the rule moves with the sensor's noise). While `hi_k - q_k < range_dec`
/// the threshold is at most `q_k + cap_dec` (log10 units), i.e. only samples near the
/// standing level count as still. Walking and running swings reach 5 decades or more above
/// standing on the VN-100 data and are not affected.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GentleCap {
    /// Ceiling-above-standing range below which the motion counts as gentle [decades of
    /// the statistic] (> 0).
    pub range_dec: f64,
    /// Largest threshold above the standing level while gentle \[decades\] (>= 0).
    pub cap_dec: f64,
}

impl Default for AutoThreshold {
    /// Window 1 s, fraction 0.2, smallest range 2 decades, centred: chosen on simulated
    /// walks and runs at 100 to 400 Hz (`examples/sim_thresholds.rs`), then measured on the
    /// 44 real vicon trials (`examples/real_thresholds.rs`; docs/results/real-thresholds.md).
    /// The gentle-motion cap (4.5 decades, 2 decades): chosen on the 44 real trials
    /// (`examples/gentle_cap.rs`; how honestly, in docs/results/real-thresholds.md) and
    /// checked on the simulated sensors.
    fn default() -> Self {
        Self {
            window_s: 1.0,
            fraction: 0.2,
            min_range_dec: 2.0,
            window: AutoWindow::Centred,
            gentle: Some(GentleCap {
                range_dec: 4.5,
                cap_dec: 2.0,
            }),
        }
    }
}

/// The threshold rule of one sample in log10 units: `lo`, `hi` the local floor and ceiling,
/// `q` the quietest ceiling so far (updated here with `hi`).
fn auto_log_threshold(p: &AutoThreshold, lo: f64, hi: f64, q: &mut f64) -> f64 {
    *q = q.min(hi);
    let h = hi.max(lo + p.min_range_dec);
    let t = lo + p.fraction * (h - lo);
    match p.gentle {
        Some(g) if hi - *q < g.range_dec => t.min(*q + g.cap_dec),
        _ => t,
    }
}

impl AutoThreshold {
    /// Checks the parameters.
    pub fn validate(&self) -> Result<(), AutoThresholdError> {
        let bad = |name, value, range| AutoThresholdError::BadParameter { name, value, range };
        if !(self.window_s.is_finite() && self.window_s > 0.0) {
            return Err(bad("window_s", self.window_s, "> 0 s"));
        }
        if !(0.0..=1.0).contains(&self.fraction) {
            return Err(bad("fraction", self.fraction, "0 to 1"));
        }
        if !(self.min_range_dec.is_finite() && self.min_range_dec >= 0.0) {
            return Err(bad("min_range_dec", self.min_range_dec, ">= 0 decades"));
        }
        if let Some(g) = self.gentle {
            if !(g.range_dec.is_finite() && g.range_dec > 0.0) {
                return Err(bad("gentle.range_dec", g.range_dec, "> 0 decades"));
            }
            if !(g.cap_dec.is_finite() && g.cap_dec >= 0.0) {
                return Err(bad("gentle.cap_dec", g.cap_dec, ">= 0 decades"));
            }
        }
        Ok(())
    }

    /// Window length in samples at `rate_hz` (at least 1).
    pub fn window_samples(&self, rate_hz: f64) -> usize {
        ((self.window_s * rate_hz).round() as usize).max(1)
    }

    /// The per-sample threshold for `statistic` sampled at `rate_hz` \[Hz\] (units of the
    /// statistic). Linear time (monotonic queues). `footmark ins` and `vicon-eval` pass
    /// [`auto_rate_hz`] of the time stamps, which a stream knows early
    /// ([`AutoThresholdCentredStream`] gives the same values sample by sample).
    pub fn thresholds(
        &self,
        statistic: &[f64],
        rate_hz: f64,
    ) -> Result<Vec<f64>, AutoThresholdError> {
        self.validate()?;
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return Err(AutoThresholdError::BadRate(rate_hz));
        }
        let logs: Vec<f64> = statistic.iter().map(|&s| log10_or_nan(s)).collect();
        if logs.iter().all(|x| x.is_nan()) {
            return Err(AutoThresholdError::NoStatistic);
        }
        let n = logs.len();
        let w = self.window_samples(rate_hz);
        // window of sample k: [k - back, k + ahead]
        let (back, ahead) = match self.window {
            AutoWindow::Centred => (w / 2, w - 1 - w / 2),
            AutoWindow::Trailing => (w - 1, 0),
        };
        let lo = sliding_extreme(&logs, back, ahead, |a, b| a < b);
        let hi = sliding_extreme(&logs, back, ahead, |a, b| a > b);
        // Samples whose whole window has no valid value take the nearest valid threshold.
        let mut out = vec![f64::NAN; n];
        let mut q = f64::INFINITY;
        for k in 0..n {
            if let (Some(l), Some(h)) = (lo[k], hi[k]) {
                out[k] = 10f64.powf(auto_log_threshold(self, l, h, &mut q));
            }
        }
        fill_nan_nearest(&mut out);
        Ok(out)
    }
}

/// Periods the automatic threshold's rate is measured over: [`auto_rate_hz`] uses the
/// first `AUTO_RATE_PERIODS` sample periods (about 5 s at 200 Hz), so that a stream knows
/// it after `AUTO_RATE_PERIODS + 1` samples and the batch path computes the same value.
pub const AUTO_RATE_PERIODS: usize = 1024;

/// The sample rate \[Hz\] that sizes [`AutoThreshold`]'s window, from the time stamps `t`
/// \[s\] (strictly increasing): the inverse of the median of the first [`AUTO_RATE_PERIODS`]
/// periods (all of them when there are fewer; the mean of the two middle ones for an even
/// count, as [`crate::ImuLog::median_period_s`]). NaN with fewer than two time stamps. The
/// batch path ([`AutoThreshold::thresholds`] with this rate) and the stream
/// ([`AutoThresholdCentredStream`], [`crate::stream::StreamThreshold::Auto`]) use this one
/// definition, so their thresholds are equal bit for bit.
pub fn auto_rate_hz(t: &[f64]) -> f64 {
    let t = &t[..t.len().min(AUTO_RATE_PERIODS + 1)];
    if t.len() < 2 {
        return f64::NAN;
    }
    let mut dt: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let mid = dt.len() / 2;
    let (_, m, _) = dt.select_nth_unstable_by(mid, f64::total_cmp);
    let upper = *m;
    let period = if dt.len() % 2 == 1 {
        upper
    } else {
        let lower = dt[..mid].iter().copied().fold(f64::NEG_INFINITY, f64::max);
        0.5 * (lower + upper)
    };
    1.0 / period
}

/// [`AutoThreshold`] sample by sample with its own window ([`AutoWindow::Centred`], the
/// default, or [`AutoWindow::Trailing`]), equal bit for bit to
/// [`AutoThreshold::thresholds`] of the whole statistic at the same rate: push each
/// sample's statistic; the threshold of sample `k` comes out when the statistic of sample
/// `k + ahead` has been pushed ([`Self::lag_samples`]: `w - 1 - w/2` samples for the
/// centred window of `w` samples, 0 for the trailing one), the last ones at
/// [`Self::finish`] (the window clipped to the data, as the batch form does). Samples
/// whose window holds no positive finite value take the nearest valid threshold as the
/// batch form does: the first valid one for leading samples (they come out with it), the
/// last one otherwise. Amortised O(1) per sample; memory O(window).
#[derive(Debug, Clone)]
pub struct AutoThresholdCentredStream {
    p: AutoThreshold,
    back: usize,
    ahead: usize,
    /// Statistic values pushed.
    seen: usize,
    /// Thresholds decided (emitted or waiting in `leading`).
    done: usize,
    lo: VecDeque<(usize, f64)>,
    hi: VecDeque<(usize, f64)>,
    /// Leading samples with no valid value in their window yet.
    leading: usize,
    last: Option<f64>,
    /// Quietest local ceiling so far (log10; [`GentleCap`]).
    quiet: f64,
}

impl AutoThresholdCentredStream {
    /// A stream for a statistic sampled at `rate_hz` \[Hz\] (use [`auto_rate_hz`] to match
    /// the command's batch path).
    pub fn new(p: AutoThreshold, rate_hz: f64) -> Result<Self, AutoThresholdError> {
        p.validate()?;
        if !(rate_hz.is_finite() && rate_hz > 0.0) {
            return Err(AutoThresholdError::BadRate(rate_hz));
        }
        let w = p.window_samples(rate_hz);
        let (back, ahead) = match p.window {
            AutoWindow::Centred => (w / 2, w - 1 - w / 2),
            AutoWindow::Trailing => (w - 1, 0),
        };
        Ok(Self {
            p,
            back,
            ahead,
            seen: 0,
            done: 0,
            lo: VecDeque::new(),
            hi: VecDeque::new(),
            leading: 0,
            last: None,
            quiet: f64::INFINITY,
        })
    }

    /// Lag of a threshold behind the newest statistic \[samples\].
    pub fn lag_samples(&self) -> usize {
        self.ahead
    }

    /// Pushes the next sample's statistic (units of the statistic) and appends the
    /// thresholds that became known to `out`, in sample order.
    pub fn push(&mut self, s: f64, out: &mut impl Extend<f64>) {
        let j = self.seen;
        self.seen += 1;
        if s.is_finite() && s > 0.0 {
            let x = s.log10();
            // as `sliding_extreme`: an equal value replaces the older one
            while self.lo.back().is_some_and(|&(_, b)| x <= b) {
                self.lo.pop_back();
            }
            self.lo.push_back((j, x));
            while self.hi.back().is_some_and(|&(_, b)| x >= b) {
                self.hi.pop_back();
            }
            self.hi.push_back((j, x));
        }
        if let Some(k) = j.checked_sub(self.ahead) {
            self.decide(k, out);
        }
    }

    /// The end of the statistic: the thresholds of the last samples (their windows
    /// clipped to the data). Fails, as the batch form, when no value was positive and
    /// finite.
    pub fn finish(&mut self, out: &mut impl Extend<f64>) -> Result<(), AutoThresholdError> {
        while self.done < self.seen {
            self.decide(self.done, out);
        }
        if self.last.is_none() {
            return Err(AutoThresholdError::NoStatistic);
        }
        Ok(())
    }

    /// The threshold of sample `k` = `self.done` (every value of its window pushed).
    fn decide(&mut self, k: usize, out: &mut impl Extend<f64>) {
        debug_assert_eq!(k, self.done);
        self.done += 1;
        let start = k.saturating_sub(self.back);
        while self.lo.front().is_some_and(|&(i, _)| i < start) {
            self.lo.pop_front();
        }
        while self.hi.front().is_some_and(|&(i, _)| i < start) {
            self.hi.pop_front();
        }
        match (self.lo.front(), self.hi.front()) {
            (Some(&(_, l)), Some(&(_, h))) => {
                let g = 10f64.powf(auto_log_threshold(&self.p, l, h, &mut self.quiet));
                if self.leading > 0 {
                    out.extend(std::iter::repeat_n(g, self.leading));
                    self.leading = 0;
                }
                out.extend(std::iter::once(g));
                self.last = Some(g);
            }
            _ => match self.last {
                Some(g) => out.extend(std::iter::once(g)),
                None => self.leading += 1,
            },
        }
    }
}

/// Share of zero-velocity flags of a recording, overall and while the foot moves.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ZvShare {
    /// Flagged samples / all samples.
    pub overall: f64,
    /// Flagged samples / samples "while moving": those whose centred 1 s window of the
    /// statistic spans at least [`MOVING_RANGE_DEC`] decades (a stride in it); `None` when
    /// no sample moves.
    pub while_moving: Option<f64>,
    /// Number of samples while moving.
    pub moving_samples: usize,
}

/// Floor-to-ceiling range \[decades\] of the statistic over 1 s above which the foot counts
/// as moving in [`ZvShare`] (a stride spans 3 to 6 decades of SHOE; standing, under 1).
pub const MOVING_RANGE_DEC: f64 = 2.0;
/// Below this overall share of zero-velocity flags [`ZvShare::warning`] warns.
pub const ZV_SHARE_MIN: f64 = 0.05;
/// Above this share of zero-velocity flags while moving [`ZvShare::warning`] warns.
pub const ZV_SHARE_MAX_MOVING: f64 = 0.70;

impl ZvShare {
    /// The shares of `zv` (one flag per sample) for a statistic sampled at `rate_hz` \[Hz\].
    pub fn measure(statistic: &[f64], zv: &[bool], rate_hz: f64) -> Self {
        let n = zv.len().min(statistic.len());
        let flagged = zv.iter().take(n).filter(|&&z| z).count();
        let logs: Vec<f64> = statistic[..n].iter().map(|&s| log10_or_nan(s)).collect();
        let w = if rate_hz.is_finite() && rate_hz > 0.0 {
            (rate_hz.round() as usize).max(1)
        } else {
            1
        };
        let (back, ahead) = (w / 2, w - 1 - w / 2);
        let (lo, hi) = if n > 0 {
            (
                sliding_extreme(&logs, back, ahead, |a, b| a < b),
                sliding_extreme(&logs, back, ahead, |a, b| a > b),
            )
        } else {
            (Vec::new(), Vec::new())
        };
        let (mut moving, mut moving_zv) = (0usize, 0usize);
        for k in 0..n {
            if let (Some(l), Some(h)) = (lo[k], hi[k]) {
                if h - l >= MOVING_RANGE_DEC {
                    moving += 1;
                    moving_zv += usize::from(zv[k]);
                }
            }
        }
        Self {
            overall: flagged as f64 / n.max(1) as f64,
            while_moving: (moving > 0).then(|| moving_zv as f64 / moving as f64),
            moving_samples: moving,
        }
    }

    /// A warning when the share is implausible for foot-mounted walking or running: under
    /// [`ZV_SHARE_MIN`] of all samples (hardly any update: the threshold is too low for
    /// this sensor), or over [`ZV_SHARE_MAX_MOVING`] of the samples while moving (swing
    /// taken for stance: the threshold is too high).
    pub fn warning(&self) -> Option<String> {
        if self.overall < ZV_SHARE_MIN {
            return Some(format!(
                "only {:.1} % of the samples are zero velocity (expected at least {:.0} %): the threshold is probably too low for this sensor",
                100.0 * self.overall,
                100.0 * ZV_SHARE_MIN
            ));
        }
        match self.while_moving {
            Some(m) if m > ZV_SHARE_MAX_MOVING => Some(format!(
                "{:.1} % of the samples while the foot moves are zero velocity (expected at most {:.0} %): the threshold is probably too high for this sensor",
                100.0 * m,
                100.0 * ZV_SHARE_MAX_MOVING
            )),
            _ => None,
        }
    }
}

/// For each `k`, the extreme (by `better`) of the non-NaN `x[j]`, `j` in
/// `[k - back, k + ahead]` clipped to the data; `None` when all are NaN.
fn sliding_extreme(
    x: &[f64],
    back: usize,
    ahead: usize,
    better: impl Fn(f64, f64) -> bool,
) -> Vec<Option<f64>> {
    let n = x.len();
    let mut q: VecDeque<usize> = VecDeque::new();
    let mut out = Vec::with_capacity(n);
    let mut next = 0; // next index to enter the queue
    for k in 0..n {
        let end = (k + ahead).min(n - 1);
        while next <= end {
            if !x[next].is_nan() {
                while let Some(&b) = q.back() {
                    if better(x[next], x[b]) || x[next] == x[b] {
                        q.pop_back();
                    } else {
                        break;
                    }
                }
                q.push_back(next);
            }
            next += 1;
        }
        let start = k.saturating_sub(back);
        while let Some(&f) = q.front() {
            if f < start {
                q.pop_front();
            } else {
                break;
            }
        }
        out.push(q.front().map(|&i| x[i]));
    }
    out
}

/// `log10 s` of a positive finite statistic value, NaN for any other (ignored downstream).
fn log10_or_nan(s: f64) -> f64 {
    if s.is_finite() && s > 0.0 {
        s.log10()
    } else {
        f64::NAN
    }
}

fn fill_nan_nearest(v: &mut [f64]) {
    let Some(first) = v.iter().position(|x| !x.is_nan()) else {
        return;
    };
    let mut last = v[first];
    for x in v.iter_mut() {
        if x.is_nan() {
            *x = last;
        } else {
            last = *x;
        }
    }
}

#[cfg(test)]
mod auto_tests {
    use super::*;

    /// A square-wave statistic: stance at 1e2, swing at 1e8, 0.5 s each at 100 Hz.
    fn square(scale: f64) -> Vec<f64> {
        (0..1000)
            .map(|k| if (k / 50) % 2 == 0 { 1e2 } else { 1e8 } * scale)
            .collect()
    }

    #[test]
    fn threshold_is_the_fraction_of_the_local_log_range() {
        let a = AutoThreshold::default();
        let g = a.thresholds(&square(1.0), 100.0).unwrap();
        // every full 1 s window holds stance and swing: 10^(2 + 0.2 * 6)
        for &x in &g[50..950] {
            assert!((x.log10() - 3.2).abs() < 1e-9, "{x}");
        }
        // the first window, [0, 50), is all stance: the minimum range applies
        assert!((g[0].log10() - (2.0 + 0.2 * 2.0)).abs() < 1e-9, "{}", g[0]);
    }

    #[test]
    fn decisions_do_not_depend_on_the_statistic_scale() {
        let a = AutoThreshold::default();
        for scale in [1e-3, 1.0, 37.0, 1e5] {
            let s = square(scale);
            let g = a.thresholds(&s, 100.0).unwrap();
            let zv: Vec<bool> = s.iter().zip(&g).map(|(s, g)| s < g).collect();
            let want: Vec<bool> = (0..1000).map(|k| (k / 50) % 2 == 0).collect();
            assert_eq!(zv, want, "scale {scale}");
        }
    }

    #[test]
    fn standing_keeps_the_minimum_range_and_stays_stationary() {
        // standing: the statistic within a factor 2 of its floor, below the threshold
        // 10^(0.2 * 2) = 2.5 times the floor
        let s: Vec<f64> = (0..500)
            .map(|k| 10.0 * (1.0 + ((k * 7) % 11) as f64 / 10.0))
            .collect();
        let g = AutoThreshold::default().thresholds(&s, 100.0).unwrap();
        assert!(s.iter().zip(&g).all(|(s, g)| s < g));
        for g in &g {
            assert!((g / 10.0 - 10f64.powf(0.4)).abs() < 1e-9, "{g}");
        }
    }

    #[test]
    fn trailing_window_is_causal() {
        let a = AutoThreshold {
            window: AutoWindow::Trailing,
            ..AutoThreshold::default()
        };
        let s = square(1.0);
        let full = a.thresholds(&s, 100.0).unwrap();
        let part = a.thresholds(&s[..321], 100.0).unwrap();
        assert_eq!(&full[..321], &part[..]);
    }

    #[test]
    fn the_stream_gives_the_trailing_batch_thresholds() {
        let a = AutoThreshold {
            window: AutoWindow::Trailing,
            ..AutoThreshold::default()
        };
        let s: Vec<f64> = square(1.0)
            .iter()
            .enumerate()
            .map(|(k, x)| x * (1.0 + 0.37 * ((k * 13) % 7) as f64))
            .collect();
        let batch = a.thresholds(&s, 100.0).unwrap();
        let mut st = AutoThresholdCentredStream::new(a, 100.0).unwrap();
        assert_eq!(st.lag_samples(), 0, "causal: no lag");
        let mut got = Vec::new();
        for (k, &x) in s.iter().enumerate() {
            st.push(x, &mut got);
            assert_eq!(got.len(), k + 1, "sample {k} at once");
        }
        assert!(got
            .iter()
            .zip(&batch)
            .all(|(x, y)| x.to_bits() == y.to_bits()));
    }

    /// At 100 Hz: 2 s standing (statistic 1e4 to 2e4), then `secs` s of motion alternating
    /// every 0.25 s between a dip at `10^dip` and a swing at `10^swing`, then 2 s standing.
    fn stand_move_stand(dip: f64, swing: f64, secs: usize) -> Vec<f64> {
        let stand = |k: usize| 1e4 * (1.0 + ((k * 7) % 11) as f64 / 10.0);
        let mut s: Vec<f64> = (0..200).map(stand).collect();
        s.extend((0..100 * secs).map(|k| 10f64.powf(if (k / 25) % 2 == 0 { dip } else { swing })));
        s.extend((0..200).map(stand));
        s
    }

    #[test]
    fn gentle_motion_without_a_stance_is_not_flagged() {
        // dips 2.5 decades above standing, ceiling 4 decades above it (< range_dec 4.5):
        // the plain rule flags every dip (threshold 0.4 decades above the local floor), the
        // cap keeps the threshold within 2 decades of standing
        let s = stand_move_stand(6.5, 8.0, 4);
        let capped = AutoThreshold::default();
        assert_eq!(
            capped.gentle,
            Some(GentleCap {
                range_dec: 4.5,
                cap_dec: 2.0
            })
        );
        let plain = AutoThreshold {
            gentle: None,
            ..capped
        };
        let moving = 300..500; // well inside the motion: every 1 s window is motion only
        let flags = |a: &AutoThreshold| {
            let g = a.thresholds(&s, 100.0).unwrap();
            moving.clone().filter(|&k| s[k] < g[k]).count()
        };
        assert_eq!(flags(&plain), 100, "plain rule: every dip sample");
        assert_eq!(flags(&capped), 0, "capped: none");
        // standing stays stationary with the cap
        let g = capped.thresholds(&s, 100.0).unwrap();
        assert!((0..150).chain(s.len() - 150..s.len()).all(|k| s[k] < g[k]));
        // the quietest ceiling is the standing maximum, 2e4: the cap is 2 decades above it
        for k in moving {
            assert!(g[k].log10() <= 2e4f64.log10() + 2.0 + 1e-9, "{k}: {}", g[k]);
        }
    }

    #[test]
    fn the_cap_leaves_walking_and_running_alone() {
        // stance at the standing level or 3 decades above it, swing 5.5 decades above it
        for dip in [4.2, 7.0] {
            let s = stand_move_stand(dip, 9.5, 4);
            let capped = AutoThreshold::default().thresholds(&s, 100.0).unwrap();
            let plain = AutoThreshold {
                gentle: None,
                ..AutoThreshold::default()
            }
            .thresholds(&s, 100.0)
            .unwrap();
            assert_eq!(capped, plain, "dip 1e{dip}");
        }
    }

    #[test]
    fn the_centred_stream_gives_the_capped_batch_thresholds_bit_for_bit() {
        let mut s = stand_move_stand(6.5, 8.0, 3);
        s.extend(stand_move_stand(5.0, 9.5, 3));
        s.extend(stand_move_stand(6.8, 8.2, 2));
        for window in [AutoWindow::Centred, AutoWindow::Trailing] {
            let p = AutoThreshold {
                window,
                ..AutoThreshold::default()
            };
            let want = p.thresholds(&s, 100.0).unwrap();
            let got = centred_stream(p, 100.0, &s).unwrap();
            same_bits(&got, &want, &format!("{window:?}"));
            let plain = AutoThreshold { gentle: None, ..p }
                .thresholds(&s, 100.0)
                .unwrap();
            assert_ne!(want, plain, "{window:?}: the cap binds somewhere");
        }
    }

    #[test]
    fn zeros_are_ignored_and_bad_parameters_rejected() {
        let mut s = square(1.0);
        s[999] = 0.0;
        let g = AutoThreshold::default().thresholds(&s, 100.0).unwrap();
        assert!(g.iter().all(|x| x.is_finite()));
        assert!(AutoThreshold::default()
            .thresholds(&[0.0; 10], 100.0)
            .is_err());
        assert!(AutoThreshold::default().thresholds(&s, 0.0).is_err());
        let bad = AutoThreshold {
            fraction: 1.5,
            ..AutoThreshold::default()
        };
        assert!(bad.thresholds(&s, 100.0).is_err());
        for (range_dec, cap_dec) in [(0.0, 2.0), (f64::NAN, 2.0), (4.5, -1.0)] {
            let bad = AutoThreshold {
                gentle: Some(GentleCap { range_dec, cap_dec }),
                ..AutoThreshold::default()
            };
            assert!(
                matches!(
                    bad.thresholds(&s, 100.0),
                    Err(AutoThresholdError::BadParameter { .. })
                ),
                "{range_dec} {cap_dec}"
            );
        }
    }

    /// The centred stream over `s`, checking the lag: after `j + 1` pushes exactly
    /// `j + 1 - ahead` thresholds are out.
    fn centred_stream(
        p: AutoThreshold,
        rate_hz: f64,
        s: &[f64],
    ) -> Result<Vec<f64>, AutoThresholdError> {
        let mut st = AutoThresholdCentredStream::new(p, rate_hz)?;
        let ahead = st.lag_samples();
        let mut out = Vec::new();
        let mut first_valid = None;
        for (j, &x) in s.iter().enumerate() {
            st.push(x, &mut out);
            if first_valid.is_none() && x.is_finite() && x > 0.0 {
                first_valid = Some(j);
            }
            // leading samples come out with the first valid threshold
            if first_valid.is_some_and(|f| j >= f + ahead) {
                assert_eq!(out.len(), (j + 1).saturating_sub(ahead), "push {j}");
            }
        }
        st.finish(&mut out)?;
        assert_eq!(out.len(), s.len());
        Ok(out)
    }

    /// A jittery square wave with ties (repeated values) and several levels.
    fn jittery(n: usize) -> Vec<f64> {
        (0..n)
            .map(|k| {
                let base = if (k / 37) % 2 == 0 { 1e2 } else { 1e8 };
                base * (1.0 + 0.37 * ((k * 13) % 7) as f64)
            })
            .collect()
    }

    fn same_bits(a: &[f64], b: &[f64], what: &str) {
        assert_eq!(a.len(), b.len(), "{what}");
        for (k, (x, y)) in a.iter().zip(b).enumerate() {
            assert_eq!(x.to_bits(), y.to_bits(), "{what}: sample {k}: {x} vs {y}");
        }
    }

    #[test]
    fn the_centred_stream_gives_the_batch_thresholds_bit_for_bit() {
        let s = jittery(2000);
        for window in [AutoWindow::Centred, AutoWindow::Trailing] {
            // w = 100, 101 (odd), 1, 2, 37 samples, and one longer than the data
            for (window_s, rate) in [(1.0, 100.0), (1.01, 100.0), (0.001, 100.0)] {
                for (window_s, rate) in [
                    (window_s, rate),
                    (0.02, 100.0),
                    (0.37, 100.0),
                    (30.0, 100.0),
                ] {
                    let p = AutoThreshold {
                        window_s,
                        window,
                        ..AutoThreshold::default()
                    };
                    let want = p.thresholds(&s, rate).unwrap();
                    let got = centred_stream(p, rate, &s).unwrap();
                    same_bits(
                        &got,
                        &want,
                        &format!("{window:?} {window_s} s at {rate} Hz"),
                    );
                }
            }
        }
        let st = AutoThresholdCentredStream::new(AutoThreshold::default(), 200.0).unwrap();
        assert_eq!(st.lag_samples(), 200 - 1 - 100);
    }

    #[test]
    fn the_centred_stream_handles_short_and_invalid_inputs() {
        let p = AutoThreshold::default();
        let nan = f64::NAN;
        let mut cases: Vec<(&str, Vec<f64>)> = vec![
            ("one sample", vec![3e4]),
            ("shorter than the window", jittery(17)),
            ("shorter than half the window", jittery(40)),
        ];
        // leading invalid values, longer than the window
        let mut lead = jittery(1000);
        for (k, x) in lead.iter_mut().take(250).enumerate() {
            *x = [0.0, nan, -1.0, f64::INFINITY][k % 4];
        }
        cases.push(("leading invalid", lead));
        // trailing invalid values, longer than the window
        let mut trail = jittery(1000);
        for x in trail.iter_mut().skip(700) {
            *x = 0.0;
        }
        cases.push(("trailing invalid", trail));
        // invalid values in the middle, some shorter and one longer than the window
        let mut mid = jittery(3000);
        for k in (500..530).chain(1000..1400) {
            mid[k] = nan;
        }
        cases.push(("invalid inside", mid));
        // a single valid value among invalid ones
        let mut one = vec![0.0; 500];
        one[260] = 5e5;
        cases.push(("one valid value", one));
        for (what, s) in &cases {
            let want = p.thresholds(s, 100.0).unwrap();
            let got = centred_stream(p, 100.0, s).unwrap();
            same_bits(&got, &want, what);
        }
        // no valid value at all: the batch error, at the end
        for s in [vec![], vec![0.0; 10], vec![nan; 300]] {
            assert_eq!(
                p.thresholds(&s, 100.0),
                Err(AutoThresholdError::NoStatistic)
            );
            assert_eq!(
                centred_stream(p, 100.0, &s),
                Err(AutoThresholdError::NoStatistic)
            );
        }
        for rate in [f64::NAN, 0.0, -5.0] {
            assert!(matches!(
                AutoThresholdCentredStream::new(p, rate),
                Err(AutoThresholdError::BadRate(_))
            ));
        }
    }

    #[test]
    fn the_rate_is_the_median_of_the_first_periods() {
        // 200 Hz (period 1/200 s as a difference of multiples of 1/200)
        let t: Vec<f64> = (0..5000).map(|k| k as f64 / 200.0).collect();
        let r = auto_rate_hz(&t);
        assert!((r - 200.0).abs() < 1e-6, "{r}");
        // only the first AUTO_RATE_PERIODS periods count: 100 Hz, then 400 Hz
        let mut t: Vec<f64> = (0..=AUTO_RATE_PERIODS).map(|k| k as f64 * 0.01).collect();
        let t0 = t[AUTO_RATE_PERIODS];
        t.extend((1..5000).map(|k| t0 + k as f64 * 0.0025));
        assert!(
            (auto_rate_hz(&t) - 100.0).abs() < 1e-6,
            "{}",
            auto_rate_hz(&t)
        );
        let head = crate::ImuLog::new(
            t[..=AUTO_RATE_PERIODS].to_vec(),
            vec![nalgebra::Vector3::new(0.0, 0.0, 9.8); AUTO_RATE_PERIODS + 1],
            vec![nalgebra::Vector3::zeros(); AUTO_RATE_PERIODS + 1],
            None,
        )
        .unwrap();
        assert_eq!(auto_rate_hz(&t).to_bits(), head.rate_hz().to_bits());
        // an even count of periods: the mean of the two middle ones
        assert_eq!(auto_rate_hz(&[0.0, 1.0, 3.0, 6.0, 10.0]), 1.0 / 2.5);
        assert!(auto_rate_hz(&[1.0]).is_nan());
        assert!(auto_rate_hz(&[]).is_nan());
    }
}
