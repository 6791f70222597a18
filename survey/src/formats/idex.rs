//! Leica IDEX (the TPS1200 / System 1200, TCR 705 and LGO "IDEX" ASCII exchange
//! export): nested blocks `NAME` ... `END NAME`, `KEY value` lines and tables
//! `NAME(column, column, ...)` whose rows are `value, value, ...;` (text in double
//! quotes). Read:
//! - `HEADER` / `UNITS`: `LINEAR METRE` or `FEET` (else metres and a warning), `ANGULAR
//!   DMS` (ddd.mmss), `GON` or `DEG` (else ddd.mmss and a warning);
//! - `DATABASE` / `POINTS(...)`, by the column names the table lists: `PointNo` (the
//!   record number that set-ups and observations refer to), `PointID` (the point's name),
//!   `East`, `North`, `Elevation`, `Code`;
//! - `THEODOLITE` / `INSTRUMENTS(... V_TYPE)` (only `ZENITH` vertical angles are read),
//!   each `SETUP` block (`STN_NO` the station's PointNo, `STN_ID` its name, `INST_HT`
//!   the instrument height) and the `SLOPE(...)` tables after it, by column name:
//!   `TgtNo`, `TgtID`, `Hz` (circle reading), `Vz` (zenith angle), `SDist` (slope
//!   distance; 0 or empty: a direction) and `RefHt` (reflector height).
//!
//! A set-up's station point in `POINTS` gives its coordinates (a known set-up; else the
//! station is the origin of its own frame) and is not a record. Every `SLOPE` row is a
//! record reduced as GSI's shots are. A `POINTS` row that a `SLOPE` row with a distance
//! measured is not a record of its own (the reduction replaces it); other rows with
//! East and North are records (in the frame of the set-up that observed them, if any).
//! See docs/survey.md ("Leica IDEX") for the sources and the assumptions.

use super::{number, AngleUnit, Builder, FOOT_M};
use crate::error::Result;
use crate::records::{PointFile, RawShot};
use std::path::Path;

/// True when the first line is `HEADER` (or `FORMAT IDEX`) and a `DATABASE` block
/// follows.
pub fn looks_like_idex(text: &str) -> bool {
    let lines = crate::gsi::split_lines(text);
    let mut it = lines.iter().map(|l| l.trim()).filter(|l| !l.is_empty());
    let first = it.next().unwrap_or("").to_ascii_uppercase();
    (first == "HEADER" || first.split_whitespace().eq(["FORMAT", "IDEX"]))
        && it.any(|l| l.eq_ignore_ascii_case("DATABASE"))
}

/// Splits a row at commas outside double quotes, trims each value and its quotes.
fn values(row: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut quoted = false;
    for c in row.chars() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cur).trim().to_string()),
            c => cur.push(c),
        }
    }
    out.push(cur.trim().to_string());
    out
}

/// True for a block or table name: ASCII upper-case letters, digits and `_`, starting
/// with a letter.
fn is_name(s: &str) -> bool {
    s.starts_with(|c: char| c.is_ascii_uppercase())
        && s.chars()
            .all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_')
}

/// A table `NAME(columns)` and its rows, with the blocks it was opened in.
struct Table {
    name: String,
    line: usize,
    columns: Vec<String>,
    rows: Vec<(usize, Vec<String>)>,
    /// Opened inside a `DATABASE` / `THEODOLITE` block.
    in_database: bool,
    in_theodolite: bool,
    /// The set-up (index into the SETUP blocks) opened last before the table.
    setup: Option<usize>,
}

impl Table {
    /// The 0-based position of column `name` (case-insensitive).
    fn col(&self, name: &str) -> Option<usize> {
        self.columns
            .iter()
            .position(|c| c.eq_ignore_ascii_case(name))
    }
}

/// One `SETUP` block: its line and its `KEY value` lines (key upper-case, value without
/// quotes, line).
struct SetupBlock {
    line: usize,
    fields: Vec<(String, String, usize)>,
}

impl SetupBlock {
    fn get(&self, key: &str) -> Option<(&str, usize)> {
        self.fields
            .iter()
            .find(|f| f.0 == key)
            .map(|f| (f.1.as_str(), f.2))
    }
}

/// What the first pass read: units, tables and set-ups.
struct Parsed {
    length_m: Option<f64>,
    angle: Option<AngleUnit>,
    tables: Vec<Table>,
    setups: Vec<SetupBlock>,
}

/// One `POINTS` row: line, PointNo, PointID, East, North, Elevation (unscaled), code.
struct PointRow {
    line: usize,
    no: Option<String>,
    id: String,
    enh: [Option<f64>; 3],
    code: String,
}

/// One `SLOPE` row, read: line, set-up, TgtNo, name, raw shot, own reflector height.
struct Shot {
    line: usize,
    setup: usize,
    no: Option<String>,
    id: String,
    raw: RawShot,
    height_m: Option<f64>,
}

/// The first pass: blocks, `KEY value` lines, tables and their rows.
fn parse_blocks(text: &str, b: &Builder) -> Result<Parsed> {
    let mut p = Parsed {
        length_m: None,
        angle: None,
        tables: Vec::new(),
        setups: Vec::new(),
    };
    // The open blocks: name and, for a table, its index in `p.tables`.
    let mut open: Vec<(String, Option<usize>)> = Vec::new();
    let lines = crate::gsi::split_lines(text);
    for (i, raw) in lines.iter().enumerate() {
        let line = i + 1;
        let l = raw.trim();
        if l.is_empty() {
            continue;
        }
        let body = l.strip_suffix(';').unwrap_or(l).trim_end();
        let mut words = body.split_whitespace();
        let first = words.next().unwrap_or("").to_ascii_uppercase();
        if first == "END" {
            let name = words.next().unwrap_or("").to_ascii_uppercase();
            match open.last() {
                Some((top, _)) if *top == name => {
                    open.pop();
                }
                top => {
                    return Err(b.err(
                        line,
                        format!(
                            "'{l}' closes no open block (open: {})",
                            top.map_or("none", |t| t.0.as_str())
                        ),
                    ))
                }
            }
            continue;
        }
        let inside = |n: &str| open.iter().any(|o| o.0 == n);
        // A table header NAME(columns).
        if let Some(a) = body.find('(') {
            let name = body[..a].trim();
            if is_name(name) && body.ends_with(')') {
                let columns = values(&body[a + 1..body.len() - 1]);
                p.tables.push(Table {
                    name: name.to_string(),
                    line,
                    columns,
                    rows: Vec::new(),
                    in_database: inside("DATABASE"),
                    in_theodolite: inside("THEODOLITE"),
                    setup: p.setups.len().checked_sub(1),
                });
                open.push((name.to_string(), Some(p.tables.len() - 1)));
                continue;
            }
        }
        if let Some((_, Some(t))) = open.last() {
            p.tables[*t].rows.push((line, values(body)));
            continue;
        }
        if is_name(body) {
            if body == "SETUP" {
                p.setups.push(SetupBlock {
                    line,
                    fields: Vec::new(),
                });
            }
            open.push((body.to_string(), None));
            continue;
        }
        // A KEY value line.
        let value = body[body.find(char::is_whitespace).unwrap_or(body.len())..]
            .trim()
            .trim_matches('"')
            .to_string();
        let top = open.last().map(|o| o.0.as_str());
        match (top, first.as_str()) {
            (Some("UNITS"), "LINEAR") => {
                let u = value.to_ascii_uppercase();
                p.length_m = Some(match u.as_str() {
                    "METRE" | "METER" | "METRES" | "METERS" => 1.0,
                    "FEET" | "FOOT" => FOOT_M,
                    _ => {
                        return Err(b.err(
                            line,
                            format!("UNITS LINEAR: '{value}' is not METRE or FEET"),
                        ))
                    }
                });
            }
            (Some("UNITS"), "ANGULAR") => {
                let u = value.to_ascii_uppercase();
                p.angle = Some(match u.as_str() {
                    "DMS" => AngleUnit::Dms,
                    "GON" | "GRAD" | "GRADS" => AngleUnit::Gon,
                    "DEG" | "DEGREES" | "DD" => AngleUnit::Degrees,
                    _ => {
                        return Err(b.err(
                            line,
                            format!("UNITS ANGULAR: '{value}' is not DMS, GON or DEG"),
                        ))
                    }
                });
            }
            (Some("SETUP"), key) => {
                if let Some(s) = p.setups.last_mut() {
                    s.fields.push((key.to_string(), value, line));
                }
            }
            _ => {}
        }
    }
    if let Some((name, _)) = open.last() {
        return Err(b.err(
            lines.len(),
            format!("the {name} block is not closed (END {name} missing)"),
        ));
    }
    Ok(p)
}

/// Reads an IDEX file's set-ups, raw observations and coordinates; `path` names it in
/// errors (file, line, then the table, column or key).
pub fn parse_idex(text: &str, path: &Path) -> Result<PointFile> {
    let mut b = Builder::new(path, "Leica IDEX");
    let p = parse_blocks(text, &b)?;
    let has_slope = p
        .tables
        .iter()
        .any(|t| t.name == "SLOPE" && t.in_theodolite);
    let has_points = p.tables.iter().any(|t| t.name == "POINTS" && t.in_database);
    let lm = match p.length_m {
        Some(l) => l,
        None => {
            if has_points || has_slope || !p.setups.is_empty() {
                b.warn(
                    "no UNITS LINEAR in the HEADER: coordinates and distances read as metres"
                        .to_string(),
                );
            }
            1.0
        }
    };
    let angle = match p.angle {
        Some(a) => a,
        None => {
            if has_slope {
                b.warn(
                    "no UNITS ANGULAR in the HEADER: angles read as degrees ddd.mmss (DMS)"
                        .to_string(),
                );
            }
            AngleUnit::Dms
        }
    };

    // Instruments: only zenith angles are read.
    for t in p.tables.iter().filter(|t| t.name == "INSTRUMENTS") {
        if let Some(k) = t.col("V_TYPE") {
            for (line, v) in &t.rows {
                let vt = v.get(k).map_or("", String::as_str);
                if !vt.is_empty() && !vt.eq_ignore_ascii_case("ZENITH") {
                    return Err(b.err(
                        *line,
                        format!(
                            "INSTRUMENTS row, column {} (V_TYPE): '{vt}': only ZENITH vertical angles are read",
                            k + 1
                        ),
                    ));
                }
            }
        }
    }

    // POINTS rows.
    let mut points: Vec<PointRow> = Vec::new();
    for t in p
        .tables
        .iter()
        .filter(|t| t.name == "POINTS" && t.in_database)
    {
        for need in ["PointID", "East", "North"] {
            if t.col(need).is_none() {
                return Err(b.err(
                    t.line,
                    format!(
                        "POINTS table: no column {need} (columns: {})",
                        t.columns.join(", ")
                    ),
                ));
            }
        }
        for (line, v) in &t.rows {
            let get = |name: &str| {
                t.col(name)
                    .and_then(|k| v.get(k))
                    .map_or("", String::as_str)
            };
            let coord = |name: &str| -> Result<Option<f64>> {
                let s = get(name);
                if s.is_empty() {
                    return Ok(None);
                }
                number(s).map(Some).map_err(|m| {
                    b.err(
                        *line,
                        format!(
                            "POINTS row, column {} ({name}): {m}",
                            t.col(name).map_or(0, |k| k + 1)
                        ),
                    )
                })
            };
            points.push(PointRow {
                line: *line,
                no: Some(get("PointNo").to_string()).filter(|s| !s.is_empty()),
                id: get("PointID").to_string(),
                enh: [coord("East")?, coord("North")?, coord("Elevation")?],
                code: get("Code").to_string(),
            });
        }
    }
    // The POINTS row a reference (record number, else name) points to.
    let find = |no: Option<&str>, id: &str| -> Option<usize> {
        match no.filter(|n| !n.is_empty()) {
            Some(n) => points.iter().position(|q| q.no.as_deref() == Some(n)),
            None => points.iter().position(|q| !id.is_empty() && q.id == id),
        }
    };

    // Set-ups, in file order.
    let mut station_rows: Vec<usize> = Vec::new();
    for s in &p.setups {
        let stn_no = s.get("STN_NO").map(|v| v.0);
        let stn_id = s.get("STN_ID").map_or("", |v| v.0);
        let row = find(stn_no, stn_id);
        let mut enh = None;
        if let Some(r) = row {
            station_rows.push(r);
            let q = &points[r];
            if let [Some(e), Some(n), z] = q.enh {
                let Some(z) = z else {
                    return Err(b.err(
                        q.line,
                        format!(
                            "POINTS row of station '{}': no Elevation (a set-up's station point needs it)",
                            q.id
                        ),
                    ));
                };
                enh = Some([e * lm, n * lm, z * lm]);
            }
        }
        let hi = match s.get("INST_HT") {
            Some((v, line)) if !v.is_empty() => {
                number(v).map_err(|m| b.err(line, format!("SETUP INST_HT: {m}")))? * lm
            }
            _ => 0.0,
        };
        let name = if stn_id.is_empty() {
            row.map_or(String::new(), |r| points[r].id.clone())
        } else {
            stn_id.to_string()
        };
        b.setup(&name, s.line, enh, hi)?;
    }

    // SLOPE rows.
    let mut shots: Vec<Shot> = Vec::new();
    for t in p
        .tables
        .iter()
        .filter(|t| t.name == "SLOPE" && t.in_theodolite)
    {
        for need in ["Hz", "Vz"] {
            if t.col(need).is_none() {
                return Err(b.err(
                    t.line,
                    format!(
                        "SLOPE table: no column {need} (columns: {})",
                        t.columns.join(", ")
                    ),
                ));
            }
        }
        if t.col("TgtID").is_none() && t.col("TgtNo").is_none() {
            return Err(b.err(
                t.line,
                format!(
                    "SLOPE table: no column TgtID or TgtNo (columns: {})",
                    t.columns.join(", ")
                ),
            ));
        }
        let Some(setup) = t.setup else {
            return Err(b.err(
                t.line,
                "SLOPE table before any SETUP block (its observations have no station)".to_string(),
            ));
        };
        for (line, v) in &t.rows {
            let get = |name: &str| {
                t.col(name)
                    .and_then(|k| v.get(k))
                    .map_or("", String::as_str)
            };
            let field = |name: &str| {
                format!(
                    "SLOPE row, column {} ({name})",
                    t.col(name).map_or(0, |k| k + 1)
                )
            };
            let ang = |name: &str| -> Result<f64> {
                let s = get(name);
                if s.is_empty() {
                    return Err(b.err(*line, format!("{}: missing", field(name))));
                }
                angle
                    .parse(s)
                    .map_err(|m| b.err(*line, format!("{}: {m}", field(name))))
            };
            let num = |name: &str| -> Result<Option<f64>> {
                let s = get(name);
                if s.is_empty() {
                    return Ok(None);
                }
                number(s)
                    .map(|x| Some(x * lm))
                    .map_err(|m| b.err(*line, format!("{}: {m}", field(name))))
            };
            let raw = RawShot {
                hz_rad: Some(ang("Hz")?),
                v_rad: Some(ang("Vz")?),
                sd_m: num("SDist")?,
                ..RawShot::default()
            };
            let no = Some(get("TgtNo").to_string()).filter(|s| !s.is_empty());
            let mut id = get("TgtID").to_string();
            if id.is_empty() {
                id = find(no.as_deref(), "")
                    .map(|r| points[r].id.clone())
                    .or_else(|| no.clone())
                    .unwrap_or_default();
            }
            shots.push(Shot {
                line: *line,
                setup,
                no,
                id,
                raw,
                height_m: num("RefHt")?,
            });
        }
    }

    // Records in file order: POINTS rows that are records, then every SLOPE row.
    enum Emit<'a> {
        Point(&'a PointRow, Option<usize>),
        Shot(&'a Shot, Option<usize>),
    }
    let mut emits: Vec<(usize, Emit)> = Vec::new();
    let mut skipped = 0usize;
    // The POINTS row of each SLOPE row (its TgtNo, else its name).
    let shot_rows: Vec<Option<usize>> = shots
        .iter()
        .map(|s| find(s.no.as_deref(), if s.no.is_some() { "" } else { &s.id }))
        .collect();
    for (r, q) in points.iter().enumerate() {
        if station_rows.contains(&r) {
            continue;
        }
        let observed = shots
            .iter()
            .zip(&shot_rows)
            .filter(|(_, row)| **row == Some(r))
            .map(|(s, _)| s);
        let mut setup = None;
        let mut measured = false;
        let mut referenced = false;
        for s in observed {
            referenced = true;
            setup = setup.or(Some(s.setup));
            measured |= s.raw.sd_m.is_some_and(|d| d != 0.0);
        }
        if measured {
            continue;
        }
        if q.enh[0].is_none() || q.enh[1].is_none() {
            if !referenced {
                skipped += 1;
            }
            continue;
        }
        emits.push((q.line, Emit::Point(q, setup)));
    }
    for (s, row) in shots.iter().zip(&shot_rows) {
        emits.push((s.line, Emit::Shot(s, *row)));
    }
    emits.sort_by_key(|e| e.0);
    for (line, e) in emits {
        match e {
            Emit::Point(q, setup) => {
                match setup {
                    Some(k) => b.use_setup(k),
                    None => b.clear_setup(),
                }
                let [e, n, z] = q.enh;
                b.coordinates(
                    line,
                    &q.id,
                    [
                        e.unwrap_or(f64::NAN) * lm,
                        n.unwrap_or(f64::NAN) * lm,
                        z.map_or(f64::NAN, |z| z * lm),
                    ],
                    Some(&q.code),
                )?;
            }
            Emit::Shot(s, row) => {
                b.use_setup(s.setup);
                let code = row.map(|r| points[r].code.as_str());
                b.shot(line, &s.id, s.raw, s.height_m, None, code)?;
            }
        }
    }
    if skipped > 0 {
        b.warn(format!(
            "{skipped} POINTS row(s) without East and North: skipped"
        ));
    }
    b.finish()
}
