/// Errors of the EKF. Sample indices are 0-based (the initial state is sample 0).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InsError {
    /// An IMU sample that is NaN or infinite.
    #[error("sample {index}: {channel} is not finite ({value})")]
    NonFinite {
        /// The sample index.
        index: usize,
        /// `accel` or `gyro`.
        channel: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A time step \[s\] that is not finite and positive.
    #[error("sample {index}: time step {dt} s is not positive and finite")]
    BadDt {
        /// The sample index.
        index: usize,
        /// The time step \[s\].
        dt: f64,
    },
    /// Zero-velocity flags of another length than the log.
    #[error("{found} zero-velocity flags for {expected} samples")]
    ZvLength {
        /// Samples of the log.
        expected: usize,
        /// Flags given.
        found: usize,
    },
    /// A noise figure or other parameter that is not finite and positive.
    #[error("EKF parameter {name} = {value} must be finite and positive")]
    BadParameter {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A gyroscope lag outside `[0, 0.5]` sample periods.
    #[error("EKF parameter gyro_lag = {value} sample periods must be between 0 and 0.5")]
    BadGyroLag {
        /// The lag [sample periods].
        value: f64,
    },
    /// A measurement update whose innovation covariance could not be inverted.
    #[error("sample {index}: the zero-velocity innovation covariance is not positive definite")]
    Singular {
        /// The sample index.
        index: usize,
    },
    /// The state stopped being finite (the run is stopped there, not continued in NaN).
    #[error("sample {index}: the {what} became {value} (the filter diverged; check the units and magnitudes of the IMU data)")]
    Diverged {
        /// The sample index.
        index: usize,
        /// Which part of the state.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// ZARU without the bias states it observes.
    #[error("zero-angular-rate updates (zaru) need the bias states (biases)")]
    ZaruNeedsBiases,
    /// The smoother's record would not fit in memory.
    #[error(
        "the smoother needs {needed} bytes for {samples} samples but only {available} bytes are available (use the forward filter, which streams in constant memory, or split the recording)"
    )]
    OutOfMemory {
        /// Samples of the log.
        samples: usize,
        /// Bytes needed.
        needed: u64,
        /// Bytes available.
        available: u64,
    },
    /// An EKF preset name that is not one of [`super::EkfPreset`]'s.
    #[error("unknown EKF preset '{0}' (expected footmark, paper or pyshoe)")]
    UnknownPreset(String),
}
