//! What a survey file says, point by point: set-ups (stations), measured points with their
//! raw observations and reduced coordinates, direction-only shots, attributes and ignored
//! words; the naming schemes that turn point ids into (station, marker, role); and the
//! assembly of a [`Survey`] with repeated measurements averaged.
//!
//! Frames: a station frame has x = easting, y = northing, z = height \[m\]. When the file
//! gives the station's coordinates (words 84-86) they are its origin's coordinates;
//! otherwise the station point is at the origin. Polar reduction (angles in rad):
//! `E = E0 + SD sin V sin Hz`, `N = N0 + SD sin V cos Hz`, `H = H0 + hi + SD cos V - ht`
//! (Hz clockwise from the instrument's zero direction, V the zenith angle), or with a
//! horizontal distance and height difference `E = E0 + HD sin Hz`, `N = N0 + HD cos Hz`,
//! `H = H0 + hi + dH - ht`.

use crate::error::{Result, SurveyError};
use crate::gsi::{self, Value};
use crate::obs::{Observation, Polar, PolarDistance, Station, Survey};
pub use crate::records::{
    check_coordinate, polar_kind, reduce, Kind, PointFile, RawShot, Record, Setup, MAX_COORDINATE_M,
};
use crate::role::Role;
use nalgebra::{Point3, Vector3};
use serde::Serialize;
use std::collections::BTreeMap;
use std::f64::consts::PI;
use std::path::Path;

/// Reads a GSI-8 or GSI-16 file's text (format from the content); `path` names it in
/// errors, which give the line and the word.
pub fn parse_gsi_points(text: &str, path: &Path) -> Result<PointFile> {
    let (format, blocks) = gsi::tokenize(text, path)?;
    let mut pf = PointFile::new(path, format.name());
    let mut target_height = 0.0;
    let mut pending_attrs: Vec<(u8, String)> = Vec::new();
    // A set-up opened by a station code block, before any of its points: a station block
    // (84-86, 88) right after it completes it instead of opening another.
    let mut code_setup: Option<usize> = None;
    for b in &blocks {
        if code_block(&mut pf, b, &mut target_height, &mut code_setup)? {
            continue;
        }
        let w = decode_block(&mut pf, b, &mut target_height)?;
        let has_measurement = w.raw.hz_rad.is_some()
            || w.raw.v_rad.is_some()
            || w.raw.sd_m.is_some()
            || w.raw.hd_m.is_some()
            || w.target.iter().any(Option::is_some);
        let has_station = w.station.iter().any(Option::is_some) || w.hi.is_some();
        if w.id.is_none() && !has_measurement && !has_station {
            // A code block (41 ...): attributes of the point before it, or of the next.
            match pf.records.last_mut() {
                Some(r) => r.attributes.extend(w.attrs),
                None => pending_attrs.extend(w.attrs),
            }
            continue;
        }
        if has_station {
            match code_setup.take().filter(|_| !has_measurement) {
                Some(k) => complete_setup(&mut pf, b, &w, k)?,
                None => add_setup(&mut pf, b, &w, has_measurement)?,
            }
            if !has_measurement {
                continue;
            }
        }
        code_setup = None;
        let Some(id) = w.id.clone() else {
            return Err(pf.perr(
                b.line,
                format!("block at column {}: no point id (word 11)", b.column),
            ));
        };
        let setup = pf.setups.len().checked_sub(1);
        let face = w
            .raw
            .v_rad
            .map(|v| if v.rem_euclid(2.0 * PI) > PI { 2 } else { 1 });
        let (kind, enh, reduced) = locate(&pf, b, &w, setup)?;
        let mut attributes = std::mem::take(&mut pending_attrs);
        attributes.extend(w.attrs);
        pf.records.push(Record {
            line: b.line,
            column: b.column,
            id,
            kind,
            setup,
            raw: w.raw,
            enh_m: enh,
            reduced,
            face,
            attributes,
        });
    }
    if pf.records.is_empty() && pf.setups.is_empty() {
        return Err(SurveyError::Content {
            path: path.to_path_buf(),
            message: format!("no {} point blocks", format.name()),
        });
    }
    Ok(pf)
}

/// The words of one GSI block, decoded.
struct BlockWords {
    id: Option<String>,
    raw: RawShot,
    target: [Option<f64>; 3],
    station: [Option<f64>; 3],
    hi: Option<f64>,
    attrs: Vec<(u8, String)>,
}

/// Decodes the words of block `b`: a word index twice is an error; a reflector height
/// (word 87) holds for the following blocks too (`target_height`); words footmark does
/// not use are counted in `pf.ignored_words`.
fn decode_block(pf: &mut PointFile, b: &gsi::Block, target_height: &mut f64) -> Result<BlockWords> {
    let mut w = BlockWords {
        id: None,
        raw: RawShot::default(),
        target: [None; 3],
        station: [None; 3],
        hi: None,
        attrs: Vec::new(),
    };
    let mut seen = Vec::new();
    for word in &b.words {
        let v = gsi::decode_word(word).map_err(|m| pf.perr(b.line, m))?;
        if !matches!(v, Value::Ignored) {
            if seen.contains(&word.wi) {
                return Err(pf.perr(
                    b.line,
                    format!(
                        "word {:02} (column {}): a second word {:02} in one block",
                        word.wi, word.column, word.wi
                    ),
                ));
            }
            seen.push(word.wi);
        }
        if matches!(v, Value::Missing) {
            *pf.missing_words.entry(word.wi).or_default() += 1;
            match word.wi {
                81..=83 => w.target[(word.wi - 81) as usize] = Some(f64::NAN),
                84..=86 => w.station[(word.wi - 84) as usize] = Some(f64::NAN),
                87 => *target_height = f64::NAN,
                88 => w.hi = Some(f64::NAN),
                // A missing angle or distance is no observation.
                _ => {}
            }
            continue;
        }
        let len_checked = |what: &str, x: f64| -> Result<f64> {
            check_coordinate(what, x).map(|()| x).map_err(|m| {
                pf.perr(
                    b.line,
                    format!("word {:02} (column {}): {m}", word.wi, word.column),
                )
            })
        };
        match (word.wi, v) {
            (11, Value::PointId(s)) => w.id = Some(s),
            (21, Value::Angle(a)) => w.raw.hz_rad = Some(a),
            (22, Value::Angle(a)) => w.raw.v_rad = Some(a),
            (31, Value::Length(x)) => w.raw.sd_m = Some(len_checked("slope distance", x)?),
            (32, Value::Length(x)) => w.raw.hd_m = Some(len_checked("horizontal distance", x)?),
            (33, Value::Length(x)) => w.raw.dh_m = Some(len_checked("height difference", x)?),
            (81..=83, Value::Length(x)) => {
                w.target[(word.wi - 81) as usize] = Some(len_checked("coordinate", x)?)
            }
            (84..=86, Value::Length(x)) => {
                w.station[(word.wi - 84) as usize] = Some(len_checked("station coordinate", x)?)
            }
            (87, Value::Length(x)) => *target_height = len_checked("reflector height", x)?,
            (88, Value::Length(x)) => w.hi = Some(len_checked("instrument height", x)?),
            (wi, Value::Text(t)) => w.attrs.push((wi, t)),
            (wi, _) => *pf.ignored_words.entry(wi).or_default() += 1,
        }
    }
    w.raw.target_height_m = *target_height;
    Ok(w)
}

/// A block with station words (84-86, 88): a new setup unless it repeats the last one
/// (a measurement block that restates its station).
fn add_setup(
    pf: &mut PointFile,
    b: &gsi::Block,
    w: &BlockWords,
    has_measurement: bool,
) -> Result<()> {
    let station = &w.station;
    if station.iter().any(Option::is_some) && station.iter().any(Option::is_none) {
        let missing = (0..3).find(|k| station[*k].is_none()).unwrap_or(0);
        return Err(pf.perr(
            b.line,
            format!("block at column {}: station coordinates need words 84, 85 and 86; word {} is missing", b.column, 84 + missing),
        ));
    }
    check_station_plan(pf, b, station)?;
    let enh = [
        station[0].unwrap_or(0.0),
        station[1].unwrap_or(0.0),
        station[2].unwrap_or(0.0),
    ];
    let known = station[0].is_some();
    let hi = w.hi.unwrap_or(0.0);
    let same = pf
        .setups
        .last()
        .is_some_and(|s| has_measurement && s.enh_m == enh && s.instrument_height_m == hi);
    if !same {
        let name = if has_measurement {
            format!("S{}", pf.setups.len() + 1)
        } else {
            w.id.clone()
                .unwrap_or_else(|| format!("S{}", pf.setups.len() + 1))
        };
        pf.setups.push(Setup {
            name,
            line: b.line,
            enh_m: enh,
            known,
            instrument_height_m: hi,
        });
    }
    Ok(())
}

/// The GSI codes of a station code block (word 41): `2` (`21` on MS50/MS60 firmware), with
/// word 42 the station name and 43 the instrument height.
pub const GSI_STATION_CODES: [&str; 2] = ["2", "21"];

/// The GSI code of a target-height code block (word 41): word 42 the new reflector
/// height, as the MS60 jobs write it; when the block also has a word 43, the
/// WildSoft layout ("FS to traverse point": 42 the point id, 43 the target height) and 43
/// is the height.
pub const GSI_TARGET_HEIGHT_CODE: &str = "3";

/// The WildSoft "Target Height" code (word 41), with word 42 the new reflector height.
pub const GSI_WILDSOFT_TARGET_HEIGHT_CODE: &str = "13";

/// A height written in a code-block information word \[m\]: with a decimal point in
/// metres (`1.500`), without one in millimetres (`1500`, as instruments write it).
fn code_height(text: &str) -> Option<f64> {
    let v: f64 = text.parse().ok().filter(|x: &f64| x.is_finite())?;
    let m = if text.contains('.') { v } else { v * 1e-3 };
    (m.abs() <= 1e3).then_some(m)
}

/// A code block (word 41 first, no word 11) that opens a set-up (codes
/// [`GSI_STATION_CODES`]) or sets the reflector height ([`GSI_TARGET_HEIGHT_CODE`],
/// [`GSI_WILDSOFT_TARGET_HEIGHT_CODE`]);
/// `Ok(false)` for any other block.
fn code_block(
    pf: &mut PointFile,
    b: &gsi::Block,
    target_height: &mut f64,
    code_setup: &mut Option<usize>,
) -> Result<bool> {
    let Some(first) = b.words.first().filter(|w| w.wi == 41) else {
        return Ok(false);
    };
    let Ok(Value::Text(code)) = gsi::decode_word(first) else {
        return Ok(false);
    };
    let info = |wi: u8| -> Result<Option<(String, usize)>> {
        match b.words.iter().find(|w| w.wi == wi) {
            Some(w) => match gsi::decode_word(w).map_err(|m| pf.perr(b.line, m))? {
                Value::Text(t) => Ok(Some((t, w.column))),
                _ => Ok(None),
            },
            None => Ok(None),
        }
    };
    let height = |wi: u8, what: &str| -> Result<Option<f64>> {
        match info(wi)? {
            Some((t, column)) => code_height(&t).map(Some).ok_or_else(|| {
                pf.perr(
                    b.line,
                    format!("word {wi:02} (column {column}): {what} '{t}' is not a height (metres with a decimal point, else millimetres)"),
                )
            }),
            None => Ok(None),
        }
    };
    if GSI_STATION_CODES.contains(&code.as_str()) {
        let name = info(42)?.map(|(t, _)| t);
        let hi = height(43, "instrument height")?;
        let name = name.unwrap_or_else(|| format!("S{}", pf.setups.len() + 1));
        pf.setups.push(Setup {
            name,
            line: b.line,
            enh_m: [0.0; 3],
            known: false,
            instrument_height_m: hi.unwrap_or(0.0),
        });
        *code_setup = Some(pf.setups.len() - 1);
        return Ok(true);
    }
    if code == GSI_TARGET_HEIGHT_CODE || code == GSI_WILDSOFT_TARGET_HEIGHT_CODE {
        let wi = if code == GSI_TARGET_HEIGHT_CODE && info(43)?.is_some() {
            43
        } else {
            42
        };
        if let Some(h) = height(wi, "target height")? {
            *target_height = h;
        }
        return Ok(true);
    }
    Ok(false)
}

/// Checks that a station block's easting and northing are not missing values.
fn check_station_plan(pf: &PointFile, b: &gsi::Block, station: &[Option<f64>; 3]) -> Result<()> {
    for (k, what) in [(0, "easting (word 84)"), (1, "northing (word 85)")] {
        if station[k].is_some_and(f64::is_nan) {
            return Err(pf.perr(
                b.line,
                format!("block at column {}: station {what} is missing (dashes): the set-up's points cannot be placed", b.column),
            ));
        }
    }
    Ok(())
}

/// A station block (84-86, 88) right after the station code block that opened set-up
/// `k`: its coordinates and instrument height complete that set-up.
fn complete_setup(pf: &mut PointFile, b: &gsi::Block, w: &BlockWords, k: usize) -> Result<()> {
    let station = &w.station;
    if station.iter().any(Option::is_some) && station.iter().any(Option::is_none) {
        let missing = (0..3).find(|k| station[*k].is_none()).unwrap_or(0);
        return Err(pf.perr(
            b.line,
            format!("block at column {}: station coordinates need words 84, 85 and 86; word {} is missing", b.column, 84 + missing),
        ));
    }
    check_station_plan(pf, b, station)?;
    let s = &mut pf.setups[k];
    if let [Some(e), Some(n), Some(h)] = *station {
        s.enh_m = [e, n, h];
        s.known = true;
    }
    if let Some(hi) = w.hi {
        s.instrument_height_m = hi;
    }
    Ok(())
}

/// Where a measurement block's point is: given coordinates (81-83), reduced from the
/// polar observation at `setup`, a direction only, or nothing.
fn locate(
    pf: &PointFile,
    b: &gsi::Block,
    w: &BlockWords,
    setup: Option<usize>,
) -> Result<(Kind, Option<[f64; 3]>, bool)> {
    if w.target.iter().any(Option::is_some) {
        let names = ["81 (easting)", "82 (northing)", "83 (height)"];
        let mut xyz = [0.0; 3];
        for k in 0..3 {
            xyz[k] = w.target[k].ok_or_else(|| {
                pf.perr(
                    b.line,
                    format!("block at column {}: no word {}", b.column, names[k]),
                )
            })?;
        }
        if xyz[0].is_nan() || xyz[1].is_nan() {
            // No position in plan: kept for its attributes, never a point.
            return Ok((Kind::Empty, None, false));
        }
        return Ok((Kind::Point, Some(xyz), false));
    }
    polar_kind(setup.map(|k| &pf.setups[k]), &w.raw)
        .map_err(|m| pf.perr(b.line, format!("block at column {}: {m}", b.column)))
}

/// How point ids become (station, marker, role).
#[derive(Debug, Clone, PartialEq)]
pub enum NameScheme {
    /// The numeric convention: id = station * 100000 + marker * 10 + role digit (see
    /// [`crate::gsi::decode_point_id`]).
    Numeric,
    /// A pattern such as `M{marker}-{role}` or `{station}.{marker}{role}`.
    Pattern(NamePattern),
    /// A mapping from point id to (station or none, marker, role).
    Mapping(BTreeMap<String, (Option<String>, u32, Role)>),
}

/// A point-name pattern: literal text and the fields `{station}`, `{marker}` (digits)
/// and `{role}` (one of the role spellings), matched case-insensitively.
#[derive(Debug, Clone, PartialEq)]
pub struct NamePattern {
    /// The pattern as given.
    pub pattern: String,
    parts: Vec<Part>,
    /// Spellings of origin, x1, x2, y1, y2 (in that order).
    pub roles: [String; 5],
}

#[derive(Debug, Clone, PartialEq)]
enum Part {
    Lit(String),
    Station,
    Marker,
    Role,
}

/// The default role spellings of a pattern: `O,X1,X2,Y1,Y2`.
pub const DEFAULT_ROLE_SPELLINGS: &str = "O,X1,X2,Y1,Y2";

impl NamePattern {
    /// Parses a pattern and the comma-separated role spellings (origin, x1, x2, y1, y2).
    pub fn new(pattern: &str, roles: &str) -> std::result::Result<NamePattern, String> {
        let mut parts = Vec::new();
        let mut rest = pattern;
        while !rest.is_empty() {
            if let Some(r) = rest.strip_prefix('{') {
                let end = r
                    .find('}')
                    .ok_or_else(|| format!("pattern '{pattern}': '{{' without '}}'"))?;
                parts.push(match &r[..end] {
                    "station" => Part::Station,
                    "marker" => Part::Marker,
                    "role" => Part::Role,
                    f => {
                        return Err(format!(
                            "pattern '{pattern}': unknown field '{{{f}}}' (expected {{station}}, {{marker}}, {{role}})"
                        ))
                    }
                });
                rest = &r[end + 1..];
            } else {
                let end = rest.find('{').unwrap_or(rest.len());
                parts.push(Part::Lit(rest[..end].to_ascii_uppercase()));
                rest = &rest[end..];
            }
        }
        for (f, n) in [(Part::Marker, "{marker}"), (Part::Role, "{role}")] {
            match parts.iter().filter(|p| **p == f).count() {
                1 => {}
                0 => return Err(format!("pattern '{pattern}' has no {n} field")),
                _ => return Err(format!("pattern '{pattern}' has {n} more than once")),
            }
        }
        if parts.iter().filter(|p| **p == Part::Station).count() > 1 {
            return Err(format!(
                "pattern '{pattern}' has {{station}} more than once"
            ));
        }
        let spell: Vec<String> = roles
            .split(',')
            .map(|s| s.trim().to_ascii_uppercase())
            .collect();
        if spell.len() != 5 || spell.iter().any(String::is_empty) {
            return Err(format!(
                "role spellings '{roles}': expected five comma-separated names (origin, x1, x2, y1, y2)"
            ));
        }
        for i in 0..5 {
            if spell[i + 1..].contains(&spell[i]) {
                return Err(format!(
                    "role spellings '{roles}': '{}' is given twice",
                    spell[i]
                ));
            }
        }
        Ok(NamePattern {
            pattern: pattern.to_string(),
            parts,
            roles: [
                spell[0].clone(),
                spell[1].clone(),
                spell[2].clone(),
                spell[3].clone(),
                spell[4].clone(),
            ],
        })
    }

    /// Matches a point id: (station if the pattern has one, marker, role).
    pub fn matches(&self, id: &str) -> Option<(Option<String>, u32, Role)> {
        let up = id.to_ascii_uppercase();
        let mut out = (None, None, None);
        self.match_from(&up, 0, &mut out).then(|| {
            (
                out.0.clone(),
                out.1.unwrap_or(0),
                out.2.unwrap_or(Role::Origin),
            )
        })
    }

    fn match_from(
        &self,
        s: &str,
        k: usize,
        out: &mut (Option<String>, Option<u32>, Option<Role>),
    ) -> bool {
        let Some(part) = self.parts.get(k) else {
            return s.is_empty();
        };
        match part {
            Part::Lit(l) => s
                .strip_prefix(l.as_str())
                .is_some_and(|r| self.match_from(r, k + 1, out)),
            Part::Marker => {
                let n = s.bytes().take_while(u8::is_ascii_digit).count();
                for len in (1..=n.min(9)).rev() {
                    if let Ok(m) = s[..len].parse::<u32>() {
                        let save = out.clone();
                        out.1 = Some(m);
                        if self.match_from(&s[len..], k + 1, out) {
                            return true;
                        }
                        *out = save;
                    }
                }
                false
            }
            Part::Role => {
                // Longest spelling first, so that `X1` wins over `X`.
                let mut order: Vec<usize> = (0..5).collect();
                order.sort_by_key(|i| std::cmp::Reverse(self.roles[*i].len()));
                for i in order {
                    if let Some(r) = s.strip_prefix(self.roles[i].as_str()) {
                        let save = out.clone();
                        out.2 = Some(Role::ALL[i]);
                        if self.match_from(r, k + 1, out) {
                            return true;
                        }
                        *out = save;
                    }
                }
                false
            }
            Part::Station => {
                for len in (1..=s.len()).rev() {
                    if !s.is_char_boundary(len) {
                        continue;
                    }
                    let save = out.clone();
                    out.0 = Some(s[..len].to_string());
                    if self.match_from(&s[len..], k + 1, out) {
                        return true;
                    }
                    *out = save;
                }
                false
            }
        }
    }
}

impl NameScheme {
    /// Reads a mapping CSV: header `point_id,marker,role` (optionally `station`), one
    /// point per line; `#` comments; a leading byte-order mark is skipped.
    pub fn load_mapping(path: &Path) -> Result<NameScheme> {
        let text = std::fs::read_to_string(path).map_err(|source| SurveyError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
        let perr = |line: usize, message: String| SurveyError::Parse {
            path: path.to_path_buf(),
            line,
            message,
        };
        let mut map = BTreeMap::new();
        let mut header: Option<(usize, usize, usize, Option<usize>)> = None;
        for (i, raw) in gsi::split_lines(text).into_iter().enumerate() {
            let line = i + 1;
            let l = raw.trim();
            if l.is_empty() || l.starts_with('#') {
                continue;
            }
            let cols: Vec<&str> = l.split(',').map(str::trim).collect();
            let Some((ci, cm, cr, cs)) = header else {
                let find = |n: &str| cols.iter().position(|c| c.eq_ignore_ascii_case(n));
                let need = |n: &str| {
                    find(n).ok_or_else(|| {
                        perr(line, format!("header has no column '{n}' (expected point_id,marker,role[,station])"))
                    })
                };
                header = Some((
                    need("point_id")?,
                    need("marker")?,
                    need("role")?,
                    find("station"),
                ));
                continue;
            };
            let width = 1 + [ci, cm, cr, cs.unwrap_or(0)].into_iter().max().unwrap_or(0);
            if cols.len() < width {
                return Err(perr(
                    line,
                    format!("expected at least {width} fields, found {}", cols.len()),
                ));
            }
            let id = cols[ci].trim_start_matches('0');
            let id = if id.is_empty() { "0" } else { id }.to_ascii_uppercase();
            let marker: u32 = cols[cm]
                .parse()
                .map_err(|_| perr(line, format!("marker '{}' is not an integer id", cols[cm])))?;
            let role: Role = cols[cr].parse().map_err(|e: String| perr(line, e))?;
            let station = cs.map(|k| cols[k].to_string()).filter(|s| !s.is_empty());
            if map.insert(id.clone(), (station, marker, role)).is_some() {
                return Err(perr(line, format!("point id '{id}' is mapped twice")));
            }
        }
        if map.is_empty() {
            return Err(SurveyError::Content {
                path: path.to_path_buf(),
                message: "no mappings".to_string(),
            });
        }
        Ok(NameScheme::Mapping(map))
    }

    /// (station if the scheme gives one, marker, role) of a point id, or why it matches
    /// nothing.
    pub fn resolve(&self, id: &str) -> std::result::Result<(Option<String>, u32, Role), String> {
        match self {
            NameScheme::Numeric => {
                let (s, m, r) = crate::gsi::decode_point_id(id)?;
                Ok(((s > 0).then(|| format!("S{s}")), m, r))
            }
            NameScheme::Pattern(p) => p.matches(id).ok_or_else(|| {
                format!(
                    "point id '{id}' does not match the pattern '{}' (roles {})",
                    p.pattern,
                    p.roles.join(",")
                )
            }),
            NameScheme::Mapping(m) => m
                .get(&id.to_ascii_uppercase())
                .cloned()
                .ok_or_else(|| format!("point id '{id}' is not in the mapping")),
        }
    }
}

/// A point that no naming scheme matched.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Unmatched {
    /// 1-based line.
    pub line: usize,
    /// Point id.
    pub id: String,
    /// Why.
    pub reason: String,
}

/// A point measured more than once at one station: the shots are averaged.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Repeat {
    /// Station name.
    pub station: String,
    /// Marker id.
    pub marker: u32,
    /// Role.
    pub role: Role,
    /// Number of shots averaged.
    pub shots: usize,
    /// Largest distance of a shot from the mean \[m\].
    pub spread_m: f64,
    /// True when the spread exceeds the tolerance.
    pub flagged: bool,
}

/// A survey pass assembled from a file.
#[derive(Debug, Clone, PartialEq)]
pub struct Assembled {
    /// The points, one per (station, marker, role), repeats averaged.
    pub survey: Survey,
    /// Points no scheme matched (only when allowed; else they are an error).
    pub unmatched: Vec<Unmatched>,
    /// Points measured more than once.
    pub repeats: Vec<Repeat>,
    /// What the reader assumed (units the file does not state), see
    /// [`PointFile::warnings`].
    pub warnings: Vec<String>,
}

/// Options of [`assemble`].
#[derive(Debug, Clone, PartialEq)]
pub struct AssembleOptions {
    /// How point ids become (station, marker, role).
    pub scheme: NameScheme,
    /// List unmatched points instead of failing on the first.
    pub allow_unmatched: bool,
    /// Spread of repeated shots above which they are flagged \[m\].
    pub repeat_tolerance_m: f64,
}

impl Default for AssembleOptions {
    fn default() -> Self {
        AssembleOptions {
            scheme: NameScheme::Numeric,
            allow_unmatched: false,
            repeat_tolerance_m: crate::chain::DEFAULT_TOLERANCE_M,
        }
    }
}

/// The polar observation of a record (face I equivalent), if it has one.
///
/// A point given only by coordinates from a set-up on a known point (GSI 81-83 with
/// 84-86, LandXML CgPoints of an instrument set-up on a CgPoint) gets the polar
/// observation that the instrument (station point + instrument height) would have made,
/// so that the Monte Carlo perturbs about the instrument, not about the frame's origin.
fn polar_of(r: &Record, setup: Option<&Setup>) -> Option<Polar> {
    if r.raw.hz_rad.is_none() {
        let s = setup.filter(|s| s.known)?;
        let p = r.enh_m?;
        let d = Vector3::new(
            p[0] - s.enh_m[0],
            p[1] - s.enh_m[1],
            p[2] - s.enh_m[2] - s.instrument_height_m,
        );
        let sd = d.norm();
        if sd == 0.0 {
            return None;
        }
        return Some(Polar {
            hz_rad: d.x.atan2(d.y),
            distance: PolarDistance::Slope {
                sd_m: sd,
                v_rad: (d.z / sd).clamp(-1.0, 1.0).acos(),
            },
            shots: 1,
        });
    }
    let (hz, v) = (r.raw.hz_rad?, r.raw.v_rad);
    let distance = match (r.raw.sd_m.filter(|d| *d != 0.0), r.raw.hd_m, r.raw.dh_m, v) {
        (Some(sd), _, _, Some(v)) => PolarDistance::Slope { sd_m: sd, v_rad: v },
        (None, Some(hd), Some(dh), _) if hd != 0.0 => {
            PolarDistance::Horizontal { hd_m: hd, dh_m: dh }
        }
        _ => return None,
    };
    Some(Polar {
        hz_rad: hz,
        distance,
        shots: 1,
    })
}

/// Station name of a record: the scheme's, else the set-up's, else `S0` (numeric
/// convention, station digits 0) or `S1` (other schemes).
pub fn station_name(
    pf: &PointFile,
    r: &Record,
    from_scheme: Option<String>,
    scheme: &NameScheme,
) -> String {
    from_scheme
        .or_else(|| r.setup.map(|k| pf.setups[k].name.clone()))
        .unwrap_or_else(|| match scheme {
            NameScheme::Numeric => "S0".to_string(),
            _ => "S1".to_string(),
        })
}

/// (station, marker, role) of an assembled point.
type PointKey = (String, u32, Role);
/// One shot of a point: coordinates \[m\] and its polar observation.
type Shot = (Point3<f64>, Option<Polar>);

/// Builds a survey pass from a file's point records: names resolved by the scheme,
/// repeated shots of one (station, marker, role) averaged (spread reported), direction
/// records left out. Errors: a point matching no scheme (unless allowed), a set-up with
/// no measured point.
pub fn assemble(pf: &PointFile, opt: &AssembleOptions) -> Result<Assembled> {
    let mut unmatched = Vec::new();
    // (station, marker, role) -> shots, in order of first appearance.
    let mut groups: Vec<(PointKey, Vec<Shot>)> = Vec::new();
    let mut index: BTreeMap<PointKey, usize> = BTreeMap::new();
    let mut used_setups = vec![false; pf.setups.len()];
    // Station name -> the set-up its first point was measured from.
    let mut frames: BTreeMap<String, Option<usize>> = BTreeMap::new();
    // Polar shots reduced with no set-up: key -> (line, point) of its first shot.
    let mut unframed: BTreeMap<PointKey, (usize, Point3<f64>)> = BTreeMap::new();
    for r in &pf.records {
        let Some(enh) = r.enh_m else { continue };
        match opt.scheme.resolve(&r.id) {
            Ok((st, marker, role)) => {
                if let Some(k) = r.setup {
                    used_setups[k] = true;
                }
                let by_scheme = st.is_some();
                let key = (station_name(pf, r, st, &opt.scheme), marker, role);
                let first = *frames.entry(key.0.clone()).or_insert(r.setup);
                if first != r.setup {
                    return Err(pf.perr(r.line, mixed_frames(pf, r, &key.0, first, by_scheme)));
                }
                if enh[2].is_nan() {
                    return Err(pf.perr(
                        r.line,
                        format!(
                            "point '{}' (station {}, marker {marker}, role {role}) has no height: the file has no value for it (dashes, e.g. after a smart-station conversion), and a marker frame needs the height of each of its points",
                            r.id, key.0
                        ),
                    ));
                }
                let setup = r.setup.map(|k| &pf.setups[k]);
                let p = Point3::new(enh[0], enh[1], enh[2]);
                if r.reduced && r.setup.is_none() {
                    if let Some((l0, p0)) = unframed.get(&key) {
                        check_one_frame(pf, r, *l0, (p - p0).norm())?;
                    } else {
                        unframed.insert(key.clone(), (r.line, p));
                    }
                }
                let shot = (p, polar_of(r, setup));
                match index.get(&key) {
                    Some(&k) => groups[k].1.push(shot),
                    None => {
                        index.insert(key.clone(), groups.len());
                        groups.push((key, vec![shot]));
                    }
                }
            }
            Err(reason) => {
                if !opt.allow_unmatched {
                    let place = if pf.format.starts_with("GSI") {
                        format!("word 11 (column {})", r.column)
                    } else {
                        "point".to_string()
                    };
                    return Err(pf.perr(r.line, format!("{place}: {reason}")));
                }
                unmatched.push(Unmatched {
                    line: r.line,
                    id: r.id.clone(),
                    reason,
                });
            }
        }
    }
    for (k, s) in pf.setups.iter().enumerate() {
        if !used_setups[k] {
            return Err(pf.perr(
                s.line,
                format!("station '{}' has no measured point (only directions, or nothing, before the next station)", s.name),
            ));
        }
    }
    let (survey, repeats) = average_groups(groups, opt.repeat_tolerance_m);
    if survey.is_empty() {
        return Err(SurveyError::Content {
            path: pf.path.clone(),
            message: "no measured points".to_string(),
        });
    }
    Ok(Assembled {
        survey,
        unmatched,
        repeats,
        warnings: pf.warnings.clone(),
    })
}

/// Spread of repeated polar shots of one point, with no set-up in the file before them,
/// beyond which they are taken to come from different set-ups \[m\] (two faces or
/// repeated shots of one set-up agree to millimetres).
pub const SETUP_SPLIT_SPREAD_M: f64 = 0.5;

/// Refuses a repeated polar shot of a point `d_m` from its first shot (line `first_line`)
/// when no set-up in the file tells their frames apart.
fn check_one_frame(pf: &PointFile, r: &Record, first_line: usize, d_m: f64) -> Result<()> {
    if d_m > SETUP_SPLIT_SPREAD_M {
        return Err(pf.perr(
            r.line,
            format!(
                "point '{}' was measured at line {first_line} and again here {d_m:.3} m away, with no station information before either: polar observations from several set-ups are never reduced into one frame (add a station block, words 84-86/88, or a station code block, word 41 code 2, before each set-up's shots)",
                r.id
            ),
        ));
    }
    Ok(())
}

/// Why point `r` cannot join station `station`, whose first point was measured from
/// set-up `first` (`None`: before any set-up).
fn mixed_frames(
    pf: &PointFile,
    r: &Record,
    station: &str,
    first: Option<usize>,
    by_scheme: bool,
) -> String {
    let describe = |k: Option<usize>| match k {
        Some(k) => format!(
            "set-up '{}' (line {})",
            pf.setups[k].name, pf.setups[k].line
        ),
        None => "no set-up (before the first station)".to_string(),
    };
    let how = if by_scheme {
        "by the naming scheme"
    } else {
        "by its set-up's name"
    };
    format!(
        "point '{}' is station '{station}' {how}, but was measured from {} while earlier points of '{station}' were measured from {}: every set-up has its own frame, so their points are never reduced into one (give the set-ups distinct names, or name the points without a station)",
        r.id,
        describe(r.setup),
        describe(first)
    )
}

/// The survey of the grouped shots: each (station, marker, role) the mean of its shots
/// (and their mean polar observation when every shot has one), stations in order of first
/// appearance; repeated shots reported with their spread \[m\], flagged beyond
/// `tolerance_m`.
fn average_groups(groups: Vec<(PointKey, Vec<Shot>)>, tolerance_m: f64) -> (Survey, Vec<Repeat>) {
    let mut survey = Survey::default();
    let mut station_index: BTreeMap<String, usize> = BTreeMap::new();
    let mut repeats = Vec::new();
    for ((station, marker, role), shots) in groups {
        let n = shots.len();
        let mean = Point3::from(shots.iter().map(|s| s.0.coords).sum::<Vector3<f64>>() / n as f64);
        let polar = if shots.iter().all(|s| s.1.is_some()) {
            Polar::mean(shots.iter().filter_map(|s| s.1.as_ref()))
        } else {
            None
        };
        if n > 1 {
            let spread = shots
                .iter()
                .map(|s| (s.0 - mean).norm())
                .fold(0.0, f64::max);
            repeats.push(Repeat {
                station: station.clone(),
                marker,
                role,
                shots: n,
                spread_m: spread,
                flagged: spread > tolerance_m,
            });
        }
        let obs = Observation {
            marker,
            role,
            p_station: mean,
            polar,
        };
        match station_index.get(&station) {
            Some(&k) => survey.stations[k].points.push(obs),
            None => {
                station_index.insert(station.clone(), survey.stations.len());
                survey.stations.push(Station {
                    name: station,
                    points: vec![obs],
                });
            }
        }
    }
    (survey, repeats)
}

/// Reads any supported survey file into a [`PointFile`]: GSI-8 or GSI-16 (from the
/// content), LandXML (text starting with `<`), the formats of [`crate::formats`] (from
/// the content), else the observation CSV (each row a point
/// whose id is `<marker>.<role>`, coordinates given).
pub fn read_point_file(path: &Path) -> Result<PointFile> {
    let text = read_text(path)?;
    parse_point_text(&text, path)
}

/// The text of `path`; bytes that are not UTF-8 are an error naming the line and byte.
fn read_text(path: &Path) -> Result<String> {
    let bytes = std::fs::read(path).map_err(|source| SurveyError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let b = e.as_bytes();
        let line_start = b[..at]
            .iter()
            .rposition(|&c| c == b'\n')
            .map_or(0, |i| i + 1);
        SurveyError::Parse {
            path: path.to_path_buf(),
            line: b[..at].iter().filter(|&&c| c == b'\n').count() + 1,
            message: format!(
                "byte {} (0x{:02x}): not UTF-8 text (a survey file is GSI, LandXML or CSV text)",
                at - line_start + 1,
                b[at]
            ),
        }
    })
}

fn is_gsi_path(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gsi"))
}

/// [`read_point_file`] on a text; `path` names it in errors.
pub fn parse_point_text(text: &str, path: &Path) -> Result<PointFile> {
    let body = text.strip_prefix('\u{feff}').unwrap_or(text);
    match sniff(body) {
        "landxml" => crate::landxml::parse_landxml(body, path),
        "gsi" => parse_gsi_points(body, path),
        "csv" if is_gsi_path(path) => parse_gsi_points(body, path),
        "csv" => {
            let (s, lines) = crate::formats::csv::parse_csv_lines(body, path)?;
            let mut pf = from_survey(&s, path, "CSV");
            let flat = lines.iter().flatten();
            for (r, l) in pf.records.iter_mut().zip(flat) {
                r.line = *l;
            }
            Ok(pf)
        }
        other => crate::formats::parse(other, body, path),
    }
}

/// A [`PointFile`] view of an already assembled survey (ids `<marker>.<role>`, lines 0).
pub fn from_survey(s: &Survey, path: &Path, format: &str) -> PointFile {
    let mut pf = PointFile::new(path, format);
    for st in &s.stations {
        pf.setups.push(Setup {
            name: st.name.clone(),
            line: 0,
            enh_m: [0.0; 3],
            known: false,
            instrument_height_m: 0.0,
        });
        for p in &st.points {
            pf.records.push(Record {
                line: 0,
                column: 0,
                id: format!("{}.{}", p.marker, p.role),
                kind: Kind::Point,
                setup: Some(pf.setups.len() - 1),
                raw: RawShot::default(),
                enh_m: Some([p.p_station.x, p.p_station.y, p.p_station.z]),
                reduced: false,
                face: None,
                attributes: Vec::new(),
            });
        }
    }
    pf
}

/// The format of a file's content: `gsi`, `landxml`, one of [`crate::formats::detect`]'s
/// names (`SDR33`, `SDR2x`, `RW5`, `Nikon RAW`, `JobXML`) or `csv`.
pub fn sniff(text: &str) -> &'static str {
    let body = text.strip_prefix('\u{feff}').unwrap_or(text);
    if let Some(f) = crate::formats::detect(body) {
        f
    } else if body.trim_start().starts_with('<') {
        "landxml"
    } else if gsi::looks_like_gsi(body) {
        "gsi"
    } else {
        "csv"
    }
}

/// Reads a survey pass from any supported file: CSV rows as they are (a repeated point
/// averaged), GSI and LandXML through `opt` (naming scheme, repeats).
pub fn load_survey(path: &Path, opt: &AssembleOptions) -> Result<Assembled> {
    let text = read_text(path)?;
    let body = text.strip_prefix('\u{feff}').unwrap_or(&text);
    if sniff(body) == "csv" && !is_gsi_path(path) {
        let s = crate::formats::csv::parse_csv(body, path)?;
        let (survey, repeats) = average_repeats(&s, opt.repeat_tolerance_m);
        return Ok(Assembled {
            survey,
            unmatched: Vec::new(),
            repeats,
            warnings: Vec::new(),
        });
    }
    assemble(&parse_point_text(body, path)?, opt)
}

/// Averages repeated (station, marker, role) points of a survey; returns the averaged
/// survey (first-appearance order) and the repeats with their spread.
pub fn average_repeats(s: &Survey, tolerance_m: f64) -> (Survey, Vec<Repeat>) {
    let mut out = Survey::default();
    let mut repeats = Vec::new();
    for st in &s.stations {
        let mut groups: Vec<(u32, Role, Vec<Observation>)> = Vec::new();
        let mut index: BTreeMap<(u32, Role), usize> = BTreeMap::new();
        for p in &st.points {
            match index.get(&(p.marker, p.role)) {
                Some(&k) => groups[k].2.push(*p),
                None => {
                    index.insert((p.marker, p.role), groups.len());
                    groups.push((p.marker, p.role, vec![*p]));
                }
            }
        }
        let mut points = Vec::new();
        for (marker, role, shots) in groups {
            if shots.len() == 1 {
                points.push(shots[0]);
                continue;
            }
            let n = shots.len();
            let mean = Point3::from(
                shots
                    .iter()
                    .map(|s| s.p_station.coords)
                    .sum::<Vector3<f64>>()
                    / n as f64,
            );
            let spread = shots
                .iter()
                .map(|s| (s.p_station - mean).norm())
                .fold(0.0, f64::max);
            repeats.push(Repeat {
                station: st.name.clone(),
                marker,
                role,
                shots: n,
                spread_m: spread,
                flagged: spread > tolerance_m,
            });
            let polar = if shots.iter().all(|s| s.polar.is_some()) {
                Polar::mean(shots.iter().filter_map(|s| s.polar.as_ref()))
            } else {
                None
            };
            points.push(Observation {
                marker,
                role,
                p_station: mean,
                polar,
            });
        }
        out.stations.push(Station {
            name: st.name.clone(),
            points,
        });
    }
    (out, repeats)
}

/// Reads observations from a file with the numeric point-id convention: GSI-8 or GSI-16
/// (from the content, or the `.gsi` extension), LandXML, the formats of
/// [`crate::formats`] (from the content), else CSV. Repeated points of
/// GSI and LandXML files are averaged; CSV rows are kept as they are. For naming schemes
/// and the spread of repeats use [`load_survey`].
pub fn read_observations(path: &Path) -> Result<Survey> {
    let text = std::fs::read_to_string(path).map_err(|source| SurveyError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let body = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let gsi_ext = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gsi"));
    if sniff(body) == "csv" && !gsi_ext {
        crate::formats::csv::parse_csv(body, path)
    } else {
        let pf = parse_point_text(body, path)?;
        Ok(assemble(&pf, &AssembleOptions::default())?.survey)
    }
}

/// Parses Leica GSI-8 or GSI-16 text (format from the content) with the numeric point-id
/// convention (see [`crate::gsi::decode_point_id`]): coordinates from words 81-83, or reduced from
/// polar observations (see [`crate::points`]); stations `S<station number>`, or from
/// station blocks. Repeated points are averaged.
pub fn parse_gsi(text: &str, path: &Path) -> Result<Survey> {
    let pf = parse_gsi_points(text, path)?;
    Ok(assemble(&pf, &AssembleOptions::default())?.survey)
}
