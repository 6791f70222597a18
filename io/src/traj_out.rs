//! Trajectory writers: footmark CSV and TUM (for evo).
//!
//! Numbers are written in the shortest form that reads back to the same `f64` (zmij's
//! Schubfach formatting: `0.25`, `1.0`, `-3.5e-7`), so a file read back with any correct
//! float parser (Rust, Python, NumPy) gives the trajectory bit for bit, and the same
//! trajectory always gives the same bytes. Rows are formatted in pieces of 8,192 rows on
//! rayon's threads, with no per-number allocation, and written in order.

use footmark_core::atomic::write_atomic;
use footmark_core::{NavState, Trajectory};
use std::io::Write;
use std::path::Path;

/// Output layout of a trajectory file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrajectoryFormat {
    /// `t,px,py,pz,vx,vy,vz,qw,qx,qy,qz` (s, m, m/s; q body-to-navigation, Hamilton).
    Csv,
    /// TUM: `t x y z qx qy qz qw`, space separated, as evo reads it.
    Tum,
    /// A ROS 2 bag in MCAP storage: `geometry_msgs/msg/PoseStamped` on `/footmark/pose`,
    /// frame `map` (the navigation frame, z up), as Foxglove and RViz show it
    /// ([`crate::PoseMcap`]).
    Mcap,
}

impl TrajectoryFormat {
    /// `.tum` (or `.txt`) means TUM, `.mcap` MCAP; anything else CSV.
    pub fn from_path(path: &Path) -> Self {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("tum") || e.eq_ignore_ascii_case("txt") => Self::Tum,
            Some(e) if e.eq_ignore_ascii_case("mcap") => Self::Mcap,
            _ => Self::Csv,
        }
    }
}

/// Writes a trajectory in the format its extension names (atomically).
pub fn write_trajectory(path: &Path, traj: &Trajectory) -> std::io::Result<()> {
    write_as(path, TrajectoryFormat::from_path(path), traj)
}

/// Writes `t,px,py,pz,vx,vy,vz,qw,qx,qy,qz` rows (time \[s\], position \[m\], velocity \[m/s\],
/// navigation frame z-up; quaternion body to navigation, Hamilton), atomically, numbers in
/// shortest round-trip form.
pub fn write_trajectory_csv(path: &Path, traj: &Trajectory) -> std::io::Result<()> {
    write_as(path, TrajectoryFormat::Csv, traj)
}

/// Writes TUM rows `t x y z qx qy qz qw` (time \[s\], position \[m\], quaternion body to
/// navigation), atomically, numbers in shortest round-trip form.
pub fn write_trajectory_tum(path: &Path, traj: &Trajectory) -> std::io::Result<()> {
    write_as(path, TrajectoryFormat::Tum, traj)
}

/// Writes a trajectory while it is being computed, in the format `path`'s extension names:
/// `produce` gets a sink for consecutive chunks of states (the first chunk is the state at
/// `t[0]`), and each chunk is formatted and written on a second thread while `produce` goes
/// on. The bytes are those [`write_trajectory`] writes for the same states.
///
/// The file is renamed into place only when `produce` returns `Ok` and exactly `t.len()`
/// states arrived; otherwise the temporary file is removed and an existing file at `path`
/// is left as it was. When the writer fails (disk full, ...), the sink returns that error
/// to `produce`, and the writer's error is the one returned.
pub fn write_trajectory_streamed<E, P>(path: &Path, t: &[f64], produce: P) -> Result<(), E>
where
    E: From<std::io::Error>,
    P: FnOnce(&mut dyn FnMut(Vec<NavState>) -> std::io::Result<()>) -> Result<(), E>,
{
    use std::io::{Error, ErrorKind};
    let format = TrajectoryFormat::from_path(path);
    let (tx, rx) = std::sync::mpsc::sync_channel::<Vec<NavState>>(2);
    std::thread::scope(|scope| {
        let writer = scope.spawn(move || {
            write_atomic(path, |w| {
                let mut out = TrajSink::new(w, format, 0)?;
                let mut done = 0;
                for states in rx {
                    let end = done + states.len();
                    let Some(times) = t.get(done..end) else {
                        return Err(Error::new(
                            ErrorKind::InvalidInput,
                            format!("{end} states for {} time stamps", t.len()),
                        ));
                    };
                    out.block(times, &states)?;
                    done = end;
                }
                if done != t.len() {
                    return Err(Error::other(format!(
                        "the trajectory stopped after {done} of {} states",
                        t.len()
                    )));
                }
                out.finish()
            })
        });
        let mut sink_failed = false;
        let mut sink = |states: Vec<NavState>| {
            tx.send(states).map_err(|_| {
                sink_failed = true;
                Error::other("the trajectory writer stopped")
            })
        };
        let produced = produce(&mut sink);
        drop(tx);
        let written = writer
            .join()
            .unwrap_or_else(|_| Err(Error::other("the trajectory writer panicked")))
            .map_err(|e| Error::new(e.kind(), format!("writing {}: {e}", path.display())));
        match (produced, written) {
            (Ok(()), Ok(())) => Ok(()),
            (Err(_), Err(w)) if sink_failed => Err(w.into()),
            (Err(e), _) => Err(e),
            (Ok(()), Err(w)) => Err(w.into()),
        }
    })
}

/// Rows formatted by one task, and tasks per round (a round's text is then written in
/// order, so the output is the same bytes as a sequential writer's, on any thread count).
const ROWS_PER_PIECE: usize = 8_192;
const PIECES_PER_ROUND: usize = 8;

/// Header line of the CSV layout.
const CSV_HEADER: &str = "t,px,py,pz,vx,vy,vz,qw,qx,qy,qz";

/// Writes the header line of a text `format` (MCAP: an error, it has no lines).
pub(super) fn write_header(w: &mut dyn Write, format: TrajectoryFormat) -> std::io::Result<()> {
    let header = match format {
        TrajectoryFormat::Csv => CSV_HEADER,
        TrajectoryFormat::Tum => {
            "# timestamp tx ty tz qx qy qz qw (footmark; navigation frame z-up)"
        }
        TrajectoryFormat::Mcap => {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                "an MCAP trajectory is written to a file (--out NAME.mcap), not line by line",
            ))
        }
    };
    writeln!(w, "{header}")
}

/// A trajectory being written in one format: text rows, or MCAP messages.
pub(super) enum TrajSink<'a> {
    /// CSV or TUM rows.
    Text(&'a mut dyn Write, TrajectoryFormat),
    /// PoseStamped messages.
    Mcap(Box<crate::PoseMcap<&'a mut dyn Write>>),
}

impl<'a> TrajSink<'a> {
    /// Starts the trajectory (a header line, or the MCAP header, schema and channel; its
    /// stamps `origin_s` whole seconds after the times).
    pub(super) fn new(
        w: &'a mut dyn Write,
        format: TrajectoryFormat,
        origin_s: i64,
    ) -> std::io::Result<Self> {
        match format {
            TrajectoryFormat::Mcap => Ok(Self::Mcap(Box::new(crate::PoseMcap::new(w, origin_s)?))),
            f => {
                write_header(w, f)?;
                Ok(Self::Text(w, f))
            }
        }
    }

    /// Writes the states of `t` and `states` (same length).
    pub(super) fn block(&mut self, t: &[f64], states: &[NavState]) -> std::io::Result<()> {
        match self {
            Self::Text(w, f) => write_block(*w, *f, t, states),
            Self::Mcap(m) => {
                for (&t, s) in t.iter().zip(states) {
                    let q = s.q.quaternion();
                    m.push(t, [s.p.x, s.p.y, s.p.z], [q.w, q.i, q.j, q.k])?;
                }
                Ok(())
            }
        }
    }

    /// Ends the trajectory (the MCAP summary and footer).
    pub(super) fn finish(self) -> std::io::Result<()> {
        match self {
            Self::Text(..) => Ok(()),
            Self::Mcap(m) => m.finish().map(drop),
        }
    }
}

fn write_as(path: &Path, format: TrajectoryFormat, traj: &Trajectory) -> std::io::Result<()> {
    let n = traj.t.len().min(traj.states.len());
    write_atomic(path, |w| {
        let mut out = TrajSink::new(w, format, 0)?;
        out.block(&traj.t[..n], &traj.states[..n])?;
        out.finish()
    })
}

/// Writes the rows of `t` and `states` (same length), formatted in pieces on rayon's
/// threads, in order.
pub(super) fn write_block(
    w: &mut dyn Write,
    format: TrajectoryFormat,
    t: &[f64],
    states: &[NavState],
) -> std::io::Result<()> {
    use rayon::prelude::*;
    let n = t.len().min(states.len());
    for round in (0..n).step_by(ROWS_PER_PIECE * PIECES_PER_ROUND) {
        let end = (round + ROWS_PER_PIECE * PIECES_PER_ROUND).min(n);
        let starts: Vec<usize> = (round..end).step_by(ROWS_PER_PIECE).collect();
        let pieces: Vec<Vec<u8>> = starts
            .into_par_iter()
            .map(|start| {
                let stop = (start + ROWS_PER_PIECE).min(end);
                format_rows(format, &t[start..stop], &states[start..stop])
            })
            .collect();
        for p in &pieces {
            w.write_all(p)?;
        }
    }
    Ok(())
}

/// The text of the rows of `t` and `states` (same length).
pub(super) fn format_rows(format: TrajectoryFormat, t: &[f64], states: &[NavState]) -> Vec<u8> {
    let mut out = Vec::with_capacity(t.len() * 201);
    let mut num = zmij::Buffer::new();
    for (&t, s) in t.iter().zip(states) {
        let q = s.q.quaternion();
        match format {
            TrajectoryFormat::Csv => push_row(
                &mut out,
                &mut num,
                b',',
                [
                    t, s.p.x, s.p.y, s.p.z, s.v.x, s.v.y, s.v.z, q.w, q.i, q.j, q.k,
                ],
            ),
            TrajectoryFormat::Tum => push_row(
                &mut out,
                &mut num,
                b' ',
                [t, s.p.x, s.p.y, s.p.z, q.i, q.j, q.k, q.w],
            ),
            // no rows: TrajSink writes MCAP messages, TrajectoryLines refuses MCAP
            TrajectoryFormat::Mcap => {}
        }
    }
    out
}

fn push_row<const N: usize>(out: &mut Vec<u8>, num: &mut zmij::Buffer, sep: u8, row: [f64; N]) {
    for (i, x) in row.into_iter().enumerate() {
        if i > 0 {
            out.push(sep);
        }
        out.extend_from_slice(num.format(x).as_bytes());
    }
    out.push(b'\n');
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

    /// Streams `tr` in chunks of `chunk` states through [`write_trajectory_streamed`].
    fn stream(path: &Path, tr: &Trajectory, chunk: usize) -> std::io::Result<()> {
        write_trajectory_streamed(path, &tr.t, |sink| {
            for c in tr.states.chunks(chunk) {
                sink(c.to_vec())?;
            }
            Ok(())
        })
    }

    #[test]
    fn streamed_writes_the_same_bytes_as_the_batch_writer() {
        let n = ROWS_PER_PIECE * PIECES_PER_ROUND + 1234;
        let tr = Trajectory {
            t: (0..n).map(|k| k as f64 * 5e-3).collect(),
            states: (0..n)
                .map(|k| NavState {
                    p: Vector3::new((k as f64).sin(), (k as f64).sqrt(), -(k as f64) / 7.0),
                    v: Vector3::new(1.0 / (k as f64 + 1.0), 0.5, -0.25),
                    q: UnitQuaternion::from_euler_angles(0.1, -0.2, k as f64 * 1e-3),
                })
                .collect(),
        };
        let d = tempfile::tempdir().unwrap();
        for name in ["a.csv", "a.tum"] {
            let batch = d.path().join(format!("batch-{name}"));
            write_trajectory(&batch, &tr).unwrap();
            let want = std::fs::read(&batch).unwrap();
            for chunk in [1, 1000, 65_536, n] {
                let p = d.path().join(name);
                stream(&p, &tr, chunk).unwrap();
                assert!(
                    std::fs::read(&p).unwrap() == want,
                    "{name}, chunks of {chunk}"
                );
            }
        }
    }

    #[test]
    fn streamed_failures_leave_the_old_file_and_no_temporary() {
        let tr = traj();
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("t.csv");
        std::fs::write(&p, "old").unwrap();
        // the producer fails half way
        let r: Result<(), std::io::Error> = write_trajectory_streamed(&p, &tr.t, |sink| {
            sink(tr.states[..3].to_vec())?;
            Err(std::io::Error::other("NaN at sample 3"))
        });
        assert_eq!(r.unwrap_err().to_string(), "NaN at sample 3");
        // too few states
        let r: Result<(), std::io::Error> =
            write_trajectory_streamed(&p, &tr.t, |sink| sink(tr.states[..5].to_vec()));
        let e = r.unwrap_err().to_string();
        assert!(e.contains("stopped after 5 of 8 states"), "{e}");
        assert!(e.contains("t.csv"), "{e}");
        // too many
        let r: Result<(), std::io::Error> = write_trajectory_streamed(&p, &tr.t, |sink| {
            sink(tr.states.clone())?;
            sink(tr.states[..1].to_vec())
        });
        let e = r.unwrap_err().to_string();
        assert!(e.contains("9 states for 8 time stamps"), "{e}");
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "old");
        assert_eq!(std::fs::read_dir(d.path()).unwrap().count(), 1);
    }
}
