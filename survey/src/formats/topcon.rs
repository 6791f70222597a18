//! Topcon GTS-7 / GTS-700 raw data text (as the GTS series, TopSURV and Topcon Link
//! write it): one record a line, the record name first (`STN`, `SS`, `HV` ...), then,
//! after white space, comma-separated fields. Read:
//! - `UNITS d,a`: distances `M` metres or `F` (international) feet, angles `D` degrees
//!   written ddd.mmss or `G` gon (only the first letter of each field counts);
//! - `STN point,instrument height[,code]` opens a set-up; an `XYZ easting,northing,
//!   elevation` right after it gives the station's coordinates (else the station is the
//!   origin of its own frame);
//! - `BKB point,backsight bearing,backsight angle`: checked, not used (the horizontal
//!   angles are circle readings, as GSI's word 21);
//! - headers `BS point[,target height]`, `FS` and `SS point,target height[,code[,string]]`
//!   each followed by one observation: `HV hz,v` (a direction), `SD hz,v,slope distance`
//!   or `HD hz,horizontal distance,vertical distance`; the vertical angle is a zenith
//!   angle; an `XYZ` after a header's observation gives that point's coordinates;
//! - `JOB`, `DATE`, `NAME`, `INST`, `SCALE`, `ATMOS`, `CTL`, `NOTE`, `MLM` and the
//!   `GTS-7...` version line are known and not used; `OFFSET`, `PTL_OFF` and `RES_OBS`
//!   are not applied, each with a warning naming its line; other records are counted as
//!   unknown.
//!
//! See docs/survey.md ("Topcon GTS-7 text") for the sources and the assumptions.

use super::{number, AngleUnit, Builder, FOOT_M};
use crate::error::Result;
use crate::records::{PointFile, RawShot};
use std::path::Path;

/// Records that are part of the format and carry nothing this reader uses.
const KNOWN_UNUSED: [&str; 9] = [
    "JOB", "DATE", "NAME", "INST", "SCALE", "ATMOS", "CTL", "NOTE", "MLM",
];

/// Splits a line into its record name (upper case) and its comma-separated fields.
fn split(l: &str) -> (String, Vec<&str>) {
    let end = l
        .find(|c: char| c.is_whitespace() || c == ',')
        .unwrap_or(l.len());
    let name = l[..end].to_ascii_uppercase();
    let rest = l[end..].trim_start();
    let rest = rest.strip_prefix(',').unwrap_or(rest).trim();
    let fields = if rest.is_empty() {
        Vec::new()
    } else {
        rest.split(',').map(str::trim).collect()
    };
    (name, fields)
}

/// True when the text's first record is a GTS-7 header record (`GTS-7...`, `JOB`,
/// `DATE`, `NAME`, `INST`, `UNITS` or `STN`, followed by white space) and the text has a
/// `STN` record.
pub fn looks_like_topcon(text: &str) -> bool {
    let lines = crate::gsi::split_lines(text);
    let mut records = lines.iter().map(|l| l.trim()).filter(|l| !l.is_empty());
    let Some(first) = records.next() else {
        return false;
    };
    let head = |l: &str| {
        let end = l.find(char::is_whitespace).unwrap_or(l.len());
        l[..end].to_ascii_uppercase()
    };
    let h = head(first);
    let header = h.starts_with("GTS-7")
        || (["JOB", "DATE", "NAME", "INST", "UNITS", "STN"].contains(&h.as_str())
            && first.len() > h.len());
    header
        && lines
            .iter()
            .any(|l| head(l.trim()) == "STN" && l.trim().len() > 3)
}

/// A station read but not yet opened (its `XYZ` may follow).
struct Station {
    name: String,
    line: usize,
    hi: f64,
}

/// An observation header: point, line, record name, target height, code.
struct Header {
    point: String,
    line: usize,
    kind: String,
    height_m: Option<f64>,
    code: String,
    observed: bool,
}

/// Reads a GTS-7 raw text; `path` names it in errors (file, line, record and field).
pub fn parse_topcon(text: &str, path: &Path) -> Result<PointFile> {
    let mut b = Builder::new(path, "Topcon GTS-7");
    let mut length_m = 1.0;
    let mut angle = AngleUnit::Dms;
    let mut units = false;
    let mut station: Option<Station> = None;
    let mut header: Option<Header> = None;
    let mut unobserved = 0usize;
    for (i, raw) in crate::gsi::split_lines(text).into_iter().enumerate() {
        let line = i + 1;
        let l = raw.trim();
        if l.is_empty() {
            continue;
        }
        let (kind, f) = split(l);
        let get = |k: usize| f.get(k).copied().unwrap_or("");
        let num = |b: &Builder, k: usize, what: &str| -> Result<Option<f64>> {
            let t = get(k);
            if t.is_empty() {
                return Ok(None);
            }
            number(t).map(Some).map_err(|m| {
                b.err(
                    line,
                    format!("{kind} record, field {} ({what}): {m}", k + 1),
                )
            })
        };
        let need = |b: &Builder, v: Option<f64>, k: usize, what: &str| -> Result<f64> {
            v.ok_or_else(|| {
                b.err(
                    line,
                    format!("{kind} record, field {} ({what}): missing", k + 1),
                )
            })
        };
        let ang = |b: &Builder, k: usize, what: &str| -> Result<f64> {
            let t = get(k);
            if t.is_empty() {
                return Err(b.err(
                    line,
                    format!("{kind} record, field {} ({what}): missing", k + 1),
                ));
            }
            angle.parse(t).map_err(|m| {
                b.err(
                    line,
                    format!("{kind} record, field {} ({what}): {m}", k + 1),
                )
            })
        };
        // A station waiting for its XYZ is opened by any other record.
        if kind != "XYZ" {
            if let Some(s) = station.take() {
                b.setup(&s.name, s.line, None, s.hi)?;
            }
        }
        if !units
            && matches!(
                kind.as_str(),
                "STN" | "BS" | "FS" | "SS" | "HV" | "SD" | "HD"
            )
        {
            units = true;
            b.warn(
                "no UNITS record before the first station or observation: distances read as metres, angles as degrees ddd.mmss"
                    .to_string(),
            );
        }
        match kind.as_str() {
            "UNITS" => {
                units = true;
                let d = get(0).to_ascii_uppercase();
                length_m = match d.chars().next() {
                    Some('M') => 1.0,
                    Some('F') => FOOT_M,
                    _ => {
                        return Err(b.err(
                            line,
                            format!("UNITS record, field 1 (distance unit): '{}' is not M (metres) or F (feet)", get(0)),
                        ))
                    }
                };
                let a = get(1).to_ascii_uppercase();
                angle = match a.chars().next() {
                    Some('D') => AngleUnit::Dms,
                    Some('G') => AngleUnit::Gon,
                    _ => {
                        return Err(b.err(
                            line,
                            format!("UNITS record, field 2 (angle unit): '{}' is not D (degrees) or G (gon)", get(1)),
                        ))
                    }
                };
            }
            "STN" => {
                if get(0).is_empty() {
                    return Err(b.err(
                        line,
                        "STN record, field 1 (station point): missing".to_string(),
                    ));
                }
                let hi = num(&b, 1, "instrument height")?.unwrap_or(0.0) * length_m;
                header = None;
                station = Some(Station {
                    name: get(0).to_string(),
                    line,
                    hi,
                });
            }
            "XYZ" => {
                let e = num(&b, 0, "easting")?;
                let n = num(&b, 1, "northing")?;
                let z = num(&b, 2, "elevation")?;
                let e = need(&b, e, 0, "easting")? * length_m;
                let n = need(&b, n, 1, "northing")? * length_m;
                let z = z.map_or(f64::NAN, |z| z * length_m);
                if let Some(s) = station.take() {
                    if z.is_nan() {
                        return Err(b.err(
                            line,
                            "XYZ record, field 3 (elevation): missing, a station needs it"
                                .to_string(),
                        ));
                    }
                    b.setup(&s.name, s.line, Some([e, n, z]), s.hi)?;
                } else if let Some(h) = header.as_ref().filter(|h| h.observed) {
                    let (p, c) = (h.point.clone(), h.code.clone());
                    b.coordinates(line, &p, [e, n, z], Some(&c))?;
                } else {
                    return Err(b.err(
                        line,
                        "XYZ record without a STN record or an observed point before it"
                            .to_string(),
                    ));
                }
            }
            "BKB" => {
                if b.setups() == 0 {
                    return Err(b.err(line, "BKB record before any STN record".to_string()));
                }
                for (k, what) in [(1, "backsight bearing"), (2, "backsight angle")] {
                    if !get(k).is_empty() {
                        ang(&b, k, what)?;
                    }
                }
            }
            "BS" | "FS" | "SS" => {
                if let Some(h) = header.take() {
                    if !h.observed {
                        unobserved += 1;
                    }
                }
                if get(0).is_empty() {
                    return Err(b.err(line, format!("{kind} record, field 1 (point): missing")));
                }
                let height_m = num(&b, 1, "target height")?.map(|h| h * length_m);
                header = Some(Header {
                    point: get(0).to_string(),
                    line,
                    kind: kind.clone(),
                    height_m,
                    code: get(2).to_string(),
                    observed: false,
                });
            }
            "HV" | "SD" | "HD" => {
                let Some(h) = header.as_mut() else {
                    return Err(b.err(
                        line,
                        format!("{kind} record without a BS, FS or SS record before it"),
                    ));
                };
                if h.observed {
                    return Err(b.err(
                        line,
                        format!(
                            "{kind} record: a second observation for the {} record of point '{}' at line {}",
                            h.kind, h.point, h.line
                        ),
                    ));
                }
                h.observed = true;
                let (point, height, code) = (h.point.clone(), h.height_m, h.code.clone());
                let hz = ang(&b, 0, "horizontal angle")?;
                let mut raw = RawShot {
                    hz_rad: Some(hz),
                    ..RawShot::default()
                };
                match kind.as_str() {
                    "HV" => raw.v_rad = Some(ang(&b, 1, "vertical angle")?),
                    "SD" => {
                        raw.v_rad = Some(ang(&b, 1, "vertical angle")?);
                        let sd = num(&b, 2, "slope distance")?;
                        raw.sd_m = Some(need(&b, sd, 2, "slope distance")? * length_m);
                    }
                    _ => {
                        let hd = num(&b, 1, "horizontal distance")?;
                        let vd = num(&b, 2, "vertical distance")?;
                        raw.hd_m = Some(need(&b, hd, 1, "horizontal distance")? * length_m);
                        raw.dh_m = Some(need(&b, vd, 2, "vertical distance")? * length_m);
                    }
                }
                if let Some(ht) = height {
                    b.target_height(line, ht)?;
                }
                b.shot(line, &point, raw, None, None, Some(&code))?;
            }
            "OFFSET" | "PTL_OFF" | "RES_OBS" => b.warn(format!(
                "line {line}: {kind} record not applied (the shot before it is reduced without it)"
            )),
            k if k.starts_with("GTS-7") || KNOWN_UNUSED.contains(&k) => {}
            other => b.unknown(other),
        }
    }
    if let Some(s) = station.take() {
        b.setup(&s.name, s.line, None, s.hi)?;
    }
    if let Some(h) = header.take() {
        if !h.observed {
            unobserved += 1;
        }
    }
    if unobserved > 0 {
        b.warn(format!(
            "{unobserved} BS/FS/SS record(s) without an HV, SD or HD observation after them: skipped"
        ));
    }
    if !units {
        b.warn("no UNITS record: distances read as metres, angles as degrees ddd.mmss".to_string());
    }
    b.finish()
}
