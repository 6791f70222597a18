//! External trajectories: TUM, footmark's trajectory CSV, a plain CSV of positions, and
//! pyshoe's `.mat` `gt` (a dense truth), read into the project's [`Trajectory`] in the
//! navigation frame (z-up).
//!
//! # Formats
//! - **TUM** (`.tum`, `.txt`, or any file whose first data line has 8 fields separated by
//!   white space): `timestamp tx ty tz qx qy qz qw`, time \[s\], position \[m\], unit
//!   quaternion body to navigation (Hamilton, scalar last as TUM writes it). Lines
//!   starting with `#` and blank lines are skipped.
//! - **CSV with a header** (`.csv` and anything else): a header line naming the columns,
//!   comma separated. Positions from `x,y,z` (also `px,py,pz`, `tx,ty,tz`, `pos_x,...`,
//!   `p_x,...`), time \[s\] from `t` (also `time`, `timestamp`, `ts`, `time_s`) when there
//!   is one, else from [`TrajReadOptions::rate_hz`] (`t_i = i / rate`). Velocity `vx,vy,vz`
//!   \[m/s\] and attitude `qw,qx,qy,qz` are read when all their columns are present; other
//!   columns are ignored. footmark's own CSV (`t,px,py,pz,vx,vy,vz,qw,qx,qy,qz`) is this
//!   layout. Lines starting with `#` before the header and blank lines are skipped.
//! - **pyshoe `.mat`**: `gt` (N x 3 \[m\], one row per IMU sample) at the times `ts` \[s\].
//!   Rows that are NaN (capture dropouts) are kept as NaN positions; scorers skip them.
//!
//! # Frames
//! The file's frame is declared with [`TrajFrame`]; positions, velocities and attitudes
//! are converted to footmark's navigation frame (z-up, right-handed):
//! - [`TrajFrame::ZUp`]: kept as they are (footmark's own files, ENU, Vicon z-up).
//! - [`TrajFrame::ZDown`]: NED-style (x north, y east, z down). The frame is turned 180
//!   degrees about its x axis: `(x, y, z) -> (x, -y, -z)` for positions and velocities
//!   (x north, y west, z up) and `q -> q_x(pi) * q` for attitudes (the body frame is
//!   unchanged). This is the project's convention for pyshoe's z-down frame.
//! - [`TrajFrame::PyshoeOutput`]: pyshoe's output frame (its z-down frame with only z
//!   flipped, the frame of its `gt` Vicon truth): `(x, y, z) -> (x, -y, z)`, attitudes
//!   `(w, x, y, z) -> (w, -x, y, -z)` (both frames mirrored alike). The default of `.mat`.
//!
//! Every error names the file, then the line (1-based, as an editor shows it) and the
//! column, then the cause.

use crate::ReadError;
use footmark_core::{NavState, Trajectory};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use std::path::Path;

/// Layout of an external trajectory file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrajInFormat {
    /// `timestamp tx ty tz qx qy qz qw`, white-space separated.
    Tum,
    /// A comma-separated file with a header naming its columns (footmark's CSV included).
    Csv,
    /// pyshoe's `.mat` trial: `gt` at `ts`.
    PyshoeMat,
    /// A ROS bag (MCAP): its `geometry_msgs/PoseStamped`, `nav_msgs/Odometry` or
    /// `nav_msgs/Path` topic (see docs/bags.md).
    Bag,
}

impl TrajInFormat {
    /// The name printed in results: `tum`, `csv`, `pyshoe-mat`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Tum => "tum",
            Self::Csv => "csv",
            Self::PyshoeMat => "pyshoe-mat",
            Self::Bag => "bag",
        }
    }

    /// Parses `tum`, `csv` or `mat` (also `pyshoe-mat`).
    pub fn parse(s: &str) -> Option<Self> {
        match s.to_ascii_lowercase().as_str() {
            "tum" => Some(Self::Tum),
            "csv" => Some(Self::Csv),
            "mat" | "pyshoe-mat" | "pyshoe" => Some(Self::PyshoeMat),
            "bag" | "mcap" => Some(Self::Bag),
            _ => None,
        }
    }

    /// The format of a file by extension (`.mat`, `.tum`/`.txt`), else by its first data
    /// line: 8 white-space separated fields and no comma is TUM, anything else CSV.
    pub fn detect(path: &Path, text_head: Option<&str>) -> Self {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(|e| e.to_ascii_lowercase());
        if crate::bag_kind(path).is_some() {
            return Self::Bag;
        }
        match ext.as_deref() {
            Some("mat") => return Self::PyshoeMat,
            Some("tum") => return Self::Tum,
            Some("csv") => return Self::Csv,
            _ => {}
        }
        let first = text_head.and_then(|t| {
            t.lines()
                .map(str::trim)
                .find(|l| !l.is_empty() && !l.starts_with('#'))
        });
        match first {
            Some(l) if !l.contains(',') && l.split_whitespace().count() == 8 => Self::Tum,
            _ if ext.as_deref() == Some("txt") => Self::Tum,
            _ => Self::Csv,
        }
    }
}

/// The frame a trajectory file is expressed in (see the module documentation for the
/// exact conversions to footmark's z-up navigation frame).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum TrajFrame {
    /// z up (footmark, ENU, Vicon): unchanged.
    ZUp,
    /// z down, NED-style (x north, y east, z down): turned 180 degrees about x.
    ZDown,
    /// pyshoe's output frame (and its `gt`): y mirrored, `(x, y, z) -> (x, -y, z)`.
    PyshoeOutput,
}

impl TrajFrame {
    /// The name printed in results: `z-up`, `z-down`, `pyshoe`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::ZUp => "z-up",
            Self::ZDown => "z-down",
            Self::PyshoeOutput => "pyshoe",
        }
    }

    /// Parses `z-up` (also `zup`, `enu`), `z-down` (also `zdown`, `ned`) or `pyshoe`.
    pub fn parse(s: &str) -> Option<Self> {
        match s.to_ascii_lowercase().as_str() {
            "z-up" | "zup" | "up" | "enu" => Some(Self::ZUp),
            "z-down" | "zdown" | "down" | "ned" => Some(Self::ZDown),
            "pyshoe" | "pyshoe-output" => Some(Self::PyshoeOutput),
            _ => None,
        }
    }

    /// A position or velocity of this frame in footmark's z-up navigation frame.
    pub fn vector_to_z_up(&self, v: Vector3<f64>) -> Vector3<f64> {
        match self {
            Self::ZUp => v,
            Self::ZDown => Vector3::new(v.x, -v.y, -v.z),
            Self::PyshoeOutput => Vector3::new(v.x, -v.y, v.z),
        }
    }

    /// An attitude (body to this frame) as body to footmark's z-up navigation frame.
    pub fn attitude_to_z_up(&self, q: UnitQuaternion<f64>) -> UnitQuaternion<f64> {
        match self {
            Self::ZUp => q,
            Self::ZDown => {
                let qx = UnitQuaternion::new_unchecked(Quaternion::new(0.0, 1.0, 0.0, 0.0));
                qx * q
            }
            Self::PyshoeOutput => {
                let c = q.quaternion();
                UnitQuaternion::new_unchecked(Quaternion::new(c.w, -c.i, c.j, -c.k))
            }
        }
    }
}

/// How to read an external trajectory.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TrajReadOptions {
    /// The layout; `None` detects it ([`TrajInFormat::detect`]).
    pub format: Option<TrajInFormat>,
    /// The file's frame; `None` means z-up, except pyshoe's `.mat` (its output frame).
    pub frame: Option<TrajFrame>,
    /// Sample rate \[Hz\] of a CSV without a time column (`t_i = i / rate_hz`). An error
    /// for files that have a time column.
    pub rate_hz: Option<f64>,
}

/// A trajectory read from a file, in footmark's navigation frame (z-up).
#[derive(Debug, Clone, PartialEq)]
pub struct ExternalTrajectory {
    /// Times \[s\] (file clock) and states: positions \[m\]; velocities \[m/s\] (zero when the
    /// file has none); attitudes body to navigation (identity when the file has none).
    pub traj: Trajectory,
    /// The layout read.
    pub format: TrajInFormat,
    /// The frame the file was declared in (converted from).
    pub frame: TrajFrame,
    /// The file has attitudes.
    pub has_attitude: bool,
    /// The file has velocities.
    pub has_velocity: bool,
    /// Where the times came from: the column name, `ts` (.mat), or `rate <Hz> Hz`.
    pub time_source: String,
}

/// Reads an external trajectory (see the module documentation for layouts and frames).
/// Times must be finite and strictly increasing, positions finite (except pyshoe `gt`
/// dropouts, kept as NaN), quaternions of nonzero norm (normalised
/// on reading unless unit to within 1e-12, then kept bit for bit).
pub fn read_trajectory(
    path: &Path,
    opts: &TrajReadOptions,
) -> Result<ExternalTrajectory, ReadError> {
    read_trajectory_topic(path, opts, None)
}

/// [`read_trajectory`] with the topic of a bag to read (`--topic`; `None`: the bag's
/// only `PoseStamped`, `Odometry` or `Path` topic). A topic given for a file that is not
/// a bag is an error.
pub fn read_trajectory_topic(
    path: &Path,
    opts: &TrajReadOptions,
    topic: Option<&str>,
) -> Result<ExternalTrajectory, ReadError> {
    if let Some(r) = opts.rate_hz {
        if !(r.is_finite() && r > 0.0) {
            return Err(ReadError::Option {
                path: path.to_path_buf(),
                option: "rate",
                msg: format!("{r} Hz is not a finite rate above 0"),
            });
        }
    }
    let is_bag = matches!(opts.format, Some(TrajInFormat::Bag))
        || (opts.format.is_none() && crate::bag_kind(path).is_some());
    if is_bag {
        if opts.rate_hz.is_some() {
            return Err(rate_with_times(path, "header.stamp"));
        }
        return crate::bag::read_trajectory_bag(path, opts.frame.unwrap_or(TrajFrame::ZUp), topic);
    }
    if let Some(t) = topic {
        return Err(ReadError::Option {
            path: path.to_path_buf(),
            option: "--topic",
            msg: format!("'{t}': only a ROS bag has topics"),
        });
    }
    let is_mat = matches!(opts.format, Some(TrajInFormat::PyshoeMat))
        || (opts.format.is_none() && TrajInFormat::detect(path, None) == TrajInFormat::PyshoeMat);
    if is_mat {
        if opts.rate_hz.is_some() {
            return Err(rate_with_times(path, "ts"));
        }
        let trial = crate::read_pyshoe_mat(path)?;
        let frame = opts.frame.unwrap_or(TrajFrame::PyshoeOutput);
        let gt = trial.log.truth().ok_or_else(|| ReadError::Field {
            path: path.to_path_buf(),
            field: "gt".into(),
            msg: if trial.sparse_truth.is_some() {
                "sparse (pyshoe hallway layout with gt_idx): not a dense trajectory".into()
            } else {
                "missing: no dense ground truth in this file".into()
            },
        })?;
        let states = gt
            .iter()
            .map(|p| NavState {
                p: frame.vector_to_z_up(*p),
                ..NavState::default()
            })
            .collect();
        return Ok(ExternalTrajectory {
            traj: Trajectory {
                t: trial.log.t().to_vec(),
                states,
            },
            format: TrajInFormat::PyshoeMat,
            frame,
            has_attitude: false,
            has_velocity: false,
            time_source: "ts".into(),
        });
    }
    let bytes = std::fs::read(path).map_err(|e| ReadError::io(path, e))?;
    let text = std::str::from_utf8(&bytes).map_err(|e| ReadError::Line {
        path: path.to_path_buf(),
        line: line_of_byte(&bytes, e.valid_up_to()),
        msg: "not UTF-8 text".into(),
    })?;
    parse_trajectory(path, text, opts)
}

/// [`read_trajectory`] on the text of a TUM or CSV file (`path` names it in errors and
/// selects the layout by extension when `opts.format` is `None`).
pub fn parse_trajectory(
    path: &Path,
    text: &str,
    opts: &TrajReadOptions,
) -> Result<ExternalTrajectory, ReadError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let format = opts
        .format
        .unwrap_or_else(|| TrajInFormat::detect(path, Some(text)));
    let frame = opts.frame.unwrap_or(TrajFrame::ZUp);
    if text.trim().is_empty() {
        return Err(ReadError::Empty {
            path: path.to_path_buf(),
        });
    }
    let mut r = match format {
        TrajInFormat::Tum => {
            if opts.rate_hz.is_some() {
                return Err(rate_with_times(path, "timestamp"));
            }
            parse_tum(path, text)?
        }
        TrajInFormat::Csv => parse_csv(path, text, opts.rate_hz)?,
        TrajInFormat::PyshoeMat => {
            return Err(ReadError::Mat {
                path: path.to_path_buf(),
                msg: "a pyshoe .mat file is binary: read it with read_trajectory".into(),
            })
        }
        TrajInFormat::Bag => {
            return Err(bag_err_text(path));
        }
    };
    for s in &mut r.traj.states {
        s.p = frame.vector_to_z_up(s.p);
        s.v = frame.vector_to_z_up(s.v);
        s.q = frame.attitude_to_z_up(s.q);
    }
    r.frame = frame;
    Ok(r)
}

fn bag_err_text(path: &Path) -> ReadError {
    crate::bag::bag_err(
        path,
        String::new(),
        "a ROS bag is binary: read it with read_trajectory",
    )
}

fn rate_with_times(path: &Path, col: &str) -> ReadError {
    ReadError::Option {
        path: path.to_path_buf(),
        option: "rate",
        msg: format!("the file has its own times (column '{col}'): drop the rate"),
    }
}

fn line_of_byte(bytes: &[u8], at: usize) -> u64 {
    bytes[..at.min(bytes.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count() as u64
        + 1
}

const TUM_COLUMNS: [&str; 8] = ["timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"];

fn cell_err(path: &Path, line: u64, column: &str, msg: String) -> ReadError {
    ReadError::Cell {
        path: path.to_path_buf(),
        line,
        column: column.to_string(),
        msg,
    }
}

fn number(path: &Path, line: u64, column: &str, cell: &str) -> Result<f64, ReadError> {
    let v: f64 = cell.trim().parse().map_err(|_| {
        cell_err(
            path,
            line,
            column,
            format!("'{}' is not a number", cell.trim()),
        )
    })?;
    if !v.is_finite() {
        return Err(cell_err(
            path,
            line,
            column,
            format!("'{}' is not finite", cell.trim()),
        ));
    }
    Ok(v)
}

/// Appends time `t` after checking it follows `prev`.
fn push_time(
    path: &Path,
    line: u64,
    column: &str,
    times: &mut Vec<f64>,
    t: f64,
) -> Result<(), ReadError> {
    if let Some(&prev) = times.last() {
        if t <= prev {
            return Err(cell_err(
                path,
                line,
                column,
                format!("time {t} s is not after the previous row's {prev} s"),
            ));
        }
    }
    times.push(t);
    Ok(())
}

/// The attitude of `[w, x, y, z]` read in `column` of `line`.
fn quaternion(
    path: &Path,
    line: u64,
    column: &str,
    [w, x, y, z]: [f64; 4],
) -> Result<UnitQuaternion<f64>, ReadError> {
    let q = Quaternion::new(w, x, y, z);
    let n = q.norm();
    if !n.is_finite() {
        return Err(cell_err(
            path,
            line,
            column,
            format!("the quaternion ({w}, {x}, {y}, {z}) (w, x, y, z) has an infinite norm: no attitude"),
        ));
    }
    if n <= 1e-9 {
        return Err(cell_err(
            path,
            line,
            column,
            format!("the quaternion ({w}, {x}, {y}, {z}) (w, x, y, z) has no direction (norm {n})"),
        ));
    }
    // a quaternion written as unit (to within rounding) is kept bit for bit
    if (n - 1.0).abs() <= 1e-12 {
        Ok(UnitQuaternion::new_unchecked(q))
    } else {
        Ok(UnitQuaternion::from_quaternion(q))
    }
}

/// The lines of `text`, ended by LF, CR LF or CR alone (classic Mac text).
fn lines_any(text: &str) -> impl Iterator<Item = &str> {
    let mut rest = Some(text);
    std::iter::from_fn(move || {
        let r = rest?;
        match r.find(['\n', '\r']) {
            Some(i) => {
                let skip = if r[i..].starts_with("\r\n") { 2 } else { 1 };
                rest = Some(&r[i + skip..]).filter(|t| !t.is_empty());
                Some(&r[..i])
            }
            None => {
                rest = None;
                Some(r)
            }
        }
    })
}

/// Fastest and slowest median sample rates of a trajectory file \[Hz\]: a median period
/// over a second (times in ms read as s give 0.001 of the true rate) or under 10 us is no
/// dense trajectory.
pub const TRAJ_RATE_RANGE_HZ: (f64, f64) = (1.0, 1e5);

/// The shortest interval between two rows \[s\] that is an error as a gap (and only when
/// it is also over 100 median periods): scoring would interpolate across it.
pub const TRAJ_MAX_GAP_S: f64 = 10.0;

/// The largest position coordinate \[m\] a trajectory file may hold: beyond the Earth's
/// size (ECEF coordinates are about 6.4e6 m), no walk; also what keeps squared errors
/// finite.
pub const TRAJ_MAX_COORD_M: f64 = 1e7;

/// The batch IMU reader's time checks for a trajectory ([`TRAJ_RATE_RANGE_HZ`],
/// [`TRAJ_MAX_GAP_S`]) and the position bound ([`TRAJ_MAX_COORD_M`]); `lines`: the line of
/// each row.
fn check_rows(
    path: &Path,
    traj: &Trajectory,
    lines: &[u64],
    time_col: &str,
) -> Result<(), ReadError> {
    let axes = ["x", "y", "z"];
    for (k, s) in traj.states.iter().enumerate() {
        if let Some(a) = (0..3).find(|&a| s.p[a].abs() > TRAJ_MAX_COORD_M) {
            return Err(cell_err(
                path,
                lines[k],
                axes[a],
                format!(
                    "position {:e} m is beyond {TRAJ_MAX_COORD_M:e} m (larger than the Earth): no walk",
                    s.p[a]
                ),
            ));
        }
    }
    if traj.t.len() < 3 {
        return Ok(());
    }
    let mut d: Vec<f64> = traj.t.windows(2).map(|w| w[1] - w[0]).collect();
    let worst = (0..d.len())
        .max_by(|&a, &b| d[a].total_cmp(&d[b]))
        .unwrap_or(0);
    let gap = d[worst];
    let mid = d.len() / 2;
    let period = *d.select_nth_unstable_by(mid, f64::total_cmp).1;
    let rate = 1.0 / period;
    let (lo, hi) = TRAJ_RATE_RANGE_HZ;
    if !(lo..=hi).contains(&rate) {
        let hint = if rate < lo && (lo..=hi).contains(&(rate * 1e3)) {
            " (time stamps in ms? store them in s)"
        } else if rate < lo && (lo..=hi).contains(&(rate * 1e6)) {
            " (time stamps in us? store them in s)"
        } else if rate < lo && (lo..=hi).contains(&(rate * 1e9)) {
            " (time stamps in ns? store them in s)"
        } else {
            ""
        };
        return Err(ReadError::Implausible {
            path: path.to_path_buf(),
            sample: None,
            msg: format!(
                "column '{time_col}': median sample period {period} s ({rate:.6} Hz) is outside the {lo}-{hi} Hz of a dense trajectory{hint}"
            ),
        });
    }
    if gap > TRAJ_MAX_GAP_S && gap > 100.0 * period {
        return Err(ReadError::Line {
            path: path.to_path_buf(),
            line: lines[worst + 1],
            msg: format!(
                "column '{time_col}': a gap of {gap} s after line {} (the median period is {period} s): scoring would interpolate across it; split the file",
                lines[worst]
            ),
        });
    }
    Ok(())
}

fn parse_tum(path: &Path, text: &str) -> Result<ExternalTrajectory, ReadError> {
    let mut traj = Trajectory::default();
    let mut rows = Vec::new();
    for (i, raw) in lines_any(text).enumerate() {
        let line = i as u64 + 1;
        let l = raw.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = l.split_whitespace().collect();
        if cells.len() != 8 {
            let hint = if l.contains(',') {
                " (commas: is this a CSV? give the format csv)"
            } else {
                ""
            };
            return Err(ReadError::Line {
                path: path.to_path_buf(),
                line,
                msg: format!(
                    "expected 8 fields (timestamp tx ty tz qx qy qz qw), found {}{hint}",
                    cells.len()
                ),
            });
        }
        let mut v = [0.0; 8];
        for (k, c) in cells.iter().enumerate() {
            v[k] = number(path, line, TUM_COLUMNS[k], c)?;
        }
        push_time(path, line, "timestamp", &mut traj.t, v[0])?;
        let q = quaternion(path, line, "qw", [v[7], v[4], v[5], v[6]])?;
        traj.states.push(NavState {
            p: Vector3::new(v[1], v[2], v[3]),
            v: Vector3::zeros(),
            q,
        });
        rows.push(line);
    }
    if traj.is_empty() {
        return Err(ReadError::Empty {
            path: path.to_path_buf(),
        });
    }
    check_rows(path, &traj, &rows, "timestamp")?;
    Ok(ExternalTrajectory {
        traj,
        format: TrajInFormat::Tum,
        frame: TrajFrame::ZUp,
        has_attitude: true,
        has_velocity: false,
        time_source: "timestamp".into(),
    })
}

/// The index of the first header name among `names` (case-insensitive, trimmed).
fn find(header: &[String], names: &[&str]) -> Option<usize> {
    names
        .iter()
        .find_map(|n| header.iter().position(|h| h.eq_ignore_ascii_case(n)))
}

/// Three columns named by one of the `prefixes` + `x`, `y`, `z` (e.g. `p` -> px,py,pz).
fn find3(header: &[String], prefixes: &[&str]) -> Option<[usize; 3]> {
    prefixes.iter().find_map(|pre| {
        let f = |a: &str| find(header, &[&format!("{pre}{a}")]);
        Some([f("x")?, f("y")?, f("z")?])
    })
}

fn parse_csv(
    path: &Path,
    text: &str,
    rate_hz: Option<f64>,
) -> Result<ExternalTrajectory, ReadError> {
    let mut lines = lines_any(text).enumerate().map(|(i, l)| (i as u64 + 1, l));
    let Some((header_line, header)) = lines
        .by_ref()
        .find(|(_, l)| !(l.trim().is_empty() || l.trim_start().starts_with('#')))
    else {
        return Err(ReadError::Empty {
            path: path.to_path_buf(),
        });
    };
    let cols = CsvColumns::find(path, header_line, header, rate_hz)?;
    let mut traj = Trajectory::default();
    let mut rows = Vec::new();
    for (line, raw) in lines {
        let l = raw.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        cols.push_row(path, line, l, &mut traj)?;
        rows.push(line);
    }
    if traj.is_empty() {
        return Err(ReadError::Line {
            path: path.to_path_buf(),
            line: header_line,
            msg: "a header but no rows".into(),
        });
    }
    let time_col = match cols.clock {
        Clock::Column(k) => cols.names[k].as_str(),
        Clock::Rate(_) => "t",
    };
    check_rows(path, &traj, &rows, time_col)?;
    Ok(ExternalTrajectory {
        traj,
        format: TrajInFormat::Csv,
        frame: TrajFrame::ZUp,
        has_attitude: cols.quat.is_some(),
        has_velocity: cols.vel.is_some(),
        time_source: match cols.clock {
            Clock::Column(k) => cols.names[k].clone(),
            Clock::Rate(r) => format!("rate {r} Hz"),
        },
    })
}

/// The columns of a CSV trajectory, from its header.
struct CsvColumns {
    /// The header's names, trimmed.
    names: Vec<String>,
    /// Line of the header (1-based).
    header_line: u64,
    pos: [usize; 3],
    clock: Clock,
    vel: Option<[usize; 3]>,
    /// w, x, y, z.
    quat: Option<[usize; 4]>,
}

impl CsvColumns {
    /// The columns named by `header` (line `header_line`); `rate_hz` stands for a time
    /// column, and is refused beside one.
    fn find(
        path: &Path,
        header_line: u64,
        header: &str,
        rate_hz: Option<f64>,
    ) -> Result<Self, ReadError> {
        let header_err = |msg: String| ReadError::Header {
            path: path.to_path_buf(),
            msg,
        };
        let names: Vec<String> = header
            .split(',')
            .map(|h| h.trim().trim_start_matches('\u{feff}').to_string())
            .collect();
        if names.iter().any(|n| n.parse::<f64>().is_ok()) {
            return Err(header_err(format!(
                "line {header_line} is data, not a header: a CSV trajectory needs a header naming x,y,z (and t, or give a rate)"
            )));
        }
        let pos = find3(&names, &["", "p", "t", "pos_", "p_", "position_"]).ok_or_else(|| {
            header_err(format!(
                "no position columns x,y,z (or px,py,pz, tx,ty,tz, pos_x,...) in '{}'",
                header.trim()
            ))
        })?;
        let time = find(&names, &["t", "time", "timestamp", "ts", "time_s", "t_s"]);
        let clock = match (time, rate_hz) {
            (Some(k), Some(_)) => return Err(rate_with_times(path, &names[k])),
            (Some(k), None) => Clock::Column(k),
            (None, Some(r)) => Clock::Rate(r),
            (None, None) => {
                return Err(header_err(format!(
                    "no time column (t, time, timestamp) in '{}': give the sample rate",
                    header.trim()
                )))
            }
        };
        let vel = find3(&names, &["v", "vel_", "v_", "velocity_"]);
        let quat = (|| {
            Some([
                find(&names, &["qw", "q_w"])?,
                find(&names, &["qx", "q_x"])?,
                find(&names, &["qy", "q_y"])?,
                find(&names, &["qz", "q_z"])?,
            ])
        })();
        Ok(Self {
            names,
            header_line,
            pos,
            clock,
            vel,
            quat,
        })
    }

    /// Appends the time and state of the data line `l` (line `line`) to `traj`.
    fn push_row(
        &self,
        path: &Path,
        line: u64,
        l: &str,
        traj: &mut Trajectory,
    ) -> Result<(), ReadError> {
        let names = &self.names;
        let cells: Vec<&str> = l.split(',').collect();
        if cells.len() != names.len() {
            return Err(ReadError::Line {
                path: path.to_path_buf(),
                line,
                msg: format!(
                    "{} fields, but the header (line {}) names {}",
                    cells.len(),
                    self.header_line,
                    names.len()
                ),
            });
        }
        let get = |k: usize| number(path, line, &names[k], cells[k]);
        let (t, tcol) = match self.clock {
            Clock::Column(k) => (get(k)?, names[k].as_str()),
            Clock::Rate(r) => (traj.t.len() as f64 / r, "t"),
        };
        push_time(path, line, tcol, &mut traj.t, t)?;
        let p = Vector3::new(get(self.pos[0])?, get(self.pos[1])?, get(self.pos[2])?);
        let v = match self.vel {
            Some(c) => Vector3::new(get(c[0])?, get(c[1])?, get(c[2])?),
            None => Vector3::zeros(),
        };
        let q = match self.quat {
            Some(c) => {
                let wxyz = [get(c[0])?, get(c[1])?, get(c[2])?, get(c[3])?];
                quaternion(path, line, &names[c[0]], wxyz)?
            }
            None => UnitQuaternion::identity(),
        };
        traj.states.push(NavState { p, v, q });
        Ok(())
    }
}

/// Where the times of a CSV come from.
#[derive(Clone, Copy)]
enum Clock {
    /// A column (its index).
    Column(usize),
    /// A sample rate \[Hz\]: `t_i = i / rate`.
    Rate(f64),
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn p(name: &str) -> PathBuf {
        PathBuf::from(name)
    }

    fn opts() -> TrajReadOptions {
        TrajReadOptions::default()
    }

    #[test]
    fn tum_reads_positions_and_scalar_last_quaternions() {
        let text = "# timestamp tx ty tz qx qy qz qw\n0.5 1 2 3 0 0 0.7071067811865476 0.7071067811865476\n\n1.0 4 5 6 0 0 0 1\n";
        let r = parse_trajectory(&p("a.tum"), text, &opts()).unwrap();
        assert_eq!(r.format, TrajInFormat::Tum);
        assert_eq!(r.traj.t, vec![0.5, 1.0]);
        assert_eq!(r.traj.states[1].p, Vector3::new(4.0, 5.0, 6.0));
        // 90 degrees about z: body x points along navigation y
        let bx = r.traj.states[0].q * Vector3::x();
        assert!((bx - Vector3::y()).norm() < 1e-12);
        assert!(r.has_attitude && !r.has_velocity);
    }

    #[test]
    fn footmark_csv_round_trips_bit_for_bit() {
        let mut traj = Trajectory::default();
        for i in 0..50 {
            let a = i as f64 * 0.37;
            traj.t.push(i as f64 / 200.0 + 1e-3);
            traj.states.push(NavState {
                p: Vector3::new(a.sin() * 3.1, a.cos() / 7.0, 1e-7 * a),
                v: Vector3::new(0.1 * a, -a, 2.0),
                q: UnitQuaternion::from_euler_angles(0.1 * a, -0.2, a),
            });
        }
        let dir = tempfile::tempdir().unwrap();
        for name in ["t.csv", "t.tum"] {
            let f = dir.path().join(name);
            crate::write_trajectory(&f, &traj).unwrap();
            let r = read_trajectory(&f, &opts()).unwrap();
            assert_eq!(r.traj.t, traj.t, "{name}");
            for (a, b) in r.traj.states.iter().zip(&traj.states) {
                assert_eq!(a.p, b.p, "{name}");
                // the writer's quaternion components read back as they were written
                assert_eq!(a.q.coords, b.q.coords, "{name}");
                if name.ends_with("csv") {
                    assert_eq!(a.v, b.v);
                }
            }
        }
    }

    #[test]
    fn plain_csv_with_a_rate_and_extra_columns() {
        let text = "x,y,z,quality\n1,2,3,9\n4,5,6,9\n7,8,9,9\n";
        let o = TrajReadOptions {
            rate_hz: Some(100.0),
            ..opts()
        };
        let r = parse_trajectory(&p("a.csv"), text, &o).unwrap();
        assert_eq!(r.traj.t, vec![0.0, 0.01, 0.02]);
        assert_eq!(r.traj.states[2].p, Vector3::new(7.0, 8.0, 9.0));
        assert_eq!(r.time_source, "rate 100 Hz");
        // the rate is required without a time column, refused with one
        let e = parse_trajectory(&p("a.csv"), text, &opts()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "a.csv: header: no time column (t, time, timestamp) in 'x,y,z,quality': give the sample rate"
        );
        let e = parse_trajectory(&p("b.csv"), "time,x,y,z\n0,1,2,3\n", &o).unwrap_err();
        assert_eq!(
            e.to_string(),
            "b.csv: option rate: the file has its own times (column 'time'): drop the rate"
        );
    }

    #[test]
    fn z_down_is_turned_about_x() {
        let text = "t,x,y,z,qw,qx,qy,qz\n0,1,2,3,1,0,0,0\n";
        let o = TrajReadOptions {
            frame: Some(TrajFrame::ZDown),
            ..opts()
        };
        let r = parse_trajectory(&p("ned.csv"), text, &o).unwrap();
        let s = r.traj.states[0];
        assert_eq!(s.p, Vector3::new(1.0, -2.0, -3.0));
        // body aligned with NED: its z axis (down) points along -z of the z-up frame
        assert!((s.q * Vector3::z() + Vector3::z()).norm() < 1e-12);
        assert!((s.q * Vector3::x() - Vector3::x()).norm() < 1e-12);
        // the quaternion conversion agrees with the position conversion for any attitude
        let q = UnitQuaternion::from_euler_angles(0.3, -0.4, 1.1);
        // z-down: the body frame is unchanged, a body vector maps as the frame turns
        let u = Vector3::new(0.2, -0.7, 0.5);
        let f = TrajFrame::ZDown;
        assert!((f.attitude_to_z_up(q) * u - f.vector_to_z_up(q * u)).norm() < 1e-12);
        // pyshoe's mirrored frame: the body is mirrored alike
        let f = TrajFrame::PyshoeOutput;
        let got = f.attitude_to_z_up(q) * f.vector_to_z_up(u);
        assert!((got - f.vector_to_z_up(q * u)).norm() < 1e-12);
    }

    #[test]
    fn malformed_files_name_file_line_and_column() {
        let cases: [(&str, &str, &str); 8] = [
            (
                "a.tum",
                "# c\n0 1 2 3 0 0 0 1\n0.1 1 2 x 0 0 0 1\n",
                "a.tum: line 3, column 'tz': 'x' is not a number",
            ),
            (
                "a.tum",
                "0 1 2 3 0 0 0 1\n0.1 1 2 3 0 0 1\n",
                "a.tum: line 2: expected 8 fields (timestamp tx ty tz qx qy qz qw), found 7",
            ),
            (
                "a.tum",
                "0 1 2 3 0 0 0 1\n0 1 2 3 0 0 0 1\n",
                "a.tum: line 2, column 'timestamp': time 0 s is not after the previous row's 0 s",
            ),
            (
                "a.tum",
                "0 1 2 3 0 0 0 0\n",
                "a.tum: line 1, column 'qw': the quaternion (0, 0, 0, 0) (w, x, y, z) has no direction (norm 0)",
            ),
            (
                "a.csv",
                "t,x,y,z\n0,1,2,3\n1,1,nan,3\n",
                "a.csv: line 3, column 'y': 'nan' is not finite",
            ),
            (
                "a.csv",
                "t,x,y,z\n0,1,2,3\n1,1,3\n",
                "a.csv: line 3: 3 fields, but the header (line 1) names 4",
            ),
            (
                "a.csv",
                "t,a,b,c\n0,1,2,3\n",
                "a.csv: header: no position columns x,y,z (or px,py,pz, tx,ty,tz, pos_x,...) in 't,a,b,c'",
            ),
            (
                "a.csv",
                "0,1,2,3\n",
                "a.csv: header: line 1 is data, not a header: a CSV trajectory needs a header naming x,y,z (and t, or give a rate)",
            ),
        ];
        for (name, text, msg) in cases {
            let e = parse_trajectory(&p(name), text, &opts()).unwrap_err();
            assert_eq!(e.to_string(), msg);
        }
        let e = parse_trajectory(&p("e.csv"), "\n \n", &opts()).unwrap_err();
        assert_eq!(e.to_string(), "e.csv: the file is empty");
    }

    #[test]
    fn detection_by_extension_then_content() {
        assert_eq!(
            TrajInFormat::detect(&p("x.txt"), Some("0 1 2 3 0 0 0 1")),
            TrajInFormat::Tum
        );
        assert_eq!(
            TrajInFormat::detect(&p("x.dat"), Some("# h\n0 1 2 3 0 0 0 1")),
            TrajInFormat::Tum
        );
        assert_eq!(
            TrajInFormat::detect(&p("x.dat"), Some("t,x,y,z")),
            TrajInFormat::Csv
        );
        assert_eq!(
            TrajInFormat::detect(&p("x.MAT"), None),
            TrajInFormat::PyshoeMat
        );
    }

    /// pyshoe's dense `gt` at `ts`, mirrored into the z-up frame as the evaluation does.
    #[test]
    fn pyshoe_mat_gt_is_a_dense_truth() {
        let f = footmark_testdata::pyshoe_vicon_dir()
            .unwrap()
            .join("2017-11-22-11-22-03.mat");
        let trial = crate::read_pyshoe_mat(&f).unwrap();
        let r = read_trajectory(&f, &opts()).unwrap();
        assert_eq!(r.format, TrajInFormat::PyshoeMat);
        assert_eq!(r.frame, TrajFrame::PyshoeOutput);
        assert_eq!(r.traj.t, trial.log.t());
        let gt = trial.log.truth().unwrap();
        assert_eq!(r.traj.len(), gt.len());
        for (s, g) in r.traj.states.iter().zip(gt).step_by(97) {
            assert_eq!(s.p, Vector3::new(g.x, -g.y, g.z));
        }
        let o = TrajReadOptions {
            frame: Some(TrajFrame::ZUp),
            ..opts()
        };
        assert_eq!(read_trajectory(&f, &o).unwrap().traj.states[5].p, gt[5]);
        let o = TrajReadOptions {
            rate_hz: Some(200.0),
            ..opts()
        };
        let e = read_trajectory(&f, &o).unwrap_err().to_string();
        assert!(
            e.ends_with("option rate: the file has its own times (column 'ts'): drop the rate"),
            "{e}"
        );
    }
}
