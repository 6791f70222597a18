//! Trajectory output while it is computed, in constant memory: blocks of states written by
//! a second thread into a file that is renamed into place at the end (atomic), or lines
//! written (and flushed) as each state becomes known, for a live stream.
//!
//! The bytes are those of [`super::write_trajectory`] for the same states: each row is
//! formatted on its own, so how the states are cut into blocks does not change them.

use super::traj_out::{format_rows, write_header, TrajSink};
use super::TrajectoryFormat;
use footmark_core::atomic::write_atomic;
use footmark_core::NavState;
use std::io::{Error, Write};
use std::path::Path;

/// Consecutive states and their times \[s\] (navigation frame z-up; see [`NavState`]).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StateBlock {
    /// State times \[s\], one per state.
    pub t: Vec<f64>,
    /// Navigation states (position \[m\], velocity \[m/s\], attitude; navigation frame z-up,
    /// gravity along -z), one per time.
    pub states: Vec<NavState>,
}

impl StateBlock {
    /// An empty block with room for `n` states.
    pub fn with_capacity(n: usize) -> Self {
        Self {
            t: Vec::with_capacity(n),
            states: Vec::with_capacity(n),
        }
    }

    /// Number of states.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True when there is no state.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}

/// Writes a trajectory to `path` (format from its extension) while `produce` computes
/// it: `produce` gets a sink for consecutive [`StateBlock`]s, each formatted (on rayon's
/// threads) and written by a second thread while `produce` goes on; at most two blocks
/// wait between them. The file appears (by a rename of its temporary file) only when
/// `produce` returns `Ok` and every write succeeded; otherwise the temporary file is
/// removed and an existing file at `path` is left as it was. When the writer fails (disk
/// full, ...), the sink returns that error to `produce`, and it is the error returned.
/// Returns what `produce` returned and the number of states written.
pub fn write_trajectory_blocks<T, E, P>(path: &Path, produce: P) -> Result<(T, usize), E>
where
    E: From<std::io::Error>,
    P: FnOnce(&mut dyn FnMut(StateBlock) -> std::io::Result<()>) -> Result<T, E>,
{
    write_trajectory_blocks_at(path, None, produce)
}

/// [`write_trajectory_blocks`] with the clock of the input: an MCAP trajectory's
/// `header.stamp`s are `origin_s` whole seconds (since 1970) plus each state's time, to
/// the nearest nanosecond, so that the trajectory lines up with the bag it was computed
/// from ([`crate::imu_time_origin`]); `None` (or a CSV/TUM file, whose rows keep the
/// run's times): the times as they are.
pub fn write_trajectory_blocks_at<T, E, P>(
    path: &Path,
    origin_s: Option<i64>,
    produce: P,
) -> Result<(T, usize), E>
where
    E: From<std::io::Error>,
    P: FnOnce(&mut dyn FnMut(StateBlock) -> std::io::Result<()>) -> Result<T, E>,
{
    let origin_s = origin_s.unwrap_or(0);
    let format = TrajectoryFormat::from_path(path);
    let (tx, rx) = std::sync::mpsc::sync_channel::<StateBlock>(2);
    let failed = std::sync::atomic::AtomicBool::new(false);
    std::thread::scope(|scope| {
        let failed = &failed;
        let writer = scope.spawn(move || {
            let mut rows = 0usize;
            write_atomic(path, |w| {
                let mut out = TrajSink::new(w, format, origin_s)?;
                for b in rx {
                    out.block(&b.t, &b.states)?;
                    rows += b.len();
                }
                if failed.load(std::sync::atomic::Ordering::SeqCst) {
                    // the producer failed: no file
                    return Err(Error::other("the trajectory was not completed"));
                }
                out.finish()
            })
            .map(|()| rows)
        });
        let mut sink_failed = false;
        let mut sink = |b: StateBlock| {
            tx.send(b).map_err(|_| {
                sink_failed = true;
                Error::other("the trajectory writer stopped")
            })
        };
        // The producer's result is known before the writer finishes: a failed producer
        // must not let the file be renamed into place.
        let produced = produce(&mut sink);
        if produced.is_err() {
            failed.store(true, std::sync::atomic::Ordering::SeqCst);
        }
        drop(tx);
        let written = writer
            .join()
            .unwrap_or_else(|_| Err(Error::other("the trajectory writer panicked")))
            .map_err(|e| Error::new(e.kind(), format!("writing {}: {e}", path.display())));
        match (produced, written) {
            (Ok(v), Ok(rows)) => Ok((v, rows)),
            (Err(_), Err(w)) if sink_failed => Err(w.into()),
            (Err(e), _) => Err(e),
            (Ok(_), Err(w)) => Err(w.into()),
        }
    })
}

/// A trajectory written line by line (CSV or TUM) to any writer, flushed every
/// `flush_every` states (1: every line), for output that must appear as it is computed.
pub struct TrajectoryLines<W: Write> {
    w: W,
    format: TrajectoryFormat,
    flush_every: usize,
    unflushed: usize,
    rows: usize,
}

impl<W: Write> TrajectoryLines<W> {
    /// Writes the header of `format` to `w` (flushed).
    pub fn new(mut w: W, format: TrajectoryFormat, flush_every: usize) -> std::io::Result<Self> {
        write_header(&mut w, format)?;
        w.flush()?;
        Ok(Self {
            w,
            format,
            flush_every: flush_every.max(1),
            unflushed: 0,
            rows: 0,
        })
    }

    /// Writes one state at time `t` \[s\].
    pub fn push(&mut self, t: f64, s: &NavState) -> std::io::Result<()> {
        let row = format_rows(self.format, &[t], std::slice::from_ref(s));
        self.w.write_all(&row)?;
        self.rows += 1;
        self.unflushed += 1;
        if self.unflushed >= self.flush_every {
            self.w.flush()?;
            self.unflushed = 0;
        }
        Ok(())
    }

    /// States written so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Flushes what is buffered and returns the writer.
    pub fn finish(mut self) -> std::io::Result<W> {
        self.w.flush()?;
        Ok(self.w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use footmark_core::Trajectory;
    use nalgebra::{UnitQuaternion, Vector3};

    fn traj(n: usize) -> Trajectory {
        Trajectory {
            t: (0..n).map(|k| k as f64 * 5e-3).collect(),
            states: (0..n)
                .map(|k| NavState {
                    p: Vector3::new((k as f64).sin(), (k as f64).sqrt(), -(k as f64) / 7.0),
                    v: Vector3::new(1.0 / (k as f64 + 1.0), 0.5, -0.25),
                    q: UnitQuaternion::from_euler_angles(0.1, -0.2, k as f64 * 1e-3),
                })
                .collect(),
        }
    }

    #[test]
    fn blocks_and_lines_write_the_batch_bytes() {
        let tr = traj(70_001);
        let d = tempfile::tempdir().unwrap();
        for name in ["a.csv", "a.tum"] {
            let batch = d.path().join(format!("batch-{name}"));
            super::super::write_trajectory(&batch, &tr).unwrap();
            let want = std::fs::read(&batch).unwrap();
            for chunk in [1, 999, 65_536, tr.len()] {
                let p = d.path().join(name);
                let ((), rows) = write_trajectory_blocks(&p, |sink| {
                    for (t, s) in tr.t.chunks(chunk).zip(tr.states.chunks(chunk)) {
                        sink(StateBlock {
                            t: t.to_vec(),
                            states: s.to_vec(),
                        })?;
                    }
                    Ok::<(), std::io::Error>(())
                })
                .unwrap();
                assert_eq!(rows, tr.len());
                assert!(std::fs::read(&p).unwrap() == want, "{name} by {chunk}");
            }
            let mut lines =
                TrajectoryLines::new(Vec::new(), TrajectoryFormat::from_path(&batch), 7).unwrap();
            for (t, s) in tr.t.iter().zip(&tr.states) {
                lines.push(*t, s).unwrap();
            }
            assert!(lines.finish().unwrap() == want, "{name} by lines");
        }
    }

    #[test]
    fn a_failed_producer_leaves_the_old_file_and_no_temporary() {
        let tr = traj(10);
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("t.csv");
        std::fs::write(&p, "old").unwrap();
        let r: Result<((), usize), std::io::Error> = write_trajectory_blocks(&p, |sink| {
            sink(StateBlock {
                t: tr.t[..3].to_vec(),
                states: tr.states[..3].to_vec(),
            })?;
            Err(std::io::Error::other("NaN at sample 3"))
        });
        assert_eq!(r.unwrap_err().to_string(), "NaN at sample 3");
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "old");
        assert_eq!(std::fs::read_dir(d.path()).unwrap().count(), 1);
    }
}
