//! A stacked LSTM with a logistic output: the recurrent net of the learned zero-velocity
//! detector, with its sample-by-sample forward pass (inference) and a batched forward and
//! backward pass over sequences (training by backpropagation through time).
//!
//! Layer `l` (inputs `x_t`, hidden state `h_t` and cell `c_t` of `H` units):
//!
//! ```text
//! z_t = W x_t + U h_{t-1} + b                 (4H rows: gates i, f, g, o in this order)
//! i = σ(z_i), f = σ(z_f), g = tanh(z_g), o = σ(z_o)
//! c_t = f ∘ c_{t-1} + i ∘ g,   h_t = o ∘ tanh(c_t)
//! ```
//!
//! and the output `p_t = σ(w_o · h_t + b_o)` of the last layer's state (the probability
//! of zero velocity). States start at zero. Single precision (`f32`) throughout.

use nalgebra::{DMatrix, DVector};
use rand::Rng;

/// One LSTM layer: input weights `w` (4H x I), recurrent weights `u` (4H x H), bias `b`
/// (4H), gates in the order i, f, g, o.
#[derive(Debug, Clone, PartialEq)]
pub struct LstmLayer {
    /// Input weights, 4H x I.
    pub w: DMatrix<f32>,
    /// Recurrent weights, 4H x H.
    pub u: DMatrix<f32>,
    /// Bias, 4H.
    pub b: DVector<f32>,
}

impl LstmLayer {
    /// Hidden units `H`.
    pub fn hidden(&self) -> usize {
        self.u.ncols()
    }

    /// Inputs `I`.
    pub fn inputs(&self) -> usize {
        self.w.ncols()
    }
}

/// The net: stacked LSTM layers and the logistic output over the last layer's state.
#[derive(Debug, Clone, PartialEq)]
pub struct LstmNet {
    /// The layers, input first.
    pub layers: Vec<LstmLayer>,
    /// Output weights (H of the last layer).
    pub w_out: DVector<f32>,
    /// Output bias.
    pub b_out: f32,
}

#[inline]
fn sigmoid(x: f32) -> f32 {
    1.0 / (1.0 + (-x).exp())
}

impl LstmNet {
    /// A net of `layers` layers of `hidden` units over `inputs` inputs, weights drawn
    /// uniformly from ±1/√H (forget-gate bias 1, other biases 0) from `rng`.
    pub fn init(inputs: usize, hidden: usize, layers: usize, rng: &mut impl Rng) -> Self {
        let s = 1.0 / (hidden as f32).sqrt();
        let mut draw = |r, c| DMatrix::from_fn(r, c, |_, _| rng.gen_range(-s..s));
        let layers = (0..layers)
            .map(|l| {
                let i = if l == 0 { inputs } else { hidden };
                let w = draw(4 * hidden, i);
                let u = draw(4 * hidden, hidden);
                let mut b = DVector::zeros(4 * hidden);
                b.rows_mut(hidden, hidden).fill(1.0);
                LstmLayer { w, u, b }
            })
            .collect();
        let w_out = draw(hidden, 1).column(0).into_owned();
        Self {
            layers,
            w_out,
            b_out: 0.0,
        }
    }

    /// Inputs per sample.
    pub fn inputs(&self) -> usize {
        self.layers[0].inputs()
    }

    /// Number of weights and biases.
    pub fn parameters(&self) -> usize {
        let l: usize = (self.layers.iter())
            .map(|l| l.w.len() + l.u.len() + l.b.len())
            .sum();
        l + self.w_out.len() + 1
    }

    /// The state of a fresh sequence (zeros), for [`LstmNet::step`].
    pub fn state(&self) -> LstmState {
        LstmState {
            h: (self.layers.iter())
                .map(|l| DVector::zeros(l.hidden()))
                .collect(),
            c: (self.layers.iter())
                .map(|l| DVector::zeros(l.hidden()))
                .collect(),
            z: DVector::zeros(4 * self.layers.iter().map(|l| l.hidden()).max().unwrap_or(0)),
            x: DVector::zeros(self.layers.iter().map(|l| l.hidden()).max().unwrap_or(0)),
        }
    }

    /// One time step: feeds `x` (one value per input) and returns the probability of the
    /// output class.
    pub fn step(&self, x: &[f32], st: &mut LstmState) -> f32 {
        for (l, layer) in self.layers.iter().enumerate() {
            let h_n = layer.hidden();
            let z = &mut st.z.as_mut_slice()[..4 * h_n];
            z.copy_from_slice(layer.b.as_slice());
            let input: &[f32] = if l == 0 { x } else { st.x.as_slice() };
            let n_in = layer.inputs();
            let w = layer.w.as_slice(); // column-major: column j = weights of input j
            for (j, &xj) in input[..n_in].iter().enumerate() {
                let col = &w[j * 4 * h_n..(j + 1) * 4 * h_n];
                for (zr, wr) in z.iter_mut().zip(col) {
                    *zr += wr * xj;
                }
            }
            let u = layer.u.as_slice();
            for (j, &hj) in st.h[l].as_slice().iter().enumerate() {
                let col = &u[j * 4 * h_n..(j + 1) * 4 * h_n];
                for (zr, ur) in z.iter_mut().zip(col) {
                    *zr += ur * hj;
                }
            }
            let (c, h) = (st.c[l].as_mut_slice(), st.h[l].as_mut_slice());
            for k in 0..h_n {
                let i = sigmoid(z[k]);
                let f = sigmoid(z[h_n + k]);
                let g = z[2 * h_n + k].tanh();
                let o = sigmoid(z[3 * h_n + k]);
                c[k] = f * c[k] + i * g;
                h[k] = o * c[k].tanh();
            }
            st.x.as_mut_slice()[..h_n].copy_from_slice(h);
        }
        let last = self.layers.len() - 1;
        sigmoid(self.w_out.dot(&st.h[last]) + self.b_out)
    }
}

/// The recurrent state of [`LstmNet::step`] (hidden and cell states per layer).
#[derive(Debug, Clone)]
pub struct LstmState {
    h: Vec<DVector<f32>>,
    c: Vec<DVector<f32>>,
    z: DVector<f32>,
    x: DVector<f32>,
}

/// Gradients of a loss with respect to every weight of an [`LstmNet`] (the same shapes).
pub type Grads = LstmNet;

impl LstmNet {
    /// A net of the same shape with every weight zero (gradient accumulator).
    pub fn zeros_like(&self) -> Self {
        Self {
            layers: (self.layers.iter())
                .map(|l| LstmLayer {
                    w: DMatrix::zeros(l.w.nrows(), l.w.ncols()),
                    u: DMatrix::zeros(l.u.nrows(), l.u.ncols()),
                    b: DVector::zeros(l.b.len()),
                })
                .collect(),
            w_out: DVector::zeros(self.w_out.len()),
            b_out: 0.0,
        }
    }

    /// Every weight as one mutable slice each (layers in order: w, u, b; then w_out,
    /// b_out), for an optimiser.
    pub fn slices_mut(&mut self) -> Vec<&mut [f32]> {
        let mut v: Vec<&mut [f32]> = Vec::new();
        for l in &mut self.layers {
            v.push(l.w.as_mut_slice());
            v.push(l.u.as_mut_slice());
            v.push(l.b.as_mut_slice());
        }
        v.push(self.w_out.as_mut_slice());
        v.push(std::slice::from_mut(&mut self.b_out));
        v
    }

    /// Mean binary cross-entropy of the outputs over a batch of `batch` sequences of
    /// `steps` steps, and (when `grads` is given) its gradient added to `grads`.
    ///
    /// `x`: inputs, I x (steps·batch), column `t·batch + s` = step `t` of sequence `s`;
    /// `target`, `weight`: one per column (target 0 or 1; weight 0 leaves the step out of
    /// the loss). The loss is `Σ weight·BCE / Σ weight`.
    pub fn loss(
        &self,
        x: &DMatrix<f32>,
        target: &[f32],
        weight: &[f32],
        batch: usize,
        grads: Option<&mut Grads>,
    ) -> f64 {
        let steps = x.ncols() / batch;
        debug_assert_eq!(steps * batch, x.ncols());
        let mut tapes: Vec<Tape> = Vec::with_capacity(self.layers.len());
        for (l, layer) in self.layers.iter().enumerate() {
            let input = if l == 0 { x } else { &tapes[l - 1].h };
            let tape = layer.forward(input, steps, batch);
            tapes.push(tape);
        }
        let top = &tapes[tapes.len() - 1].h;
        let y = self.w_out.transpose() * top; // 1 x TB
        let wsum: f64 = weight.iter().map(|&w| w as f64).sum();
        let norm = if wsum > 0.0 { wsum } else { 1.0 };
        let mut loss = 0.0f64;
        let mut dy = vec![0.0f32; y.ncols()];
        for k in 0..y.ncols() {
            let z = y[k] + self.b_out;
            let (t, w) = (target[k], weight[k]);
            if w == 0.0 {
                continue;
            }
            // BCE from the logit, stable: log(1 + e^z) - t z
            let l = z.max(0.0) - z * t + (-z.abs()).exp().ln_1p();
            loss += (w * l) as f64;
            dy[k] = (sigmoid(z) - t) * w / norm as f32;
        }
        let loss = loss / norm;
        let Some(g) = grads else {
            return loss;
        };
        let dy = DMatrix::from_row_slice(1, dy.len(), &dy);
        g.w_out += top * dy.transpose();
        g.b_out += dy.sum();
        let mut dh = &self.w_out * &dy; // H x TB
        for l in (0..self.layers.len()).rev() {
            let input = if l == 0 { x } else { &tapes[l - 1].h };
            let dx = self.layers[l].backward(&tapes[l], input, &dh, steps, batch, &mut g.layers[l]);
            dh = dx;
        }
        loss
    }
}

/// What a layer's forward pass keeps for its backward pass (columns as the inputs').
struct Tape {
    /// Activated gates i, f, g, o, 4H x TB.
    gates: DMatrix<f32>,
    /// Cell states, H x TB.
    c: DMatrix<f32>,
    /// tanh of the cell states, H x TB.
    tc: DMatrix<f32>,
    /// Hidden states (the layer's output), H x TB.
    h: DMatrix<f32>,
}

impl LstmLayer {
    fn forward(&self, x: &DMatrix<f32>, steps: usize, batch: usize) -> Tape {
        let h_n = self.hidden();
        let mut gates = &self.w * x; // 4H x TB
        for mut col in gates.column_iter_mut() {
            col += &self.b;
        }
        let tb = steps * batch;
        let mut c = DMatrix::<f32>::zeros(h_n, tb);
        let mut tc = DMatrix::<f32>::zeros(h_n, tb);
        let mut h = DMatrix::<f32>::zeros(h_n, tb);
        let mut uh = DMatrix::<f32>::zeros(4 * h_n, batch);
        for t in 0..steps {
            let cols = t * batch..(t + 1) * batch;
            if t > 0 {
                let h_prev = h.columns((t - 1) * batch, batch);
                uh.gemm(1.0, &self.u, &h_prev, 0.0);
            }
            for s in 0..batch {
                let k = cols.start + s;
                let z = &mut gates.as_mut_slice()[k * 4 * h_n..(k + 1) * 4 * h_n];
                if t > 0 {
                    for (zr, a) in z.iter_mut().zip(uh.column(s).iter()) {
                        *zr += a;
                    }
                }
                for r in 0..h_n {
                    z[r] = sigmoid(z[r]);
                    z[h_n + r] = sigmoid(z[h_n + r]);
                    z[2 * h_n + r] = z[2 * h_n + r].tanh();
                    z[3 * h_n + r] = sigmoid(z[3 * h_n + r]);
                }
                for r in 0..h_n {
                    let c_prev = if t > 0 { c[(r, k - batch)] } else { 0.0 };
                    let cv = z[h_n + r] * c_prev + z[r] * z[2 * h_n + r];
                    let tcv = cv.tanh();
                    c[(r, k)] = cv;
                    tc[(r, k)] = tcv;
                    h[(r, k)] = z[3 * h_n + r] * tcv;
                }
            }
        }
        Tape { gates, c, tc, h }
    }

    /// Adds this layer's gradients to `g` and returns the gradient with respect to its
    /// inputs (I x TB), given `dh`, the gradient with respect to its outputs.
    fn backward(
        &self,
        tape: &Tape,
        x: &DMatrix<f32>,
        dh: &DMatrix<f32>,
        steps: usize,
        batch: usize,
        g: &mut LstmLayer,
    ) -> DMatrix<f32> {
        let h_n = self.hidden();
        let tb = steps * batch;
        let mut dz = DMatrix::<f32>::zeros(4 * h_n, tb);
        let mut dh_next = DMatrix::<f32>::zeros(h_n, batch);
        let mut dc_next = DMatrix::<f32>::zeros(h_n, batch);
        for t in (0..steps).rev() {
            for s in 0..batch {
                let k = t * batch + s;
                let gt = tape.gates.column(k);
                let mut dzc = dz.column_mut(k);
                for r in 0..h_n {
                    let (i, f, gg, o) = (gt[r], gt[h_n + r], gt[2 * h_n + r], gt[3 * h_n + r]);
                    let tcv = tape.tc[(r, k)];
                    let dhv = dh[(r, k)] + dh_next[(r, s)];
                    let d_o = dhv * tcv;
                    let dc = dc_next[(r, s)] + dhv * o * (1.0 - tcv * tcv);
                    let c_prev = if t > 0 { tape.c[(r, k - batch)] } else { 0.0 };
                    dc_next[(r, s)] = dc * f;
                    dzc[r] = dc * gg * i * (1.0 - i);
                    dzc[h_n + r] = dc * c_prev * f * (1.0 - f);
                    dzc[2 * h_n + r] = dc * i * (1.0 - gg * gg);
                    dzc[3 * h_n + r] = d_o * o * (1.0 - o);
                }
            }
            let dzt = dz.columns(t * batch, batch);
            dh_next.gemm_tr(1.0, &self.u, &dzt, 0.0);
        }
        g.w.gemm(1.0, &dz, &x.transpose(), 1.0);
        if steps > 1 {
            let dz_later = dz.columns(batch, tb - batch);
            let h_earlier = tape.h.columns(0, tb - batch);
            g.u.gemm(1.0, &dz_later, &h_earlier.transpose(), 1.0);
        }
        for col in dz.column_iter() {
            g.b += col;
        }
        self.w.transpose() * dz
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn setup() -> (LstmNet, DMatrix<f32>, Vec<f32>, Vec<f32>, usize) {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let net = LstmNet::init(3, 4, 2, &mut rng);
        let (steps, batch) = (5, 2);
        let x = DMatrix::from_fn(3, steps * batch, |_, _| rng.gen_range(-1.0f32..1.0));
        let target: Vec<f32> = (0..steps * batch)
            .map(|k| (k % 3 == 0) as u8 as f32)
            .collect();
        let mut weight = vec![1.0f32; steps * batch];
        weight[0] = 0.0;
        (net, x, target, weight, batch)
    }

    /// Backpropagation through time against central finite differences of the loss, for
    /// every weight of a small two-layer net.
    #[test]
    fn gradient_matches_finite_differences() {
        let (net, x, target, weight, batch) = setup();
        let mut g = net.zeros_like();
        net.loss(&x, &target, &weight, batch, Some(&mut g));
        let mut probe = net.clone();
        let eps = 1e-2f32;
        let n_slices = g.slices_mut().len();
        let mut worst = 0.0f64;
        for si in 0..n_slices {
            let len = g.slices_mut()[si].len();
            for k in 0..len {
                let orig = probe.slices_mut()[si][k];
                probe.slices_mut()[si][k] = orig + eps;
                let lp = probe.loss(&x, &target, &weight, batch, None);
                probe.slices_mut()[si][k] = orig - eps;
                let lm = probe.loss(&x, &target, &weight, batch, None);
                probe.slices_mut()[si][k] = orig;
                let fd = (lp - lm) / (2.0 * eps as f64);
                let an = g.slices_mut()[si][k] as f64;
                let err = (fd - an).abs() / (fd.abs() + an.abs()).max(1e-2);
                worst = worst.max(err);
                assert!(
                    err < 2e-2,
                    "slice {si} index {k}: analytic {an}, numeric {fd}"
                );
            }
        }
        assert!(worst > 0.0);
    }

    /// The batched training pass and the step-by-step inference pass give the same
    /// probabilities.
    #[test]
    fn step_matches_batched_forward() {
        let (net, x, _, _, batch) = setup();
        let steps = x.ncols() / batch;
        for s in 0..batch {
            let mut st = net.state();
            for t in 0..steps {
                let k = t * batch + s;
                let xk: Vec<f32> = x.column(k).iter().copied().collect();
                let p = net.step(&xk, &mut st);
                // loss of a single column with target 1 is -ln p
                let mut w = vec![0.0f32; x.ncols()];
                w[k] = 1.0;
                let l = net.loss(&x, &vec![1.0; x.ncols()], &w, batch, None);
                assert!(
                    (l - (-(p as f64).ln())).abs() < 1e-5,
                    "t {t} s {s}: {l} vs {p}"
                );
            }
        }
    }
}
