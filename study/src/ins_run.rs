//! `footmark ins` as a library pipeline: one IMU file (or standard input) through the INS
//! an [`InsSpec`] names, its trajectory written atomically (or to standard output), and
//! the run's summary ([`InsRunSummary`]).
//!
//! Paths ([`Mode`]): a CSV is streamed in constant memory (`footmark_ins::stream::run_csv`:
//! read, detect, filter and write in blocks, outputs byte-identical to the batch path);
//! [`Mode::Live`] reads samples line by line (standard input with `-`) and writes each
//! state as soon as it is known; a `.mat` file, given flags, a smoother, the pyshoe preset
//! or a window in seconds take the batch path (the whole recording in memory).
//!
//! ```no_run
//! use footmark_study::ins_run::{InsRun, Mode, RunLog};
//! struct Stderr;
//! impl RunLog for Stderr {
//!     fn warn(&mut self, msg: String) { eprintln!("warning: {msg}") }
//!     fn note(&mut self, msg: String) { eprintln!("{msg}") }
//! }
//! let run = InsRun::plan(
//!     "walk.csv".into(), Some("traj.csv".into()), Default::default(), Default::default(),
//!     Default::default(), Mode::Blocks,
//! ).unwrap();
//! let summary = run.run(&mut Stderr).unwrap();
//! println!("{} samples, path {:.2} m", summary.samples, summary.path_length_m);
//! ```

use crate::adaptive::{adaptive_params, adaptive_threshold};
use crate::summaries::{
    AdaptiveSummary, AutoGamma, InsLag, InsPhases, InsRunSummary, SmootherReason,
    ZeroVelocitySummary,
};
use footmark_classify::Model;
use footmark_core::imu::Strictness;
use footmark_core::{ImuLog, NavState};
use footmark_ins::adaptive::{
    auto_rate_hz, AdaptiveThreshold, AutoThreshold, ZvShare, AUTO_RATE_PERIODS,
};
use footmark_ins::detect::{decide, Detector, Threshold, Window};
use footmark_ins::ekf::{self, EkfConfig};
use footmark_ins::learned::ZvModel;
use footmark_ins::spec::{AdaptiveSpec, InsSpec, LearnedSpec, ThresholdSpec};
use footmark_ins::stream::live::LiveRun;
use footmark_ins::stream::{self, InsStream, InsSummary, StreamThreshold, ZvSource};
use footmark_io::{CsvOptions, ReadError, StateBlock, TrajectoryFormat, TrajectoryLines};
use nalgebra::Vector3;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Where a run's messages go: warnings (also kept for the JSON object by the caller) and
/// notes (the live path's lag lines).
pub trait RunLog {
    /// A warning about the input (plausibility, an implausible zero-velocity share).
    fn warn(&mut self, msg: String);
    /// A progress note.
    fn note(&mut self, msg: String);
}

/// Why a run failed. Every message names the file (or `<stdin>`), then the cause.
#[derive(Debug, thiserror::Error)]
pub enum InsRunError {
    /// Reading the input (names the file and the place).
    #[error(transparent)]
    Read(#[from] ReadError),
    /// The run cannot be done as asked (`--stream` with a whole-file option, stdin
    /// without `--stream`, a threshold `footmark ins` cannot resolve), or a detector
    /// failure on the data, as it is.
    #[error("{0}")]
    Plan(String),
    /// The detector's options.
    #[error("detector options: {0}")]
    Detector(String),
    /// The EKF's options.
    #[error("EKF options: {0}")]
    EkfOptions(String),
    /// The filter failed on the input.
    #[error("EKF on {what}: {msg}")]
    Ekf {
        /// The input.
        what: String,
        /// The cause.
        msg: String,
    },
    /// The classifier failed on the input.
    #[error("classifying {what} with {}: {msg}", model.display())]
    Classifying {
        /// The input.
        what: String,
        /// The model file.
        model: PathBuf,
        /// The cause.
        msg: String,
    },
    /// Another failure about the input (the automatic threshold, flags that do not fit).
    #[error("{what}: {msg}")]
    Input {
        /// The input.
        what: String,
        /// The cause.
        msg: String,
    },
    /// A library pipeline's error (the classifier model, the adaptive schedule).
    #[error(transparent)]
    Study(#[from] crate::StudyError),
    /// Writing the trajectory.
    #[error("writing {}: {msg}", path.display())]
    Write {
        /// The output file.
        path: PathBuf,
        /// The cause.
        msg: String,
    },
    /// Writing to standard output.
    #[error("{0}")]
    Io(#[from] std::io::Error),
}

/// An error with its causes, `a: b: c` (as the command line prints them).
fn chain(e: &dyn std::error::Error) -> String {
    let mut s = e.to_string();
    let mut src = e.source();
    while let Some(c) = src {
        s.push_str(": ");
        s.push_str(&c.to_string());
        src = c.source();
    }
    s
}

/// Where the zero-velocity flags come from, resolved (the classifier loaded).
pub enum ZvPlan {
    /// A `zv` column of a CSV file.
    File(PathBuf),
    /// A detector (its window checked against the recording's length when it is known)
    /// and a fixed threshold.
    Fixed {
        /// The detector.
        detector: Detector,
        /// Its threshold (units of its statistic).
        gamma: f64,
    },
    /// A detector and the automatic threshold chosen from the recording's own statistic
    /// (the default; streamed with a lag of half its window, batch and streamed equal).
    Auto {
        /// The detector.
        detector: Detector,
        /// The automatic threshold's parameters.
        params: AutoThreshold,
    },
    /// The learned detector (batch only here; [`footmark_ins::learned::ZvStream`] streams
    /// it in the library).
    Learned {
        /// How it was asked for (model file or the shipped one, probability).
        spec: LearnedSpec,
        /// The model.
        model: Box<ZvModel>,
    },
    /// A detector and the adaptive threshold of a classifier.
    Adaptive {
        /// The detector.
        detector: Detector,
        /// The model file.
        model_path: PathBuf,
        /// The model.
        model: Box<Model>,
        /// Its gammas and filter.
        params: AdaptiveThreshold,
    },
}

impl ZvPlan {
    /// The flags' source of `spec` for one recording (the classifier model loaded).
    pub fn of(spec: &InsSpec) -> Result<Self, InsRunError> {
        let detector = spec.detector;
        Ok(match &spec.threshold {
            ThresholdSpec::Flags(p) => ZvPlan::File(p.clone()),
            ThresholdSpec::Learned(l) => ZvPlan::Learned {
                spec: l.clone(),
                model: Box::new(l.model().map_err(|e| InsRunError::Plan(chain(&e)))?),
            },
            ThresholdSpec::Fixed(gamma) => ZvPlan::Fixed {
                detector,
                gamma: *gamma,
            },
            ThresholdSpec::Auto(params) => ZvPlan::Auto {
                detector,
                params: *params,
            },
            ThresholdSpec::Adaptive(AdaptiveSpec {
                model: Some(m),
                gamma_walk: Some(gw),
                gamma_run: Some(gr),
            }) => {
                let model = Model::load(m).map_err(crate::StudyError::from)?;
                let params = adaptive_params(&model, *gw, *gr);
                ZvPlan::Adaptive {
                    detector,
                    model_path: m.clone(),
                    model: Box::new(model),
                    params,
                }
            }
            other => {
                return Err(InsRunError::Plan(format!(
                    "INS specification: threshold {} needs a campaign or a pyshoe trial folder (`footmark bench`, `footmark vicon-eval`); `footmark ins` takes a number, auto, {{adaptive = {{model, gamma_walk, gamma_run}}}} or {{flags = FILE}}",
                    serde_json::to_string(other).unwrap_or_default()
                )))
            }
        })
    }

    /// The detector (none with given flags).
    fn detector(&self) -> Option<&Detector> {
        match self {
            ZvPlan::File(_) | ZvPlan::Learned { .. } => None,
            ZvPlan::Fixed { detector, .. }
            | ZvPlan::Auto { detector, .. }
            | ZvPlan::Adaptive { detector, .. } => Some(detector),
        }
    }
}

/// How the run goes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    /// The whole recording in memory (`.mat`, given flags, `--in-memory`).
    Batch,
    /// A CSV streamed in blocks in constant memory (the default for CSV files; the batch
    /// path when the run needs the whole recording).
    Blocks,
    /// Line by line with each state written as soon as it is known (`--stream`).
    Live {
        /// Flush the output every this many states.
        flush_every: usize,
    },
}

/// Everything a run needs, in one place.
pub struct InsRun {
    /// The IMU file (`-`: standard input, live mode only).
    pub file: PathBuf,
    /// The trajectory file; `None`: standard output.
    pub out: Option<PathBuf>,
    /// The specification the run follows (recorded in the summary).
    pub spec: InsSpec,
    /// The filter's configuration (the specification's, validated).
    pub ekf: EkfConfig,
    /// The flags' source.
    pub zv: ZvPlan,
    /// How the run goes.
    pub mode: Mode,
    /// How the input is read.
    pub csv: CsvOptions,
    /// Which plausibility warnings are errors.
    pub strictness: Strictness,
    /// A bag's time origin \[s since 1970\]: an MCAP trajectory is stamped on its clock.
    pub time_origin_s: Option<i64>,
    /// Why `spec.smoother` is what it is (recorded in the summary).
    pub smoother_reason: SmootherReason,
}

impl InsRun {
    /// The run of `spec` on `file`, writing `out` (None: standard output), in `mode`
    /// ([`Mode::Blocks`] becomes [`Mode::Batch`] when the run needs the whole recording).
    pub fn plan(
        file: PathBuf,
        out: Option<PathBuf>,
        spec: InsSpec,
        csv: CsvOptions,
        strictness: Strictness,
        mode: Mode,
    ) -> Result<Self, InsRunError> {
        let ekf = spec
            .ekf_config()
            .map_err(|e| InsRunError::EkfOptions(chain(&e)))?;
        let zv = ZvPlan::of(&spec)?;
        let stdin = file.as_os_str() == "-";
        if stdin && !matches!(mode, Mode::Live { .. }) {
            return Err(InsRunError::Plan(
                "reading standard input (`-`) needs --stream".into(),
            ));
        }
        let time_origin_s = footmark_io::imu_time_origin(&file, &csv);
        let mut run = Self {
            time_origin_s,
            file,
            out,
            spec,
            ekf,
            zv,
            mode,
            csv,
            strictness,
            smoother_reason: SmootherReason::Specified,
        };
        if run.mode == Mode::Blocks && run.batch_reason().is_some() {
            run.mode = Mode::Batch;
        }
        if matches!(run.mode, Mode::Live { .. }) {
            if let Some(why) = run.batch_reason() {
                return Err(InsRunError::Plan(format!(
                    "--stream cannot be used with {why}"
                )));
            }
        }
        Ok(run)
    }

    /// `footmark ins`'s offline default, for a run whose specification names no smoother:
    /// the RTS smoother when the whole recording is read ([`Mode::Batch`]: a `.mat` file,
    /// given flags, `--in-memory`, ...), the forward filter when the input is streamed (a CSV
    /// in blocks, or live) or when `causal` (the real-time path) is asked for. The choice
    /// and its reason are recorded in the summary (`smoother`, `smoother_reason`, `spec`).
    pub fn with_default_smoother(mut self, causal: bool) -> Self {
        (self.spec.smoother, self.smoother_reason) = if causal {
            (ekf::Smoother::None, SmootherReason::CausalRequested)
        } else if self.mode == Mode::Batch {
            (ekf::Smoother::Rts, SmootherReason::WholeRecording)
        } else {
            (ekf::Smoother::None, SmootherReason::StreamedInput)
        };
        self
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
        } else if matches!(self.zv, ZvPlan::Learned { .. }) {
            Some("the learned detector (streamed by the library's ZvStream, not yet by `footmark ins`)")
        } else if self.spec.smoother != ekf::Smoother::None {
            Some("--smoother (a backward pass over the whole recording)")
        } else if self.ekf.dt == ekf::DtSource::NominalRate {
            Some("the pyshoe preset (its step is 1 / the whole file's nominal rate)")
        } else if (self.zv.detector()).is_some_and(|d| matches!(d.window, Window::Seconds { .. })) {
            Some("--window-s (samples per window from the whole file's rate)")
        } else {
            None
        }
    }

    /// The output's name (`-`: standard output).
    pub fn out_name(&self) -> String {
        self.out
            .as_ref()
            .map_or("-".to_string(), |p| p.display().to_string())
    }

    /// The input's name in messages.
    fn what(&self) -> String {
        if self.file.as_os_str() == "-" {
            "<stdin>".to_string()
        } else {
            self.file.display().to_string()
        }
    }

    /// Runs it: reads, detects, filters, writes; the summary of what it did.
    pub fn run(&self, log: &mut dyn RunLog) -> Result<InsRunSummary, InsRunError> {
        let start = Instant::now();
        let outcome = match self.mode {
            Mode::Batch => self.run_batch(log, start)?,
            Mode::Blocks => match self.run_blocks(log) {
                // lines ending in CR alone, or a vendor's export: the file is read whole
                Err(InsRunError::Read(
                    ReadError::BareCr { .. } | ReadError::VendorLayout { .. },
                )) => self.run_batch(log, start)?,
                r => r?,
            },
            Mode::Live { flush_every } => self.run_live(log, flush_every)?,
        };
        Ok(self.summary(&outcome, start.elapsed().as_secs_f64()))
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
            // never streamed: batch_reason sends the learned detector to the batch path
            ZvPlan::File(_) | ZvPlan::Learned { .. } => ZvSource::Given,
        }
    }

    /// The `zero_velocity` object of the summary.
    fn zv_summary(&self) -> ZeroVelocitySummary {
        match &self.zv {
            ZvPlan::File(p) => ZeroVelocitySummary::File {
                file: p.display().to_string(),
            },
            ZvPlan::Learned { spec, model } => ZeroVelocitySummary::Learned {
                model: spec.model.as_ref().map_or_else(
                    || "shipped (data/zv-lstm.json)".to_string(),
                    |p| p.display().to_string(),
                ),
                probability: model.probability,
                lag_samples: model.lag_samples,
                rate_hz: model.rate_hz,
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

    /// The per-sample threshold for `log`, whose detector statistic is `statistic`
    /// (batch path).
    fn threshold(&self, log: &ImuLog, statistic: &[f64]) -> Result<Threshold, InsRunError> {
        let what = self.what();
        match &self.zv {
            ZvPlan::Fixed { gamma, .. } => Ok(Threshold::Fixed(*gamma)),
            ZvPlan::Auto { params, .. } => Ok(Threshold::PerSample(
                params
                    .thresholds(statistic, auto_rate_hz(log.t()))
                    .map_err(|e| InsRunError::Input {
                        what,
                        msg: chain(&e),
                    })?,
            )),
            ZvPlan::Adaptive {
                model_path, params, ..
            } => Ok(adaptive_threshold(
                model_path,
                log,
                params.gamma_walk,
                params.gamma_run,
                &what,
            )?),
            ZvPlan::File(_) => Err(InsRunError::Plan("no detector with --zv".into())),
            ZvPlan::Learned { .. } => Err(InsRunError::Plan(
                "no threshold with the learned detector".into(),
            )),
        }
    }

    /// The zero-velocity flags of `log` (batch path): read from the flags file, or
    /// detected, with the detected share (a warning when it is implausible).
    fn batch_flags(
        &self,
        log: &ImuLog,
        msgs: &mut dyn RunLog,
    ) -> Result<(Vec<bool>, Option<ZvShare>), InsRunError> {
        match &self.zv {
            ZvPlan::File(p) => {
                let zv = footmark_io::read_zv_flags(p)?;
                if zv.len() != log.len() {
                    return Err(InsRunError::Input {
                        what: p.display().to_string(),
                        msg: format!(
                            "{} zero-velocity flags for {} IMU samples",
                            zv.len(),
                            log.len()
                        ),
                    });
                }
                Ok((zv, None))
            }
            ZvPlan::Learned { .. } => Ok((self.detect(log)?.1, None)),
            _ => {
                let (stat, zv) = self.detect(log)?;
                let share = ZvShare::measure(&stat, &zv, log.rate_hz());
                if let Some(w) = share.warning() {
                    msgs.warn(format!("{}: {w}", self.file.display()));
                }
                Ok((zv, Some(share)))
            }
        }
    }

    /// The detector statistic and zero-velocity flags of `log` (a detector runs: not with
    /// given flags).
    /// With the learned detector, the "statistic" is its probability of zero velocity.
    pub fn detect(&self, log: &ImuLog) -> Result<(Vec<f64>, Vec<bool>), InsRunError> {
        if let ZvPlan::Learned { model, .. } = &self.zv {
            let p = model.probabilities(log).map_err(|e| InsRunError::Input {
                what: self.what(),
                msg: chain(&e),
            })?;
            let zv = p.iter().map(|p| *p as f64 > model.probability).collect();
            return Ok((p.iter().map(|p| *p as f64).collect(), zv));
        }
        let Some(detector) = self.zv.detector() else {
            return Err(InsRunError::Plan("no detector with --zv".into()));
        };
        detector
            .validate(log.len())
            .map_err(|e| InsRunError::Detector(chain(&e)))?;
        let stat = detector
            .statistic(log)
            .map_err(|e| InsRunError::Plan(chain(&e)))?;
        let gamma = self.threshold(log, &stat)?;
        let zv = decide(&stat, &gamma).map_err(|e| InsRunError::Plan(chain(&e)))?;
        Ok((stat, zv))
    }

    /// Writes the trajectory to `out` (atomically) or standard output while `produce`
    /// computes it in blocks.
    fn write_blocks<T>(
        &self,
        produce: impl FnOnce(
            &mut dyn FnMut(StateBlock) -> std::io::Result<()>,
        ) -> Result<T, InsRunError>,
    ) -> Result<T, InsRunError> {
        match &self.out {
            Some(p) => {
                Ok(footmark_io::write_trajectory_blocks_at(p, self.time_origin_s, produce)?.0)
            }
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

    /// The filter (or smoother) over `log` with the flags `zv`, its states written as
    /// they are finished (the EKF runs on this thread while a second one formats and
    /// writes).
    fn batch_filter(&self, log: &ImuLog, zv: &[bool]) -> Result<InsSummary, InsRunError> {
        let mut summary = InsSummary {
            samples: log.len(),
            zero_velocity_samples: zv.iter().filter(|&&z| z).count(),
            ..InsSummary::default()
        };
        let mut prev: Option<Vector3<f64>> = None;
        let t = log.t();
        let mut done = 0;
        let what = self.what();
        self.write_blocks(|sink| {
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
                sink(b).map_err(BatchError::Write)
            };
            ekf::smoother::run_chunked_with(log, zv, &self.ekf, self.spec.smoother, 1 << 16, f)
                .map_err(|e| InsRunError::Ekf {
                    what: what.clone(),
                    msg: match e {
                        BatchError::Ins(e) => chain(&e),
                        BatchError::Write(e) => chain(&e),
                    },
                })
        })?;
        let last = prev.unwrap_or_default();
        summary.final_position_m = [last.x, last.y, last.z];
        Ok(summary)
    }

    fn read(&self, msgs: &mut dyn RunLog) -> Result<ImuLog, ReadError> {
        let (log, findings) =
            footmark_io::read_imu_checked(&self.file, &self.csv, self.strictness)?;
        warn_findings(msgs, &self.file, &findings);
        Ok(log)
    }

    fn run_batch(&self, msgs: &mut dyn RunLog, start: Instant) -> Result<Outcome, InsRunError> {
        let log = self.read(msgs)?;
        let t_read = start.elapsed().as_secs_f64();
        let (zv, zv_share) = self.batch_flags(&log, msgs)?;
        let t_zv = start.elapsed().as_secs_f64();
        let summary = self.batch_filter(&log, &zv)?;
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

    fn run_blocks(&self, msgs: &mut dyn RunLog) -> Result<Outcome, InsRunError> {
        let opts = stream::CsvRun {
            csv: self.csv.clone(),
            strict: self.strictness.all,
            strict_units: self.strictness.units,
            ..stream::CsvRun::default()
        };
        let what = self.what();
        let s = self.write_blocks(|sink| {
            stream::run_csv(&self.file, &opts, self.ekf, self.zv_source(), sink)
                .map_err(|e| self.stream_error(e, &what))
        })?;
        warn_findings(msgs, &self.file, &s.warnings);
        // the share while moving needs the whole statistic: streamed, the overall share only
        let share = ZvShare {
            overall: s.ins.zero_velocity_samples as f64 / s.ins.samples.max(1) as f64,
            while_moving: None,
            moving_samples: 0,
        };
        if let Some(w) = share.warning() {
            msgs.warn(format!("{what}: {w}"));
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

    /// A library error of the streamed paths with the run's context.
    fn stream_error(&self, e: stream::StreamError, what: &str) -> InsRunError {
        use stream::StreamError as E;
        match (e, &self.zv) {
            // the reader's errors name the file themselves, as on the batch path
            (E::Read(e), _) => InsRunError::Read(e),
            (E::Model(e), ZvPlan::Adaptive { model_path, .. }) => InsRunError::Classifying {
                what: what.to_string(),
                model: model_path.clone(),
                msg: chain(&e),
            },
            (E::Detect(e), _) => InsRunError::Detector(chain(&e)),
            (E::Ins(e), _) => InsRunError::Ekf {
                what: what.to_string(),
                msg: chain(&e),
            },
            (E::Write(e), _) => InsRunError::Io(e),
            (e, _) => InsRunError::Input {
                what: what.to_string(),
                msg: chain(&e),
            },
        }
    }

    /// The states of the live run of `go` written to `out` (atomically) or standard
    /// output, flushed every `flush_every` states.
    fn write_live(
        &self,
        flush_every: usize,
        go: &mut dyn FnMut(&mut StateSink<'_>) -> Result<LiveRun, InsRunError>,
    ) -> Result<LiveRun, InsRunError> {
        let format =
            (self.out.as_deref()).map_or(TrajectoryFormat::Csv, TrajectoryFormat::from_path);
        let Some(p) = &self.out else {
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
            let failed = r.as_ref().err().map(|e| std::io::Error::other(chain(e)));
            result = Some(r);
            failed.map_or(Ok(()), Err)
        })
        .or_else(|e| match &result {
            Some(Err(_)) => Ok(()),
            _ => Err(e),
        })
        .map_err(|e| InsRunError::Write {
            path: p.clone(),
            msg: chain(&e),
        })?;
        match result {
            Some(r) => r,
            None => Err(InsRunError::Write {
                path: p.clone(),
                msg: "nothing was written".into(),
            }),
        }
    }

    fn run_live(&self, msgs: &mut dyn RunLog, flush_every: usize) -> Result<Outcome, InsRunError> {
        let stdin = self.file.as_os_str() == "-";
        let what = self.what();
        if let Some(kind) = (!stdin)
            .then(|| footmark_io::bag_kind(&self.file))
            .flatten()
        {
            // a bag folder or file: not text lines
            return Err(InsRunError::Input {
                what,
                msg: format!(
                    "a {} is not CSV text: it is not read line by line (--stream); given as a file without --stream, it is streamed in blocks",
                    kind.name()
                ),
            });
        }
        let reader: Box<dyn std::io::Read + Send> = if stdin {
            Box::new(std::io::stdin())
        } else {
            Box::new(
                std::fs::File::open(&self.file).map_err(|e| InsRunError::Input {
                    what: format!("reading IMU file {what}"),
                    msg: chain(&e),
                })?,
            )
        };
        let name = PathBuf::from(&what);
        let mut csv = footmark_io::CsvStream::from_reader(&name, reader, &self.csv)
            .map_err(|e| self.stream_error(e.into(), &what))?;
        let mut ins = InsStream::new(self.ekf, self.zv_source(), &what)
            .map_err(|e| self.stream_error(e, &what))?;
        let lag = ins.nominal_lag_samples();
        let lag_words = match self.zv {
            ZvPlan::Auto { .. } => format!("{lag} + (w - 1 - w/2)"),
            _ => lag.to_string(),
        };
        msgs.note(format!(
            "{what}: streaming; each state comes out {lag_words} samples after its sample ({}), the first after the alignment",
            self.lag_parts()
        ));
        let model = match &self.zv {
            ZvPlan::Adaptive { model, .. } => Some(model.as_ref()),
            _ => None,
        };
        let run = self.write_live(flush_every, &mut |sink| {
            stream::live::run_live(&mut csv, &mut ins, model, &what, self.strictness, sink).map_err(
                |e| match e {
                    stream::StreamError::Write(e) => InsRunError::Io(e),
                    e => self.stream_error(e, &what),
                },
            )
        })?;
        warn_findings(msgs, &name, &run.warnings);
        let (summary, rate) = (run.summary, run.periods.rate_hz());
        msgs.note(format!(
            "{what}: lag of the states behind the input: at most {} samples ({:.3} s), mean {:.1} samples ({:.3} s at {:.1} Hz); {} of {} states came out before the input ended",
            summary.lag_max_samples,
            summary.lag_max_s,
            summary.lag_mean_samples,
            summary.lag_mean_samples / rate,
            rate,
            summary.live_states,
            summary.samples
        ));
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
    fn lag_parts(&self) -> String {
        let det = |d: &Detector| match d.window {
            Window::Samples(w) => format!("detector window W - 1 = {}", w - 1),
            Window::Seconds { seconds } => {
                format!("detector window W - 1 ({seconds} s at the rate)")
            }
        };
        match &self.zv {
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
            ZvPlan::Learned { model, .. } => format!(
                "learned detector: SHOE window W - 1 = 4 and the net's look-ahead {}",
                model.lag_samples
            ),
        }
    }

    /// The summary of a run that took `elapsed` seconds.
    fn summary(&self, o: &Outcome, elapsed: f64) -> InsRunSummary {
        let s = &o.summary;
        let rate = o.rate_hz;
        InsRunSummary {
            format: InsRunSummary::format(),
            version: InsRunSummary::version(),
            file: self.file.display().to_string(),
            out: self.out_name(),
            mode: o.mode.into(),
            time_origin_s: self.time_origin_s,
            samples: s.samples,
            zero_velocity: self.zv_summary(),
            spec: Some(self.spec.clone()),
            zero_velocity_fraction: s.zero_velocity_samples as f64 / s.samples.max(1) as f64,
            ekf: self.ekf,
            smoother: self.spec.smoother,
            smoother_reason: self.smoother_reason,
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
}

/// The filter's or the writer's failure on the batch path.
enum BatchError {
    Ins(ekf::InsError),
    Write(std::io::Error),
}

impl From<ekf::InsError> for BatchError {
    fn from(e: ekf::InsError) -> Self {
        BatchError::Ins(e)
    }
}

/// What a run did, for the summary.
struct Outcome {
    summary: InsSummary,
    mode: &'static str,
    /// The zero-velocity share (batch path with a detector).
    zv_share: Option<ZvShare>,
    rate_hz: f64,
    nominal_lag_samples: Option<usize>,
    phases: Option<InsPhases>,
}

/// Where finished states go.
type StateSink<'a> = dyn FnMut(&StateBlock) -> std::io::Result<()> + 'a;

fn push_states<W: Write>(w: &mut TrajectoryLines<W>, b: &StateBlock) -> std::io::Result<()> {
    for (t, s) in b.t.iter().zip(&b.states) {
        w.push(*t, s)?;
    }
    Ok(())
}

/// The plausibility findings of the file at `path`, as warnings.
pub fn warn_findings(msgs: &mut dyn RunLog, path: &Path, findings: &[footmark_core::imu::Finding]) {
    for f in findings {
        msgs.warn(footmark_io::finding_text(path, f));
    }
}

/// Peak resident memory of this process \[bytes\] (Linux: VmHWM of /proc/self/status).
pub fn peak_rss_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = text.lines().find(|l| l.starts_with("VmHWM:"))?;
    let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb * 1024)
}
