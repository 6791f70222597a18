//! LandXML as written by field software: named points (`<CgPoint name="..">N E H</CgPoint>`,
//! northing, easting, elevation), the file's units (`<Units><Metric|Imperial
//! linearUnit=".." angularUnit=".."/>`) and, where present, instrument set-ups
//! (`<InstrumentSetup id=".." stationName=".." instrumentHeight="..">` with an
//! `<InstrumentPoint pntRef=".."/>`) and their raw observations (`<RawObservation
//! horizAngle zenithAngle slopeDistance | horizDistance vertDistance targetHeight
//! setupID>` with a `<TargetPoint pntRef=".."/>`). A raw observation with a distance is a
//! record reduced as GSI's shots are (face I/II, instrument and target heights); one
//! without a distance is a direction. A CgPoint is a record of its own unless a raw
//! observation with a distance measured it; it is assigned to the first set-up that
//! observed it; a set-up's own station point is not a record. Only what is listed here
//! is read; this is not a general XML parser.

use crate::error::{Result, SurveyError};
use crate::records::{check_coordinate, polar_kind, Kind, PointFile, RawShot, Record, Setup};
use crate::records::{AngleUnit, FOOT_M, US_SURVEY_FOOT_M};
use std::collections::BTreeMap;
use std::path::Path;

/// One start tag: name, attributes, byte offset of `<`, offset after `>`, self-closing.
#[derive(Debug)]
pub(crate) struct Tag<'a> {
    pub(crate) name: &'a str,
    attrs: Vec<(&'a str, String)>,
    pub(crate) start: usize,
    pub(crate) end: usize,
    pub(crate) closing: bool,
    pub(crate) self_closing: bool,
}

pub(crate) fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
}

/// All tags of the text, in order (comments, declarations and CDATA skipped).
pub(crate) fn tags(text: &str) -> Vec<Tag<'_>> {
    let mut out = Vec::new();
    let mut pos = 0;
    while let Some(off) = text[pos..].find('<') {
        let start = pos + off;
        let rest = &text[start..];
        if rest.starts_with("<!--") {
            pos = start + rest.find("-->").map_or(rest.len(), |e| e + 3);
            continue;
        }
        if rest.starts_with("<![CDATA[") {
            pos = start + rest.find("]]>").map_or(rest.len(), |e| e + 3);
            continue;
        }
        let Some(gt) = rest.find('>') else { break };
        let inner = &rest[1..gt];
        pos = start + gt + 1;
        if inner.starts_with('?') || inner.starts_with('!') {
            continue;
        }
        let closing = inner.starts_with('/');
        let inner = inner.trim_start_matches('/');
        let self_closing = inner.ends_with('/');
        let inner = inner.trim_end_matches('/');
        let name_end = inner
            .find(|c: char| c.is_whitespace())
            .unwrap_or(inner.len());
        let name = &inner[..name_end];
        let name = name.rsplit(':').next().unwrap_or(name);
        let mut attrs = Vec::new();
        let mut a = &inner[name_end..];
        while let Some(eq) = a.find('=') {
            let key = a[..eq].trim();
            let after = a[eq + 1..].trim_start();
            let Some(q) = after.chars().next().filter(|c| *c == '"' || *c == '\'') else {
                break;
            };
            let Some(close) = after[1..].find(q) else {
                break;
            };
            attrs.push((key, unescape(&after[1..1 + close])));
            a = &after[close + 2..];
        }
        out.push(Tag {
            name,
            attrs,
            start,
            end: pos,
            closing,
            self_closing,
        });
    }
    out
}

impl Tag<'_> {
    pub(crate) fn attr(&self, key: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, v)| v.as_str())
    }
}

/// Line numbers of byte offsets, and parse errors at them.
pub(crate) struct Lines<'a> {
    pub(crate) newlines: Vec<usize>,
    pub(crate) path: &'a Path,
}

impl Lines<'_> {
    /// The 1-based line of byte offset `off`.
    pub(crate) fn line_of(&self, off: usize) -> usize {
        self.newlines.partition_point(|&k| k < off) + 1
    }

    pub(crate) fn perr(&self, off: usize, message: String) -> SurveyError {
        SurveyError::Parse {
            path: self.path.to_path_buf(),
            line: self.line_of(off),
            message,
        }
    }
}

/// A point: (name, line, [E, N, H]).
type PointRow = (String, usize, [f64; 3]);
/// A set-up: (id, name, station point, instrument height, line).
type SetupRow = (String, String, Option<String>, f64, usize);

/// A raw observation read: line, set-up index, target point, raw values.
#[derive(Debug, Clone)]
struct ObsRow {
    line: usize,
    setup: Option<usize>,
    target: Option<String>,
    raw: RawShot,
}

/// The file's units: metres per linear unit, the angle unit.
#[derive(Debug, Clone, Copy)]
struct Units {
    length_m: f64,
    angle: AngleUnit,
}

/// The units of the file's `<Units>` element (`Metric` or `Imperial`, attributes
/// `linearUnit` and `angularUnit`); without one, metres and decimal degrees and a
/// warning.
fn units(tags: &[Tag<'_>], lines: &Lines<'_>, warnings: &mut Vec<String>) -> Result<Units> {
    let Some(t) = tags
        .iter()
        .find(|t| !t.closing && (t.name == "Metric" || t.name == "Imperial"))
    else {
        warnings.push(
            "no <Units> element: lengths read as metres, angles as decimal degrees".to_string(),
        );
        return Ok(Units {
            length_m: 1.0,
            angle: AngleUnit::Degrees,
        });
    };
    let imperial = t.name == "Imperial";
    let length_m = match t.attr("linearUnit") {
        None if imperial => FOOT_M,
        None => 1.0,
        Some(u) => match u {
            "millimeter" => 1e-3,
            "centimeter" => 1e-2,
            "meter" => 1.0,
            "kilometer" => 1e3,
            "foot" => FOOT_M,
            "USSurveyFoot" => US_SURVEY_FOOT_M,
            "inch" => 0.0254,
            _ => return Err(lines.perr(t.start, format!("{} linearUnit '{u}': not millimeter, centimeter, meter, kilometer, foot, USSurveyFoot or inch", t.name))),
        },
    };
    let angle = match t.attr("angularUnit") {
        None => {
            warnings.push(format!(
                "<{}> without angularUnit: angles read as decimal degrees",
                t.name
            ));
            AngleUnit::Degrees
        }
        Some(u) => match u {
            "radians" => AngleUnit::Radian,
            "grads" => AngleUnit::Gon,
            "decimal degrees" => AngleUnit::Degrees,
            "decimal dd.mm.ss" => AngleUnit::Dms,
            _ => {
                return Err(lines.perr(
                    t.start,
                    format!(
                    "{} angularUnit '{u}': not radians, grads, decimal degrees or decimal dd.mm.ss",
                    t.name
                ),
                ))
            }
        },
    };
    Ok(Units { length_m, angle })
}

/// The raw values of a `<RawObservation>` start tag, in the file's units.
fn raw_observation(t: &Tag<'_>, u: Units, lines: &Lines<'_>) -> Result<RawShot> {
    let get = |key: &str, angle: bool| -> Result<Option<f64>> {
        let Some(v) = t.attr(key) else {
            return Ok(None);
        };
        let x = if angle {
            u.angle.parse(v)
        } else {
            crate::records::number(v).map(|x| x * u.length_m)
        };
        x.map(Some)
            .map_err(|m| lines.perr(t.start, format!("RawObservation {key}: {m}")))
    };
    let raw = RawShot {
        hz_rad: get("horizAngle", true)?,
        v_rad: get("zenithAngle", true)?,
        sd_m: get("slopeDistance", false)?,
        hd_m: get("horizDistance", false)?,
        dh_m: get("vertDistance", false)?,
        target_height_m: get("targetHeight", false)?.unwrap_or(0.0),
    };
    for (what, v) in [
        ("slopeDistance", raw.sd_m),
        ("horizDistance", raw.hd_m),
        ("vertDistance", raw.dh_m),
        ("targetHeight", Some(raw.target_height_m)),
    ] {
        if let Some(x) = v {
            check_coordinate(what, x)
                .map_err(|m| lines.perr(t.start, format!("RawObservation {m}")))?;
        }
    }
    if raw.sd_m.is_some_and(|d| d != 0.0) && (raw.hz_rad.is_none() || raw.v_rad.is_none()) {
        return Err(lines.perr(
            t.start,
            "RawObservation: a slopeDistance needs a horizAngle and a zenithAngle".to_string(),
        ));
    }
    if raw.hd_m.is_some_and(|d| d != 0.0) && (raw.hz_rad.is_none() || raw.dh_m.is_none()) {
        return Err(lines.perr(
            t.start,
            "RawObservation: a horizDistance needs a horizAngle and a vertDistance".to_string(),
        ));
    }
    Ok(raw)
}

/// Parses LandXML text; `path` names the file in errors (which give the line).
pub fn parse_landxml(text: &str, path: &Path) -> Result<PointFile> {
    let lines = Lines {
        newlines: text
            .bytes()
            .enumerate()
            .filter(|(_, b)| *b == b'\n')
            .map(|(k, _)| k)
            .collect(),
        path,
    };
    if !text.contains("LandXML") {
        return Err(SurveyError::Content {
            path: path.to_path_buf(),
            message: "starts with '<' but has no LandXML element: not a survey file (GSI, LandXML or CSV)".to_string(),
        });
    }
    let tags = tags(text);
    let mut warnings = Vec::new();
    let u = units(&tags, &lines, &mut warnings)?;
    let mut points: Vec<PointRow> = Vec::new();
    let mut setups: Vec<SetupRow> = Vec::new();
    let mut obs: Vec<ObsRow> = Vec::new();
    // Target point -> set-up index.
    let mut observed: BTreeMap<String, usize> = BTreeMap::new();
    let mut current_setup: Option<usize> = None;
    let mut group_setup: Option<usize> = None;
    let mut open_obs: Option<ObsRow> = None;
    for (k, t) in tags.iter().enumerate() {
        match (t.name, t.closing) {
            ("CgPoint", false) if !t.self_closing => {
                let mut p = cg_point(text, &tags, k, &lines)?;
                p.2.iter_mut().for_each(|x| *x *= u.length_m);
                points.push(p);
            }
            ("InstrumentSetup", false) => {
                let id = t.attr("id").unwrap_or("").to_string();
                let name = t
                    .attr("stationName")
                    .map(str::to_string)
                    .unwrap_or_else(|| id.clone());
                let hi = instrument_height(t, &id, &lines)? * u.length_m;
                setups.push((id, name, None, hi, lines.line_of(t.start)));
                current_setup = (!t.self_closing).then_some(setups.len() - 1);
            }
            ("InstrumentSetup", true) => current_setup = None,
            ("ObservationGroup", false) => {
                group_setup = t
                    .attr("setupID")
                    .and_then(|id| setups.iter().position(|s| s.0 == id));
            }
            ("ObservationGroup", true) => group_setup = None,
            ("InstrumentPoint", false) => {
                if let (Some(s), Some(r)) = (current_setup, t.attr("pntRef")) {
                    setups[s].2 = Some(r.to_string());
                    if setups[s].1.is_empty() {
                        setups[s].1 = r.to_string();
                    }
                }
            }
            ("RawObservation", false) => {
                let setup = match t.attr("setupID") {
                    Some(id) => Some(setups.iter().position(|s| s.0 == id).ok_or_else(|| {
                        lines.perr(
                            t.start,
                            format!("RawObservation setupID '{id}': no InstrumentSetup with that id before it"),
                        )
                    })?),
                    None => group_setup.or(current_setup),
                };
                let row = ObsRow {
                    line: lines.line_of(t.start),
                    setup,
                    target: None,
                    raw: raw_observation(t, u, &lines)?,
                };
                if t.self_closing {
                    obs.push(row);
                } else {
                    open_obs = Some(row);
                }
            }
            ("RawObservation", true) => {
                if let Some(o) = open_obs.take() {
                    obs.push(o);
                }
            }
            ("TargetPoint", false) => {
                if let Some(o) = &mut open_obs {
                    if let Some(r) = t.attr("pntRef") {
                        o.target = Some(r.to_string());
                        if let Some(s) = o.setup {
                            observed.entry(r.to_string()).or_insert(s);
                        }
                    }
                }
            }
            _ => {}
        }
    }
    let mut pf = point_file(path, &setups, points, &observed, &obs)?;
    pf.warnings = warnings;
    Ok(pf)
}

/// The `CgPoint` element at `tags[k]`: its name and its coordinates (northing easting
/// elevation in the file, returned as [E, N, H] in the file's unit).
fn cg_point(text: &str, tags: &[Tag<'_>], k: usize, lines: &Lines<'_>) -> Result<PointRow> {
    let t = &tags[k];
    let name = t
        .attr("name")
        .or_else(|| t.attr("oID"))
        .map(str::to_string)
        .ok_or_else(|| lines.perr(t.start, "CgPoint without a name".to_string()))?;
    let close = tags[k + 1..]
        .iter()
        .find(|c| c.name == "CgPoint" && c.closing)
        .ok_or_else(|| lines.perr(t.start, format!("CgPoint '{name}' is not closed")))?;
    let body = &text[t.end..close.start];
    let v: Vec<&str> = body.split_whitespace().collect();
    let nums: std::result::Result<Vec<f64>, _> = v.iter().map(|s| s.parse::<f64>()).collect();
    let nums = match nums {
        Ok(n) if n.len() == 3 => n,
        _ => {
            return Err(lines.perr(
                t.start,
                format!(
                    "CgPoint '{name}': '{}' is not three numbers (northing easting elevation)",
                    body.trim()
                ),
            ))
        }
    };
    for (what, x) in ["northing", "easting", "elevation"].iter().zip(&nums) {
        check_coordinate(what, *x)
            .map_err(|m| lines.perr(t.start, format!("CgPoint '{name}': {m}")))?;
    }
    Ok((
        unescape(&name),
        lines.line_of(t.start),
        [nums[1], nums[0], nums[2]],
    ))
}

/// An `InstrumentSetup`'s `instrumentHeight` in the file's unit (0 when absent).
fn instrument_height(t: &Tag<'_>, id: &str, lines: &Lines<'_>) -> Result<f64> {
    match t.attr("instrumentHeight") {
        Some(h) => h
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite() && x.abs() <= 1e3)
            .ok_or_else(|| {
                lines.perr(
                    t.start,
                    format!("InstrumentSetup '{id}': instrumentHeight '{h}' is not a number"),
                )
            }),
        None => Ok(0.0),
    }
}

/// The point file of the set-ups, points and raw observations read: station points become
/// the set-ups' coordinates; every raw observation a record (reduced, or a direction);
/// every other point a record (with the set-up that observed it), in file order.
fn point_file(
    path: &Path,
    setups: &[SetupRow],
    points: Vec<PointRow>,
    observed: &BTreeMap<String, usize>,
    obs: &[ObsRow],
) -> Result<PointFile> {
    let mut pf = PointFile::new(path, "LandXML");
    for (k, (_, name, station_point, hi, line)) in setups.iter().enumerate() {
        let known = station_point
            .as_ref()
            .and_then(|p| points.iter().find(|q| &q.0 == p));
        pf.setups.push(Setup {
            name: if name.is_empty() {
                format!("S{}", k + 1)
            } else {
                name.clone()
            },
            line: *line,
            enh_m: known.map_or([0.0; 3], |q| q.2),
            known: known.is_some(),
            instrument_height_m: *hi,
        });
    }
    let station_points: Vec<&String> = setups.iter().filter_map(|s| s.2.as_ref()).collect();
    let mut measured: Vec<String> = Vec::new();
    for o in obs {
        let r = &o.raw;
        if r.hz_rad.is_none() && r.v_rad.is_none() && r.sd_m.is_none() && r.hd_m.is_none() {
            // No measurement: only links its target to the set-up.
            continue;
        }
        let Some(target) = &o.target else {
            return Err(SurveyError::Parse {
                path: path.to_path_buf(),
                line: o.line,
                message: "RawObservation without a TargetPoint pntRef".to_string(),
            });
        };
        let (kind, enh, reduced) =
            polar_kind(o.setup.map(|k| &pf.setups[k]), &o.raw).map_err(|m| SurveyError::Parse {
                path: path.to_path_buf(),
                line: o.line,
                message: format!("RawObservation of '{target}': {m}"),
            })?;
        if kind == Kind::Point {
            measured.push(target.clone());
        }
        let face = o.raw.v_rad.map(|v| {
            if v.rem_euclid(std::f64::consts::TAU) > std::f64::consts::PI {
                2
            } else {
                1
            }
        });
        pf.records.push(Record {
            line: o.line,
            column: 1,
            id: unescape(target),
            kind,
            setup: o.setup,
            raw: o.raw,
            enh_m: enh,
            reduced,
            face,
            attributes: Vec::new(),
        });
    }
    for (name, line, enh) in points {
        if station_points.contains(&&name) || measured.contains(&name) {
            continue;
        }
        pf.records.push(Record {
            line,
            column: 1,
            setup: observed.get(&name).copied(),
            id: name,
            kind: Kind::Point,
            raw: RawShot::default(),
            enh_m: Some(enh),
            reduced: false,
            face: None,
            attributes: Vec::new(),
        });
    }
    pf.records.sort_by_key(|r| r.line);
    if !pf.records.iter().any(|r| r.kind == Kind::Point) {
        return Err(SurveyError::Content {
            path: path.to_path_buf(),
            message: "no CgPoint with coordinates and no RawObservation with a distance"
                .to_string(),
        });
    }
    Ok(pf)
}
