//! The 9x9 error covariance as six 3x3 blocks (upper triangle), propagated with the block
//! structure of the transition matrix
//! `F = [[I, dt I, 0], [0, I, -dt [f]×], [0, 0, I]]`, `f` the navigation-frame specific force.

use super::{Correction, Step};
use nalgebra::{DMatrix, Matrix3, Vector3};

#[derive(Debug, Clone)]
pub(crate) struct BlockCov {
    pub pp: Matrix3<f64>,
    pub pv: Matrix3<f64>,
    pub pa: Matrix3<f64>,
    pub vv: Matrix3<f64>,
    pub va: Matrix3<f64>,
    pub aa: Matrix3<f64>,
}

/// Kalman gain blocks of a ZUPT (`K = [kp; kv; ka]`) and the inverse innovation
/// covariance, as the smoother needs them.
#[derive(Debug, Clone, Copy)]
pub(crate) struct BlockGain {
    pub kp: Matrix3<f64>,
    pub kv: Matrix3<f64>,
    pub ka: Matrix3<f64>,
    pub s_inv: Matrix3<f64>,
}

fn sym(m: Matrix3<f64>) -> Matrix3<f64> {
    (m + m.transpose()) * 0.5
}

impl BlockCov {
    pub fn diagonal(p: f64, v: f64, a: f64) -> Self {
        let z = Matrix3::zeros();
        Self {
            pp: Matrix3::from_diagonal_element(p),
            pv: z,
            pa: z,
            vv: Matrix3::from_diagonal_element(v),
            va: z,
            aa: Matrix3::from_diagonal_element(a),
        }
    }

    pub fn to_dense(&self) -> DMatrix<f64> {
        let mut m = DMatrix::zeros(9, 9);
        let blocks = [
            (0, 0, self.pp),
            (0, 3, self.pv),
            (0, 6, self.pa),
            (3, 3, self.vv),
            (3, 6, self.va),
            (6, 6, self.aa),
        ];
        for (r, c, b) in blocks {
            m.fixed_view_mut::<3, 3>(r, c).copy_from(&b);
            if r != c {
                m.fixed_view_mut::<3, 3>(c, r).copy_from(&b.transpose());
            }
        }
        m
    }

    /// `P = F P F^T + G Q G^T`; `qa = (sigma_acc dt)^2`, `qg = (sigma_gyro dt)^2` (isotropic
    /// noise, so the rotation in `G` cancels).
    pub fn propagate(&mut self, step: &Step, qa: f64, qg: f64) {
        let dt = step.dt;
        let s = step.f_nav.cross_matrix() * dt; // dt [f]x
                                                // A = F P (rows p and v; row a is unchanged)
        let a_pp = self.pp + self.pv.transpose() * dt;
        let a_pv = self.pv + self.vv * dt;
        let a_pa = self.pa + self.va * dt;
        let a_vv = self.vv - s * self.va.transpose();
        let a_va = self.va - s * self.aa;
        // P' = A F^T
        let st = s.transpose();
        self.pp = sym(a_pp + a_pv * dt);
        self.pv = a_pv - a_pa * st;
        self.pa = a_pa;
        self.vv = sym(a_vv - a_va * st + Matrix3::from_diagonal_element(qa));
        self.va = a_va;
        self.aa = sym(self.aa + Matrix3::from_diagonal_element(qg));
    }

    /// Velocity pseudo-measurement with innovation `z` \[m/s\] and noise variance `r2`:
    /// Joseph-form update; `None` when the innovation covariance is not positive definite.
    pub fn zupt(&mut self, z: &Vector3<f64>, r2: f64) -> Option<(Correction, BlockGain)> {
        let s = self.vv + Matrix3::from_diagonal_element(r2);
        let s_inv = spd_inverse(&s)?;
        let (vp, av) = (self.pv.transpose(), self.va.transpose());
        let kp = self.pv * s_inv;
        let kv = self.vv * s_inv;
        let ka = av * s_inv;
        let dx = Correction {
            p: kp * z,
            v: kv * z,
            att: ka * z,
            biases: None,
        };
        // C = (I - K H) P, rows i, columns j; N_ij = C_ij - C_iv K_j^T + r2 K_i K_j^T.
        let c_pp = self.pp - kp * vp;
        let c_pv = self.pv - kp * self.vv;
        let c_pa = self.pa - kp * self.va;
        let c_vv = self.vv - kv * self.vv;
        let c_va = self.va - kv * self.va;
        let c_av = av - ka * self.vv;
        let c_aa = self.aa - ka * self.va;
        let (kpt, kvt, kat) = (kp.transpose(), kv.transpose(), ka.transpose());
        self.pp = sym(c_pp - c_pv * kpt + kp * kpt * r2);
        self.pv = c_pv - c_pv * kvt + kp * kvt * r2;
        self.pa = c_pa - c_pv * kat + kp * kat * r2;
        self.vv = sym(c_vv - c_vv * kvt + kv * kvt * r2);
        self.va = c_va - c_vv * kat + kv * kat * r2;
        self.aa = sym(c_aa - c_av * kat + ka * kat * r2);
        Some((dx, BlockGain { kp, kv, ka, s_inv }))
    }
}

impl BlockCov {
    /// Scalar measurement of the position height (`H = e_z^T`) with innovation `y` \[m\] and
    /// noise variance `r2`: `K = P e_z / S`, `P ← P - S K K^T` (the optimal-gain form,
    /// equal to the Joseph form for this gain); the gain as the first column of 3x3
    /// blocks. `None` when `S` is not positive.
    pub fn height(&mut self, y: f64, r2: f64) -> Option<(Correction, BlockGain)> {
        let s = self.pp[(2, 2)] + r2;
        if !(s > 0.0 && s.is_finite()) {
            return None;
        }
        let kp = self.pp.column(2) / s;
        let kv = self.pv.row(2).transpose() / s;
        let ka = self.pa.row(2).transpose() / s;
        self.pp = sym(self.pp - kp * kp.transpose() * s);
        self.pv -= kp * kv.transpose() * s;
        self.pa -= kp * ka.transpose() * s;
        self.vv = sym(self.vv - kv * kv.transpose() * s);
        self.va -= kv * ka.transpose() * s;
        self.aa = sym(self.aa - ka * ka.transpose() * s);
        let first =
            |k: Vector3<f64>| Matrix3::from_columns(&[k, Vector3::zeros(), Vector3::zeros()]);
        let mut s_inv = Matrix3::zeros();
        s_inv[(0, 0)] = 1.0 / s;
        Some((
            Correction {
                p: kp * y,
                v: kv * y,
                att: ka * y,
                biases: None,
            },
            BlockGain {
                kp: first(kp),
                kv: first(kv),
                ka: first(ka),
                s_inv,
            },
        ))
    }
}

/// Inverse of a symmetric 3x3 matrix by its adjugate; `None` unless positive definite
/// (Sylvester's criterion on the leading minors).
fn spd_inverse(s: &Matrix3<f64>) -> Option<Matrix3<f64>> {
    let (a, b, c) = (s[(0, 0)], s[(0, 1)], s[(0, 2)]);
    let (d, e, f) = (s[(1, 1)], s[(1, 2)], s[(2, 2)]);
    let c00 = d * f - e * e;
    let c01 = c * e - b * f;
    let c02 = b * e - c * d;
    let det = a * c00 + b * c01 + c * c02;
    let minor2 = a * d - b * b;
    if !(a > 0.0 && minor2 > 0.0 && det > 0.0 && det.is_finite()) {
        return None;
    }
    let c11 = a * f - c * c;
    let c12 = b * c - a * e;
    let inv = 1.0 / det;
    Some(Matrix3::new(c00, c01, c02, c01, c11, c12, c02, c12, minor2) * inv)
}
