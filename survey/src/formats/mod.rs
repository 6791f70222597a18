//! The exchange formats that total stations and field software write besides GSI and
//! LandXML, each in its own module and each detected from the content ([`detect`]):
//! Sokkia SDR33/SDR2x ([`sdr`]), Carlson SurvCE RW5 ([`rw5`]), Nikon RAW v2.00
//! ([`nikon`]), Topcon GTS-7 text ([`topcon`]), Topcon GTS-2xx raw data ([`gts2xx`]), Trimble JobXML ([`jobxml`]) and Leica
//! IDEX exports (set-ups, raw observations and coordinates, [`idex`]). Every reader fills the same [`PointFile`] through a [`Builder`]: set-ups,
//! reflector heights, shots (raw angles and distances, reduced by
//! [`crate::points::reduce`] exactly as GSI's are) and given coordinates. Units come from
//! the file where it states them, else a documented default and a warning in
//! [`PointFile::warnings`]. See docs/survey.md for each format's records.

pub mod csv;
pub mod gts2xx;
pub mod idex;
pub mod jobxml;
pub mod nikon;
pub mod rw5;
pub mod sdr;
pub mod topcon;

use crate::error::{Result, SurveyError};
use crate::records::{check_coordinate, polar_kind, Kind, PointFile, RawShot, Record, Setup};
pub use crate::records::{number, parse_dms, AngleUnit, FOOT_M, US_SURVEY_FOOT_M};
use std::f64::consts::PI;
use std::path::Path;

/// The format of a file's content among this module's, if it is one: `SDR33`/`SDR2x`
/// (a first line starting `00NM`), `RW5` (comma-separated two-letter records with RW5's
/// record types), `Nikon RAW` (a `CO,` line naming the Nikon RAW format), `Topcon GTS-7`
/// (a first record `GTS-7..`, `JOB`, `UNITS`, `STN` ... and a `STN` record), `Topcon
/// GTS-2xx` (a stream starting `_'` or `_+` with a `_ ?+` slope-distance record), `JobXML`
/// (XML with a `<JOBFile` element), `Leica IDEX` (a first line `HEADER` and a `DATABASE`
/// block).
pub fn detect(text: &str) -> Option<&'static str> {
    let body = text.strip_prefix('\u{feff}').unwrap_or(text);
    let first = crate::gsi::split_lines(body)
        .into_iter()
        .map(str::trim)
        .find(|l| !l.is_empty())?;
    if first.starts_with('<') {
        return jobxml::looks_like_jobxml(body).then_some("JobXML");
    }
    if first.starts_with("00NM") {
        return Some(if sdr::is_sdr2x(first) {
            "SDR2x"
        } else {
            "SDR33"
        });
    }
    if nikon::looks_like_nikon(body) {
        return Some("Nikon RAW");
    }
    if idex::looks_like_idex(body) {
        return Some("Leica IDEX");
    }
    if gts2xx::looks_like_gts2xx(body) {
        return Some("Topcon GTS-2xx");
    }
    if topcon::looks_like_topcon(body) {
        return Some("Topcon GTS-7");
    }
    if rw5::looks_like_rw5(body) {
        return Some("RW5");
    }
    None
}

/// Reads `text` (a format [`detect`] named) into a point file; `path` names it in errors.
pub fn parse(format: &str, text: &str, path: &Path) -> Result<PointFile> {
    let body = text.strip_prefix('\u{feff}').unwrap_or(text);
    match format {
        "SDR33" | "SDR2x" => sdr::parse_sdr(body, path),
        "Nikon RAW" => nikon::parse_nikon(body, path),
        "RW5" => rw5::parse_rw5(body, path),
        "Topcon GTS-7" => topcon::parse_topcon(body, path),
        "Topcon GTS-2xx" => gts2xx::parse_gts2xx(body, path),
        "Leica IDEX" => idex::parse_idex(body, path),
        "JobXML" => jobxml::parse_jobxml(body, path),
        other => Err(SurveyError::Content {
            path: path.to_path_buf(),
            message: format!("unknown survey format '{other}'"),
        }),
    }
}

/// Builds a [`PointFile`] record by record: the one place where the record-based readers
/// turn set-ups and shots into the crate's data model.
#[derive(Debug)]
pub struct Builder {
    pf: PointFile,
    target_height_m: f64,
    /// The set-up that shots and coordinates belong to: the last opened, or the one
    /// chosen by [`Builder::use_setup`].
    current: Option<usize>,
}

impl Builder {
    /// An empty file of `format` read from `path`.
    pub fn new(path: &Path, format: &str) -> Builder {
        Builder {
            pf: PointFile::new(path, format),
            target_height_m: 0.0,
            current: None,
        }
    }

    /// The error at `line` of the file.
    pub fn err(&self, line: usize, message: String) -> SurveyError {
        SurveyError::Parse {
            path: self.pf.path.clone(),
            line,
            message,
        }
    }

    /// A warning (a unit assumed, a record skipped).
    pub fn warn(&mut self, message: String) {
        if !self.pf.warnings.contains(&message) {
            self.pf.warnings.push(message);
        }
    }

    /// Counts a record type the reader does not use.
    pub fn unknown(&mut self, record: &str) {
        *self
            .pf
            .unknown_records
            .entry(record.to_string())
            .or_default() += 1;
    }

    /// Opens a set-up: station `name` at `enh_m` (E, N, H \[m\]; `None`: unknown, the
    /// station point is its frame's origin) with the instrument `hi_m` above it. The
    /// reflector height stays as it was.
    pub fn setup(
        &mut self,
        name: &str,
        line: usize,
        enh_m: Option<[f64; 3]>,
        hi_m: f64,
    ) -> Result<()> {
        if let Some(p) = enh_m {
            for (what, v) in ["station easting", "station northing", "station height"]
                .iter()
                .zip(p)
            {
                check_coordinate(what, v).map_err(|m| self.err(line, m))?;
            }
        }
        check_coordinate("instrument height", hi_m).map_err(|m| self.err(line, m))?;
        let name = if name.is_empty() {
            format!("S{}", self.pf.setups.len() + 1)
        } else {
            name.to_string()
        };
        self.pf.setups.push(Setup {
            name,
            line,
            enh_m: enh_m.unwrap_or([0.0; 3]),
            known: enh_m.is_some(),
            instrument_height_m: hi_m,
        });
        self.current = Some(self.pf.setups.len() - 1);
        Ok(())
    }

    /// Makes set-up `k` (0-based, in the order opened) the one the following shots and
    /// coordinates belong to (formats whose shots name their set-up).
    pub fn use_setup(&mut self, k: usize) {
        if k < self.pf.setups.len() {
            self.current = Some(k);
        }
    }

    /// Makes the following coordinates belong to no set-up (the file's own frame).
    pub fn clear_setup(&mut self) {
        self.current = None;
    }

    /// The number of set-ups opened so far.
    pub fn setups(&self) -> usize {
        self.pf.setups.len()
    }

    /// The current set-up's instrument height \[m\] (a record that gives it after the
    /// station record); an error before any set-up.
    pub fn instrument_height(&mut self, line: usize, hi_m: f64) -> Result<()> {
        check_coordinate("instrument height", hi_m).map_err(|m| self.err(line, m))?;
        match self.current.map(|k| &mut self.pf.setups[k]) {
            Some(s) => {
                s.instrument_height_m = hi_m;
                Ok(())
            }
            None => Err(self.err(
                line,
                "an instrument height before any station record".to_string(),
            )),
        }
    }

    /// The name of the current set-up, if any.
    pub fn current_setup(&self) -> Option<&str> {
        self.current.map(|k| self.pf.setups[k].name.as_str())
    }

    /// The reflector height \[m\] for the following shots.
    pub fn target_height(&mut self, line: usize, ht_m: f64) -> Result<()> {
        check_coordinate("target height", ht_m).map_err(|m| self.err(line, m))?;
        self.target_height_m = ht_m;
        Ok(())
    }

    /// A shot at `line` to point `id` from the current set-up: `raw` (its
    /// `target_height_m` replaced by the current one when `own_height` is `None`),
    /// reduced as GSI's shots are; a shot without distance is a direction.
    pub fn shot(
        &mut self,
        line: usize,
        id: &str,
        mut raw: RawShot,
        own_height: Option<f64>,
        face_two: Option<bool>,
        code: Option<&str>,
    ) -> Result<()> {
        if id.is_empty() {
            return Err(self.err(line, "observation without a point name".to_string()));
        }
        if let Some(h) = own_height {
            check_coordinate("target height", h).map_err(|m| self.err(line, m))?;
        }
        raw.target_height_m = own_height.unwrap_or(self.target_height_m);
        for (what, v) in [
            ("slope distance", raw.sd_m),
            ("horizontal distance", raw.hd_m),
            ("height difference", raw.dh_m),
        ] {
            if let Some(v) = v {
                check_coordinate(what, v).map_err(|m| self.err(line, m))?;
                if what != "height difference" && v < 0.0 {
                    return Err(self.err(line, format!("{what} {v} m is negative")));
                }
            }
        }
        let setup = self.current;
        let (kind, enh, reduced) = polar_kind(setup.map(|k| &self.pf.setups[k]), &raw)
            .map_err(|m| self.err(line, format!("point '{id}': {m}")))?;
        let face = match (face_two, raw.v_rad) {
            (Some(true), _) => Some(2),
            (Some(false), _) => Some(1),
            (None, Some(v)) => Some(if v.rem_euclid(2.0 * PI) > PI { 2 } else { 1 }),
            (None, None) => None,
        };
        self.pf.records.push(Record {
            line,
            column: 1,
            id: id.to_string(),
            kind,
            setup,
            raw,
            enh_m: enh,
            reduced,
            face,
            attributes: code
                .filter(|c| !c.is_empty())
                .map(|c| vec![(71, c.to_string())])
                .unwrap_or_default(),
        });
        Ok(())
    }

    /// A point given by its coordinates E, N, H \[m\] at `line`, in the frame of the
    /// current set-up (or of the file when there is none); a NaN height is a height the
    /// file does not give (a point in plan only).
    pub fn coordinates(
        &mut self,
        line: usize,
        id: &str,
        enh_m: [f64; 3],
        code: Option<&str>,
    ) -> Result<()> {
        if id.is_empty() {
            return Err(self.err(line, "coordinates without a point name".to_string()));
        }
        for (what, v) in ["easting", "northing", "height"].iter().zip(enh_m) {
            if *what == "height" && v.is_nan() {
                continue;
            }
            check_coordinate(what, v).map_err(|m| self.err(line, format!("point '{id}': {m}")))?;
        }
        self.pf.records.push(Record {
            line,
            column: 1,
            id: id.to_string(),
            kind: Kind::Point,
            setup: self.current,
            raw: RawShot::default(),
            enh_m: Some(enh_m),
            reduced: false,
            face: None,
            attributes: code
                .filter(|c| !c.is_empty())
                .map(|c| vec![(71, c.to_string())])
                .unwrap_or_default(),
        });
        Ok(())
    }

    /// The point file; an error when it has no set-up and no record.
    pub fn finish(self) -> Result<PointFile> {
        if self.pf.records.is_empty() && self.pf.setups.is_empty() {
            return Err(SurveyError::Content {
                path: self.pf.path.clone(),
                message: format!("no {} station or point records", self.pf.format),
            });
        }
        Ok(self.pf)
    }
}

/// One field of a fixed-width or delimited record, trimmed.
pub fn field(s: &str, range: std::ops::Range<usize>) -> &str {
    let end = range.end.min(s.len());
    let start = range.start.min(end);
    s.get(start..end).unwrap_or("").trim()
}
