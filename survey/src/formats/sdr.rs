//! Sokkia SDR33 and SDR2x: fixed-width records, one per line, each starting with a
//! 2-digit record type and a 2-character derivation code. Read: `00` header (angle unit
//! at column 41: 1 degrees, 2 gon, 4 mil; distance unit at 42: 1 metre, 2 feet;
//! coordinate order at 45: 1 NEZ, 2 ENZ), `01` instrument (vertical-angle zero at 51:
//! 1 zenith, 2 horizon), `02` station (point, northing, easting, elevation, instrument
//! height), `03` target height, `08` coordinates (point, northing, easting, elevation),
//! `09` observation (from station, to point, slope distance, vertical angle, horizontal
//! angle; derivation `F1` face I, `F2` face II). SDR33 has 16-character fields (point
//! names 16), SDR2x 10-character numbers and 4-character point names; the header's
//! version (`SDR2...`) tells which. Other records are counted. Column layout:
//! docs/survey.md.

use super::{field, number, AngleUnit, Builder, FOOT_M};
use crate::error::Result;
use crate::records::{PointFile, RawShot};
use std::path::Path;

/// True when a header line names an SDR2x download (version `SDR2...` at columns 5-20).
pub fn is_sdr2x(header: &str) -> bool {
    field(header, 4..20).starts_with("SDR2")
}

/// Field widths of one of the two layouts.
#[derive(Debug, Clone, Copy)]
struct Layout {
    id: usize,
    num: usize,
}

impl Layout {
    /// Byte ranges of `n` fields after the 4-character record head: the names first
    /// (`ids` of them), then numbers.
    fn ranges(&self, ids: usize, n: usize) -> Vec<std::ops::Range<usize>> {
        let mut at = 4;
        (0..n)
            .map(|k| {
                let w = if k < ids { self.id } else { self.num };
                let r = at..at + w;
                at += w;
                r
            })
            .collect()
    }
}

/// Units and conventions from the header and instrument records.
struct Units {
    angle: AngleUnit,
    length_m: f64,
    enz: bool,
    horizon_zero: bool,
}

/// Reads an SDR33 or SDR2x file's text; `path` names it in errors (file, line, field).
pub fn parse_sdr(text: &str, path: &Path) -> Result<PointFile> {
    let lines = crate::gsi::split_lines(text);
    let head = lines
        .iter()
        .map(|l| l.trim_end())
        .find(|l| !l.trim().is_empty());
    let sdr2x = head.is_some_and(|h| h.starts_with("00NM") && is_sdr2x(h));
    let layout = if sdr2x {
        Layout { id: 4, num: 10 }
    } else {
        Layout { id: 16, num: 16 }
    };
    let mut b = Builder::new(path, if sdr2x { "SDR2x" } else { "SDR33" });
    let mut units = Units {
        angle: AngleUnit::Degrees,
        length_m: 1.0,
        enz: false,
        horizon_zero: false,
    };
    let mut header = false;
    for (i, raw) in lines.iter().enumerate() {
        let line = i + 1;
        let l = raw.trim_end();
        if l.trim().is_empty() {
            continue;
        }
        let kind = l.get(0..2).unwrap_or(l);
        let deriv = l.get(2..4).unwrap_or("");
        let num = |b: &Builder, k: usize, n: usize, ids: usize, what: &str| -> Result<f64> {
            let r = layout.ranges(ids, n)[k].clone();
            number(field(l, r.clone())).map_err(|m| {
                b.err(
                    line,
                    format!(
                        "{kind}{deriv} record, {what} (columns {}-{}): {m}",
                        r.start + 1,
                        r.end
                    ),
                )
            })
        };
        let name =
            |k: usize, n: usize, ids: usize| field(l, layout.ranges(ids, n)[k].clone()).to_string();
        match kind {
            "00" => {
                header = true;
                units = header_units(&b, l, line)?;
            }
            "01" => {
                units.horizon_zero = match field(l, 50..51) {
                    "2" => true,
                    "1" | "" => false,
                    c => {
                        return Err(b.err(
                            line,
                            format!("01 record, vertical-angle zero (column 51): '{c}' is not 1 (zenith) or 2 (horizon)"),
                        ))
                    }
                };
            }
            "02" => {
                let s = name(0, 5, 1);
                let (a, c) = (num(&b, 1, 5, 1, "northing")?, num(&b, 2, 5, 1, "easting")?);
                let z = num(&b, 3, 5, 1, "elevation")?;
                let hi = num(&b, 4, 5, 1, "instrument height")?;
                let (n, e) = if units.enz { (c, a) } else { (a, c) };
                let f = units.length_m;
                b.setup(&s, line, Some([e * f, n * f, z * f]), hi * f)?;
            }
            "03" => {
                let ht = num(&b, 0, 1, 0, "target height")?;
                b.target_height(line, ht * units.length_m)?;
            }
            "08" => {
                let p = name(0, 4, 1);
                let (a, c) = (num(&b, 1, 4, 1, "northing")?, num(&b, 2, 4, 1, "easting")?);
                let z = num(&b, 3, 4, 1, "elevation")?;
                let (n, e) = if units.enz { (c, a) } else { (a, c) };
                let f = units.length_m;
                b.coordinates(line, &p, [e * f, n * f, z * f], None)?;
            }
            "09" => observation(&mut b, l, line, &layout, &units)?,
            _ => b.unknown(kind),
        }
    }
    if !header {
        b.warn("no 00 header record: angles read as decimal degrees, distances as metres, coordinates as N E Z".to_string());
    }
    b.finish()
}

/// The header's units (columns 41, 42, 45).
fn header_units(b: &Builder, l: &str, line: usize) -> Result<Units> {
    let angle = match field(l, 40..41) {
        "1" => AngleUnit::Degrees,
        "2" => AngleUnit::Gon,
        "4" => AngleUnit::Mil,
        c => {
            return Err(b.err(
                line,
                format!(
                "00 header, angle unit (column 41): '{c}' is not 1 (degrees), 2 (gon) or 4 (mil)"
            ),
            ))
        }
    };
    let length_m = match field(l, 41..42) {
        "1" => 1.0,
        "2" => FOOT_M,
        c => {
            return Err(b.err(
                line,
                format!(
                    "00 header, distance unit (column 42): '{c}' is not 1 (metres) or 2 (feet)"
                ),
            ))
        }
    };
    let enz = match field(l, 44..45) {
        "1" | "" => false,
        "2" => true,
        c => {
            return Err(b.err(
                line,
                format!("00 header, coordinate order (column 45): '{c}' is not 1 (NEZ) or 2 (ENZ)"),
            ))
        }
    };
    Ok(Units {
        angle,
        length_m,
        enz,
        horizon_zero: false,
    })
}

/// A `09` observation record: from station, to point, slope distance, vertical angle,
/// horizontal angle.
fn observation(b: &mut Builder, l: &str, line: usize, layout: &Layout, u: &Units) -> Result<()> {
    let r = layout.ranges(2, 5);
    let deriv = l.get(2..4).unwrap_or("");
    let from = field(l, r[0].clone());
    let to = field(l, r[1].clone());
    if let Some(cur) = b.current_setup() {
        if !from.is_empty() && from != cur {
            return Err(b.err(
                line,
                format!("09{deriv} record, from station (columns {}-{}): '{from}' is not the current station '{cur}'", r[0].start + 1, r[0].end),
            ));
        }
    }
    let angle = |b: &Builder, k: usize, what: &str| -> Result<f64> {
        u.angle.parse(field(l, r[k].clone())).map_err(|m| {
            b.err(
                line,
                format!(
                    "09{deriv} record, {what} (columns {}-{}): {m}",
                    r[k].start + 1,
                    r[k].end
                ),
            )
        })
    };
    let sd_text = field(l, r[2].clone());
    let sd = if sd_text.is_empty() {
        None
    } else {
        Some(
            number(sd_text).map_err(|m| {
                b.err(
                    line,
                    format!(
                        "09{deriv} record, slope distance (columns {}-{}): {m}",
                        r[2].start + 1,
                        r[2].end
                    ),
                )
            })? * u.length_m,
        )
    };
    let va = angle(b, 3, "vertical angle")?;
    let hz = angle(b, 4, "horizontal angle")?;
    let v = if u.horizon_zero {
        std::f64::consts::FRAC_PI_2 - va
    } else {
        va
    };
    let face = match deriv {
        "F1" => Some(false),
        "F2" => Some(true),
        _ => None,
    };
    let raw = RawShot {
        hz_rad: Some(hz),
        v_rad: Some(v),
        sd_m: sd,
        ..RawShot::default()
    };
    b.shot(line, to, raw, None, face, None)
}
