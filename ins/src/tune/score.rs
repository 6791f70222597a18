//! Precision, recall and F-beta of zero-velocity decisions against a truth.

use super::TuneError;
use serde::Serialize;

/// F-beta score `(1 + beta^2) P R / (beta^2 P + R)`; 0 when `P = R = 0`.
///
/// `beta2` is `beta^2` (the paper: 0.16 walking, 0.4 running); it is not checked here
/// (see [`Confusion::f_beta`] for a checked version).
pub fn f_beta(precision: f64, recall: f64, beta2: f64) -> f64 {
    let den = beta2 * precision + recall;
    if den > 0.0 {
        (1.0 + beta2) * precision * recall / den
    } else {
        0.0
    }
}

/// Sample counts of decisions against truth; positive = zero velocity (stationary).
/// Samples without truth are never counted.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct Confusion {
    /// Declared stationary and truly stationary.
    pub tp: u64,
    /// Declared stationary but moving.
    pub fp: u64,
    /// Declared moving but stationary.
    pub fn_: u64,
    /// Declared moving and moving.
    pub tn: u64,
}

impl Confusion {
    /// Counts decisions (`true` = stationary) against `truth` (`None` = excluded).
    pub fn count(decisions: &[bool], truth: &[Option<bool>]) -> Result<Self, TuneError> {
        if decisions.len() != truth.len() {
            return Err(TuneError::LengthMismatch {
                statistic: decisions.len(),
                truth: truth.len(),
            });
        }
        let mut c = Self::default();
        for (&d, t) in decisions.iter().zip(truth) {
            match (d, *t) {
                (_, None) => {}
                (true, Some(true)) => c.tp += 1,
                (true, Some(false)) => c.fp += 1,
                (false, Some(true)) => c.fn_ += 1,
                (false, Some(false)) => c.tn += 1,
            }
        }
        Ok(c)
    }

    /// Adds another set of counts (pooling trials sample-wise).
    pub fn add(&mut self, other: &Self) {
        self.tp += other.tp;
        self.fp += other.fp;
        self.fn_ += other.fn_;
        self.tn += other.tn;
    }

    /// Precision `TP / (TP + FP)`; 0 when nothing is declared stationary.
    pub fn precision(&self) -> f64 {
        ratio(self.tp, self.tp + self.fp)
    }

    /// Recall `TP / (TP + FN)`; 0 when nothing is truly stationary.
    pub fn recall(&self) -> f64 {
        ratio(self.tp, self.tp + self.fn_)
    }

    /// F-beta of these counts; fails on a `beta2` that is not positive and finite.
    pub fn f_beta(&self, beta2: f64) -> Result<f64, TuneError> {
        check_beta2(beta2)?;
        Ok(f_beta(self.precision(), self.recall(), beta2))
    }
}

pub(crate) fn check_beta2(beta2: f64) -> Result<(), TuneError> {
    if beta2.is_finite() && beta2 > 0.0 {
        Ok(())
    } else {
        Err(TuneError::BadBeta2(beta2))
    }
}

fn ratio(a: u64, b: u64) -> f64 {
    if b == 0 {
        0.0
    } else {
        a as f64 / b as f64
    }
}

/// One point of a precision-recall / F-beta curve: the scores of the decision
/// `statistic < gamma`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct OperatingPoint {
    /// Threshold on the detector statistic (same unit as the statistic; SHOE is unitless).
    pub gamma: f64,
    /// Precision in [0, 1].
    pub precision: f64,
    /// Recall in [0, 1].
    pub recall: f64,
    /// F-beta score in [0, 1] for the sweep's `beta2`.
    pub f_beta: f64,
    /// The underlying counts.
    pub counts: Confusion,
}
