//! Training a [`ZvModel`]: truncated backpropagation through time over random windows of
//! the training recordings, Adam, gradient clipping; seeded, single-threaded and so
//! deterministic (the same trials, options and seed give the same weights bit for bit).

use super::features::{InputSet, Normaliser};
use super::model::{ZvModel, ZvModelError};
use super::net::LstmNet;
use nalgebra::DMatrix;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// One training recording: its inputs ([`InputSet::of_log`], not standardised) and the
/// target zero-velocity flag of each sample.
#[derive(Debug, Clone)]
pub struct TrainingTrial {
    /// A name for the training record.
    pub name: String,
    /// Inputs, `InputSet::len()` per sample.
    pub inputs: Vec<f32>,
    /// Target flag per sample (`true` = zero velocity).
    pub target: Vec<bool>,
}

/// The net's shape and the training schedule (times in samples of the training rate).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrainOptions {
    /// Inputs per sample.
    pub inputs: InputSet,
    /// Hidden units per layer.
    pub hidden: usize,
    /// LSTM layers.
    pub layers: usize,
    /// Look-ahead \[samples\]: the output after sample `k + lag` decides sample `k`.
    pub lag_samples: usize,
    /// Steps of a training window that count in the loss.
    pub steps: usize,
    /// Steps before them that only warm the state up.
    pub warmup: usize,
    /// Windows per batch.
    pub batch: usize,
    /// Passes over the data (an epoch = as many windows as the data has samples / steps).
    pub epochs: usize,
    /// Adam's step size at the start (decays by a cosine to a tenth).
    pub learning_rate: f64,
    /// Largest gradient norm (clipped beyond).
    pub clip: f64,
    /// Seed of the initial weights and the windows.
    pub seed: u64,
    /// Zero velocity where the probability exceeds this.
    pub probability: f64,
}

impl Default for TrainOptions {
    fn default() -> Self {
        Self {
            inputs: InputSet::Relative,
            hidden: 32,
            layers: 2,
            lag_samples: 20,
            steps: 200,
            warmup: 50,
            batch: 32,
            epochs: 30,
            learning_rate: 3e-3,
            clip: 1.0,
            seed: 1,
            probability: 0.5,
        }
    }
}

/// Per-epoch progress: the epoch (1-based) and its mean training loss.
pub type Progress<'a> = &'a mut dyn FnMut(usize, f64);

/// Trains a model on `trials`, all recorded at `rate_hz` \[Hz\]. `record` is stored as
/// the model's `training` (with the options added).
pub fn train(
    trials: &[TrainingTrial],
    rate_hz: f64,
    o: &TrainOptions,
    record: serde_json::Value,
    progress: Progress,
) -> Result<ZvModel, ZvModelError> {
    let n_in = o.inputs.len();
    let span = o.warmup + o.steps + o.lag_samples;
    if o.hidden == 0 || o.layers == 0 || o.steps == 0 || o.batch == 0 || o.epochs == 0 {
        return Err(ZvModelError::Training(
            "hidden, layers, steps, batch and epochs must be positive".into(),
        ));
    }
    if !(o.probability > 0.0 && o.probability < 1.0) {
        return Err(ZvModelError::Training(format!(
            "probability {} is not in (0, 1)",
            o.probability
        )));
    }
    for t in trials {
        if t.inputs.len() != t.target.len() * n_in {
            return Err(ZvModelError::Training(format!(
                "{}: {} inputs for {} targets",
                t.name,
                t.inputs.len(),
                t.target.len()
            )));
        }
    }
    let usable: Vec<&TrainingTrial> = trials.iter().filter(|t| t.target.len() > span).collect();
    if usable.is_empty() {
        return Err(ZvModelError::Training(format!(
            "no trial longer than a training window ({span} samples)"
        )));
    }
    let normaliser = Normaliser::fit(
        &usable.iter().map(|t| &t.inputs[..]).collect::<Vec<_>>(),
        n_in,
    );
    let data: Vec<Vec<f32>> = (usable.iter())
        .map(|t| {
            let mut x = t.inputs.clone();
            normaliser.apply(&mut x);
            x
        })
        .collect();
    // window starts drawn in proportion to each trial's number of starts
    let starts: Vec<usize> = usable.iter().map(|t| t.target.len() - span).collect();
    let total_starts: usize = starts.iter().sum();
    let samples: usize = usable.iter().map(|t| t.target.len()).sum();
    let batches_per_epoch = (samples / (o.steps * o.batch)).max(1);

    let mut rng = ChaCha8Rng::seed_from_u64(o.seed);
    let mut net = LstmNet::init(n_in, o.hidden, o.layers, &mut rng);
    let mut adam = Adam::new(&mut net);
    let len = o.warmup + o.steps + o.lag_samples;
    let cols = len * o.batch;
    let mut x = DMatrix::<f32>::zeros(n_in, cols);
    let mut target = vec![0.0f32; cols];
    let mut weight = vec![0.0f32; cols];
    let total = o.epochs * batches_per_epoch;
    let mut curve = Vec::with_capacity(o.epochs);
    for epoch in 0..o.epochs {
        let mut sum = 0.0;
        for b in 0..batches_per_epoch {
            for s in 0..o.batch {
                let mut r = rng.gen_range(0..total_starts);
                let mut ti = 0;
                while r >= starts[ti] {
                    r -= starts[ti];
                    ti += 1;
                }
                let (xs, tg) = (&data[ti], &usable[ti].target);
                for t in 0..len {
                    let j = r + t; // sample read at step t
                    let k = t * o.batch + s;
                    x.column_mut(k)
                        .copy_from_slice(&xs[j * n_in..(j + 1) * n_in]);
                    // step t decides sample j - lag
                    let decided = t >= o.warmup + o.lag_samples;
                    weight[k] = decided as u8 as f32;
                    target[k] = if decided {
                        tg[j - o.lag_samples] as u8 as f32
                    } else {
                        0.0
                    };
                }
            }
            let mut g = net.zeros_like();
            let loss = net.loss(&x, &target, &weight, o.batch, Some(&mut g));
            sum += loss;
            let step = epoch * batches_per_epoch + b;
            let lr = o.learning_rate
                * (0.1 + 0.45 * (1.0 + (std::f64::consts::PI * step as f64 / total as f64).cos()));
            adam.step(&mut net, &mut g, lr, o.clip);
        }
        let mean = sum / batches_per_epoch as f64;
        curve.push(mean);
        progress(epoch + 1, mean);
    }
    let mut training = record;
    if let serde_json::Value::Object(m) = &mut training {
        m.insert(
            "options".into(),
            serde_json::to_value(o).expect("options serialise"),
        );
        m.insert(
            "trials".into(),
            serde_json::Value::from(usable.iter().map(|t| t.name.clone()).collect::<Vec<_>>()),
        );
        m.insert("samples".into(), samples.into());
        m.insert("loss_per_epoch".into(), serde_json::Value::from(curve));
        m.insert("parameters".into(), net.parameters().into());
    }
    Ok(ZvModel {
        inputs: o.inputs,
        rate_hz,
        lag_samples: o.lag_samples,
        probability: o.probability,
        normaliser,
        net,
        training,
    })
}

/// Adam (Kingma and Ba) with bias correction and global-norm gradient clipping.
struct Adam {
    m: Vec<Vec<f32>>,
    v: Vec<Vec<f32>>,
    t: i32,
}

impl Adam {
    fn new(net: &mut LstmNet) -> Self {
        let shapes: Vec<usize> = net.slices_mut().iter().map(|s| s.len()).collect();
        Self {
            m: shapes.iter().map(|n| vec![0.0; *n]).collect(),
            v: shapes.iter().map(|n| vec![0.0; *n]).collect(),
            t: 0,
        }
    }

    fn step(&mut self, net: &mut LstmNet, g: &mut LstmNet, lr: f64, clip: f64) {
        let (b1, b2, eps) = (0.9f32, 0.999f32, 1e-8f32);
        self.t += 1;
        let grads = g.slices_mut();
        let norm: f64 = (grads.iter())
            .flat_map(|s| s.iter())
            .map(|v| (*v as f64) * (*v as f64))
            .sum::<f64>()
            .sqrt();
        let scale = if norm > clip {
            (clip / norm) as f32
        } else {
            1.0
        };
        let c1 = 1.0 - b1.powi(self.t);
        let c2 = 1.0 - b2.powi(self.t);
        let lr = lr as f32;
        for (((p, gs), m), v) in net
            .slices_mut()
            .into_iter()
            .zip(grads)
            .zip(&mut self.m)
            .zip(&mut self.v)
        {
            for k in 0..p.len() {
                let gk = gs[k] * scale;
                m[k] = b1 * m[k] + (1.0 - b1) * gk;
                v[k] = b2 * v[k] + (1.0 - b2) * gk * gk;
                p[k] -= lr * (m[k] / c1) / ((v[k] / c2).sqrt() + eps);
            }
        }
    }
}
