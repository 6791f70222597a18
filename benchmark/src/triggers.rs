//! Trigger presses: reading them, checking them against the marker visit sequence, and
//! mapping them from the trigger's clock onto the IMU clock.
//!
//! The clock model is `t_imu = offset_s + (1 + drift) * t_trigger` \[s\]. When the clocks
//! differ and the offset (and drift) are unknown, they are estimated robustly from the
//! INS trajectory without using its frame: the horizontal distance the foot travelled
//! between presses, as a fraction of the distance between the first and the last press,
//! must equal the fraction of the route covered between the visited markers. That is
//! invariant to the trajectory's heading, origin and scale errors, so any detector's
//! trajectory can serve as the reference.

use crate::error::BenchError;
use nalgebra::Vector3;
use std::path::Path;

/// Reads a trigger file: one press time \[s\] per line, in the first column of a CSV with
/// an optional header (`t`); blank lines and lines starting with `#` are ignored.
/// Times must be finite and strictly increasing.
pub fn read_triggers(path: &Path) -> Result<Vec<f64>, BenchError> {
    let text = std::fs::read_to_string(path).map_err(|e| BenchError::io(path, e))?;
    parse_triggers(&text, path)
}

/// [`read_triggers`] on the text of a file (`path` only names it in errors; for fuzzing
/// and in-memory data). Press times \[s\] on the trigger clock.
pub fn parse_triggers(text: &str, path: &Path) -> Result<Vec<f64>, BenchError> {
    let mut out: Vec<f64> = Vec::new();
    let mut seen_data = false;
    for (i, raw) in text.lines().enumerate() {
        let line_no = i as u64 + 1;
        let line = raw.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let first = line.split(',').next().unwrap_or("").trim();
        let v: f64 = match first.parse() {
            Ok(v) => v,
            Err(_) if !seen_data && out.is_empty() && first.chars().any(|c| c.is_alphabetic()) => {
                seen_data = true; // a header line
                continue;
            }
            Err(_) => {
                return Err(BenchError::TriggerLine {
                    path: path.to_path_buf(),
                    line: line_no,
                    msg: format!("'{first}' is not a time in seconds"),
                })
            }
        };
        seen_data = true;
        if !v.is_finite() {
            return Err(BenchError::TriggerLine {
                path: path.to_path_buf(),
                line: line_no,
                msg: format!("time {v} is not finite"),
            });
        }
        if let Some(&prev) = out.last() {
            if v <= prev {
                return Err(BenchError::TriggerLine {
                    path: path.to_path_buf(),
                    line: line_no,
                    msg: format!("time {v} s is not after the previous press {prev} s"),
                });
            }
        }
        out.push(v);
    }
    if out.is_empty() {
        return Err(BenchError::TriggerLine {
            path: path.to_path_buf(),
            line: text.lines().count() as u64,
            msg: "no trigger presses".into(),
        });
    }
    Ok(out)
}

/// Checks that there is one press per visit. On a mismatch the error names both counts
/// and the most suspicious gap: the longest interval between presses when presses are
/// missing (a forgotten press), the shortest when there are too many (a double press).
pub fn check_count(presses: &[f64], visits: usize) -> Result<(), BenchError> {
    if presses.len() == visits {
        return Ok(());
    }
    let gaps: Vec<f64> = presses.windows(2).map(|w| w[1] - w[0]).collect();
    let gap = if gaps.is_empty() {
        "none (fewer than two presses)".to_string()
    } else {
        let med = median(&gaps);
        let pick = if presses.len() < visits {
            argmax(&gaps)
        } else {
            argmin(&gaps)
        };
        format!(
            "{:.3} s between press {} (t = {:.3} s) and press {} (t = {:.3} s), {:.2} times the median gap {:.3} s",
            gaps[pick],
            pick + 1,
            presses[pick],
            pick + 2,
            presses[pick + 1],
            gaps[pick] / med,
            med
        )
    };
    Err(BenchError::CountMismatch {
        presses: presses.len(),
        visits,
        gap,
    })
}

/// How the trigger clock relates to the IMU clock.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ClockMode {
    /// Same clock (the paper's: both recorded through ROS).
    Same,
    /// Estimate an offset.
    EstimateOffset,
    /// Estimate an offset and a drift (rate error).
    EstimateDrift,
}

/// A clock model `t_imu = offset_s + (1 + drift) * t_trigger` \[s\]; `drift` is a
/// dimensionless rate error (1e-6 = 1 ppm).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ClockModel {
    /// Offset \[s\].
    pub offset_s: f64,
    /// Rate error (dimensionless).
    pub drift: f64,
    /// Median absolute residual of the fit \[s\] (0 when not estimated).
    pub residual_s: f64,
}

impl ClockModel {
    /// The identity (same clock).
    pub fn identity() -> Self {
        Self {
            offset_s: 0.0,
            drift: 0.0,
            residual_s: 0.0,
        }
    }

    /// Maps a trigger time \[s\] to the IMU clock \[s\].
    pub fn apply(&self, t_trigger: f64) -> f64 {
        self.offset_s + (1.0 + self.drift) * t_trigger
    }
}

/// Cumulative route distance \[m\] at each visit: the visited markers' positions projected
/// onto `route` (a polyline in the map's xy plane) when given, else straight lines
/// between consecutive visited markers. Starts at 0 and never decreases.
pub fn route_distances(visited: &[Vector3<f64>], route: Option<&[[f64; 2]]>) -> Vec<f64> {
    let mut d = Vec::with_capacity(visited.len());
    let mut acc = 0.0;
    let arc = |p: &Vector3<f64>| route.filter(|r| r.len() >= 2).map(|r| arc_length_on(r, p));
    for (k, p) in visited.iter().enumerate() {
        if k > 0 {
            let q = &visited[k - 1];
            acc += match (arc(q), arc(p)) {
                (Some(a), Some(b)) => (b - a).abs(),
                _ => (p.xy() - q.xy()).norm(),
            };
        }
        d.push(acc);
    }
    d
}

/// Arc length \[m\] along the polyline of the point of the polyline nearest to `p` (xy).
fn arc_length_on(route: &[[f64; 2]], p: &Vector3<f64>) -> f64 {
    let mut best = (f64::INFINITY, 0.0);
    let mut s0 = 0.0;
    for w in route.windows(2) {
        let a = nalgebra::Vector2::new(w[0][0], w[0][1]);
        let b = nalgebra::Vector2::new(w[1][0], w[1][1]);
        let ab = b - a;
        let len = ab.norm();
        let u = if len > 0.0 {
            ((p.xy() - a).dot(&ab) / (len * len)).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let q = a + ab * u;
        let dist = (p.xy() - q).norm();
        if dist < best.0 {
            best = (dist, s0 + u * len);
        }
        s0 += len;
    }
    best.1
}

/// Cumulative horizontal path length \[m\] of positions sampled at `t` \[s\].
#[derive(Debug, Clone)]
pub struct PathLength {
    t: Vec<f64>,
    s: Vec<f64>,
}

impl PathLength {
    /// Builds the curve from times \[s\] and navigation-frame positions \[m\] (only x, y are
    /// used). Non-finite positions add no length.
    pub fn new(t: &[f64], p: &[Vector3<f64>]) -> Self {
        let mut s = Vec::with_capacity(t.len());
        let mut acc = 0.0;
        for i in 0..t.len().min(p.len()) {
            if i > 0 {
                let d = (p[i].xy() - p[i - 1].xy()).norm();
                if d.is_finite() {
                    acc += d;
                }
            }
            s.push(acc);
        }
        Self {
            t: t[..s.len()].to_vec(),
            s,
        }
    }

    /// Path length \[m\] at time `t` \[s\], linearly interpolated, clamped at the ends.
    pub fn at(&self, t: f64) -> f64 {
        interp(&self.t, &self.s, t)
    }

    /// The first time \[s\] at which the path length reaches `s` \[m\] (clamped).
    pub fn time_at(&self, s: f64) -> f64 {
        interp_inverse(&self.t, &self.s, s)
    }

    fn span(&self) -> (f64, f64) {
        (
            self.t.first().copied().unwrap_or(0.0),
            self.t.last().copied().unwrap_or(0.0),
        )
    }
}

/// Estimates the clock model of `presses` [s, trigger clock] against a reference path
/// (`path`, IMU clock) and the route distances of the visits (`route_m`, one per press).
///
/// Offset: a grid search (10 ms) over the offsets that keep every press inside the log,
/// minimising the median absolute difference between travelled and route fractions.
/// Drift (when `mode` is [`ClockMode::EstimateDrift`]): each press is matched to the time
/// at which the travelled fraction equals its route fraction, and a Theil-Sen line
/// (median of pairwise slopes, then median intercept) is fitted to those pairs; two rounds.
pub fn estimate_clock(
    presses: &[f64],
    route_m: &[f64],
    path: &PathLength,
    mode: ClockMode,
) -> Result<ClockModel, BenchError> {
    if mode == ClockMode::Same {
        return Ok(ClockModel::identity());
    }
    let fit = ClockFit::new(presses, route_m, path)?;
    let best = fit.grid_offset()?;
    let mut model = if mode == ClockMode::EstimateDrift {
        fit.with_drift(best)
    } else {
        fit.with_offset(best)
    };
    model.residual_s = fit.residual(&model);
    Ok(model)
}

/// The presses, the reference path and the visits' route fractions of a clock estimate,
/// with the offsets \[s\] that keep every press inside the log.
struct ClockFit<'a> {
    /// Press times [s, trigger clock], at least 3.
    presses: &'a [f64],
    path: &'a PathLength,
    /// Route distance of each visit as a fraction of the last one's.
    frac: Vec<f64>,
    /// Smallest and largest offset \[s\] keeping the first and last press in the log.
    lo: f64,
    hi: f64,
}

impl<'a> ClockFit<'a> {
    /// Checks the inputs: one press per visit, at least 3, a route that covers distance and
    /// presses that fit into the log.
    fn new(presses: &'a [f64], route_m: &[f64], path: &'a PathLength) -> Result<Self, BenchError> {
        check_count(presses, route_m.len())?;
        let n = presses.len();
        if n < 3 {
            return Err(BenchError::Alignment(format!(
                "estimating the trigger clock needs at least 3 presses, found {n}"
            )));
        }
        let total = route_m[n - 1];
        if total <= 0.0 {
            return Err(BenchError::Alignment(
                "the visited markers cover no distance: cannot estimate the trigger clock".into(),
            ));
        }
        let frac: Vec<f64> = route_m.iter().map(|d| d / total).collect();
        let (t0, t1) = path.span();
        let lo = t0 - presses[0];
        let hi = t1 - presses[n - 1];
        if hi < lo {
            return Err(BenchError::Alignment(format!(
                "the presses span {:.3} s but the log only {:.3} s",
                presses[n - 1] - presses[0],
                t1 - t0
            )));
        }
        Ok(Self {
            presses,
            path,
            frac,
            lo,
            hi,
        })
    }

    /// Median absolute difference between travelled and route fractions under `model`
    /// (infinite when the path does not move between the first and last press).
    fn cost(&self, model: &ClockModel) -> f64 {
        let n = self.presses.len();
        let s: Vec<f64> = self
            .presses
            .iter()
            .map(|&t| self.path.at(model.apply(t)))
            .collect();
        let span = s[n - 1] - s[0];
        if span <= 0.0 {
            return f64::INFINITY;
        }
        let r: Vec<f64> = (0..n)
            .map(|k| ((s[k] - s[0]) / span - self.frac[k]).abs())
            .collect();
        median(&r)
    }

    /// The offset of least [`Self::cost`] on a 10 ms grid over `lo..=hi` (no drift).
    fn grid_offset(&self) -> Result<ClockModel, BenchError> {
        let (lo, hi) = (self.lo, self.hi);
        let step = 0.01;
        let steps = ((hi - lo) / step).ceil() as usize;
        let mut best = ClockModel {
            offset_s: lo,
            drift: 0.0,
            residual_s: 0.0,
        };
        let mut best_cost = f64::INFINITY;
        for i in 0..=steps {
            let m = ClockModel {
                offset_s: (lo + i as f64 * step).min(hi),
                drift: 0.0,
                residual_s: 0.0,
            };
            let c = self.cost(&m);
            if c < best_cost {
                best_cost = c;
                best = m;
            }
        }
        if !best_cost.is_finite() {
            return Err(BenchError::Alignment(
                "the reference trajectory does not move between the first and last press".into(),
            ));
        }
        Ok(best)
    }

    /// Per press, the IMU time \[s\] at which the path under `m` has covered the press's
    /// route fraction of its length between the first and the last press.
    fn matched(&self, m: &ClockModel) -> Vec<f64> {
        let n = self.presses.len();
        let s0 = self.path.at(m.apply(self.presses[0]));
        let s1 = self.path.at(m.apply(self.presses[n - 1]));
        self.frac
            .iter()
            .map(|f| self.path.time_at(s0 + f * (s1 - s0)))
            .collect()
    }

    /// Offset and drift: two rounds of a Theil-Sen line through the matched times.
    fn with_drift(&self, mut model: ClockModel) -> ClockModel {
        for _ in 0..2 {
            let tau = self.matched(&model);
            let (a, b) = theil_sen(self.presses, &tau);
            model = ClockModel {
                offset_s: a,
                drift: b - 1.0,
                residual_s: 0.0,
            };
        }
        model
    }

    /// Offset only: the median difference between matched and press times.
    fn with_offset(&self, mut model: ClockModel) -> ClockModel {
        let tau = self.matched(&model);
        let d: Vec<f64> = self.presses.iter().zip(&tau).map(|(t, u)| u - t).collect();
        model.offset_s = median(&d);
        model
    }

    /// Median absolute difference \[s\] between mapped presses and matched times.
    fn residual(&self, model: &ClockModel) -> f64 {
        let tau = self.matched(model);
        let res: Vec<f64> = self
            .presses
            .iter()
            .zip(&tau)
            .map(|(&t, &u)| (model.apply(t) - u).abs())
            .collect();
        median(&res)
    }
}

/// Theil-Sen fit `y = a + b x`: b the median pairwise slope, a the median of y - b x.
pub fn theil_sen(x: &[f64], y: &[f64]) -> (f64, f64) {
    let mut slopes = Vec::new();
    for i in 0..x.len() {
        for j in i + 1..x.len() {
            if x[j] != x[i] {
                slopes.push((y[j] - y[i]) / (x[j] - x[i]));
            }
        }
    }
    let b = if slopes.is_empty() {
        1.0
    } else {
        median(&slopes)
    };
    let r: Vec<f64> = x.iter().zip(y).map(|(xi, yi)| yi - b * xi).collect();
    (median(&r), b)
}

/// Median of finite values (NaN-free input assumed; 0 for an empty slice).
pub(crate) fn median(v: &[f64]) -> f64 {
    if v.is_empty() {
        return 0.0;
    }
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let n = s.len();
    if n % 2 == 1 {
        s[n / 2]
    } else {
        0.5 * (s[n / 2 - 1] + s[n / 2])
    }
}

fn argmax(v: &[f64]) -> usize {
    (0..v.len())
        .max_by(|&a, &b| v[a].total_cmp(&v[b]))
        .unwrap_or(0)
}

fn argmin(v: &[f64]) -> usize {
    (0..v.len())
        .min_by(|&a, &b| v[a].total_cmp(&v[b]))
        .unwrap_or(0)
}

/// Linear interpolation of `y(x)` at `x0`, clamped at the ends; `x` increasing.
pub(crate) fn interp(x: &[f64], y: &[f64], x0: f64) -> f64 {
    let n = x.len().min(y.len());
    if n == 0 {
        return f64::NAN;
    }
    if x0 <= x[0] {
        return y[0];
    }
    if x0 >= x[n - 1] {
        return y[n - 1];
    }
    let i = x[..n].partition_point(|&v| v <= x0);
    let (xa, xb, ya, yb) = (x[i - 1], x[i], y[i - 1], y[i]);
    ya + (yb - ya) * (x0 - xa) / (xb - xa)
}

/// The first `x` at which the non-decreasing `y(x)` reaches `y0` (clamped).
fn interp_inverse(x: &[f64], y: &[f64], y0: f64) -> f64 {
    let n = x.len().min(y.len());
    if n == 0 {
        return f64::NAN;
    }
    if y0 <= y[0] {
        return x[0];
    }
    if y0 >= y[n - 1] {
        return x[n - 1];
    }
    let i = y[..n].partition_point(|&v| v < y0);
    let (xa, xb, ya, yb) = (x[i - 1], x[i], y[i - 1], y[i]);
    if yb > ya {
        xa + (xb - xa) * (y0 - ya) / (yb - ya)
    } else {
        xb
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A foot moving along the hallway route at a constant speed with stance pauses.
    fn hallway_path(speed: f64, rate: f64) -> (Vec<f64>, Vec<Vector3<f64>>, Vec<f64>) {
        let route = [[0.0, 0.0], [50.0, 0.0], [50.0, -20.0]];
        let markers: Vec<Vector3<f64>> = footmark_core::hallway::MARKERS.to_vec();
        let visits = [0, 1, 2, 3, 4, 5, 4, 3, 2, 1, 0];
        let visited: Vec<_> = visits.iter().map(|&i| markers[i]).collect();
        let d = route_distances(&visited, Some(&route));
        let total = 140.0;
        let pre = 3.0;
        let dur = total / speed + 2.0 * pre;
        let n = (dur * rate) as usize;
        let mut t = Vec::new();
        let mut p = Vec::new();
        for i in 0..n {
            let ti = i as f64 / rate + 1000.0;
            let s = ((ti - 1000.0 - pre) * speed).clamp(0.0, total);
            let q = if s <= 70.0 { s } else { 140.0 - s };
            let xy = if q <= 50.0 {
                (q, 0.0)
            } else {
                (50.0, -(q - 50.0))
            };
            t.push(ti);
            p.push(Vector3::new(xy.0, xy.1, 0.0));
        }
        let presses: Vec<f64> = d.iter().map(|dk| 1000.0 + pre + dk / speed).collect();
        (t, p, presses)
    }

    #[test]
    fn route_distances_follow_the_corner() {
        let v = vec![
            Vector3::new(45.0, 0.0, 0.0),
            Vector3::new(50.0, -10.0, 0.0),
            Vector3::new(45.0, 0.0, 0.0),
        ];
        let route = [[0.0, 0.0], [50.0, 0.0], [50.0, -20.0]];
        let d = route_distances(&v, Some(&route));
        assert!((d[1] - 15.0).abs() < 1e-12 && (d[2] - 30.0).abs() < 1e-12);
        let d = route_distances(&v, None);
        assert!((d[1] - 125f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn recovers_offset_and_drift() {
        let (t, p, presses) = hallway_path(1.4, 100.0);
        let path = PathLength::new(&t, &p);
        let route = [[0.0, 0.0], [50.0, 0.0], [50.0, -20.0]];
        let markers = [
            (0.0, 0.0),
            (15.0, 0.0),
            (30.0, 0.0),
            (45.0, 0.0),
            (50.0, -10.0),
            (50.0, -20.0),
        ];
        let visits = [0, 1, 2, 3, 4, 5, 4, 3, 2, 1, 0];
        let visited: Vec<_> = visits
            .iter()
            .map(|&i| Vector3::new(markers[i].0, markers[i].1, 0.0))
            .collect();
        let d = route_distances(&visited, Some(&route));
        // trigger clock: t_trig = (t_imu - 987.25) / (1 + 200e-6), one press 4 s late (outlier)
        let true_off = 987.25;
        let true_drift = 200e-6;
        let mut trig: Vec<f64> = presses
            .iter()
            .map(|&ti| (ti - true_off) / (1.0 + true_drift))
            .collect();
        trig[4] += 4.0;
        let m = estimate_clock(&trig, &d, &path, ClockMode::EstimateDrift).unwrap();
        assert!((m.offset_s - true_off).abs() < 0.1, "{m:?}");
        assert!((m.drift - true_drift).abs() < 2e-4, "{m:?}");
        // offset only: the drift over ~110 s is 22 ms, inside the tolerance
        let m = estimate_clock(&trig, &d, &path, ClockMode::EstimateOffset).unwrap();
        assert!((m.offset_s - true_off).abs() < 0.1, "{m:?}");
        // the outlier press maps to within its 4 s error, others within 0.1 s
        for (k, (&tt, &ti)) in trig.iter().zip(&presses).enumerate() {
            let e = (m.apply(tt) - ti).abs();
            if k == 4 {
                assert!((e - 4.0).abs() < 0.2);
            } else {
                assert!(e < 0.1, "press {k}: {e}");
            }
        }
    }

    #[test]
    fn same_clock_is_identity() {
        let path = PathLength::new(&[0.0, 1.0], &[Vector3::zeros(), Vector3::x()]);
        let m = estimate_clock(&[0.5], &[0.0], &path, ClockMode::Same).unwrap();
        assert_eq!(m.apply(3.25), 3.25);
    }

    #[test]
    fn count_mismatch_names_counts_and_gap() {
        // 11 visits, the press at 50 s forgotten
        let presses = [0.0, 10.0, 20.0, 30.0, 40.0, 60.0, 70.0, 80.0, 90.0, 100.0];
        let e = check_count(&presses, 11).unwrap_err().to_string();
        assert_eq!(
            e,
            "10 trigger presses but the visit sequence has 11 markers; most suspicious gap: \
             20.000 s between press 5 (t = 40.000 s) and press 6 (t = 60.000 s), 2.00 times the median gap 10.000 s"
        );
        // a double press
        let presses = [0.0, 10.0, 10.3, 20.0];
        let e = check_count(&presses, 3).unwrap_err().to_string();
        assert!(e.starts_with("4 trigger presses but the visit sequence has 3 markers"));
        assert!(
            e.contains("0.300 s between press 2 (t = 10.000 s) and press 3"),
            "{e}"
        );
    }

    #[test]
    fn reads_trigger_files_with_clear_errors() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("t.csv");
        std::fs::write(&p, "t\n1.5\n# comment\n\n2.5,x\n").unwrap();
        assert_eq!(read_triggers(&p).unwrap(), vec![1.5, 2.5]);
        std::fs::write(&p, "t\n1.5\nabc\n").unwrap();
        let e = read_triggers(&p).unwrap_err().to_string();
        assert_eq!(
            e,
            format!("{}: line 3: 'abc' is not a time in seconds", p.display())
        );
        std::fs::write(&p, "t\n1.5\n1.5\n").unwrap();
        let e = read_triggers(&p).unwrap_err().to_string();
        assert!(e.ends_with("line 3: time 1.5 s is not after the previous press 1.5 s"));
        std::fs::write(&p, "t\n").unwrap();
        assert!(read_triggers(&p)
            .unwrap_err()
            .to_string()
            .contains("no trigger presses"));
    }
}
