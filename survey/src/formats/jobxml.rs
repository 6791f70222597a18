//! Trimble JobXML (`<JOBFile>`): the raw observations of its `<FieldBook>`. Read:
//! `<StationRecord ID>` (a set-up: `StationName`, `TheodoliteHeight`), `<TargetRecord
//! ID>` (`TargetHeight`), and `<PointRecord>` (`Name`, `Code`, `Deleted`, `StationID`,
//! `TargetID`; `<Circle>` with `HorizontalCircle`, `VerticalCircle` (zenith),
//! `EDMDistance` (slope) and `Face` (`Face1`/`Face2`) is a shot from the station it
//! names, reduced as GSI's shots are; otherwise `<Grid>` with `North`, `East`,
//! `Elevation` gives its coordinates). A station whose name is also a point with grid
//! coordinates is set up on that known point. JobXML's field book stores angles in
//! decimal degrees and lengths in metres whatever the display units, so no unit is
//! assumed. Deleted records are skipped; other records are counted.

use super::{number, AngleUnit, Builder};
use crate::error::Result;
use crate::landxml::{tags, unescape, Lines, Tag};
use crate::records::{PointFile, RawShot};
use std::collections::BTreeMap;
use std::path::Path;

/// True when the XML text has a `<JOBFile` element.
pub fn looks_like_jobxml(text: &str) -> bool {
    text.contains("<JOBFile")
}

/// One element: its start tag's index and the index of its closing tag.
struct Element<'t, 'a> {
    tags: &'t [Tag<'a>],
    text: &'a str,
    open: usize,
    close: usize,
}

impl Element<'_, '_> {
    /// The text of the first child element `name`, trimmed and unescaped.
    fn child(&self, name: &str) -> Option<String> {
        let k = (self.open + 1..self.close).find(|&k| {
            let t = &self.tags[k];
            t.name == name && !t.closing
        })?;
        let t = &self.tags[k];
        if t.self_closing {
            return Some(String::new());
        }
        let end = self.tags.get(k + 1).map_or(self.text.len(), |n| n.start);
        Some(unescape(self.text.get(t.end..end).unwrap_or("").trim()))
    }

    /// True when the element has a child element `name`.
    fn has(&self, name: &str) -> bool {
        (self.open + 1..self.close).any(|k| self.tags[k].name == name && !self.tags[k].closing)
    }
}

/// Reads a JobXML file's text; `path` names it in errors (file, line, element).
pub fn parse_jobxml(text: &str, path: &Path) -> Result<PointFile> {
    let lines = Lines {
        newlines: text
            .bytes()
            .enumerate()
            .filter(|(_, b)| *b == b'\n')
            .map(|(k, _)| k)
            .collect(),
        path,
    };
    let tags = tags(text);
    let mut b = Builder::new(path, "JobXML");
    let records: Vec<Element<'_, '_>> = tags
        .iter()
        .enumerate()
        .filter(|(_, t)| !t.closing && !t.self_closing && t.name.ends_with("Record"))
        .filter_map(|(k, t)| {
            let close = (k + 1..tags.len()).find(|&j| tags[j].closing && tags[j].name == t.name)?;
            Some(Element {
                tags: &tags,
                text,
                open: k,
                close,
            })
        })
        .collect();
    // Grid coordinates of points without a circle reading, by name (station points).
    let mut grid: BTreeMap<String, [f64; 3]> = BTreeMap::new();
    for r in records
        .iter()
        .filter(|r| tags[r.open].name == "PointRecord")
    {
        if r.has("Circle") || r.child("Deleted").as_deref() == Some("true") {
            continue;
        }
        if let (Some(name), Some(p)) = (r.child("Name"), grid_of(r, &lines)?) {
            grid.entry(name).or_insert(p);
        }
    }
    let mut stations: BTreeMap<String, usize> = BTreeMap::new();
    let station_names: Vec<String> = records
        .iter()
        .filter(|r| tags[r.open].name == "StationRecord")
        .filter_map(|r| r.child("StationName"))
        .collect();
    let mut targets: BTreeMap<String, f64> = BTreeMap::new();
    for r in &records {
        let t = &tags[r.open];
        let line = lines.line_of(t.start);
        let id = t.attr("ID").unwrap_or("").to_string();
        let num = |b: &Builder, e: &Element<'_, '_>, name: &str| -> Result<Option<f64>> {
            match e.child(name).filter(|v| !v.is_empty()) {
                Some(v) => number(&v)
                    .map(Some)
                    .map_err(|m| b.err(line, format!("{} {name}: {m}", t.name))),
                None => Ok(None),
            }
        };
        if r.child("Deleted").as_deref() == Some("true") {
            continue;
        }
        match t.name {
            "StationRecord" => {
                let name = r.child("StationName").unwrap_or_default();
                let hi = num(&b, r, "TheodoliteHeight")?.unwrap_or(0.0);
                b.setup(&name, line, grid.get(&name).copied(), hi)?;
                stations.insert(id, b.setups() - 1);
            }
            "TargetRecord" => {
                targets.insert(id, num(&b, r, "TargetHeight")?.unwrap_or(0.0));
            }
            "PointRecord" => {
                point_record(&mut b, r, line, &stations, &targets, &station_names, &lines)?
            }
            other => b.unknown(other),
        }
    }
    b.finish()
}

/// The `<Grid>` coordinates (E, N, H \[m\]) of a record, if it has them; a missing
/// elevation is NaN.
fn grid_of(r: &Element<'_, '_>, lines: &Lines<'_>) -> Result<Option<[f64; 3]>> {
    if !r.has("Grid") {
        return Ok(None);
    }
    let t = &r.tags[r.open];
    let get = |name: &str| -> Result<Option<f64>> {
        match r.child(name).filter(|v| !v.is_empty()) {
            Some(v) => number(&v)
                .map(Some)
                .map_err(|m| lines.perr(t.start, format!("PointRecord Grid {name}: {m}"))),
            None => Ok(None),
        }
    };
    match (get("East")?, get("North")?, get("Elevation")?) {
        (Some(e), Some(n), z) => Ok(Some([e, n, z.unwrap_or(f64::NAN)])),
        _ => Ok(None),
    }
}

/// A `<PointRecord>`: a shot (with `<Circle>`) from the station it names, or a point
/// given by grid coordinates.
fn point_record(
    b: &mut Builder,
    r: &Element<'_, '_>,
    line: usize,
    stations: &BTreeMap<String, usize>,
    targets: &BTreeMap<String, f64>,
    station_names: &[String],
    lines: &Lines<'_>,
) -> Result<()> {
    let name = r.child("Name").unwrap_or_default();
    let code = r.child("Code");
    if r.has("Circle") {
        let sid = r.child("StationID").unwrap_or_default();
        let Some(&k) = stations.get(&sid) else {
            return Err(b.err(
                line,
                format!("PointRecord '{name}' StationID: '{sid}' names no StationRecord before it"),
            ));
        };
        b.use_setup(k);
        let ht = match r.child("TargetID") {
            Some(tid) => Some(*targets.get(&tid).ok_or_else(|| {
                b.err(
                    line,
                    format!(
                        "PointRecord '{name}' TargetID: '{tid}' names no TargetRecord before it"
                    ),
                )
            })?),
            None => None,
        };
        let angle = |b: &Builder, what: &str| -> Result<Option<f64>> {
            match r.child(what).filter(|v| !v.is_empty()) {
                Some(v) => AngleUnit::Degrees
                    .parse(&v)
                    .map(Some)
                    .map_err(|m| b.err(line, format!("PointRecord '{name}' {what}: {m}"))),
                None => Ok(None),
            }
        };
        let hz = angle(b, "HorizontalCircle")?;
        let v = angle(b, "VerticalCircle")?;
        let sd = match r.child("EDMDistance").filter(|v| !v.is_empty()) {
            Some(v) => Some(
                number(&v)
                    .map_err(|m| b.err(line, format!("PointRecord '{name}' EDMDistance: {m}")))?,
            ),
            None => None,
        };
        if hz.is_none() {
            return Err(b.err(
                line,
                format!("PointRecord '{name}' Circle: no HorizontalCircle"),
            ));
        }
        if sd.is_some() && v.is_none() {
            return Err(b.err(
                line,
                format!("PointRecord '{name}' Circle: an EDMDistance needs a VerticalCircle"),
            ));
        }
        let face = match r.child("Face").as_deref() {
            Some("Face2") => Some(true),
            Some("Face1") => Some(false),
            _ => None,
        };
        let raw = RawShot {
            hz_rad: hz,
            v_rad: v,
            sd_m: sd,
            ..RawShot::default()
        };
        return b.shot(
            line,
            &name,
            raw,
            Some(ht.unwrap_or(0.0)),
            face,
            code.as_deref(),
        );
    }
    if station_names.contains(&name) {
        // The station's own point: its coordinates are the set-up's.
        return Ok(());
    }
    match grid_of(r, lines)? {
        Some(p) => b.coordinates(line, &name, p, code.as_deref()),
        None => {
            b.unknown("PointRecord without Circle or Grid");
            Ok(())
        }
    }
}
