//! `footmark ins`: the zero-velocity-aided INS on one IMU file.

use super::common::{print_json, ImuInput};
use super::detect::DetectorArgs;
use anyhow::{bail, Context};
use footmark_ins::detect::{decide, Detector, Threshold};
use footmark_ins::ekf::{self, BiasConfig, EkfConfig};
use footmark_ins::{ImuLog, NavState};
use nalgebra::Vector3;
use serde_json::json;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// EKF options shared by `ins` and `vicon-eval`.
#[derive(clap::Args, Debug, Clone)]
pub struct EkfArgs {
    /// EKF preset: footmark (tuned), paper (equation 2) or pyshoe (pyshoe's code)
    #[arg(long, default_value = "footmark", value_parser = ["footmark", "paper", "pyshoe"])]
    pub ekf: String,
    /// Accelerometer process noise std [m/s^2] (default: the preset's)
    #[arg(long)]
    pub sigma_acc: Option<f64>,
    /// Gyroscope process noise std [rad/s] (default: the preset's)
    #[arg(long)]
    pub sigma_gyro: Option<f64>,
    /// Zero-velocity measurement noise std [m/s] (default: the preset's)
    #[arg(long)]
    pub sigma_zupt: Option<f64>,
    /// Gyroscope lag behind the accelerometer [sample periods, 0 to 0.5] for the midpoint
    /// rule (default: the preset's; footmark: 0.5, as the vicon data's sensor; 0 for an
    /// instantaneously sampled IMU)
    #[arg(long, value_name = "SAMPLES")]
    pub gyro_lag: Option<f64>,
    /// Add accelerometer and gyroscope bias states (15-state filter)
    #[arg(long)]
    pub biases: bool,
    /// Zero-angular-rate updates during stances with this noise std [rad/s] (needs --biases)
    #[arg(long, value_name = "RAD_PER_S", requires = "biases")]
    pub zaru_sigma: Option<f64>,
    /// Level-floor height updates during stances with this noise std [m]: assumes every
    /// stance is at the starting height (flat floor; wrong on stairs or ramps)
    #[arg(long, value_name = "M")]
    pub level_sigma: Option<f64>,
    /// Estimate: none (forward filter, streaming) or rts (fixed-interval RTS smoother, batch:
    /// the whole recording in memory, checked up front)
    #[arg(long, value_enum, default_value_t = SmootherArg::None)]
    pub smoother: SmootherArg,
}

/// `--smoother` values.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum SmootherArg {
    /// The forward (causal) filter
    None,
    /// Rauch-Tung-Striebel smoother over the forward filter
    Rts,
}

impl EkfArgs {
    /// The library's smoother choice.
    pub fn smoother(&self) -> ekf::Smoother {
        match self.smoother {
            SmootherArg::None => ekf::Smoother::None,
            SmootherArg::Rts => ekf::Smoother::Rts,
        }
    }
}

impl EkfArgs {
    pub fn config(&self) -> anyhow::Result<EkfConfig> {
        let mut c = match self.ekf.as_str() {
            "paper" => EkfConfig::paper(),
            "pyshoe" => EkfConfig::pyshoe(),
            _ => EkfConfig::footmark(),
        };
        if let Some(x) = self.sigma_acc {
            c.sigma_acc = x;
        }
        if let Some(x) = self.sigma_gyro {
            c.sigma_gyro = x;
        }
        if let Some(x) = self.sigma_zupt {
            c.sigma_zupt = x;
        }
        if let Some(x) = self.gyro_lag {
            c.gyro_lag = x;
        }
        if self.biases {
            c.biases = Some(BiasConfig {
                accel_walk: 1e-3,
                gyro_walk: 1e-4,
                accel_init_std: 0.05,
                gyro_init_std: 0.005,
            });
        }
        if let Some(sigma) = self.zaru_sigma {
            c.zaru = Some(ekf::ZaruConfig { sigma });
        }
        if let Some(sigma) = self.level_sigma {
            c.level = Some(ekf::LevelConfig { sigma });
        }
        c.validate().context("EKF options")?;
        Ok(c)
    }
}

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  footmark ins ../shared/data/pyshoe-vicon/2017-11-22-11-22-03.mat --detector shoe --gamma 1e7 --out traj.csv --json\n  footmark detect walk.mat --gamma 1e7 --out zv.csv && footmark ins walk.mat --zv zv.csv --out traj.tum"
)]
pub struct Args {
    /// IMU file: pyshoe .mat, or CSV with a header (t, ax, ay, az, gx, gy, gz[, px, py, pz])
    pub file: PathBuf,
    #[command(flatten)]
    pub input: ImuInput,
    /// Zero-velocity flags: a CSV with a `zv` column (0/1), one row per sample (as `detect` writes)
    #[arg(long, conflicts_with_all = ["detector", "gamma"])]
    pub zv: Option<PathBuf>,
    #[command(flatten)]
    pub det: DetectorArgs,
    /// Detector threshold gamma (units of the statistic). Default: chosen from the
    /// recording itself, per sample (footmark_ins::adaptive::AutoThreshold: 20 % of the way
    /// up the statistic's local log range over 1 s; no motion capture, no training)
    #[arg(long, value_parser = super::common::parse_positive)]
    pub gamma: Option<f64>,
    /// Adaptive threshold: a motion classifier (`footmark train`) picks gamma per sample
    #[arg(long, value_name = "MODEL", requires_all = ["gamma_walk", "gamma_run"], conflicts_with = "gamma")]
    pub adaptive: Option<PathBuf>,
    /// Threshold while walking (with --adaptive)
    #[arg(long, requires = "adaptive", value_parser = super::common::parse_positive)]
    pub gamma_walk: Option<f64>,
    /// Threshold while running or any non-walk class (with --adaptive)
    #[arg(long, requires = "adaptive", value_parser = super::common::parse_positive)]
    pub gamma_run: Option<f64>,
    #[command(flatten)]
    pub ekf: EkfArgs,
    /// Output trajectory: .csv (t,p,v,q) or .tum (for evo)
    #[arg(long)]
    pub out: PathBuf,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

/// The per-sample threshold for `log` (detector `statistic`) from the options: `--gamma`,
/// `--adaptive`, or by default the automatic threshold chosen from the recording.
pub fn threshold(a: &Args, log: &ImuLog, statistic: &[f64]) -> anyhow::Result<Threshold> {
    if let (Some(m), Some(gw), Some(gr)) = (&a.adaptive, a.gamma_walk, a.gamma_run) {
        let what = a.file.display().to_string();
        return super::classify::adaptive_threshold(m, log, gw, gr, &what);
    }
    match a.gamma {
        Some(g) => Ok(Threshold::Fixed(g)),
        None => Ok(Threshold::PerSample(
            footmark_ins::adaptive::AutoThreshold::default()
                .thresholds(statistic, log.rate_hz())
                .with_context(|| format!("{}: automatic threshold", a.file.display()))?,
        )),
    }
}

/// Reads the `zv` column (0/1, or true/false) of a CSV with a header.
pub fn read_zv_csv(path: &Path) -> anyhow::Result<Vec<bool>> {
    let text =
        std::fs::read_to_string(path).with_context(|| format!("reading {}", path.display()))?;
    let mut lines = text.lines().enumerate();
    let Some((_, header)) = lines.next() else {
        bail!("{}: empty file", path.display());
    };
    let col = header
        .split(',')
        .position(|h| h.trim().eq_ignore_ascii_case("zv"))
        .with_context(|| format!("{}: header has no 'zv' column", path.display()))?;
    let mut out = Vec::new();
    for (i, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        let field = line.split(',').nth(col).map(str::trim);
        let v = match field {
            Some("1") | Some("true") => true,
            Some("0") | Some("false") => false,
            other => bail!(
                "{} line {}: zv must be 0 or 1, found {:?}",
                path.display(),
                i + 1,
                other.unwrap_or("")
            ),
        };
        out.push(v);
    }
    Ok(out)
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let start = Instant::now();
    let log = a.input.read(&a.file)?;
    let t_read = start.elapsed().as_secs_f64();
    let cfg = a.ekf.config()?;
    let mut statistic = None;
    let (zv, source) = match &a.zv {
        Some(p) => {
            let zv = read_zv_csv(p)?;
            if zv.len() != log.len() {
                bail!(
                    "{}: {} zero-velocity flags for {} IMU samples",
                    p.display(),
                    zv.len(),
                    log.len()
                );
            }
            (zv, json!({ "file": p.display().to_string() }))
        }
        None => {
            let det = a.det.build(Detector::paper(), log.len())?;
            let stat = det.try_statistic(&log)?;
            let gamma = threshold(&a, &log, &stat)?;
            let zv = decide(&stat, &gamma)?;
            let g = match (&gamma, a.adaptive.is_some()) {
                (Threshold::Fixed(g), _) => json!(g),
                (Threshold::PerSample(_), true) => json!("adaptive"),
                (Threshold::PerSample(_), false) => json!({
                    "auto": footmark_ins::adaptive::AutoThreshold::default()
                }),
            };
            statistic = Some(stat);
            (zv, json!({ "detector": det, "gamma": g }))
        }
    };
    let share = statistic
        .as_deref()
        .map(|s| footmark_ins::adaptive::ZvShare::measure(s, &zv, log.rate_hz()));
    let warning = share.as_ref().and_then(|s| s.warning());
    if let Some(w) = &warning {
        eprintln!("warning: {}: {w}", a.file.display());
    }
    let t_zv = start.elapsed().as_secs_f64();
    // The EKF runs on this thread while a second one formats and writes finished chunks.
    let mut prev: Option<Vector3<f64>> = None;
    let mut path_m = 0.0;
    footmark_ins::io::write_trajectory_streamed(&a.out, log.t(), |sink| {
        let smoother = a.ekf.smoother();
        ekf::smoother::run_chunked_with(
            &log,
            &zv,
            &cfg,
            smoother,
            1 << 16,
            |states: Vec<NavState>| {
                for s in &states {
                    if let Some(p) = prev {
                        path_m += (s.p - p).norm();
                    }
                    prev = Some(s.p);
                }
                sink(states).map_err(anyhow::Error::from)
            },
        )
        .with_context(|| format!("EKF on {}", a.file.display()))
    })?;
    let last = prev.unwrap_or_default();
    let elapsed = start.elapsed().as_secs_f64();
    let stationary = zv.iter().filter(|&&z| z).count();
    if a.json {
        print_json(&json!({
            "file": a.file.display().to_string(),
            "out": a.out.display().to_string(),
            "samples": log.len(),
            "zero_velocity": source,
            "zero_velocity_fraction": stationary as f64 / log.len() as f64,
            "zero_velocity_share": share,
            "warnings": warning.iter().collect::<Vec<_>>(),
            "ekf": cfg,
            "smoother": a.ekf.smoother(),
            "final_position_m": [last.x, last.y, last.z],
            "path_length_m": path_m,
            "elapsed_s": elapsed,
            "phases_s": {
                "read": t_read,
                "zero_velocity": t_zv - t_read,
                "ekf_and_write": elapsed - t_zv,
            },
            "samples_per_s": log.len() as f64 / elapsed,
        }))
    } else {
        eprintln!(
            "{}: {} samples, path {:.2} m, end ({:.3}, {:.3}, {:.3}) m, written to {}",
            a.file.display(),
            log.len(),
            path_m,
            last.x,
            last.y,
            last.z,
            a.out.display()
        );
        Ok(())
    }
}
