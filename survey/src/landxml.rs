//! LandXML as written by field software: named points (`<CgPoint name="..">N E H</CgPoint>`,
//! northing, easting, elevation \[m\]) and, where present, instrument set-ups
//! (`<InstrumentSetup id=".." stationName=".." instrumentHeight="..">` with an
//! `<InstrumentPoint pntRef=".."/>` and `<RawObservation>` elements whose
//! `<TargetPoint pntRef=".."/>` names the point measured from it). A point is assigned
//! to the first set-up that observed it; a set-up's own station point is not a record.
//! Only what is listed here is read; this is not a general XML parser.

use crate::error::{Result, SurveyError};
use crate::points::{check_coordinate, Kind, PointFile, RawShot, Record, Setup};
use std::collections::BTreeMap;
use std::path::Path;

/// One start tag: name, attributes, byte offset of `<`, offset after `>`, self-closing.
#[derive(Debug)]
struct Tag<'a> {
    name: &'a str,
    attrs: Vec<(&'a str, String)>,
    start: usize,
    end: usize,
    closing: bool,
    self_closing: bool,
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&")
}

/// All tags of the text, in order (comments, declarations and CDATA skipped).
fn tags(text: &str) -> Vec<Tag<'_>> {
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
    fn attr(&self, key: &str) -> Option<&str> {
        self.attrs
            .iter()
            .find(|(k, _)| *k == key)
            .map(|(_, v)| v.as_str())
    }
}

/// Line numbers of byte offsets, and parse errors at them.
struct Lines<'a> {
    newlines: Vec<usize>,
    path: &'a Path,
}

impl Lines<'_> {
    /// The 1-based line of byte offset `off`.
    fn line_of(&self, off: usize) -> usize {
        self.newlines.partition_point(|&k| k < off) + 1
    }

    fn perr(&self, off: usize, message: String) -> SurveyError {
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
    let mut points: Vec<PointRow> = Vec::new();
    let mut setups: Vec<SetupRow> = Vec::new();
    // Target point -> set-up index.
    let mut observed: BTreeMap<String, usize> = BTreeMap::new();
    let mut current_setup: Option<usize> = None;
    let mut current_obs_setup: Option<usize> = None;
    for (k, t) in tags.iter().enumerate() {
        match (t.name, t.closing) {
            ("CgPoint", false) if !t.self_closing => {
                points.push(cg_point(text, &tags, k, &lines)?);
            }
            ("InstrumentSetup", false) => {
                let id = t.attr("id").unwrap_or("").to_string();
                let name = t
                    .attr("stationName")
                    .map(str::to_string)
                    .unwrap_or_else(|| id.clone());
                let hi = instrument_height(t, &id, &lines)?;
                setups.push((id, name, None, hi, lines.line_of(t.start)));
                current_setup = (!t.self_closing).then_some(setups.len() - 1);
            }
            ("InstrumentSetup", true) => current_setup = None,
            ("InstrumentPoint", false) => {
                if let (Some(s), Some(r)) = (current_setup, t.attr("pntRef")) {
                    setups[s].2 = Some(r.to_string());
                    if setups[s].1.is_empty() {
                        setups[s].1 = r.to_string();
                    }
                }
            }
            ("RawObservation", false) => {
                current_obs_setup = t
                    .attr("setupID")
                    .and_then(|id| setups.iter().position(|s| s.0 == id))
                    .or(current_setup);
            }
            ("TargetPoint", false) => {
                if let (Some(s), Some(r)) = (current_obs_setup, t.attr("pntRef")) {
                    observed.entry(r.to_string()).or_insert(s);
                }
            }
            _ => {}
        }
    }
    point_file(path, &setups, points, &observed)
}

/// The `CgPoint` element at `tags[k]`: its name and its coordinates (northing easting
/// elevation in the file, returned as [E, N, H]).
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

/// An `InstrumentSetup`'s `instrumentHeight` \[m\] (0 when absent).
fn instrument_height(t: &Tag<'_>, id: &str, lines: &Lines<'_>) -> Result<f64> {
    match t.attr("instrumentHeight") {
        Some(h) => h
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| {
                lines.perr(
                    t.start,
                    format!("InstrumentSetup '{id}': instrumentHeight '{h}' is not a number"),
                )
            }),
        None => Ok(0.0),
    }
}

/// The point file of the set-ups and points read: station points become the set-ups'
/// coordinates, every other point a record (with the set-up that observed it).
fn point_file(
    path: &Path,
    setups: &[SetupRow],
    points: Vec<PointRow>,
    observed: &BTreeMap<String, usize>,
) -> Result<PointFile> {
    let mut pf = PointFile {
        path: path.to_path_buf(),
        format: "LandXML".to_string(),
        setups: Vec::new(),
        records: Vec::new(),
        ignored_words: BTreeMap::new(),
    };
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
    for (name, line, enh) in points {
        if station_points.contains(&&name) {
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
    if pf.records.is_empty() {
        return Err(SurveyError::Content {
            path: path.to_path_buf(),
            message: "no CgPoint with coordinates".to_string(),
        });
    }
    Ok(pf)
}
