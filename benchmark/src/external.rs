//! External trajectories as campaign variants: reading one trial's file with footmark-ins'
//! trajectory reader (TUM, footmark's CSV, a CSV of positions, pyshoe `.mat` `gt`), in
//! footmark's z-up frame, and putting it on the IMU clock (a given offset, or one
//! estimated against a reference trajectory).

use crate::campaign::ExternalTrajectory;
use crate::error::BenchError;
use crate::score::position_at;
use footmark_core::Trajectory;
use footmark_io::{read_trajectory_topic, TrajReadOptions};

/// Reads the external trajectory of trial `trial`: positions \[m\] in footmark's z-up
/// frame, times \[s\] on the file's clock plus the given offset (`clock_offset_s`); of a
/// ROS bag, the variant's `topic` (or its only trajectory topic). Errors
/// name the file, the line and the column.
pub fn read_external(e: &ExternalTrajectory, trial: &str) -> Result<Trajectory, BenchError> {
    let path = e.path_for(trial);
    let opts = TrajReadOptions {
        format: e.format,
        frame: e.frame,
        rate_hz: e.rate_hz,
    };
    let mut traj = read_trajectory_topic(&path, &opts, e.topic.as_deref())
        .map_err(|err| BenchError::Input(err.to_string()))?
        .traj;
    if e.clock_offset_s != 0.0 {
        traj.t.iter_mut().for_each(|x| *x += e.clock_offset_s);
    }
    Ok(traj)
}

/// Grid step of the clock offset search \[s\].
const OFFSET_STEP_S: f64 = 0.01;
/// Sampling step of the speed profiles \[s\].
const PROFILE_STEP_S: f64 = 0.05;
/// Half-width of the central difference giving the horizontal speed \[s\]: about a stride,
/// so the profile is the speed envelope (stand-stills, turns, changes of pace) rather
/// than the periodic swing of the foot, which would match at a shift of one stride too.
const SPEED_HALF_S: f64 = 0.5;

/// Horizontal speed \[m/s\] of `traj` at `t`, central difference over `SPEED_HALF_S`.
fn speed_at(traj: &Trajectory, t: f64) -> f64 {
    let a = position_at(traj, t - SPEED_HALF_S);
    let b = position_at(traj, t + SPEED_HALF_S);
    (b.xy() - a.xy()).norm() / (2.0 * SPEED_HALF_S)
}

/// Estimates the clock offset \[s\] to add to `ext`'s times to put them on `reference`'s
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
    use footmark_core::NavState;
    use footmark_io::TrajFrame;
    use nalgebra::Vector3;

    fn ext(pattern: &str) -> ExternalTrajectory {
        ExternalTrajectory {
            trajectory: pattern.into(),
            format: None,
            frame: Some(TrajFrame::ZDown),
            clock: TrajectoryClock::Same,
            clock_offset_s: 0.5,
            rate_hz: None,
            topic: None,
        }
    }

    #[test]
    fn a_bag_is_read_at_its_topic() {
        // footmark's trajectory bag (one PoseStamped topic) of trial "a": read at the
        // variant's topic, on the IMU clock; another topic is an error naming the file
        let d = tempfile::tempdir().unwrap();
        let traj = Trajectory {
            t: vec![0.0, 0.25],
            states: vec![
                NavState::default(),
                NavState {
                    p: Vector3::new(1.0, 2.0, 3.0),
                    ..NavState::default()
                },
            ],
        };
        let f = d.path().join("a.mcap");
        footmark_io::write_trajectory(&f, &traj).unwrap();
        let pattern = d.path().join("{trial}.mcap").display().to_string();
        let with = |topic: &str| ExternalTrajectory {
            frame: None,
            topic: Some(topic.into()),
            ..ext(&pattern)
        };
        let a = read_external(&with("/footmark/pose"), "a").unwrap();
        assert_eq!(a.t, vec![0.5, 0.75]);
        assert_eq!(a.states[1].p, Vector3::new(1.0, 2.0, 3.0));
        let e = read_external(&with("/slam/pose"), "a")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(&format!(
                "{}: option --topic: no topic '/slam/pose' in the bag (topics: \
                 '/footmark/pose' (geometry_msgs/msg/PoseStamped, 2 messages, 4.0 Hz))",
                f.display()
            )),
            "{e}"
        );
    }

    #[test]
    fn tum_and_csv_read_the_same_positions_on_the_imu_clock() {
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
        let a = read_external(&ext(&p("tum")), "a").unwrap();
        let b = read_external(
            &ExternalTrajectory {
                rate_hz: Some(4.0),
                ..ext(&p("csv"))
            },
            "a",
        )
        .unwrap();
        let pos = |t: &Trajectory| t.states.iter().map(|s| s.p).collect::<Vec<_>>();
        assert_eq!(pos(&a), pos(&b));
        assert_eq!(a.t, vec![0.5, 0.75]);
        assert_eq!(b.t, a.t);
        assert_eq!(a.states[1].p, Vector3::new(1.5, -2.0, 3.0));
    }

    #[test]
    fn errors_name_file_line_and_column() {
        let d = tempfile::tempdir().unwrap();
        let f = d.path().join("a.csv");
        std::fs::write(&f, "t,x,y,z\n0,1,2,3\n0.1,1,oops,3\n").unwrap();
        let p = d.path().join("{trial}.csv").display().to_string();
        let e = read_external(&ext(&p), "a").unwrap_err().to_string();
        assert!(e.starts_with(&f.display().to_string()), "{e}");
        assert!(e.contains("line 3") && e.contains("oops"), "{e}");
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
