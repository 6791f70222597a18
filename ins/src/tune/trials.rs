//! Tuning over a set of trials: per trial, pooled (one global gamma) and leave-one-out.

use super::{LogGrid, OperatingPoint, Sweep, TuneError};
use serde::Serialize;

/// How the optimum is searched: over every distinct threshold, or on a log grid.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Search {
    /// Every distinct statistic value ([`Sweep::optimum`]).
    Exact,
    /// The thresholds of a log grid ([`Sweep::grid_optimum`]).
    Grid(LogGrid),
}

impl Search {
    /// The optimum of `sweep` under this search.
    pub fn optimum(&self, sweep: &Sweep) -> Result<OperatingPoint, TuneError> {
        match self {
            Search::Exact => Ok(sweep.optimum()),
            Search::Grid(g) => sweep.grid_optimum(g),
        }
    }
}

/// One trial's detector statistic and zero-velocity truth.
#[derive(Debug, Clone)]
pub struct TrialScores {
    /// Trial name (for reports).
    pub name: String,
    /// Detector statistic per sample (its own unit).
    pub statistic: Vec<f64>,
    /// Truth per sample (`None` = excluded).
    pub truth: Vec<Option<bool>>,
}

/// The optimum of each trial on its own.
pub fn per_trial(
    trials: &[TrialScores],
    beta2: f64,
    search: Search,
) -> Result<Vec<OperatingPoint>, TuneError> {
    trials
        .iter()
        .map(|t| search.optimum(&Sweep::new(&t.statistic, &t.truth, beta2)?))
        .collect()
}

/// One optimum for all trials pooled sample-wise.
pub fn pooled(
    trials: &[TrialScores],
    beta2: f64,
    search: Search,
) -> Result<OperatingPoint, TuneError> {
    let s = Sweep::pooled(
        trials.iter().map(|t| (&t.statistic[..], &t.truth[..])),
        beta2,
    )?;
    search.optimum(&s)
}

/// For each trial, the optimum of all the *other* trials pooled (needs >= 2 trials; the
/// point's scores are those of the other trials, not of the held-out one).
pub fn leave_one_out(
    trials: &[TrialScores],
    beta2: f64,
    search: Search,
) -> Result<Vec<OperatingPoint>, TuneError> {
    (0..trials.len())
        .map(|held| {
            let s = Sweep::pooled(
                trials
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| *i != held)
                    .map(|(_, t)| (&t.statistic[..], &t.truth[..])),
                beta2,
            )?;
            search.optimum(&s)
        })
        .collect()
}
