//! External trajectories as campaign variants: reading one trial's file (TUM or CSV
//! positions), putting it in footmark's z-up frame and on the IMU clock.
//!
//! The readers here are a minimal private copy until the project's trajectory reader
//! (`footmark score`'s) lands; they read positions only (orientation is not scored).

use crate::campaign::{ExternalTrajectory, TrajectoryFileFormat, ZAxis};
use crate::error::BenchError;
use crate::score::position_at;
use footmark_ins::{NavState, Trajectory};
use nalgebra::Vector3;
use std::path::Path;

/// Reads the external trajectory of trial `trial`: positions [m] in footmark's z-up
/// frame, times [s] on the file's clock plus the given offset (`clock_offset_s`).
pub fn read_external(e: &ExternalTrajectory, trial: &str) -> Result<Trajectory, BenchError> {
    let path = e.path_for(trial);
    let text = std::fs::read_to_string(&path).map_err(|err| BenchError::io(&path, err))?;
    let (t, p) = match e.format {
        TrajectoryFileFormat::Tum => parse_tum(&text, &path)?,
        TrajectoryFileFormat::Csv => parse_position_csv(&text, &path, e.rate_hz)?,
    };
    check_times(&t, &path)?;
    Ok(Trajectory {
        t: t.iter().map(|&x| x + e.clock_offset_s).collect(),
        states: p
            .into_iter()
            .map(|p| NavState {
                p: match e.frame {
                    ZAxis::ZUp => p,
                    ZAxis::ZDown => Vector3::new(p.x, -p.y, -p.z),
                },
                ..NavState::default()
            })
            .collect(),
    })
}

fn bad(path: &Path, line: usize, msg: String) -> BenchError {
    BenchError::Line {
        path: path.to_path_buf(),
        line: line as u64,
        msg,
    }
}

type Rows = (Vec<f64>, Vec<Vector3<f64>>);

/// TUM: `timestamp x y z [qx qy qz qw]` per line, whitespace separated; `#` comments.
fn parse_tum(text: &str, path: &Path) -> Result<Rows, BenchError> {
    let (mut t, mut p) = (Vec::new(), Vec::new());
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let f: Vec<&str> = line.split_whitespace().collect();
        if f.len() != 4 && f.len() != 8 {
            return Err(bad(
                path,
                i + 1,
                format!(
                    "expected 8 (or 4) fields `timestamp x y z qx qy qz qw`, found {}",
                    f.len()
                ),
            ));
        }
        let v = numbers(&f[..4], path, i + 1, &["timestamp", "x", "y", "z"])?;
        t.push(v[0]);
        p.push(Vector3::new(v[1], v[2], v[3]));
    }
    Ok((t, p))
}

/// CSV with a header naming the time (`t`, `time`, `timestamp`, ...; else `rate_hz`) and
/// position columns (`x`, `px`, `p_x`, `pos_x`, `position_x`, ...).
fn parse_position_csv(text: &str, path: &Path, rate_hz: Option<f64>) -> Result<Rows, BenchError> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let Some((hline, header)) = lines.next() else {
        return Err(bad(path, 1, "empty: no header line".into()));
    };
    let names: Vec<String> = header
        .split(',')
        .map(|h| h.trim().trim_matches('"').to_ascii_lowercase())
        .collect();
    let find = |cands: &[&str]| names.iter().position(|n| cands.contains(&n.as_str()));
    let axis = |a: &str| {
        let c = [
            a.to_string(),
            format!("p{a}"),
            format!("p_{a}"),
            format!("pos_{a}"),
            format!("position_{a}"),
            format!("{a}_m"),
        ];
        names.iter().position(|n| c.contains(n))
    };
    let cols = [axis("x"), axis("y"), axis("z")];
    let [Some(cx), Some(cy), Some(cz)] = cols else {
        return Err(bad(
            path,
            hline + 1,
            format!(
                "the header `{}` names no x, y, z position columns (x,y,z or px,py,pz)",
                header.trim()
            ),
        ));
    };
    let ct = find(&["t", "time", "timestamp", "times", "ts", "time_s", "t_s"]);
    let rate = match (ct, rate_hz) {
        (Some(_), _) => None,
        (None, Some(r)) => Some(r),
        (None, None) => {
            return Err(bad(
                path,
                hline + 1,
                format!(
                    "the header `{}` has no time column: give the variant's rate_hz",
                    header.trim()
                ),
            ))
        }
    };
    let (mut t, mut p) = (Vec::new(), Vec::new());
    for (k, (i, line)) in lines.enumerate() {
        let f: Vec<&str> = line.split(',').map(str::trim).collect();
        if f.len() != names.len() {
            return Err(bad(
                path,
                i + 1,
                format!("{} fields, the header has {}", f.len(), names.len()),
            ));
        }
        let picked: Vec<&str> = [cx, cy, cz].iter().map(|&c| f[c]).collect();
        let v = numbers(&picked, path, i + 1, &[&names[cx], &names[cy], &names[cz]])?;
        t.push(match (ct, rate) {
            (Some(c), _) => numbers(&[f[c]], path, i + 1, &[&names[c]])?[0],
            (None, Some(r)) => k as f64 / r,
            (None, None) => unreachable!("checked above"),
        });
        p.push(Vector3::new(v[0], v[1], v[2]));
    }
    Ok((t, p))
}

fn numbers(f: &[&str], path: &Path, line: usize, names: &[&str]) -> Result<Vec<f64>, BenchError> {
    f.iter()
        .zip(names)
        .map(|(s, name)| {
            s.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    bad(
                        path,
                        line,
                        format!("column `{name}`: not a finite number: \"{s}\""),
                    )
                })
        })
        .collect()
}

fn check_times(t: &[f64], path: &Path) -> Result<(), BenchError> {
    if t.len() < 2 {
        return Err(BenchError::Input(format!(
            "{}: {} positions: a trajectory needs at least 2",
            path.display(),
            t.len()
        )));
    }
    if let Some(k) = t.windows(2).position(|w| w[1] <= w[0]) {
        return Err(BenchError::Input(format!(
            "{}: time stamps must increase: row {} ({} s) follows {} s",
            path.display(),
            k + 2,
            t[k + 1],
            t[k]
        )));
    }
    Ok(())
}

/// Grid step of the clock offset search [s].
const OFFSET_STEP_S: f64 = 0.01;
/// Sampling step of the speed profiles [s].
const PROFILE_STEP_S: f64 = 0.05;
/// Half-width of the central difference giving the horizontal speed [s]: about a stride,
/// so the profile is the speed envelope (stand-stills, turns, changes of pace) rather
/// than the periodic swing of the foot, which would match at a shift of one stride too.
const SPEED_HALF_S: f64 = 0.5;

/// Horizontal speed [m/s] of `traj` at `t`, central difference over `SPEED_HALF_S`.
fn speed_at(traj: &Trajectory, t: f64) -> f64 {
    let a = position_at(traj, t - SPEED_HALF_S);
    let b = position_at(traj, t + SPEED_HALF_S);
    (b.xy() - a.xy()).norm() / (2.0 * SPEED_HALF_S)
}

/// Estimates the clock offset [s] to add to `ext`'s times to put them on `reference`'s
/// clock: the offset minimising the mean absolute difference between the two horizontal
/// speed profiles, each divided by its mean (so a scale error does not matter), over
/// their overlap (at least half of the shorter one); a 10 ms grid over every such offset.
pub fn estimate_offset(reference: &Trajectory, ext: &Trajectory) -> Result<f64, String> {
    let span = |t: &Trajectory| (t.t[0], t.t[t.t.len() - 1]);
    let ((r0, r1), (e0, e1)) = (span(reference), span(ext));
    let grid = |a: f64, b: f64| -> Vec<f64> {
        let n = ((b - a) / PROFILE_STEP_S).floor() as usize;
        (0..=n).map(|k| a + k as f64 * PROFILE_STEP_S).collect()
    };
    let rt = grid(r0, r1);
    let norm = |v: Vec<f64>| {
        let m = v.iter().sum::<f64>() / v.len().max(1) as f64;
        v.into_iter().map(|x| x / m.max(1e-9)).collect::<Vec<_>>()
    };
    let rv = norm(rt.iter().map(|&t| speed_at(reference, t)).collect());
    let et = grid(e0, e1);
    let ev = norm(et.iter().map(|&t| speed_at(ext, t)).collect());
    let min_overlap = 0.5 * (r1 - r0).min(e1 - e0);
    let cost = |off: f64| -> f64 {
        // ext time tau is reference time tau + off
        let (lo, hi) = ((e0 + off).max(r0), (e1 + off).min(r1));
        if hi - lo < min_overlap {
            return f64::INFINITY;
        }
        let (mut sum, mut n) = (0.0, 0usize);
        for (k, &t) in rt.iter().enumerate() {
            if t < lo || t > hi {
                continue;
            }
            // the ext profile, linearly interpolated at ext time t - off
            let u = (t - off - e0) / PROFILE_STEP_S;
            let x = u.floor().max(0.0) as usize;
            if let (Some(a), Some(b)) = (ev.get(x), ev.get(x + 1)) {
                let f = (u - x as f64).clamp(0.0, 1.0);
                sum += (rv[k] - (a + f * (b - a))).abs();
                n += 1;
            }
        }
        if n == 0 {
            f64::INFINITY
        } else {
            sum / n as f64
        }
    };
    let search = |a: f64, b: f64, step: f64| -> (f64, f64) {
        let n = ((b - a) / step).ceil() as usize;
        (0..=n)
            .map(|k| a + k as f64 * step)
            .map(|o| (cost(o), o))
            .fold(
                (f64::INFINITY, a),
                |best, c| if c.0 < best.0 { c } else { best },
            )
    };
    let (c, best) = search(r0 - e1, r1 - e0, OFFSET_STEP_S);
    if !c.is_finite() {
        return Err("the trajectory and the clock reference never overlap by half".into());
    }
    Ok(best)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::campaign::TrajectoryClock;

    fn ext(pattern: &str, format: TrajectoryFileFormat) -> ExternalTrajectory {
        ExternalTrajectory {
            trajectory: pattern.into(),
            format,
            frame: ZAxis::ZDown,
            clock: TrajectoryClock::Same,
            clock_offset_s: 0.5,
            rate_hz: Some(4.0),
        }
    }

    #[test]
    fn tum_and_csv_read_the_same_positions() {
        let d = tempfile::tempdir().unwrap();
        std::fs::write(
            d.path().join("a.tum"),
            "# t x y z qx qy qz qw\n0 1 2 3 0 0 0 1\n0.25 1.5 2 -3 0 0 0 1\n",
        )
        .unwrap();
        std::fs::write(d.path().join("a.csv"), "X,Y,Z,speed\n1,2,3,0\n1.5,2,-3,0\n").unwrap();
        let p = |e: &str| {
            d.path()
                .join(format!("{{trial}}.{e}"))
                .display()
                .to_string()
        };
        let a = read_external(&ext(&p("tum"), TrajectoryFileFormat::Tum), "a").unwrap();
        let b = read_external(&ext(&p("csv"), TrajectoryFileFormat::Csv), "a").unwrap();
        assert_eq!(a, b);
        assert_eq!(a.t, vec![0.5, 0.75]);
        assert_eq!(a.states[1].p, Vector3::new(1.5, -2.0, 3.0));
    }

    #[test]
    fn errors_name_file_line_and_column() {
        let d = tempfile::tempdir().unwrap();
        let f = d.path().join("a.csv");
        std::fs::write(&f, "t,x,y,z\n0,1,2,3\n0.1,1,oops,3\n").unwrap();
        let p = d.path().join("{trial}.csv").display().to_string();
        let e = read_external(&ext(&p, TrajectoryFileFormat::Csv), "a")
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            format!(
                "{}: line 3: column `y`: not a finite number: \"oops\"",
                f.display()
            )
        );
        std::fs::write(&f, "t,a,b\n0,1,2\n").unwrap();
        let e = read_external(&ext(&p, TrajectoryFileFormat::Csv), "a")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("line 1: the header `t,a,b` names no x, y, z"),
            "{e}"
        );
    }

    #[test]
    fn offset_is_recovered_from_speed_profiles() {
        // stop-and-go along x: speed 0 / 1 m/s alternating irregularly
        let mut t = Vec::new();
        let mut states = Vec::new();
        let mut x = 0.0;
        for k in 0..4000 {
            let tk = k as f64 * 0.01;
            let moving = ((tk * 0.37).sin() + (tk * 1.3).sin()) > 0.2;
            if moving {
                x += 0.01;
            }
            t.push(tk);
            states.push(NavState {
                p: Vector3::new(x, 0.0, 0.0),
                ..NavState::default()
            });
        }
        let reference = Trajectory { t, states };
        let mut shifted = reference.clone();
        for v in &mut shifted.t {
            *v -= 3.27;
        }
        for s in &mut shifted.states {
            s.p *= 1.1; // a 10 % scale error
        }
        let off = estimate_offset(&reference, &shifted).unwrap();
        assert!((off - 3.27).abs() <= 0.011, "{off}");
    }
}
