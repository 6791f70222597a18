//! IMU exports of vendors' tools, read as they come: Xsens MT Manager text exports,
//! MicroStrain SensorConnect CSV and gaitmap-style CSV (see docs/vendor-imu.md for the
//! documented facts each reader relies on).
//!
//! [`detect`] looks at the first lines of a text file and names its [`Layout`]; a plain
//! CSV (footmark's own columns) is left to [`super::read_csv`]'s fast reader, the vendor
//! layouts are read here, whole (they are not streamed). Every defect is reported with
//! the file, the line and the column, as the plain reader does.
//!
//! Units: each layout has the units its vendor documents (Xsens `Acc_*` m/s^2 and `Gyr_*`
//! rad/s; MicroStrain `scaledAccel*` g and `scaledGyro*` rad/s; gaitmap `acc_*` m/s^2 and
//! `gyr_*` deg/s); `--accel-unit`, `--gyro-unit` override them. Frames: the sensor frame
//! of the file, as it is (the filter does not assume a mounting).

use super::csv_imu::{parse_number, split_into, GyroUnit, STANDARD_GRAVITY};
use super::{AccelUnit, CsvOptions, ReadError, TimeUnit};
use footmark_core::ImuLog;
use nalgebra::Vector3;
use std::path::Path;

/// Which column convention a CSV follows, when its header alone does not say
/// (`--convention`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Convention {
    /// Detected from the file: a vendor's preamble or columns, else footmark's.
    #[default]
    Auto,
    /// footmark's plain CSV (angular rate in rad/s unless the header says otherwise),
    /// whatever the file looks like.
    Footmark,
    /// gaitmap's: `acc_x..z` [m/s^2], `gyr_x..z` [deg/s] (no unit in the names), time
    /// in samples (so a rate is needed unless a time column in s is present).
    Gaitmap,
}

/// The layout of an IMU file, as [`detect`] finds it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    /// footmark's CSV (any spelling of t, ax..gz; units in brackets).
    Plain,
    /// pyshoe's MATLAB file.
    PyshoeMat,
    /// Xsens MT Manager text export (`//` preamble, `PacketCounter`, `SampleTimeFine`,
    /// `Acc_*`, `Gyr_*`).
    Xsens,
    /// MicroStrain SensorConnect CSV (`scaledAccel*`, `scaledGyro*`).
    Microstrain,
    /// gaitmap-style CSV (`acc_*` m/s^2, `gyr_*` deg/s, one or more sensors).
    Gaitmap,
}

impl Layout {
    /// The layout's name in messages and in `footmark info`.
    pub fn name(self) -> &'static str {
        match self {
            Layout::Plain => "plain CSV",
            Layout::PyshoeMat => "pyshoe .mat file",
            Layout::Xsens => "Xsens MT Manager export",
            Layout::Microstrain => "MicroStrain SensorConnect CSV",
            Layout::Gaitmap => "gaitmap-style CSV",
        }
    }
}

/// Lines looked at by [`detect`] for a preamble and a header.
const SNIFF_LINES: usize = 200;

/// The 1-based numbered lines of `text` (lines end at LF; a trailing CR is dropped).
fn numbered(text: &str) -> impl Iterator<Item = (u64, &str)> {
    text.lines()
        .enumerate()
        .map(|(i, l)| (i as u64 + 1, l.trim_end_matches('\r')))
}

/// The lowercase letters and digits of a column name, after any `node:` prefix (the way
/// MicroStrain names channels of a node) and without a bracketed unit.
fn key(name: &str) -> String {
    let n = name.trim();
    let n = n.rsplit(':').next().unwrap_or(n);
    let n = match (n.find('['), n.rfind(']')) {
        (Some(a), Some(b)) if b > a => format!("{}{}", &n[..a], &n[b + 1..]),
        _ => n.to_string(),
    };
    n.chars()
        .filter(|c| c.is_ascii_alphanumeric())
        .map(|c| c.to_ascii_lowercase())
        .collect()
}

/// A header line's delimiter and its column names, trimmed.
fn header_names(header: &str) -> (u8, Vec<String>) {
    let delim = delimiter(header);
    let names = cells(header, delim)
        .iter()
        .map(|s| s.trim().to_string())
        .collect();
    (delim, names)
}

/// The delimiter of a header line: the most frequent of `,` `;` tab.
fn delimiter(header: &str) -> u8 {
    [b'\t', b';', b',']
        .into_iter()
        .max_by_key(|&d| header.bytes().filter(|&b| b == d).count())
        .unwrap_or(b',')
}

fn cells(line: &str, delim: u8) -> Vec<&str> {
    let mut v = Vec::new();
    split_into(line, delim, &mut v);
    v
}

const GAITMAP_SF: [&str; 6] = ["acc_x", "acc_y", "acc_z", "gyr_x", "gyr_y", "gyr_z"];
const GAITMAP_BF: [&str; 6] = ["acc_pa", "acc_ml", "acc_si", "gyr_pa", "gyr_ml", "gyr_si"];

/// The layout of the text file `text` read with `opts` (see the module documentation).
/// Looks at the first lines only.
pub fn detect(text: &str, opts: &CsvOptions) -> Layout {
    if opts.convention == Convention::Footmark {
        return Layout::Plain;
    }
    // SensorConnect may write lines of device information before its header
    if numbered(text).take(SNIFF_LINES).any(|(_, l)| {
        !l.trim_start().starts_with('#') && {
            let lower = l.to_ascii_lowercase();
            lower.contains("scaledaccelx") || lower.contains("scaledgyrox")
        }
    }) {
        return Layout::Microstrain;
    }
    let mut comments_say_gaitmap = false;
    let mut prev_content: Option<&str> = None;
    for (_, l) in numbered(text).take(SNIFF_LINES) {
        let t = l.trim();
        if t.is_empty() {
            continue;
        }
        if t.starts_with("//") {
            return Layout::Xsens;
        }
        if let Some(c) = t.strip_prefix('#') {
            comments_say_gaitmap |= c.to_ascii_lowercase().contains("gaitmap");
            continue;
        }
        let keys: Vec<String> = cells(t, delimiter(t)).iter().map(|c| key(c)).collect();
        let has = |k: &str| keys.iter().any(|x| x == k);
        if has("sampletimefine") || has("packetcounter") {
            return Layout::Xsens;
        }
        let lower: Vec<String> = cells(t, delimiter(t))
            .iter()
            .map(|c| c.trim().to_ascii_lowercase())
            .collect();
        let gaitmap_names = lower
            .iter()
            .any(|c| GAITMAP_SF.contains(&c.as_str()) || GAITMAP_BF.contains(&c.as_str()));
        if gaitmap_names {
            let body = lower.iter().any(|c| GAITMAP_BF.contains(&c.as_str()));
            let multi = prev_content.is_some_and(|p| is_sensor_row(p, lower.len()));
            if body || multi || comments_say_gaitmap || opts.convention == Convention::Gaitmap {
                return Layout::Gaitmap;
            }
            return Layout::Plain;
        }
        if opts.convention == Convention::Gaitmap {
            return Layout::Gaitmap;
        }
        // the first row of a gaitmap multi-sensor header names sensors, not columns:
        // look at one more line
        if prev_content.is_some() {
            return Layout::Plain;
        }
        prev_content = Some(t);
    }
    Layout::Plain
}

/// Whether `line` is the first row of a pandas two-row column header: as many cells as
/// the header below, the first (the index's) empty or `sensor`, the others not numbers.
fn is_sensor_row(line: &str, n: usize) -> bool {
    let c = cells(line, delimiter(line));
    c.len() == n
        && n > 1
        && matches!(c[0].trim().to_ascii_lowercase().as_str(), "" | "sensor")
        && c[1..]
            .iter()
            .all(|s| !s.trim().is_empty() && parse_number(s).is_none())
}

/// The time base of a vendor file.
#[derive(Debug, Clone)]
enum TimeBase {
    /// A column of times [s] (after `scale`).
    Seconds { col: usize, scale: f64 },
    /// A column of date-times `YYYY-MM-DD hh:mm:ss[.f]` (or with `T`).
    DateTime { col: usize },
    /// A tick counter: `ticks_per_s`, wrapping at one of `moduli`.
    Ticks {
        col: usize,
        ticks_per_s: f64,
        moduli: &'static [u64],
        /// The largest forward step accepted across a wrap [ticks].
        max_step: u64,
    },
    /// GPS time of week [s] with an optional week number column (times relative to the
    /// first row's week, so that they keep their digits).
    TimeOfWeek { tow: usize, week: Option<usize> },
    /// No time column: sample `i` is at `i / rate`.
    Rate(f64),
}

/// Everything the row parser needs, from the preamble and the header.
struct Plan {
    names: Vec<String>,
    delim: u8,
    /// Decimal comma (`9,81`) in the cells (a `;` or tab delimiter and no `.` seen).
    decimal_comma: bool,
    acc: [usize; 3],
    gyr: [usize; 3],
    acc_scale: f64,
    gyr_scale: f64,
    time: TimeBase,
    /// Xsens `SampleTimeFine` read at 10 kHz by default: `Some(preamble rate)`, so that a
    /// 1 MHz counter (Xsens DOT) is recognised from the steps (see [`microsecond_ticks`]).
    fine_ticks: Option<Option<f64>>,
    /// Index in the numbered lines of the first data line.
    body_from: usize,
}

/// Whether `SampleTimeFine` steps of median `step` ticks are the 1 MHz ticks of an Xsens
/// DOT rather than an MTi's 10 kHz ticks: with the preamble's `rate`, the 1 MHz reading
/// matches it (within 10 %) and the 10 kHz one does not; without a rate, 10 kHz would
/// give a rate below any IMU's (5 Hz) and 1 MHz one within 5 Hz-100 kHz.
fn microsecond_ticks(step: f64, rate: Option<f64>) -> bool {
    let (r10k, r1m) = (1e4 / step, 1e6 / step);
    let (lo, hi) = footmark_core::imu::RATE_RANGE_HZ;
    match rate {
        Some(r) => {
            let close = |x: f64| ((x - r) / r).abs() < 0.1;
            close(r1m) && !close(r10k)
        }
        None => r10k < lo && (lo..=hi).contains(&r1m),
    }
}

/// Reads the vendor file `text` (named `path` in errors) of `layout` into a validated
/// log (SI units, the file's sensor frame). The plausibility errors are checked by the
/// caller.
pub(super) fn read(
    path: &Path,
    text: &str,
    opts: &CsvOptions,
    layout: Layout,
) -> Result<ImuLog, ReadError> {
    let lines: Vec<(u64, &str)> = numbered(text).collect();
    let plan = match layout {
        Layout::Xsens => plan_xsens(path, &lines, opts)?,
        Layout::Microstrain => plan_microstrain(path, &lines, opts)?,
        Layout::Gaitmap => plan_gaitmap(path, &lines, opts)?,
        Layout::Plain | Layout::PyshoeMat => {
            return Err(ReadError::Header {
                path: path.to_path_buf(),
                msg: format!("not a vendor layout: {}", layout.name()),
            })
        }
    };
    parse_rows(path, &lines, &plan)
}

/// The first line at or after `from` that is not blank, with its index.
fn next_content(lines: &[(u64, &str)], from: usize) -> Option<usize> {
    (from..lines.len()).find(|&i| !lines[i].1.trim().is_empty())
}

fn header_err(path: &Path, msg: String) -> ReadError {
    ReadError::Header {
        path: path.to_path_buf(),
        msg,
    }
}

/// The columns of `keys` named `want` (x, y, z), or the missing names as the vendor
/// spells them.
fn find3(keys: &[String], want: [&str; 3]) -> Result<[usize; 3], Vec<&'static str>> {
    let mut out = [0; 3];
    let mut missing = Vec::new();
    for (a, w) in want.iter().enumerate() {
        match keys.iter().position(|k| k == w) {
            Some(j) => out[a] = j,
            None => missing.push(*w),
        }
    }
    if missing.is_empty() {
        Ok(out)
    } else {
        // the names as the vendor spells them, for the message
        Err(missing
            .iter()
            .map(|m| spelled(m))
            .collect::<Vec<&'static str>>())
    }
}

/// A column key as its vendor spells it.
fn spelled(k: &str) -> &'static str {
    match k {
        "accx" => "Acc_X",
        "accy" => "Acc_Y",
        "accz" => "Acc_Z",
        "gyrx" => "Gyr_X",
        "gyry" => "Gyr_Y",
        "gyrz" => "Gyr_Z",
        "scaledaccelx" => "scaledAccelX",
        "scaledaccely" => "scaledAccelY",
        "scaledaccelz" => "scaledAccelZ",
        "scaledgyrox" => "scaledGyroX",
        "scaledgyroy" => "scaledGyroY",
        "scaledgyroz" => "scaledGyroZ",
        _ => "?",
    }
}

fn accel_scale(opts: &CsvOptions, default: AccelUnit) -> f64 {
    match opts.accel_unit.unwrap_or(default) {
        AccelUnit::G => STANDARD_GRAVITY,
        AccelUnit::MetersPerSecond2 => 1.0,
    }
}

fn gyro_scale(opts: &CsvOptions, default: GyroUnit) -> f64 {
    match opts.gyro_unit.unwrap_or(default) {
        GyroUnit::DegPerSecond => std::f64::consts::PI / 180.0,
        GyroUnit::RadPerSecond => 1.0,
    }
}

fn time_unit_scale(u: TimeUnit) -> f64 {
    match u {
        TimeUnit::Seconds => 1.0,
        TimeUnit::Milliseconds => 1e-3,
        TimeUnit::Microseconds => 1e-6,
        TimeUnit::Nanoseconds => 1e-9,
    }
}

/// The rate [Hz] of an Xsens preamble line such as `// Update Rate: 100.0Hz`.
fn preamble_rate(line: &str) -> Option<f64> {
    let l = line.trim_start_matches('/').trim().to_ascii_lowercase();
    let rest = ["update rate", "sample rate", "output rate", "sampling rate"]
        .iter()
        .find_map(|p| l.strip_prefix(p))?;
    let rest = rest.trim_start_matches([':', '=', ' ']);
    let num: String = rest
        .chars()
        .take_while(|c| c.is_ascii_digit() || *c == '.')
        .collect();
    num.parse().ok().filter(|r: &f64| r.is_finite() && *r > 0.0)
}

fn plan_xsens(path: &Path, lines: &[(u64, &str)], opts: &CsvOptions) -> Result<Plan, ReadError> {
    let mut rate = None;
    let mut i = 0;
    // the preamble: `//` lines (and blank lines)
    while i < lines.len() {
        let t = lines[i].1.trim();
        if t.starts_with("//") {
            rate = rate.or_else(|| preamble_rate(t));
        } else if !t.is_empty() {
            break;
        }
        i += 1;
    }
    let Some(h) = next_content(lines, i) else {
        return Err(ReadError::Empty {
            path: path.to_path_buf(),
        });
    };
    let (header_line, header) = lines[h];
    let (delim, names) = header_names(header);
    let keys: Vec<String> = names.iter().map(|n| key(n)).collect();
    let acc = find3(&keys, ["accx", "accy", "accz"]);
    let gyr = find3(&keys, ["gyrx", "gyry", "gyrz"]);
    let (acc, gyr) = match (acc, gyr) {
        (Ok(a), Ok(g)) => (a, g),
        (a, g) => {
            let acc_missing = a.is_err();
            let mut missing = a.err().unwrap_or_default();
            missing.extend(g.err().unwrap_or_default());
            let free = acc_missing && keys.iter().any(|k| k == "freeaccx");
            let inc = keys
                .iter()
                .any(|k| k.starts_with("velinc") || k.starts_with("dv"));
            let hint = if free {
                "; FreeAcc_* is the acceleration in the earth frame without gravity, not the \
                 specific force the filter needs: export Acc_X..Z (\"Acceleration\") in MT Manager"
            } else if inc {
                "; VelInc/OriInc are increments, not rates: export Acc_X..Z and Gyr_X..Z"
            } else {
                ""
            };
            return Err(header_err(
                path,
                format!(
                    "missing column(s) {} (line {header_line}: '{}'){hint}",
                    missing.join(", "),
                    header.trim()
                ),
            ));
        }
    };
    let preamble = rate;
    let rate = opts.rate_hz.or(rate);
    let time = if let Some(col) = keys.iter().position(|k| k == "sampletimefine") {
        // 10 kHz ticks on an MTi (MT Manager); --time-unit us for a 1 MHz counter
        let ticks_per_s = match opts.time_unit {
            Some(u) => 1.0 / time_unit_scale(u),
            None => 1e4,
        };
        TimeBase::Ticks {
            col,
            ticks_per_s,
            moduli: &[1 << 32, 864_000_000],
            max_step: (10.0 * ticks_per_s) as u64,
        }
    } else if let Some(col) = keys.iter().position(|k| k == "packetcounter") {
        let Some(rate) = rate else {
            return Err(header_err(
                path,
                format!(
                    "no SampleTimeFine column and no rate line in the preamble: the \
                     PacketCounter (column '{}') counts samples, give the rate with --rate HZ",
                    names[col]
                ),
            ));
        };
        TimeBase::Ticks {
            col,
            ticks_per_s: rate,
            moduli: &[1 << 16, 1 << 32],
            max_step: 1000,
        }
    } else {
        match rate {
            Some(r) => TimeBase::Rate(r),
            None => {
                return Err(header_err(
                    path,
                    "no time column (SampleTimeFine, PacketCounter) and no rate line in the \
                     preamble: give the sample rate with --rate HZ"
                        .into(),
                ))
            }
        }
    };
    let fine_ticks = match (&time, opts.time_unit) {
        (TimeBase::Ticks { ticks_per_s, .. }, None) if *ticks_per_s == 1e4 => Some(preamble),
        _ => None,
    };
    Ok(Plan {
        fine_ticks,
        decimal_comma: decimal_comma(lines, h + 1, delim),
        names,
        delim,
        acc,
        gyr,
        acc_scale: accel_scale(opts, AccelUnit::MetersPerSecond2),
        gyr_scale: gyro_scale(opts, GyroUnit::RadPerSecond),
        time,
        body_from: h + 1,
    })
}

/// Whether the data lines from `from` write numbers with a decimal comma: the delimiter
/// is not a comma and the first data line has a comma and no point.
fn decimal_comma(lines: &[(u64, &str)], from: usize, delim: u8) -> bool {
    delim != b','
        && next_content(lines, from).is_some_and(|i| {
            let l = lines[i].1;
            l.contains(',') && !l.contains('.')
        })
}

/// The column of a time in seconds among `names`/`keys` (footmark's time names; a unit
/// in brackets or `--time-unit` honoured), if any.
fn seconds_column(names: &[String], keys: &[String], opts: &CsvOptions) -> Option<(usize, f64)> {
    const TIME: &[&str] = &[
        "t",
        "time",
        "timestamp",
        "ts",
        "times",
        "timesec",
        "seconds",
    ];
    let col = keys.iter().position(|k| TIME.contains(&k.as_str()))?;
    let unit = names[col]
        .find('[')
        .and_then(|a| names[col][a + 1..].split(']').next())
        .map(|u| u.trim().to_ascii_lowercase());
    let scale = match (opts.time_unit, unit.as_deref()) {
        (Some(u), _) => time_unit_scale(u),
        (None, Some("ms")) => 1e-3,
        (None, Some("us" | "µs")) => 1e-6,
        (None, Some("ns")) => 1e-9,
        _ => 1.0,
    };
    Some((col, scale))
}

fn plan_microstrain(
    path: &Path,
    lines: &[(u64, &str)],
    opts: &CsvOptions,
) -> Result<Plan, ReadError> {
    // the header is the first line naming a scaled channel; what comes before it
    // (`DATA_START`, device information) is preamble
    let Some(h) = lines.iter().take(SNIFF_LINES).position(|(_, l)| {
        let lower = l.to_ascii_lowercase();
        lower.contains("scaledaccel") || lower.contains("scaledgyro")
    }) else {
        return Err(ReadError::Empty {
            path: path.to_path_buf(),
        });
    };
    let (header_line, header) = lines[h];
    let (delim, names) = header_names(header);
    let keys: Vec<String> = names.iter().map(|n| key(n)).collect();
    let acc = find3(&keys, ["scaledaccelx", "scaledaccely", "scaledaccelz"]);
    let gyr = find3(&keys, ["scaledgyrox", "scaledgyroy", "scaledgyroz"]);
    let (acc, gyr) = match (acc, gyr) {
        (Ok(a), Ok(g)) => (a, g),
        (a, g) => {
            let mut missing = a.err().unwrap_or_default();
            missing.extend(g.err().unwrap_or_default());
            return Err(header_err(
                path,
                format!(
                    "missing column(s) {} (line {header_line}: '{}'); SensorConnect exports \
                     the scaled accelerometer and gyroscope channels of the inertial node",
                    missing.join(", "),
                    header.trim()
                ),
            ));
        }
    };
    let tow = keys.iter().position(|k| k == "gpscorreltimestamptow");
    let week = keys.iter().position(|k| k == "gpscorreltimestampweeknum");
    let time = if let Some((col, scale)) = seconds_column(&names, &keys, opts) {
        // a number of seconds or a date-time: decided by the first data row
        let first = next_content(lines, h + 1).map(|i| cells(lines[i].1, delim));
        let is_date = first
            .as_ref()
            .and_then(|c| c.get(col))
            .is_some_and(|c| parse_number(c).is_none() && parse_datetime(c).is_some());
        if is_date {
            TimeBase::DateTime { col }
        } else {
            TimeBase::Seconds { col, scale }
        }
    } else if let Some(tow) = tow {
        TimeBase::TimeOfWeek { tow, week }
    } else if let Some(r) = opts.rate_hz {
        TimeBase::Rate(r)
    } else {
        return Err(header_err(
            path,
            "no time column (Time, gpsCorrelTimestampTow): give the sample rate with --rate HZ"
                .into(),
        ));
    };
    Ok(Plan {
        fine_ticks: None,
        decimal_comma: decimal_comma(lines, h + 1, delim),
        names,
        delim,
        acc,
        gyr,
        acc_scale: accel_scale(opts, AccelUnit::G),
        gyr_scale: gyro_scale(opts, GyroUnit::RadPerSecond),
        time,
        body_from: h + 1,
    })
}

fn plan_gaitmap(path: &Path, lines: &[(u64, &str)], opts: &CsvOptions) -> Result<Plan, ReadError> {
    // the header: the first non-comment line naming gaitmap columns; a pandas sensor row
    // may come before it, an index-name row after it
    let content: Vec<usize> = (0..lines.len().min(SNIFF_LINES))
        .filter(|&i| {
            let t = lines[i].1.trim();
            !t.is_empty() && !t.starts_with('#')
        })
        .collect();
    let lower_cells = |i: usize| -> Vec<String> {
        let l = lines[i].1;
        cells(l, delimiter(l))
            .iter()
            .map(|c| c.trim().to_ascii_lowercase())
            .collect()
    };
    let Some(pos) = content.iter().position(|&i| {
        lower_cells(i)
            .iter()
            .any(|c| GAITMAP_SF.contains(&c.as_str()) || GAITMAP_BF.contains(&c.as_str()))
    }) else {
        return Err(header_err(
            path,
            "no gaitmap columns (acc_x, acc_y, acc_z, gyr_x, gyr_y, gyr_z) in the header".into(),
        ));
    };
    let h = content[pos];
    let (header_line, header) = lines[h];
    let (delim, names) = header_names(header);
    let lower = lower_cells(h);
    if let Some(bf) = lower.iter().find(|c| GAITMAP_BF.contains(&c.as_str())) {
        return Err(header_err(
            path,
            format!(
                "column '{bf}' (line {header_line}) is in gaitmap's foot body frame, which is \
                 not right-handed (one foot's axes are mirrored): no INS can integrate it; \
                 convert to the sensor frame (acc_x..gyr_z) first"
            ),
        ));
    }
    // the sensor of each column (a two-row pandas header), else one sensor
    let sensor_row = pos
        .checked_sub(1)
        .map(|p| content[p])
        .filter(|&p| is_sensor_row(lines[p].1, lower.len()));
    let sensors: Vec<String> = match sensor_row {
        Some(p) => cells(lines[p].1, delim)
            .iter()
            .map(|s| s.trim().to_string())
            .collect(),
        None => vec![String::new(); lower.len()],
    };
    let mut distinct: Vec<&str> = Vec::new();
    for (s, c) in sensors.iter().zip(&lower) {
        if GAITMAP_SF.contains(&c.as_str()) && !distinct.contains(&s.as_str()) {
            distinct.push(s);
        }
    }
    let chosen: &str = match (&opts.sensor, distinct.as_slice()) {
        (Some(want), _) => match distinct.iter().find(|s| **s == want.as_str()) {
            Some(s) => s,
            None => {
                return Err(ReadError::Option {
                    path: path.to_path_buf(),
                    option: "--sensor",
                    msg: format!(
                        "no sensor '{want}' in the file (line {}: {})",
                        sensor_row.map_or(header_line, |p| lines[p].0),
                        distinct.join(", ")
                    ),
                })
            }
        },
        (None, [one]) => one,
        (None, many) => {
            return Err(header_err(
                path,
                format!(
                    "{} sensors in the file (line {}: {}): choose one with --sensor NAME",
                    many.len(),
                    sensor_row.map_or(header_line, |p| lines[p].0),
                    many.join(", ")
                ),
            ))
        }
    };
    let col = |name: &str| (0..lower.len()).find(|&j| lower[j] == name && sensors[j] == chosen);
    let mut idx = [0usize; 6];
    let mut missing = Vec::new();
    for (k, name) in GAITMAP_SF.iter().enumerate() {
        match col(name) {
            Some(j) => idx[k] = j,
            None => missing.push(*name),
        }
    }
    if !missing.is_empty() {
        let of = if chosen.is_empty() {
            String::new()
        } else {
            format!(" of sensor '{chosen}'")
        };
        return Err(header_err(
            path,
            format!(
                "missing column(s) {}{of} (line {header_line}: '{}')",
                missing.join(", "),
                header.trim()
            ),
        ));
    }
    // an index-name row of pandas (`time,,,...` or `samples,,,...`) after the header:
    // it names the first column
    let mut body_from = h + 1;
    let mut names = names;
    if let Some(n) = next_content(lines, body_from) {
        let c = cells(lines[n].1, delim);
        if c.len() == lower.len()
            && parse_number(c[0]).is_none()
            && c[1..].iter().all(|x| x.trim().is_empty())
        {
            body_from = n + 1;
            names[0] = c[0].trim().to_string();
        }
    }
    let keys: Vec<String> = names.iter().map(|n| key(n)).collect();
    let time = match seconds_column(&names, &keys, opts) {
        Some((col, scale)) => TimeBase::Seconds { col, scale },
        None => match opts.rate_hz {
            Some(r) => TimeBase::Rate(r),
            None => {
                return Err(header_err(
                    path,
                    "gaitmap counts time in samples (no time column in s): give the sample \
                     rate with --rate HZ"
                        .into(),
                ))
            }
        },
    };
    Ok(Plan {
        fine_ticks: None,
        decimal_comma: decimal_comma(lines, body_from, delim),
        names,
        delim,
        acc: [idx[0], idx[1], idx[2]],
        gyr: [idx[3], idx[4], idx[5]],
        acc_scale: accel_scale(opts, AccelUnit::MetersPerSecond2),
        gyr_scale: gyro_scale(opts, GyroUnit::DegPerSecond),
        time,
        body_from,
    })
}

/// The minutes since 1970-01-01 and the seconds into the minute of
/// `YYYY-MM-DD hh:mm:ss[.f]` (or `T` between; a trailing `Z` allowed), read as UTC: two
/// parts, so that times relative to the first row keep every digit of the seconds.
fn parse_datetime(s: &str) -> Option<(i64, f64)> {
    let s = s.trim().trim_end_matches('Z');
    let (date, time) = s.split_once([' ', 'T'])?;
    let mut d = date.split('-');
    let (y, m, day): (i64, i64, i64) = (
        d.next()?.parse().ok()?,
        d.next()?.parse().ok()?,
        d.next()?.parse().ok()?,
    );
    if d.next().is_some() || !(1..=12).contains(&m) || !(1..=31).contains(&day) {
        return None;
    }
    let mut t = time.split(':');
    let (hh, mm): (i64, i64) = (t.next()?.parse().ok()?, t.next()?.parse().ok()?);
    let ss: f64 = t.next()?.parse().ok()?;
    if t.next().is_some()
        || !(0..24).contains(&hh)
        || !(0..60).contains(&mm)
        || !(0.0..61.0).contains(&ss)
    {
        return None;
    }
    // days from the civil date (proleptic Gregorian)
    let y2 = if m <= 2 { y - 1 } else { y };
    let era = y2.div_euclid(400);
    let yoe = y2 - era * 400;
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + day - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    let days = era * 146_097 + doe - 719_468;
    Some((days * 1440 + hh * 60 + mm, ss))
}

/// Seconds in a GPS week.
const WEEK_S: f64 = 604_800.0;

fn parse_rows(path: &Path, lines: &[(u64, &str)], plan: &Plan) -> Result<ImuLog, ReadError> {
    let p = || path.to_path_buf();
    let n = plan.names.len();
    let other = [b',', b';', b'\t'];
    let (mut t, mut acc, mut gyr) = (Vec::new(), Vec::new(), Vec::new());
    let mut ticks: Option<(u64, u64)> = None; // (last raw value, unwrapped offset)
    let mut first_date: Option<(i64, f64)> = None;
    let mut first_week: Option<f64> = None;
    let mut totals: Vec<u64> = Vec::new();
    let mut buf = String::new();
    let mut row: Vec<&str> = Vec::with_capacity(n);
    for &(line, l) in &lines[plan.body_from.min(lines.len())..] {
        let trimmed = l.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') || trimmed.starts_with("//") {
            continue;
        }
        row.clear();
        split_into(l, plan.delim, &mut row);
        if row.len() != n {
            let mixed = other
                .iter()
                .filter(|&&d| d != plan.delim && !(plan.decimal_comma && d == b','))
                .find(|&&d| cells(l, d).len() == n);
            let why = match mixed {
                Some(&d) => format!(
                    "; the fields of this line are separated by {}, the header's by {} \
                     (mixed delimiters)",
                    delim_name(d),
                    delim_name(plan.delim)
                ),
                None => String::new(),
            };
            let column = if row.len() < n {
                plan.names[row.len()].clone()
            } else {
                format!("{} (an extra field)", row.len())
            };
            return Err(ReadError::Cell {
                path: p(),
                line,
                column,
                msg: format!("{} fields, the header has {n}{why}", row.len()),
            });
        }
        let number = |j: usize, buf: &mut String| -> Result<f64, ReadError> {
            let cell = row[j].trim();
            let v = if plan.decimal_comma && cell.contains(',') {
                buf.clear();
                buf.push_str(&cell.replace(',', "."));
                parse_number(buf)
            } else {
                parse_number(cell)
            };
            let column = || plan.names[j].clone();
            match v {
                _ if cell.is_empty() => Err(ReadError::Cell {
                    path: p(),
                    line,
                    column: column(),
                    msg: "empty cell (no sample in this row)".into(),
                }),
                Some(v) if v.is_finite() => Ok(v),
                Some(_) => Err(ReadError::Cell {
                    path: p(),
                    line,
                    column: column(),
                    msg: format!("'{cell}' is not finite"),
                }),
                None => Err(ReadError::Cell {
                    path: p(),
                    line,
                    column: column(),
                    msg: format!("'{cell}' is not a number"),
                }),
            }
        };
        let mut v3 = |cols: [usize; 3], scale: f64, limit: f64, unit: &str| {
            let mut v = [0.0; 3];
            for (a, &j) in cols.iter().enumerate() {
                let x = number(j, &mut buf)?;
                if (x * scale).abs() > limit {
                    return Err(ReadError::Cell {
                        path: p(),
                        line,
                        column: plan.names[j].clone(),
                        msg: format!(
                            "'{}' is beyond any sensor (|value| above {limit} {unit})",
                            row[j].trim()
                        ),
                    });
                }
                v[a] = x;
            }
            Ok(Vector3::new(v[0], v[1], v[2]) * scale)
        };
        let a = v3(
            plan.acc,
            plan.acc_scale,
            footmark_core::imu::ACCEL_LIMIT,
            "m/s^2",
        )?;
        let g = v3(
            plan.gyr,
            plan.gyr_scale,
            footmark_core::imu::GYRO_LIMIT,
            "rad/s",
        )?;
        let (ti, time_col) = match &plan.time {
            TimeBase::Seconds { col, scale } => (number(*col, &mut buf)? * scale, *col),
            TimeBase::Rate(r) => (t.len() as f64 / r, usize::MAX),
            TimeBase::DateTime { col } => {
                let cell = row[*col].trim();
                let (min, sec) = parse_datetime(cell).ok_or_else(|| ReadError::Cell {
                    path: p(),
                    line,
                    column: plan.names[*col].clone(),
                    msg: format!("'{cell}' is not a date-time YYYY-MM-DD hh:mm:ss[.f]"),
                })?;
                // relative to the first row's minute: seconds since 1970 in an f64 would
                // lose the digits that tell samples apart
                let (min0, _) = *first_date.get_or_insert((min, sec));
                ((min - min0) as f64 * 60.0 + sec, *col)
            }
            TimeBase::TimeOfWeek { tow, week } => {
                let s = number(*tow, &mut buf)?;
                let w = match week {
                    Some(c) => number(*c, &mut buf)?,
                    None => 0.0,
                };
                let w0 = *first_week.get_or_insert(w);
                ((w - w0) * WEEK_S + s, *tow)
            }
            TimeBase::Ticks {
                col,
                ticks_per_s,
                moduli,
                max_step,
            } => {
                let cell = row[*col].trim();
                let raw: u64 = cell.parse().map_err(|_| ReadError::Cell {
                    path: p(),
                    line,
                    column: plan.names[*col].clone(),
                    msg: format!("'{cell}' is not a whole count"),
                })?;
                let offset = match ticks {
                    None => 0,
                    Some((prev, off)) if raw > prev => off,
                    Some((prev, off)) => {
                        // a counter that wraps: at one of the moduli, by a small step
                        let wrap = moduli
                            .iter()
                            .copied()
                            .find(|&m| prev < m && raw < m && m - prev + raw <= *max_step);
                        match wrap {
                            Some(m) => off + m,
                            None => {
                                let what = if raw == prev {
                                    "repeats the previous row's value".to_string()
                                } else {
                                    format!(
                                        "jumps back from {prev} to {raw} (not a wrap of the \
                                         counter, which wraps at {})",
                                        moduli
                                            .iter()
                                            .map(|m| m.to_string())
                                            .collect::<Vec<_>>()
                                            .join(" or ")
                                    )
                                };
                                return Err(ReadError::Cell {
                                    path: p(),
                                    line,
                                    column: plan.names[*col].clone(),
                                    msg: format!("the counter {what}"),
                                });
                            }
                        }
                    }
                };
                ticks = Some((raw, offset));
                let total = offset.checked_add(raw).ok_or_else(|| ReadError::Cell {
                    path: p(),
                    line,
                    column: plan.names[*col].clone(),
                    msg: format!("'{cell}' is beyond any counter"),
                })?;
                totals.push(total);
                // an exact integer divided: the same bits as the decimal it stands for
                (total as f64 / ticks_per_s, *col)
            }
        };
        if let Some(&prev) = t.last() {
            if ti <= prev {
                return Err(ReadError::Cell {
                    path: p(),
                    line,
                    column: plan.names.get(time_col).cloned().unwrap_or_default(),
                    msg: format!("time {ti} s is not after the previous row's {prev} s"),
                });
            }
        }
        t.push(ti);
        acc.push(a);
        gyr.push(g);
    }
    if t.is_empty() {
        return Err(ReadError::Empty { path: p() });
    }
    if let (Some(rate), true) = (plan.fine_ticks, totals.len() == t.len() && t.len() > 1) {
        let mut steps: Vec<u64> = totals.windows(2).map(|w| w[1] - w[0]).collect();
        let mid = steps.len() / 2;
        let step = *steps.select_nth_unstable(mid).1 as f64;
        if microsecond_ticks(step, rate) {
            for (ti, &k) in t.iter_mut().zip(&totals) {
                *ti = k as f64 / 1e6;
            }
        }
    }
    ImuLog::new(t, acc, gyr, None).map_err(|cause| ReadError::Invalid { path: p(), cause })
}

fn delim_name(d: u8) -> &'static str {
    match d {
        b',' => "','",
        b';' => "';'",
        _ => "tabs",
    }
}

/// The layout of the file at `path` from its first 64 KiB (`.mat`: pyshoe's).
pub fn layout_of(path: &Path, opts: &CsvOptions) -> Result<Layout, ReadError> {
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("mat"))
    {
        return Ok(Layout::PyshoeMat);
    }
    use std::io::Read;
    let f = std::fs::File::open(path).map_err(|e| ReadError::io(path, e))?;
    let mut head = Vec::with_capacity(1 << 16);
    f.take(1 << 16)
        .read_to_end(&mut head)
        .map_err(|e| ReadError::io(path, e))?;
    let text = String::from_utf8_lossy(&head);
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    Ok(detect(&text.replace('\r', "\n"), opts))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn date_times_are_minutes_since_1970_and_seconds() {
        assert_eq!(parse_datetime("1970-01-01 00:00:00"), Some((0, 0.0)));
        assert_eq!(parse_datetime("1970-01-02T00:01:01.5Z"), Some((1441, 1.5)));
        // 2000-03-01: after the leap day of a century leap year (951868800 s)
        assert_eq!(
            parse_datetime("2000-03-01 00:00:59.995"),
            Some((951_868_800 / 60, 59.995))
        );
        assert_eq!(parse_datetime("2024-13-01 00:00:00"), None);
        assert_eq!(parse_datetime("12.5"), None);
    }

    #[test]
    fn xsens_dot_microsecond_ticks_are_told_from_mti_ticks() {
        // an MTi at 100 Hz: 100 ticks of 10 kHz; a DOT at 60 Hz: 16667 ticks of 1 MHz
        assert!(!microsecond_ticks(100.0, None));
        assert!(!microsecond_ticks(100.0, Some(100.0)));
        assert!(microsecond_ticks(16_667.0, None));
        assert!(microsecond_ticks(16_667.0, Some(60.0)));
        // an MTi at 1 Hz with its rate line: 10 kHz ticks
        assert!(!microsecond_ticks(10_000.0, Some(1.0)));
        // a DOT at 120 Hz with its rate line
        assert!(microsecond_ticks(8_333.0, Some(120.0)));
    }

    #[test]
    fn preamble_rates() {
        assert_eq!(preamble_rate("// Update Rate: 100.0Hz"), Some(100.0));
        assert_eq!(preamble_rate("//  Sample rate = 400 Hz"), Some(400.0));
        assert_eq!(preamble_rate("// Filter Profile: human (46.1)"), None);
    }
}
