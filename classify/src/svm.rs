//! An RBF-kernel support vector machine: C-SVC trained by SMO with second-order working
//! set selection (Fan, Chen and Lin 2005, as libsvm) and an LRU kernel-column cache;
//! several classes by one-vs-one voting (as libsvm and scikit-learn's `SVC`).
//!
//! Kernel: `K(x, z) = exp(-gamma * |x - z|^2)` on feature vectors (dimensionless after
//! normalisation; `gamma` is in the inverse squared unit of the features).

use super::matrix::FeatureMatrix;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Parameters of the C-SVC (named as libsvm / scikit-learn).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SvmParams {
    /// Box constraint `C` (> 0): the penalty of a margin violation.
    pub c: f64,
    /// RBF kernel width `gamma` (> 0), in the inverse squared unit of the features.
    pub gamma: f64,
    /// Stopping tolerance on the maximal KKT violation (libsvm's `eps`, default 1e-3).
    pub tol: f64,
    /// Kernel storage \[MiB\] per binary problem (scikit-learn's default is 200; ours is
    /// 1024 so that 16 000 windows get the whole kernel matrix at once).
    pub cache_mib: usize,
    /// Iteration limit of one binary problem (0: no limit but libsvm's `max(10^7, 100 n)`).
    pub max_iter: usize,
}

impl Default for SvmParams {
    /// scikit-learn's defaults for `C` and `tol`, pyshoe's `gamma = 0.001`.
    fn default() -> Self {
        Self {
            c: 1.0,
            gamma: 1e-3,
            tol: 1e-3,
            cache_mib: 1024,
            max_iter: 0,
        }
    }
}

/// Why training or prediction cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SvmError {
    /// `C`, `gamma` or `tol` not finite and positive.
    #[error("SVM parameter {name} = {value} must be finite and > 0")]
    BadParam {
        /// The parameter's name (`C`, `gamma` or `tol`).
        name: &'static str,
        /// The refused value.
        value: f64,
    },
    /// Fewer than two classes have training samples.
    #[error("training needs samples of at least 2 classes, found {0}")]
    TooFewClasses(usize),
    /// A label outside `0..n_classes` or a length mismatch.
    #[error("label {label} at row {row} is not below the number of classes {n_classes}")]
    BadLabel {
        /// The training row (0-based) carrying the label.
        row: usize,
        /// The refused label.
        label: usize,
        /// The number of classes; labels must be below it.
        n_classes: usize,
    },
    /// Labels and rows differ in number.
    #[error("{rows} feature rows but {labels} labels")]
    LengthMismatch {
        /// Number of feature rows.
        rows: usize,
        /// Number of labels.
        labels: usize,
    },
    /// A feature vector of the wrong length at prediction.
    #[error("feature vector has {found} values, the model expects {expected}")]
    DimensionMismatch {
        /// Feature count the model was trained with.
        expected: usize,
        /// Feature count of the vector given.
        found: usize,
    },
    /// A class has no training sample.
    #[error("class {0} has no training sample")]
    EmptyClass(usize),
}

/// Dot product with 8 independent accumulators (lets the compiler vectorise).
#[inline]
pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f64; 8];
    let chunks = n / 8;
    for c in 0..chunks {
        let (x, y) = (&a[c * 8..c * 8 + 8], &b[c * 8..c * 8 + 8]);
        for k in 0..8 {
            acc[k] += x[k] * y[k];
        }
    }
    let mut s = 0.0;
    for k in chunks * 8..n {
        s += a[k] * b[k];
    }
    ((acc[0] + acc[4]) + (acc[1] + acc[5])) + ((acc[2] + acc[6]) + (acc[3] + acc[7])) + s
}

/// Single-precision dot product with 16 independent accumulators, summed in f64.
/// Uses AVX2 + FMA when the processor has them (checked at run time, once).
#[inline]
pub(crate) fn dot32(a: &[f32], b: &[f32]) -> f64 {
    #[cfg(target_arch = "x86_64")]
    {
        use std::sync::OnceLock;
        static HAS_AVX2_FMA: OnceLock<bool> = OnceLock::new();
        let fast = *HAS_AVX2_FMA.get_or_init(|| {
            std::arch::is_x86_feature_detected!("avx2")
                && std::arch::is_x86_feature_detected!("fma")
        });
        if fast {
            // SAFETY: the processor supports avx2 and fma (checked above), the only
            // requirement of calling a function compiled with these target features.
            return unsafe { dot32_avx2(a, b) };
        }
    }
    dot32_portable(a, b)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
fn dot32_avx2(a: &[f32], b: &[f32]) -> f64 {
    dot32_body::<true>(a, b)
}

fn dot32_portable(a: &[f32], b: &[f32]) -> f64 {
    dot32_body::<false>(a, b)
}

/// `FMA`: fused multiply-add (only where the hardware has it; else it is a slow call).
#[inline(always)]
fn dot32_body<const FMA: bool>(a: &[f32], b: &[f32]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut acc = [0.0f32; 32];
    let ca = a.chunks_exact(32);
    let cb = b.chunks_exact(32);
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..32 {
            acc[k] = if FMA {
                x[k].mul_add(y[k], acc[k])
            } else {
                acc[k] + x[k] * y[k]
            };
        }
    }
    let mut s: f64 = ra.iter().zip(rb).map(|(x, y)| f64::from(x * y)).sum();
    for v in acc {
        s += f64::from(v);
    }
    s
}

/// `exp(-gamma * |x - z|^2)` from the squared norms and the dot product.
#[inline]
fn rbf(gamma: f64, nx: f64, nz: f64, xz: f64) -> f64 {
    (-gamma * (nx + nz - 2.0 * xz).max(0.0)).exp()
}

/// One trained binary C-SVC: `f(x) = sum_i coef_i K(sv_i, x) - rho`, positive for the
/// first class of its pair.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BinarySolution {
    /// Row indices (into the training rows of the two classes) of the support vectors.
    pub sv_rows: Vec<usize>,
    /// `alpha_i * y_i` of each support vector.
    pub coef: Vec<f64>,
    /// Offset `rho` of the decision function.
    pub rho: f64,
    /// SMO iterations used.
    pub iterations: usize,
}

/// Kernel columns (f32, as libsvm's `Qfloat`): the whole kernel matrix, computed at once
/// with a blocked single-precision matrix product, when it fits in the cache budget;
/// otherwise an LRU cache of columns computed on demand.
struct KernelCache<'a> {
    x: &'a FeatureMatrix,
    rows: &'a [usize],
    norms: Vec<f64>,
    gamma: f64,
    full: Option<Vec<f32>>,
    cols: Vec<Option<Box<[f32]>>>,
    last_use: Vec<u64>,
    clock: u64,
    cached: usize,
    capacity: usize,
}

impl<'a> KernelCache<'a> {
    fn new(x: &'a FeatureMatrix, rows: &'a [usize], gamma: f64, cache_mib: usize) -> Self {
        let n = rows.len();
        let norms: Vec<f64> = rows
            .iter()
            .map(|&r| {
                let v = x.row(r);
                dot(v, v)
            })
            .collect();
        let bytes = cache_mib.max(1) * (1 << 20);
        let capacity = (bytes / (4 * n.max(1))).max(2);
        // The whole matrix pays n^2 exponentials up front: worth it for long feature
        // vectors (where a column costs n d multiply-adds), not for short ones.
        let full = (capacity >= n && n > 0 && x.dim() >= FULL_KERNEL_MIN_DIM)
            .then(|| full_kernel(x, rows, &norms, gamma));
        Self {
            x,
            rows,
            norms,
            gamma,
            full,
            cols: vec![None; n],
            last_use: vec![0; n],
            clock: 0,
            cached: 0,
            capacity,
        }
    }

    /// Makes sure column `i` is cached (evicting the least recently used one if full).
    fn ensure(&mut self, i: usize) {
        if self.full.is_some() {
            return;
        }
        self.clock += 1;
        self.last_use[i] = self.clock;
        if self.cols[i].is_some() {
            return;
        }
        if self.cached >= self.capacity {
            let victim = (0..self.cols.len())
                .filter(|&k| k != i && self.cols[k].is_some())
                .min_by_key(|&k| self.last_use[k]);
            if let Some(v) = victim {
                self.cols[v] = None;
                self.cached -= 1;
            }
        }
        let xi = self.x.row(self.rows[i]);
        let ni = self.norms[i];
        let (x, rows, norms, gamma) = (self.x, self.rows, &self.norms, self.gamma);
        let mut col = vec![0.0f32; rows.len()];
        let work = |(k, out): (usize, &mut f32)| {
            *out = rbf(gamma, ni, norms[k], dot(xi, x.row(rows[k]))) as f32;
        };
        if rows.len() * x.dim() > 200_000 {
            col.par_iter_mut()
                .enumerate()
                .with_min_len(64)
                .for_each(work);
        } else {
            col.iter_mut().enumerate().for_each(work);
        }
        self.cols[i] = Some(col.into_boxed_slice());
        self.cached += 1;
    }

    fn col(&self, i: usize) -> &[f32] {
        match &self.full {
            Some(f) => {
                let n = self.rows.len();
                &f[i * n..(i + 1) * n]
            }
            None => self.cols[i].as_deref().unwrap_or(&[]),
        }
    }
}

/// Feature length from which the whole kernel matrix is computed at once (when it fits).
const FULL_KERNEL_MIN_DIM: usize = 128;

/// The whole `n x n` RBF kernel matrix of `rows` (symmetric, row-major), from the Gram
/// matrix `X X^T` computed in single precision (matrixmultiply's blocked sgemm).
fn full_kernel(x: &FeatureMatrix, rows: &[usize], norms: &[f64], gamma: f64) -> Vec<f32> {
    let n = rows.len();
    let d = x.dim();
    let mut xt = nalgebra::DMatrix::<f32>::zeros(d, n);
    for (c, &r) in rows.iter().enumerate() {
        for (dst, &v) in xt.column_mut(c).iter_mut().zip(x.row(r)) {
            *dst = v as f32;
        }
    }
    let gram = xt.transpose() * &xt;
    // gram is column-major n x n and symmetric: column j is row j.
    let mut k: Vec<f32> = gram.as_slice().to_vec();
    drop(gram);
    k.par_chunks_mut(n.max(1)).enumerate().for_each(|(j, col)| {
        for (i, v) in col.iter_mut().enumerate() {
            *v = rbf(gamma, norms[i], norms[j], f64::from(*v)) as f32;
        }
    });
    k
}

/// Solves one binary C-SVC on `rows` of `x` with labels `y` (+1 / -1), by SMO.
/// `cache_mib` bounds the kernel storage; when the whole kernel matrix fits it is
/// computed at once (one matrix product), else columns are computed on demand.
pub(crate) fn solve_binary(
    x: &FeatureMatrix,
    rows: &[usize],
    y: &[i8],
    p: &SvmParams,
) -> BinarySolution {
    let mut smo = Smo::new(x, rows, y, p);
    let max_iter = if p.max_iter > 0 {
        p.max_iter
    } else {
        (100 * rows.len()).max(10_000_000)
    };
    let mut iter = 0;
    while iter < max_iter {
        let Some((i, gmax)) = smo.select_first() else {
            break;
        };
        let Some(j) = smo.select_second(i, gmax, p.tol) else {
            break;
        };
        iter += 1;
        smo.step(i, j);
    }
    smo.solution(rows, iter)
}

/// `K(x, x)` of the RBF kernel.
const QD: f64 = 1.0;
/// libsvm's floor of a non-positive curvature.
const TAU: f64 = 1e-12;

/// The state of libsvm's SMO on one binary problem: multipliers `alpha`, gradient `g`
/// of the dual objective, labels (+1 / -1) and the kernel columns.
struct Smo<'a> {
    c: f64,
    y: &'a [i8],
    yf: Vec<f64>,
    alpha: Vec<f64>,
    g: Vec<f64>,
    cache: KernelCache<'a>,
}

impl<'a> Smo<'a> {
    fn new(x: &'a FeatureMatrix, rows: &'a [usize], y: &'a [i8], p: &SvmParams) -> Self {
        let n = rows.len();
        Self {
            c: p.c,
            y,
            yf: y.iter().map(|&v| f64::from(v)).collect(),
            alpha: vec![0.0f64; n],
            g: vec![-1.0f64; n],
            cache: KernelCache::new(x, rows, p.gamma, p.cache_mib),
        }
    }

    #[inline]
    fn upper(&self, t: usize) -> bool {
        self.alpha[t] >= self.c
    }

    #[inline]
    fn lower(&self, t: usize) -> bool {
        self.alpha[t] <= 0.0
    }

    /// The first index of the working set (WSS 3 of Fan, Chen and Lin) and its
    /// `-y_i g_i`, `None` when no multiplier can grow.
    fn select_first(&self) -> Option<(usize, f64)> {
        let mut gmax = f64::NEG_INFINITY;
        let mut imax = usize::MAX;
        for t in 0..self.alpha.len() {
            let v = -self.yf[t] * self.g[t];
            let in_up = if self.y[t] > 0 {
                !self.upper(t)
            } else {
                !self.lower(t)
            };
            if in_up && v >= gmax {
                gmax = v;
                imax = t;
            }
        }
        (imax != usize::MAX).then_some((imax, gmax))
    }

    /// The second index of the working set for `i` (second-order gain), `None` when
    /// the optimality gap is below `tol` (or no index qualifies).
    #[allow(clippy::needless_range_loop)] // one index into five arrays, as libsvm's loop
    fn select_second(&mut self, i: usize, gmax: f64, tol: f64) -> Option<usize> {
        self.cache.ensure(i);
        let mut gmax2 = f64::NEG_INFINITY;
        let mut jmin = usize::MAX;
        let mut obj_min = f64::INFINITY;
        let ki = self.cache.col(i);
        for t in 0..self.alpha.len() {
            let in_low = if self.y[t] > 0 {
                !self.lower(t)
            } else {
                !self.upper(t)
            };
            if !in_low {
                continue;
            }
            let v = self.yf[t] * self.g[t];
            if v >= gmax2 {
                gmax2 = v;
            }
            let grad_diff = gmax + v;
            if grad_diff > 0.0 {
                // quad = K_ii + K_tt - 2 K_it
                let quad = QD + QD - 2.0 * f64::from(ki[t]);
                let quad = if quad > 0.0 { quad } else { TAU };
                let obj = -(grad_diff * grad_diff) / quad;
                if obj <= obj_min {
                    obj_min = obj;
                    jmin = t;
                }
            }
        }
        if gmax + gmax2 < tol || jmin == usize::MAX {
            None
        } else {
            Some(jmin)
        }
    }

    /// Optimises the pair `(i, j)` analytically and updates the gradient.
    fn step(&mut self, i: usize, j: usize) {
        self.cache.ensure(j);
        self.cache.ensure(i);
        let kij = f64::from(self.cache.col(i)[j]);
        let (old_ai, old_aj) = (self.alpha[i], self.alpha[j]);
        // Q_ij = y_i y_j K_ij
        let qij = self.yf[i] * self.yf[j] * kij;
        let pair = Pair {
            ai: old_ai,
            aj: old_aj,
            gi: self.g[i],
            gj: self.g[j],
            qij,
        };
        let (ai, aj) = if self.y[i] != self.y[j] {
            pair.opposite(self.c)
        } else {
            pair.same(self.c)
        };
        self.alpha[i] = ai;
        self.alpha[j] = aj;
        let dai = ai - old_ai;
        let daj = aj - old_aj;
        // G_t += Q_ti dA_i + Q_tj dA_j, with Q_ti = y_t y_i K_ti.
        let si = self.yf[i] * dai;
        let sj = self.yf[j] * daj;
        let (ki, kj) = (self.cache.col(i), self.cache.col(j));
        for t in 0..self.g.len() {
            self.g[t] += self.yf[t] * (si * f64::from(ki[t]) + sj * f64::from(kj[t]));
        }
    }

    /// The offset rho (libsvm's calculate_rho).
    fn rho(&self) -> f64 {
        let (mut ub, mut lb) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut nfree, mut sfree) = (0usize, 0.0f64);
        for t in 0..self.alpha.len() {
            let yg = self.yf[t] * self.g[t];
            if self.upper(t) {
                if self.y[t] < 0 {
                    ub = ub.min(yg);
                } else {
                    lb = lb.max(yg);
                }
            } else if self.lower(t) {
                if self.y[t] > 0 {
                    ub = ub.min(yg);
                } else {
                    lb = lb.max(yg);
                }
            } else {
                nfree += 1;
                sfree += yg;
            }
        }
        if nfree > 0 {
            sfree / nfree as f64
        } else {
            (ub + lb) / 2.0
        }
    }

    /// The support vectors (as indices into the training `rows`), their coefficients
    /// and rho, after `iterations` steps.
    fn solution(&self, rows: &[usize], iterations: usize) -> BinarySolution {
        let mut sv_rows = Vec::new();
        let mut coef = Vec::new();
        for (t, &a) in self.alpha.iter().enumerate() {
            if a > 0.0 {
                sv_rows.push(rows[t]);
                coef.push(a * self.yf[t]);
            }
        }
        BinarySolution {
            sv_rows,
            coef,
            rho: self.rho(),
            iterations,
        }
    }
}

/// The working pair of one SMO step before it: multipliers, gradients and
/// `qij = y_i y_j K_ij`.
#[derive(Clone, Copy)]
struct Pair {
    ai: f64,
    aj: f64,
    gi: f64,
    gj: f64,
    qij: f64,
}

impl Pair {
    /// The new `(alpha_i, alpha_j)` of opposite labels (`alpha_i - alpha_j` kept),
    /// clipped to the box `[0, c]`.
    fn opposite(self, c: f64) -> (f64, f64) {
        let quad = QD + QD + 2.0 * self.qij;
        let quad = if quad > 0.0 { quad } else { TAU };
        let delta = (-self.gi - self.gj) / quad;
        let diff = self.ai - self.aj;
        let (mut ai, mut aj) = (self.ai + delta, self.aj + delta);
        if diff > 0.0 {
            if aj < 0.0 {
                aj = 0.0;
                ai = diff;
            }
        } else if ai < 0.0 {
            ai = 0.0;
            aj = -diff;
        }
        if diff > 0.0 {
            if ai > c {
                ai = c;
                aj = c - diff;
            }
        } else if aj > c {
            aj = c;
            ai = c + diff;
        }
        (ai, aj)
    }

    /// The new `(alpha_i, alpha_j)` of equal labels (`alpha_i + alpha_j` kept), clipped
    /// to the box `[0, c]`.
    fn same(self, c: f64) -> (f64, f64) {
        let quad = QD + QD - 2.0 * self.qij;
        let quad = if quad > 0.0 { quad } else { TAU };
        let delta = (self.gi - self.gj) / quad;
        let sum = self.ai + self.aj;
        let (mut ai, mut aj) = (self.ai - delta, self.aj + delta);
        if sum > c {
            if ai > c {
                ai = c;
                aj = sum - c;
            }
        } else if aj < 0.0 {
            aj = 0.0;
            ai = sum;
        }
        if sum > c {
            if aj > c {
                aj = c;
                ai = sum - c;
            }
        } else if ai < 0.0 {
            ai = 0.0;
            aj = sum;
        }
        (ai, aj)
    }
}

/// A trained multi-class RBF SVM (one-vs-one). Support vectors shared by several binary
/// machines are stored once.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Svm {
    /// Number of classes (labels `0..n_classes`).
    pub n_classes: usize,
    /// Kernel width used in training.
    pub gamma: f64,
    /// Feature dimension.
    pub dim: usize,
    /// Support vectors, row-major `n_sv x dim`, in single precision (prediction speed).
    pub support: Vec<f32>,
    /// Class label of each support vector.
    pub sv_class: Vec<usize>,
    /// Squared norm of each support vector.
    pub sv_norm2: Vec<f64>,
    /// One binary machine per class pair `(a, b)`, `a < b`, in libsvm's order.
    pub pairs: Vec<PairMachine>,
}

/// The binary machine of one class pair: positive decision votes for `a`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PairMachine {
    /// First class (the positive side).
    pub a: usize,
    /// Second class.
    pub b: usize,
    /// Indices into [`Svm::support`] of this machine's support vectors.
    pub sv: Vec<usize>,
    /// `alpha_i * y_i` per support vector.
    pub coef: Vec<f64>,
    /// Offset `rho`.
    pub rho: f64,
    /// SMO iterations used in training.
    pub iterations: usize,
}

/// Refuses parameters that are not finite and positive, and labels that do not match
/// the rows of `x` or lie outside `0..n_classes`.
fn check_training(
    x: &FeatureMatrix,
    y: &[usize],
    n_classes: usize,
    p: &SvmParams,
) -> Result<(), SvmError> {
    for (name, value) in [("C", p.c), ("gamma", p.gamma), ("tol", p.tol)] {
        if !(value.is_finite() && value > 0.0) {
            return Err(SvmError::BadParam { name, value });
        }
    }
    if x.rows() != y.len() {
        return Err(SvmError::LengthMismatch {
            rows: x.rows(),
            labels: y.len(),
        });
    }
    if let Some((row, &label)) = y.iter().enumerate().find(|(_, &l)| l >= n_classes) {
        return Err(SvmError::BadLabel {
            row,
            label,
            n_classes,
        });
    }
    Ok(())
}

/// The training rows of each class, in row order; every class must have rows.
fn rows_by_class(y: &[usize], n_classes: usize) -> Result<Vec<Vec<usize>>, SvmError> {
    let mut by_class: Vec<Vec<usize>> = vec![Vec::new(); n_classes];
    for (r, &l) in y.iter().enumerate() {
        by_class[l].push(r);
    }
    let present = by_class.iter().filter(|v| !v.is_empty()).count();
    if present < 2 {
        return Err(SvmError::TooFewClasses(present));
    }
    if let Some(k) = by_class.iter().position(|v| v.is_empty()) {
        return Err(SvmError::EmptyClass(k));
    }
    Ok(by_class)
}

/// The distinct support vectors of all binary machines, in training-row order.
struct SupportSet {
    /// Index into `sv_class` of each training row that is a support vector.
    index_of: Vec<usize>,
    /// Row-major `n_sv x dim`, single precision.
    support: Vec<f32>,
    sv_class: Vec<usize>,
    sv_norm2: Vec<f64>,
}

impl SupportSet {
    fn of(x: &FeatureMatrix, y: &[usize], sols: &[BinarySolution]) -> Self {
        let mut is_sv = vec![false; x.rows()];
        for s in sols {
            for &r in &s.sv_rows {
                is_sv[r] = true;
            }
        }
        let mut set = Self {
            index_of: vec![usize::MAX; x.rows()],
            support: Vec::new(),
            sv_class: Vec::new(),
            sv_norm2: Vec::new(),
        };
        for r in 0..x.rows() {
            if is_sv[r] {
                set.index_of[r] = set.sv_class.len();
                let v = x.row(r);
                set.support.extend(v.iter().map(|&e| e as f32));
                set.sv_class.push(y[r]);
                let v32: Vec<f32> = v.iter().map(|&e| e as f32).collect();
                set.sv_norm2.push(dot32(&v32, &v32));
            }
        }
        set
    }
}

impl Svm {
    /// Trains a one-vs-one C-SVC on the rows of `x` with labels `y` in `0..n_classes`.
    /// Class pairs are solved in parallel (rayon); the result does not depend on the
    /// number of threads.
    pub fn train(
        x: &FeatureMatrix,
        y: &[usize],
        n_classes: usize,
        p: &SvmParams,
    ) -> Result<Self, SvmError> {
        check_training(x, y, n_classes, p)?;
        let by_class = rows_by_class(y, n_classes)?;
        let pairs: Vec<(usize, usize)> = (0..n_classes)
            .flat_map(|a| (a + 1..n_classes).map(move |b| (a, b)))
            .collect();
        let sols: Vec<BinarySolution> = pairs
            .par_iter()
            .map(|&(a, b)| {
                let rows: Vec<usize> = by_class[a].iter().chain(&by_class[b]).copied().collect();
                let yy: Vec<i8> = by_class[a]
                    .iter()
                    .map(|_| 1i8)
                    .chain(by_class[b].iter().map(|_| -1i8))
                    .collect();
                solve_binary(x, &rows, &yy, p)
            })
            .collect();
        let set = SupportSet::of(x, y, &sols);
        let pairs = pairs
            .iter()
            .zip(sols)
            .map(|(&(a, b), s)| PairMachine {
                a,
                b,
                sv: s.sv_rows.iter().map(|&r| set.index_of[r]).collect(),
                coef: s.coef,
                rho: s.rho,
                iterations: s.iterations,
            })
            .collect();
        Ok(Self {
            n_classes,
            gamma: p.gamma,
            dim: x.dim(),
            support: set.support,
            sv_class: set.sv_class,
            sv_norm2: set.sv_norm2,
            pairs,
        })
    }

    /// Number of distinct support vectors.
    pub fn n_support(&self) -> usize {
        self.sv_class.len()
    }

    fn check_dim(&self, v: &[f64]) -> Result<(), SvmError> {
        if v.len() != self.dim {
            Err(SvmError::DimensionMismatch {
                expected: self.dim,
                found: v.len(),
            })
        } else {
            Ok(())
        }
    }

    /// Decision values of every class pair for one feature vector (order of
    /// [`Svm::pairs`]); positive favours the pair's first class.
    pub fn decision(&self, v: &[f64]) -> Result<Vec<f64>, SvmError> {
        self.check_dim(v)?;
        let v32: Vec<f32> = v.iter().map(|&e| e as f32).collect();
        let nv = dot32(&v32, &v32);
        let k: Vec<f64> = self
            .support
            .chunks_exact(self.dim.max(1))
            .zip(&self.sv_norm2)
            .map(|(s, &ns)| rbf(self.gamma, ns, nv, dot32(s, &v32)))
            .collect();
        Ok(self
            .pairs
            .iter()
            .map(|m| {
                m.sv.iter()
                    .zip(&m.coef)
                    .map(|(&i, &c)| c * k[i])
                    .sum::<f64>()
                    - m.rho
            })
            .collect())
    }

    /// The predicted class of one feature vector: one-vs-one majority vote, ties to the
    /// lower class index (as libsvm).
    pub fn predict_one(&self, v: &[f64]) -> Result<usize, SvmError> {
        let d = self.decision(v)?;
        let mut votes = vec![0usize; self.n_classes];
        for (m, &dv) in self.pairs.iter().zip(&d) {
            if dv > 0.0 {
                votes[m.a] += 1;
            } else {
                votes[m.b] += 1;
            }
        }
        let mut best = 0;
        for (c, &n) in votes.iter().enumerate() {
            if n > votes[best] {
                best = c;
            }
        }
        Ok(best)
    }

    /// Predicted classes of every row of `x` (rows in parallel).
    pub fn predict(&self, x: &FeatureMatrix) -> Result<Vec<usize>, SvmError> {
        if x.rows() > 0 {
            self.check_dim(x.row(0))?;
        }
        (0..x.rows())
            .into_par_iter()
            .map(|r| self.predict_one(x.row(r)))
            .collect()
    }
}
