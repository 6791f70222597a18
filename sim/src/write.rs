//! Writing simulated trials: pyshoe's .mat layout, triggers and per-sample motion labels
//! (the project's IMU CSV is `footmark_io::write_imu_csv` of the trial's log). All writes are atomic; numbers use Rust's shortest
//! round-trip formatting, so files are byte-identical for identical trials.

use super::SimTrial;
use footmark_core::atomic::write_atomic;
use footmark_io::{write_mat, MatValue};
use std::path::Path;

/// pyshoe's layout: `imu` (N x 6), `ts` (1 x N), `gt` (N x 3) and `zv_truth` (1 x N
/// int64, the true stillness), readable by [`footmark_io::read_pyshoe_mat`].
pub fn write_pyshoe_mat(path: &Path, trial: &SimTrial) -> std::io::Result<()> {
    let log = &trial.log;
    let n = log.len();
    let mut imu = Vec::with_capacity(6 * n);
    for c in 0..3 {
        imu.extend(log.accel().iter().map(|a| a[c]));
    }
    for c in 0..3 {
        imu.extend(log.gyro().iter().map(|g| g[c]));
    }
    let mut arrays = vec![
        (
            "imu",
            MatValue::Double {
                rows: n,
                cols: 6,
                data: imu,
            },
        ),
        (
            "ts",
            MatValue::Double {
                rows: 1,
                cols: n,
                data: log.t().to_vec(),
            },
        ),
    ];
    if let Some(p) = log.truth() {
        let mut gt = Vec::with_capacity(3 * n);
        for c in 0..3 {
            gt.extend(p.iter().map(|x| x[c]));
        }
        arrays.push((
            "gt",
            MatValue::Double {
                rows: n,
                cols: 3,
                data: gt,
            },
        ));
    }
    arrays.push((
        "zv_truth",
        MatValue::Int64 {
            rows: 1,
            cols: n,
            data: trial.stance.iter().map(|&s| s as i64).collect(),
        },
    ));
    write_mat(path, &arrays)
}

/// Trigger presses: `t,marker` (s in the log's time base, marker number 1-based).
pub fn write_triggers_csv(path: &Path, trial: &SimTrial) -> std::io::Result<()> {
    write_atomic(path, |w| {
        writeln!(w, "t,marker")?;
        for (t, m) in trial.triggers.iter().zip(&trial.marker_visits) {
            writeln!(w, "{t},{m}")?;
        }
        Ok(())
    })
}

/// Per-sample truth labels: `t,motion,label,stance` (log time \[s\], motion name, the
/// paper's integer label 0..5, 1 when the foot is truly still).
pub fn write_motion_csv(path: &Path, trial: &SimTrial) -> std::io::Result<()> {
    write_atomic(path, |w| {
        writeln!(w, "t,motion,label,stance")?;
        for ((t, m), s) in trial.log.t().iter().zip(&trial.motion).zip(&trial.stance) {
            writeln!(w, "{t},{},{},{}", m.name(), m.label(), *s as u8)?;
        }
        Ok(())
    })
}
