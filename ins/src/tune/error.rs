//! Errors of the tuning module.

/// Why a tuning computation cannot run. Indices are 0-based sample indices.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TuneError {
    /// The log has no motion-capture positions to derive a zero-velocity truth from.
    #[error("the log has no motion-capture ground truth (positions)")]
    NoTruth,
    /// A speed threshold that is not a positive finite number \[m/s\].
    #[error("speed threshold must be a positive finite speed in m/s, got {0}")]
    BadSpeedThreshold(f64),
    /// A smoothing window that is not an odd number of samples >= 1.
    #[error("smoothing window must be an odd number of samples >= 1, got {0}")]
    BadSmoothingWindow(usize),
    /// A stance-recall option (a duration in s) that is not a finite number >= 0.
    #[error("stance recall: {name} must be a finite number of seconds >= 0, got {value}")]
    BadStanceOption {
        /// The option's name (a field of `StanceRecallOptions`).
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// `beta^2` must be positive and finite.
    #[error("beta2 must be a positive finite number, got {0}")]
    BadBeta2(f64),
    /// Statistic and truth of one trial differ in length.
    #[error("{statistic} decisions or statistic samples but {truth} truth samples")]
    LengthMismatch {
        /// Samples of the statistic (or decisions).
        statistic: usize,
        /// Samples of the truth.
        truth: usize,
    },
    /// A NaN in the detector statistic at a scored sample.
    #[error("detector statistic is NaN at sample {index} of trial {trial}")]
    NanStatistic {
        /// The trial's index.
        trial: usize,
        /// The sample index.
        index: usize,
    },
    /// No sample has a known truth (everything is a dropout).
    #[error("no sample has a zero-velocity truth to score against")]
    NothingToScore,
    /// A log grid needs `0 < lo < hi`, finite, and at least 2 points.
    #[error("log grid needs 0 < lo < hi (finite) and >= 2 points, got lo={lo}, hi={hi}, points={points}")]
    BadGrid {
        /// Lowest gamma.
        lo: f64,
        /// Highest gamma.
        hi: f64,
        /// Points of the grid.
        points: usize,
    },
    /// A table row or file could not be written.
    #[error("writing table: {0}")]
    Write(String),
}
