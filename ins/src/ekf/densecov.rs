//! Dense covariance arithmetic (9 states, or 15 with biases): the reference for the block
//! version and the bias filter.

use super::{BiasConfig, Correction, Step};
use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

fn put(m: &mut DMatrix<f64>, r: usize, c: usize, b: &Matrix3<f64>) {
    m.fixed_view_mut::<3, 3>(r, c).copy_from(b);
}

/// `P = F P F^T + Q_d`.
pub(crate) fn propagate(
    p: &mut DMatrix<f64>,
    step: &Step,
    qa: f64,
    qg: f64,
    biases: Option<&BiasConfig>,
) {
    let n = p.nrows();
    let dt = step.dt;
    let mut f = DMatrix::identity(n, n);
    put(&mut f, 0, 3, &Matrix3::from_diagonal_element(dt));
    put(&mut f, 3, 6, &(step.f_nav.cross_matrix() * -dt));
    let mut q = DMatrix::zeros(n, n);
    put(&mut q, 3, 3, &Matrix3::from_diagonal_element(qa));
    put(&mut q, 6, 6, &Matrix3::from_diagonal_element(qg));
    if let (Some(b), true) = (biases, n == 15) {
        put(&mut f, 3, 9, &(step.rot * -dt));
        put(&mut f, 6, 12, &(step.rot * -dt));
        put(
            &mut q,
            9,
            9,
            &Matrix3::from_diagonal_element(b.accel_walk * b.accel_walk * dt),
        );
        put(
            &mut q,
            12,
            12,
            &Matrix3::from_diagonal_element(b.gyro_walk * b.gyro_walk * dt),
        );
    }
    let fp = &f * &*p;
    let mut np = &fp * f.transpose() + q;
    np = (&np + np.transpose()) * 0.5;
    *p = np;
}

/// Which 3 error states a pseudo-measurement observes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Observed {
    /// ZUPT: `H = [0 I 0 ...]` (velocity, columns 3..6).
    Velocity,
    /// ZARU: `H = [0 0 0 0 -I]` (gyroscope bias, columns 12..15; the measured rate minus
    /// the bias).
    GyroBias,
    /// Level floor: `H = e_z^T` (position z, column 2), a scalar measurement stored as the
    /// first row of a 3-row one (gain columns 1, 2 and the other entries of `S^-1` zero).
    Height,
}

impl Observed {
    /// First column and sign of the identity block of `H`.
    pub fn column_sign(self) -> (usize, f64) {
        match self {
            Observed::Velocity => (3, 1.0),
            Observed::GyroBias => (12, -1.0),
            Observed::Height => (2, 1.0),
        }
    }
}

/// Gain `K` (n x 3) and inverse innovation covariance of a dense update.
pub(crate) struct DenseGain {
    pub k: DMatrix<f64>,
    pub s_inv: Matrix3<f64>,
}

/// Joseph-form update with innovation `z` and noise variance `r2` of the 3 states
/// `what`; `None` when the innovation covariance is not positive definite.
pub(crate) fn update(
    p: &mut DMatrix<f64>,
    what: Observed,
    z: &Vector3<f64>,
    r2: f64,
) -> Option<(Correction, DenseGain)> {
    let n = p.nrows();
    let (col, sign) = what.column_sign();
    let mut h = DMatrix::zeros(3, n);
    h.fixed_view_mut::<3, 3>(0, col)
        .copy_from(&Matrix3::from_diagonal_element(sign));
    let r = DMatrix::from_diagonal_element(3, 3, r2);
    let s = &h * &*p * h.transpose() + &r;
    let s_inv = s.cholesky()?.inverse();
    let k = &*p * h.transpose() * &s_inv;
    let dx = &k * DVector::from_column_slice(z.as_slice());
    let ikh = DMatrix::identity(n, n) - &k * &h;
    let mut np = &ikh * &*p * ikh.transpose() + &k * r * k.transpose();
    np = (&np + np.transpose()) * 0.5;
    *p = np;
    let s_inv = Matrix3::from_iterator(s_inv.iter().copied());
    Some((correction(&dx), DenseGain { k, s_inv }))
}

/// The error-state correction `dx` (9 or 15 entries: position \[m\], velocity \[m/s\],
/// attitude \[rad\], and with 15 the accelerometer \[m/s^2\] and gyro \[rad/s\] biases).
fn correction(dx: &DVector<f64>) -> Correction {
    let v3 = |i: usize| Vector3::new(dx[i], dx[i + 1], dx[i + 2]);
    Correction {
        p: v3(0),
        v: v3(3),
        att: v3(6),
        biases: (dx.len() == 15).then(|| (v3(9), v3(12))),
    }
}

/// Joseph-form scalar update of the position height with innovation `y` \[m\] and noise
/// variance `r2`; the gain and inverse innovation covariance in the 3-row form of
/// [`Observed::Height`]. `None` when the innovation variance is not positive.
pub(crate) fn update_height(
    p: &mut DMatrix<f64>,
    y: f64,
    r2: f64,
) -> Option<(Correction, (Vector3<f64>, DenseGain))> {
    let n = p.nrows();
    let s = p[(2, 2)] + r2;
    if !(s > 0.0 && s.is_finite()) {
        return None;
    }
    let k = p.column(2).into_owned() / s;
    let dx = &k * y;
    let mut h = DMatrix::zeros(1, n);
    h[(0, 2)] = 1.0;
    let ikh = DMatrix::identity(n, n) - &k * &h;
    let mut np = &ikh * &*p * ikh.transpose() + &k * k.transpose() * r2;
    np = (&np + np.transpose()) * 0.5;
    *p = np;
    let mut k3 = DMatrix::zeros(n, 3);
    k3.column_mut(0).copy_from(&k);
    let mut s_inv = Matrix3::zeros();
    s_inv[(0, 0)] = 1.0 / s;
    Some((
        correction(&dx),
        (Vector3::new(y, 0.0, 0.0), DenseGain { k: k3, s_inv }),
    ))
}
