//! Pose-graph relaxation with a certificate of global optimality.
//!
//! Rotations: the chordal synchronisation problem min sum_e ||R_j - R_i R_ij||_F^2 over
//! SO(3)^n is relaxed to the SDP min tr(C Z) s.t. Z >= 0 (PSD), Z_ii = I_3, where
//! Z = X^T X, X = [R_1 ... R_n] (solved with clarabel). The SDP optimum is a lower bound
//! of the rotation cost; the rotations rounded from Z (top-3 eigenvectors, projected to
//! SO(3)) give an upper bound; the difference is the duality gap (zero: the rounded
//! rotations are globally optimal). Translations follow by linear least squares of
//! t_j = t_i + R_i t_ij with the origin marker fixed at 0.

use crate::chain::Edge;
use crate::error::{Result, SurveyError};
use crate::map::{MapMethod, Marker, MarkerMap, RelaxCertificate};
use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use nalgebra::{
    DMatrix, DVector, Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3,
};

/// The relaxation method: its origin (the marker fixed at the identity) and solver
/// tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseGraphRelaxation {
    /// Marker whose frame is the navigation frame.
    pub origin: u32,
    /// Absolute and relative duality-gap tolerance of the interior-point solver.
    pub tol_gap: f64,
    /// Iteration limit of the solver.
    pub max_iter: u32,
}

impl PoseGraphRelaxation {
    /// Relaxation anchored at `origin` with tight tolerances (1e-10).
    pub fn new(origin: u32) -> Self {
        PoseGraphRelaxation {
            origin,
            tol_gap: 1e-10,
            max_iter: 200,
        }
    }

    /// Solves the pose graph of `edges`: every marker's pose in the frame of the origin,
    /// with the certificate (map method `relaxed`, zero covariances).
    pub fn relax(&self, edges: &[Edge]) -> Result<MarkerMap> {
        let graph = Graph::new(edges, self.origin)?;
        // Connectivity check (and a clear error) via the chain.
        crate::chain::compound(edges, self.origin)?;
        let (sdp_cost, z) = self.solve_sdp(&graph, edges)?;
        let rots = round_rotations(&z, graph.ids.len(), graph.origin);
        let mut rounded_cost = 0.0;
        for e in edges {
            let (Some(i), Some(j)) = (graph.index(e.from), graph.index(e.to)) else {
                continue;
            };
            let r = e.t_from_to.rotation.to_rotation_matrix().into_inner();
            rounded_cost += (rots[j] - rots[i] * r).norm_squared();
        }
        let markers = graph.markers(&rots, &graph.translations(edges, &rots)?);
        let gap = rounded_cost - sdp_cost;
        Ok(MarkerMap {
            origin: self.origin,
            method: MapMethod::Relaxed,
            markers,
            loop_closure: None,
            residuals: Vec::new(),
            certificate: Some(RelaxCertificate {
                sdp_cost,
                rounded_cost,
                duality_gap: gap,
                relative_gap: gap / rounded_cost.abs().max(1e-12),
                edges: edges.len(),
            }),
        })
    }

    /// The SDP relaxation of the rotations: its optimal cost and the matrix Z (3n x 3n).
    fn solve_sdp(&self, g: &Graph, edges: &[Edge]) -> Result<(f64, DMatrix<f64>)> {
        let nn = 3 * g.ids.len();
        let nvar = nn * (nn + 1) / 2;
        let q = objective(g, edges, nvar);
        let constant = 6.0 * edges.len() as f64;
        let (a, b, neq) = constraints(g.ids.len());
        let p = CscMatrix::zeros((nvar, nvar));
        let cones = [
            SupportedConeT::ZeroConeT(neq),
            SupportedConeT::PSDTriangleConeT(nn),
        ];
        let settings = DefaultSettings {
            verbose: false,
            max_iter: self.max_iter,
            tol_gap_abs: self.tol_gap,
            tol_gap_rel: self.tol_gap,
            ..DefaultSettings::default()
        };
        let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings)
            .map_err(|e| SurveyError::Solver(format!("set-up failed: {e:?}")))?;
        solver.solve();
        let sol = &solver.solution;
        if !matches!(
            sol.status,
            SolverStatus::Solved | SolverStatus::AlmostSolved
        ) {
            return Err(SurveyError::Solver(format!(
                "clarabel stopped with status {:?}",
                sol.status
            )));
        }
        let z = DMatrix::from_fn(nn, nn, |r, c| sol.x[svec_index(r, c)]);
        Ok((constant + sol.obj_val, z))
    }
}

/// The markers of a pose graph, sorted by id, and the origin's index among them.
struct Graph {
    ids: Vec<u32>,
    origin: usize,
}

impl Graph {
    fn new(edges: &[Edge], origin: u32) -> Result<Self> {
        let mut ids: Vec<u32> = edges.iter().flat_map(|e| [e.from, e.to]).collect();
        ids.sort_unstable();
        ids.dedup();
        let Ok(o) = ids.binary_search(&origin) else {
            return Err(SurveyError::Graph(format!(
                "origin marker {origin} is not in any measurement"
            )));
        };
        Ok(Self { ids, origin: o })
    }

    fn index(&self, id: u32) -> Option<usize> {
        self.ids.binary_search(&id).ok()
    }

    /// Column of marker `k`'s translation among the unknowns (none for the origin).
    fn col(&self, k: usize) -> Option<usize> {
        let o = self.origin;
        if k < o {
            Some(3 * k)
        } else if k > o {
            Some(3 * (k - 1))
        } else {
            None
        }
    }

    /// Translations: unknowns t_k for k != origin, residual t_j - t_i - R_i t_e, by
    /// least squares.
    fn translations(&self, edges: &[Edge], rots: &[Matrix3<f64>]) -> Result<DVector<f64>> {
        let n = self.ids.len();
        let mut am = DMatrix::zeros(3 * edges.len(), 3 * (n - 1));
        let mut bv = DVector::zeros(3 * edges.len());
        for (r, e) in edges.iter().enumerate() {
            let (Some(i), Some(j)) = (self.index(e.from), self.index(e.to)) else {
                continue;
            };
            let rhs = rots[i] * e.t_from_to.translation.vector;
            for d in 0..3 {
                if let Some(c) = self.col(j) {
                    am[(3 * r + d, c + d)] += 1.0;
                }
                if let Some(c) = self.col(i) {
                    am[(3 * r + d, c + d)] -= 1.0;
                }
                bv[3 * r + d] = rhs[d];
            }
        }
        if n > 1 {
            am.svd(true, true)
                .solve(&bv, 1e-12)
                .map_err(|e| SurveyError::Solver(format!("translation least squares: {e}")))
        } else {
            Ok(DVector::zeros(0))
        }
    }

    /// The markers' poses from their rotations and the translation unknowns `t`.
    fn markers(&self, rots: &[Matrix3<f64>], t: &DVector<f64>) -> Vec<Marker> {
        self.ids
            .iter()
            .enumerate()
            .map(|(k, id)| {
                let tr = match self.col(k) {
                    Some(c) => Vector3::new(t[c], t[c + 1], t[c + 2]),
                    None => Vector3::zeros(),
                };
                Marker {
                    id: *id,
                    t_nav_marker: Isometry3::from_parts(
                        Translation3::from(tr),
                        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
                            rots[k],
                        )),
                    ),
                    covariance: Matrix3::zeros(),
                }
            })
            .collect()
    }
}

/// Index of `Z[r, c]` in the upper-triangle column-major vector of the SDP's variables.
fn svec_index(r: usize, c: usize) -> usize {
    let (r, c) = if r <= c { (r, c) } else { (c, r) };
    c * (c + 1) / 2 + r
}

/// Objective: sum_e (6 - 2 <R_e, Z_ij>) = 6 |E| + q^T x; returns q.
fn objective(g: &Graph, edges: &[Edge], nvar: usize) -> Vec<f64> {
    let mut q = vec![0.0; nvar];
    for e in edges {
        let (Some(i), Some(j)) = (g.index(e.from), g.index(e.to)) else {
            continue;
        };
        if i == j {
            continue;
        }
        let r = e.t_from_to.rotation.to_rotation_matrix().into_inner();
        for a in 0..3 {
            for b in 0..3 {
                // Z_ij[a, b] with block (i, j): upper triangle iff 3i+a <= 3j+b.
                q[svec_index(3 * i + a, 3 * j + b)] -= 2.0 * r[(a, b)];
            }
        }
    }
    q
}

/// Constraints of `n` markers: the zero cone (diagonal blocks = I) then the PSD cone (svec
/// of Z). Returns A, b and the number of equality rows.
fn constraints(n: usize) -> (CscMatrix<f64>, Vec<f64>, usize) {
    let nn = 3 * n;
    let nvar = nn * (nn + 1) / 2;
    let mut eq_rows: Vec<Option<(usize, f64)>> = vec![None; nvar];
    let mut neq = 0;
    for i in 0..n {
        for c in 0..3 {
            for r in 0..=c {
                eq_rows[svec_index(3 * i + r, 3 * i + c)] =
                    Some((neq, if r == c { 1.0 } else { 0.0 }));
                neq += 1;
            }
        }
    }
    let m = neq + nvar;
    let mut b = vec![0.0; m];
    let mut colptr = Vec::with_capacity(nvar + 1);
    let mut rowval = Vec::new();
    let mut nzval = Vec::new();
    colptr.push(0);
    let sqrt2 = std::f64::consts::SQRT_2;
    for c in 0..nn {
        for r in 0..=c {
            let k = svec_index(r, c);
            if let Some((row, val)) = eq_rows[k] {
                rowval.push(row);
                nzval.push(1.0);
                b[row] = val;
            }
            rowval.push(neq + k);
            nzval.push(if r == c { -1.0 } else { -sqrt2 });
            colptr.push(rowval.len());
        }
    }
    (CscMatrix::new(m, nvar, colptr, rowval, nzval), b, neq)
}

/// Rounding: X = sqrt(L3) V3^T from the top three eigenpairs of `z`, each 3x3 block
/// projected to SO(3), then all turned so the origin's (index `o`) is the identity.
fn round_rotations(z: &DMatrix<f64>, n: usize, o: usize) -> Vec<Matrix3<f64>> {
    let nn = 3 * n;
    let eig = z.clone().symmetric_eigen();
    let mut order: Vec<usize> = (0..nn).collect();
    order.sort_by(|&x, &y| eig.eigenvalues[y].total_cmp(&eig.eigenvalues[x]));
    let mut x = DMatrix::zeros(3, nn);
    for (row, &k) in order.iter().take(3).enumerate() {
        let s = eig.eigenvalues[k].max(0.0).sqrt();
        for c in 0..nn {
            x[(row, c)] = s * eig.eigenvectors[(c, k)];
        }
    }
    let block =
        |x: &DMatrix<f64>, i: usize| -> Matrix3<f64> { Matrix3::from_fn(|r, c| x[(r, 3 * i + c)]) };
    let det_sum: f64 = (0..n).map(|i| block(&x, i).determinant()).sum();
    if det_sum < 0.0 {
        x = -x;
    }
    let mut rots: Vec<Matrix3<f64>> = (0..n).map(|i| project_so3(&block(&x, i))).collect();
    let r0t = rots[o].transpose();
    for r in &mut rots {
        *r = r0t * *r;
    }
    rots
}

/// The rotation nearest to `m` in the Frobenius norm (U diag(1,1,det) V^T).
pub fn project_so3(m: &Matrix3<f64>) -> Matrix3<f64> {
    let svd = m.svd(true, true);
    match (svd.u, svd.v_t) {
        (Some(u), Some(v_t)) => {
            let mut s = Matrix3::identity();
            if (u * v_t).determinant() < 0.0 {
                s[(2, 2)] = -1.0;
            }
            u * s * v_t
        }
        _ => Matrix3::identity(),
    }
}
