//! Leica IDEX (the TPS1200 / System 1200 and LGO "IDEX" ASCII exchange export), the
//! coordinate part only: a `HEADER` block whose `UNITS` give `LINEAR METRE` or `FEET`
//! (else metres and a warning), then a `DATABASE` block with a
//! `POINTS(name, name, ...)` table whose rows (`value, value, ...;`) are read by the
//! column names the table itself lists: `PointID` (the point's name), `East`, `North`,
//! `Elevation` (an empty elevation is a point in plan only) and `Code`. Rows without
//! East or North (points measured without coordinates) are skipped and counted in a
//! warning. The `THEODOLITE` block (set-ups and raw observations) is **not read**: its
//! column layout is not published where footmark could check it, so a file that has one
//! gets a warning naming its lines, and its raw observations never reach a reduction.
//! See docs/survey.md ("Leica TPS1200 / System 1200 and TCR 705 ASCII").

use super::{number, Builder, FOOT_M};
use crate::error::Result;
use crate::points::PointFile;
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

/// Reads an IDEX file's coordinates; `path` names it in errors (file, line, column).
pub fn parse_idex(text: &str, path: &Path) -> Result<PointFile> {
    let mut b = Builder::new(path, "Leica IDEX");
    let mut length_m: Option<f64> = None;
    let mut block: Vec<String> = Vec::new();
    let mut columns: Option<Vec<String>> = None;
    let mut theodolite: Option<usize> = None;
    let mut skipped = 0usize;
    for (i, raw) in crate::gsi::split_lines(text).into_iter().enumerate() {
        let line = i + 1;
        let l = raw.trim();
        if l.is_empty() {
            continue;
        }
        let upper = l.to_ascii_uppercase();
        let words: Vec<&str> = upper.split_whitespace().collect();
        // Nothing inside the THEODOLITE block is read (see the module documentation).
        if theodolite.is_some() && words[..] != ["END", "THEODOLITE"] {
            continue;
        }
        if words.first() == Some(&"END") {
            let name = words.get(1).copied().unwrap_or("");
            if block.last().map(String::as_str) != Some(name) {
                return Err(b.err(
                    line,
                    format!(
                        "'{l}' closes no open block (open: {})",
                        block.last().map_or("none", String::as_str)
                    ),
                ));
            }
            block.pop();
            if name == "POINTS" {
                columns = None;
            }
            if name == "THEODOLITE" {
                let from = theodolite.take().unwrap_or(line);
                b.warn(format!("lines {from}-{line}: the THEODOLITE block (set-ups and raw observations) is not read; only the DATABASE coordinates are"));
            }
            continue;
        }
        let inside = |b: &[String], n: &str| b.iter().any(|x| x == n);
        if let Some(cols) = columns.as_ref() {
            let row = l.strip_suffix(';').unwrap_or(l);
            let v = values(row);
            let col = |name: &str| cols.iter().position(|c| c.eq_ignore_ascii_case(name));
            let get = |name: &str| col(name).and_then(|k| v.get(k)).map_or("", String::as_str);
            let coord = |b: &Builder, name: &str| -> Result<Option<f64>> {
                let t = get(name);
                if t.is_empty() {
                    return Ok(None);
                }
                number(t).map(Some).map_err(|m| {
                    b.err(
                        line,
                        format!(
                            "POINTS row, column {} ({name}): {m}",
                            col(name).map_or(0, |k| k + 1)
                        ),
                    )
                })
            };
            let lm = length_m.unwrap_or(1.0);
            let (e, n, z) = (
                coord(&b, "East")?,
                coord(&b, "North")?,
                coord(&b, "Elevation")?,
            );
            let (Some(e), Some(n)) = (e, n) else {
                skipped += 1;
                continue;
            };
            let id = get("PointID").to_string();
            let code = get("Code").to_string();
            b.coordinates(
                line,
                &id,
                [e * lm, n * lm, z.map_or(f64::NAN, |z| z * lm)],
                Some(&code),
            )?;
            continue;
        }
        match words.first().copied().unwrap_or("") {
            "LINEAR" if inside(&block, "UNITS") => {
                let u = words.get(1..).map(|w| w.join(" ")).unwrap_or_default();
                length_m = Some(match u.as_str() {
                    "METRE" | "METER" | "METRES" | "METERS" => 1.0,
                    "FEET" | "FOOT" => FOOT_M,
                    _ => {
                        return Err(b.err(line, format!("UNITS LINEAR: '{u}' is not METRE or FEET")))
                    }
                });
            }
            w if w.starts_with("POINTS") && inside(&block, "DATABASE") => {
                let Some(list) = l
                    .find('(')
                    .and_then(|a| l.rfind(')').filter(|z| *z > a).map(|z| &l[a + 1..z]))
                else {
                    return Err(b.err(
                        line,
                        "POINTS table without its column list 'POINTS(name, ...)'".to_string(),
                    ));
                };
                let cols: Vec<String> = values(list);
                for need in ["PointID", "East", "North"] {
                    if !cols.iter().any(|c| c.eq_ignore_ascii_case(need)) {
                        return Err(b.err(
                            line,
                            format!("POINTS table: no column {need} (columns: {list})"),
                        ));
                    }
                }
                if length_m.is_none() {
                    b.warn("no UNITS LINEAR in the HEADER: coordinates read as metres".to_string());
                    length_m = Some(1.0);
                }
                block.push("POINTS".to_string());
                columns = Some(cols);
            }
            "THEODOLITE" => {
                theodolite = Some(line);
                block.push("THEODOLITE".to_string());
            }
            w if words.len() == 1 && w.chars().all(|c| c.is_ascii_uppercase() || c == '_') => {
                block.push(w.to_string());
            }
            // Another table (THEMINFO(...), ANNOTATIONS(...)): its rows are not read.
            w if w.contains('(') && !w.starts_with('(') => {
                let name = &w[..w.find('(').unwrap_or(w.len())];
                if name.chars().all(|c| c.is_ascii_uppercase() || c == '_') {
                    block.push(name.to_string());
                }
            }
            _ => {}
        }
    }
    if let Some(open) = block.last() {
        return Err(b.err(
            crate::gsi::split_lines(text).len(),
            format!("the {open} block is not closed (END {open} missing)"),
        ));
    }
    if skipped > 0 {
        b.warn(format!(
            "{skipped} POINTS row(s) without East and North: skipped"
        ));
    }
    b.finish()
}
