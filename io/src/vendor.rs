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

mod rows;

use super::csv_imu::{parse_number, split_into, GyroUnit};
use super::{AccelUnit, CsvOptions, ReadError};
use footmark_core::imu::{Finding, FindingKind};
use footmark_core::ImuLog;
use rows::{parse_datetime, parse_rows, Counter, Plan, TimeBase};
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
    /// gaitmap's: `acc_x..z` \[m/s^2\], `gyr_x..z` \[deg/s\] (no unit in the names), time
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
    /// A ROS bag (its Imu topic: [`crate::read_bag_imu`]).
    Bag(crate::BagKind),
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
            Layout::Bag(kind) => kind.name(),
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
/// A MicroStrain validity flag (`node:channel:valid`) keeps its channel: the key of
/// `channel` with `valid` after it.
fn key(name: &str) -> String {
    let n = name.trim();
    let mut parts = n.rsplit(':');
    let last = parts.next().unwrap_or(n);
    if last.trim().eq_ignore_ascii_case("valid") {
        if let Some(channel) = parts.next() {
            return key(channel) + "valid";
        }
    }
    let n = last;
    let n = match (n.find('['), n.rfind(']')) {
        (Some(a), Some(b)) if b > a => format!("{}{}", &n[..a], &n[b + 1..]),
        _ => n.to_string(),
    };
    n.chars()
        .filter(|c| c.is_ascii_alphanumeric())
        .map(|c| c.to_ascii_lowercase())
        .collect()
}

/// A vendor file's header row: where it is, its delimiter and the columns it names.
struct HeaderRow<'a> {
    /// 1-based line number.
    line: u64,
    text: &'a str,
    delim: u8,
    /// The column names, trimmed.
    names: Vec<String>,
    /// [`key`] of each name.
    keys: Vec<String>,
}

impl<'a> HeaderRow<'a> {
    /// The header at index `h` of the numbered `lines`.
    fn at(lines: &[(u64, &'a str)], h: usize) -> Self {
        let (line, text) = lines[h];
        let delim = delimiter(text);
        let names: Vec<String> = cells(text, delim)
            .iter()
            .map(|s| s.trim().to_string())
            .collect();
        let keys = names.iter().map(|n| key(n)).collect();
        Self {
            line,
            text,
            delim,
            names,
            keys,
        }
    }

    /// The specific-force and angular-rate columns named by the keys `acc` and `gyr`
    /// (x, y, z), or whether specific force is missing and the missing names as the
    /// vendor spells them.
    #[allow(clippy::type_complexity)]
    fn sensor_columns(
        &self,
        acc: [&str; 3],
        gyr: [&str; 3],
    ) -> Result<([usize; 3], [usize; 3]), (bool, Vec<&'static str>)> {
        match (find3(&self.keys, acc), find3(&self.keys, gyr)) {
            (Ok(a), Ok(g)) => Ok((a, g)),
            (a, g) => {
                let acc_missing = a.is_err();
                let mut missing = a.err().unwrap_or_default();
                missing.extend(g.err().unwrap_or_default());
                Err((acc_missing, missing))
            }
        }
    }

    /// The error of `missing` columns (`of` a sensor, and a `hint` after the header).
    fn missing(&self, path: &Path, missing: &[&str], of: &str, hint: &str) -> ReadError {
        header_err(
            path,
            format!(
                "missing column(s) {}{of} (line {}: '{}'){hint}",
                missing.join(", "),
                self.line,
                self.text.trim()
            ),
        )
    }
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

/// Channel names (lowercase) that mark a MicroStrain SensorConnect header: the scaled
/// (raw) sensor channels and the estimation filter's.
const MICROSTRAIN_MARKS: [&str; 5] = [
    "scaledaccel",
    "scaledgyro",
    "estcompensatedaccel",
    "estangularrate",
    "estlinearaccel",
];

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
            MICROSTRAIN_MARKS.iter().any(|m| lower.contains(m))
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
        let lower = lower_cells(t);
        if lower.iter().any(|c| is_gaitmap_name(c)) {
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

/// Reads the vendor file `text` (named `path` in errors) of `layout` into a validated
/// log (SI units, the file's sensor frame). The plausibility errors are checked by the
/// caller.
///
/// Beside the log: how the file was read, as findings (rows the estimation filter flags
/// invalid, left out: [`FindingKind::Gap`] warnings; the channel family chosen when a
/// file has two: [`FindingKind::Source`] notes).
pub(super) fn read(
    path: &Path,
    text: &str,
    opts: &CsvOptions,
    layout: Layout,
) -> Result<(ImuLog, Vec<Finding>), ReadError> {
    let lines: Vec<(u64, &str)> = numbered(text).collect();
    let plan = match layout {
        Layout::Xsens => plan_xsens(path, &lines, opts)?,
        Layout::Microstrain => plan_microstrain(path, &lines, opts)?,
        Layout::Gaitmap => plan_gaitmap(path, &lines, opts)?,
        Layout::Plain | Layout::PyshoeMat | Layout::Bag(_) => {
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
        "estcompensatedaccelx" => "estCompensatedAccelX",
        "estcompensatedaccely" => "estCompensatedAccelY",
        "estcompensatedaccelz" => "estCompensatedAccelZ",
        "estangularratex" => "estAngularRateX",
        "estangularratey" => "estAngularRateY",
        "estangularratez" => "estAngularRateZ",
        _ => "?",
    }
}

fn accel_scale(opts: &CsvOptions, default: AccelUnit) -> f64 {
    opts.accel_unit.unwrap_or(default).to_si()
}

fn gyro_scale(opts: &CsvOptions, default: GyroUnit) -> f64 {
    opts.gyro_unit.unwrap_or(default).to_si()
}

/// The rate \[Hz\] of an Xsens preamble line such as `// Update Rate: 100.0Hz`.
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
    let (preamble, i) = xsens_preamble(lines);
    let Some(h) = next_content(lines, i) else {
        return Err(ReadError::Empty {
            path: path.to_path_buf(),
        });
    };
    let hdr = HeaderRow::at(lines, h);
    let (acc, gyr) = hdr
        .sensor_columns(["accx", "accy", "accz"], ["gyrx", "gyry", "gyrz"])
        .map_err(|(acc_missing, missing)| {
            hdr.missing(path, &missing, "", xsens_hint(&hdr.keys, acc_missing))
        })?;
    let time = xsens_time(path, &hdr, opts, preamble)?;
    let fine_ticks = match (&time, opts.time_unit) {
        (TimeBase::Ticks(c), None) if c.ticks_per_s == 1e4 => Some(preamble),
        _ => None,
    };
    Ok(Plan {
        fine_ticks,
        decimal_comma: decimal_comma(lines, h + 1, hdr.delim),
        delim: hdr.delim,
        names: hdr.names,
        acc,
        gyr,
        acc_scale: accel_scale(opts, AccelUnit::MetersPerSecond2),
        gyr_scale: gyro_scale(opts, GyroUnit::RadPerSecond),
        time,
        body_from: h + 1,
        valid: Vec::new(),
        notes: Vec::new(),
    })
}

/// The rate \[Hz\] of the `//` preamble (and blank lines) of an Xsens export, if it
/// names one, and the index of the first line after it.
fn xsens_preamble(lines: &[(u64, &str)]) -> (Option<f64>, usize) {
    let mut rate = None;
    let mut i = 0;
    while i < lines.len() {
        let t = lines[i].1.trim();
        if t.starts_with("//") {
            rate = rate.or_else(|| preamble_rate(t));
        } else if !t.is_empty() {
            break;
        }
        i += 1;
    }
    (rate, i)
}

/// What to say after Xsens's missing columns when the export has other quantities
/// (`keys`) in their place.
fn xsens_hint(keys: &[String], acc_missing: bool) -> &'static str {
    let free = acc_missing && keys.iter().any(|k| k == "freeaccx");
    let inc = keys
        .iter()
        .any(|k| k.starts_with("velinc") || k.starts_with("dv"));
    if free {
        "; FreeAcc_* is the acceleration in the earth frame without gravity, not the \
         specific force the filter needs: export Acc_X..Z (\"Acceleration\") in MT Manager"
    } else if inc {
        "; VelInc/OriInc are increments, not rates: export Acc_X..Z and Gyr_X..Z"
    } else {
        ""
    }
}

/// The time base of an Xsens export: `SampleTimeFine`, else `PacketCounter` at the
/// rate (`--rate`, else the `preamble`'s), else the rate alone.
fn xsens_time(
    path: &Path,
    hdr: &HeaderRow,
    opts: &CsvOptions,
    preamble: Option<f64>,
) -> Result<TimeBase, ReadError> {
    let rate = opts.rate_hz.or(preamble);
    let position = |k: &str| hdr.keys.iter().position(|x| x == k);
    if let Some(col) = position("sampletimefine") {
        // 10 kHz ticks on an MTi (MT Manager); --time-unit us for a 1 MHz counter
        let ticks_per_s = match opts.time_unit {
            Some(u) => 1.0 / u.to_seconds(),
            None => 1e4,
        };
        return Ok(TimeBase::Ticks(Counter {
            col,
            ticks_per_s,
            moduli: &[1 << 32, 864_000_000],
            max_step: (10.0 * ticks_per_s) as u64,
        }));
    }
    if let Some(col) = position("packetcounter") {
        let Some(rate) = rate else {
            return Err(header_err(
                path,
                format!(
                    "no SampleTimeFine column and no rate line in the preamble: the \
                     PacketCounter (column '{}') counts samples, give the rate with --rate HZ",
                    hdr.names[col]
                ),
            ));
        };
        return Ok(TimeBase::Ticks(Counter {
            col,
            ticks_per_s: rate,
            moduli: &[1 << 16, 1 << 32],
            max_step: 1000,
        }));
    }
    rate.map(TimeBase::Rate).ok_or_else(|| {
        header_err(
            path,
            "no time column (SampleTimeFine, PacketCounter) and no rate line in the \
             preamble: give the sample rate with --rate HZ"
                .into(),
        )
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
        (Some(u), _) => u.to_seconds(),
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
    // the header is the first line naming a scaled or filter channel; what comes before
    // it (`DATA_START`, device information) is preamble
    let Some(h) = lines.iter().take(SNIFF_LINES).position(|(_, l)| {
        let lower = l.to_ascii_lowercase();
        MICROSTRAIN_MARKS.iter().any(|m| lower.contains(m))
    }) else {
        return Err(ReadError::Empty {
            path: path.to_path_buf(),
        });
    };
    let hdr = HeaderRow::at(lines, h);
    let scaled = hdr.sensor_columns(
        ["scaledaccelx", "scaledaccely", "scaledaccelz"],
        ["scaledgyrox", "scaledgyroy", "scaledgyroz"],
    );
    let filter = hdr.sensor_columns(
        [
            "estcompensatedaccelx",
            "estcompensatedaccely",
            "estcompensatedaccelz",
        ],
        ["estangularratex", "estangularratey", "estangularratez"],
    );
    let has = |prefix: &str| hdr.keys.iter().any(|k| k.starts_with(prefix));
    let mut notes = Vec::new();
    let (acc, gyr, acc_unit, family) = match (scaled, filter) {
        (Ok((a, g)), filter) => {
            if filter.is_ok() {
                notes.push(Finding::warning(
                    FindingKind::Source,
                    None,
                    "the file holds the scaled (raw) channels and the estimation filter's \
                     (estCompensatedAccel, estAngularRate): the scaled channels are read"
                        .into(),
                ));
            }
            (a, g, AccelUnit::G, None)
        }
        (Err(_), Ok((a, g))) => (a, g, AccelUnit::MetersPerSecond2, Some(())),
        (Err(_), Err((acc_missing, filter_missing)))
            if has("estcompensatedaccel") || has("estangularrate") || has("estlinearaccel") =>
        {
            let hint = if acc_missing && has("estlinearaccel") {
                "; estLinearAccel* is the acceleration with gravity removed, not the \
                 specific force the filter needs: export estCompensatedAccelX..Z (or the \
                 scaled channels scaledAccelX..Z, scaledGyroX..Z)"
            } else {
                "; SensorConnect exports either the scaled channels of the inertial node \
                 (scaledAccel*, scaledGyro*) or the estimation filter's (estCompensatedAccel*, \
                 estAngularRate*)"
            };
            return Err(hdr.missing(path, &filter_missing, "", hint));
        }
        (Err((_, missing)), Err(_)) => {
            let hint = "; SensorConnect exports the scaled accelerometer and gyroscope \
                        channels of the inertial node";
            return Err(hdr.missing(path, &missing, "", hint));
        }
    };
    // the filter flags each channel of each row valid (1) or not (0)
    let valid = match family {
        Some(()) => acc
            .iter()
            .chain(&gyr)
            .filter_map(|&j| {
                let want = format!("{}valid", hdr.keys[j]);
                hdr.keys.iter().position(|k| *k == want)
            })
            .collect(),
        None => Vec::new(),
    };
    let time = microstrain_time(path, lines, h, &hdr, opts)?;
    Ok(Plan {
        fine_ticks: None,
        decimal_comma: decimal_comma(lines, h + 1, hdr.delim),
        delim: hdr.delim,
        names: hdr.names,
        acc,
        gyr,
        acc_scale: accel_scale(opts, acc_unit),
        gyr_scale: gyro_scale(opts, GyroUnit::RadPerSecond),
        time,
        body_from: h + 1,
        valid,
        notes,
    })
}

/// The time base of a SensorConnect CSV with its header `hdr` at index `h`: a time
/// column (seconds or date-times, as the first data row writes it), else GPS time of
/// week, else `--rate`.
fn microstrain_time(
    path: &Path,
    lines: &[(u64, &str)],
    h: usize,
    hdr: &HeaderRow,
    opts: &CsvOptions,
) -> Result<TimeBase, ReadError> {
    let keys = &hdr.keys;
    let tow = keys.iter().position(|k| k == "gpscorreltimestamptow");
    let week = keys.iter().position(|k| k == "gpscorreltimestampweeknum");
    if let Some((col, scale)) = seconds_column(&hdr.names, keys, opts) {
        // a number of seconds or a date-time: decided by the first data row
        let first = next_content(lines, h + 1).map(|i| cells(lines[i].1, hdr.delim));
        let is_date = first
            .as_ref()
            .and_then(|c| c.get(col))
            .is_some_and(|c| parse_number(c).is_none() && parse_datetime(c).is_some());
        return Ok(if is_date {
            TimeBase::DateTime { col }
        } else {
            TimeBase::Seconds { col, scale }
        });
    }
    match (tow, opts.rate_hz) {
        (Some(tow), _) => Ok(TimeBase::TimeOfWeek { tow, week }),
        (None, Some(r)) => Ok(TimeBase::Rate(r)),
        (None, None) => Err(header_err(
            path,
            "no time column (Time, gpsCorrelTimestampTow): give the sample rate with --rate HZ"
                .into(),
        )),
    }
}

/// The lowercase trimmed cells of `line` (split at its own delimiter).
fn lower_cells(line: &str) -> Vec<String> {
    cells(line, delimiter(line))
        .iter()
        .map(|c| c.trim().to_ascii_lowercase())
        .collect()
}

/// Whether `c` is one of gaitmap's column names (sensor or body frame).
fn is_gaitmap_name(c: &str) -> bool {
    GAITMAP_SF.contains(&c) || GAITMAP_BF.contains(&c)
}

fn plan_gaitmap(path: &Path, lines: &[(u64, &str)], opts: &CsvOptions) -> Result<Plan, ReadError> {
    let (content, pos) = gaitmap_header(path, lines)?;
    let h = content[pos];
    let mut hdr = HeaderRow::at(lines, h);
    let lower = lower_cells(hdr.text);
    if let Some(bf) = lower.iter().find(|c| GAITMAP_BF.contains(&c.as_str())) {
        return Err(header_err(
            path,
            format!(
                "column '{bf}' (line {}) is in gaitmap's foot body frame, which is \
                 not right-handed (one foot's axes are mirrored): no INS can integrate it; \
                 convert to the sensor frame (acc_x..gyr_z) first",
                hdr.line
            ),
        ));
    }
    // the sensor of each column (a two-row pandas header), else one sensor
    let sensor_row = pos
        .checked_sub(1)
        .map(|p| content[p])
        .filter(|&p| is_sensor_row(lines[p].1, lower.len()));
    let sensors = GaitmapSensors::of(lines, sensor_row, &hdr);
    let chosen = sensors.choose(path, opts, &lower)?;
    let idx = sensors.columns(path, &hdr, &lower, &chosen)?;
    let body_from = index_name_row(lines, h + 1, &mut hdr);
    let time = match seconds_column(&hdr.names, &hdr.keys, opts) {
        Some((col, scale)) => TimeBase::Seconds { col, scale },
        None => TimeBase::Rate(opts.rate_hz.ok_or_else(|| {
            header_err(
                path,
                "gaitmap counts time in samples (no time column in s): give the sample \
                 rate with --rate HZ"
                    .into(),
            )
        })?),
    };
    Ok(Plan {
        fine_ticks: None,
        decimal_comma: decimal_comma(lines, body_from, hdr.delim),
        delim: hdr.delim,
        names: hdr.names,
        acc: [idx[0], idx[1], idx[2]],
        gyr: [idx[3], idx[4], idx[5]],
        acc_scale: accel_scale(opts, AccelUnit::MetersPerSecond2),
        gyr_scale: gyro_scale(opts, GyroUnit::DegPerSecond),
        time,
        body_from,
        valid: Vec::new(),
        notes: Vec::new(),
    })
}

/// The header of a gaitmap file: the first non-comment line naming gaitmap columns (a
/// pandas sensor row may come before it, an index-name row after it). Returns the
/// indices of the content lines looked at and the header's position among them.
fn gaitmap_header(path: &Path, lines: &[(u64, &str)]) -> Result<(Vec<usize>, usize), ReadError> {
    let content: Vec<usize> = (0..lines.len().min(SNIFF_LINES))
        .filter(|&i| {
            let t = lines[i].1.trim();
            !t.is_empty() && !t.starts_with('#')
        })
        .collect();
    let pos = content
        .iter()
        .position(|&i| lower_cells(lines[i].1).iter().any(|c| is_gaitmap_name(c)))
        .ok_or_else(|| {
            header_err(
                path,
                "no gaitmap columns (acc_x, acc_y, acc_z, gyr_x, gyr_y, gyr_z) in the header"
                    .into(),
            )
        })?;
    Ok((content, pos))
}

/// The sensors of a gaitmap file's columns: the first row of a pandas two-row header
/// (one name per column, on line `line`), or one unnamed sensor.
struct GaitmapSensors {
    of_column: Vec<String>,
    line: u64,
}

impl GaitmapSensors {
    /// The sensors named by the line at index `sensor_row` for the columns of `hdr`,
    /// else one unnamed sensor.
    fn of(lines: &[(u64, &str)], sensor_row: Option<usize>, hdr: &HeaderRow) -> Self {
        Self {
            of_column: match sensor_row {
                Some(p) => cells(lines[p].1, hdr.delim)
                    .iter()
                    .map(|s| s.trim().to_string())
                    .collect(),
                None => vec![String::new(); hdr.names.len()],
            },
            line: sensor_row.map_or(hdr.line, |p| lines[p].0),
        }
    }

    /// The sensor to read: `--sensor`, or the only one with gaitmap columns (`lower`:
    /// the header's names, lowercase).
    fn choose(
        &self,
        path: &Path,
        opts: &CsvOptions,
        lower: &[String],
    ) -> Result<String, ReadError> {
        let mut distinct: Vec<&str> = Vec::new();
        for (s, c) in self.of_column.iter().zip(lower) {
            if GAITMAP_SF.contains(&c.as_str()) && !distinct.contains(&s.as_str()) {
                distinct.push(s);
            }
        }
        match (&opts.sensor, distinct.as_slice()) {
            (Some(want), _) if distinct.contains(&want.as_str()) => Ok(want.clone()),
            (Some(want), _) => Err(ReadError::Option {
                path: path.to_path_buf(),
                option: "--sensor",
                msg: format!(
                    "no sensor '{want}' in the file (line {}: {})",
                    self.line,
                    distinct.join(", ")
                ),
            }),
            (None, [one]) => Ok(one.to_string()),
            (None, many) => Err(header_err(
                path,
                format!(
                    "{} sensors in the file (line {}: {}): choose one with --sensor NAME",
                    many.len(),
                    self.line,
                    many.join(", ")
                ),
            )),
        }
    }

    /// The columns acc_x..gyr_z of sensor `chosen` in the header `hdr` (`lower`: its
    /// names, lowercase).
    fn columns(
        &self,
        path: &Path,
        hdr: &HeaderRow,
        lower: &[String],
        chosen: &str,
    ) -> Result<[usize; 6], ReadError> {
        let col = |name: &str| {
            (0..lower.len()).find(|&j| lower[j] == name && self.of_column[j] == chosen)
        };
        let mut idx = [0usize; 6];
        let mut missing = Vec::new();
        for (k, name) in GAITMAP_SF.iter().enumerate() {
            match col(name) {
                Some(j) => idx[k] = j,
                None => missing.push(*name),
            }
        }
        if missing.is_empty() {
            return Ok(idx);
        }
        let of = if chosen.is_empty() {
            String::new()
        } else {
            format!(" of sensor '{chosen}'")
        };
        Err(hdr.missing(path, &missing, &of, ""))
    }
}

/// Skips an index-name row of pandas (`time,,,...` or `samples,,,...`) right after the
/// header (from index `from`), which names the first column of `hdr`; returns the index
/// where the data begin.
fn index_name_row(lines: &[(u64, &str)], from: usize, hdr: &mut HeaderRow) -> usize {
    let Some(n) = next_content(lines, from) else {
        return from;
    };
    let c = cells(lines[n].1, hdr.delim);
    if c.len() == hdr.names.len()
        && parse_number(c[0]).is_none()
        && c[1..].iter().all(|x| x.trim().is_empty())
    {
        hdr.names[0] = c[0].trim().to_string();
        hdr.keys[0] = key(&hdr.names[0]);
        return n + 1;
    }
    from
}

/// The layout of the file at `path` from its first 64 KiB (`.mat`: pyshoe's; a ROS bag
/// by [`crate::bag_kind`]).
pub fn layout_of(path: &Path, opts: &CsvOptions) -> Result<Layout, ReadError> {
    if let Some(kind) = crate::bag_kind(path) {
        return Ok(Layout::Bag(kind));
    }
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
    fn preamble_rates() {
        assert_eq!(preamble_rate("// Update Rate: 100.0Hz"), Some(100.0));
        assert_eq!(preamble_rate("//  Sample rate = 400 Hz"), Some(400.0));
        assert_eq!(preamble_rate("// Filter Profile: human (46.1)"), None);
    }
}
