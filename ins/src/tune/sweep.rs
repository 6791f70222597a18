//! Threshold sweeps: precision, recall and F-beta at every distinct threshold (one sort)
//! or on a log grid, for one trial or several pooled sample-wise.

use super::score::check_beta2;
use super::{f_beta, Confusion, OperatingPoint, TuneError};
use serde::Serialize;

/// A logarithmic grid of thresholds `gamma` from `lo` to `hi` (both included).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LogGrid {
    /// Smallest threshold (> 0).
    pub lo: f64,
    /// Largest threshold (> lo).
    pub hi: f64,
    /// Number of thresholds (>= 2), evenly spaced in log10.
    pub points: usize,
}

impl LogGrid {
    /// The paper's range [1e2, 1e8], here with 100 points per decade (601 points).
    pub fn paper() -> Self {
        Self {
            lo: 1e2,
            hi: 1e8,
            points: 601,
        }
    }

    /// The thresholds, ascending; `lo` and `hi` exactly at the ends.
    pub fn gammas(&self) -> Result<Vec<f64>, TuneError> {
        let ok = self.lo.is_finite()
            && self.hi.is_finite()
            && self.lo > 0.0
            && self.hi > self.lo
            && self.points >= 2;
        if !ok {
            return Err(TuneError::BadGrid {
                lo: self.lo,
                hi: self.hi,
                points: self.points,
            });
        }
        let (a, b) = (self.lo.log10(), self.hi.log10());
        let last = self.points - 1;
        Ok((0..self.points)
            .map(|k| match k {
                0 => self.lo,
                k if k == last => self.hi,
                k => 10f64.powf(a + (b - a) * k as f64 / last as f64),
            })
            .collect())
    }
}

/// Detector statistic and zero-velocity truth of one or more trials, pooled sample-wise
/// and sorted once by statistic (O(N log N)); every query after that is O(log N) per
/// threshold. The decision is `statistic < gamma` = stationary.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// Statistic of the scored samples, ascending.
    sorted: Vec<f64>,
    /// `cum_pos[k]` = truly stationary samples among the first `k` of `sorted`.
    cum_pos: Vec<u32>,
    beta2: f64,
}

impl Sweep {
    /// A sweep of one trial: `statistic[i]` against `truth[i]` (`None` = excluded).
    pub fn new(statistic: &[f64], truth: &[Option<bool>], beta2: f64) -> Result<Self, TuneError> {
        Self::pooled([(statistic, truth)], beta2)
    }

    /// Several trials pooled sample-wise (e.g. all trials of one subject and motion).
    /// Fails on a length mismatch, a NaN statistic at a scored sample, a bad `beta2`, or
    /// when no sample has a truth.
    pub fn pooled<'a, I>(trials: I, beta2: f64) -> Result<Self, TuneError>
    where
        I: IntoIterator<Item = (&'a [f64], &'a [Option<bool>])>,
    {
        check_beta2(beta2)?;
        let mut pairs: Vec<(f64, bool)> = Vec::new();
        for (ti, (stat, truth)) in trials.into_iter().enumerate() {
            if stat.len() != truth.len() {
                return Err(TuneError::LengthMismatch {
                    statistic: stat.len(),
                    truth: truth.len(),
                });
            }
            pairs.reserve(stat.len());
            for (i, (&s, t)) in stat.iter().zip(truth).enumerate() {
                if let Some(zv) = *t {
                    if s.is_nan() {
                        return Err(TuneError::NanStatistic {
                            trial: ti,
                            index: i,
                        });
                    }
                    pairs.push((s, zv));
                }
            }
        }
        if pairs.is_empty() {
            return Err(TuneError::NothingToScore);
        }
        pairs.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        let mut cum_pos = Vec::with_capacity(pairs.len() + 1);
        let mut c = 0u32;
        cum_pos.push(0);
        for &(_, zv) in &pairs {
            c += u32::from(zv);
            cum_pos.push(c);
        }
        Ok(Self {
            sorted: pairs.into_iter().map(|p| p.0).collect(),
            cum_pos,
            beta2,
        })
    }

    /// `beta^2` of the F-beta scores.
    pub fn beta2(&self) -> f64 {
        self.beta2
    }

    /// Number of scored samples (with a truth).
    pub fn scored(&self) -> usize {
        self.sorted.len()
    }

    /// Number of truly stationary scored samples.
    pub fn stationary(&self) -> usize {
        self.cum_pos[self.sorted.len()] as usize
    }

    /// Scores of the decision `statistic < gamma`.
    pub fn at(&self, gamma: f64) -> OperatingPoint {
        let k = self.sorted.partition_point(|&v| v < gamma);
        self.point(k, gamma)
    }

    fn point(&self, k: usize, gamma: f64) -> OperatingPoint {
        let n = self.sorted.len() as u64;
        let pos = u64::from(self.cum_pos[n as usize]);
        let tp = u64::from(self.cum_pos[k]);
        let fp = k as u64 - tp;
        let counts = Confusion {
            tp,
            fp,
            fn_: pos - tp,
            tn: n - pos - fp,
        };
        let (precision, recall) = (counts.precision(), counts.recall());
        OperatingPoint {
            gamma,
            precision,
            recall,
            f_beta: f_beta(precision, recall, self.beta2),
            counts,
        }
    }

    /// Calls `f(k, gamma)` for every distinct operating point: `gamma` = each distinct
    /// statistic value (declaring the `k` samples strictly below it stationary), then the
    /// float just above the largest value (all stationary) when that value is finite.
    fn for_each_exact(&self, mut f: impl FnMut(usize, f64)) {
        let s = &self.sorted;
        for k in 0..s.len() {
            if k == 0 || s[k] != s[k - 1] {
                f(k, s[k]);
            }
        }
        if let Some(&last) = s.last() {
            if last.is_finite() {
                f(s.len(), next_up(last));
            }
        }
    }

    /// Precision, recall and F-beta at every distinct threshold, ascending in `gamma`.
    /// Any `gamma` in (previous distinct value, `gamma`] gives the same decisions.
    pub fn exact(&self) -> Vec<OperatingPoint> {
        let mut v = Vec::new();
        self.for_each_exact(|k, g| v.push(self.point(k, g)));
        v
    }

    /// The F-beta-optimal threshold over all distinct thresholds (the smallest `gamma`
    /// among equal maxima), without building the curve.
    pub fn optimum(&self) -> OperatingPoint {
        let mut best = self.point(0, self.sorted[0]);
        self.for_each_exact(|k, g| {
            let p = self.point(k, g);
            if p.f_beta > best.f_beta {
                best = p;
            }
        });
        best
    }

    /// Precision, recall and F-beta at each threshold of `grid`, ascending.
    pub fn grid(&self, grid: &LogGrid) -> Result<Vec<OperatingPoint>, TuneError> {
        Ok(grid.gammas()?.into_iter().map(|g| self.at(g)).collect())
    }

    /// The F-beta-optimal threshold of `grid` (the smallest among equal maxima).
    pub fn grid_optimum(&self, grid: &LogGrid) -> Result<OperatingPoint, TuneError> {
        let pts = self.grid(grid)?;
        let mut best = pts[0];
        for p in &pts[1..] {
            if p.f_beta > best.f_beta {
                best = *p;
            }
        }
        Ok(best)
    }
}

/// Writes a curve atomically as the curves CSV of [`footmark_io::write_curves_csv`]
/// (`gamma,precision,recall,f_beta`, one row per point, full precision), for the
/// precision-recall and F-beta plots.
pub fn write_curve_csv(path: &std::path::Path, points: &[OperatingPoint]) -> std::io::Result<()> {
    footmark_io::write_curves_csv(
        path,
        points.iter().map(|p| footmark_io::CurvePoint {
            gamma: p.gamma,
            precision: p.precision,
            recall: p.recall,
            f_beta: p.f_beta,
        }),
    )
}

/// The smallest float greater than a finite `x`.
fn next_up(x: f64) -> f64 {
    if x == 0.0 {
        f64::from_bits(1)
    } else if x > 0.0 {
        f64::from_bits(x.to_bits() + 1)
    } else {
        f64::from_bits(x.to_bits() - 1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn next_up_is_adjacent() {
        for x in [0.0, 1.0, -1.0, 1e300, -5e-324, 3.5] {
            let y = next_up(x);
            assert!(y > x);
            assert!((x + y) / 2.0 == x || (x + y) / 2.0 == y);
        }
    }

    #[test]
    fn grid_ends_are_exact() {
        let g = LogGrid::paper().gammas().unwrap();
        assert_eq!(g.len(), 601);
        assert_eq!(g[0], 1e2);
        assert_eq!(g[600], 1e8);
        assert!((g[100] - 1e3).abs() < 1e-9);
        assert!(LogGrid {
            lo: 1.0,
            hi: 1.0,
            points: 3
        }
        .gammas()
        .is_err());
    }
}
