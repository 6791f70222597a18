//! The sliding classifier window shared by the two streaming forms of the adaptive
//! threshold ([`crate::adaptive::StreamingClassifier`], [`crate::stream::StreamingSchedule`]):
//! the last K samples, classified every `hop` samples once K have arrived.

use footmark_classify::{Model, ModelError};
use nalgebra::Vector3;
use std::collections::VecDeque;

/// The last K samples of specific force \[m/s^2\] and angular rate \[rad/s\] (sensor frame),
/// and which of the model's classes count as running.
pub(crate) struct WindowFeed<'m> {
    model: &'m Model,
    is_run: Vec<bool>,
    k: usize,
    hop: usize,
    accel: VecDeque<Vector3<f64>>,
    gyro: VecDeque<Vector3<f64>>,
    scratch_a: Vec<Vector3<f64>>,
    scratch_w: Vec<Vector3<f64>>,
    /// Samples pushed.
    seen: usize,
}

/// A window the feed classified: its class index and whether that class is running.
pub(crate) struct WindowClass {
    pub class: usize,
    pub is_run: bool,
}

impl<'m> WindowFeed<'m> {
    /// A feed for `model` (window K from its features), windows every `hop` samples
    /// (`hop` 0 counts as 1); `is_run[c]` says whether class `c` is running.
    pub fn new(model: &'m Model, is_run: Vec<bool>, hop: usize) -> Self {
        let k = model.features.window.k;
        Self {
            model,
            is_run,
            k,
            hop: hop.max(1),
            accel: VecDeque::with_capacity(k),
            gyro: VecDeque::with_capacity(k),
            scratch_a: Vec::with_capacity(k),
            scratch_w: Vec::with_capacity(k),
            seen: 0,
        }
    }

    /// Window length K \[samples\].
    pub fn k(&self) -> usize {
        self.k
    }

    /// Feeds one sample; when a window ends at it, the window's class.
    pub fn push(
        &mut self,
        accel: Vector3<f64>,
        gyro: Vector3<f64>,
    ) -> Result<Option<WindowClass>, ModelError> {
        if self.accel.len() == self.k {
            self.accel.pop_front();
            self.gyro.pop_front();
        }
        self.accel.push_back(accel);
        self.gyro.push_back(gyro);
        self.seen += 1;
        if self.seen < self.k || !(self.seen - self.k).is_multiple_of(self.hop) {
            return Ok(None);
        }
        self.scratch_a.clear();
        self.scratch_a.extend(self.accel.iter());
        self.scratch_w.clear();
        self.scratch_w.extend(self.gyro.iter());
        let class = self
            .model
            .predict_window(&self.scratch_a, &self.scratch_w)?;
        let is_run = self.is_run.get(class).copied().ok_or_else(|| {
            ModelError::Classes(format!(
                "the model predicted class {class}, which it has not"
            ))
        })?;
        Ok(Some(WindowClass { class, is_run }))
    }
}
