//! The data model of a survey file as its readers see it (set-ups, records with their raw
//! observations, the polar reduction every reader shares), the coordinate checks, and the
//! units exchange files write (feet, angle units, DMS). No file access; the readers are
//! [`crate::points`] (GSI, CSV, LandXML dispatch), [`crate::landxml`] and [`crate::formats`].
//!
//! Frames: a station frame has x = easting, y = northing, z = height \[m\]; the polar
//! reduction is documented in [`crate::points`].

use crate::error::SurveyError;
use serde::Serialize;
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

/// Largest plausible coordinate magnitude \[m\]: beyond it a value is an input error (a
/// northing on Earth is below 1e7 m).
pub const MAX_COORDINATE_M: f64 = 1e8;

/// One instrument set-up read from a file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Setup {
    /// Station name: the set-up block's point id, or `S<k>` (k-th set-up).
    pub name: String,
    /// 1-based line of the set-up block.
    pub line: usize,
    /// Station point coordinates E0, N0, H0 \[m\] (zero when not given).
    pub enh_m: [f64; 3],
    /// True when the file gave the station's coordinates (a set-up on a known point).
    pub known: bool,
    /// Instrument height above the station point \[m\] (word 88; 0 when not given).
    pub instrument_height_m: f64,
}

/// Raw observations of one shot, as read (angles \[rad\], lengths \[m\]).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct RawShot {
    /// Horizontal direction \[rad\] (word 21).
    pub hz_rad: Option<f64>,
    /// Zenith angle \[rad\] (word 22).
    pub v_rad: Option<f64>,
    /// Slope distance \[m\] (word 31).
    pub sd_m: Option<f64>,
    /// Horizontal distance \[m\] (word 32).
    pub hd_m: Option<f64>,
    /// Height difference from the instrument's tilting axis to the reflector \[m\] (word 33).
    pub dh_m: Option<f64>,
    /// Reflector height \[m\] (word 87, kept from block to block until changed).
    pub target_height_m: f64,
}

/// What a record is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    /// A point with coordinates (given by words 81-83, or reduced from polar observations).
    Point,
    /// A direction only (no distance, or a distance of 0: backsight, orientation shot).
    Direction,
    /// A block with neither coordinates nor angles (kept for its attributes).
    Empty,
}

/// One point block of a file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Record {
    /// 1-based line.
    pub line: usize,
    /// 1-based column of the block's first word.
    pub column: usize,
    /// Point id as written (leading zeros removed).
    pub id: String,
    /// What the record is.
    pub kind: Kind,
    /// Index into [`PointFile::setups`] of the set-up in effect, if any.
    pub setup: Option<usize>,
    /// Raw observations.
    pub raw: RawShot,
    /// Coordinates in the station frame \[m\]: given (words 81-83) or reduced; `None` for
    /// directions. The height is NaN (`null` in JSON) when the file had no value for it
    /// (a point in plan only: see [`crate::gsi::Value::Missing`]).
    pub enh_m: Option<[f64; 3]>,
    /// True when the coordinates were reduced from angles and distances.
    pub reduced: bool,
    /// Telescope face: 1, or 2 when the zenith angle exceeds 180 degrees.
    pub face: Option<u8>,
    /// Code (41-49) and remark (71-79) words: (word index, text).
    pub attributes: Vec<(u8, String)>,
}

/// Everything read from one survey file.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointFile {
    /// The file.
    pub path: PathBuf,
    /// `GSI-8`, `GSI-16`, `LandXML`, `CSV`, or one of [`crate::formats`]' names.
    pub format: String,
    /// Set-ups in file order.
    pub setups: Vec<Setup>,
    /// Point, direction and empty records in file order.
    pub records: Vec<Record>,
    /// Word indices that were ignored, with their counts.
    pub ignored_words: BTreeMap<u8, usize>,
    /// Word indices whose value was missing (data ending in dashes), with their counts.
    pub missing_words: BTreeMap<u8, usize>,
    /// Record types that the reader does not use (counted), for the record-based formats.
    pub unknown_records: BTreeMap<String, usize>,
    /// What the reader assumed (e.g. a unit the file does not state).
    pub warnings: Vec<String>,
}

impl PointFile {
    /// An empty point file of `format` read from `path`.
    pub fn new(path: &Path, format: &str) -> PointFile {
        PointFile {
            path: path.to_path_buf(),
            format: format.to_string(),
            setups: Vec::new(),
            records: Vec::new(),
            ignored_words: BTreeMap::new(),
            missing_words: BTreeMap::new(),
            unknown_records: BTreeMap::new(),
            warnings: Vec::new(),
        }
    }

    pub(crate) fn perr(&self, line: usize, message: String) -> SurveyError {
        SurveyError::Parse {
            path: self.path.clone(),
            line,
            message,
        }
    }
}

/// The polar reduction of one shot from a set-up, station frame \[m\]; `None` for a
/// direction only (no distance or a distance of 0).
pub fn reduce(
    setup: Option<&Setup>,
    raw: &RawShot,
) -> Option<std::result::Result<[f64; 3], String>> {
    let (e0, n0, h0, hi) = match setup {
        Some(s) => (s.enh_m[0], s.enh_m[1], s.enh_m[2], s.instrument_height_m),
        None => (0.0, 0.0, 0.0, 0.0),
    };
    let ht = raw.target_height_m;
    if let Some(sd) = raw.sd_m.filter(|d| *d != 0.0) {
        let (Some(hz), Some(v)) = (raw.hz_rad, raw.v_rad) else {
            return Some(Err(
                "slope distance (word 31) needs a horizontal direction (21) and a zenith angle (22)"
                    .to_string(),
            ));
        };
        return Some(Ok([
            e0 + sd * v.sin() * hz.sin(),
            n0 + sd * v.sin() * hz.cos(),
            h0 + hi + sd * v.cos() - ht,
        ]));
    }
    if let Some(hd) = raw.hd_m.filter(|d| *d != 0.0) {
        let (Some(hz), Some(dh)) = (raw.hz_rad, raw.dh_m) else {
            return Some(Err(
                "horizontal distance (word 32) needs a horizontal direction (21) and a height difference (33)"
                    .to_string(),
            ));
        };
        return Some(Ok([
            e0 + hd * hz.sin(),
            n0 + hd * hz.cos(),
            h0 + hi + dh - ht,
        ]));
    }
    None
}

/// Checks that a coordinate is finite and plausible; `what` names it.
pub fn check_coordinate(what: &str, v: f64) -> std::result::Result<(), String> {
    if !v.is_finite() {
        return Err(format!("{what} {v} is not finite"));
    }
    if v.abs() > MAX_COORDINATE_M {
        return Err(format!(
            "{what} {v:e} m is beyond +-{MAX_COORDINATE_M:e} m: not a survey coordinate"
        ));
    }
    Ok(())
}

/// What a shot with raw observations `raw` from `setup` is: a point reduced by [`reduce`]
/// (its coordinates checked; a height NaN when a height it needs is missing), a direction
/// (angles, no distance) or nothing. Shared by every reader.
pub fn polar_kind(
    setup: Option<&Setup>,
    raw: &RawShot,
) -> std::result::Result<(Kind, Option<[f64; 3]>, bool), String> {
    Ok(match reduce(setup, raw) {
        Some(Ok(xyz)) => {
            for (k, v) in xyz.iter().enumerate() {
                if k == 2 && v.is_nan() {
                    continue;
                }
                check_coordinate(["easting", "northing", "height"][k], *v)
                    .map_err(|m| format!("reduced {m}"))?;
            }
            if xyz[0].is_nan() || xyz[1].is_nan() {
                return Ok((Kind::Empty, None, false));
            }
            (Kind::Point, Some(xyz), true)
        }
        Some(Err(m)) => return Err(m),
        None if raw.hz_rad.is_some() || raw.v_rad.is_some() => (Kind::Direction, None, false),
        None => (Kind::Empty, None, false),
    })
}

/// The international foot \[m\].
pub const FOOT_M: f64 = 0.3048;

/// The US survey foot \[m\] (1200/3937).
pub const US_SURVEY_FOOT_M: f64 = 1200.0 / 3937.0;

/// How a file writes angles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AngleUnit {
    /// Decimal degrees (`45.5` = 45° 30′).
    Degrees,
    /// Sexagesimal degrees written `ddd.mmss` with any further digits fractions of a
    /// second (`45.3015` = 45° 30′ 15″, `45.301525` = 45° 30′ 15.25″).
    Dms,
    /// Gon (400 per turn).
    Gon,
    /// Mil (6400 per turn).
    Mil,
    /// Radians.
    Radian,
}

impl AngleUnit {
    /// The unit's name as docs/survey.md and warnings give it.
    pub fn name(self) -> &'static str {
        match self {
            AngleUnit::Degrees => "decimal degrees",
            AngleUnit::Dms => "degrees ddd.mmss",
            AngleUnit::Gon => "gon",
            AngleUnit::Mil => "mil",
            AngleUnit::Radian => "radians",
        }
    }

    /// The angle \[rad\] of `text` in this unit, or why it is not one.
    pub fn parse(self, text: &str) -> std::result::Result<f64, String> {
        let t = text.trim();
        Ok(match self {
            AngleUnit::Dms => parse_dms(t)?,
            AngleUnit::Degrees => number(t)?.to_radians(),
            AngleUnit::Gon => number(t)? * PI / 200.0,
            AngleUnit::Mil => number(t)? * PI / 3200.0,
            AngleUnit::Radian => number(t)?,
        })
    }
}

/// A finite number, or why `text` is not one.
pub fn number(text: &str) -> std::result::Result<f64, String> {
    let t = text.trim();
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("'{t}' is not a number")),
    }
}

/// An angle written `ddd.mmss[fraction of seconds]` \[rad\], read digit by digit (no
/// floating-point splitting): minutes and seconds must be below 60.
pub fn parse_dms(text: &str) -> std::result::Result<f64, String> {
    let t = text.trim();
    let (neg, body) = match t.strip_prefix('-') {
        Some(b) => (true, b),
        None => (false, t.strip_prefix('+').unwrap_or(t)),
    };
    let (d, f) = body.split_once('.').unwrap_or((body, ""));
    let ok = |s: &str| s.bytes().all(|b| b.is_ascii_digit());
    if (d.is_empty() && f.is_empty()) || !ok(d) || !ok(f) || d.len() > 6 {
        return Err(format!("'{t}' is not an angle ddd.mmss"));
    }
    let deg: f64 = if d.is_empty() {
        0.0
    } else {
        d.parse().unwrap_or(0.0)
    };
    let digits = format!("{f:0<4}");
    let min: u32 = digits[0..2].parse().unwrap_or(0);
    let sec: u32 = digits[2..4].parse().unwrap_or(0);
    let frac = &digits[4..];
    let frac_sec: f64 = if frac.is_empty() {
        0.0
    } else {
        format!("0.{frac}").parse().unwrap_or(0.0)
    };
    if min >= 60 || sec >= 60 {
        return Err(format!(
            "'{t}' (ddd.mmss) has minutes or seconds of 60 or more"
        ));
    }
    let a = (deg + min as f64 / 60.0 + (sec as f64 + frac_sec) / 3600.0).to_radians();
    Ok(if neg { -a } else { a })
}
