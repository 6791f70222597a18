//! `footmark ins`: the zero-velocity-aided INS on one IMU file.
//!
//! A shell: the flags ([`Args`]) become one INS specification ([`spec_from_args`]) and one
//! library run ([`footmark_study::ins_run::InsRun`]: batch, streamed or live), whose summary
//! is printed. A new INS option adds a flag and a field of `footmark_ins::spec::InsSpec`.

use super::common::{print_json, ImuInput};
use super::detect::DetectorArgs;
use footmark_ins::ekf::{self, EkfPreset};
use footmark_ins::spec::{
    AdaptiveSpec, EkfSpec, InsSpec, LearnedSpec, ThresholdSpec, DEFAULT_BIASES,
};
use footmark_study::ins_run::{InsRun, Mode, RunLog};
use std::path::{Path, PathBuf};

/// EKF options shared by `ins` and `vicon-eval`.
#[derive(clap::Args, Debug, Clone)]
pub struct EkfArgs {
    /// EKF preset: footmark (tuned), paper (equation 2) or pyshoe (pyshoe's code)
    /// (default: footmark, or the --spec file's)
    #[arg(long, value_enum)]
    pub ekf: Option<EkfPreset>,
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
    /// the whole recording in memory, checked up front) (default: the --spec file's; else,
    /// for `ins`, rts when the whole recording is read and none when it is streamed or with
    /// --causal; for `vicon-eval`, none)
    #[arg(long, value_enum)]
    pub smoother: Option<SmootherArg>,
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
    /// The EKF of the specification: `base` with the flags that were given (a preset flag
    /// replaces `base` and its overrides).
    pub fn spec(&self, base: EkfSpec) -> EkfSpec {
        let mut e = match self.ekf {
            Some(p) => EkfSpec::preset(p),
            None => base,
        };
        e.sigma_acc = self.sigma_acc.or(e.sigma_acc);
        e.sigma_gyro = self.sigma_gyro.or(e.sigma_gyro);
        e.sigma_zupt = self.sigma_zupt.or(e.sigma_zupt);
        e.gyro_lag = self.gyro_lag.or(e.gyro_lag);
        if self.biases {
            e.biases = Some(DEFAULT_BIASES);
        }
        if let Some(sigma) = self.zaru_sigma {
            e.zaru = Some(ekf::ZaruConfig { sigma });
        }
        if let Some(sigma) = self.level_sigma {
            e.level = Some(ekf::LevelConfig { sigma });
        }
        e
    }

    /// The smoother: the flag's, else `base`.
    pub fn smoother(&self, base: ekf::Smoother) -> ekf::Smoother {
        match self.smoother {
            None => base,
            Some(SmootherArg::None) => ekf::Smoother::None,
            Some(SmootherArg::Rts) => ekf::Smoother::Rts,
        }
    }
}

/// Reads an INS specification (JSON: the `spec` object of a result, or a file of its own).
pub fn read_spec(path: &Path) -> anyhow::Result<InsSpec> {
    serde_json::from_value(read_spec_json(path)?)
        .map_err(|e| anyhow::anyhow!("{}: INS specification: {e}", path.display()))
}

/// The JSON of the specification in `path` (the `spec` object of a result, or the file).
fn read_spec_json(path: &Path) -> anyhow::Result<serde_json::Value> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| anyhow::anyhow!("{}: cannot read: {e}", path.display()))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
    // a result file that records its specification, or the specification itself
    Ok(match v.get("spec") {
        Some(s) if v.get("format").is_some() => s.clone(),
        _ => v,
    })
}

#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  footmark ins ../shared/data/pyshoe-vicon/2017-11-22-11-22-03.mat --detector shoe --gamma 1e7 --out traj.csv --json\n  footmark ins walk.mat --out smoothed.csv            # read whole: RTS-smoothed\n  footmark ins walk.mat --causal --out filtered.csv   # the real-time (forward) filter\n  footmark detect walk.mat --gamma 1e7 --out zv.csv && footmark ins walk.mat --zv zv.csv --out traj.tum\n  sensor-driver | footmark ins - --stream --rate 200 > states.csv"
)]
pub struct Args {
    /// IMU file: pyshoe .mat, or CSV with a header (t, ax, ay, az, gx, gy, gz[, px, py, pz]);
    /// `-` reads CSV from standard input (with --stream)
    pub file: PathBuf,
    #[command(flatten)]
    pub input: ImuInput,
    /// The INS specification to run (JSON, footmark_ins::spec::InsSpec: the `spec` object
    /// of an earlier run's `--json` output or of a campaign's results.json variant); the
    /// other INS flags override its fields. Default: footmark's default specification
    #[arg(long, value_name = "FILE")]
    pub spec: Option<PathBuf>,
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
    /// The learned zero-velocity detector (an LSTM, `footmark train-zv`) instead of a
    /// detector and threshold: MODEL, or the model shipped with footmark (data/zv-lstm.json) when none is given or `shipped`
    #[arg(long, value_name = "MODEL", num_args = 0..=1, default_missing_value = "shipped",
          conflicts_with_all = ["zv", "gamma", "adaptive"])]
    pub learned: Option<PathBuf>,
    #[command(flatten)]
    pub class_gammas: super::common::ClassGammas,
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
    /// The real-time path: the forward (causal) filter only, no smoother, even when the whole
    /// recording is read (by default a recording read whole is smoothed, --smoother rts)
    #[arg(long, conflicts_with = "smoother")]
    pub causal: bool,
    /// Print one JSON object on stdout
    #[arg(long)]
    pub json: bool,
}

/// Whether the flags or the `--spec` file name the smoother (else `footmark ins`'s offline
/// default applies: [`InsRun::with_default_smoother`]).
fn smoother_named(a: &Args) -> anyhow::Result<bool> {
    if a.ekf.smoother.is_some() {
        return Ok(true);
    }
    match &a.spec {
        Some(p) => Ok(read_spec_json(p)?.get("smoother").is_some()),
        None => Ok(false),
    }
}

/// The INS specification of the flags: the `--spec` file (or the default), with every
/// INS flag given on top. The one place where `ins`'s flags become a specification.
pub fn spec_from_args(a: &Args) -> anyhow::Result<InsSpec> {
    let base = match &a.spec {
        Some(p) => read_spec(p)?,
        None => InsSpec::default(),
    };
    // the window is checked against the recording's length when it is known
    let detector = a.det.build(base.detector, usize::MAX)?;
    let threshold = if let Some(p) = &a.zv {
        ThresholdSpec::Flags(p.clone())
    } else if let (Some(m), Some(gw), Some(gr)) = (
        &a.adaptive,
        a.class_gammas.gamma_walk,
        a.class_gammas.gamma_run,
    ) {
        ThresholdSpec::Adaptive(AdaptiveSpec {
            model: Some(m.clone()),
            gamma_walk: Some(gw),
            gamma_run: Some(gr),
        })
    } else if let Some(g) = a.gamma {
        ThresholdSpec::Fixed(g)
    } else if let Some(m) = &a.learned {
        ThresholdSpec::Learned(learned_spec(m))
    } else {
        base.threshold
    };
    Ok(InsSpec {
        detector,
        threshold,
        ekf: a.ekf.spec(base.ekf),
        smoother: match a.causal {
            true => ekf::Smoother::None,
            false => a.ekf.smoother(base.smoother),
        },
    })
}

/// `--learned [MODEL]`: the model file, or the shipped model for `shipped` (the value
/// of a bare `--learned`).
pub fn learned_spec(m: &Path) -> LearnedSpec {
    LearnedSpec {
        model: (m.as_os_str() != "shipped").then(|| m.to_path_buf()),
        probability: None,
    }
}

/// Where a run's warnings and notes go: stderr, and the warnings into the `--json` object.
pub struct Stderr;

impl RunLog for Stderr {
    fn warn(&mut self, msg: String) {
        crate::json_out::warn(msg);
    }
    fn note(&mut self, msg: String) {
        errln!("{msg}");
    }
}

/// The run the flags ask for (library terms).
pub fn plan(a: &Args) -> anyhow::Result<InsRun> {
    let mode = if a.stream {
        Mode::Live {
            flush_every: a.flush_every.max(1),
        }
    } else if a.in_memory {
        Mode::Batch
    } else {
        Mode::Blocks
    };
    let out = a.out.clone().filter(|p| p.as_os_str() != "-");
    let run = InsRun::plan(
        a.file.clone(),
        out,
        spec_from_args(a)?,
        a.input.csv_options(),
        a.input.strictness(),
        mode,
    )?;
    // no smoother named: rts on a whole recording, the filter when streamed or --causal
    Ok(match a.causal || !smoother_named(a)? {
        true => run.with_default_smoother(a.causal),
        false => run,
    })
}

pub fn run(a: Args) -> anyhow::Result<()> {
    let run = plan(&a)?;
    let summary = run.run(&mut Stderr)?;
    if a.json {
        let v = serde_json::to_value(&summary)?;
        if run.out.is_none() {
            // the states are on stdout: keep it one CSV
            errln!("{}", serde_json::to_string(&v)?);
            Ok(())
        } else {
            print_json(&v)
        }
    } else {
        let [x, y, z] = summary.final_position_m;
        errln!(
            "{}: {} samples, path {:.2} m, end ({:.3}, {:.3}, {:.3}) m, written to {}",
            run.file.display(),
            summary.samples,
            summary.path_length_m,
            x,
            y,
            z,
            run.out_name()
        );
        Ok(())
    }
}
