//! Nikon RAW v2.00: one record a line, comma-separated, the record type first. Read:
//! `CO` comments (the first names the format; a comment naming units gives them:
//! distances `Metres`/`Meters`, `Feet`, `US Feet`; angles `DDDMMSS`/`DMS`, `Degrees`,
//! `Gons`/`Grads`, `Mils`), `ST` station (station point, name, backsight point, name,
//! instrument height, backsight azimuth, backsight circle), observations `SS`
//! (sideshot), `BS` (backsight), `F1`, `F2` (face-I/II shots), all
//! `TYPE,point,target height,slope distance,horizontal angle,vertical angle[,time,code]`,
//! and `SO` (stake-out), `CP` (control point) with a second point name after the point
//! (`TYPE,point,(id),target height,...`); the vertical angle is a zenith angle; `F2` is
//! face II. Coordinates `UP`, `MP`, `CC`, `RE`
//! (`TYPE,point,(id),northing,easting,elevation[,code]`). Other records are counted.

use super::{number, AngleUnit, Builder, FOOT_M, US_SURVEY_FOOT_M};
use crate::error::Result;
use crate::records::{PointFile, RawShot};
use std::path::Path;

/// True when one of the first comment lines names the Nikon RAW format.
pub fn looks_like_nikon(text: &str) -> bool {
    crate::gsi::split_lines(text)
        .into_iter()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .take(5)
        .any(|l| {
            l.get(0..3).is_some_and(|h| h.eq_ignore_ascii_case("CO,"))
                && l.to_ascii_lowercase().contains("nikon raw data format")
        })
}

/// Units named by a comment line, if it names any: (length \[m\], angle unit).
fn comment_units(l: &str) -> (Option<f64>, Option<AngleUnit>) {
    let t = l.to_ascii_lowercase();
    if !t.contains("unit") {
        return (None, None);
    }
    let words: Vec<&str> = t
        .split(|c: char| !c.is_ascii_alphanumeric())
        .filter(|w| !w.is_empty())
        .collect();
    let has = |w: &str| words.contains(&w);
    let length = if (has("us") || has("usft")) && (has("feet") || has("ft") || has("usft")) {
        Some(US_SURVEY_FOOT_M)
    } else if has("feet") || has("ft") || has("foot") {
        Some(FOOT_M)
    } else if has("metres") || has("meters") || has("metre") || has("meter") || has("m") {
        Some(1.0)
    } else {
        None
    };
    let angle = if has("dddmmss") || has("dms") {
        Some(AngleUnit::Dms)
    } else if has("gons") || has("gon") || has("grads") || has("grad") {
        Some(AngleUnit::Gon)
    } else if has("mils") || has("mil") {
        Some(AngleUnit::Mil)
    } else if has("degrees") || has("deg") || has("ddd") {
        Some(AngleUnit::Degrees)
    } else {
        None
    };
    (length, angle)
}

/// Reads a Nikon RAW v2.00 file's text; `path` names it in errors (file, line, field).
pub fn parse_nikon(text: &str, path: &Path) -> Result<PointFile> {
    let mut b = Builder::new(path, "Nikon RAW");
    let mut length: Option<f64> = None;
    let mut angle: Option<AngleUnit> = None;
    let mut warned = false;
    for (i, raw) in crate::gsi::split_lines(text).into_iter().enumerate() {
        let line = i + 1;
        let l = raw.trim();
        if l.is_empty() {
            continue;
        }
        let f: Vec<&str> = l.split(',').map(str::trim).collect();
        let kind = f[0].to_ascii_uppercase();
        let get = |k: usize| f.get(k).copied().unwrap_or("");
        if kind != "CO" && !warned {
            warned = true;
            if length.is_none() {
                b.warn("no comment names the distance unit: distances read as metres".to_string());
            }
            if angle.is_none() {
                b.warn(
                    "no comment names the angle unit: angles read as degrees ddd.mmss".to_string(),
                );
            }
        }
        let lm = length.unwrap_or(1.0);
        let au = angle.unwrap_or(AngleUnit::Dms);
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
        let ang = |b: &Builder, k: usize, what: &str| -> Result<Option<f64>> {
            let t = get(k);
            if t.is_empty() {
                return Ok(None);
            }
            au.parse(t).map(Some).map_err(|m| {
                b.err(
                    line,
                    format!("{kind} record, field {} ({what}): {m}", k + 1),
                )
            })
        };
        match kind.as_str() {
            "CO" => {
                let (lu, an) = comment_units(l);
                length = lu.or(length);
                angle = an.or(angle);
            }
            "ST" => {
                let hi = num(&b, 5, "instrument height")?.unwrap_or(0.0);
                b.setup(get(1), line, None, hi * lm)?;
            }
            "SS" | "SO" | "BS" | "CP" | "F1" | "F2" => {
                // SO and CP have a second point name before the target height.
                let o = usize::from(matches!(kind.as_str(), "SO" | "CP"));
                let ht = num(&b, 2 + o, "target height")?.map(|h| h * lm);
                let sd = num(&b, 3 + o, "slope distance")?.map(|d| d * lm);
                let hz = ang(&b, 4 + o, "horizontal angle")?;
                let v = ang(&b, 5 + o, "vertical angle")?;
                if hz.is_none() {
                    return Err(b.err(
                        line,
                        format!("{kind} record, field {} (horizontal angle): missing", 5 + o),
                    ));
                }
                if sd.is_some() && v.is_none() {
                    return Err(b.err(line, format!("{kind} record, field {} (vertical angle): missing, a slope distance needs it", 6 + o)));
                }
                if let Some(h) = ht {
                    b.target_height(line, h)?;
                }
                let raw = RawShot {
                    hz_rad: hz,
                    v_rad: v,
                    sd_m: sd,
                    ..RawShot::default()
                };
                let face = match kind.as_str() {
                    "F1" => Some(false),
                    "F2" => Some(true),
                    _ => None,
                };
                let code = get(7 + o);
                b.shot(line, get(1), raw, None, face, Some(code))?;
            }
            "UP" | "MP" | "CC" | "RE" => {
                let (Some(n), Some(e)) = (num(&b, 3, "northing")?, num(&b, 4, "easting")?) else {
                    return Err(b.err(
                        line,
                        format!(
                            "{kind} record: needs a northing (field 4) and an easting (field 5)"
                        ),
                    ));
                };
                let z = num(&b, 5, "elevation")?.unwrap_or(f64::NAN);
                b.coordinates(line, get(1), [e * lm, n * lm, z * lm], Some(get(6)))?;
            }
            other => b.unknown(other),
        }
    }
    b.finish()
}
