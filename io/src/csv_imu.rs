//! IMU samples from CSV files with a header row.
//!
//! Columns are found by name in any order: time (`t`, `time`, `timestamp`, ...), specific
//! force (`ax`, `acc_x`, `AccX`, `accel_x`, ...), angular rate (`gx`, `gyr_x`, `GyroX`,
//! `wx`, ...) and optional truth positions (`px`, `pos_x`, `gt_x`, ...). Case, spaces,
//! `_`, `-` and `.` are ignored, and a unit in brackets (`acc_x [g]`, `gyr_x (deg/s)`,
//! `time [ms]`) is honoured unless an option overrides it. Lines starting with `#` are
//! comments. The delimiter (`,`, `;` or tab) is detected from the header.

use super::ReadError;
use footmark_core::ImuLog;
use nalgebra::Vector3;
use std::io::Write;
use std::path::Path;

/// Unit of the specific-force columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AccelUnit {
    /// metres per second squared
    MetersPerSecond2,
    /// standard gravities (9.80665 m/s^2)
    G,
}

/// Unit of the angular-rate columns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GyroUnit {
    /// radians per second
    RadPerSecond,
    /// degrees per second (converted to rad/s on reading)
    DegPerSecond,
}

/// Unit of the time column.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeUnit {
    /// seconds \[s\]
    Seconds,
    /// milliseconds (1e-3 s)
    Milliseconds,
    /// microseconds (1e-6 s)
    Microseconds,
    /// nanoseconds (1e-9 s)
    Nanoseconds,
}

impl AccelUnit {
    /// Metres per second squared in one unit.
    pub(super) fn to_si(self) -> f64 {
        match self {
            AccelUnit::G => STANDARD_GRAVITY,
            AccelUnit::MetersPerSecond2 => 1.0,
        }
    }
}

impl GyroUnit {
    /// Radians per second in one unit.
    pub(super) fn to_si(self) -> f64 {
        match self {
            GyroUnit::DegPerSecond => std::f64::consts::PI / 180.0,
            GyroUnit::RadPerSecond => 1.0,
        }
    }
}

impl TimeUnit {
    /// Seconds in one unit.
    pub(super) fn to_seconds(self) -> f64 {
        match self {
            TimeUnit::Seconds => 1.0,
            TimeUnit::Milliseconds => 1e-3,
            TimeUnit::Microseconds => 1e-6,
            TimeUnit::Nanoseconds => 1e-9,
        }
    }
}

/// Options of [`read_csv`]. `None` units mean: from the header's unit annotation, else
/// the layout's documented units (SI for footmark's plain CSV; see [`crate::Layout`]).
#[derive(Debug, Clone, Default)]
pub struct CsvOptions {
    /// Unit of the specific-force columns; `None`: from the header, else the layout's.
    pub accel_unit: Option<AccelUnit>,
    /// Unit of the angular-rate columns; `None`: from the header, else the layout's.
    pub gyro_unit: Option<GyroUnit>,
    /// Unit of the time column; `None`: from the header, else the layout's.
    pub time_unit: Option<TimeUnit>,
    /// Sample rate \[Hz\] for files without a time column (required then).
    pub rate_hz: Option<f64>,
    /// Column convention when the file does not say (`--convention`; vendor layouts are
    /// detected from the file).
    pub convention: super::Convention,
    /// The sensor to read from a file of several (gaitmap's two-row header).
    pub sensor: Option<String>,
    /// The Imu topic of a ROS bag (`--topic`; `None`: the only one).
    pub topic: Option<String>,
    /// The clock of a ROS bag's samples (`--time`).
    pub bag_time: crate::BagTime,
}

/// Standard gravity \[m/s^2\] used for `g` units (footmark-core's
/// `footmark_core::units::STANDARD_GRAVITY`, re-exported).
pub use footmark_core::units::STANDARD_GRAVITY;

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Col {
    T,
    A(usize),
    G(usize),
    P(usize),
}

const TIME_NAMES: &[&str] = &[
    "t",
    "time",
    "times",
    "timestamp",
    "timestamps",
    "ts",
    "sec",
    "secs",
    "seconds",
    "times",
    "timesec",
    "timestampsec",
    "timestamps",
    "stamp",
];
const ACC_PREFIX: &[&str] = &[
    "a",
    "acc",
    "accel",
    "accl",
    "acceleration",
    "accelerometer",
    "f",
    "sf",
    "specificforce",
    "imuacc",
    "imuaccel",
    "linacc",
];
const GYR_PREFIX: &[&str] = &[
    "g",
    "gyr",
    "gyro",
    "gyroscope",
    "w",
    "omega",
    "rate",
    "angvel",
    "angularrate",
    "angularvelocity",
    "imugyro",
    "imugyr",
];
const POS_PREFIX: &[&str] = &[
    "p", "pos", "position", "gt", "gtpos", "truth", "mocap", "vicon",
];

/// Splits "acc_x \[m/s^2\]" into ("accx", Some("m/s^2")).
fn normalise(h: &str) -> (String, Option<String>) {
    let mut unit = None;
    let mut name = h.trim().to_string();
    for (open, close) in [('[', ']'), ('(', ')'), ('{', '}')] {
        if let (Some(a), Some(b)) = (name.find(open), name.rfind(close)) {
            if b > a {
                unit = Some(name[a + 1..b].trim().to_ascii_lowercase());
                name = format!("{}{}", &name[..a], &name[b + 1..]);
            }
        }
    }
    let key: String = name
        .chars()
        .filter(|c| c.is_ascii_alphanumeric())
        .map(|c| c.to_ascii_lowercase())
        .collect();
    (key, unit)
}

fn classify(key: &str) -> Option<Col> {
    if TIME_NAMES.contains(&key) {
        return Some(Col::T);
    }
    let axis = match key.chars().last()? {
        'x' => 0,
        'y' => 1,
        'z' => 2,
        _ => return None,
    };
    let stem = &key[..key.len() - 1];
    if ACC_PREFIX.contains(&stem) {
        Some(Col::A(axis))
    } else if GYR_PREFIX.contains(&stem) {
        Some(Col::G(axis))
    } else if POS_PREFIX.contains(&stem) {
        Some(Col::P(axis))
    } else {
        None
    }
}

fn accel_unit_from(u: &str) -> Option<AccelUnit> {
    match u.replace(' ', "").as_str() {
        "g" => Some(AccelUnit::G),
        "m/s^2" | "m/s2" | "ms^-2" | "ms-2" | "m/s/s" | "mps2" => Some(AccelUnit::MetersPerSecond2),
        _ => None,
    }
}

fn gyro_unit_from(u: &str) -> Option<GyroUnit> {
    match u.replace(' ', "").as_str() {
        "deg/s" | "dps" | "°/s" | "degs^-1" | "degree/s" | "degrees/s" => {
            Some(GyroUnit::DegPerSecond)
        }
        "rad/s" | "rads^-1" | "rps" => Some(GyroUnit::RadPerSecond),
        _ => None,
    }
}

fn time_unit_from(u: &str) -> Option<TimeUnit> {
    match u {
        "s" | "sec" | "seconds" => Some(TimeUnit::Seconds),
        "ms" => Some(TimeUnit::Milliseconds),
        "us" | "µs" => Some(TimeUnit::Microseconds),
        "ns" => Some(TimeUnit::Nanoseconds),
        _ => None,
    }
}

/// Reads an IMU CSV file into a validated [`ImuLog`] (SI units, sensor frame).
///
/// A UTF-8 byte-order mark is skipped; lines may end in LF, CR LF or CR alone (old Mac
/// files). Data no IMU records ([`ImuLog::plausibility`] errors) are rejected.
pub fn read_csv(path: &Path, opts: &CsvOptions) -> Result<ImuLog, ReadError> {
    check_rate_option(path, opts)?;
    let bytes = std::fs::read(path).map_err(|e| ReadError::io(path, e))?;
    parse_csv_bytes(path, bytes, opts)
}

/// [`read_csv`] on the bytes of a file (`path` only names it in errors; for fuzzing and
/// in-memory data).
pub fn parse_csv_bytes(
    path: &Path,
    bytes: Vec<u8>,
    opts: &CsvOptions,
) -> Result<ImuLog, ReadError> {
    Ok(parse_csv_bytes_noted(path, bytes, opts)?.0)
}

/// [`read_csv`], with the findings of the reading beside the log (a vendor reader's:
/// rows left out, the channels chosen; see `vendor::read`).
pub(crate) fn read_csv_noted(
    path: &Path,
    opts: &CsvOptions,
) -> Result<(ImuLog, Vec<footmark_core::imu::Finding>), ReadError> {
    check_rate_option(path, opts)?;
    let bytes = std::fs::read(path).map_err(|e| ReadError::io(path, e))?;
    parse_csv_bytes_noted(path, bytes, opts)
}

/// [`parse_csv_bytes`], with the findings of the reading beside the log.
fn parse_csv_bytes_noted(
    path: &Path,
    bytes: Vec<u8>,
    opts: &CsvOptions,
) -> Result<(ImuLog, Vec<footmark_core::imu::Finding>), ReadError> {
    check_rate_option(path, opts)?;
    let text = match String::from_utf8(bytes) {
        Ok(t) => t,
        Err(e) => {
            let at = e.utf8_error().valid_up_to();
            let b = e.as_bytes();
            let line = 1 + b[..at].iter().filter(|&&c| c == b'\n').count() as u64;
            return Err(ReadError::Line {
                path: path.to_path_buf(),
                line,
                msg: format!("byte {at} of the file is not UTF-8 text (a binary file?)"),
            });
        }
    };
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    // Old-Mac CR-only line ends, alone or mixed with LF/CRLF lines (files pasted together):
    // every CR not followed by LF ends a line too, so line numbers count each line end.
    let lone_cr = text
        .match_indices('\r')
        .any(|(i, _)| text.as_bytes().get(i + 1) != Some(&b'\n'));
    let text: std::borrow::Cow<str> = if lone_cr {
        text.replace("\r\n", "\n").replace('\r', "\n").into()
    } else {
        text.into()
    };
    // a vendor's export (Xsens, MicroStrain, gaitmap) is read by its own reader
    let (log, notes) = match super::vendor::detect(&text, opts) {
        super::Layout::Plain | super::Layout::PyshoeMat => (parse_csv(path, &text, opts)?, vec![]),
        layout => super::vendor::read(path, &text, opts, layout)?,
    };
    Ok((super::check_plausible(path, log, false)?.0, notes))
}

/// `--rate`, when given, must be a finite rate within [`footmark_core::imu::RATE_RANGE_HZ`].
pub(crate) fn check_rate_option(path: &Path, opts: &CsvOptions) -> Result<(), ReadError> {
    if let Some(r) = opts.rate_hz {
        let (lo, hi) = footmark_core::imu::RATE_RANGE_HZ;
        if !(r.is_finite() && r > 0.0) {
            return Err(ReadError::Option {
                path: path.to_path_buf(),
                option: "--rate",
                msg: format!("the sample rate {r} Hz is not finite and positive"),
            });
        }
        if !(lo..=hi).contains(&r) {
            return Err(ReadError::Option {
                path: path.to_path_buf(),
                option: "--rate",
                msg: format!("the sample rate {r} Hz is outside the {lo}-{hi} Hz of an IMU"),
            });
        }
    }
    Ok(())
}

/// What the header line of an IMU CSV says: the columns, their units and the delimiter
/// (shared by [`read_csv`] and the streaming reader, `csv_stream`).
pub(super) struct Header {
    names: Vec<String>,
    /// (slot, column): slots 0 time, 1-3 accel, 4-6 gyro, 7-9 truth
    used: Vec<(usize, usize)>,
    delim: u8,
    pub(super) has_time: bool,
    time_scale: f64,
    accel_scale: f64,
    gyro_scale: f64,
    pub(super) truth: bool,
    time_column: usize,
}

impl Header {
    /// The row parser of this header for the file `path`.
    pub(super) fn rows<'a>(&'a self, path: &'a Path) -> RowContext<'a> {
        RowContext {
            path,
            names: &self.names,
            used: self.used.clone(),
            delim: self.delim,
            has_time: self.has_time,
            time_scale: self.time_scale,
            accel_scale: self.accel_scale,
            gyro_scale: self.gyro_scale,
            truth: self.truth,
            time_column: self.names[self.time_column].trim(),
        }
    }
}

/// Parses the header line `header` (line `header_line` of `path`) with `opts`.
pub(super) fn parse_header(
    path: &Path,
    header_line: u64,
    header: &str,
    opts: &CsvOptions,
) -> Result<Header, ReadError> {
    let delim = [',', ';', '\t']
        .into_iter()
        .max_by_key(|d| header.matches(*d).count())
        .unwrap_or(',');
    let names: Vec<&str> = header.split(delim).collect();
    let cols = HeaderColumns::of(path, &names)?;
    cols.check_complete(path, header_line, header)?;
    let has_time = cols.slot[0].is_some();
    if !has_time {
        check_rate_without_time(path, opts)?;
    }
    let (time_scale, accel_scale, gyro_scale) = cols.scales(path, opts)?;
    Ok(Header {
        names: names.iter().map(|s| s.to_string()).collect(),
        used: cols
            .slot
            .iter()
            .enumerate()
            .filter_map(|(s, j)| j.map(|j| (s, j)))
            .collect(),
        delim: delim as u8, // one of , ; tab: ASCII
        has_time,
        time_scale,
        accel_scale,
        gyro_scale,
        truth: cols.truth(),
        time_column: cols.slot[0].unwrap_or(0),
    })
}

/// What the names of a header row say: the column of each quantity and the units
/// written in brackets.
struct HeaderColumns {
    /// The column of each slot: 0 time, 1-3 accel, 4-6 gyro, 7-9 truth.
    slot: [Option<usize>; 10],
    /// The units of the time, specific-force and angular-rate columns, lowercase.
    units: [Option<String>; 3],
}

impl HeaderColumns {
    /// The columns of `names`; two columns of one quantity are an error.
    fn of(path: &Path, names: &[&str]) -> Result<Self, ReadError> {
        let mut cols = Self {
            slot: [None; 10],
            units: [None, None, None],
        };
        for (j, raw) in names.iter().enumerate() {
            let (key, unit) = normalise(raw);
            let Some(c) = classify(&key) else {
                continue;
            };
            let (s, kind) = match c {
                Col::T => (0, 0),
                Col::A(a) => (1 + a, 1),
                Col::G(a) => (4 + a, 2),
                Col::P(a) => (7 + a, 3),
            };
            if let Some(prev) = cols.slot[s] {
                return Err(ReadError::Header {
                    path: path.to_path_buf(),
                    msg: format!(
                        "columns '{}' and '{}' both name the same quantity",
                        names[prev].trim(),
                        raw.trim()
                    ),
                });
            }
            cols.slot[s] = Some(j);
            if kind < 3 && unit.is_some() {
                cols.units[kind] = unit;
            }
        }
        Ok(cols)
    }

    /// Whether the truth columns px, py, pz are present.
    fn truth(&self) -> bool {
        self.slot[7..10].iter().all(Option::is_some)
    }

    /// The six sensor columns are all there, and the truth columns all or none.
    fn check_complete(&self, path: &Path, header_line: u64, header: &str) -> Result<(), ReadError> {
        let required = ["ax", "ay", "az", "gx", "gy", "gz"];
        let missing: Vec<&str> = required
            .iter()
            .enumerate()
            .filter(|(k, _)| self.slot[1 + k].is_none())
            .map(|(_, n)| *n)
            .collect();
        if !missing.is_empty() {
            return Err(ReadError::Header {
                path: path.to_path_buf(),
                msg: format!(
                    "missing column(s) {} (line {header_line}: '{}'); expected t, ax, ay, az, gx, gy, gz and optional px, py, pz",
                    missing.join(", "),
                    header.trim()
                ),
            });
        }
        let npos = (7..10).filter(|&s| self.slot[s].is_some()).count();
        if npos != 0 && npos != 3 {
            return Err(ReadError::Header {
                path: path.to_path_buf(),
                msg: "truth position needs all of px, py, pz".into(),
            });
        }
        Ok(())
    }

    /// Seconds, m/s^2 and rad/s in one unit of the time, specific-force and
    /// angular-rate columns: the option's unit, else the header's, else SI.
    fn scales(&self, path: &Path, opts: &CsvOptions) -> Result<(f64, f64, f64), ReadError> {
        let unit_err = |what: &str, u: &str| ReadError::Header {
            path: path.to_path_buf(),
            msg: format!("unknown {what} unit '{u}' in the header"),
        };
        let accel = match (opts.accel_unit, &self.units[1]) {
            (Some(u), _) => u,
            (None, Some(u)) => accel_unit_from(u).ok_or_else(|| unit_err("specific-force", u))?,
            (None, None) => AccelUnit::MetersPerSecond2,
        };
        let gyro = match (opts.gyro_unit, &self.units[2]) {
            (Some(u), _) => u,
            (None, Some(u)) => gyro_unit_from(u).ok_or_else(|| unit_err("angular-rate", u))?,
            (None, None) => GyroUnit::RadPerSecond,
        };
        let time = match (opts.time_unit, &self.units[0]) {
            (Some(u), _) => u,
            (None, Some(u)) => time_unit_from(u).ok_or_else(|| unit_err("time", u))?,
            (None, None) => TimeUnit::Seconds,
        };
        Ok((time.to_seconds(), accel.to_si(), gyro.to_si()))
    }
}

/// A header without a time column needs a positive `--rate`.
fn check_rate_without_time(path: &Path, opts: &CsvOptions) -> Result<(), ReadError> {
    let msg = match opts.rate_hz {
        Some(r) if r.is_finite() && r > 0.0 => return Ok(()),
        Some(r) => format!("no time column, and the sample rate {r} Hz is not positive"),
        None => "no time column (t, time, timestamp); give the sample rate with --rate HZ".into(),
    };
    Err(ReadError::Header {
        path: path.to_path_buf(),
        msg,
    })
}

fn parse_csv(path: &Path, text: &str, opts: &CsvOptions) -> Result<ImuLog, ReadError> {
    let p = || path.to_path_buf();
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i as u64 + 1, l.trim_end_matches('\r')))
        .filter(|(_, l)| is_content(l));
    let Some((header_line, header)) = lines.next() else {
        return Err(ReadError::Empty { path: p() });
    };
    let h = parse_header(path, header_line, header, opts)?;
    let (has_time, npos) = (h.has_time, if h.truth { 3 } else { 0 });

    // The data lines after the header, parsed in chunks on rayon's threads; the chunks are
    // joined in order and the first defect in file order is reported, as a sequential read.
    let header_end = header.as_ptr() as usize - text.as_ptr() as usize + header.len();
    let body_start = text.as_bytes()[header_end..]
        .iter()
        .position(|&b| b == b'\n')
        .map_or(text.len(), |i| header_end + i + 1);
    let body = &text[body_start..];
    let ctx = h.rows(path);
    let chunks = split_lines(body, CHUNK_BYTES, header_line + 1);
    let parsed: Vec<Chunk> = {
        use rayon::prelude::*;
        chunks
            .par_iter()
            .map(|&(text, first_line)| ctx.parse_rows(text, first_line))
            .collect()
    };
    let Chunk {
        mut t,
        acc,
        gyr,
        pos,
        ..
    } = ctx.join(parsed)?;
    if !has_time {
        let rate = opts.rate_hz.unwrap_or(1.0);
        for (i, ti) in t.iter_mut().enumerate() {
            *ti = i as f64 / rate;
        }
    }
    if t.is_empty() {
        return Err(ReadError::Empty { path: p() });
    }
    ImuLog::new(t, acc, gyr, (npos == 3).then_some(pos))
        .map_err(|cause| ReadError::Invalid { path: p(), cause })
}

/// What parsing a data row needs from the header.
pub(super) struct RowContext<'a> {
    path: &'a Path,
    names: &'a [String],
    /// (slot, column): slots 0 time, 1-3 accel, 4-6 gyro, 7-9 truth
    used: Vec<(usize, usize)>,
    delim: u8,
    has_time: bool,
    time_scale: f64,
    accel_scale: f64,
    gyro_scale: f64,
    truth: bool,
    time_column: &'a str,
}

/// What is wrong with a data cell (the message is made by `RowContext::cell_error`).
#[derive(Clone, Copy)]
enum Defect {
    NotNumber,
    NotFinite,
    Beyond,
}

/// The rows of one chunk of lines, up to its first defect.
pub(super) struct Chunk {
    pub(super) t: Vec<f64>,
    pub(super) acc: Vec<Vector3<f64>>,
    pub(super) gyr: Vec<Vector3<f64>>,
    pub(super) pos: Vec<Vector3<f64>>,
    /// Line of the first data row (for the time check against the previous chunk).
    pub(super) first_row_line: u64,
    pub(super) error: Option<ReadError>,
}

/// Bytes per chunk of lines parsed by one task.
const CHUNK_BYTES: usize = 1 << 20;

/// `text` cut into pieces of about `size` bytes at line ends, each with the file line of
/// its first line (`first_line` for the first): the one line splitter of the CSV readers
/// (whole files here, blocks of the stream in [`crate::csv_stream`]).
pub(crate) fn split_lines(text: &str, size: usize, first_line: u64) -> Vec<(&str, u64)> {
    let mut out = Vec::new();
    let (mut rest, mut line) = (text, first_line);
    while !rest.is_empty() {
        let cut = if rest.len() <= size {
            rest.len()
        } else {
            rest.as_bytes()[size..]
                .iter()
                .position(|&b| b == b'\n')
                .map_or(rest.len(), |i| size + i + 1)
        };
        let (piece, tail) = rest.split_at(cut);
        out.push((piece, line));
        line += piece.bytes().filter(|&b| b == b'\n').count() as u64;
        rest = tail;
    }
    out
}

impl RowContext<'_> {
    /// The rows of the chunks joined in order into one chunk, or the first defect in
    /// file order (a time that steps back at a chunk's first row included).
    fn join(&self, parsed: Vec<Chunk>) -> Result<Chunk, ReadError> {
        let rows: usize = parsed.iter().map(|c| c.t.len()).sum();
        let mut t = Vec::with_capacity(rows);
        let mut acc = Vec::with_capacity(rows);
        let mut gyr = Vec::with_capacity(rows);
        let mut pos = Vec::with_capacity(if self.truth { rows } else { 0 });
        let first_row_line = parsed.first().map_or(0, |c| c.first_row_line);
        for c in parsed {
            if let (Some(&prev), Some(&first)) = (t.last(), c.t.first()) {
                if self.has_time && first <= prev {
                    return Err(self.time_error(c.first_row_line, first, prev));
                }
            }
            // (a defect in the chunk's first row leaves `c.t` empty: it comes first, as the
            // cells are checked before the time; any other defect is on a later line)
            if let Some(e) = c.error {
                return Err(e);
            }
            t.extend_from_slice(&c.t);
            acc.extend_from_slice(&c.acc);
            gyr.extend_from_slice(&c.gyr);
            pos.extend_from_slice(&c.pos);
        }
        Ok(Chunk {
            t,
            acc,
            gyr,
            pos,
            first_row_line,
            error: None,
        })
    }

    pub(super) fn time_error(&self, line: u64, ti: f64, prev: f64) -> ReadError {
        ReadError::Cell {
            path: self.path.to_path_buf(),
            line,
            column: self.time_column.to_string(),
            msg: format!("time {ti} s is not after the previous row's {prev} s"),
        }
    }

    /// Parses the data lines of `text` (line numbers from `first_line`). Without a time
    /// column `t` holds the chunk's row index (the caller numbers the rows).
    pub(super) fn parse_rows(&self, text: &str, first_line: u64) -> Chunk {
        let rows = text.bytes().filter(|&b| b == b'\n').count() + 1;
        let mut c = Chunk {
            t: Vec::with_capacity(rows),
            acc: Vec::with_capacity(rows),
            gyr: Vec::with_capacity(rows),
            pos: Vec::with_capacity(if self.truth { rows } else { 0 }),
            first_row_line: 0,
            error: None,
        };
        if let Err(e) = self.parse_into(text, first_line, &mut c) {
            c.error = Some(e);
        }
        c
    }

    /// The scale, limit and unit of slot `s` (0 time, 1-3 accel, 4-6 gyro, 7-9 truth).
    #[inline]
    fn limits(&self, s: usize) -> (f64, f64, &'static str) {
        match s {
            1..=3 => (self.accel_scale, footmark_core::imu::ACCEL_LIMIT, "m/s^2"),
            4..=6 => (self.gyro_scale, footmark_core::imu::GYRO_LIMIT, "rad/s"),
            _ => (1.0, f64::INFINITY, ""),
        }
    }

    /// The number in `cell` for slot `s`, as written: finite (truth may be NaN) and,
    /// once scaled, within the sensor's limits; else what is wrong with it.
    #[inline]
    fn cell_value(&self, s: usize, cell: &str) -> Result<f64, Defect> {
        let v = parse_number(cell).ok_or(Defect::NotNumber)?;
        // Truth may be NaN (capture dropout); everything else must be finite.
        let nan_ok = s >= 7 && v.is_nan();
        if !v.is_finite() && !nan_ok {
            return Err(Defect::NotFinite);
        }
        let (scale, limit, _) = self.limits(s);
        if (v * scale).abs() > limit {
            return Err(Defect::Beyond);
        }
        Ok(v)
    }

    /// The error of the `defect` of `cell` (slot `s`, column `j`, line `line`).
    #[cold]
    fn cell_error(&self, defect: Defect, s: usize, cell: &str, j: usize, line: u64) -> ReadError {
        let msg = match defect {
            Defect::NotNumber => format!("'{}' is not a number", cell.trim()),
            Defect::NotFinite => format!("'{}' is not finite", cell.trim()),
            Defect::Beyond => {
                let (_, limit, unit) = self.limits(s);
                beyond_sensor(cell, limit, unit)
            }
        };
        ReadError::Cell {
            path: self.path.to_path_buf(),
            line,
            column: self.names[j].trim().to_string(),
            msg,
        }
    }

    fn parse_into(&self, text: &str, first_line: u64, c: &mut Chunk) -> Result<(), ReadError> {
        let p = || self.path.to_path_buf();
        let names = self.names;
        let mut row = [0.0f64; 10];
        // One buffer of cell slices for the whole chunk (no allocation per line).
        let mut cells: Vec<&str> = Vec::with_capacity(names.len());
        let lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (first_line + i as u64, l.trim_end_matches('\r')))
            .filter(|(_, l)| is_content(l));
        for (line, l) in lines {
            if c.t.is_empty() {
                c.first_row_line = line;
            }
            cells.clear();
            split_into(l, self.delim, &mut cells);
            if cells.len() != names.len() {
                return Err(ReadError::Line {
                    path: p(),
                    line,
                    msg: format!("{} columns, the header has {}", cells.len(), names.len()),
                });
            }
            for &(s, j) in &self.used {
                row[s] = self
                    .cell_value(s, cells[j])
                    .map_err(|d| self.cell_error(d, s, cells[j], j, line))?;
            }
            let ti = if self.has_time {
                row[0] * self.time_scale
            } else {
                c.t.len() as f64
            };
            if let Some(&prev) = c.t.last() {
                if self.has_time && ti <= prev {
                    return Err(self.time_error(line, ti, prev));
                }
            }
            c.t.push(ti);
            c.acc
                .push(Vector3::new(row[1], row[2], row[3]) * self.accel_scale);
            c.gyr
                .push(Vector3::new(row[4], row[5], row[6]) * self.gyro_scale);
            if self.truth {
                c.pos.push(Vector3::new(row[7], row[8], row[9]));
            }
        }
        Ok(())
    }
}

/// The message of a cell whose value is beyond any sensor's range (`limit` in `unit`).
pub(super) fn beyond_sensor(cell: &str, limit: f64, unit: &str) -> String {
    format!(
        "'{}' is beyond any sensor (|value| above {limit} {unit})",
        cell.trim()
    )
}

/// A line that holds data: not blank and not a `#` comment.
pub(super) fn is_content(l: &str) -> bool {
    match l.as_bytes().first() {
        // the common case, decided by one byte
        Some(b'0'..=b'9' | b'-' | b'.' | b'+') => true,
        _ => {
            let t = l.trim_start();
            !t.is_empty() && !t.starts_with('#')
        }
    }
}

/// Splits `line` at the ASCII byte `delim` into `cells` (which it appends to).
pub(super) fn split_into<'a>(line: &'a str, delim: u8, cells: &mut Vec<&'a str>) {
    let mut start = 0;
    for (i, &b) in line.as_bytes().iter().enumerate() {
        if b == delim {
            cells.push(&line[start..i]);
            start = i + 1;
        }
    }
    cells.push(&line[start..]);
}

/// Powers of ten that are exact in `f64`.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// Parses a number cell (surrounding whitespace allowed) exactly as `str::parse::<f64>`
/// does: plain decimals such as `-2.781892` take a fast path (digits into an integer
/// `m` <= 2^53 and one division by an exact power of ten <= 1e22, which IEEE rounds
/// correctly, hence the same bits as any correct parser); anything else (exponents, long
/// mantissas, `NaN`, `inf`, spaces) goes to `str::parse`.
pub(super) fn parse_number(cell: &str) -> Option<f64> {
    parse_plain_decimal(cell.as_bytes()).or_else(|| cell.trim().parse().ok())
}

fn parse_plain_decimal(b: &[u8]) -> Option<f64> {
    let (neg, digits) = match b.first()? {
        b'-' => (true, &b[1..]),
        _ => (false, b),
    };
    let (mut m, mut n_digits, mut frac, mut dot) = (0u64, 0u32, 0usize, false);
    for &c in digits {
        match c {
            b'0'..=b'9' => {
                if n_digits == 19 {
                    return None;
                }
                m = m * 10 + u64::from(c - b'0');
                n_digits += 1;
                frac += usize::from(dot);
            }
            b'.' if !dot => dot = true,
            _ => return None,
        }
    }
    if n_digits == 0 || m > 1 << 53 {
        return None;
    }
    let v = m as f64 / *POW10.get(frac)?;
    Some(if neg { -v } else { v })
}

/// Writes `log` atomically as the project's IMU CSV, readable by [`read_csv`]:
/// `t,ax,ay,az,gx,gy,gz,px,py,pz` (s, m/s^2 sensor frame, rad/s sensor frame, m
/// navigation frame; `NaN` truth where the log has none or a capture dropout), numbers in
/// Rust's shortest round-trip form (identical logs give identical bytes).
pub fn write_imu_csv(path: &Path, log: &ImuLog) -> std::io::Result<()> {
    let truth = log.truth();
    footmark_core::atomic::write_atomic(path, |w| {
        let mut w = std::io::BufWriter::new(w);
        writeln!(w, "t,ax,ay,az,gx,gy,gz,px,py,pz")?;
        for i in 0..log.len() {
            let (a, g) = (log.accel()[i], log.gyro()[i]);
            write!(
                w,
                "{},{},{},{},{},{},{}",
                log.t()[i],
                a.x,
                a.y,
                a.z,
                g.x,
                g.y,
                g.z
            )?;
            match truth {
                Some(p) => writeln!(w, ",{},{},{}", p[i].x, p[i].y, p[i].z)?,
                None => writeln!(w, ",NaN,NaN,NaN")?,
            }
        }
        w.flush()
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str, opts: &CsvOptions) -> Result<ImuLog, ReadError> {
        parse_csv(Path::new("x.csv"), text, opts)
    }

    /// A CSV of `n` rows (several chunks) with comments and blank lines sprinkled in.
    fn many_rows(n: usize) -> (String, Vec<u64>) {
        let mut text = String::from("# logger v1\nt,ax,ay,az,gx,gy,gz\n");
        let mut data_lines = Vec::new();
        let mut line = 2;
        for k in 0..n {
            if k % 997 == 5 {
                text.push_str("# note\n\n");
                line += 2;
            }
            let x = (k as f64 * 0.37).sin();
            text.push_str(&format!(
                "{:.5},{x:.6},{:.6},9.81,{:.6},0.001,-0.002\r\n",
                k as f64 * 0.005,
                -x,
                x * 0.5
            ));
            line += 1;
            data_lines.push(line);
        }
        (text, data_lines)
    }

    #[test]
    fn chunked_parse_keeps_rows_in_order_and_reports_the_first_defect() {
        let n = 60_000;
        let (text, lines) = many_rows(n);
        assert!(
            split_lines(&text, CHUNK_BYTES, 1).len() >= 3,
            "{} bytes",
            text.len()
        );
        let l = parse(&text, &CsvOptions::default()).unwrap();
        assert_eq!(l.len(), n);
        for k in [0, 1, 12_345, n - 1] {
            let x = (k as f64 * 0.37).sin();
            let want: f64 = format!("{:.5}", k as f64 * 0.005).parse().unwrap();
            assert_eq!(l.t()[k], want);
            assert_eq!(l.accel()[k].x, format!("{x:.6}").parse::<f64>().unwrap());
        }
        // a bad cell in a late chunk and a time step back at a chunk's first row: the
        // earlier one in the file is reported, with its line
        let rows: Vec<&str> = text.split_inclusive('\n').collect();
        let boundary_chunk = split_lines(&text, CHUNK_BYTES, 1)[1];
        let boundary_line = lines
            .iter()
            .copied()
            .find(|&ln| ln >= boundary_chunk.1)
            .unwrap();
        let late = lines[n - 10];
        let with = |edits: &[(u64, &str)]| {
            let mut r: Vec<String> = rows.iter().map(|s| s.to_string()).collect();
            for &(ln, new) in edits {
                // same length as the row it replaces: the chunk boundaries stay put
                let old = &mut r[ln as usize - 1];
                *old = format!("{new:<w$}\r\n", w = old.len() - 2);
            }
            parse(&r.concat(), &CsvOptions::default())
                .unwrap_err()
                .to_string()
        };
        let back = "0.001,0,0,9.81,0,0,0";
        let bad = "299.9,0,zz,9.81,0,0,0";
        assert_eq!(
            with(&[(late, bad)]),
            format!("x.csv: line {late}, column 'ay': 'zz' is not a number")
        );
        let prev_t = {
            let i = lines.iter().position(|&ln| ln == boundary_line).unwrap();
            l.t()[i - 1]
        };
        assert_eq!(
            with(&[(late, bad), (boundary_line, back)]),
            format!(
                "x.csv: line {boundary_line}, column 't': time 0.001 s is not after the previous row's {prev_t} s"
            )
        );
        // the cell check of a row comes before its time check
        assert_eq!(
            with(&[(boundary_line, "0.001,0,zz,9.81,0,0,0")]),
            format!("x.csv: line {boundary_line}, column 'ay': 'zz' is not a number")
        );
    }

    #[test]
    fn number_parsing_matches_std_bit_for_bit() {
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut cells: Vec<String> = [
            "0",
            "-0",
            "-0.0",
            "5.",
            ".5",
            "-.5",
            "1e3",
            "1E-3",
            " 2.5 ",
            "+1.5",
            "NaN",
            "inf",
            "-inf",
            "",
            ".",
            "-",
            "1.2.3",
            "12a",
            "0x10",
            "9007199254740993",
            "9007199254740992.0",
            "0.1000000000000000055511151231257827",
            "123456789012345678901",
            "1.7976931348623157e308",
            "0.00000000000000000000001",
            "0.0000000000000000000001",
            "\u{a0}1",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        for _ in 0..20_000 {
            let digits = rng.gen_range(1..=18);
            let m: u64 = rng.gen_range(0..10u64.pow(digits));
            let frac = rng.gen_range(0..=digits as usize + 4);
            let s = format!("{m:0w$}", w = frac.max(1));
            let (i, f) = s.split_at(s.len() - frac.min(s.len()));
            let sign = if rng.gen_bool(0.5) { "-" } else { "" };
            cells.push(format!("{sign}{i}.{f}"));
            cells.push(format!("{:.6}", rng.gen_range(-100.0..100.0)));
            cells.push(format!(
                "{}",
                rng.gen::<f64>() * 10f64.powi(rng.gen_range(-30..30))
            ));
        }
        for c in &cells {
            let want = c.trim().parse::<f64>().ok();
            let got = parse_number(c);
            assert_eq!(got.map(f64::to_bits), want.map(f64::to_bits), "'{c}'");
        }
    }

    #[test]
    fn any_order_and_spellings() {
        let text = "AccX,AccY,AccZ,GyrX,GyrY,GyrZ,Timestamp\n0,0,1,0,0,90,0\n0,0,1,0,0,90,0.01\n";
        let o = CsvOptions {
            accel_unit: Some(AccelUnit::G),
            gyro_unit: Some(GyroUnit::DegPerSecond),
            ..Default::default()
        };
        let l = parse(text, &o).unwrap();
        assert!((l.accel()[0].z - 9.80665).abs() < 1e-12);
        assert!((l.gyro()[1].z - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert!((l.rate_hz() - 100.0).abs() < 1e-9);
    }

    #[test]
    fn units_from_header() {
        let text = "time [ms];acc_x [g];acc_y [g];acc_z [g];gyr_x (deg/s);gyr_y (deg/s);gyr_z (deg/s)\n0;0;0;-1;180;0;0\n5;0;0;-1;180;0;0\n";
        let l = parse(text, &CsvOptions::default()).unwrap();
        assert!((l.t()[1] - 0.005).abs() < 1e-15);
        assert!((l.accel()[0].z + 9.80665).abs() < 1e-12);
        assert!((l.gyro()[0].x - std::f64::consts::PI).abs() < 1e-12);
    }

    #[test]
    fn no_time_column_needs_rate() {
        let text = "ax,ay,az,gx,gy,gz\n0,0,9.8,0,0,0\n0,0,9.8,0,0,0\n";
        let e = parse(text, &CsvOptions::default()).unwrap_err().to_string();
        assert!(e.contains("--rate"), "{e}");
        let o = CsvOptions {
            rate_hz: Some(125.0),
            ..Default::default()
        };
        let l = parse(text, &o).unwrap();
        assert!((l.rate_hz() - 125.0).abs() < 1e-9);
    }
}
