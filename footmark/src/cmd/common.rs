//! Helpers shared by the subcommands: IMU input options and JSON output.

use footmark_core::ImuLog;
use footmark_io::{AccelUnit, CsvOptions, GyroUnit, TimeUnit};
use std::path::Path;

/// Options for reading an IMU file (CSV units; .mat files ignore them).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct ImuInput {
    /// Specific-force unit of CSV input: `mps2` or `g` (default: from the header, else m/s^2)
    #[arg(long, value_parser = parse_accel_unit)]
    pub accel_unit: Option<AccelUnit>,
    /// Angular-rate unit of CSV input: `rad` (rad/s) or `deg` (deg/s) (default: from the header, else rad/s)
    #[arg(long, value_parser = parse_gyro_unit)]
    pub gyro_unit: Option<GyroUnit>,
    /// Time unit of CSV input: s, ms, us, ns (default: from the header, else s)
    #[arg(long, value_parser = parse_time_unit)]
    pub time_unit: Option<TimeUnit>,
    /// Sample rate [Hz] for CSV files that have no time column
    #[arg(long = "rate", value_name = "HZ")]
    pub rate_hz: Option<f64>,
    /// Treat plausibility warnings about the IMU data (specific force near 1 = g, rates
    /// above 35 rad/s = deg/s, gaps over 1 s) as errors
    #[arg(long)]
    pub strict: bool,
}

impl ImuInput {
    pub fn csv_options(&self) -> CsvOptions {
        CsvOptions {
            accel_unit: self.accel_unit,
            gyro_unit: self.gyro_unit,
            time_unit: self.time_unit,
            rate_hz: self.rate_hz,
        }
    }

    /// Reads an IMU file (.mat in pyshoe layout, else CSV), validated once here: data no
    /// IMU records are errors; likely unit mistakes are warnings, printed on stderr and
    /// added to the `--json` object ("warnings"), or errors under `--strict`. The error
    /// names the file and the place itself (no added context: it would repeat the file).
    pub fn read(&self, path: &Path) -> anyhow::Result<ImuLog> {
        let (log, findings) =
            footmark_io::read_imu_checked(path, &self.csv_options(), self.strict)?;
        warn_findings(path, &findings);
        Ok(log)
    }
}

/// Prints the plausibility warnings of the file at `path` on stderr and keeps them for
/// the `--json` object ("warnings").
pub fn warn_findings(path: &Path, findings: &[footmark_core::imu::Finding]) {
    for f in findings {
        crate::json_out::warn(footmark_io::finding_text(path, f));
    }
}

/// Reads a pyshoe .mat trial, validated like [`ImuInput::read`]: implausible data are
/// errors, likely unit mistakes warnings (errors under `strict`). The error names the file
/// and the place itself.
pub fn read_trial(path: &Path, strict: bool) -> anyhow::Result<footmark_io::PyshoeTrial> {
    let (trial, findings) = footmark_io::read_pyshoe_mat_checked(path, strict)?;
    warn_findings(path, &findings);
    Ok(trial)
}

/// The pipelines read files the way the commands do (warnings on stderr and in the JSON).
impl footmark_study::Inputs for ImuInput {
    fn read_imu(&self, path: &Path) -> anyhow::Result<ImuLog> {
        self.read(path)
    }
    fn read_trial(&self, path: &Path) -> anyhow::Result<footmark_io::PyshoeTrial> {
        read_trial(path, self.strict)
    }
}

/// A clap parser for parameters that must be finite and > 0 (thresholds, rates).
pub fn parse_positive(s: &str) -> Result<f64, String> {
    let v: f64 = s
        .trim()
        .parse()
        .map_err(|_| format!("'{s}' is not a number"))?;
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(format!("{v} is not a finite number above 0"))
    }
}

fn parse_accel_unit(s: &str) -> Result<AccelUnit, String> {
    match s.to_ascii_lowercase().as_str() {
        "mps2" | "m/s^2" | "m/s2" | "si" => Ok(AccelUnit::MetersPerSecond2),
        "g" => Ok(AccelUnit::G),
        _ => Err(format!("'{s}': expected mps2 or g")),
    }
}

fn parse_gyro_unit(s: &str) -> Result<GyroUnit, String> {
    match s.to_ascii_lowercase().as_str() {
        "rad" | "rad/s" | "radps" => Ok(GyroUnit::RadPerSecond),
        "deg" | "deg/s" | "degps" | "dps" => Ok(GyroUnit::DegPerSecond),
        _ => Err(format!("'{s}': expected rad or deg")),
    }
}

fn parse_time_unit(s: &str) -> Result<TimeUnit, String> {
    match s {
        "s" => Ok(TimeUnit::Seconds),
        "ms" => Ok(TimeUnit::Milliseconds),
        "us" => Ok(TimeUnit::Microseconds),
        "ns" => Ok(TimeUnit::Nanoseconds),
        _ => Err(format!("'{s}': expected s, ms, us or ns")),
    }
}

pub use crate::json_out::print_json;

/// Names a file in an error once, first: `path: cause`, unless the error already names
/// it (the readers and writers of the libraries do), so that no message repeats the file.
pub trait NameFile<T> {
    fn name_file(self, path: &Path) -> anyhow::Result<T>;
}

impl<T, E: Into<anyhow::Error>> NameFile<T> for Result<T, E> {
    fn name_file(self, path: &Path) -> anyhow::Result<T> {
        self.map_err(|e| {
            let e: anyhow::Error = e.into();
            let name = path.display().to_string();
            if format!("{e:#}").contains(&name) {
                e
            } else {
                e.context(name)
            }
        })
    }
}
