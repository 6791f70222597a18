//! What a survey file says, point by point (`footmark points`, format `footmark-points`):
//! id, station, reduced coordinates, raw observations, marker and role by the naming
//! scheme, words ignored, and the repeats and problems `footmark survey` will meet.
//!
//! Coordinates are easting, northing, height \[m\] in the file's frame; angles \[rad\].

use crate::error::{Result, SurveyError};
use crate::points::{
    assemble, station_name, AssembleOptions, Kind, NameScheme, PointFile, RawShot, Record, Repeat,
    Setup,
};
use footmark_core::atomic::write_atomic;
use serde::Serialize;
use std::path::Path;

/// A word of a record kept as text.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Attribute {
    /// GSI word index.
    pub word: u8,
    /// Its text.
    pub text: String,
}

/// One record of the file with the marker and role the naming scheme gives it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointRow {
    /// 1-based line.
    pub line: usize,
    /// Point id.
    pub id: String,
    /// Point, direction or empty.
    pub kind: Kind,
    /// Station name (by the scheme, else the set-up's).
    pub station: Option<String>,
    /// Marker id (by the scheme).
    pub marker: Option<u32>,
    /// Role (by the scheme).
    pub role: Option<String>,
    /// Easting, northing, height \[m\].
    pub enh_m: Option<[f64; 3]>,
    /// True when reduced from polar observations.
    pub reduced: bool,
    /// Telescope face (1 or 2).
    pub face: Option<u8>,
    /// Raw observations.
    pub raw: RawShot,
    /// Words kept as text.
    pub attributes: Vec<Attribute>,
}

/// A point that no naming scheme matched.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UnmatchedRecord {
    /// 1-based line.
    pub line: usize,
    /// Point id.
    pub id: String,
    /// Why the scheme does not match it (none for a CSV row without a station).
    pub reason: Option<String>,
}

/// How often a word index was ignored.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct IgnoredWord {
    /// GSI word index.
    pub word: u8,
    /// Occurrences.
    pub count: usize,
}

/// How often a record type was not used.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UnknownRecord {
    /// Record type as written.
    pub record: String,
    /// Occurrences.
    pub count: usize,
}

/// `footmark points --json` (format `footmark-points`, version `1`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointReport {
    /// `footmark-points`.
    pub format: String,
    /// `1`.
    pub version: u32,
    /// The survey file.
    pub file: String,
    /// Its format: `GSI-8`, `GSI-16`, `LandXML`, `CSV`, `SDR33`, `SDR2x`, `RW5`,
    /// `Nikon RAW` or `JobXML`.
    pub file_format: String,
    /// Set-ups in file order.
    pub stations: Vec<Setup>,
    /// Point records.
    pub points: usize,
    /// Direction-only records.
    pub directions: usize,
    /// Every record.
    pub records: Vec<PointRow>,
    /// Points no naming scheme matched.
    pub unmatched: Vec<UnmatchedRecord>,
    /// Points measured more than once at a station.
    pub repeated_points: Vec<Repeat>,
    /// Words ignored, with their counts.
    pub ignored_words: Vec<IgnoredWord>,
    /// Words whose value was missing (dashes), with their counts.
    pub missing_words: Vec<IgnoredWord>,
    /// Record types the reader does not use, with their counts (record-based formats).
    pub unknown_records: Vec<UnknownRecord>,
    /// What the reader assumed (units the file does not state).
    pub warnings: Vec<String>,
    /// Why `footmark survey` would refuse the file, if it would.
    pub survey_problem: Option<String>,
    /// The CSV written, if any.
    pub out: Option<String>,
}

/// Station, marker and role of a record, where the scheme matches (CSV: `marker.role`).
fn resolve(pf: &PointFile, r: &Record, scheme: &NameScheme) -> Option<(String, u32, String)> {
    if pf.format == "CSV" {
        let (m, role) = r.id.split_once('.')?;
        return Some((
            r.setup.map(|k| pf.setups[k].name.clone())?,
            m.parse().ok()?,
            role.to_string(),
        ));
    }
    let (st, m, role) = scheme.resolve(&r.id).ok()?;
    Some((station_name(pf, r, st, scheme), m, role.to_string()))
}

fn row(pf: &PointFile, r: &Record, m: Option<(String, u32, String)>) -> PointRow {
    let setup = r.setup.map(|k| pf.setups[k].name.clone());
    let (station, marker, role) = match m {
        Some((st, mk, role)) => (Some(st), Some(mk), Some(role)),
        None => (setup, None, None),
    };
    PointRow {
        line: r.line,
        id: r.id.clone(),
        kind: r.kind,
        station,
        marker,
        role,
        enh_m: r.enh_m,
        reduced: r.reduced,
        face: r.face,
        raw: r.raw,
        attributes: (r.attributes.iter())
            .map(|(word, text)| Attribute {
                word: *word,
                text: text.clone(),
            })
            .collect(),
    }
}

/// The repeats and the problem `footmark survey` will meet in `pf` (GSI and LandXML; a
/// CSV is checked by the survey itself).
fn survey_check(pf: &PointFile, scheme: &NameScheme) -> (Vec<Repeat>, Option<String>) {
    if pf.format == "CSV" {
        return (Vec::new(), None);
    }
    let opt = AssembleOptions {
        scheme: scheme.clone(),
        allow_unmatched: true,
        ..AssembleOptions::default()
    };
    match assemble(pf, &opt) {
        Ok(x) => (x.repeats, None),
        Err(e) => (Vec::new(), Some(e.to_string())),
    }
}

impl PointReport {
    /// The report of the file `pf` read with the naming `scheme` (`file` names it);
    /// `out` is the CSV to be written, if any.
    pub fn new(pf: &PointFile, scheme: &NameScheme, file: String, out: Option<String>) -> Self {
        let records: Vec<PointRow> = (pf.records.iter())
            .map(|r| row(pf, r, resolve(pf, r, scheme)))
            .collect();
        let unmatched = (pf.records.iter().zip(&records))
            .filter(|(r, row)| row.marker.is_none() && r.kind == Kind::Point)
            .map(|(r, _)| UnmatchedRecord {
                line: r.line,
                id: r.id.clone(),
                reason: scheme.resolve(&r.id).err(),
            })
            .collect();
        let (repeated_points, survey_problem) = survey_check(pf, scheme);
        let count = |k: Kind| pf.records.iter().filter(|r| r.kind == k).count();
        Self {
            format: <crate::point_report::PointReport as footmark_core::format::Format>::FORMAT
                .into(),
            version: <crate::point_report::PointReport as footmark_core::format::Format>::VERSION,
            file,
            file_format: pf.format.clone(),
            stations: pf.setups.clone(),
            points: count(Kind::Point),
            directions: count(Kind::Direction),
            records,
            unmatched,
            repeated_points,
            ignored_words: (pf.ignored_words.iter())
                .map(|(&word, &count)| IgnoredWord { word, count })
                .collect(),
            missing_words: (pf.missing_words.iter())
                .map(|(&word, &count)| IgnoredWord { word, count })
                .collect(),
            unknown_records: (pf.unknown_records.iter())
                .map(|(record, &count)| UnknownRecord {
                    record: record.clone(),
                    count,
                })
                .collect(),
            warnings: pf.warnings.clone(),
            survey_problem,
            out,
        }
    }

    /// Writes one row per record as CSV, atomically: `line,id,kind,station,marker,role,
    /// e_m,n_m,h_m,reduced,face,hz_rad,v_rad,sd_m,hd_m,dh_m,target_height_m`.
    pub fn write_csv(&self, path: &Path) -> Result<()> {
        write_atomic(path, |w| {
            writeln!(w, "line,id,kind,station,marker,role,e_m,n_m,h_m,reduced,face,hz_rad,v_rad,sd_m,hd_m,dh_m,target_height_m")?;
            for r in &self.records {
                writeln!(w, "{}", csv_row(r))?;
            }
            Ok(())
        })
        .map_err(SurveyError::io(path))
    }
}

fn opt_num(v: Option<f64>) -> String {
    v.filter(|x| x.is_finite())
        .map_or(String::new(), |x| format!("{x:.9}"))
}

fn csv_row(r: &PointRow) -> String {
    let kind = match r.kind {
        Kind::Point => "point",
        Kind::Direction => "direction",
        Kind::Empty => "empty",
    };
    let e = |k: usize| opt_num(r.enh_m.map(|x| x[k]));
    format!(
        "{},{},{kind},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.9}",
        r.line,
        r.id,
        r.station.as_deref().unwrap_or_default(),
        r.marker.map_or(String::new(), |m| m.to_string()),
        r.role.as_deref().unwrap_or_default(),
        e(0),
        e(1),
        e(2),
        r.reduced,
        r.face.map_or(String::new(), |f| f.to_string()),
        opt_num(r.raw.hz_rad),
        opt_num(r.raw.v_rad),
        opt_num(r.raw.sd_m),
        opt_num(r.raw.hd_m),
        opt_num(r.raw.dh_m),
        r.raw.target_height_m
    )
}

impl PointReport {
    /// The text report of `footmark points`: one line per record, then what `footmark
    /// survey` will meet (no trailing newline).
    pub fn text(&self) -> String {
        let r = self;
        let mut t: Vec<String> = Vec::new();
        let unknown: usize = r.unknown_records.iter().map(|u| u.count).sum();
        t.push(format!(
            "{}: {}, {} station(s), {} point(s), {} direction(s), {} unknown record(s)",
            r.file,
            r.file_format,
            r.stations.len(),
            r.points,
            r.directions,
            unknown
        ));
        for w in &r.warnings {
            t.push(format!("  warning: {w}"));
        }
        for row in &r.records {
            t.push(record_line(row));
        }
        if !r.ignored_words.is_empty() {
            let list: Vec<String> = (r.ignored_words.iter())
                .map(|w| format!("{:02} x{}", w.word, w.count))
                .collect();
            t.push(format!("  ignored words: {}", list.join(", ")));
        }
        if !r.missing_words.is_empty() {
            let list: Vec<String> = (r.missing_words.iter())
                .map(|w| format!("{:02} x{}", w.word, w.count))
                .collect();
            t.push(format!("  missing values (dashes): {}", list.join(", ")));
        }
        if !r.unknown_records.is_empty() {
            let list: Vec<String> = (r.unknown_records.iter())
                .map(|u| format!("{} x{}", u.record, u.count))
                .collect();
            t.push(format!("  unknown records: {}", list.join(", ")));
        }
        if !r.unmatched.is_empty() {
            t.push(format!(
                "  {} point(s) match no naming scheme",
                r.unmatched.len()
            ));
        }
        if let Some(p) = &r.survey_problem {
            t.push(format!("  survey problem: {p}"));
        }
        t.join("\n")
    }
}

/// One record as a line of the text report.
fn record_line(r: &PointRow) -> String {
    let who = match (&r.station, r.marker, &r.role) {
        (Some(st), Some(mk), Some(role)) => format!("{st} marker {mk} {role}"),
        _ if r.kind == Kind::Point => "UNMATCHED".to_string(),
        _ => String::new(),
    };
    match r.enh_m {
        Some(p) => format!(
            "  line {:>4}  {:<16} ({:.4}, {:.4}, {}) m{}{}  {who}",
            r.line,
            r.id,
            p[0],
            p[1],
            if p[2].is_nan() {
                "no height".to_string()
            } else {
                format!("{:.4}", p[2])
            },
            if r.reduced { " reduced" } else { "" },
            if r.face == Some(2) { " face II" } else { "" },
        ),
        None => format!(
            "  line {:>4}  {:<16} {} (kept, not a point)",
            r.line,
            r.id,
            match r.kind {
                Kind::Direction => "direction only",
                _ => "no observation",
            }
        ),
    }
}

/// The format tag of [`PointReport`] files (`format`, `version`).
impl footmark_core::format::Format for PointReport {
    const FORMAT: &'static str = "footmark-points";
    const VERSION: u32 = 1;
}
