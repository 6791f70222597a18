//! Helpers shared by the subcommands: IMU input options and JSON output.

use footmark_core::imu::Strictness;
use footmark_core::ImuLog;
use footmark_io::{AccelUnit, Convention, CsvOptions, GyroUnit, TimeUnit};
use std::path::Path;
use std::str::FromStr;

/// Options for reading an IMU file (CSV units; .mat files ignore them).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct ImuInput {
    /// Specific-force unit of CSV input: `mps2` or `g` (default: from the header, else m/s^2)
    #[arg(long, value_parser = AccelUnit::from_str)]
    pub accel_unit: Option<AccelUnit>,
    /// Angular-rate unit of CSV input: `rad` (rad/s) or `deg` (deg/s) (default: from the header, else rad/s)
    #[arg(long, value_parser = GyroUnit::from_str)]
    pub gyro_unit: Option<GyroUnit>,
    /// Time unit of CSV input: s, ms, us, ns (default: from the header, else s)
    #[arg(long, value_parser = TimeUnit::from_str)]
    pub time_unit: Option<TimeUnit>,
    /// Sample rate \[Hz\] for CSV files that have no time column (Xsens: overrides the
    /// preamble's rate line)
    #[arg(long = "rate", value_name = "HZ")]
    pub rate_hz: Option<f64>,
    /// Column convention of CSV input when the file does not say: auto (Xsens MT Manager,
    /// MicroStrain SensorConnect and gaitmap files are detected), footmark (rad/s unless
    /// the header says otherwise), gaitmap (acc_* m/s^2, gyr_* deg/s, time in samples)
    #[arg(long, value_parser = Convention::from_str, default_value = "auto")]
    pub convention: Convention,
    /// The sensor to read from a file of several (gaitmap's two-row header: left, right)
    #[arg(long, value_name = "NAME")]
    pub sensor: Option<String>,
    /// The sensor_msgs/Imu topic of a ROS bag (default: the bag's only Imu topic)
    #[arg(long, value_name = "NAME")]
    pub topic: Option<String>,
    /// The clock of a ROS bag's samples: stamp (header.stamp) or log (the recorder's log time)
    #[arg(long = "time", value_parser = footmark_io::BagTime::from_str, default_value = "stamp")]
    pub bag_time: footmark_io::BagTime,
    #[command(flatten)]
    pub plausibility: Strict,
    /// Treat the unit warnings only (specific force at rest near 1 = g or far from
    /// 9.81 m/s^2, rates above 35 rad/s = deg/s) as errors
    #[arg(long)]
    pub strict_units: bool,
}

/// `--strict`: the one definition of the flag that makes plausibility warnings errors.
#[derive(clap::Args, Debug, Clone, Copy, Default)]
pub struct Strict {
    /// Treat plausibility warnings about the IMU data (specific force near 1 = g, rates
    /// above 35 rad/s = deg/s, gaps over 1 s) as errors
    #[arg(long)]
    pub strict: bool,
}

/// `--gamma-walk` and `--gamma-run`: the thresholds a classifier picks between (with
/// `--adaptive`), defined once for `ins` and `vicon-eval`.
#[derive(clap::Args, Debug, Clone, Copy, Default)]
pub struct ClassGammas {
    /// Threshold while walking (with --adaptive)
    #[arg(long, requires = "adaptive", value_parser = parse_positive)]
    pub gamma_walk: Option<f64>,
    /// Threshold while running or any non-walk class (with --adaptive)
    #[arg(long, requires = "adaptive", value_parser = parse_positive)]
    pub gamma_run: Option<f64>,
}

impl ImuInput {
    pub fn csv_options(&self) -> CsvOptions {
        CsvOptions {
            accel_unit: self.accel_unit,
            gyro_unit: self.gyro_unit,
            time_unit: self.time_unit,
            rate_hz: self.rate_hz,
            convention: self.convention,
            sensor: self.sensor.clone(),
            topic: self.topic.clone(),
            bag_time: self.bag_time,
        }
    }

    /// Which plausibility warnings are errors (`--strict`, `--strict-units`).
    pub fn strictness(&self) -> Strictness {
        Strictness {
            all: self.plausibility.strict,
            units: self.strict_units,
        }
    }

    /// Reads an IMU file (.mat in pyshoe layout, else CSV: plain or a vendor's export),
    /// validated once here: data no IMU records are errors; likely unit mistakes are
    /// warnings, printed on stderr and added to the `--json` object ("warnings"), or
    /// errors under `--strict` (the unit warnings also under `--strict-units`). The error
    /// names the file and the place itself (no added context: it would repeat the file).
    pub fn read(&self, path: &Path) -> Result<ImuLog, footmark_io::ReadError> {
        let (log, findings) =
            footmark_io::read_imu_checked(path, &self.csv_options(), self.strictness())?;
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
pub fn read_trial(
    path: &Path,
    strict: bool,
) -> Result<footmark_io::PyshoeTrial, footmark_io::ReadError> {
    let (trial, findings) = footmark_io::read_pyshoe_mat_checked(path, strict)?;
    warn_findings(path, &findings);
    Ok(trial)
}

/// The pipelines read files the way the commands do (warnings on stderr and in the JSON).
impl footmark_study::Inputs for ImuInput {
    fn read_imu(&self, path: &Path) -> Result<ImuLog, footmark_io::ReadError> {
        self.read(path)
    }
    fn read_trial(&self, path: &Path) -> Result<footmark_io::PyshoeTrial, footmark_io::ReadError> {
        read_trial(path, self.plausibility.strict)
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
