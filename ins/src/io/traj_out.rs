//! Trajectory writers: footmark CSV and TUM (for evo).

use super::write_atomic;
use crate::Trajectory;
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

/// Writes `t,px,py,pz,vx,vy,vz,qw,qx,qy,qz` rows (navigation frame z-up), atomically.
/// Numbers use Rust's shortest round-trip formatting, so reading them back is exact.
pub fn write_trajectory_csv(path: &Path, traj: &Trajectory) -> std::io::Result<()> {
    write_atomic(path, |w| {
        writeln!(w, "t,px,py,pz,vx,vy,vz,qw,qx,qy,qz")?;
        for (t, s) in traj.t.iter().zip(&traj.states) {
            let q = s.q.quaternion();
            writeln!(
                w,
                "{t},{},{},{},{},{},{},{},{},{},{}",
                s.p.x, s.p.y, s.p.z, s.v.x, s.v.y, s.v.z, q.w, q.i, q.j, q.k
            )?;
        }
        Ok(())
    })
}

/// Writes TUM rows `t x y z qx qy qz qw`, atomically.
pub fn write_trajectory_tum(path: &Path, traj: &Trajectory) -> std::io::Result<()> {
    write_atomic(path, |w| {
        writeln!(
            w,
            "# timestamp tx ty tz qx qy qz qw (footmark; navigation frame z-up)"
        )?;
        for (t, s) in traj.t.iter().zip(&traj.states) {
            let q = s.q.quaternion();
            writeln!(
                w,
                "{t} {} {} {} {} {} {} {}",
                s.p.x, s.p.y, s.p.z, q.i, q.j, q.k, q.w
            )?;
        }
        Ok(())
    })
}
