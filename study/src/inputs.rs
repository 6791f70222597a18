//! How the pipelines read IMU files: a caller-supplied reader, so that the command line can
//! print plausibility warnings and add them to its JSON output, and a library user can
//! choose CSV units and strictness.

use footmark_core::ImuLog;
use footmark_io::{CsvOptions, PyshoeTrial, ReadError};
use std::path::Path;

/// Reads the files a pipeline needs. Errors name the file and the place themselves.
pub trait Inputs: Sync {
    /// Reads an IMU file (pyshoe .mat or CSV), validated.
    fn read_imu(&self, path: &Path) -> Result<ImuLog, ReadError>;
    /// Reads a pyshoe .mat trial (IMU, Vicon truth, stored flags and thresholds), validated.
    fn read_trial(&self, path: &Path) -> Result<PyshoeTrial, ReadError>;
}

/// The plain reader: validation findings that are warnings are dropped (errors under
/// `strict`), CSV units from `csv`.
#[derive(Debug, Clone, Default)]
pub struct QuietInputs {
    /// CSV units and rate.
    pub csv: CsvOptions,
    /// Treat plausibility warnings as errors.
    pub strict: bool,
}

impl Inputs for QuietInputs {
    fn read_imu(&self, path: &Path) -> Result<ImuLog, ReadError> {
        Ok(footmark_io::read_imu_checked(path, &self.csv, self.strict)?.0)
    }
    fn read_trial(&self, path: &Path) -> Result<PyshoeTrial, ReadError> {
        Ok(footmark_io::read_pyshoe_mat_checked(path, self.strict)?.0)
    }
}
