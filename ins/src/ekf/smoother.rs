//! Fixed-interval Rauch-Tung-Striebel smoother over the error-state EKF (batch).
//!
//! The forward pass is the streaming [`Ekf`] itself (the same code as [`super::run`],
//! so its states are bit-identical), recording per sample what the backward pass needs.
//! The backward pass computes the RTS solution in the modified Bryson-Frazier form
//! (Bierman 1973), which is algebraically the RTS smoother but needs no inverse of the
//! predicted covariance: with the adjoint `λ̂_N = 0` at the last sample,
//!
//! - at each update (ZUPT, ZARU, level floor) of sample k, in reverse order:
//!   `λ ← (I - K H)^T λ - H^T S^{-1} y` (`y` the innovation, `S` its covariance);
//! - the smoothed error state `δx_k = -P_k|k λ̂_k` is added to the forward (posterior)
//!   nominal state of sample k: `p += δp`, `v += δv`, `q ← exp(δθ) ⊗ q` (the filter's
//!   navigation-frame attitude error), biases `+= δb`;
//! - `λ̂_{k-1} = F_k^T λ` through the filter's transition matrix of step k.
//!
//! The smoothed covariance (optional, [`SmootherOptions::covariance`]) follows from the
//! matrix adjoint `Λ` (same recursions with `Λ ← H^T S^{-1} H + (I-KH)^T Λ (I-KH)`,
//! `Λ ← F^T Λ F`): `P_k|N = P_k|k - P_k|k Λ̂_k P_k|k`.
//!
//! Boundary conditions hold exactly: the last smoothed state is the forward last state
//! (`λ̂_N = 0`), and a run without any update is returned unchanged (`λ` stays 0).
//!
//! Memory (stated by [`memory_bytes`], checked by [`smooth`] before it allocates): per
//! sample the forward state (80 B), the posterior covariance (9 states: its six 3x3
//! blocks, 432 B; with biases or dense covariance: the upper triangle, 120 numbers, 960
//! B), the transition parameters (dt and the navigation-frame specific force, 32 B; with
//! biases also the rotation, 72 B, and the biases, 48 B) and the output time stamp (8 B);
//! per update (ZUPT, ZARU, level floor) the gain (3x3 blocks, 288 B; dense: `3n`
//! numbers), the inverse innovation covariance and the innovation (112 B). No predicted
//! covariance and no dense transition matrix is kept. A 10-hour recording at 200 Hz
//! (7.2 M samples, 79 % in stance) ran in 6.5 GB with the 9-state filter.

use super::blockcov::{BlockCov, BlockGain};
use super::densecov::{DenseGain, Observed};
use super::{initial_state, Cov, Ekf, EkfConfig, InsError, Step};
use crate::{ImuLog, NavState, Trajectory};
use nalgebra::{DMatrix, Matrix3, UnitQuaternion, Vector3};

/// Which estimate a run returns.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Smoother {
    /// The forward (causal, streaming) filter's states.
    #[default]
    None,
    /// The fixed-interval Rauch-Tung-Striebel smoother (batch, whole recording in memory).
    Rts,
}

/// Options of [`smooth`].
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct SmootherOptions {
    /// Also return the smoothed error-state covariance of every sample (n x n per
    /// sample: 648 B with 9 states, 1.8 kB with 15; off by default).
    pub covariance: bool,
}

/// The result of [`smooth`].
#[derive(Debug, Clone, PartialEq)]
pub struct Smoothed {
    /// Smoothed states (navigation frame z-up; one per sample, at the log's time stamps).
    pub trajectory: Trajectory,
    /// Smoothed accelerometer \[m/s^2\] and gyroscope \[rad/s\] biases (body frame) per
    /// sample, with bias states.
    pub biases: Option<Vec<(Vector3<f64>, Vector3<f64>)>>,
    /// Smoothed error-state covariance per sample (order position \[m\], velocity \[m/s\],
    /// attitude \[rad\], then accelerometer \[m/s^2\] and gyroscope \[rad/s\] biases), when
    /// asked for.
    pub covariance: Option<Vec<DMatrix<f64>>>,
}

struct StepRec {
    dt: f64,
    f_nav: Vector3<f64>,
}

struct UpdateRec {
    index: usize,
    what: Observed,
    y: Vector3<f64>,
    s_inv: Matrix3<f64>,
}

/// What the forward pass records for the backward pass.
pub(crate) struct Record {
    /// Error-state dimension (9 or 15).
    n: usize,
    states: Vec<NavState>,
    biases: Vec<(Vector3<f64>, Vector3<f64>)>,
    /// Posterior covariances of the 9-state block filter (six 3x3 blocks per sample).
    post_block: Vec<BlockCov>,
    /// Upper triangles of the dense filter's posterior covariances, row by row,
    /// `n(n+1)/2` per sample.
    post: Vec<f64>,
    /// Step k (sample k-1 to k) at `k - 1`.
    steps: Vec<StepRec>,
    rots: Vec<Matrix3<f64>>,
    updates: Vec<UpdateRec>,
    /// Gains of the block filter's ZUPTs.
    gains_block: Vec<BlockGain>,
    /// Gains of the dense filter, `3n` numbers per update (row i, column j at `3 i + j`).
    gains: Vec<f64>,
}

fn packed_len(n: usize) -> usize {
    n * (n + 1) / 2
}

impl Record {
    fn with_capacity(n: usize, samples: usize, updates: usize, biases: bool, block: bool) -> Self {
        let nb = if biases { samples } else { 0 };
        let (sb, sd) = if block { (samples, 0) } else { (0, samples) };
        Self {
            n,
            states: Vec::with_capacity(samples),
            biases: Vec::with_capacity(nb),
            post_block: Vec::with_capacity(sb),
            post: Vec::with_capacity(sd * packed_len(n)),
            steps: Vec::with_capacity(samples.saturating_sub(1)),
            rots: Vec::with_capacity(nb.saturating_sub(1)),
            updates: Vec::with_capacity(updates),
            gains_block: Vec::with_capacity(if block { updates } else { 0 }),
            gains: Vec::with_capacity(if block { 0 } else { updates * 3 * n }),
        }
    }

    /// Posterior covariance of sample `k` (dense).
    fn posterior(&self, k: usize) -> DMatrix<f64> {
        if self.post_block.is_empty() {
            let m = packed_len(self.n);
            unpack(&self.post[k * m..(k + 1) * m], self.n)
        } else {
            self.post_block[k].to_dense()
        }
    }

    /// Gain of update `u` (n x 3).
    fn gain(&self, u: usize) -> DMatrix<f64> {
        if self.gains_block.is_empty() {
            let n = self.n;
            DMatrix::from_row_slice(n, 3, &self.gains[u * 3 * n..(u + 1) * 3 * n])
        } else {
            let g = &self.gains_block[u];
            let mut k = DMatrix::zeros(9, 3);
            for (r, b) in [(0, &g.kp), (3, &g.kv), (6, &g.ka)] {
                k.fixed_view_mut::<3, 3>(r, 0).copy_from(b);
            }
            k
        }
    }

    pub(crate) fn push_step(&mut self, step: &Step, biases: bool) {
        self.steps.push(StepRec {
            dt: step.dt,
            f_nav: step.f_nav,
        });
        if biases {
            self.rots.push(step.rot);
        }
    }

    pub(crate) fn push_block_update(&mut self, index: usize, y: &Vector3<f64>, g: &BlockGain) {
        self.gains_block.push(*g);
        self.updates.push(UpdateRec {
            index,
            what: Observed::Velocity,
            y: *y,
            s_inv: g.s_inv,
        });
    }

    pub(crate) fn push_block_height(&mut self, index: usize, y: f64, g: &BlockGain) {
        self.gains_block.push(*g);
        self.updates.push(UpdateRec {
            index,
            what: Observed::Height,
            y: Vector3::new(y, 0.0, 0.0),
            s_inv: g.s_inv,
        });
    }

    pub(crate) fn push_dense_update(
        &mut self,
        index: usize,
        what: Observed,
        y: &Vector3<f64>,
        g: &DenseGain,
    ) {
        for i in 0..g.k.nrows() {
            for j in 0..3 {
                self.gains.push(g.k[(i, j)]);
            }
        }
        self.updates.push(UpdateRec {
            index,
            what,
            y: *y,
            s_inv: g.s_inv,
        });
    }

    /// Records the filter's state and covariance after the updates of a sample.
    pub(crate) fn push_posterior(&mut self, ekf: &Ekf) {
        self.states.push(ekf.state);
        if ekf.cfg.biases.is_some() {
            self.biases.push((ekf.accel_bias, ekf.gyro_bias));
        }
        match &ekf.cov {
            Cov::Block(b) => self.post_block.push((**b).clone()),
            Cov::Dense(d) => {
                for i in 0..d.nrows() {
                    for j in i..d.ncols() {
                        self.post.push(d[(i, j)]);
                    }
                }
            }
        }
    }
}

/// `out = P x` for a packed symmetric `P` (upper triangle row by row).
fn packed_mul(p: &[f64], n: usize, x: &[f64; 15], out: &mut [f64; 15]) {
    out[..n].fill(0.0);
    let mut idx = 0;
    for i in 0..n {
        out[i] += p[idx] * x[i];
        idx += 1;
        for j in i + 1..n {
            let a = p[idx];
            out[i] += a * x[j];
            out[j] += a * x[i];
            idx += 1;
        }
    }
}

fn unpack(p: &[f64], n: usize) -> DMatrix<f64> {
    let mut m = DMatrix::zeros(n, n);
    let mut idx = 0;
    for i in 0..n {
        for j in i..n {
            m[(i, j)] = p[idx];
            m[(j, i)] = p[idx];
            idx += 1;
        }
    }
    m
}

/// Error-state dimension of a configuration (9, or 15 with biases).
pub fn error_states(cfg: &EkfConfig) -> usize {
    if cfg.biases.is_some() {
        15
    } else {
        9
    }
}

/// Updates per zero-velocity sample: the ZUPT, then the ZARU and the level-floor update
/// when configured.
fn updates_per_stance(cfg: &EkfConfig) -> usize {
    1 + cfg.zaru.is_some() as usize + cfg.level.is_some() as usize
}

/// Bytes [`smooth`] allocates for a log of `samples` samples of which `stances` carry a
/// zero-velocity flag (an upper bound: the log and the flags themselves are not counted).
pub fn memory_bytes(
    samples: usize,
    stances: usize,
    cfg: &EkfConfig,
    opts: &SmootherOptions,
) -> u64 {
    let n = error_states(cfg) as u64;
    let s = samples as u64;
    let block = cfg.biases.is_none() && cfg.covariance == super::CovarianceMath::Block;
    let cov = if block {
        std::mem::size_of::<BlockCov>() as u64
    } else {
        8 * packed_len(n as usize) as u64
    };
    let mut per_sample =
        std::mem::size_of::<NavState>() as u64 + cov + std::mem::size_of::<StepRec>() as u64 + 8;
    if cfg.biases.is_some() {
        per_sample += 72 + 48;
    }
    if opts.covariance {
        per_sample += 8 * n * n + std::mem::size_of::<DMatrix<f64>>() as u64;
    }
    let updates = stances as u64 * updates_per_stance(cfg) as u64;
    let gain = if block {
        std::mem::size_of::<BlockGain>() as u64
    } else {
        8 * 3 * n
    };
    let per_update = std::mem::size_of::<UpdateRec>() as u64 + gain;
    s * per_sample + updates * per_update
}

/// Memory the system can still give \[bytes\] (Linux: `MemAvailable` of /proc/meminfo);
/// `None` when unknown.
pub fn available_memory_bytes() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
    let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024)
}

/// The forward filter over `log` with flags `zv` (as [`super::run`]), then the RTS
/// backward pass. Fails up front with [`InsError::OutOfMemory`] when [`memory_bytes`]
/// exceeds [`available_memory_bytes`].
pub fn smooth(
    log: &ImuLog,
    zv: &[bool],
    cfg: &EkfConfig,
    opts: &SmootherOptions,
) -> Result<Smoothed, InsError> {
    cfg.validate()?;
    if zv.len() != log.len() {
        return Err(InsError::ZvLength {
            expected: log.len(),
            found: zv.len(),
        });
    }
    let stances = zv.iter().skip(1).filter(|&&z| z).count();
    let needed = memory_bytes(log.len(), stances, cfg, opts);
    if let Some(available) = available_memory_bytes() {
        if needed > available {
            return Err(InsError::OutOfMemory {
                samples: log.len(),
                needed,
                available,
            });
        }
    }
    let n = error_states(cfg);
    let updates = stances * updates_per_stance(cfg);
    let block = cfg.biases.is_none() && cfg.covariance == super::CovarianceMath::Block;
    let mut rec = Record::with_capacity(n, log.len(), updates, cfg.biases.is_some(), block);
    let (t, a, w) = (log.t(), log.accel(), log.gyro());
    let mut ekf = Ekf::new(*cfg, initial_state(log, zv, cfg));
    ekf.set_initial_sample(a[0], w[0]);
    rec.push_posterior(&ekf);
    let dt = cfg.dt.periods(log);
    for k in 1..log.len() {
        ekf.step(dt(k), a[k], w[k], zv[k], Some(&mut rec))?;
    }
    Ok(backward(rec, t, cfg, opts))
}

/// [`super::run`] with the estimate chosen by `smoother`.
pub fn run_with(
    log: &ImuLog,
    zv: &[bool],
    cfg: &EkfConfig,
    smoother: Smoother,
) -> Result<Trajectory, InsError> {
    match smoother {
        Smoother::None => super::run(log, zv, cfg),
        Smoother::Rts => Ok(smooth(log, zv, cfg, &SmootherOptions::default())?.trajectory),
    }
}

/// [`super::run_chunked`] with the estimate chosen by `smoother`: the forward filter
/// streams its states as it goes; the smoother hands its states in chunks of `chunk`
/// after the backward pass.
pub fn run_chunked_with<E: From<InsError>>(
    log: &ImuLog,
    zv: &[bool],
    cfg: &EkfConfig,
    smoother: Smoother,
    chunk: usize,
    mut sink: impl FnMut(Vec<NavState>) -> Result<(), E>,
) -> Result<(), E> {
    match smoother {
        Smoother::None => super::run_chunked(log, zv, cfg, chunk, sink),
        Smoother::Rts => {
            let s = smooth(log, zv, cfg, &SmootherOptions::default())?;
            for c in s.trajectory.states.chunks(chunk.max(1)) {
                sink(c.to_vec())?;
            }
            Ok(())
        }
    }
}

fn backward(mut rec: Record, t: &[f64], cfg: &EkfConfig, opts: &SmootherOptions) -> Smoothed {
    let n = rec.n;
    let mut states = std::mem::take(&mut rec.states);
    let mut biases = std::mem::take(&mut rec.biases);
    let pass = BackwardPass::new(&rec, cfg);
    let mut lam = [0.0f64; 15];
    let mut dx = [0.0f64; 15];
    let mut big = opts.covariance.then(|| DMatrix::<f64>::zeros(n, n));
    let mut covs = Vec::with_capacity(if opts.covariance { states.len() } else { 0 });
    let mut u = rec.updates.len();
    for k in (0..states.len()).rev() {
        if lam[..n].iter().any(|&x| x != 0.0) {
            let b = if pass.has_biases {
                Some(&mut biases[k])
            } else {
                None
            };
            pass.correct(k, &lam, &mut dx, &mut states[k], b);
        }
        if let Some(l) = &big {
            let pk = rec.posterior(k);
            covs.push(&pk - &pk * l * &pk);
        }
        if k == 0 {
            break;
        }
        while u > 0 && rec.updates[u - 1].index == k {
            u -= 1;
            pass.through_update(u, &mut lam, big.as_mut());
        }
        pass.through_step(k, &mut lam, big.as_mut());
    }
    covs.reverse();
    Smoothed {
        trajectory: Trajectory {
            t: t.to_vec(),
            states,
        },
        biases: cfg.biases.is_some().then_some(biases),
        covariance: opts.covariance.then_some(covs),
    }
}

/// The backward pass's view of the forward record (its states and biases taken out):
/// the adjoint recursions through updates and steps, and the state corrections.
struct BackwardPass<'a> {
    rec: &'a Record,
    /// Error-state dimension (9 or 15).
    n: usize,
    /// The 9-state block filter's record (else the dense one's).
    block: bool,
    has_biases: bool,
    /// pyshoe's attitude update (`atan` of the rotation angle).
    integration_pyshoe: bool,
}

impl<'a> BackwardPass<'a> {
    fn new(rec: &'a Record, cfg: &EkfConfig) -> Self {
        Self {
            rec,
            n: rec.n,
            block: !rec.post_block.is_empty(),
            has_biases: cfg.biases.is_some(),
            integration_pyshoe: cfg.integration == super::Integration::Pyshoe,
        }
    }

    /// Adds the smoothed error state `δx_k = -P_k|k λ̂_k` of sample `k` (scratch `dx`) to
    /// the forward state `s` and, with bias states, to its biases `b`.
    #[inline]
    fn correct(
        &self,
        k: usize,
        lam: &[f64; 15],
        dx: &mut [f64; 15],
        s: &mut NavState,
        b: Option<&mut (Vector3<f64>, Vector3<f64>)>,
    ) {
        let n = self.n;
        if self.block {
            let b = &self.rec.post_block[k];
            let (lp, lv, la) = (v3_of(lam, 0), v3_of(lam, 3), v3_of(lam, 6));
            set_v3(dx, 0, &(b.pp * lp + b.pv * lv + b.pa * la));
            set_v3(dx, 3, &(b.pv.tr_mul(&lp) + b.vv * lv + b.va * la));
            set_v3(dx, 6, &(b.pa.tr_mul(&lp) + b.va.tr_mul(&lv) + b.aa * la));
        } else {
            let m = packed_len(n);
            packed_mul(&self.rec.post[k * m..(k + 1) * m], n, lam, dx);
        }
        let v3 = |i: usize| -Vector3::new(dx[i], dx[i + 1], dx[i + 2]);
        s.p += v3(0);
        s.v += v3(3);
        let dtheta = v3(6);
        let dtheta = if self.integration_pyshoe {
            let r = dtheta.norm();
            if r > 0.0 {
                dtheta * (r.atan() / r)
            } else {
                dtheta
            }
        } else {
            dtheta
        };
        s.q = UnitQuaternion::new_unchecked(
            (UnitQuaternion::from_scaled_axis(dtheta) * s.q)
                .into_inner()
                .normalize(),
        );
        if let Some(b) = b {
            b.0 += v3(9);
            b.1 += v3(12);
        }
    }

    /// `λ ← (I - K H)^T λ - H^T S^{-1} y` through update `u` (and the matrix adjoint
    /// `big`, when kept).
    #[inline]
    fn through_update(&self, u: usize, lam: &mut [f64; 15], big: Option<&mut DMatrix<f64>>) {
        let n = self.n;
        let up = &self.rec.updates[u];
        let (col, sign) = up.what.column_sign();
        // c = S^-1 y + K^T λ
        let mut c = up.s_inv * up.y;
        if self.block {
            let g = &self.rec.gains_block[u];
            let (lp, lv, la) = (v3_of(lam, 0), v3_of(lam, 3), v3_of(lam, 6));
            c += g.kp.tr_mul(&lp) + g.kv.tr_mul(&lv) + g.ka.tr_mul(&la);
        } else {
            let g = &self.rec.gains[u * 3 * n..(u + 1) * 3 * n];
            for i in 0..n {
                for j in 0..3 {
                    c[j] += g[3 * i + j] * lam[i];
                }
            }
        }
        for j in 0..3 {
            lam[col + j] -= sign * c[j];
        }
        if let Some(l) = big {
            let kmat = self.rec.gain(u);
            let mut h = DMatrix::zeros(3, n);
            h.fixed_view_mut::<3, 3>(0, col)
                .copy_from(&Matrix3::from_diagonal_element(sign));
            let ckh = DMatrix::identity(n, n) - &kmat * &h;
            let s_inv = DMatrix::from_iterator(3, 3, up.s_inv.iter().copied());
            *l = h.transpose() * s_inv * &h + ckh.transpose() * &*l * &ckh;
        }
    }

    /// `λ̂_{k-1} = F_k^T λ` through the filter's step `k` (and `Λ ← F^T Λ F`).
    #[inline]
    fn through_step(&self, k: usize, lam: &mut [f64; 15], big: Option<&mut DMatrix<f64>>) {
        let st = &self.rec.steps[k - 1];
        let (lp, lv, la) = (v3_of(lam, 0), v3_of(lam, 3), v3_of(lam, 6));
        let new_v = lv + lp * st.dt;
        let new_a = la + st.f_nav.cross(&lv) * st.dt;
        set_v3(lam, 3, &new_v);
        set_v3(lam, 6, &new_a);
        if self.has_biases {
            let r = &self.rec.rots[k - 1];
            let ba = v3_of(lam, 9) - r.transpose() * lv * st.dt;
            let bg = v3_of(lam, 12) - r.transpose() * la * st.dt;
            set_v3(lam, 9, &ba);
            set_v3(lam, 12, &bg);
        }
        if let Some(l) = big {
            let rot = self.has_biases.then(|| &self.rec.rots[k - 1]);
            let f = transition(self.n, st, rot);
            *l = f.transpose() * &*l * &f;
        }
    }
}

fn v3_of(x: &[f64; 15], i: usize) -> Vector3<f64> {
    Vector3::new(x[i], x[i + 1], x[i + 2])
}

fn set_v3(x: &mut [f64; 15], i: usize, v: &Vector3<f64>) {
    x[i..i + 3].copy_from_slice(v.as_slice());
}

/// The filter's transition matrix of one step (dense; for the covariance only).
fn transition(n: usize, st: &StepRec, rot: Option<&Matrix3<f64>>) -> DMatrix<f64> {
    let mut f = DMatrix::identity(n, n);
    f.fixed_view_mut::<3, 3>(0, 3)
        .copy_from(&Matrix3::from_diagonal_element(st.dt));
    f.fixed_view_mut::<3, 3>(3, 6)
        .copy_from(&(st.f_nav.cross_matrix() * -st.dt));
    if let Some(r) = rot {
        f.fixed_view_mut::<3, 3>(3, 9).copy_from(&(r * -st.dt));
        f.fixed_view_mut::<3, 3>(6, 12).copy_from(&(r * -st.dt));
    }
    f
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // index loops read as the recursions
mod tests {
    use super::*;
    use crate::ekf::CovarianceMath;

    /// The backward pass equals the textbook RTS recursion on the same forward pass:
    /// `δ_k = C_k (δ_{k+1} + K_{k+1} y_{k+1})`, `C_k = P_k|k F_{k+1}^T P_{k+1|k}^{-1}`,
    /// `P_{k+1|k} = F P_k|k F^T + Q` (the filter's own prediction, recomputed here).
    #[test]
    fn backward_pass_equals_the_textbook_rts_recursion() {
        let path =
            footmark_testdata::shared_dir().join("data/pyshoe-vicon/2017-11-22-11-22-03.mat");
        let trial = footmark_io::read_pyshoe_mat(&path)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let n_s = 1500;
        let log = ImuLog::new(
            trial.log.t()[..n_s].to_vec(),
            trial.log.accel()[..n_s].to_vec(),
            trial.log.gyro()[..n_s].to_vec(),
            None,
        )
        .unwrap();
        let zv = &trial.zv["zv_shoe_opt"][..n_s];
        for covariance in [CovarianceMath::Block, CovarianceMath::Dense] {
            let cfg = EkfConfig {
                covariance,
                ..EkfConfig::footmark()
            };
            let stances = zv.iter().filter(|&&z| z).count();
            let block = covariance == CovarianceMath::Block;
            let mut rec = Record::with_capacity(9, n_s, stances, false, block);
            let mut ekf = Ekf::new(cfg, initial_state(&log, zv, &cfg));
            ekf.set_initial_sample(log.accel()[0], log.gyro()[0]);
            rec.push_posterior(&ekf);
            for k in 1..n_s {
                let dt = log.t()[k] - log.t()[k - 1];
                ekf.step(dt, log.accel()[k], log.gyro()[k], zv[k], Some(&mut rec))
                    .unwrap();
            }
            // textbook RTS on the recorded forward pass
            let post = |k: usize| rec.posterior(k);
            let mut correction = vec![nalgebra::DVector::<f64>::zeros(9); n_s];
            for (u, up) in rec.updates.iter().enumerate() {
                let kmat = rec.gain(u);
                correction[up.index] = kmat * nalgebra::DVector::from_column_slice(up.y.as_slice());
            }
            let mut delta = vec![nalgebra::DVector::<f64>::zeros(9); n_s];
            for k in (0..n_s - 1).rev() {
                let st = &rec.steps[k];
                let f = transition(9, st, None);
                let mut q = DMatrix::zeros(9, 9);
                for i in 3..6 {
                    q[(i, i)] = (cfg.sigma_acc * st.dt).powi(2);
                }
                for i in 6..9 {
                    q[(i, i)] = (cfg.sigma_gyro * st.dt).powi(2);
                }
                let pk = post(k);
                let pred = &f * &pk * f.transpose() + q;
                let c = &pk * f.transpose() * pred.try_inverse().unwrap();
                delta[k] = c * (&delta[k + 1] + &correction[k + 1]);
            }
            let forward = rec.states.clone();
            let sm = backward(rec, log.t(), &cfg, &SmootherOptions::default());
            let mut worst = 0.0f64;
            for k in 0..n_s {
                let dp = sm.trajectory.states[k].p - forward[k].p;
                let dv = sm.trajectory.states[k].v - forward[k].v;
                for i in 0..3 {
                    worst = worst.max((dp[i] - delta[k][i]).abs());
                    worst = worst.max((dv[i] - delta[k][3 + i]).abs());
                }
            }
            let biggest = delta.iter().map(|d| d.amax()).fold(0.0, f64::max);
            assert!(biggest > 1e-3, "the smoother moved nothing ({biggest})");
            assert!(worst < 1e-9, "{covariance:?}: {worst} m vs textbook RTS");
        }
    }
}
