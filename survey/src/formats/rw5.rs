//! Carlson SurvCE / SurvPC RW5 (the Tripod Data Systems raw data records): one record a
//! line, comma-separated, the record type first, then fields each named by a 1- or
//! 2-letter prefix (`OP1`, `N 5000.0`, `EL10.0`, `--note`). Read: `MO` mode (`UN`
//! distance unit 0 feet, 1 metre, 2 US survey feet; `AU` angle unit 0 degrees ddd.mmss,
//! 1 gon), `OC` occupy (`OP` station, `N `, `E `, `EL` coordinates), `LS` line of sight
//! (`HI` instrument height, `HR` rod height), `BK` backsight (`BS` backsight azimuth,
//! `BC` back circle), shots `SS`, `TR`, `BD`, `BR`, `FD`, `FR` (`OP` station, `FP`
//! point, `AR` angle right from the backsight or `AZ` azimuth, `ZE` zenith angle, `SD`
//! slope distance, `--` description) and `SP` store point (`PN`, `N `, `E `, `EL`).
//! The horizontal direction of a shot is the circle reading `BC + AR` (or
//! `BC + AZ - BS`), so that a station's shots share one frame as GSI's do. Other records
//! are counted; `--` comment lines are skipped.

use super::{number, AngleUnit, Builder, FOOT_M, US_SURVEY_FOOT_M};
use crate::error::Result;
use crate::records::{PointFile, RawShot};
use std::collections::BTreeMap;
use std::path::Path;

/// The record types this reader knows (used, or counted as not used).
const RECORDS: [&str; 16] = [
    "JB", "MO", "OC", "OP", "LS", "BK", "SS", "TR", "BD", "BR", "FD", "FR", "SP", "DT", "GPS", "EP",
];

/// Field prefixes, longest first where one is the start of another.
const PREFIXES: [&str; 20] = [
    "--", "OP", "BP", "BS", "BC", "FP", "AR", "AZ", "ZE", "SD", "HI", "HR", "PN", "EL", "UN", "AU",
    "AD", "N ", "E ", "NM",
];

/// True when the text's first record is an RW5 record (`JB,`, `MO,`, `OC,` ...).
pub fn looks_like_rw5(text: &str) -> bool {
    crate::gsi::split_lines(text)
        .into_iter()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with("--"))
        .and_then(|l| l.split_once(','))
        .is_some_and(|(t, _)| RECORDS.contains(&t))
}

/// One record's fields by prefix.
fn fields(rest: &str) -> BTreeMap<&'static str, String> {
    let mut out = BTreeMap::new();
    for f in rest.split(',') {
        let f = f.trim_start();
        if let Some(p) = PREFIXES.iter().find(|p| f.starts_with(**p)) {
            out.entry(*p)
                .or_insert_with(|| f[p.len()..].trim().to_string());
        }
    }
    out
}

/// Reads an RW5 file's text; `path` names it in errors (file, line, record and field).
pub fn parse_rw5(text: &str, path: &Path) -> Result<PointFile> {
    let mut b = Builder::new(path, "RW5");
    let mut angle = AngleUnit::Dms;
    let mut length_m = 1.0;
    let mut mode = false;
    // Backsight azimuth and back circle of the current set-up [rad].
    let (mut bs, mut bc) = (0.0, 0.0);
    for (i, raw) in crate::gsi::split_lines(text).into_iter().enumerate() {
        let line = i + 1;
        let l = raw.trim();
        if l.is_empty() || l.starts_with("--") {
            continue;
        }
        let (kind, rest) = l.split_once(',').unwrap_or((l, ""));
        let f = fields(rest);
        let num = |b: &Builder, key: &'static str| -> Result<Option<f64>> {
            f.get(key)
                .filter(|v| !v.is_empty())
                .map(|v| {
                    number(v).map_err(|m| {
                        b.err(line, format!("{kind} record, field {}: {m}", key.trim()))
                    })
                })
                .transpose()
        };
        let ang = |b: &Builder, key: &'static str| -> Result<Option<f64>> {
            f.get(key)
                .filter(|v| !v.is_empty())
                .map(|v| {
                    angle.parse(v).map_err(|m| {
                        b.err(line, format!("{kind} record, field {}: {m}", key.trim()))
                    })
                })
                .transpose()
        };
        match kind {
            "MO" => {
                mode = true;
                length_m = match f.get("UN").map(String::as_str) {
                    Some("0") => FOOT_M,
                    Some("1") | None => 1.0,
                    Some("2") => US_SURVEY_FOOT_M,
                    Some(u) => {
                        return Err(b.err(line, format!("MO record, field UN: '{u}' is not 0 (feet), 1 (metres) or 2 (US survey feet)")))
                    }
                };
                if !f.contains_key("UN") {
                    b.warn("MO record without UN: distances read as metres".to_string());
                }
                angle = match f.get("AU").map(String::as_str) {
                    Some("0") | None => AngleUnit::Dms,
                    Some("1") => AngleUnit::Gon,
                    Some(u) => {
                        return Err(b.err(
                            line,
                            format!("MO record, field AU: '{u}' is not 0 (degrees) or 1 (gon)"),
                        ))
                    }
                };
            }
            "OC" => {
                let name = f.get("OP").cloned().unwrap_or_default();
                let (n, e, z) = (num(&b, "N ")?, num(&b, "E ")?, num(&b, "EL")?);
                let enh = match (e, n) {
                    (Some(e), Some(n)) => {
                        Some([e * length_m, n * length_m, z.unwrap_or(0.0) * length_m])
                    }
                    _ => None,
                };
                b.setup(&name, line, enh, 0.0)?;
                (bs, bc) = (0.0, 0.0);
            }
            "LS" => {
                if let Some(hi) = num(&b, "HI")? {
                    b.instrument_height(line, hi * length_m)?;
                }
                if let Some(hr) = num(&b, "HR")? {
                    b.target_height(line, hr * length_m)?;
                }
            }
            "BK" => {
                bs = ang(&b, "BS")?.unwrap_or(0.0);
                bc = ang(&b, "BC")?.unwrap_or(0.0);
            }
            "SS" | "TR" | "BD" | "BR" | "FD" | "FR" => {
                if let (Some(op), Some(cur)) = (f.get("OP"), b.current_setup()) {
                    if !op.is_empty() && op != cur {
                        return Err(b.err(
                            line,
                            format!(
                                "{kind} record, field OP: '{op}' is not the occupied point '{cur}'"
                            ),
                        ));
                    }
                }
                let point = f.get("FP").cloned().unwrap_or_default();
                let hz = match (ang(&b, "AR")?, ang(&b, "AZ")?) {
                    (Some(ar), _) => bc + ar,
                    (None, Some(az)) => bc + az - bs,
                    (None, None) => {
                        return Err(b.err(
                            line,
                            format!("{kind} record: no horizontal angle (field AR or AZ)"),
                        ))
                    }
                };
                let raw = RawShot {
                    hz_rad: Some(hz),
                    v_rad: ang(&b, "ZE")?,
                    sd_m: num(&b, "SD")?.map(|d| d * length_m),
                    ..RawShot::default()
                };
                if raw.sd_m.is_some() && raw.v_rad.is_none() {
                    return Err(b.err(
                        line,
                        format!("{kind} record: a slope distance (SD) needs a zenith angle (ZE)"),
                    ));
                }
                let face = matches!(kind, "BR" | "FR").then_some(true);
                b.shot(
                    line,
                    &point,
                    raw,
                    None,
                    face,
                    f.get("--").map(String::as_str),
                )?;
            }
            "SP" => {
                let point = f.get("PN").cloned().unwrap_or_default();
                let (n, e, z) = (num(&b, "N ")?, num(&b, "E ")?, num(&b, "EL")?);
                let (Some(n), Some(e)) = (n, e) else {
                    return Err(b.err(line, "SP record: needs fields N and E".to_string()));
                };
                let z = z.unwrap_or(f64::NAN);
                let enh = [e * length_m, n * length_m, z * length_m];
                if z.is_nan() {
                    b.warn(format!(
                        "line {line}: SP record without EL: a point in plan only"
                    ));
                }
                b.coordinates(line, &point, enh, f.get("--").map(String::as_str))?;
            }
            other => b.unknown(other),
        }
    }
    if !mode {
        b.warn("no MO record: distances read as metres, angles as degrees ddd.mmss".to_string());
    }
    b.finish()
}
