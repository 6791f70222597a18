//! Windows of K consecutive samples: their length from the sample rate, and where they
//! start (sliding with a hop, or evenly spaced as in pyshoe's protocol).

use serde::{Deserialize, Serialize};

/// Time \[s\] between the starts of sliding classifier windows ([`WindowConfig::default_hop`]).
pub const DEFAULT_HOP_S: f64 = 0.2;

/// Length of one classifier window. The paper uses K = 125 samples = 1 s at 125 Hz; K is
/// derived from the rate so that a window always spans `window_s` seconds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WindowConfig {
    /// Samples per window (K).
    pub k: usize,
    /// Sample rate \[Hz\] the window was derived for.
    pub rate_hz: f64,
}

/// Why a window configuration or a window placement is impossible.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WindowError {
    /// Rate or duration not finite and positive, or K < 2.
    #[error("window of {window_s} s at {rate_hz} Hz gives fewer than 2 samples")]
    TooShort {
        /// Sample rate \[Hz\].
        rate_hz: f64,
        /// Window duration \[s\].
        window_s: f64,
    },
    /// A segment shorter than one window.
    #[error("{what}: {len} samples is shorter than one window of {k} samples")]
    SegmentTooShort {
        /// Which segment, for the message (e.g. a trial's name and `(test half)`).
        what: String,
        /// The segment's length \[samples\].
        len: usize,
        /// The window length K \[samples\].
        k: usize,
    },
}

impl WindowConfig {
    /// K = round(rate_hz * window_s) samples (at least 2).
    pub fn from_rate(rate_hz: f64, window_s: f64) -> Result<Self, WindowError> {
        let k = rate_hz * window_s;
        if !(k.is_finite() && rate_hz > 0.0 && k.round() >= 2.0) {
            return Err(WindowError::TooShort { rate_hz, window_s });
        }
        Ok(Self {
            k: k.round() as usize,
            rate_hz,
        })
    }

    /// The paper's window: 1 s of data (K = 125 at 125 Hz, 200 at 200 Hz).
    pub fn paper(rate_hz: f64) -> Result<Self, WindowError> {
        Self::from_rate(rate_hz, 1.0)
    }

    /// Window length \[s\].
    pub fn duration_s(&self) -> f64 {
        self.k as f64 / self.rate_hz
    }

    /// Samples between the starts of sliding windows: [`DEFAULT_HOP_S`] at the window's
    /// rate (K / 5 for the paper's 1 s windows, the same 0.2 s for longer ones, so that
    /// the mean filter's look-ahead of `w_s` windows stays `w_s` x 0.2 s), at least 1.
    pub fn default_hop(&self) -> usize {
        ((DEFAULT_HOP_S * self.rate_hz).round() as usize).max(1)
    }
}

/// Start indices of sliding windows of `k` samples over `len` samples, every `hop`
/// samples (`hop >= 1`): 0, hop, 2 hop, ... while the window fits. Empty when `len < k`.
pub fn sliding_starts(len: usize, k: usize, hop: usize) -> Vec<usize> {
    let hop = hop.max(1);
    if len < k || k == 0 {
        return Vec::new();
    }
    (0..=(len - k)).step_by(hop).collect()
}

/// `n` window starts evenly spaced over a segment `[begin, end)`: start_i = begin +
/// floor(i (len - k) / n) for i in 0..n (pyshoe's `split_data`; windows overlap and may
/// repeat when the segment is short).
pub fn spaced_starts(
    begin: usize,
    end: usize,
    k: usize,
    n: usize,
    what: &str,
) -> Result<Vec<usize>, WindowError> {
    let len = end.saturating_sub(begin);
    if len < k {
        return Err(WindowError::SegmentTooShort {
            what: what.to_string(),
            len,
            k,
        });
    }
    let span = (len - k) as u128;
    Ok((0..n)
        .map(|i| begin + (i as u128 * span / n.max(1) as u128) as usize)
        .collect())
}

/// The paper's protocol for one trial: drop `crop` samples at each end, use the first
/// half of the rest for training and the second half for testing, `windows_per_half`
/// evenly spaced windows in each half. (Windows never cross the half boundary.)
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct PaperProtocol {
    /// Samples dropped at each end of a trial (paper: 1000).
    pub crop: usize,
    /// Windows taken from each half (paper: 1000 per trial and class).
    pub windows_per_half: usize,
}

impl Default for PaperProtocol {
    fn default() -> Self {
        Self {
            crop: 1000,
            windows_per_half: 1000,
        }
    }
}

impl PaperProtocol {
    /// Window starts (train, test) in a trial of `len` samples with windows of `k`.
    pub fn split(
        &self,
        len: usize,
        k: usize,
        what: &str,
    ) -> Result<(Vec<usize>, Vec<usize>), WindowError> {
        let begin = self.crop.min(len);
        let end = len.saturating_sub(self.crop).max(begin);
        let mid = begin + (end - begin) / 2;
        let train = spaced_starts(
            begin,
            mid,
            k,
            self.windows_per_half,
            &format!("{what} (training half)"),
        )?;
        let test = spaced_starts(
            mid,
            end,
            k,
            self.windows_per_half,
            &format!("{what} (test half)"),
        )?;
        Ok((train, test))
    }
}
