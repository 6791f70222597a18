//! Evaluation: confusion matrix with per-class and mean accuracy, k-fold cross-validation
//! and a grid search over `C` and `gamma`.

use super::matrix::FeatureMatrix;
use super::svm::{Svm, SvmError, SvmParams};
use rand::seq::SliceRandom;
use rand::SeedableRng;
use serde::Serialize;

/// Counts of (true class, predicted class); rows are true classes.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct ConfusionMatrix {
    /// Class names.
    pub classes: Vec<String>,
    /// `counts[true][predicted]`.
    pub counts: Vec<Vec<usize>>,
}

impl ConfusionMatrix {
    /// Tallies `truth` against `predicted` (labels `>= classes.len()` are ignored).
    pub fn new(classes: Vec<String>, truth: &[usize], predicted: &[usize]) -> Self {
        let n = classes.len();
        let mut counts = vec![vec![0; n]; n];
        for (&t, &p) in truth.iter().zip(predicted) {
            if t < n && p < n {
                counts[t][p] += 1;
            }
        }
        Self { classes, counts }
    }

    /// Share of correct predictions over all windows (0 when empty).
    pub fn accuracy(&self) -> f64 {
        let total: usize = self.counts.iter().flatten().sum();
        let diag: usize = (0..self.counts.len()).map(|i| self.counts[i][i]).sum();
        if total == 0 {
            0.0
        } else {
            diag as f64 / total as f64
        }
    }

    /// Per-class accuracy (recall): correct / windows of that class; `None` for a class
    /// without windows.
    pub fn per_class_accuracy(&self) -> Vec<Option<f64>> {
        self.counts
            .iter()
            .enumerate()
            .map(|(i, row)| {
                let n: usize = row.iter().sum();
                (n > 0).then(|| row[i] as f64 / n as f64)
            })
            .collect()
    }

    /// Mean of the per-class accuracies over classes that have windows (the paper's
    /// "mean accuracy").
    pub fn mean_accuracy(&self) -> f64 {
        let v: Vec<f64> = self.per_class_accuracy().into_iter().flatten().collect();
        if v.is_empty() {
            0.0
        } else {
            v.iter().sum::<f64>() / v.len() as f64
        }
    }
}

/// Fold of each row for k-fold cross-validation. With `groups` (e.g. the trial of each
/// window, so that overlapping windows of one trial never straddle folds) the distinct
/// groups are shuffled with `seed`, ordered by class (stable) and dealt to folds in turn;
/// otherwise the rows of each
/// class are shuffled and dealt (stratified folds).
pub fn fold_assignment(
    y: &[usize],
    groups: Option<&[usize]>,
    folds: usize,
    seed: u64,
) -> Vec<usize> {
    let folds = folds.max(2);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let mut fold = vec![0; y.len()];
    match groups {
        Some(g) => {
            // Groups are dealt per class (a group's class: the label of its first row) so
            // that every fold's training part keeps each class when possible.
            let mut distinct: Vec<(usize, usize)> = Vec::new();
            for (r, &gr) in g.iter().enumerate() {
                if !distinct.iter().any(|&(d, _)| d == gr) {
                    distinct.push((gr, y.get(r).copied().unwrap_or(0)));
                }
            }
            distinct.sort_unstable();
            distinct.shuffle(&mut rng);
            distinct.sort_by_key(|&(_, c)| c);
            let mut fold_of = Vec::with_capacity(distinct.len());
            for (i, &(gr, _)) in distinct.iter().enumerate() {
                fold_of.push((gr, i % folds));
            }
            for (r, gr) in g.iter().enumerate() {
                fold[r] = fold_of.iter().find(|(d, _)| d == gr).map_or(0, |&(_, f)| f);
            }
        }
        None => {
            let n_classes = y.iter().max().map_or(0, |m| m + 1);
            let mut next = 0;
            for c in 0..n_classes {
                let mut rows: Vec<usize> = (0..y.len()).filter(|&r| y[r] == c).collect();
                rows.shuffle(&mut rng);
                for r in rows {
                    fold[r] = next % folds;
                    next += 1;
                }
            }
        }
    }
    fold
}

/// Cross-validated accuracy (pooled over folds) of a C-SVC with `params` on normalised
/// rows `x`, labels `y`, folds from [`fold_assignment`]. Folds whose training part lacks
/// a class are skipped; `None` when no fold could be evaluated.
pub fn cross_validate(
    x: &FeatureMatrix,
    y: &[usize],
    n_classes: usize,
    fold: &[usize],
    params: &SvmParams,
) -> Result<Option<f64>, SvmError> {
    let k = fold.iter().max().map_or(0, |m| m + 1);
    let (mut correct, mut total) = (0usize, 0usize);
    for f in 0..k {
        let train: Vec<usize> = (0..y.len()).filter(|&r| fold[r] != f).collect();
        let test: Vec<usize> = (0..y.len()).filter(|&r| fold[r] == f).collect();
        let ytr: Vec<usize> = train.iter().map(|&r| y[r]).collect();
        let mut present = vec![false; n_classes];
        for &l in &ytr {
            if l < n_classes {
                present[l] = true;
            }
        }
        if test.is_empty() || present.iter().any(|p| !p) {
            continue;
        }
        let svm = Svm::train(&x.select(&train), &ytr, n_classes, params)?;
        let pred = svm.predict(&x.select(&test))?;
        correct += test.iter().zip(&pred).filter(|(&r, &p)| y[r] == p).count();
        total += test.len();
    }
    Ok((total > 0).then(|| correct as f64 / total as f64))
}

/// A grid of `C` and `gamma` values searched by k-fold cross-validation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GridSearch {
    /// Candidate `C` values.
    pub c: Vec<f64>,
    /// Candidate `gamma` values.
    pub gamma: Vec<f64>,
    /// Number of folds (>= 2).
    pub folds: usize,
    /// Seed of the fold shuffle.
    pub seed: u64,
}

/// Cross-validated accuracy of one grid cell.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GridCell {
    /// `C` of the cell.
    pub c: f64,
    /// `gamma` of the cell.
    pub gamma: f64,
    /// Pooled cross-validated accuracy (`None`: no fold could be evaluated).
    pub accuracy: Option<f64>,
}

/// Every cell and the best one (highest accuracy; ties to the first in grid order).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GridResult {
    /// Cells in order `C` outer, `gamma` inner.
    pub cells: Vec<GridCell>,
    /// The best cell.
    pub best: GridCell,
}

impl GridSearch {
    /// Runs the search on normalised rows `x` with labels `y`; `base` supplies the other
    /// SVM parameters.
    pub fn run(
        &self,
        x: &FeatureMatrix,
        y: &[usize],
        n_classes: usize,
        groups: Option<&[usize]>,
        base: &SvmParams,
    ) -> Result<GridResult, SvmError> {
        let fold = fold_assignment(y, groups, self.folds, self.seed);
        let mut cells = Vec::new();
        for &c in &self.c {
            for &gamma in &self.gamma {
                let p = SvmParams { c, gamma, ..*base };
                let accuracy = cross_validate(x, y, n_classes, &fold, &p)?;
                cells.push(GridCell { c, gamma, accuracy });
            }
        }
        let mut best = GridCell {
            c: base.c,
            gamma: base.gamma,
            accuracy: None,
        };
        for cell in &cells {
            if cell.accuracy.unwrap_or(-1.0) > best.accuracy.unwrap_or(-1.0) {
                best = *cell;
            }
        }
        Ok(GridResult { cells, best })
    }
}
