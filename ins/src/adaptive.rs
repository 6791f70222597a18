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

use crate::classify::{Model, ModelError, WindowClasses};
use crate::ImuLog;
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

/// Which of a model's classes count as "run" (every class but `walk_class`).
pub fn run_classes(model: &Model, walk_class: &str) -> Result<Vec<bool>, ModelError> {
    let walk = model.class_index(walk_class).ok_or_else(|| {
        ModelError::Classes(format!(
            "the model has no class '{walk_class}' (classes: {})",
            model.classes.join(", ")
        ))
    })?;
    Ok((0..model.classes.len()).map(|c| c != walk).collect())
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
    model: &'m Model,
    params: AdaptiveThreshold,
    is_run: Vec<bool>,
    accel: VecDeque<Vector3<f64>>,
    gyro: VecDeque<Vector3<f64>>,
    seen: usize,
    recent: VecDeque<bool>,
    run: bool,
    scratch_a: Vec<Vector3<f64>>,
    scratch_w: Vec<Vector3<f64>>,
}

impl<'m> StreamingClassifier<'m> {
    /// A classifier using `model` (its class `p.walk_class` is walking).
    pub fn new(model: &'m Model, p: AdaptiveThreshold) -> Result<Self, ModelError> {
        let is_run = run_classes(model, &p.walk_class)?;
        let k = model.features.window.k;
        Ok(Self {
            model,
            params: AdaptiveThreshold {
                hop: p.hop.max(1),
                ..p
            },
            is_run,
            accel: VecDeque::with_capacity(k),
            gyro: VecDeque::with_capacity(k),
            seen: 0,
            recent: VecDeque::new(),
            run: false,
            scratch_a: Vec::with_capacity(k),
            scratch_w: Vec::with_capacity(k),
        })
    }

    /// Lag of the filtered output behind the window centres [samples]: `K/2 + w_s hop`.
    pub fn lag_samples(&self) -> f64 {
        self.model.features.window.k as f64 / 2.0
            + (self.params.filter.w_s * self.params.hop) as f64
    }

    /// Feeds one sample: specific force [m/s^2] and angular rate [rad/s], sensor frame,
    /// at the model's rate.
    pub fn push(
        &mut self,
        accel: Vector3<f64>,
        gyro: Vector3<f64>,
    ) -> Result<StreamStep, ModelError> {
        let k = self.model.features.window.k;
        if self.accel.len() == k {
            self.accel.pop_front();
            self.gyro.pop_front();
        }
        self.accel.push_back(accel);
        self.gyro.push_back(gyro);
        self.seen += 1;
        let mut window_class = None;
        if self.seen >= k && (self.seen - k).is_multiple_of(self.params.hop) {
            self.scratch_a.clear();
            self.scratch_a.extend(self.accel.iter());
            self.scratch_w.clear();
            self.scratch_w.extend(self.gyro.iter());
            let c = self
                .model
                .predict_window(&self.scratch_a, &self.scratch_w)?;
            window_class = Some(c);
            self.recent.push_back(self.is_run[c]);
            if self.recent.len() > self.params.filter.w_s + 1 {
                self.recent.pop_front();
            }
            let runs = self.recent.iter().filter(|&&b| b).count();
            self.run = runs as f64 >= self.params.filter.threshold * self.recent.len() as f64;
        }
        Ok(StreamStep {
            window_class,
            run: self.run,
            gamma: if self.run {
                self.params.gamma_run
            } else {
                self.params.gamma_walk
            },
        })
    }
}
