//! `footmark detect`: a zero-velocity detector's statistic and decisions per sample.

use super::common::NameFile;
use super::common::{print_json, ImuInput};
use anyhow::Context;
use footmark_ins::detect::{Detector, DetectorKind, DetectorOverrides, WindowMode};
use footmark_ins::spec::{InsSpec, ThresholdSpec};
use footmark_study::ins_run::{InsRun, Mode};
use footmark_study::summaries::DetectSummary;
use std::path::PathBuf;

/// Detector options shared by `detect`, `ins` and `vicon-eval`. Unset values take the
/// command's preset (the paper's sliding SHOE, or pyshoe's block SHOE for stored thresholds).
#[derive(clap::Args, Debug, Clone, Default)]
pub struct DetectorArgs {
    /// Detector: shoe, ared, amvd or mbgtd
    #[arg(long, value_enum, ignore_case = true)]
    pub detector: Option<DetectorKind>,
    /// Window mode: sliding (every sample's window) or block (pyshoe's blocks)
    #[arg(long, value_enum, ignore_case = true)]
    pub mode: Option<WindowMode>,
    /// Window length W \[samples\]
    #[arg(long, conflicts_with = "window_s")]
    pub window: Option<usize>,
    /// Window length W \[s\] (converted at the recording's rate: round(s * rate) samples)
    #[arg(long, value_name = "SECONDS", value_parser = super::common::parse_positive)]
    pub window_s: Option<f64>,
    /// Accelerometer noise std sigma_a \[m/s^2\] (SHOE only)
    #[arg(long)]
    pub sigma_a: Option<f64>,
    /// Gyroscope noise std sigma_w \[rad/s\] (SHOE only)
    #[arg(long)]
    pub sigma_w: Option<f64>,
    /// Gravity magnitude g \[m/s^2\] (SHOE only)
    #[arg(long)]
    pub gravity: Option<f64>,
}

impl DetectorArgs {
    /// The options as the library's overrides of a preset.
    pub fn overrides(&self) -> DetectorOverrides {
        DetectorOverrides {
            kind: self.detector,
            mode: self.mode,
            window: self.window,
            window_s: self.window_s,
            sigma_a: self.sigma_a,
            sigma_w: self.sigma_w,
            gravity: self.gravity,
        }
    }

    /// The detector: `base` with the options that were given, validated for `samples`.
    pub fn build(&self, base: Detector, samples: usize) -> anyhow::Result<Detector> {
        self.overrides()
            .build(base, samples)
            .context("detector options")
    }
}

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Example:\n  footmark detect ../shared/data/pyshoe-vicon/2017-11-22-11-22-03.mat --detector shoe \\\n    --mode block --sigma-a 0.00098 --sigma-w 8.7266463e-5 --gamma 2.75e6 --out zv.csv --json\n  footmark detect walk.csv --out zv.csv    (the automatic threshold, as footmark ins)"
)]
pub struct Args {
    /// IMU file: pyshoe .mat, or CSV with a header (t, ax, ay, az, gx, gy, gz[, px, py, pz])
    pub file: PathBuf,
    #[command(flatten)]
    pub input: ImuInput,
    #[command(flatten)]
    pub det: DetectorArgs,
    /// Threshold gamma (units of the statistic). Default: the --spec file's threshold, else
    /// the automatic one, as `footmark ins` (chosen from the recording itself)
    #[arg(long, value_parser = super::common::parse_positive)]
    pub gamma: Option<f64>,
    /// The INS specification whose detector and threshold to run (JSON, as `footmark ins
    /// --spec`); the detector flags and --gamma override it
    #[arg(long, value_name = "FILE")]
    pub spec: Option<PathBuf>,
    /// Output CSV: t,statistic,zv (one row per sample, zv 0 or 1)
    #[arg(long)]
    pub out: PathBuf,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let base = match &a.spec {
        Some(p) => super::ins::read_spec(p)?,
        None => InsSpec::default(),
    };
    let spec = InsSpec {
        detector: a.det.build(base.detector, usize::MAX)?,
        threshold: a.gamma.map_or(base.threshold, ThresholdSpec::Fixed),
        ..base
    };
    let log = a.input.read(&a.file)?;
    let run = InsRun::plan(
        a.file.clone(),
        None,
        spec,
        a.input.csv_options(),
        a.input.strictness(),
        Mode::Batch,
    )?;
    let (stat, zv) = run.detect(&log)?;
    let (stat, zv, det) = (&stat, &zv, run.spec.detector);
    footmark_io::write_zv_flags(&a.out, log.t(), stat, zv).name_file(&a.out)?;
    let stationary = zv.iter().filter(|&&z| z).count();
    if a.json {
        let v = DetectSummary {
            format: DetectSummary::format(),
            version: DetectSummary::version(),
            file: a.file.display().to_string(),
            out: a.out.display().to_string(),
            detector: det,
            gamma: a.gamma,
            spec: Some(run.spec.clone()),
            samples: log.len(),
            zero_velocity_samples: stationary,
            zero_velocity_fraction: stationary as f64 / log.len() as f64,
        };
        print_json(&serde_json::to_value(&v)?)
    } else {
        errln!(
            "{}: {} of {} samples stationary ({:.1} %), written to {}",
            a.file.display(),
            stationary,
            log.len(),
            100.0 * stationary as f64 / log.len() as f64,
            a.out.display()
        );
        Ok(())
    }
}
