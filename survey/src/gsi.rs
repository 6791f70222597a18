//! Leica GSI (Geo Serial Interface), GSI-8 and GSI-16: splitting a file into blocks and
//! words, decoding the words this crate reads, and writing polar observations.
//!
//! A word is `WI` (2-digit word index), 4 information characters (the 4th, position 6,
//! is the unit code; for word 11 the four are the block number), a sign and 8 (GSI-8) or
//! 16 (GSI-16) data characters; words are separated by blanks. A block (one point or one
//! set-up) starts at its word 11 (or at word 41 for a code block); GSI-16 blocks are
//! usually tagged with a leading `*`. Old instruments write several blocks on one line.
//! See docs/survey.md for the word and unit table.

use crate::error::{Result, SurveyError};
use crate::obs::Survey;
use crate::role::Role;
use footmark_core::atomic::write_atomic;
use std::collections::BTreeMap;
use std::path::Path;

/// The two GSI word lengths.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum GsiFormat {
    /// 8 data characters per word (15 characters per word).
    #[serde(rename = "GSI-8")]
    Gsi8,
    /// 16 data characters per word (23 characters per word).
    #[serde(rename = "GSI-16")]
    Gsi16,
}

impl GsiFormat {
    /// Characters per word (index, information, sign and data).
    pub fn word_len(self) -> usize {
        match self {
            GsiFormat::Gsi8 => 15,
            GsiFormat::Gsi16 => 23,
        }
    }

    /// Number of data characters per word.
    pub fn data_len(self) -> usize {
        self.word_len() - 7
    }

    /// `GSI-8` or `GSI-16`.
    pub fn name(self) -> &'static str {
        match self {
            GsiFormat::Gsi8 => "GSI-8",
            GsiFormat::Gsi16 => "GSI-16",
        }
    }
}

/// One word as written in the file.
#[derive(Debug, Clone, PartialEq)]
pub struct Word {
    /// Word index (11, 21, 81, ...).
    pub wi: u8,
    /// 1-based column of the word's first character in its line.
    pub column: usize,
    /// The 4 information characters (positions 3-6).
    pub info: String,
    /// The unit code (position 6).
    pub unit: char,
    /// The sign (position 7).
    pub sign: char,
    /// The data characters (positions 8-15 or 8-23).
    pub data: String,
}

/// One block: the words from one word 11 (or 41) to the next.
#[derive(Debug, Clone, PartialEq)]
pub struct Block {
    /// 1-based line number.
    pub line: usize,
    /// 1-based column of the block's first word.
    pub column: usize,
    /// The words, in file order.
    pub words: Vec<Word>,
}

/// Splits text into lines at `\n`, `\r\n` or a lone `\r` (old instruments end lines with
/// CR only).
pub fn split_lines(text: &str) -> Vec<&str> {
    if text.contains('\n') {
        text.lines().collect()
    } else {
        text.split('\r').collect()
    }
}

/// True when the text looks like GSI: its first non-blank line starts with `*` or with a
/// word of GSI form (two digits, four information characters, a sign).
pub fn looks_like_gsi(text: &str) -> bool {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let Some(first) = split_lines(text).into_iter().find(|l| !l.trim().is_empty()) else {
        return false;
    };
    let w = first.trim_start();
    if w.starts_with('*') {
        return true;
    }
    let b = w.as_bytes();
    b.len() >= 7
        && b[0].is_ascii_digit()
        && b[1].is_ascii_digit()
        && b[2..6].iter().all(|c| c.is_ascii_digit() || *c == b'.')
        && (b[6] == b'+' || b[6] == b'-')
}

/// Splits a GSI file into blocks; the format (GSI-8 or GSI-16) is decided by the length
/// of the first word and every other word must have the same length. `path` names the
/// file in errors. A leading UTF-8 byte-order mark is skipped.
pub fn tokenize(text: &str, path: &Path) -> Result<(GsiFormat, Vec<Block>)> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut format: Option<GsiFormat> = None;
    let mut blocks: Vec<Block> = Vec::new();
    for (i, raw) in split_lines(text).into_iter().enumerate() {
        let line = i + 1;
        let mut current: Option<Block> = None;
        let mut pos = 0usize;
        let (mut counted, mut chars_before) = (0usize, 0usize);
        let bytes = raw.as_bytes();
        while pos < bytes.len() {
            if bytes[pos] == b' ' || bytes[pos] == b'\t' {
                pos += 1;
                continue;
            }
            let start = pos;
            while pos < bytes.len() && bytes[pos] != b' ' && bytes[pos] != b'\t' {
                pos += 1;
            }
            // Columns count characters; computed incrementally (lines can be long).
            chars_before += raw[counted..start].chars().count();
            counted = start;
            let mut tok = &raw[start..pos];
            let mut column = chars_before + 1;
            if let Some(t) = tok.strip_prefix('*') {
                tok = t;
                column += 1;
            }
            if tok.is_empty() {
                continue;
            }
            let word = parse_word(tok, column, line, &mut format, path)?;
            let wi = word.wi;
            let starts_block = wi == 11 || (wi == 41 && current.is_none());
            if starts_block {
                if let Some(b) = current.take() {
                    blocks.push(b);
                }
                current = Some(Block {
                    line,
                    column,
                    words: vec![word],
                });
            } else {
                match &mut current {
                    Some(b) => b.words.push(word),
                    None => {
                        current = Some(Block {
                            line,
                            column,
                            words: vec![word],
                        })
                    }
                }
            }
        }
        if let Some(b) = current.take() {
            blocks.push(b);
        }
    }
    match format {
        Some(f) => Ok((f, blocks)),
        None => Err(SurveyError::Content {
            path: path.to_path_buf(),
            message: "empty file: no GSI blocks".to_string(),
        }),
    }
}

/// One word `tok` at `column` of `line`; the first word fixes the file's format (by its
/// length), every other must match it.
fn parse_word(
    tok: &str,
    column: usize,
    line: usize,
    format: &mut Option<GsiFormat>,
    path: &Path,
) -> Result<Word> {
    let perr = |message: String| SurveyError::Parse {
        path: path.to_path_buf(),
        line,
        message,
    };
    let n = tok.chars().count();
    let fmt = match *format {
        Some(f) => f,
        None => {
            let f = match n {
                15 => GsiFormat::Gsi8,
                23 => GsiFormat::Gsi16,
                _ => {
                    return Err(perr(
                        format!("word '{tok}' (column {column}) has {n} characters: neither GSI-8 (15) nor GSI-16 (23)"),
                    ))
                }
            };
            *format = Some(f);
            f
        }
    };
    let b = tok.as_bytes();
    let wi_ok = b.len() >= 2 && b[0].is_ascii_digit() && b[1].is_ascii_digit();
    if !wi_ok || !tok.is_ascii() {
        return Err(perr(format!(
            "word '{tok}' (column {column}) does not start with a 2-digit word index"
        )));
    }
    let wi: u8 = tok[0..2].parse().unwrap_or(0);
    if n != fmt.word_len() {
        return Err(perr(format!(
            "word {wi:02} (column {column}): {n} characters, a {} word has {} (index, 4 information characters, sign, {} data)",
            fmt.name(),
            fmt.word_len(),
            fmt.data_len()
        )));
    }
    Ok(Word {
        wi,
        column,
        info: tok[2..6].to_string(),
        unit: b[5] as char,
        sign: b[6] as char,
        data: tok[7..].to_string(),
    })
}

/// Metres per count of a length unit code, if `code` is one: `0` 1 mm, `1` 1/1000 ft,
/// `6` 1/10 mm, `7` 1/10000 ft, `8` 1/100 mm.
pub fn length_scale(code: char) -> Option<f64> {
    const FT: f64 = 0.3048;
    match code {
        '0' => Some(1e-3),
        '1' => Some(1e-3 * FT),
        '6' => Some(1e-4),
        '7' => Some(1e-4 * FT),
        '8' => Some(1e-5),
        _ => None,
    }
}

/// The angle \[rad\] of `counts` in angle unit `code`: `2` 400 gon (last digit 0.00001
/// gon), `3` 360 degrees decimal (0.00001 deg), `4` 360 degrees sexagesimal ddd.mmsss
/// (last digit 0.1 arc second), `5` 6400 mil (0.0001 mil). `None` when `code` is not an
/// angle unit; `Err` when sexagesimal minutes or seconds are 60 or more.
pub fn angle_rad(code: char, counts: u64) -> Option<std::result::Result<f64, String>> {
    use std::f64::consts::PI;
    let c = counts as f64;
    match code {
        '2' => Some(Ok(c * 1e-5 * PI / 200.0)),
        '3' => Some(Ok(c * 1e-5 * PI / 180.0)),
        '4' => {
            let deg = counts / 100_000;
            let min = (counts / 1000) % 100;
            let tenth_sec = counts % 1000;
            if min >= 60 || tenth_sec >= 600 {
                return Some(Err(format!(
                    "sexagesimal angle {deg}.{min:02}{tenth_sec:03} has minutes or seconds of 60 or more"
                )));
            }
            let d = deg as f64 + min as f64 / 60.0 + tenth_sec as f64 / 36_000.0;
            Some(Ok(d * PI / 180.0))
        }
        '5' => Some(Ok(c * 1e-4 * 2.0 * PI / 6400.0)),
        _ => None,
    }
}

/// A word decoded: what this crate keeps of it.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// Word 11: point id (leading zeros removed; `0` for all zeros).
    PointId(String),
    /// Words 21, 22: an angle \[rad\].
    Angle(f64),
    /// Words 31-33, 81-88: a length \[m\] (signed).
    Length(f64),
    /// Words 41-49, 71-79: text kept as an attribute.
    Text(String),
    /// A numeric word whose data ends in dashes (`83..10+00000000000-----`): the
    /// instrument had no value (common after a smart-station conversion).
    Missing,
    /// Any other word: ignored (counted).
    Ignored,
}

/// Decodes one word; errors name the word and its column (the caller adds file and line).
pub fn decode_word(w: &Word) -> std::result::Result<Value, String> {
    let at = |m: String| format!("word {:02} (column {}): {m}", w.wi, w.column);
    let text = || {
        let t = w.data.trim_start_matches('0');
        if t.is_empty() {
            "0".to_string()
        } else {
            t.to_string()
        }
    };
    match w.wi {
        11 => {
            if !w.data.chars().all(|c| c.is_ascii_graphic()) {
                return Err(at(format!(
                    "point id '{}' has non-printable characters",
                    w.data
                )));
            }
            Ok(Value::PointId(text()))
        }
        41..=49 | 71..=79 => Ok(Value::Text(text())),
        21 | 22 | 31 | 32 | 33 | 81..=88 => {
            let sign = match w.sign {
                '+' => 1.0,
                '-' => -1.0,
                s => return Err(at(format!("sign '{s}' is not + or -"))),
            };
            if is_missing(&w.data) {
                return Ok(Value::Missing);
            }
            if !w.data.bytes().all(|b| b.is_ascii_digit()) {
                return Err(at(format!("data '{}' is not all digits", w.data)));
            }
            let counts: u64 = w
                .data
                .parse()
                .map_err(|_| at(format!("data '{}' is not a number", w.data)))?;
            if matches!(w.wi, 21 | 22) {
                match angle_rad(w.unit, counts) {
                    Some(Ok(a)) => Ok(Value::Angle(sign * a)),
                    Some(Err(m)) => Err(at(m)),
                    None => Err(at(format!(
                        "unit code '{}' is not an angle unit (2 gon, 3 decimal degrees, 4 sexagesimal degrees, 5 mil)",
                        w.unit
                    ))),
                }
            } else {
                match length_scale(w.unit) {
                    Some(s) => Ok(Value::Length(sign * counts as f64 * s)),
                    None => Err(at(format!(
                        "unit code '{}' is not a length unit (0, 1, 6, 7, 8)",
                        w.unit
                    ))),
                }
            }
        }
        _ => Ok(Value::Ignored),
    }
}

/// True when numeric data is digits followed by at least one dash (or dashes only): the
/// instrument's mark of a value it did not have.
fn is_missing(data: &str) -> bool {
    let digits = data.trim_end_matches('-');
    digits.len() < data.len() && digits.bytes().all(|b| b.is_ascii_digit())
}

/// One polar observation to write: point id, horizontal direction and zenith angle \[rad\],
/// slope distance \[m\] (0 for a direction only), reflector height \[m\].
#[derive(Debug, Clone, PartialEq)]
pub struct PolarShot {
    /// Point id (at most 8 characters in GSI-8).
    pub id: String,
    /// Horizontal direction, clockwise from the instrument's zero (north) \[rad\].
    pub hz_rad: f64,
    /// Zenith angle \[rad\] (face II: above pi).
    pub v_rad: f64,
    /// Slope distance \[m\].
    pub sd_m: f64,
    /// Reflector height \[m\].
    pub target_height_m: f64,
}

/// One set-up to write: station name, station coordinates E, N, H \[m\], instrument
/// height \[m\], and its shots.
#[derive(Debug, Clone, PartialEq)]
pub struct PolarSetup {
    /// Station name (word 11 of the station block).
    pub name: String,
    /// Station easting, northing, height \[m\] (words 84-86).
    pub enh_m: [f64; 3],
    /// Instrument height \[m\] (word 88).
    pub instrument_height_m: f64,
    /// The shots.
    pub shots: Vec<PolarShot>,
}

fn word(format: GsiFormat, wi: u8, info: &str, neg: bool, data: &str) -> String {
    let n = format.data_len();
    let sign = if neg { '-' } else { '+' };
    format!("{wi:02}{info}{sign}{data:0>n$}")
}

fn length_word(format: GsiFormat, wi: u8, v: f64) -> Result<String> {
    let counts = (v * 1e4).round();
    let max = 10f64.powi(format.data_len() as i32);
    if !counts.is_finite() || counts.abs() >= max {
        return Err(SurveyError::Parameter {
            name: "length",
            reason: format!("{v} m does not fit a {} word", format.name()),
        });
    }
    Ok(word(
        format,
        wi,
        "..06",
        counts < 0.0,
        &format!("{}", counts.abs() as u64),
    ))
}

/// Writes set-ups as GSI (one block per line, `*` before GSI-16 blocks) with the
/// instrument's rounding: angles in gon to 0.1 mgon (unit code 2), lengths to 0.1 mm
/// (unit code 6). Atomic.
pub fn write_polar(setups: &[PolarSetup], format: GsiFormat, path: &Path) -> Result<()> {
    use std::f64::consts::TAU;
    let star = if format == GsiFormat::Gsi16 { "*" } else { "" };
    let id_word = |block: usize, id: &str| -> Result<String> {
        if id.len() > format.data_len() || !id.chars().all(|c| c.is_ascii_alphanumeric()) {
            return Err(SurveyError::Parameter {
                name: "point id",
                reason: format!("'{id}' does not fit a {} word", format.name()),
            });
        }
        Ok(word(
            format,
            11,
            &format!("{:04}", block % 10_000),
            false,
            id,
        ))
    };
    let angle = |wi: u8, a: f64| {
        let gon = a.rem_euclid(TAU) * 200.0 / std::f64::consts::PI;
        // 0.1 mgon = 10 counts of 0.00001 gon.
        let counts = ((gon * 1e4).round() as u64 % 4_000_000) * 10;
        word(format, wi, "..12", false, &counts.to_string())
    };
    let mut lines = Vec::new();
    let mut block = 1usize;
    for s in setups {
        let mut l = format!("{star}{}", id_word(block, &s.name)?);
        for (k, v) in s.enh_m.iter().enumerate() {
            l.push(' ');
            l.push_str(&length_word(format, 84 + k as u8, *v)?);
        }
        l.push(' ');
        l.push_str(&length_word(format, 88, s.instrument_height_m)?);
        lines.push(l);
        block += 1;
        for p in &s.shots {
            let mut l = format!("{star}{}", id_word(block, &p.id)?);
            l.push(' ');
            l.push_str(&angle(21, p.hz_rad));
            l.push(' ');
            l.push_str(&angle(22, p.v_rad));
            l.push(' ');
            l.push_str(&length_word(format, 31, p.sd_m)?);
            l.push(' ');
            l.push_str(&length_word(format, 87, p.target_height_m)?);
            lines.push(l);
            block += 1;
        }
    }
    write_atomic(path, |w| {
        for l in &lines {
            writeln!(w, "{l}")?;
        }
        Ok(())
    })
    .map_err(SurveyError::io(path))
}

/// Splits a GSI point id into (station number, marker id, role): the id read as a
/// decimal number is `station * 100000 + marker * 10 + role` (last digit the role 0..4,
/// the four digits before it the marker id, any leading digits the station number).
pub fn decode_point_id(id: &str) -> std::result::Result<(u32, u32, Role), String> {
    let digits = id.trim_start_matches('0');
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
        return Err(format!(
            "point id '{id}' is not numeric (expected station*100000 + marker*10 + role)"
        ));
    }
    let n: u64 = if digits.is_empty() {
        0
    } else {
        digits
            .parse()
            .map_err(|_| format!("point id '{id}' is too large"))?
    };
    let role_code = (n % 10) as u32;
    let role = Role::from_code(role_code)
        .ok_or_else(|| format!("point id '{id}': role digit {role_code} is not 0..4"))?;
    let marker = ((n / 10) % 10_000) as u32;
    let station = u32::try_from(n / 100_000)
        .map_err(|_| format!("point id '{id}': station number too large"))?;
    Ok((station, marker, role))
}

/// Encodes (station number, marker id, role) as a GSI point id (see [`decode_point_id`]).
pub fn encode_point_id(station: u32, marker: u32, role: Role) -> Option<u64> {
    (marker < 10_000).then(|| station as u64 * 100_000 + marker as u64 * 10 + role.code() as u64)
}

/// Writes observations as GSI-16 with unit code 8 (1/100 mm), atomically. Station names
/// must be `S<number>` (or a plain number); stations are numbered in order otherwise.
pub fn write_gsi(survey: &Survey, path: &Path) -> Result<()> {
    let mut numbers = BTreeMap::new();
    for (k, s) in survey.stations.iter().enumerate() {
        let n = s
            .name
            .trim_start_matches('S')
            .parse::<u32>()
            .unwrap_or(k as u32 + 1);
        numbers.insert(s.name.clone(), n);
    }
    let mut lines = Vec::new();
    let mut block = 1u32;
    for s in &survey.stations {
        let n = numbers.get(&s.name).copied().unwrap_or(0);
        for p in &s.points {
            let id =
                encode_point_id(n, p.marker, p.role).ok_or_else(|| SurveyError::Parameter {
                    name: "marker",
                    reason: format!(
                        "marker id {} does not fit the 4-digit GSI convention",
                        p.marker
                    ),
                })?;
            let mut l = format!("*11{:04}+{:016}", block % 10_000, id);
            for (wi, v) in [
                (81, p.p_station.x),
                (82, p.p_station.y),
                (83, p.p_station.z),
            ] {
                let counts = (v * 1e5).round() as i64;
                let sign = if counts < 0 { '-' } else { '+' };
                l.push_str(&format!(" {wi}..18{sign}{:016}", counts.unsigned_abs()));
            }
            lines.push(l);
            block += 1;
        }
    }
    write_atomic(path, |w| {
        for l in &lines {
            writeln!(w, "{l}")?;
        }
        Ok(())
    })
    .map_err(SurveyError::io(path))
}
