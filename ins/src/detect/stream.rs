//! The detectors' statistic sample by sample, in constant memory, equal bit for bit to
//! [`Detector::statistic`] on the whole log.
//!
//! - Sliding windows: the statistic of sample `k` is that of the window `k .. k+W`, so it
//!   is known when sample `k+W-1` arrives (a lag of `W-1` samples); the running sums are
//!   refreshed at the same windows as the batch code (every 1,024), so the rounding is the
//!   same. The last `W-1` samples get the last full window's value at the end of the input.
//! - Blocks (pyshoe): a block's value is known when its last sample arrives (a lag of up to
//!   `W-1` samples); the last `N mod W` samples get 0 at the end of the input.

use super::block::block_value;
use super::sliding::{Kernel, Sums, REFRESH};
use super::{mbgtd, DetectError, Detector, DetectorKind, Params, WindowMode};
use nalgebra::Vector3;
use std::collections::VecDeque;

/// Online form of [`Detector::statistic`] (see the module documentation).
pub struct StreamingDetector {
    d: Params,
    kernel: Kernel,
    accel: VecDeque<Vector3<f64>>,
    gyro: VecDeque<Vector3<f64>>,
    sums: Option<Sums>,
    /// Samples pushed.
    seen: usize,
    last: f64,
}

impl StreamingDetector {
    /// A detector `d` (its parameters are checked; the window against the length of the
    /// input at [`StreamingDetector::finish`]). A window in seconds needs the rate first
    /// ([`Detector::at_rate`]).
    pub fn new(d: Detector) -> Result<Self, DetectError> {
        if let super::Window::Seconds { seconds } = d.window {
            return Err(DetectError::WindowNeedsRate { seconds });
        }
        d.validate(usize::MAX)?;
        let d = Params::new(&d, None)?;
        Ok(Self {
            d,
            kernel: Kernel::new(&d),
            accel: VecDeque::with_capacity(d.window + 1),
            gyro: VecDeque::with_capacity(d.window + 1),
            sums: None,
            seen: 0,
            last: 0.0,
        })
    }

    /// Largest number of samples between a sample and the last one its statistic needs.
    pub fn lag_samples(&self) -> usize {
        self.d.window - 1
    }

    /// Samples pushed so far.
    pub fn samples(&self) -> usize {
        self.seen
    }

    /// Feeds sample `n` (specific force \[m/s^2\], angular rate \[rad/s\], sensor frame) and
    /// appends to `out` the statistics that became known, in sample order.
    pub fn push(&mut self, a: Vector3<f64>, w: Vector3<f64>, out: &mut impl Extend<f64>) {
        let win = self.d.window;
        self.seen += 1;
        match self.d.mode {
            WindowMode::Sliding => {
                let left = if self.accel.len() == win {
                    Some((
                        self.accel.pop_front().unwrap_or_default(),
                        self.gyro.pop_front().unwrap_or_default(),
                    ))
                } else {
                    None
                };
                self.accel.push_back(a);
                self.gyro.push_back(w);
                if self.accel.len() < win {
                    return;
                }
                let k = self.seen - win;
                let v = if self.d.kind == DetectorKind::Mbgtd {
                    mbgtd::window_statistic(self.accel.make_contiguous())
                } else {
                    let s = match (self.sums.as_mut(), left) {
                        (Some(s), Some((ao, wo))) if !k.is_multiple_of(REFRESH) => {
                            s.slide(&a, &w, &ao, &wo);
                            *s
                        }
                        _ => Sums::over(&self.accel, &self.gyro),
                    };
                    self.sums = Some(s);
                    self.kernel.value(&s)
                };
                self.last = v;
                out.extend([v]);
            }
            WindowMode::Block => {
                self.accel.push_back(a);
                self.gyro.push_back(w);
                if self.accel.len() == win {
                    let v = block_value(
                        &self.d,
                        self.accel.make_contiguous(),
                        self.gyro.make_contiguous(),
                    );
                    self.accel.clear();
                    self.gyro.clear();
                    out.extend(std::iter::repeat_n(v, win));
                }
            }
        }
    }

    /// The end of the input: appends the statistics of the last samples, or fails when
    /// the input was shorter than one window (as [`Detector::validate`] does).
    pub fn finish(&mut self, out: &mut impl Extend<f64>) -> Result<(), DetectError> {
        let win = self.d.window;
        if self.seen < win {
            return Err(DetectError::BadWindow {
                window: win,
                samples: self.seen,
            });
        }
        match self.d.mode {
            WindowMode::Sliding => out.extend(std::iter::repeat_n(self.last, win - 1)),
            WindowMode::Block => out.extend(std::iter::repeat_n(0.0, self.accel.len())),
        }
        self.accel.clear();
        self.gyro.clear();
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ImuLog;

    fn log(n: usize) -> ImuLog {
        let t = (0..n).map(|k| k as f64 * 0.005).collect();
        let a = (0..n)
            .map(|k| {
                let x = k as f64 * 0.05;
                Vector3::new(x.sin() * 3.0, (x * 0.7).cos(), 9.8 + (x * 1.3).sin() * 5.0)
            })
            .collect();
        let w = (0..n)
            .map(|k| {
                let x = k as f64 * 0.031;
                Vector3::new((x * 2.0).sin(), x.cos() * 0.1, (x * 0.3).sin() * 4.0)
            })
            .collect();
        ImuLog::new(t, a, w, None).unwrap()
    }

    #[test]
    fn equals_the_batch_statistic_bit_for_bit() {
        let l = log(5_000);
        for kind in [
            DetectorKind::Shoe,
            DetectorKind::Ared,
            DetectorKind::Amvd,
            DetectorKind::Mbgtd,
        ] {
            for mode in [WindowMode::Sliding, WindowMode::Block] {
                for window in [2, 5, 7, 1024, 1025] {
                    let d = Detector {
                        mode,
                        ..Detector::paper().with_kind(kind).with_window(window)
                    };
                    if kind == DetectorKind::Mbgtd && window > 7 {
                        continue;
                    }
                    let want = d.statistic(&l).unwrap();
                    let mut s = StreamingDetector::new(d).unwrap();
                    let mut got = Vec::new();
                    for (a, w) in l.accel().iter().zip(l.gyro()) {
                        s.push(*a, *w, &mut got);
                        assert!(got.len() + s.lag_samples() >= s.samples());
                    }
                    s.finish(&mut got).unwrap();
                    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                    assert!(bits(&got) == bits(&want), "{kind:?} {mode:?} W={window}");
                }
            }
        }
    }

    #[test]
    fn too_short_an_input_is_the_batch_error() {
        let l = log(3);
        let d = Detector::paper();
        let mut s = StreamingDetector::new(d).unwrap();
        let mut out = Vec::new();
        for (a, w) in l.accel().iter().zip(l.gyro()) {
            s.push(*a, *w, &mut out);
        }
        assert_eq!(s.finish(&mut out).unwrap_err(), d.validate(3).unwrap_err());
    }
}
