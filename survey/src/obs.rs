//! Total-station observations: stations, each with the surveyed points of the markers it
//! sees, in the station frame \[m\]. Readers and writers for the documented CSV and for
//! Leica GSI (see docs/survey.md; GSI-8, polar observations, naming schemes, LandXML and
//! the other instrument formats are read by [`crate::points`] and [`crate::formats`]).

use crate::error::{Result, SurveyError};
use crate::role::Role;
use footmark_core::atomic::write_atomic;
use nalgebra::{Point3, Vector3};
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// One surveyed point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// Marker id.
    pub marker: u32,
    /// Which of the marker's points.
    pub role: Role,
    /// Measured coordinates in the station frame \[m\] (x = easting, y = northing, z = height).
    pub p_station: Point3<f64>,
    /// The raw polar observation the coordinates were reduced from, when the file had one
    /// (the Monte Carlo then perturbs it instead of the coordinates).
    pub polar: Option<Polar>,
}

/// The distance part of a polar observation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PolarDistance {
    /// Slope distance \[m\] and zenith angle \[rad\].
    Slope {
        /// Slope distance \[m\].
        sd_m: f64,
        /// Zenith angle \[rad\] (face II: above pi).
        v_rad: f64,
    },
    /// Horizontal distance \[m\] and height difference from the instrument's tilting axis
    /// to the reflector \[m\].
    Horizontal {
        /// Horizontal distance \[m\].
        hd_m: f64,
        /// Height difference \[m\].
        dh_m: f64,
    },
}

/// A polar observation from an instrument: horizontal direction (clockwise from the
/// instrument's zero direction, which is the station frame's +y = north) and a distance.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Polar {
    /// Horizontal direction \[rad\].
    pub hz_rad: f64,
    /// The distance and its vertical part.
    pub distance: PolarDistance,
    /// Number of shots this observation is the mean of (>= 1).
    pub shots: u32,
}

impl Polar {
    /// The reflector's offset from the instrument's tilting axis, station frame
    /// (easting, northing, height) \[m\].
    pub fn offset(&self) -> Vector3<f64> {
        let (s, c) = self.hz_rad.sin_cos();
        match self.distance {
            PolarDistance::Slope { sd_m, v_rad } => {
                let h = sd_m * v_rad.sin();
                Vector3::new(h * s, h * c, sd_m * v_rad.cos())
            }
            PolarDistance::Horizontal { hd_m, dh_m } => Vector3::new(hd_m * s, hd_m * c, dh_m),
        }
    }

    /// The same observation in face I (zenith angle in [0, pi], direction turned by pi
    /// when it was face II); the offset is unchanged.
    pub fn face_one(&self) -> Polar {
        use std::f64::consts::{PI, TAU};
        let mut p = *self;
        if let PolarDistance::Slope { sd_m, v_rad } = p.distance {
            let v = v_rad.rem_euclid(TAU);
            if v > PI {
                p.distance = PolarDistance::Slope {
                    sd_m,
                    v_rad: TAU - v,
                };
                p.hz_rad += PI;
            }
        }
        p.hz_rad = p.hz_rad.rem_euclid(TAU);
        p
    }

    /// The mean of observations of one point (in face I; directions averaged on the
    /// circle); `None` when they are empty or mix slope and horizontal distances.
    pub fn mean<'a>(obs: impl Iterator<Item = &'a Polar>) -> Option<Polar> {
        let v: Vec<Polar> = obs.map(Polar::face_one).collect();
        let first = v.first()?;
        let n = v.len() as f64;
        let (s, c) = v.iter().fold((0.0, 0.0), |a, p| {
            (a.0 + p.hz_rad.sin(), a.1 + p.hz_rad.cos())
        });
        let hz = s.atan2(c).rem_euclid(std::f64::consts::TAU);
        let distance = match first.distance {
            PolarDistance::Slope { .. } => {
                let mut sd = 0.0;
                let mut vz = 0.0;
                for p in &v {
                    let PolarDistance::Slope { sd_m, v_rad } = p.distance else {
                        return None;
                    };
                    sd += sd_m;
                    vz += v_rad;
                }
                PolarDistance::Slope {
                    sd_m: sd / n,
                    v_rad: vz / n,
                }
            }
            PolarDistance::Horizontal { .. } => {
                let mut hd = 0.0;
                let mut dh = 0.0;
                for p in &v {
                    let PolarDistance::Horizontal { hd_m, dh_m } = p.distance else {
                        return None;
                    };
                    hd += hd_m;
                    dh += dh_m;
                }
                PolarDistance::Horizontal {
                    hd_m: hd / n,
                    dh_m: dh / n,
                }
            }
        };
        Some(Polar {
            hz_rad: hz,
            distance,
            shots: v.iter().map(|p| p.shots).sum(),
        })
    }
}

/// One instrument set-up and everything measured from it.
#[derive(Debug, Clone, PartialEq)]
pub struct Station {
    /// Station name (unique within a survey).
    pub name: String,
    /// The points, in file order.
    pub points: Vec<Observation>,
}

impl Station {
    /// Ids of the markers this station measured, ascending, without duplicates.
    pub fn markers(&self) -> Vec<u32> {
        let mut ids: Vec<u32> = self.points.iter().map(|p| p.marker).collect();
        ids.sort_unstable();
        ids.dedup();
        ids
    }

    /// The points of one marker, in file order.
    pub fn points_of(&self, marker: u32) -> Vec<Observation> {
        self.points
            .iter()
            .filter(|p| p.marker == marker)
            .copied()
            .collect()
    }
}

/// A survey pass (e.g. forward or backward): stations in the order they were set up.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Survey {
    /// The stations, in order of first appearance in the file.
    pub stations: Vec<Station>,
}

impl Survey {
    pub(crate) fn push(&mut self, station: &str, obs: Observation) {
        match self.stations.iter_mut().find(|s| s.name == station) {
            Some(s) => s.points.push(obs),
            None => self.stations.push(Station {
                name: station.to_string(),
                points: vec![obs],
            }),
        }
    }

    /// Total number of points.
    pub fn len(&self) -> usize {
        self.stations.iter().map(|s| s.points.len()).sum()
    }

    /// True when there are no points.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Checks that every station measured at least two markers (a station with one
    /// marker links nothing and would be dropped silently); the message names the
    /// station and the marker.
    pub fn check_links(&self) -> std::result::Result<(), String> {
        for s in &self.stations {
            if let [only] = s.markers()[..] {
                return Err(format!(
                    "station {} measured only marker {only}: a station must measure at least two markers to link them",
                    s.name
                ));
            }
        }
        Ok(())
    }
}

/// Length unit of CSV coordinates, from the column names (`x_m` or `x_mm`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum CsvUnit {
    Metre,
    Millimetre,
}

/// Reads observations from a file with the numeric point-id convention: GSI-8 or GSI-16
/// (from the content, or the `.gsi` extension), LandXML, the formats of
/// [`crate::formats`] (from the content), else CSV. Repeated points of
/// GSI and LandXML files are averaged; CSV rows are kept as they are. For naming schemes
/// and the spread of repeats use [`crate::points::load_survey`].
pub fn read_observations(path: &Path) -> Result<Survey> {
    let text = std::fs::read_to_string(path).map_err(|source| SurveyError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let body = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let gsi_ext = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gsi"));
    if crate::points::sniff(body) == "csv" && !gsi_ext {
        parse_csv(body, path)
    } else {
        let pf = crate::points::parse_point_text(body, path)?;
        Ok(crate::points::assemble(&pf, &crate::points::AssembleOptions::default())?.survey)
    }
}

/// Parses the observation CSV: a header `station,marker,role,x_m,y_m,z_m` (or
/// `x_mm,y_mm,z_mm`), then one point per line. Lines starting with `#` are comments.
pub fn parse_csv(text: &str, path: &Path) -> Result<Survey> {
    parse_csv_lines(text, path).map(|x| x.0)
}

/// [`parse_csv`], also giving the 1-based line of every point (per station, in order).
pub fn parse_csv_lines(text: &str, path: &Path) -> Result<(Survey, Vec<Vec<usize>>)> {
    let mut lines: Vec<Vec<usize>> = Vec::new();
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut survey = Survey::default();
    let mut header: Option<CsvHeader> = None;
    for (i, raw) in crate::gsi::split_lines(text).into_iter().enumerate() {
        let line = i + 1;
        let l = raw.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let cols: Vec<&str> = l.split(',').map(str::trim).collect();
        let Some(h) = &header else {
            header = Some(CsvHeader::parse(&cols, line, path)?);
            continue;
        };
        let (station, obs) = h.row(&cols, line, path)?;
        survey.push(station, obs);
        let k = survey
            .stations
            .iter()
            .position(|s| s.name == station)
            .unwrap_or(0);
        if lines.len() <= k {
            lines.resize(k + 1, Vec::new());
        }
        lines[k].push(line);
    }
    if header.is_none() {
        return Err(SurveyError::Content {
            path: path.to_path_buf(),
            message: "no header line (expected station,marker,role,x_m,y_m,z_m)".to_string(),
        });
    }
    if survey.is_empty() {
        return Err(SurveyError::Content {
            path: path.to_path_buf(),
            message: "no observations".to_string(),
        });
    }
    Ok((survey, lines))
}

fn csv_err(path: &Path, line: usize, message: String) -> SurveyError {
    SurveyError::Parse {
        path: path.to_path_buf(),
        line,
        message,
    }
}

/// The columns of the observation CSV.
struct CsvHeader {
    station: usize,
    marker: usize,
    role: usize,
    xyz: [usize; 3],
    unit: CsvUnit,
    /// When both x_m.. and x_mm.. are present: the millimetre columns, checked against
    /// the metre ones.
    both: Option<[usize; 3]>,
}

impl CsvHeader {
    fn parse(cols: &[&str], line: usize, path: &Path) -> Result<Self> {
        let find = |name: &str| cols.iter().position(|c| c.eq_ignore_ascii_case(name));
        let need = |name: &str| {
            find(name).ok_or_else(|| {
                csv_err(
                    path,
                    line,
                    format!(
                        "header has no column '{name}' (expected station,marker,role,x_m,y_m,z_m)"
                    ),
                )
            })
        };
        let (s, m, r) = (need("station")?, need("marker")?, need("role")?);
        let mut both = None;
        if let (Some(x), Some(y), Some(z)) = (find("x_mm"), find("y_mm"), find("z_mm")) {
            both = Some([x, y, z]);
        }
        let (xyz, unit) = match (find("x_m"), find("y_m"), find("z_m")) {
            (Some(x), Some(y), Some(z)) => ([x, y, z], CsvUnit::Metre),
            _ => match (find("x_mm"), find("y_mm"), find("z_mm")) {
                (Some(x), Some(y), Some(z)) => ([x, y, z], CsvUnit::Millimetre),
                _ => {
                    return Err(csv_err(
                        path,
                        line,
                        "header needs coordinate columns x_m,y_m,z_m or x_mm,y_mm,z_mm".to_string(),
                    ))
                }
            },
        };
        if unit == CsvUnit::Millimetre {
            both = None;
        }
        Ok(Self {
            station: s,
            marker: m,
            role: r,
            xyz,
            unit,
            both,
        })
    }

    /// One point line: its station name and observation.
    fn row<'c>(
        &self,
        cols: &[&'c str],
        line: usize,
        path: &Path,
    ) -> Result<(&'c str, Observation)> {
        let perr = |message: String| csv_err(path, line, message);
        let width = 1 + [
            self.station,
            self.marker,
            self.role,
            self.xyz[0],
            self.xyz[1],
            self.xyz[2],
        ]
        .into_iter()
        .chain(self.both.iter().flatten().copied())
        .max()
        .unwrap_or(0);
        if cols.len() < width {
            return Err(perr(format!(
                "expected at least {width} fields, found {}",
                cols.len()
            )));
        }
        let station = cols[self.station];
        if station.is_empty() {
            return Err(perr("empty station name".to_string()));
        }
        let marker: u32 = cols[self.marker].parse().map_err(|_| {
            perr(format!(
                "marker '{}' is not an integer id",
                cols[self.marker]
            ))
        })?;
        let role: Role = cols[self.role].parse().map_err(perr)?;
        let mut xyz = [0.0; 3];
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            xyz[k] = self.coordinate(cols, k, axis, &perr)?;
        }
        Ok((
            station,
            Observation {
                marker,
                role,
                p_station: Point3::new(xyz[0], xyz[1], xyz[2]),
                polar: None,
            },
        ))
    }

    /// Coordinate `k` (\[m\]) of a point line, checked against the millimetre column when
    /// both are given.
    fn coordinate(
        &self,
        cols: &[&str],
        k: usize,
        axis: &str,
        perr: &dyn Fn(String) -> SurveyError,
    ) -> Result<f64> {
        let s = cols[self.xyz[k]];
        let v: f64 = s
            .parse()
            .map_err(|_| perr(format!("{axis} '{s}' is not a number")))?;
        if !v.is_finite() {
            return Err(perr(format!("{axis} '{s}' is not finite")));
        }
        let x = match self.unit {
            CsvUnit::Metre => v,
            CsvUnit::Millimetre => v * 1e-3,
        };
        crate::points::check_coordinate(axis, x).map_err(perr)?;
        if let Some(mm) = self.both {
            let t = cols[mm[k]];
            let w: f64 = t
                .parse()
                .map_err(|_| perr(format!("{axis}_mm '{t}' is not a number")))?;
            if !(w * 1e-3 - x).abs().le(&1e-6) {
                return Err(perr(format!(
                    "{axis}_m {s} and {axis}_mm {t} disagree (by {:.6} m): give one set of columns",
                    (w * 1e-3 - x).abs()
                )));
            }
        }
        Ok(x)
    }
}

/// Writes observations as CSV (metres, 6 decimals = micrometres), atomically.
pub fn write_csv(survey: &Survey, path: &Path) -> Result<()> {
    write_atomic(path, |w| {
        writeln!(
            w,
            "# footmark survey observations; coordinates in the station frame, metres"
        )?;
        writeln!(w, "station,marker,role,x_m,y_m,z_m")?;
        for s in &survey.stations {
            for p in &s.points {
                writeln!(
                    w,
                    "{},{},{},{:.6},{:.6},{:.6}",
                    s.name, p.marker, p.role, p.p_station.x, p.p_station.y, p.p_station.z
                )?;
            }
        }
        Ok(())
    })
    .map_err(SurveyError::io(path))
}

/// Splits a GSI point id into (station number, marker id, role): the id read as a
/// decimal number is `station * 100000 + marker * 10 + role` (last digit the role 0..4,
/// the four digits before it the marker id, any leading digits the station number).
pub fn decode_point_id(id: &str) -> std::result::Result<(u32, u32, Role), String> {
    let digits = id.trim_start_matches('0');
    if id.is_empty() || !id.chars().all(|c| c.is_ascii_digit()) {
        return Err(format!(
            "point id '{id}' is not numeric (expected station*100000 + marker*10 + role)"
        ));
    }
    let n: u64 = if digits.is_empty() {
        0
    } else {
        digits
            .parse()
            .map_err(|_| format!("point id '{id}' is too large"))?
    };
    let role_code = (n % 10) as u32;
    let role = Role::from_code(role_code)
        .ok_or_else(|| format!("point id '{id}': role digit {role_code} is not 0..4"))?;
    let marker = ((n / 10) % 10_000) as u32;
    let station = u32::try_from(n / 100_000)
        .map_err(|_| format!("point id '{id}': station number too large"))?;
    Ok((station, marker, role))
}

/// Encodes (station number, marker id, role) as a GSI point id (see [`decode_point_id`]).
pub fn encode_point_id(station: u32, marker: u32, role: Role) -> Option<u64> {
    (marker < 10_000).then(|| station as u64 * 100_000 + marker as u64 * 10 + role.code() as u64)
}

/// Parses Leica GSI-8 or GSI-16 text (format from the content) with the numeric point-id
/// convention (see [`decode_point_id`]): coordinates from words 81-83, or reduced from
/// polar observations (see [`crate::points`]); stations `S<station number>`, or from
/// station blocks. Repeated points are averaged.
pub fn parse_gsi(text: &str, path: &Path) -> Result<Survey> {
    let pf = crate::points::parse_gsi_points(text, path)?;
    Ok(crate::points::assemble(&pf, &crate::points::AssembleOptions::default())?.survey)
}

/// Writes observations as GSI-16 with unit code 8 (1/100 mm), atomically. Station names
/// must be `S<number>` (or a plain number); stations are numbered in order otherwise.
pub fn write_gsi(survey: &Survey, path: &Path) -> Result<()> {
    let mut numbers = BTreeMap::new();
    for (k, s) in survey.stations.iter().enumerate() {
        let n = s
            .name
            .trim_start_matches('S')
            .parse::<u32>()
            .unwrap_or(k as u32 + 1);
        numbers.insert(s.name.clone(), n);
    }
    let mut lines = Vec::new();
    let mut block = 1u32;
    for s in &survey.stations {
        let n = numbers.get(&s.name).copied().unwrap_or(0);
        for p in &s.points {
            let id =
                encode_point_id(n, p.marker, p.role).ok_or_else(|| SurveyError::Parameter {
                    name: "marker",
                    reason: format!(
                        "marker id {} does not fit the 4-digit GSI convention",
                        p.marker
                    ),
                })?;
            let mut l = format!("*11{:04}+{:016}", block % 10_000, id);
            for (wi, v) in [
                (81, p.p_station.x),
                (82, p.p_station.y),
                (83, p.p_station.z),
            ] {
                let counts = (v * 1e5).round() as i64;
                let sign = if counts < 0 { '-' } else { '+' };
                l.push_str(&format!(" {wi}..18{sign}{:016}", counts.unsigned_abs()));
            }
            lines.push(l);
            block += 1;
        }
    }
    write_atomic(path, |w| {
        for l in &lines {
            writeln!(w, "{l}")?;
        }
        Ok(())
    })
    .map_err(SurveyError::io(path))
}
