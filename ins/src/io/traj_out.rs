//! Trajectory writers: footmark CSV and TUM (for evo).
//!
//! Numbers are written in the shortest form that reads back to the same `f64` (zmij's
//! Schubfach formatting: `0.25`, `1.0`, `-3.5e-7`), so a file read back with any correct
//! float parser (Rust, Python, NumPy) gives the trajectory bit for bit, and the same
//! trajectory always gives the same bytes. Rows are formatted in pieces of 8,192 rows on
//! rayon's threads, with no per-number allocation, and written in order.

use super::write_atomic;
use crate::{NavState, Trajectory};
use std::path::Path;

/// Output layout of a trajectory file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrajectoryFormat {
    /// `t,px,py,pz,vx,vy,vz,qw,qx,qy,qz` (s, m, m/s; q body-to-navigation, Hamilton).
    Csv,
    /// TUM: `t x y z qx qy qz qw`, space separated, as evo reads it.
    Tum,
}

impl TrajectoryFormat {
    /// `.tum` (or `.txt`) means TUM; anything else CSV.
    pub fn from_path(path: &Path) -> Self {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("tum") || e.eq_ignore_ascii_case("txt") => Self::Tum,
            _ => Self::Csv,
        }
    }
}

/// Writes a trajectory in the format its extension names (atomically).
pub fn write_trajectory(path: &Path, traj: &Trajectory) -> std::io::Result<()> {
    match TrajectoryFormat::from_path(path) {
        TrajectoryFormat::Csv => write_trajectory_csv(path, traj),
        TrajectoryFormat::Tum => write_trajectory_tum(path, traj),
    }
}

/// Header line of [`write_trajectory_csv`].
const CSV_HEADER: &str = "t,px,py,pz,vx,vy,vz,qw,qx,qy,qz";

/// Writes `t,px,py,pz,vx,vy,vz,qw,qx,qy,qz` rows (time [s], position [m], velocity [m/s],
/// navigation frame z-up; quaternion body to navigation, Hamilton), atomically, numbers in
/// shortest round-trip form.
pub fn write_trajectory_csv(path: &Path, traj: &Trajectory) -> std::io::Result<()> {
    write_rows(path, CSV_HEADER, traj, b',', |t, s| {
        let q = s.q.quaternion();
        [
            t, s.p.x, s.p.y, s.p.z, s.v.x, s.v.y, s.v.z, q.w, q.i, q.j, q.k,
        ]
    })
}

/// Writes TUM rows `t x y z qx qy qz qw` (time [s], position [m], quaternion body to
/// navigation), atomically, numbers in shortest round-trip form.
pub fn write_trajectory_tum(path: &Path, traj: &Trajectory) -> std::io::Result<()> {
    write_rows(
        path,
        "# timestamp tx ty tz qx qy qz qw (footmark; navigation frame z-up)",
        traj,
        b' ',
        |t, s| {
            let q = s.q.quaternion();
            [t, s.p.x, s.p.y, s.p.z, q.i, q.j, q.k, q.w]
        },
    )
}

/// Rows formatted by one task, and tasks per round (a round's text is then written in
/// order, so the output is the same bytes as a sequential writer's, on any thread count).
const ROWS_PER_PIECE: usize = 8_192;
const PIECES_PER_ROUND: usize = 8;

fn write_rows<const N: usize>(
    path: &Path,
    header: &str,
    traj: &Trajectory,
    sep: u8,
    row: impl Fn(f64, &NavState) -> [f64; N] + Sync,
) -> std::io::Result<()> {
    use rayon::prelude::*;
    let n = traj.t.len().min(traj.states.len());
    let piece = |start: usize| {
        let end = (start + ROWS_PER_PIECE).min(n);
        let mut out = Vec::with_capacity((end - start) * (20 * N + 1));
        let mut num = zmij::Buffer::new();
        for (&t, s) in traj.t[start..end].iter().zip(&traj.states[start..end]) {
            for (i, x) in row(t, s).into_iter().enumerate() {
                if i > 0 {
                    out.push(sep);
                }
                out.extend_from_slice(num.format(x).as_bytes());
            }
            out.push(b'\n');
        }
        out
    };
    write_atomic(path, |w| {
        w.write_all(header.as_bytes())?;
        w.write_all(b"\n")?;
        for round in (0..n).step_by(ROWS_PER_PIECE * PIECES_PER_ROUND) {
            let end = (round + ROWS_PER_PIECE * PIECES_PER_ROUND).min(n);
            let starts: Vec<usize> = (round..end).step_by(ROWS_PER_PIECE).collect();
            let pieces: Vec<Vec<u8>> = starts.into_par_iter().map(piece).collect();
            for p in &pieces {
                w.write_all(p)?;
            }
        }
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{UnitQuaternion, Vector3};

    fn traj() -> Trajectory {
        let values = [
            0.1,
            -0.0,
            1.0,
            1e-300,
            -2.5e17,
            1.0 / 3.0,
            6.02214076e23,
            5e-324,
        ];
        let states = values
            .iter()
            .enumerate()
            .map(|(i, &x)| NavState {
                p: Vector3::new(x, -x, i as f64),
                v: Vector3::new(x * 7.0, 0.0, f64::MAX),
                q: UnitQuaternion::from_euler_angles(x.clamp(-1.0, 1.0), 0.3, -2.0 * i as f64),
            })
            .collect();
        Trajectory {
            t: values
                .iter()
                .enumerate()
                .map(|(i, _)| i as f64 * 0.005)
                .collect(),
            states,
        }
    }

    #[test]
    fn csv_round_trips_bit_for_bit_and_is_deterministic() {
        let d = tempfile::tempdir().unwrap();
        let (a, b) = (d.path().join("a.csv"), d.path().join("b.csv"));
        let tr = traj();
        write_trajectory(&a, &tr).unwrap();
        write_trajectory(&b, &tr).unwrap();
        let text = std::fs::read_to_string(&a).unwrap();
        assert_eq!(text.as_bytes(), std::fs::read(&b).unwrap());
        let mut lines = text.lines();
        assert_eq!(lines.next(), Some(CSV_HEADER));
        for (k, line) in lines.enumerate() {
            let f: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
            let (s, q) = (&tr.states[k], tr.states[k].q.quaternion());
            let want = [
                tr.t[k], s.p.x, s.p.y, s.p.z, s.v.x, s.v.y, s.v.z, q.w, q.i, q.j, q.k,
            ];
            for (x, y) in f.iter().zip(want) {
                assert_eq!(x.to_bits(), y.to_bits(), "row {k}: {line}");
            }
        }
        assert_eq!(text.lines().count(), tr.t.len() + 1);
    }

    #[test]
    fn rows_stay_in_order_across_pieces_and_rounds() {
        // one full round of pieces and a partial one, every row distinct
        let n = ROWS_PER_PIECE * PIECES_PER_ROUND + 3;
        let tr = Trajectory {
            t: (0..n).map(|k| k as f64 * 1e-3).collect(),
            states: (0..n)
                .map(|k| NavState {
                    p: Vector3::new(k as f64, (k as f64).sqrt(), -(k as f64) / 7.0),
                    ..NavState::default()
                })
                .collect(),
        };
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("big.csv");
        write_trajectory_csv(&p, &tr).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        let mut count = 0;
        for (k, line) in text.lines().skip(1).enumerate() {
            let mut f = line.split(',').map(|x| x.parse::<f64>().unwrap());
            assert_eq!(f.next().map(f64::to_bits), Some(tr.t[k].to_bits()));
            let y = f.nth(1).unwrap();
            assert_eq!(y.to_bits(), tr.states[k].p.y.to_bits(), "row {k}");
            count += 1;
        }
        assert_eq!(count, n);
    }

    #[test]
    fn tum_round_trips_bit_for_bit() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("a.tum");
        let tr = traj();
        write_trajectory(&p, &tr).unwrap();
        let text = std::fs::read_to_string(&p).unwrap();
        let rows: Vec<_> = text.lines().filter(|l| !l.starts_with('#')).collect();
        assert_eq!(rows.len(), tr.t.len());
        for (k, line) in rows.iter().enumerate() {
            let f: Vec<f64> = line.split(' ').map(|x| x.parse().unwrap()).collect();
            let (s, q) = (&tr.states[k], tr.states[k].q.quaternion());
            let want = [tr.t[k], s.p.x, s.p.y, s.p.z, q.i, q.j, q.k, q.w];
            assert_eq!(f.len(), 8);
            for (x, y) in f.iter().zip(want) {
                assert_eq!(x.to_bits(), y.to_bits(), "row {k}: {line}");
            }
        }
    }
}
