//! The zero-velocity-aided INS in constant memory and in real time: samples in, states
//! out as soon as they are known, equal bit for bit to the batch path (the whole log read,
//! [`Detector::statistic`], [`decide`](crate::detect::decide), [`crate::ekf::run`]).
//!
//! # Lag
//! A state waits for its zero-velocity flag, which waits for the detector's window (`W-1`
//! samples for sliding windows, up to `W-1` for blocks) and, with the adaptive threshold,
//! for the classifier's window and mean filter ([`adaptive`]), or, with the automatic
//! threshold (the default), for the statistic `w - 1 - w/2` samples ahead (half its
//! centred window of `w` samples: 100 at 200 Hz; [`auto`]); the first state also waits
//! for the alignment and, with the automatic threshold, for the rate that sizes its
//! window (the first [`crate::adaptive::AUTO_RATE_PERIODS`] + 1 samples) (the leading stance, up to 400 samples with footmark's preset, or the
//! first 20 with pyshoe's). [`InsStream::nominal_lag_samples`] is the steady-state figure;
//! [`InsSummary`] reports the lag measured on every output (samples between a state and the
//! newest input sample when it came out, and the time between them \[s\]).
//!
//! # Memory
//! Only the samples inside the lag are held, plus the detector's, classifier's and
//! automatic threshold's windows.
//! [`run_csv`] adds a reader thread (blocks of about 2 MiB of text, parsed on two
//! threads) and a writer thread (a
//! temporary file renamed into place at the end), so a recording of any length runs in a
//! few tens of MB.

pub mod adaptive;
pub mod auto;
pub mod live;
pub mod period;

pub use adaptive::StreamingSchedule;
pub use auto::AutoStream;
pub use period::PeriodStats;

use crate::adaptive::{AdaptiveThreshold, AutoThreshold, AutoThresholdError};
use crate::detect::{DetectError, Detector, StreamingDetector};
use crate::ekf::{initial_attitude, Alignment, DtSource, Ekf, EkfConfig, InsError};
use crate::NavState;
use footmark_classify::{Model, ModelError};
use footmark_io::{CsvOptions, CsvStream, ReadError, StateBlock};
use nalgebra::Vector3;
use std::collections::VecDeque;
use std::path::Path;

/// Where the per-sample zero-velocity threshold comes from.
#[derive(Debug, Clone)]
pub enum StreamThreshold<'m> {
    /// One `gamma` for every sample (units of the detector's statistic).
    Fixed(f64),
    /// The adaptive threshold: a motion classifier and its gammas (batch schedule of
    /// [`crate::adaptive::AdaptiveSchedule::compute`], reproduced exactly).
    Adaptive {
        /// The classifier.
        model: &'m Model,
        /// Its gammas and mean filter.
        params: AdaptiveThreshold,
    },
    /// The automatic threshold from the recording's own statistic (the batch
    /// [`AutoThreshold::thresholds`] at [`crate::adaptive::auto_rate_hz`] of the time
    /// stamps, reproduced exactly; see [`auto`]).
    Auto(AutoThreshold),
}

/// Where the zero-velocity flags come from.
#[derive(Debug, Clone)]
pub enum ZvSource<'m> {
    /// A detector and its threshold.
    Detect {
        /// The detector (window in samples).
        detector: Detector,
        /// Its threshold.
        threshold: StreamThreshold<'m>,
    },
    /// The caller gives one flag per sample with [`InsStream::push`] (`true` = zero velocity).
    Given,
}

/// Why the streamed INS stopped.
#[derive(Debug, thiserror::Error)]
pub enum StreamError {
    /// Reading the input failed.
    #[error(transparent)]
    Read(#[from] ReadError),
    /// The detector failed.
    #[error("detector: {0}")]
    Detect(#[from] DetectError),
    /// The classifier failed.
    #[error("classifier: {0}")]
    Model(#[from] ModelError),
    /// The automatic threshold failed.
    #[error(transparent)]
    Auto(#[from] AutoThresholdError),
    /// The filter failed.
    #[error("EKF: {0}")]
    Ins(#[from] InsError),
    /// [`ZvSource::Given`] without a flag for a sample.
    #[error("sample {index}: no zero-velocity flag given")]
    MissingZv {
        /// The sample index.
        index: usize,
    },
    /// The EKF takes its step from the whole file's nominal rate ([`DtSource::NominalRate`],
    /// the pyshoe preset), which a stream does not know in advance.
    #[error("the EKF's step from the file's nominal rate (the pyshoe preset) needs the whole recording: it cannot be streamed")]
    NeedsWholeRecording,
    /// Writing the output failed.
    #[error("{0}")]
    Write(#[from] std::io::Error),
}

/// What a streamed run did (units: samples, s, m).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct InsSummary {
    /// Samples read (= states written).
    pub samples: usize,
    /// Samples flagged as zero velocity.
    pub zero_velocity_samples: usize,
    /// Sum of the distances between consecutive positions \[m\].
    pub path_length_m: f64,
    /// Last position \[m\], navigation frame z-up.
    pub final_position_m: [f64; 3],
    /// Largest lag of a state behind the newest input when it came out \[samples\].
    pub lag_max_samples: usize,
    /// Mean of that lag \[samples\].
    pub lag_mean_samples: f64,
    /// Largest lag in time (newest input time stamp minus the state's) \[s\].
    pub lag_max_s: f64,
    /// The same lag for the states output before the end of the input only (the ones a
    /// live user sees while the sensor runs) \[samples\]; 0 when none was.
    pub lag_max_live_samples: usize,
    /// States output before the end of the input.
    pub live_states: usize,
}

enum Thr<'m> {
    Fixed(f64),
    Adaptive(Box<StreamingSchedule<'m>>),
    Auto(Box<AutoStream>),
    Given,
}

/// The streaming INS (see the module documentation).
pub struct InsStream<'m> {
    cfg: EkfConfig,
    det: Option<StreamingDetector>,
    thr: Thr<'m>,
    /// Samples from `base` on, not yet in the filter.
    t: VecDeque<f64>,
    a: VecDeque<Vector3<f64>>,
    w: VecDeque<Vector3<f64>>,
    base: usize,
    stats: VecDeque<f64>,
    gammas: VecDeque<f64>,
    /// Flags of samples `zv_base ..`.
    zv: VecDeque<bool>,
    zv_base: usize,
    zv_known: usize,
    ekf: Option<Ekf>,
    prev_t: f64,
    seen: usize,
    newest_t: f64,
    finished: bool,
    sum: InsSummary,
    lag_sum: f64,
    prev_p: Option<Vector3<f64>>,
    what: String,
}

impl<'m> InsStream<'m> {
    /// A stream with EKF `cfg` and zero-velocity flags from `zv`; `what` names the input
    /// in errors. Parameters are checked here.
    pub fn new(cfg: EkfConfig, zv: ZvSource<'m>, what: &str) -> Result<Self, StreamError> {
        cfg.validate()?;
        if cfg.dt == DtSource::NominalRate {
            return Err(StreamError::NeedsWholeRecording);
        }
        let (det, thr) = match zv {
            ZvSource::Detect {
                detector,
                threshold,
            } => {
                let thr = match threshold {
                    StreamThreshold::Fixed(g) => {
                        if g.is_nan() {
                            return Err(DetectError::ThresholdNan { index: 0 }.into());
                        }
                        Thr::Fixed(g)
                    }
                    StreamThreshold::Adaptive { model, params } => {
                        Thr::Adaptive(Box::new(StreamingSchedule::new(model, &params)?))
                    }
                    StreamThreshold::Auto(p) => Thr::Auto(Box::new(AutoStream::new(p)?)),
                };
                (Some(StreamingDetector::new(detector)?), thr)
            }
            ZvSource::Given => (None, Thr::Given),
        };
        Ok(Self {
            cfg,
            det,
            thr,
            t: VecDeque::new(),
            a: VecDeque::new(),
            w: VecDeque::new(),
            base: 0,
            stats: VecDeque::new(),
            gammas: VecDeque::new(),
            zv: VecDeque::new(),
            zv_base: 0,
            zv_known: 0,
            ekf: None,
            prev_t: 0.0,
            seen: 0,
            newest_t: 0.0,
            finished: false,
            sum: InsSummary::default(),
            lag_sum: 0.0,
            prev_p: None,
            what: what.to_string(),
        })
    }

    /// Steady-state lag of a state behind the input \[samples\]: the detector's window and
    /// the adaptive classifier's window and filter (the alignment delays the first state
    /// only); with the automatic threshold, the detector's window plus the threshold's
    /// `w - 1 - w/2` samples, that part counted once its rate is known (after
    /// [`crate::adaptive::AUTO_RATE_PERIODS`] + 1 samples, which the first states wait
    /// for).
    pub fn nominal_lag_samples(&self) -> usize {
        let d = self.det.as_ref().map_or(0, |d| d.lag_samples());
        match &self.thr {
            Thr::Adaptive(s) => d.max(s.lag_samples()),
            Thr::Auto(s) => d + s.lag_samples().unwrap_or(0),
            _ => d,
        }
    }

    /// Samples pushed so far.
    pub fn samples(&self) -> usize {
        self.seen
    }

    /// Samples held (pushed, not yet in a state): the memory in use grows with this only.
    pub fn pending(&self) -> usize {
        self.t.len()
    }

    /// Feeds the next sample: time \[s\] (after the previous one), specific force \[m/s^2\],
    /// angular rate \[rad/s\] (sensor frame), and its zero-velocity flag with
    /// [`ZvSource::Given`] (ignored otherwise). Appends the states that became known to
    /// `out` (in sample order, one per sample).
    pub fn push(
        &mut self,
        t: f64,
        a: Vector3<f64>,
        w: Vector3<f64>,
        zv: Option<bool>,
        out: &mut StateBlock,
    ) -> Result<(), StreamError> {
        let index = self.seen;
        self.seen += 1;
        self.newest_t = t;
        self.t.push_back(t);
        self.a.push_back(a);
        self.w.push_back(w);
        let before = self.stats.len();
        if let Some(d) = &mut self.det {
            d.push(a, w, &mut self.stats);
        }
        match &mut self.thr {
            Thr::Fixed(g) => self.gammas.push_back(*g),
            Thr::Adaptive(s) => s.push(a, w, &mut self.gammas)?,
            Thr::Auto(s) => {
                s.push_time(t, &mut self.gammas)?;
                for &x in self.stats.range(before..) {
                    s.push_statistic(x, &mut self.gammas);
                }
            }
            Thr::Given => {
                let z = zv.ok_or(StreamError::MissingZv { index })?;
                self.zv.push_back(z);
            }
        }
        self.decide();
        self.advance(out)
    }

    /// The end of the input: the states of the remaining samples. Fails when the input
    /// is too short for the detector or the classifier, as the batch path does.
    pub fn finish(&mut self, out: &mut StateBlock) -> Result<InsSummary, StreamError> {
        let before = self.stats.len();
        if let Some(d) = &mut self.det {
            d.finish(&mut self.stats)?;
        }
        match &mut self.thr {
            Thr::Adaptive(s) => s.finish(&self.what, &mut self.gammas)?,
            Thr::Auto(s) => {
                for &x in self.stats.range(before..) {
                    s.push_statistic(x, &mut self.gammas);
                }
                s.finish(&mut self.gammas)?;
            }
            _ => {}
        }
        self.decide();
        self.finished = true;
        self.advance(out)?;
        if !self.t.is_empty() {
            // every flag is known at the end: nothing can stay behind
            return Err(StreamError::MissingZv { index: self.base });
        }
        let mut s = self.sum.clone();
        s.lag_mean_samples = if s.samples > 0 {
            self.lag_sum / s.samples as f64
        } else {
            0.0
        };
        Ok(s)
    }

    /// Zero-velocity flags of the samples whose statistic and threshold are both known.
    fn decide(&mut self) {
        if !matches!(self.thr, Thr::Given) {
            while let (Some(&s), Some(&g)) = (self.stats.front(), self.gammas.front()) {
                self.stats.pop_front();
                self.gammas.pop_front();
                self.zv.push_back(s < g);
            }
        }
        let known = self.zv_base + self.zv.len();
        for k in self.zv_known..known {
            if self.zv[k - self.zv_base] {
                self.sum.zero_velocity_samples += 1;
            }
        }
        self.zv_known = known;
    }

    fn zv_at(&self, k: usize) -> Option<bool> {
        k.checked_sub(self.zv_base)
            .and_then(|i| self.zv.get(i))
            .copied()
    }

    /// The initial state once its samples are known (see [`crate::ekf::initial_state`]).
    fn try_align(&mut self) -> Option<NavState> {
        let known = self.zv_base + self.zv.len();
        let n = match self.cfg.alignment {
            Alignment::FirstSamples(n) => {
                if self.seen < n && !self.finished {
                    return None;
                }
                n
            }
            Alignment::LeadingStance(max) => {
                let lead = self.zv.iter().take(max).take_while(|&&z| z).count();
                let decided = lead < known.min(max) || known >= max || self.finished;
                if !decided {
                    return None;
                }
                lead
            }
        }
        .clamp(1, self.seen);
        let mean = self.a.iter().take(n).fold(Vector3::zeros(), |s, x| s + x) / n as f64;
        Some(NavState {
            q: initial_attitude(mean),
            ..NavState::default()
        })
    }

    fn emit(&mut self, k: usize, t: f64, s: NavState, out: &mut StateBlock) {
        if let Some(p) = self.prev_p {
            self.sum.path_length_m += (s.p - p).norm();
        }
        self.prev_p = Some(s.p);
        self.sum.final_position_m = [s.p.x, s.p.y, s.p.z];
        let lag = self.seen - 1 - k;
        self.sum.lag_max_samples = self.sum.lag_max_samples.max(lag);
        self.sum.lag_max_s = self.sum.lag_max_s.max(self.newest_t - t);
        if !self.finished {
            self.sum.lag_max_live_samples = self.sum.lag_max_live_samples.max(lag);
            self.sum.live_states += 1;
        }
        self.lag_sum += lag as f64;
        self.sum.samples += 1;
        out.t.push(t);
        out.states.push(s);
    }

    /// Runs the filter over the samples whose flags are known.
    fn advance(&mut self, out: &mut StateBlock) -> Result<(), StreamError> {
        if self.ekf.is_none() {
            if self.seen == 0 {
                return Ok(());
            }
            let Some(init) = self.try_align() else {
                return Ok(());
            };
            let mut ekf = Ekf::new(self.cfg, init);
            let (t0, a0, w0) = (self.t[0], self.a[0], self.w[0]);
            ekf.set_initial_sample(a0, w0);
            self.ekf = Some(ekf);
            self.emit(0, t0, init, out);
            self.prev_t = t0;
            self.pop_sample();
        }
        while !self.t.is_empty() {
            let k = self.base;
            let Some(z) = self.zv_at(k) else { break };
            let (t, a, w) = (self.t[0], self.a[0], self.w[0]);
            let dt = match self.cfg.dt {
                DtSource::Timestamps => t - self.prev_t,
                DtSource::Fixed(dt) => dt,
                // refused in `new`
                DtSource::NominalRate => return Err(StreamError::NeedsWholeRecording),
            };
            let Some(ekf) = self.ekf.as_mut() else { break };
            ekf.push(dt, a, w, z)?;
            let s = ekf.state();
            self.prev_t = t;
            self.pop_sample();
            self.emit(k, t, s, out);
        }
        // flags of samples already in the filter are no longer needed
        while self.zv_base < self.base && !self.zv.is_empty() {
            self.zv.pop_front();
            self.zv_base += 1;
        }
        Ok(())
    }

    fn pop_sample(&mut self) {
        self.t.pop_front();
        self.a.pop_front();
        self.w.pop_front();
        self.base += 1;
    }
}

/// States handed to the sink of [`run_csv`] at a time.
const BLOCK_STATES: usize = 16_384;

/// Options of [`run_csv`].
#[derive(Debug, Clone)]
pub struct CsvRun {
    /// Units and rate of the CSV.
    pub csv: CsvOptions,
    /// Bytes of text read per block (the memory in use is a few times this).
    pub block_bytes: usize,
    /// Plausibility warnings are errors ([`crate::ImuLog::plausibility`], checked block
    /// by block).
    pub strict: bool,
    /// The unit warnings are errors (`--strict-units`).
    pub strict_units: bool,
}

impl Default for CsvRun {
    fn default() -> Self {
        Self {
            csv: CsvOptions::default(),
            block_bytes: 2 << 20,
            strict: false,
            strict_units: false,
        }
    }
}

/// What [`run_csv`] returns besides the states.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CsvRunSummary {
    /// The streamed INS's summary.
    #[serde(flatten)]
    pub ins: InsSummary,
    /// Median sample rate of the file \[Hz\] (as [`crate::ImuLog::rate_hz`]).
    pub rate_hz: f64,
    /// Steady-state lag \[samples\] (see [`InsStream::nominal_lag_samples`]).
    pub nominal_lag_samples: usize,
    /// Plausibility warnings of the data (one per kind, the first found; sample indices
    /// in the whole file).
    #[serde(skip)]
    pub warnings: Vec<footmark_core::imu::Finding>,
}

/// [`crate::ImuLog::plausibility`] of one block (with the last sample of the block before
/// it, so that the interval between blocks is checked too): errors fail the run
/// ([`footmark_io::check_findings`]), warnings new in kind are added to `warnings`.
pub fn check_block(
    path: &Path,
    prev: Option<(f64, Vector3<f64>, Vector3<f64>)>,
    b: &footmark_io::SampleBlock,
    strict: impl Into<footmark_core::imu::Strictness>,
    warnings: &mut Vec<footmark_core::imu::Finding>,
) -> Result<(), StreamError> {
    let (mut t, mut a, mut w) = (Vec::new(), Vec::new(), Vec::new());
    let mut first = b.first_index;
    if let Some((t0, a0, w0)) = prev {
        t.push(t0);
        a.push(a0);
        w.push(w0);
        first -= 1;
    }
    t.extend_from_slice(&b.t);
    a.extend_from_slice(&b.accel);
    w.extend_from_slice(&b.gyro);
    let Ok(log) = crate::ImuLog::new(t, a, w, None) else {
        // the reader has checked the samples themselves: nothing to add here
        return Ok(());
    };
    let mut found = log.plausibility();
    for f in &mut found {
        f.sample = f.sample.map(|i| i + first);
    }
    let kind = |m: &str| m.chars().filter(|c| c.is_alphabetic()).collect::<String>();
    for f in footmark_io::check_findings(path, found, strict)? {
        if !warnings
            .iter()
            .any(|g| kind(&g.message) == kind(&f.message))
        {
            warnings.push(f);
        }
    }
    Ok(())
}

/// Streams the IMU CSV or ROS bag `path` through the INS and hands the states to `sink` in blocks:
/// the file is read by a second thread while the filter runs. With an adaptive
/// threshold, the file's median rate is checked against the model's at the end (a
/// mismatch fails the run, as it fails the batch path before it starts).
pub fn run_csv(
    path: &Path,
    opts: &CsvRun,
    cfg: EkfConfig,
    zv: ZvSource<'_>,
    mut sink: impl FnMut(StateBlock) -> std::io::Result<()>,
) -> Result<CsvRunSummary, StreamError> {
    let what = path.display().to_string();
    let model = match &zv {
        ZvSource::Detect {
            threshold: StreamThreshold::Adaptive { model, .. },
            ..
        } => Some(*model),
        _ => None,
    };
    let mut ins = InsStream::new(cfg, zv, &what)?;
    let mut reader = CsvStream::open(path, &opts.csv)?;
    let block_bytes = opts.block_bytes.max(1);
    let (tx, rx) = std::sync::mpsc::sync_channel::<BlockMsg>(2);
    let r = &mut reader;
    let mut s = std::thread::scope(|scope| {
        scope.spawn(move || read_blocks(r, block_bytes, &tx));
        let mut periods = PeriodStats::new();
        let mut out = StateBlock::with_capacity(BLOCK_STATES);
        let mut ended = false;
        let mut prev = None;
        let mut warnings = Vec::new();
        for b in rx.iter() {
            let Some(b) = b? else {
                ended = true;
                continue;
            };
            let strict = footmark_core::imu::Strictness {
                all: opts.strict,
                units: opts.strict_units,
            };
            check_block(path, prev, &b, strict, &mut warnings)?;
            if let Some(i) = b.len().checked_sub(1) {
                prev = Some((b.t[i], b.accel[i], b.gyro[i]));
            }
            for i in 0..b.len() {
                periods.push(b.t[i]);
                ins.push(b.t[i], b.accel[i], b.gyro[i], None, &mut out)?;
                if out.len() >= BLOCK_STATES {
                    sink(std::mem::replace(
                        &mut out,
                        StateBlock::with_capacity(BLOCK_STATES),
                    ))?;
                }
            }
        }
        if !ended {
            return Err(StreamError::Write(std::io::Error::other(
                "the CSV reader stopped",
            )));
        }
        if let Some(m) = model {
            check_rate(m, periods.rate_hz(), &what)?;
        }
        let s = ins.finish(&mut out)?;
        if !out.is_empty() {
            sink(out)?;
        }
        Ok(CsvRunSummary {
            ins: s,
            rate_hz: periods.rate_hz(),
            nominal_lag_samples: ins.nominal_lag_samples(),
            warnings,
        })
    })?;
    // the reader's own findings at the end (a bag's clocks), as the batch reader's
    let strict = footmark_core::imu::Strictness {
        all: opts.strict,
        units: opts.strict_units,
    };
    s.warnings.extend(footmark_io::check_findings(
        path,
        reader.findings(),
        strict,
    )?);
    Ok(s)
}

/// What the reader thread of [`run_csv`] hands on: a block, the end of a well-formed
/// input (`None`), or the error that stopped it.
type BlockMsg = Result<Option<footmark_io::SampleBlock>, ReadError>;

/// Reads blocks of about `block_bytes` bytes and sends them until the end, an error, or
/// a receiver that hung up.
fn read_blocks<R: std::io::BufRead>(
    reader: &mut CsvStream<R>,
    block_bytes: usize,
    tx: &std::sync::mpsc::SyncSender<BlockMsg>,
) {
    loop {
        match reader.next_block(block_bytes) {
            Ok(Some(b)) => {
                if tx.send(Ok(Some(b))).is_err() {
                    return;
                }
            }
            Ok(None) => {
                // None: the end of a well-formed input
                let _ = tx.send(reader.finish().map(|()| None));
                return;
            }
            Err(e) => {
                let _ = tx.send(Err(e));
                return;
            }
        }
    }
}

/// The batch path's check of the rate `r` \[Hz\] against the model's (within 2 %), with
/// its message.
pub fn check_rate(model: &Model, r: f64, what: &str) -> Result<(), ModelError> {
    let w = model.features.window;
    if (r - w.rate_hz).abs() > 0.02 * w.rate_hz {
        return Err(ModelError::FeatureMismatch(format!(
            "{what} is sampled at {r:.3} Hz but the model's windows of {} samples were made for {:.3} Hz",
            w.k, w.rate_hz
        )));
    }
    Ok(())
}
