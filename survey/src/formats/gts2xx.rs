//! Topcon GTS-210 / 220 / 230 (GTS-2xx) raw data, as the instruments send it: one
//! stream of records (line breaks carry no meaning), each starting with `_'` (a
//! station) or `_+` (a target):
//! - station `_'NAME_(CODE_)HI`: station point, code, instrument height \[m\];
//! - target `_+ID_ ?+DDDDDDDDmZZZZZZZ+HHHHHHHu+DDDDDDDDt..._*CODE_,HT`: after `?`, the
//!   slope distance (sign, 8 digits, mm, then `m`), the zenith angle (7 digits), the
//!   horizontal circle reading (sign, 7 digits) and the angle unit letter `u` — `d`:
//!   both angles written dddmmss (degrees, minutes, seconds), `g`: both in 1e-4 gon —
//!   then the horizontal distance (`t`, not used: it is reduced from the slope distance),
//!   fields not used, the code after `_*` and the reflector height \[m\] after the last
//!   comma.
//!
//! Target records of another kind (`<` angles only, `W` with coordinates, coordinate
//! records) are counted as unknown records and named in a warning. The stations carry
//! no coordinates: each set-up is the origin of its own frame. See docs/survey.md
//! ("Topcon GTS-2xx") for the sources and the assumptions.

use super::{number, parse_dms, Builder};
use crate::error::Result;
use crate::records::{PointFile, RawShot};
use std::f64::consts::PI;
use std::path::Path;

/// True when the text (after leading white space) starts with a GTS-2xx station or
/// target record (`_'` or `_+`) and holds a slope-distance target record (`_ ?+`).
pub fn looks_like_gts2xx(text: &str) -> bool {
    let t = text.trim_start();
    (t.starts_with("_'") || t.starts_with("_+")) && t.contains("_ ?+")
}

/// Reads a GTS-2xx stream; `path` names it in errors (file, line, column of the
/// record, then the point and the field).
pub fn parse_gts2xx(text: &str, path: &Path) -> Result<PointFile> {
    let mut b = Builder::new(path, "Topcon GTS-2xx");
    // The stream without line ends, and where each line starts in it.
    let lines = crate::gsi::split_lines(text);
    let mut stream = String::new();
    let mut starts: Vec<usize> = Vec::new();
    for (i, l) in lines.iter().enumerate() {
        if let Some(c) = l.find(|c: char| c.is_control() && c != '\t') {
            return Err(b.err(
                i + 1,
                format!(
                    "column {}: control character {:?}: serial framing (STX/ETX records with checksums) is not read; save the download as plain text",
                    c + 1,
                    l[c..].chars().next().unwrap_or(' ')
                ),
            ));
        }
        starts.push(stream.len());
        stream.push_str(l);
    }
    // The line and column of a position in the stream.
    let place = |pos: usize| -> (usize, usize) {
        let k = starts.partition_point(|s| *s <= pos).max(1) - 1;
        (k + 1, pos - starts.get(k).copied().unwrap_or(0) + 1)
    };
    let mut heads: Vec<usize> = stream
        .match_indices("_'")
        .chain(stream.match_indices("_+"))
        .map(|(i, _)| i)
        .collect();
    heads.sort_unstable();
    if heads.first() != Some(&0) {
        return Err(b.err(
            1,
            "column 1: the data does not start with a station (_') or target (_+) record"
                .to_string(),
        ));
    }
    let mut unread = 0usize;
    for (k, &at) in heads.iter().enumerate() {
        let end = heads.get(k + 1).copied().unwrap_or(stream.len());
        let rec = &stream[at..end];
        let body = &rec[2..];
        let (line, col) = place(at);
        let here = |m: String| format!("column {col}: {m}");
        if rec.starts_with("_'") {
            let Some((name, rest)) = body.split_once('_') else {
                return Err(b.err(
                    line,
                    here("station record: no '_' after the station name".to_string()),
                ));
            };
            let (Some(rest), Some(close)) = (rest.strip_prefix('('), rest.find(')')) else {
                return Err(b.err(
                    line,
                    here(format!(
                        "station record '{name}': no '(code)' after the station name"
                    )),
                ));
            };
            let hi_text = rest[close..].trim();
            let hi = if hi_text.is_empty() {
                0.0
            } else {
                number(hi_text).map_err(|m| {
                    b.err(
                        line,
                        here(format!("station record '{name}', instrument height: {m}")),
                    )
                })?
            };
            b.setup(name.trim(), line, None, hi)?;
            continue;
        }
        let Some((id, rest)) = body.split_once('_') else {
            return Err(b.err(
                line,
                here("target record: no '_' after the point name".to_string()),
            ));
        };
        let id = id.trim();
        let rest = rest.trim_start();
        let Some(obs) = rest.strip_prefix('?') else {
            let kind = rest.chars().next().unwrap_or(' ');
            b.unknown(&format!("target '{kind}'"));
            unread += 1;
            continue;
        };
        if b.setups() == 0 {
            return Err(b.err(
                line,
                here(format!(
                    "target record '{id}' before any station record (_')"
                )),
            ));
        }
        let field = |what: &str, m: &str| here(format!("target record '{id}', {what}: {m}"));
        let digits = |from: usize, n: usize, what: &str| -> Result<u64> {
            let s = obs.get(from..from + n).unwrap_or("");
            if s.len() != n || !s.bytes().all(|c| c.is_ascii_digit()) {
                return Err(b.err(line, field(what, &format!("'{s}' is not {n} digits"))));
            }
            Ok(s.parse().unwrap_or(0))
        };
        let letter = |at: usize| obs.get(at..at + 1).unwrap_or("");
        // +DDDDDDDDm: the slope distance in mm.
        if !matches!(letter(0), "+" | "-") {
            return Err(b.err(
                line,
                field("slope distance", &format!("'{}' is not a sign", letter(0))),
            ));
        }
        let sd_mm = digits(1, 8, "slope distance")?;
        if letter(9) != "m" {
            return Err(b.err(
                line,
                field(
                    "slope distance",
                    &format!("unit '{}' is not m (metres)", letter(9)),
                ),
            ));
        }
        let zen = digits(10, 7, "zenith angle")?;
        if !matches!(letter(17), "+" | "-") {
            return Err(b.err(
                line,
                field(
                    "horizontal angle",
                    &format!("'{}' is not a sign", letter(17)),
                ),
            ));
        }
        let hz = digits(18, 7, "horizontal angle")?;
        let angle = |v: u64, what: &str| -> Result<f64> {
            match letter(25) {
                "g" => Ok(v as f64 * 1e-4 * PI / 200.0),
                "d" => {
                    let s = format!("{}.{:04}", v / 10_000, v % 10_000);
                    parse_dms(&s).map_err(|m| b.err(line, field(what, &m)))
                }
                u => Err(b.err(
                    line,
                    field(
                        "angle unit",
                        &format!("'{u}' is not d (dddmmss) or g (gon)"),
                    ),
                )),
            }
        };
        let raw = RawShot {
            hz_rad: Some(angle(hz, "horizontal angle")?),
            v_rad: Some(angle(zen, "zenith angle")?),
            sd_m: Some(sd_mm as f64 * 1e-3),
            ..RawShot::default()
        };
        // _*CODE_,HT: the code and the reflector height.
        let tail = obs.get(26..).unwrap_or("");
        let (code, ht) = match (tail.find("_*"), tail.rfind(',')) {
            (Some(c), Some(h)) if h > c => (
                tail[c + 2..h].trim_end_matches('_').trim(),
                tail[h + 1..].trim(),
            ),
            _ => {
                return Err(b.err(
                    line,
                    field(
                        "code and reflector height",
                        "missing (expected '_*code_,height' at the end of the record)",
                    ),
                ))
            }
        };
        if !ht.is_empty() {
            let h = number(ht).map_err(|m| b.err(line, field("reflector height", &m)))?;
            b.target_height(line, h)?;
        }
        b.shot(line, id, raw, None, None, Some(code))?;
    }
    if unread > 0 {
        b.warn(format!(
            "{unread} target record(s) without a slope distance record ('<' angles only, 'W' with coordinates, coordinate records) not read"
        ));
    }
    b.finish()
}
