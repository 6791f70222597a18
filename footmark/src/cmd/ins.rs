//! `footmark ins`: the zero-velocity-aided INS on one IMU file.

//!
//! The file is organised as flags ([`Args`]) -> one library configuration ([`Plan`],
//! built in [`Plan::from_args`]) -> a library call (batch, streamed or live) -> the printed
//! result ([`report`]). A new option adds a flag, a field of [`Plan`] and, if it needs the
//! whole recording at once (a smoother, a step from the whole file's rate), a
//! reason in [`Plan::batch_reason`].
//!
//! Paths: a CSV is streamed in constant memory (`footmark_ins::stream::run_csv`: read,
//! detect, filter and write in blocks, outputs byte-identical to the batch path); `--stream`
//! reads samples line by line (standard input with `-`) and prints each state as soon as it
//! is known; a `.mat` file (not a streamable format), `--zv FILE` and `--in-memory` take the
//! batch path (the whole recording in memory).

use super::common::{print_json, ImuInput};
use super::detect::DetectorArgs;
use anyhow::{bail, Context};
use footmark_classify::Model;
use footmark_core::{ImuLog, NavState};
use footmark_ins::adaptive::{
    auto_rate_hz, AdaptiveThreshold, AutoThreshold, ZvShare, AUTO_RATE_PERIODS,
};
use footmark_ins::detect::{decide, Detector, Threshold, Window};
use footmark_ins::ekf::{self, BiasConfig, EkfConfig, EkfPreset};
use footmark_ins::stream::live::LiveRun;
use footmark_ins::stream::{self, InsStream, InsSummary, StreamThreshold, ZvSource};
use footmark_io::{StateBlock, TrajectoryFormat, TrajectoryLines};
use footmark_study::summaries::{
    AdaptiveSummary, AutoGamma, InsLag, InsPhases, InsRunSummary, ZeroVelocitySummary,
};
use nalgebra::Vector3;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// EKF options shared by `ins` and `vicon-eval`.
#[derive(clap::Args, Debug, Clone)]
pub struct EkfArgs {
    /// EKF preset: footmark (tuned), paper (equation 2) or pyshoe (pyshoe's code)
    #[arg(long, value_enum, default_value_t = EkfPreset::Footmark)]
    pub ekf: EkfPreset,
    /// Accelerometer process noise std \[m/s^2\] (default: the preset's)
    #[arg(long)]
    pub sigma_acc: Option<f64>,
    /// Gyroscope process noise std \[rad/s\] (default: the preset's)
    #[arg(long)]
    pub sigma_gyro: Option<f64>,
    /// Zero-velocity measurement noise std \[m/s\] (default: the preset's)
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
    /// Zero-angular-rate updates during stances with this noise std \[rad/s\] (needs --biases)
    #[arg(long, value_name = "RAD_PER_S", requires = "biases")]
    pub zaru_sigma: Option<f64>,
    /// Level-floor height updates during stances with this noise std \[m\]: assumes every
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

    pub fn config(&self) -> anyhow::Result<EkfConfig> {
        let mut c = self.ekf.config();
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
    after_help = "Examples:\n  footmark ins ../shared/data/pyshoe-vicon/2017-11-22-11-22-03.mat --detector shoe --gamma 1e7 --out traj.csv --json\n  footmark detect walk.mat --gamma 1e7 --out zv.csv && footmark ins walk.mat --zv zv.csv --out traj.tum\n  sensor-driver | footmark ins - --stream --rate 200 > states.csv"
)]
pub struct Args {
    /// IMU file: pyshoe .mat, or CSV with a header (t, ax, ay, az, gx, gy, gz[, px, py, pz]);
    /// `-` reads CSV from standard input (with --stream)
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
    /// Output trajectory: .csv (t,p,v,q), .tum (for evo) or .mcap (a ROS 2 bag of
    /// geometry_msgs/msg/PoseStamped on /footmark/pose, frame map); `-` for standard
    /// output (the default with --stream)
    #[arg(long, required_unless_present = "stream")]
    pub out: Option<PathBuf>,
    /// Real time: read samples line by line as a sensor driver writes them (FILE `-`:
    /// standard input) and write each state as soon as it is known; the lag of the states
    /// behind the input is reported on stderr (and in the JSON summary, which goes to
    /// stderr when the states go to standard output, `--out -`)
    #[arg(long, conflicts_with_all = ["zv", "in_memory"])]
    pub stream: bool,
    /// With --stream: flush the output every N states (1: every line)
    #[arg(long, value_name = "N", default_value_t = 1, requires = "stream")]
    pub flush_every: usize,
    /// Read the whole recording into memory first (the batch path; always used for .mat
    /// and --zv); by default a CSV is streamed in constant memory with the same output
    #[arg(long)]
    pub in_memory: bool,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

/// Where the zero-velocity flags come from (library terms).
pub enum ZvPlan {
    /// A `zv` column of a CSV file.
    File(PathBuf),
    /// A detector (its window checked against the recording's length when it is known)
    /// and a fixed threshold.
    Fixed { detector: Detector, gamma: f64 },
    /// A detector and the automatic threshold chosen from the recording's own statistic
    /// (the default; streamed with a lag of half its window, batch and streamed equal).
    Auto {
        detector: Detector,
        params: AutoThreshold,
    },
    /// A detector and the adaptive threshold of a classifier.
    Adaptive {
        detector: Detector,
        model_path: PathBuf,
        model: Box<Model>,
        params: AdaptiveThreshold,
    },
}

/// How the command runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// The whole recording in memory (`.mat`, `--zv`, `--in-memory`).
    Batch,
    /// A CSV streamed in blocks in constant memory (the default for CSV files).
    Blocks,
    /// Line by line with each state written as soon as it is known (`--stream`).
    Live { flush_every: usize },
}

/// Everything the run needs, from the flags, in one place.
pub struct Plan {
    pub file: PathBuf,
    /// `None`: standard output.
    pub out: Option<PathBuf>,
    pub ekf: EkfConfig,
    pub zv: ZvPlan,
    /// Forward filter or RTS smoother (batch).
    pub smoother: ekf::Smoother,
    pub mode: Mode,
    pub json: bool,
    /// Plausibility warnings are errors.
    pub strict: bool,
    /// The unit warnings are errors (`--strict-units`).
    pub strict_units: bool,
    /// A bag's time origin \[s since 1970\]: an MCAP trajectory is stamped on its clock.
    pub time_origin_s: Option<i64>,
}

pub use footmark_study::adaptive::adaptive_params;

/// Where the zero-velocity flags come from, by the flags.
fn zv_plan(a: &Args) -> anyhow::Result<ZvPlan> {
    if let Some(p) = &a.zv {
        return Ok(ZvPlan::File(p.clone()));
    }
    // the window is checked against the recording's length when it is known
    let detector = a.det.build(Detector::paper(), usize::MAX)?;
    Ok(match (&a.adaptive, a.gamma_walk, a.gamma_run) {
        (Some(m), Some(gw), Some(gr)) => {
            let model = Model::load(m)?;
            let params = adaptive_params(&model, gw, gr);
            ZvPlan::Adaptive {
                detector,
                model_path: m.clone(),
                model: Box::new(model),
                params,
            }
        }
        _ => match a.gamma {
            Some(gamma) => ZvPlan::Fixed { detector, gamma },
            None => ZvPlan::Auto {
                detector,
                params: AutoThreshold::default(),
            },
        },
    })
}

impl Plan {
    pub fn from_args(a: &Args) -> anyhow::Result<Self> {
        let ekf = a.ekf.config()?;
        let zv = zv_plan(a)?;
        let stdin = a.file.as_os_str() == "-";
        let mode = if a.stream {
            Mode::Live {
                flush_every: a.flush_every.max(1),
            }
        } else if stdin {
            bail!("reading standard input (`-`) needs --stream");
        } else {
            Mode::Blocks
        };
        let out = match &a.out {
            Some(p) if p.as_os_str() == "-" => None,
            Some(p) => Some(p.clone()),
            None => None,
        };
        let mut plan = Self {
            file: a.file.clone(),
            out,
            ekf,
            zv,
            smoother: a.ekf.smoother(),
            mode,
            json: a.json,
            strict: a.input.strict,
            strict_units: a.input.strict_units,
            time_origin_s: footmark_io::imu_time_origin(&a.file, &a.input.csv_options()),
        };
        if plan.mode == Mode::Blocks && (a.in_memory || plan.batch_reason().is_some()) {
            plan.mode = Mode::Batch;
        }
        if matches!(plan.mode, Mode::Live { .. }) {
            if let Some(why) = plan.batch_reason() {
                bail!("--stream cannot be used with {why}");
            }
        }
        Ok(plan)
    }

    /// Why this run needs the whole recording in memory, if it does.
    pub fn batch_reason(&self) -> Option<&'static str> {
        let is_mat = self
            .file
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("mat"));
        if is_mat {
            Some("a .mat file (MATLAB files are not streamable)")
        } else if matches!(self.zv, ZvPlan::File(_)) {
            Some("--zv")
        } else if self.smoother != ekf::Smoother::None {
            Some("--smoother (a backward pass over the whole recording)")
        } else if self.ekf.dt == ekf::DtSource::NominalRate {
            Some("the pyshoe preset (its step is 1 / the whole file's nominal rate)")
        } else if self
            .detector()
            .is_some_and(|d| matches!(d.window, Window::Seconds { .. }))
        {
            Some("--window-s (samples per window from the whole file's rate)")
        } else {
            None
        }
    }

    /// The detector of the plan (none with `--zv`).
    fn detector(&self) -> Option<&Detector> {
        match &self.zv {
            ZvPlan::File(_) => None,
            ZvPlan::Fixed { detector, .. }
            | ZvPlan::Auto { detector, .. }
            | ZvPlan::Adaptive { detector, .. } => Some(detector),
        }
    }

    fn out_name(&self) -> String {
        self.out
            .as_ref()
            .map_or("-".to_string(), |p| p.display().to_string())
    }

    /// The zero-velocity source for the streaming library.
    fn zv_source(&self) -> ZvSource<'_> {
        match &self.zv {
            ZvPlan::Fixed { detector, gamma } => ZvSource::Detect {
                detector: *detector,
                threshold: StreamThreshold::Fixed(*gamma),
            },
            ZvPlan::Adaptive {
                detector,
                model,
                params,
                ..
            } => ZvSource::Detect {
                detector: *detector,
                threshold: StreamThreshold::Adaptive {
                    model,
                    params: params.clone(),
                },
            },
            ZvPlan::Auto { detector, params } => ZvSource::Detect {
                detector: *detector,
                threshold: StreamThreshold::Auto(*params),
            },
            ZvPlan::File(_) => ZvSource::Given,
        }
    }

    /// The `zero_velocity` object of the JSON output.
    fn zv_summary(&self) -> ZeroVelocitySummary {
        match &self.zv {
            ZvPlan::File(p) => ZeroVelocitySummary::File {
                file: p.display().to_string(),
            },
            ZvPlan::Fixed { detector, gamma } => ZeroVelocitySummary::Fixed {
                detector: *detector,
                gamma: *gamma,
            },
            ZvPlan::Auto { detector, params } => ZeroVelocitySummary::Auto {
                detector: *detector,
                gamma: AutoGamma { auto: *params },
            },
            ZvPlan::Adaptive {
                detector,
                model_path,
                params,
                ..
            } => ZeroVelocitySummary::Adaptive {
                detector: *detector,
                gamma: "per-sample".into(),
                adaptive: AdaptiveSummary {
                    model: model_path.display().to_string(),
                    gamma_walk: params.gamma_walk,
                    gamma_run: params.gamma_run,
                    hop: params.hop,
                    filter: params.filter,
                },
            },
        }
    }
}

/// The per-sample threshold for `log`, whose detector statistic is `statistic` (batch path).
pub fn threshold(plan: &Plan, log: &ImuLog, statistic: &[f64]) -> anyhow::Result<Threshold> {
    let what = plan.file.display().to_string();
    match &plan.zv {
        ZvPlan::Fixed { gamma, .. } => Ok(Threshold::Fixed(*gamma)),
        ZvPlan::Auto { params, .. } => Ok(Threshold::PerSample(
            params
                .thresholds(statistic, auto_rate_hz(log.t()))
                .with_context(|| what.clone())?,
        )),
        ZvPlan::Adaptive {
            model_path, params, ..
        } => Ok(super::classify::adaptive_threshold(
            model_path,
            log,
            params.gamma_walk,
            params.gamma_run,
            &what,
        )?),
        ZvPlan::File(_) => bail!("no detector with --zv"),
    }
}
/// Reads the `zv` column (0/1, or true/false) of a CSV with a header.
pub fn read_zv_csv(path: &Path) -> anyhow::Result<Vec<bool>> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| anyhow::anyhow!("{}: cannot read: {e}", path.display()))?;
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

/// What a run did, for the report.
struct Outcome {
    summary: InsSummary,
    mode: &'static str,
    /// The zero-velocity share (batch path with a detector).
    zv_share: Option<ZvShare>,
    rate_hz: f64,
    nominal_lag_samples: Option<usize>,
    phases: Option<InsPhases>,
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let start = Instant::now();
    let plan = Plan::from_args(&a)?;
    let outcome = match plan.mode {
        Mode::Batch => run_batch(&plan, &a.input, start)?,
        Mode::Blocks => match run_blocks(&plan, &a.input) {
            // lines ending in CR alone, or a vendor's export: the file is read whole
            Err(e) if is_bare_cr(&e) => run_batch(&plan, &a.input, start)?,
            r => r?,
        },
        Mode::Live { flush_every } => run_live(&plan, &a.input, flush_every)?,
    };
    report(&plan, &outcome, start.elapsed().as_secs_f64())
}

/// Writes the trajectory to `plan.out` (atomically) or standard output while `produce`
/// computes it in blocks.
fn write_blocks<T>(
    plan: &Plan,
    produce: impl FnOnce(&mut dyn FnMut(StateBlock) -> std::io::Result<()>) -> anyhow::Result<T>,
) -> anyhow::Result<T> {
    match &plan.out {
        Some(p) => Ok(footmark_io::write_trajectory_blocks_at(p, plan.time_origin_s, produce)?.0),
        None => {
            let stdout = std::io::stdout().lock();
            let w = std::io::BufWriter::with_capacity(1 << 16, stdout);
            let mut lines = TrajectoryLines::new(w, TrajectoryFormat::Csv, usize::MAX)?;
            let mut sink = |b: StateBlock| {
                for (t, s) in b.t.iter().zip(&b.states) {
                    lines.push(*t, s)?;
                }
                Ok(())
            };
            let v = produce(&mut sink)?;
            lines.finish()?;
            Ok(v)
        }
    }
}

/// The zero-velocity flags of `log` (batch path): read from `--zv`, or detected, with the
/// detected share (a warning when it is implausible).
fn batch_flags(plan: &Plan, log: &ImuLog) -> anyhow::Result<(Vec<bool>, Option<ZvShare>)> {
    match &plan.zv {
        ZvPlan::File(p) => {
            let zv = read_zv_csv(p)?;
            if zv.len() != log.len() {
                bail!(
                    "{}: {} zero-velocity flags for {} IMU samples",
                    p.display(),
                    zv.len(),
                    log.len()
                );
            }
            Ok((zv, None))
        }
        ZvPlan::Fixed { detector, .. }
        | ZvPlan::Auto { detector, .. }
        | ZvPlan::Adaptive { detector, .. } => {
            detector.validate(log.len()).context("detector options")?;
            let stat = detector.statistic(log)?;
            let gamma = threshold(plan, log, &stat)?;
            let zv = decide(&stat, &gamma)?;
            let share = ZvShare::measure(&stat, &zv, log.rate_hz());
            if let Some(w) = share.warning() {
                crate::json_out::warn(format!("{}: {w}", plan.file.display()));
            }
            Ok((zv, Some(share)))
        }
    }
}

/// The filter (or smoother) over `log` with the flags `zv`, its states written as they
/// are finished (the EKF runs on this thread while a second one formats and writes).
fn batch_filter(plan: &Plan, log: &ImuLog, zv: &[bool]) -> anyhow::Result<InsSummary> {
    let mut summary = InsSummary {
        samples: log.len(),
        zero_velocity_samples: zv.iter().filter(|&&z| z).count(),
        ..InsSummary::default()
    };
    let mut prev: Option<Vector3<f64>> = None;
    let t = log.t();
    let mut done = 0;
    write_blocks(plan, |sink| {
        let f = |states: Vec<NavState>| {
            for s in &states {
                if let Some(p) = prev {
                    summary.path_length_m += (s.p - p).norm();
                }
                prev = Some(s.p);
            }
            let n = states.len();
            let b = StateBlock {
                t: t[done..done + n].to_vec(),
                states,
            };
            done += n;
            sink(b).map_err(anyhow::Error::from)
        };
        ekf::smoother::run_chunked_with(log, zv, &plan.ekf, plan.smoother, 1 << 16, f)
            .with_context(|| format!("EKF on {}", plan.file.display()))
    })?;
    let last = prev.unwrap_or_default();
    summary.final_position_m = [last.x, last.y, last.z];
    Ok(summary)
}

fn run_batch(plan: &Plan, input: &ImuInput, start: Instant) -> anyhow::Result<Outcome> {
    let log = input.read(&plan.file)?;
    let t_read = start.elapsed().as_secs_f64();
    let (zv, zv_share) = batch_flags(plan, &log)?;
    let t_zv = start.elapsed().as_secs_f64();
    let summary = batch_filter(plan, &log, &zv)?;
    let elapsed = start.elapsed().as_secs_f64();
    Ok(Outcome {
        summary,
        mode: "batch",
        zv_share,
        rate_hz: log.rate_hz(),
        nominal_lag_samples: None,
        phases: Some(InsPhases {
            read: t_read,
            zero_velocity: t_zv - t_read,
            ekf_and_write: elapsed - t_zv,
        }),
    })
}

fn run_blocks(plan: &Plan, input: &ImuInput) -> anyhow::Result<Outcome> {
    let opts = stream::CsvRun {
        csv: input.csv_options(),
        strict: plan.strict,
        strict_units: plan.strict_units,
        ..stream::CsvRun::default()
    };
    let what = plan.file.display().to_string();
    let s = write_blocks(plan, |sink| {
        stream::run_csv(&plan.file, &opts, plan.ekf, plan.zv_source(), sink)
            .map_err(|e| stream_error(plan, e, &what))
    })?;
    super::common::warn_findings(&plan.file, &s.warnings);
    // the share while moving needs the whole statistic: streamed, the overall share only
    let share = ZvShare {
        overall: s.ins.zero_velocity_samples as f64 / s.ins.samples.max(1) as f64,
        while_moving: None,
        moving_samples: 0,
    };
    if let Some(w) = share.warning() {
        crate::json_out::warn(format!("{what}: {w}"));
    }
    Ok(Outcome {
        summary: s.ins,
        mode: "streamed",
        zv_share: Some(share),
        rate_hz: s.rate_hz,
        nominal_lag_samples: Some(s.nominal_lag_samples),
        phases: None,
    })
}

/// Whether `e` is the streamed reader's refusal of a file with lines ending in CR alone,
/// or of a vendor's export (both are read whole instead).
fn is_bare_cr(e: &anyhow::Error) -> bool {
    matches!(
        e.downcast_ref::<footmark_io::ReadError>(),
        Some(footmark_io::ReadError::BareCr { .. } | footmark_io::ReadError::VendorLayout { .. })
    )
}

/// A library error of the streamed paths with the command's context.
fn stream_error(plan: &Plan, e: stream::StreamError, what: &str) -> anyhow::Error {
    use stream::StreamError as E;
    match (e, &plan.zv) {
        // the reader's errors name the file themselves, as on the batch path
        (E::Read(e), _) => anyhow::Error::new(e),
        (E::Model(e), ZvPlan::Adaptive { model_path, .. }) => anyhow::Error::new(e)
            .context(format!("classifying {what} with {}", model_path.display())),
        (E::Detect(e), _) => anyhow::Error::new(e).context("detector options"),
        (E::Ins(e), _) => anyhow::Error::new(e).context(format!("EKF on {what}")),
        (e, _) => anyhow::Error::new(e).context(what.to_string()),
    }
}

/// A library error of the live path: a write error as it is, others as [`stream_error`].
fn live_error(plan: &Plan, e: stream::StreamError, what: &str) -> anyhow::Error {
    match e {
        stream::StreamError::Write(e) => e.into(),
        e => stream_error(plan, e, what),
    }
}

/// Where finished states go.
type StateSink<'a> = dyn FnMut(&StateBlock) -> std::io::Result<()> + 'a;

/// The states of the live run of `go` written to `plan.out` (atomically) or standard
/// output, flushed every `flush_every` states.
fn write_live(
    plan: &Plan,
    flush_every: usize,
    go: &mut dyn FnMut(&mut StateSink<'_>) -> anyhow::Result<LiveRun>,
) -> anyhow::Result<LiveRun> {
    let format = (plan.out.as_deref()).map_or(TrajectoryFormat::Csv, TrajectoryFormat::from_path);
    let Some(p) = &plan.out else {
        let mut w = TrajectoryLines::new(std::io::stdout().lock(), format, flush_every)?;
        let r = go(&mut |b: &StateBlock| push_states(&mut w, b))?;
        drop(w.finish()?);
        return Ok(r);
    };
    let mut result = None;
    footmark_core::atomic::write_atomic(p, |w: &mut dyn Write| {
        let mut w = TrajectoryLines::new(w, format, flush_every)?;
        let r = go(&mut |b: &StateBlock| push_states(&mut w, b));
        w.finish()?;
        let failed = r
            .as_ref()
            .err()
            .map(|e| std::io::Error::other(format!("{e:#}")));
        result = Some(r);
        failed.map_or(Ok(()), Err)
    })
    .or_else(|e| match &result {
        Some(Err(_)) => Ok(()),
        _ => Err(e),
    })
    .with_context(|| format!("writing {}", p.display()))?;
    match result {
        Some(r) => r,
        None => bail!("writing {}: nothing was written", p.display()),
    }
}

fn push_states<W: Write>(w: &mut TrajectoryLines<W>, b: &StateBlock) -> std::io::Result<()> {
    for (t, s) in b.t.iter().zip(&b.states) {
        w.push(*t, s)?;
    }
    Ok(())
}

fn run_live(plan: &Plan, input: &ImuInput, flush_every: usize) -> anyhow::Result<Outcome> {
    let stdin = plan.file.as_os_str() == "-";
    let what = if stdin {
        "<stdin>".to_string()
    } else {
        plan.file.display().to_string()
    };
    let reader: Box<dyn std::io::Read + Send> = if stdin {
        Box::new(std::io::stdin())
    } else {
        Box::new(
            std::fs::File::open(&plan.file).with_context(|| format!("reading IMU file {what}"))?,
        )
    };
    let name = PathBuf::from(&what);
    let mut csv = footmark_io::CsvStream::from_reader(&name, reader, &input.csv_options())
        .map_err(|e| stream_error(plan, e.into(), &what))?;
    let mut ins = InsStream::new(plan.ekf, plan.zv_source(), &what)
        .map_err(|e| stream_error(plan, e, &what))?;
    let lag = ins.nominal_lag_samples();
    let lag_words = match plan.zv {
        ZvPlan::Auto { .. } => format!("{lag} + (w - 1 - w/2)"),
        _ => lag.to_string(),
    };
    errln!(
        "{what}: streaming; each state comes out {lag_words} samples after its sample ({}), the first after the alignment",
        lag_parts(plan)
    );
    let model = match &plan.zv {
        ZvPlan::Adaptive { model, .. } => Some(model.as_ref()),
        _ => None,
    };
    let run = write_live(plan, flush_every, &mut |sink| {
        let strict = footmark_core::imu::Strictness {
            all: plan.strict,
            units: plan.strict_units,
        };
        stream::live::run_live(&mut csv, &mut ins, model, &what, strict, sink)
            .map_err(|e| live_error(plan, e, &what))
    })?;
    super::common::warn_findings(&name, &run.warnings);
    let (summary, rate) = (run.summary, run.periods.rate_hz());
    errln!(
        "{what}: lag of the states behind the input: at most {} samples ({:.3} s), mean {:.1} samples ({:.3} s at {:.1} Hz); {} of {} states came out before the input ended",
        summary.lag_max_samples,
        summary.lag_max_s,
        summary.lag_mean_samples,
        summary.lag_mean_samples / rate,
        rate,
        summary.live_states,
        summary.samples
    );
    Ok(Outcome {
        summary,
        mode: "live",
        zv_share: None,
        rate_hz: rate,
        // the automatic threshold's part is known once its rate is
        nominal_lag_samples: Some(ins.nominal_lag_samples().max(lag)),
        phases: None,
    })
}

/// Where the steady-state lag comes from, in words.
fn lag_parts(plan: &Plan) -> String {
    let det = |d: &Detector| match d.window {
        Window::Samples(w) => format!("detector window W - 1 = {}", w - 1),
        Window::Seconds { seconds } => format!("detector window W - 1 ({seconds} s at the rate)"),
    };
    match &plan.zv {
        ZvPlan::Fixed { detector, .. } => det(detector),
        ZvPlan::Adaptive {
            detector,
            model,
            params,
            ..
        } => format!(
            "{}; classifier K/2 + w_s hop + hop/2 with K = {}, w_s = {}, hop = {}",
            det(detector),
            model.features.window.k,
            params.filter.w_s,
            params.hop
        ),
        ZvPlan::Auto { detector, params } => format!(
            "{}; automatic threshold w - 1 - w/2 with w = round({} s x rate), the rate known after the first {} samples",
            det(detector),
            params.window_s,
            AUTO_RATE_PERIODS + 1
        ),
        ZvPlan::File(_) => "given flags".into(),
    }
}

/// The `--json` object of a run that took `elapsed` seconds.
fn summary(plan: &Plan, o: &Outcome, elapsed: f64) -> InsRunSummary {
    let s = &o.summary;
    let rate = o.rate_hz;
    InsRunSummary {
        format: InsRunSummary::format(),
        version: InsRunSummary::version(),
        file: plan.file.display().to_string(),
        out: plan.out_name(),
        mode: o.mode.into(),
        time_origin_s: plan.time_origin_s,
        samples: s.samples,
        zero_velocity: plan.zv_summary(),
        zero_velocity_fraction: s.zero_velocity_samples as f64 / s.samples.max(1) as f64,
        ekf: plan.ekf,
        smoother: plan.smoother,
        final_position_m: s.final_position_m,
        path_length_m: s.path_length_m,
        elapsed_s: elapsed,
        samples_per_s: s.samples as f64 / elapsed,
        rate_hz: rate,
        peak_rss_bytes: peak_rss_bytes(),
        zero_velocity_share: o.zv_share,
        phases_s: o.phases,
        lag: o.nominal_lag_samples.map(|lag| InsLag {
            nominal_samples: lag,
            nominal_s: lag as f64 / rate,
            max_samples: s.lag_max_samples,
            max_s: s.lag_max_s,
            mean_samples: s.lag_mean_samples,
            mean_s: s.lag_mean_samples / rate,
            max_live_samples: s.lag_max_live_samples,
            live_states: s.live_states,
        }),
    }
}

/// Prints the result: one JSON object (stdout; stderr when the states went to stdout)
/// or one line on stderr.
fn report(plan: &Plan, o: &Outcome, elapsed: f64) -> anyhow::Result<()> {
    if plan.json {
        let v = serde_json::to_value(summary(plan, o, elapsed))?;
        if plan.out.is_none() {
            // the states are on stdout: keep it one CSV
            errln!("{}", serde_json::to_string(&v)?);
            Ok(())
        } else {
            print_json(&v)
        }
    } else {
        let s = &o.summary;
        let [x, y, z] = s.final_position_m;
        errln!(
            "{}: {} samples, path {:.2} m, end ({:.3}, {:.3}, {:.3}) m, written to {}",
            plan.file.display(),
            s.samples,
            s.path_length_m,
            x,
            y,
            z,
            plan.out_name()
        );
        Ok(())
    }
}

/// Peak resident memory of this process \[bytes\] (Linux: VmHWM of /proc/self/status).
pub fn peak_rss_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = text.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}
