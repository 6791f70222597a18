//! Leave-one-trial-out evaluation: each trial classified by a model trained on the
//! others only, so that no trial's labels shape its own classifier.

use super::eval::ConfusionMatrix;
use super::matrix::FeatureMatrix;
use super::model::{FeatureSpec, Model, ModelError};
use super::svm::SvmParams;
use rayon::prelude::*;
use serde::Serialize;

/// The windows of one trial: raw features (of a [`FeatureSpec`]) and their labels.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialWindows {
    /// The trial's name.
    pub name: String,
    /// Raw features, one row per window.
    pub x: FeatureMatrix,
    /// Label of each window (index into the classes).
    pub y: Vec<usize>,
}

/// One held-out trial's result.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LotoTrial {
    /// The trial's name.
    pub name: String,
    /// Its windows, truth against the prediction of the model trained without it.
    pub confusion: ConfusionMatrix,
}

/// Every trial held out in turn.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LotoResult {
    /// Per trial, in the order given.
    pub trials: Vec<LotoTrial>,
    /// All windows of all trials pooled.
    pub pooled: ConfusionMatrix,
}

impl LotoResult {
    /// Mean over trials of each trial's accuracy (0 without trials).
    pub fn mean_trial_accuracy(&self) -> f64 {
        let n = self.trials.len().max(1) as f64;
        self.trials
            .iter()
            .map(|t| t.confusion.accuracy())
            .sum::<f64>()
            / n
    }
}

/// Trains, for each trial of `trials`, a [`Model`] with `spec` and `params` on the
/// windows of all the other trials and classifies the trial's windows with it. Fails
/// when a training set lacks a class or training fails.
pub fn leave_one_trial_out(
    classes: &[String],
    spec: FeatureSpec,
    trials: &[TrialWindows],
    params: &SvmParams,
) -> Result<LotoResult, ModelError> {
    let per: Vec<LotoTrial> = (0..trials.len())
        .into_par_iter()
        .map(|h| {
            let mut x = FeatureMatrix::new(spec.dim());
            let mut y = Vec::new();
            for (j, t) in trials.iter().enumerate() {
                if j != h {
                    x.append(&t.x);
                    y.extend_from_slice(&t.y);
                }
            }
            let model = Model::train(classes.to_vec(), spec, &x, &y, params)?;
            let pred = model.predict(&trials[h].x)?;
            Ok(LotoTrial {
                name: trials[h].name.clone(),
                confusion: ConfusionMatrix::new(classes.to_vec(), &trials[h].y, &pred),
            })
        })
        .collect::<Result<_, ModelError>>()?;
    let n = classes.len();
    let mut counts = vec![vec![0; n]; n];
    for t in &per {
        for (i, row) in t.confusion.counts.iter().enumerate() {
            for (j, c) in row.iter().enumerate() {
                counts[i][j] += c;
            }
        }
    }
    Ok(LotoResult {
        trials: per,
        pooled: ConfusionMatrix {
            classes: classes.to_vec(),
            counts,
        },
    })
}
