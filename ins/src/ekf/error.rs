/// Errors of the EKF. Sample indices are 0-based (the initial state is sample 0).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum InsError {
    #[error("sample {index}: {channel} is not finite ({value})")]
    NonFinite {
        index: usize,
        channel: &'static str,
        value: f64,
    },
    #[error("sample {index}: time step {dt} s is not positive and finite")]
    BadDt { index: usize, dt: f64 },
    #[error("{found} zero-velocity flags for {expected} samples")]
    ZvLength { expected: usize, found: usize },
    #[error("EKF parameter {name} = {value} must be finite and positive")]
    BadParameter { name: &'static str, value: f64 },
    #[error("EKF parameter gyro_lag = {value} sample periods must be between 0 and 0.5")]
    BadGyroLag { value: f64 },
    #[error("sample {index}: the zero-velocity innovation covariance is not positive definite")]
    Singular { index: usize },
    /// The state stopped being finite (the run is stopped there, not continued in NaN).
    #[error("sample {index}: the {what} became {value} (the filter diverged; check the units and magnitudes of the IMU data)")]
    Diverged {
        index: usize,
        what: &'static str,
        value: f64,
    },
    #[error("zero-angular-rate updates (zaru) need the bias states (biases)")]
    ZaruNeedsBiases,
    #[error(
        "the smoother needs {needed} bytes for {samples} samples but only {available} bytes are available (use the forward filter, which streams in constant memory, or split the recording)"
    )]
    OutOfMemory {
        samples: usize,
        needed: u64,
        available: u64,
    },
}
