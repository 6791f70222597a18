//! The median sample period and the gaps of a stream of time stamps, exactly as
//! [`crate::ImuLog::median_period_s`] and [`crate::ImuLog::gaps`] give them, without
//! keeping the time stamps.
//!
//! The periods are counted by value (a sorted map from the period to its count), so the
//! memory grows with the number of *distinct* periods, not with the number of samples: a
//! handful for a sensor whose time stamps are multiples of its tick, a few thousand for
//! jittery ones; a stream whose every period is different (time stamps of random
//! fractions) costs about 40 bytes per sample.

use std::collections::BTreeMap;

/// Counts of the sample periods `t[i] - t[i-1]` \[s\] of a stream of strictly increasing
/// time stamps \[s\].
#[derive(Debug, Clone, Default)]
pub struct PeriodStats {
    /// Period (as its bits: positive floats order as their bits) -> count.
    counts: BTreeMap<u64, u64>,
    prev: Option<f64>,
    first: Option<f64>,
    n: u64,
    /// The last period and how many times in a row it came, not yet in `counts` (most
    /// periods repeat the previous one: one comparison instead of a map update).
    run: Option<(u64, u64)>,
}

impl PeriodStats {
    /// An empty count.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds the next time stamp \[s\] (after the previous one).
    pub fn push(&mut self, t: f64) {
        if let Some(p) = self.prev {
            let bits = (t - p).to_bits();
            match &mut self.run {
                Some((b, c)) if *b == bits => *c += 1,
                run => {
                    if let Some((b, c)) = run.take() {
                        *self.counts.entry(b).or_insert(0) += c;
                    }
                    *run = Some((bits, 1));
                }
            }
        } else {
            self.first = Some(t);
        }
        self.prev = Some(t);
        self.n += 1;
    }

    /// Time stamps pushed.
    pub fn samples(&self) -> u64 {
        self.n
    }

    /// Distinct periods seen (the memory this count uses).
    pub fn distinct_periods(&self) -> usize {
        self.merged().len()
    }

    /// The counts with the pending run added.
    fn merged(&self) -> std::borrow::Cow<'_, BTreeMap<u64, u64>> {
        match self.run {
            None => std::borrow::Cow::Borrowed(&self.counts),
            Some((b, c)) => {
                let mut m = self.counts.clone();
                *m.entry(b).or_insert(0) += c;
                std::borrow::Cow::Owned(m)
            }
        }
    }

    /// Last minus first time stamp \[s\] (0 before two samples).
    pub fn duration_s(&self) -> f64 {
        match (self.first, self.prev) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }

    /// The period of rank `r` (0-based) in sorted order.
    fn nth(counts: &BTreeMap<u64, u64>, r: u64) -> f64 {
        let mut seen = 0;
        for (&bits, &c) in counts {
            seen += c;
            if seen > r {
                return f64::from_bits(bits);
            }
        }
        f64::NAN
    }

    /// Median period \[s\], as [`crate::ImuLog::median_period_s`] (the mean of the two
    /// middle periods for an even count); NaN before two samples.
    pub fn median_period_s(&self) -> f64 {
        let m = self.n.saturating_sub(1);
        if m == 0 {
            return f64::NAN;
        }
        let counts = self.merged();
        let mid = m / 2;
        let upper = Self::nth(&counts, mid);
        if m % 2 == 1 {
            upper
        } else {
            0.5 * (Self::nth(&counts, mid - 1) + upper)
        }
    }

    /// Sample-rate estimate \[Hz\]: the inverse of the median period.
    pub fn rate_hz(&self) -> f64 {
        1.0 / self.median_period_s()
    }

    /// Number of gaps (periods longer than 1.5 median periods) and the longest of them
    /// \[s\] (0 when there is none), as [`crate::ImuLog::gaps`] finds them.
    pub fn gaps(&self) -> (usize, f64) {
        let limit = 1.5 * self.median_period_s();
        let mut count = 0;
        let mut largest = 0.0f64;
        for (&bits, &c) in self.merged().iter().rev() {
            let d = f64::from_bits(bits);
            if d > limit {
                count += c as usize;
                largest = largest.max(d);
            } else {
                break;
            }
        }
        (count, largest)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ImuLog;
    use nalgebra::Vector3;

    #[test]
    fn median_and_gaps_equal_the_logs() {
        for n in [2usize, 3, 10, 101, 1000] {
            let mut t: Vec<f64> = (0..n)
                .map(|i| i as f64 * 0.005 + ((i * 7919) % 13) as f64 * 1e-5)
                .collect();
            for (i, x) in t.iter_mut().enumerate() {
                if i > n / 2 {
                    *x += 0.03;
                }
                if i > 2 * n / 3 {
                    *x += 0.5;
                }
            }
            let z = vec![Vector3::zeros(); n];
            let log = ImuLog::new(t.clone(), z.clone(), z, None).unwrap();
            let mut p = PeriodStats::new();
            for &x in &t {
                p.push(x);
            }
            assert_eq!(
                p.median_period_s().to_bits(),
                log.median_period_s().to_bits()
            );
            let g = log.gaps();
            let largest = g.iter().map(|g| g.duration_s).fold(0.0, f64::max);
            assert_eq!(p.gaps(), (g.len(), largest), "n = {n}");
            assert_eq!(p.duration_s(), log.duration_s());
        }
    }
}
