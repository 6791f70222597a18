//! Error-state extended Kalman filter with zero-velocity updates (the paper's section III-A).
//!
//! Nominal state: position `p` \[m\], velocity `v` \[m/s\] (navigation frame, z-up, gravity
//! along -z) and attitude `q` (Hamilton, body to navigation). Error state (9, or 15 with
//! biases): position, velocity and a navigation-frame small attitude angle `δθ` \[rad\]
//! with `R_true = (I + [δθ]×) R̂` (pyshoe's convention), then optionally the accelerometer
//! bias \[m/s^2\] and gyroscope bias \[rad/s\].
//!
//! - Propagation: the paper's equation 2 (or a variant, [`Integration`]), process noise
//!   from white accelerometer and gyroscope noise (`sigma_acc`, `sigma_gyro`).
//! - Zero-velocity update (ZUPT): the velocity pseudo-measurement `0 = v + n`,
//!   `n ~ N(0, sigma_zupt^2 I)`, with a Joseph-form covariance update (symmetric
//!   positive definite by construction).
//! - The 9-state filter uses the block structure of the transition matrix (3x3 blocks,
//!   no dense 9x9 product); the bias filter uses dense matrices.
//!
//! Streaming: [`Ekf::new`] then [`Ekf::push`] per sample (constant memory). Batch: [`run`].

mod align;
mod blockcov;
mod densecov;
mod error;
pub mod smoother;

pub use align::{initial_attitude, initial_state};
pub use error::InsError;
pub use smoother::{smooth, Smoothed, Smoother, SmootherOptions};

use crate::{ImuLog, NavState, Trajectory};
use nalgebra::{DMatrix, Matrix3, UnitQuaternion, Vector3};

/// How the nominal state is integrated over one sample period `dt` (k-1 to k).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Integration {
    /// The paper's equation 2: `p += v dt`, `v += (R(q_{k-1}) a_k - g) dt`,
    /// `q = q_{k-1} ⊗ exp(ω_k dt)` (backward zeroth-order integration).
    Paper,
    /// pyshoe's order: `q = q_{k-1} ⊗ exp(ω_k dt)` first, then `v += (R(q_k) a_k - g) dt`
    /// and `p += v_k dt + a dt^2 / 2`; its transition matrix uses `R(q_{k-1})`, and its
    /// attitude correction orthonormalises `(I + [δθ]×) R`.
    Pyshoe,
    /// Second-order rule (global error O(dt^2)): the rotation by the midpoint rule,
    /// `q = q_{k-1} ⊗ exp(ω(t_{k-1/2}) dt)` with the rate at mid-interval interpolated from
    /// the samples allowing for [`EkfConfig::gyro_lag`] λ:
    /// `ω(t_{k-1/2}) = (1/2 - λ) ω_{k-1} + (1/2 + λ) ω_k` (λ = 0: the trapezoid rule for
    /// instantaneous samples; λ = 1/2: `ω_k`, for a gyroscope whose sample k is the mean
    /// rate over `(t_{k-1}, t_k]`); then the trapezoid rule for the acceleration
    /// `a = (R(q_{k-1}) f_{k-1} + R(q_k) f_k) / 2 - g`, `p += v dt + a dt^2 / 2`, `v += a dt`.
    Midpoint,
}

/// Where the sample period `dt` \[s\] comes from in [`run`].
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum DtSource {
    /// `t[k] - t[k-1]` from the log's time stamps.
    Timestamps,
    /// A fixed period \[s\] (pyshoe's code uses 1/200 s, the vicon data's rate).
    Fixed(f64),
    /// One constant period for the whole log, `1 / f` with `f` the log's nominal rate: its
    /// median-step rate ([`ImuLog::rate_hz`]) rounded to a whole Hz (sensors run at whole
    /// rates; their clocks and stamps drift by a fraction of a percent). A 100 Hz file
    /// integrates with 1/100 s; on the vicon data (200.07 Hz by their stamps) it is
    /// pyshoe's 1/200 s. pyshoe's preset uses it.
    NominalRate,
}

/// How the initial roll and pitch are found in [`run`] (yaw is 0).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Alignment {
    /// Mean specific force of the first `n` samples (pyshoe: 20).
    FirstSamples(usize),
    /// Mean specific force of the leading run of zero-velocity samples (at most `n`;
    /// at least the first sample).
    LeadingStance(usize),
}

/// Optional bias states (random walks).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BiasConfig {
    /// Accelerometer bias random walk [m/s^2 / sqrt(s)].
    pub accel_walk: f64,
    /// Gyroscope bias random walk [rad/s / sqrt(s)].
    pub gyro_walk: f64,
    /// Initial accelerometer bias standard deviation \[m/s^2\].
    pub accel_init_std: f64,
    /// Initial gyroscope bias standard deviation \[rad/s\].
    pub gyro_init_std: f64,
}

/// Zero-angular-rate update (ZARU) during detected stances: the pseudo-measurement
/// `0 = ω_meas - b_g + n`, `n ~ N(0, sigma^2 I)` \[rad/s\], applied after the ZUPT of every
/// zero-velocity sample. It observes the gyroscope bias only, so it needs the bias states
/// ([`EkfConfig::biases`]); off by default.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ZaruConfig {
    /// Standard deviation of the foot's angular rate during a stance \[rad/s\] (the
    /// measurement noise of the ZARU).
    pub sigma: f64,
}

/// Level-floor height update during stances: the pseudo-measurement `z_0 = p_z + n`,
/// `n ~ N(0, sigma^2)` \[m\], at every zero-velocity sample, `z_0` the initial height
/// (gaitmap's `level_walking`). It assumes every stance is on the floor the recording
/// starts on: wrong on stairs, ramps or steps; off by default.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LevelConfig {
    /// Standard deviation of the stance height about the initial height \[m\].
    pub sigma: f64,
}

/// Covariance arithmetic of the 9-state filter.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum CovarianceMath {
    /// 3x3 blocks exploiting the structure of the transition matrix (fast).
    Block,
    /// Dense matrices (reference; always used with bias states).
    Dense,
}

/// Parameters of the EKF.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EkfConfig {
    /// Accelerometer white noise standard deviation \[m/s^2\] (process noise).
    pub sigma_acc: f64,
    /// Gyroscope white noise standard deviation \[rad/s\] (process noise).
    pub sigma_gyro: f64,
    /// Zero-velocity pseudo-measurement noise standard deviation \[m/s\].
    pub sigma_zupt: f64,
    /// Magnitude of gravity \[m/s^2\] (gravity vector `-g e_z` in the navigation frame).
    pub gravity: f64,
    /// Initial position standard deviation \[m\].
    pub init_std_p: f64,
    /// Initial velocity standard deviation \[m/s\].
    pub init_std_v: f64,
    /// Initial attitude standard deviation \[rad\] (each axis).
    pub init_std_att: f64,
    /// How the initial roll and pitch are found.
    pub alignment: Alignment,
    /// Where the sample period dt \[s\] comes from.
    pub dt: DtSource,
    /// How the nominal state is integrated over a sample period.
    pub integration: Integration,
    /// Delay of the gyroscope samples behind the accelerometer samples [sample periods],
    /// in `[0, 1/2]`: gyroscope sample k holds the rate at `t_k - gyro_lag dt` (1/2 also
    /// describes a gyroscope that reports the mean rate over each sample period). Used by
    /// [`Integration::Midpoint`] only. 0 for an ideal, instantaneously sampled sensor; the
    /// pyshoe vicon data (VectorNav VN-100, 200 Hz) fit 1/2 best (docs/benchmarks/ins.md).
    #[serde(default)]
    pub gyro_lag: f64,
    /// Bias states (15-state filter) when `Some`; off by default, as in the paper.
    pub biases: Option<BiasConfig>,
    /// Covariance arithmetic of the 9-state filter (blocks or dense).
    pub covariance: CovarianceMath,
    /// Zero-angular-rate updates during stances when `Some` (needs `biases`); off by
    /// default.
    #[serde(default)]
    pub zaru: Option<ZaruConfig>,
    /// Level-floor height updates during stances when `Some`; off by default.
    #[serde(default)]
    pub level: Option<LevelConfig>,
}

impl EkfConfig {
    /// pyshoe's EKF on the vicon data: process noise 0.5 m/s^2 and 0.5 deg/s, ZUPT noise
    /// 0.01 m/s, g = 9.8029, initial std 1e-5 m, 1e-5 m/s, 0.1 deg; attitude from the mean
    /// of the first 20 samples; one constant dt from the file's nominal rate
    /// ([`DtSource::NominalRate`]: 1/200 s on the vicon data, as pyshoe's code fixes it);
    /// pyshoe's integration order.
    pub fn pyshoe() -> Self {
        Self {
            sigma_acc: 0.5,
            sigma_gyro: 0.5f64.to_radians(),
            sigma_zupt: 0.01,
            gravity: crate::detect::PYSHOE_GRAVITY,
            init_std_p: 1e-5,
            init_std_v: 1e-5,
            init_std_att: 0.1f64.to_radians(),
            alignment: Alignment::FirstSamples(20),
            dt: DtSource::NominalRate,
            integration: Integration::Pyshoe,
            gyro_lag: 0.0,
            biases: None,
            covariance: CovarianceMath::Block,
            zaru: None,
            level: None,
        }
    }

    /// The paper's filter: pyshoe's noise values, equation 2 as written, dt from the
    /// time stamps.
    pub fn paper() -> Self {
        Self {
            dt: DtSource::Timestamps,
            integration: Integration::Paper,
            ..Self::pyshoe()
        }
    }

    /// footmark's default, chosen on the 44 vicon trials (BENCHMARKS.md, INS section):
    /// pyshoe's noise values; the second-order [`Integration::Midpoint`] rule with the
    /// gyroscope lag of the vicon data's sensor (`gyro_lag` = 1/2 sample; set 0 for an
    /// instantaneously sampled sensor such as the simulator's ideal one); dt from the time
    /// stamps instead of a nominal 1/200 s; roll/pitch from the whole leading stance (up
    /// to 400 samples) instead of the first 20 samples.
    pub fn footmark() -> Self {
        Self {
            alignment: Alignment::LeadingStance(400),
            dt: DtSource::Timestamps,
            integration: Integration::Midpoint,
            gyro_lag: 0.5,
            ..Self::pyshoe()
        }
    }

    /// Checks that every parameter is usable.
    pub fn validate(&self) -> Result<(), InsError> {
        let mut checks = vec![
            ("sigma_acc", self.sigma_acc),
            ("sigma_gyro", self.sigma_gyro),
            ("sigma_zupt", self.sigma_zupt),
            ("gravity", self.gravity),
            ("init_std_p", self.init_std_p),
            ("init_std_v", self.init_std_v),
            ("init_std_att", self.init_std_att),
        ];
        if let DtSource::Fixed(dt) = self.dt {
            checks.push(("dt", dt));
        }
        if let Some(z) = &self.zaru {
            if self.biases.is_none() {
                return Err(InsError::ZaruNeedsBiases);
            }
            checks.push(("zaru sigma", z.sigma));
        }
        if let Some(l) = &self.level {
            checks.push(("level sigma", l.sigma));
        }
        if let Some(b) = &self.biases {
            checks.extend([
                ("accel_walk", b.accel_walk),
                ("gyro_walk", b.gyro_walk),
                ("accel_init_std", b.accel_init_std),
                ("gyro_init_std", b.gyro_init_std),
            ]);
        }
        for (name, value) in checks {
            if !(value.is_finite() && value > 0.0) {
                return Err(InsError::BadParameter { name, value });
            }
        }
        if !(0.0..=0.5).contains(&self.gyro_lag) {
            return Err(InsError::BadGyroLag {
                value: self.gyro_lag,
            });
        }
        match self.alignment {
            Alignment::FirstSamples(0) | Alignment::LeadingStance(0) => {
                Err(InsError::BadParameter {
                    name: "alignment samples",
                    value: 0.0,
                })
            }
            _ => Ok(()),
        }
    }
}

/// The EKF presets of the project, by name (clap and serde: `footmark`, `paper`,
/// `pyshoe`; an unknown name is an error listing these).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "clap", derive(clap::ValueEnum))]
#[serde(rename_all = "snake_case")]
pub enum EkfPreset {
    /// footmark's tuned filter ([`EkfConfig::footmark`], the default).
    #[default]
    Footmark,
    /// The paper's equation 2 ([`EkfConfig::paper`]).
    Paper,
    /// pyshoe's code ([`EkfConfig::pyshoe`]).
    Pyshoe,
}

impl EkfPreset {
    /// Every preset, in the order the error messages list them.
    pub const ALL: [EkfPreset; 3] = [Self::Footmark, Self::Paper, Self::Pyshoe];

    /// The preset's configuration.
    pub fn config(self) -> EkfConfig {
        match self {
            Self::Footmark => EkfConfig::footmark(),
            Self::Paper => EkfConfig::paper(),
            Self::Pyshoe => EkfConfig::pyshoe(),
        }
    }

    /// The preset's name (`footmark`, `paper`, `pyshoe`), as serde and the flags spell it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Footmark => "footmark",
            Self::Paper => "paper",
            Self::Pyshoe => "pyshoe",
        }
    }
}

impl std::fmt::Display for EkfPreset {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

impl std::str::FromStr for EkfPreset {
    type Err = InsError;
    fn from_str(s: &str) -> Result<Self, InsError> {
        Self::ALL
            .into_iter()
            .find(|p| p.name() == s)
            .ok_or_else(|| InsError::UnknownPreset(s.to_string()))
    }
}

impl Default for EkfConfig {
    /// [`EkfConfig::footmark`].
    fn default() -> Self {
        Self::footmark()
    }
}

enum Cov {
    Block(Box<blockcov::BlockCov>),
    Dense(DMatrix<f64>),
}

/// The streaming filter: push one sample at a time, read the state; constant memory.
pub struct Ekf {
    cfg: EkfConfig,
    state: NavState,
    accel_bias: Vector3<f64>,
    gyro_bias: Vector3<f64>,
    cov: Cov,
    prev: Option<(Vector3<f64>, Vector3<f64>)>,
    next_index: usize,
    /// Height of the initial state \[m\] (the level-floor reference).
    floor_z: f64,
}

/// What one propagation step hands to the covariance update.
pub(crate) struct Step {
    pub dt: f64,
    /// Navigation-frame specific force \[m/s^2\] in the velocity-attitude block.
    pub f_nav: Vector3<f64>,
    /// Body-to-navigation rotation for the bias blocks.
    pub rot: Matrix3<f64>,
}

impl Ekf {
    /// A filter at `initial` (the state at sample 0) with the initial covariance of `cfg`.
    /// Call [`EkfConfig::validate`] first for parameters from users.
    pub fn new(cfg: EkfConfig, initial: NavState) -> Self {
        let (sp, sv, sa) = (cfg.init_std_p, cfg.init_std_v, cfg.init_std_att);
        let cov =
            match (cfg.biases, cfg.covariance) {
                (None, CovarianceMath::Block) => Cov::Block(Box::new(
                    blockcov::BlockCov::diagonal(sp * sp, sv * sv, sa * sa),
                )),
                (b, _) => {
                    let mut d = vec![sp * sp; 3];
                    d.extend([sv * sv; 3]);
                    d.extend([sa * sa; 3]);
                    if let Some(b) = b {
                        d.extend([b.accel_init_std.powi(2); 3]);
                        d.extend([b.gyro_init_std.powi(2); 3]);
                    }
                    Cov::Dense(DMatrix::from_diagonal(&nalgebra::DVector::from_vec(d)))
                }
            };
        Self {
            cfg,
            state: initial,
            accel_bias: Vector3::zeros(),
            gyro_bias: Vector3::zeros(),
            cov,
            prev: None,
            next_index: 1,
            floor_z: initial.p.z,
        }
    }

    /// Records the IMU sample at the initial state (sample 0), used by
    /// [`Integration::Midpoint`] in the first step; without it the first step uses the
    /// first pushed sample for both ends.
    pub fn set_initial_sample(&mut self, accel: Vector3<f64>, gyro: Vector3<f64>) {
        self.prev = Some((accel, gyro));
    }

    /// The configuration.
    pub fn config(&self) -> &EkfConfig {
        &self.cfg
    }

    /// The current navigation state.
    pub fn state(&self) -> NavState {
        self.state
    }

    /// Estimated accelerometer bias \[m/s^2\] (zero without bias states).
    pub fn accel_bias(&self) -> Vector3<f64> {
        self.accel_bias
    }

    /// Estimated gyroscope bias \[rad/s\] (zero without bias states).
    pub fn gyro_bias(&self) -> Vector3<f64> {
        self.gyro_bias
    }

    /// Index of the next sample [`Ekf::push`] expects (the initial state is sample 0).
    pub fn next_index(&self) -> usize {
        self.next_index
    }

    /// Error-state covariance (9x9, or 15x15 with biases): order position \[m\], velocity
    /// \[m/s\], attitude \[rad\], accelerometer bias \[m/s^2\], gyroscope bias \[rad/s\].
    pub fn covariance(&self) -> DMatrix<f64> {
        match &self.cov {
            Cov::Block(b) => b.to_dense(),
            Cov::Dense(d) => d.clone(),
        }
    }

    /// Propagates by `dt` \[s\] with one IMU sample (specific force \[m/s^2\], angular rate
    /// \[rad/s\], body frame), then applies a zero-velocity update when `zv`.
    /// Errors (non-finite input, `dt <= 0`) name the sample index and leave the state as
    /// it was.
    pub fn push(
        &mut self,
        dt: f64,
        accel: Vector3<f64>,
        gyro: Vector3<f64>,
        zv: bool,
    ) -> Result<(), InsError> {
        self.step(dt, accel, gyro, zv, None)
    }

    /// [`Ekf::push`], handing what the smoother needs to `rec` when given.
    pub(crate) fn step(
        &mut self,
        dt: f64,
        accel: Vector3<f64>,
        gyro: Vector3<f64>,
        zv: bool,
        mut rec: Option<&mut smoother::Record>,
    ) -> Result<(), InsError> {
        let index = self.next_index;
        if !(dt.is_finite() && dt > 0.0) {
            return Err(InsError::BadDt { index, dt });
        }
        for (channel, v) in [("accel", &accel), ("gyro", &gyro)] {
            if let Some(&value) = v.iter().find(|x| !x.is_finite()) {
                return Err(InsError::NonFinite {
                    index,
                    channel,
                    value,
                });
            }
        }
        let step = self.propagate_nominal(dt, accel, gyro);
        let q = (self.cfg.sigma_acc * dt).powi(2);
        let qg = (self.cfg.sigma_gyro * dt).powi(2);
        match &mut self.cov {
            Cov::Block(b) => b.propagate(&step, q, qg),
            Cov::Dense(d) => densecov::propagate(d, &step, q, qg, self.cfg.biases.as_ref()),
        }
        if let Some(r) = rec.as_deref_mut() {
            r.push_step(&step, self.cfg.biases.is_some());
        }
        if zv {
            self.zupt(index, rec.as_deref_mut())?;
            if let Some(z) = self.cfg.zaru {
                self.zaru(index, gyro, z.sigma, rec.as_deref_mut())?;
            }
            if let Some(l) = self.cfg.level {
                self.level(index, l.sigma, rec.as_deref_mut())?;
            }
        }
        if let Some(r) = rec {
            r.push_posterior(self);
        }
        let s = &self.state;
        for (what, v) in [("position", &s.p), ("velocity", &s.v)] {
            if let Some(&value) = v.iter().find(|x| !x.is_finite()) {
                return Err(InsError::Diverged { index, what, value });
            }
        }
        if let Some(&value) = s.q.coords.iter().find(|x| !x.is_finite()) {
            return Err(InsError::Diverged {
                index,
                what: "attitude quaternion",
                value,
            });
        }
        self.next_index += 1;
        Ok(())
    }

    fn propagate_nominal(&mut self, dt: f64, accel: Vector3<f64>, gyro: Vector3<f64>) -> Step {
        let f1 = accel - self.accel_bias;
        let w1 = gyro - self.gyro_bias;
        let (f0, w0) = match self.prev {
            Some((a, g)) => (a - self.accel_bias, g - self.gyro_bias),
            None => (f1, w1),
        };
        self.prev = Some((accel, gyro));
        let g = Vector3::new(0.0, 0.0, self.cfg.gravity);
        let s = &mut self.state;
        let r0 = s.q.to_rotation_matrix().into_inner();
        match self.cfg.integration {
            Integration::Paper => {
                let f_nav = r0 * f1;
                let a = f_nav - g;
                s.p += s.v * dt;
                s.v += a * dt;
                s.q = renorm(s.q * UnitQuaternion::from_scaled_axis(w1 * dt));
                Step { dt, f_nav, rot: r0 }
            }
            Integration::Pyshoe => {
                s.q = renorm(s.q * UnitQuaternion::from_scaled_axis(w1 * dt));
                let r1 = s.q.to_rotation_matrix().into_inner();
                let a = r1 * f1 - g;
                s.v += a * dt;
                s.p += s.v * dt + a * (0.5 * dt * dt);
                Step {
                    dt,
                    f_nav: r0 * f1,
                    rot: r0,
                }
            }
            Integration::Midpoint => {
                let lag = self.cfg.gyro_lag;
                let w_mid = w0 * (0.5 - lag) + w1 * (0.5 + lag);
                s.q = renorm(s.q * UnitQuaternion::from_scaled_axis(w_mid * dt));
                let r1 = s.q.to_rotation_matrix().into_inner();
                let f_nav = (r0 * f0 + r1 * f1) * 0.5;
                let a = f_nav - g;
                s.p += s.v * dt + a * (0.5 * dt * dt);
                s.v += a * dt;
                Step {
                    dt,
                    f_nav,
                    rot: (r0 + r1) * 0.5,
                }
            }
        }
    }

    fn zupt(&mut self, index: usize, rec: Option<&mut smoother::Record>) -> Result<(), InsError> {
        let r2 = self.cfg.sigma_zupt * self.cfg.sigma_zupt;
        let z = -self.state.v;
        let dx = match &mut self.cov {
            Cov::Block(b) => {
                let (dx, gain) = b.zupt(&z, r2).ok_or(InsError::Singular { index })?;
                if let Some(r) = rec {
                    r.push_block_update(index, &z, &gain);
                }
                dx
            }
            Cov::Dense(d) => {
                let (dx, gain) = densecov::update(d, densecov::Observed::Velocity, &z, r2)
                    .ok_or(InsError::Singular { index })?;
                if let Some(r) = rec {
                    r.push_dense_update(index, densecov::Observed::Velocity, &z, &gain);
                }
                dx
            }
        };
        self.apply(dx);
        Ok(())
    }

    /// Zero-angular-rate update with the raw gyroscope sample `gyro` \[rad/s\].
    fn zaru(
        &mut self,
        index: usize,
        gyro: Vector3<f64>,
        sigma: f64,
        rec: Option<&mut smoother::Record>,
    ) -> Result<(), InsError> {
        let Cov::Dense(d) = &mut self.cov else {
            return Err(InsError::ZaruNeedsBiases);
        };
        let z = -(gyro - self.gyro_bias);
        let (dx, gain) = densecov::update(d, densecov::Observed::GyroBias, &z, sigma * sigma)
            .ok_or(InsError::Singular { index })?;
        if let Some(r) = rec {
            r.push_dense_update(index, densecov::Observed::GyroBias, &z, &gain);
        }
        self.apply(dx);
        Ok(())
    }

    /// Level-floor height update (scalar).
    fn level(
        &mut self,
        index: usize,
        sigma: f64,
        rec: Option<&mut smoother::Record>,
    ) -> Result<(), InsError> {
        let y = self.floor_z - self.state.p.z;
        let dx = match &mut self.cov {
            Cov::Block(b) => {
                let (dx, gain) = b
                    .height(y, sigma * sigma)
                    .ok_or(InsError::Singular { index })?;
                if let Some(r) = rec {
                    r.push_block_height(index, y, &gain);
                }
                dx
            }
            Cov::Dense(d) => {
                let (dx, gain) = densecov::update_height(d, y, sigma * sigma)
                    .ok_or(InsError::Singular { index })?;
                if let Some(r) = rec {
                    r.push_dense_update(index, densecov::Observed::Height, &gain.0, &gain.1);
                }
                dx
            }
        };
        self.apply(dx);
        Ok(())
    }

    fn apply(&mut self, dx: Correction) {
        let s = &mut self.state;
        s.p += dx.p;
        s.v += dx.v;
        let dtheta = if self.cfg.integration == Integration::Pyshoe {
            // pyshoe: q = mat2quat((I + [δθ]×) R), the nearest rotation of which turns by
            // atan|δθ| about δθ.
            let n = dx.att.norm();
            if n > 0.0 {
                dx.att * (n.atan() / n)
            } else {
                dx.att
            }
        } else {
            dx.att
        };
        s.q = renorm(UnitQuaternion::from_scaled_axis(dtheta) * s.q);
        if let Some((ba, bg)) = dx.biases {
            self.accel_bias += ba;
            self.gyro_bias += bg;
        }
    }
}

/// Error-state correction of a ZUPT.
pub(crate) struct Correction {
    pub p: Vector3<f64>,
    pub v: Vector3<f64>,
    pub att: Vector3<f64>,
    pub biases: Option<(Vector3<f64>, Vector3<f64>)>,
}

fn renorm(q: UnitQuaternion<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::new_unchecked(q.into_inner().normalize())
}

/// The period \[s\] of [`DtSource::NominalRate`]: `1 / round(rate)` (the median-step rate
/// when it rounds to 0 Hz, i.e. below 0.5 Hz). The log needs at least 2 samples.
pub fn nominal_period_s(log: &ImuLog) -> f64 {
    let r = log.rate_hz();
    let f = r.round();
    if f >= 1.0 {
        1.0 / f
    } else {
        1.0 / r
    }
}

impl DtSource {
    /// The period \[s\] of step `k - 1 -> k` (`k >= 1`) of `log`, as a function of `k`.
    pub fn periods(self, log: &ImuLog) -> impl Fn(usize) -> f64 + '_ {
        let nominal = match self {
            DtSource::NominalRate if log.len() >= 2 => nominal_period_s(log),
            _ => 0.0,
        };
        let t = log.t();
        move |k| match self {
            DtSource::Timestamps => t[k] - t[k - 1],
            DtSource::Fixed(dt) => dt,
            DtSource::NominalRate => nominal,
        }
    }
}

/// Runs the filter over a whole log with zero-velocity flags `zv` (one per sample; the
/// flag of sample 0 is unused, the initial state being aligned): the initial attitude
/// from [`initial_state`], then one [`Ekf::push`] per sample. The trajectory has one
/// state per sample, at the log's time stamps.
pub fn run(log: &ImuLog, zv: &[bool], cfg: &EkfConfig) -> Result<Trajectory, InsError> {
    // One chunk of the whole length: it is moved, not copied.
    let mut states = Vec::new();
    run_chunked(log, zv, cfg, log.len().max(1), |chunk| {
        if states.is_empty() {
            states = chunk;
        } else {
            states.extend(chunk);
        }
        Ok::<(), InsError>(())
    })?;
    Ok(Trajectory {
        t: log.t().to_vec(),
        states,
    })
}

/// What the filter estimated over a whole log ([`filter`]): the trajectory and, per
/// sample, the error-state covariance diagonal and the biases when they are estimated.
#[derive(Debug, Clone, PartialEq)]
pub struct FilterOutput {
    /// One state per sample, at the log's time stamps (the states of [`run`]).
    pub trajectory: Trajectory,
    /// Per sample, the diagonal of the error-state covariance (9 values, or 15 with
    /// biases): position \[m^2\], velocity [m^2/s^2], attitude [rad^2] (navigation frame),
    /// then accelerometer bias [m^2/s^4] and gyroscope bias [rad^2/s^2].
    pub covariance_diagonal: Vec<nalgebra::DVector<f64>>,
    /// Per sample, the estimated accelerometer bias \[m/s^2\] and gyroscope bias \[rad/s\]
    /// (body frame), when the configuration has bias states.
    pub biases: Option<Vec<(Vector3<f64>, Vector3<f64>)>>,
}

/// [`run`] keeping what a library user may want besides the states: the covariance
/// diagonal per sample and the biases when estimated ([`FilterOutput`]). The states are
/// exactly those of [`run`].
pub fn filter(log: &ImuLog, zv: &[bool], cfg: &EkfConfig) -> Result<FilterOutput, InsError> {
    let mut out = FilterOutput {
        trajectory: Trajectory {
            t: log.t().to_vec(),
            states: Vec::with_capacity(log.len()),
        },
        covariance_diagonal: Vec::with_capacity(log.len()),
        biases: cfg.biases.map(|_| Vec::with_capacity(log.len())),
    };
    check_run(log, zv, cfg)?;
    if log.is_empty() {
        return Ok(out);
    }
    let mut record = |ekf: &Ekf| {
        out.trajectory.states.push(ekf.state());
        out.covariance_diagonal.push(ekf.covariance().diagonal());
        if let Some(b) = out.biases.as_mut() {
            b.push((ekf.accel_bias(), ekf.gyro_bias()));
        }
    };
    let (a, w) = (log.accel(), log.gyro());
    let mut ekf = Ekf::new(*cfg, initial_state(log, zv, cfg));
    ekf.set_initial_sample(a[0], w[0]);
    record(&ekf);
    let dt = cfg.dt.periods(log);
    for k in 1..log.len() {
        ekf.push(dt(k), a[k], w[k], zv[k])?;
        record(&ekf);
    }
    Ok(out)
}

/// The checks of [`run`] before the first sample: the configuration and the flags' length.
fn check_run(log: &ImuLog, zv: &[bool], cfg: &EkfConfig) -> Result<(), InsError> {
    cfg.validate()?;
    if zv.len() != log.len() {
        return Err(InsError::ZvLength {
            expected: log.len(),
            found: zv.len(),
        });
    }
    Ok(())
}

/// [`run`] without keeping the trajectory: the states (one per sample, at the log's time
/// stamps) are handed to `sink` in consecutive chunks of `chunk` states (the last may be
/// shorter; `chunk` 0 counts as 1), so a caller can write them out while the filter goes
/// on. The states are exactly those of [`run`]. Stops at the first error of the filter or
/// of `sink`.
pub fn run_chunked<E: From<InsError>>(
    log: &ImuLog,
    zv: &[bool],
    cfg: &EkfConfig,
    chunk: usize,
    mut sink: impl FnMut(Vec<NavState>) -> Result<(), E>,
) -> Result<(), E> {
    check_run(log, zv, cfg)?;
    if log.is_empty() {
        return Ok(());
    }
    let chunk = chunk.max(1);
    let (a, w) = (log.accel(), log.gyro());
    let mut ekf = Ekf::new(*cfg, initial_state(log, zv, cfg));
    ekf.set_initial_sample(a[0], w[0]);
    let mut states = Vec::with_capacity(chunk.min(log.len()));
    states.push(ekf.state());
    let dt = cfg.dt.periods(log);
    for k in 1..log.len() {
        if states.len() == chunk {
            sink(std::mem::replace(&mut states, Vec::with_capacity(chunk)))?;
        }
        ekf.push(dt(k), a[k], w[k], zv[k])?;
        states.push(ekf.state());
    }
    sink(states)
}
