//! Total-station observations: stations, each with the surveyed points of the markers it
//! sees, in the station (instrument) frame [m]. Readers and writers for the documented
//! CSV and for Leica GSI-16 (see docs/survey.md).

use crate::atomic::write_atomic;
use crate::error::{Result, SurveyError};
use crate::role::Role;
use nalgebra::Point3;
use std::collections::BTreeMap;
use std::path::Path;

/// One surveyed point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// Marker id.
    pub marker: u32,
    /// Which of the marker's points.
    pub role: Role,
    /// Measured coordinates in the station frame [m] (x = easting, y = northing, z = height).
    pub p_station: Point3<f64>,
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
    fn push(&mut self, station: &str, obs: Observation) {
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
}

/// Length unit of CSV coordinates, from the column names (`x_m` or `x_mm`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum CsvUnit {
    Metre,
    Millimetre,
}

/// Reads observations from a file: GSI-16 when the extension is `.gsi` or the first
/// non-blank line starts with `*`, else CSV.
pub fn read_observations(path: &Path) -> Result<Survey> {
    let text = std::fs::read_to_string(path).map_err(|source| SurveyError::Io {
        path: path.to_path_buf(),
        source,
    })?;
    let is_gsi = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gsi"))
        || text
            .lines()
            .find(|l| !l.trim().is_empty())
            .is_some_and(|l| l.trim_start().starts_with('*'));
    if is_gsi {
        parse_gsi(&text, path)
    } else {
        parse_csv(&text, path)
    }
}

/// Parses the observation CSV: a header `station,marker,role,x_m,y_m,z_m` (or
/// `x_mm,y_mm,z_mm`), then one point per line. Lines starting with `#` are comments.
pub fn parse_csv(text: &str, path: &Path) -> Result<Survey> {
    let perr = |line: usize, message: String| SurveyError::Parse {
        path: path.to_path_buf(),
        line,
        message,
    };
    let mut survey = Survey::default();
    let mut header: Option<(usize, usize, usize, [usize; 3], CsvUnit)> = None;
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let l = raw.trim();
        if l.is_empty() || l.starts_with('#') {
            continue;
        }
        let cols: Vec<&str> = l.split(',').map(str::trim).collect();
        let Some((ci_s, ci_m, ci_r, ci_xyz, unit)) = header else {
            let find = |name: &str| cols.iter().position(|c| c.eq_ignore_ascii_case(name));
            let need = |name: &str| {
                find(name).ok_or_else(|| {
                    perr(
                        line,
                        format!("header has no column '{name}' (expected station,marker,role,x_m,y_m,z_m)"),
                    )
                })
            };
            let (s, m, r) = (need("station")?, need("marker")?, need("role")?);
            let (xyz, unit) = match (find("x_m"), find("y_m"), find("z_m")) {
                (Some(x), Some(y), Some(z)) => ([x, y, z], CsvUnit::Metre),
                _ => match (find("x_mm"), find("y_mm"), find("z_mm")) {
                    (Some(x), Some(y), Some(z)) => ([x, y, z], CsvUnit::Millimetre),
                    _ => {
                        return Err(perr(
                            line,
                            "header needs coordinate columns x_m,y_m,z_m or x_mm,y_mm,z_mm"
                                .to_string(),
                        ))
                    }
                },
            };
            header = Some((s, m, r, xyz, unit));
            continue;
        };
        let width = 1 + [ci_s, ci_m, ci_r, ci_xyz[0], ci_xyz[1], ci_xyz[2]]
            .into_iter()
            .max()
            .unwrap_or(0);
        if cols.len() < width {
            return Err(perr(
                line,
                format!("expected at least {width} fields, found {}", cols.len()),
            ));
        }
        let station = cols[ci_s];
        if station.is_empty() {
            return Err(perr(line, "empty station name".to_string()));
        }
        let marker: u32 = cols[ci_m].parse().map_err(|_| {
            perr(
                line,
                format!("marker '{}' is not an integer id", cols[ci_m]),
            )
        })?;
        let role: Role = cols[ci_r].parse().map_err(|e: String| perr(line, e))?;
        let mut xyz = [0.0; 3];
        for (k, axis) in ["x", "y", "z"].iter().enumerate() {
            let s = cols[ci_xyz[k]];
            let v: f64 = s
                .parse()
                .map_err(|_| perr(line, format!("{axis} '{s}' is not a number")))?;
            if !v.is_finite() {
                return Err(perr(line, format!("{axis} '{s}' is not finite")));
            }
            xyz[k] = match unit {
                CsvUnit::Metre => v,
                CsvUnit::Millimetre => v * 1e-3,
            };
        }
        survey.push(
            station,
            Observation {
                marker,
                role,
                p_station: Point3::new(xyz[0], xyz[1], xyz[2]),
            },
        );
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
    Ok(survey)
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
}

/// Scale [m per count] of a GSI distance unit code (position 6 of a word).
fn gsi_unit_scale(code: char) -> Option<f64> {
    const FT: f64 = 0.3048;
    match code {
        '0' => Some(1e-3),
        '1' => Some(1e-3 * FT),
        '6' => Some(1e-4),
        '7' => Some(1e-4 * FT),
        '8' => Some(1e-5),
        _ => None,
    }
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

/// Parses Leica GSI-16: one block per line starting with `*`, words separated by blanks,
/// each word `WI` (2 digits) + 4 information characters (the 4th is the unit code) +
/// sign + 16 data characters. Word 11 is the point id (see [`decode_point_id`]),
/// 81/82/83 the easting/northing/height (x, y, z of the station frame). Other words are
/// ignored. Station names are `S<station number>`.
pub fn parse_gsi(text: &str, path: &Path) -> Result<Survey> {
    let perr = |line: usize, message: String| SurveyError::Parse {
        path: path.to_path_buf(),
        line,
        message,
    };
    let mut survey = Survey::default();
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let l = raw.trim();
        if l.is_empty() {
            continue;
        }
        let Some(body) = l.strip_prefix('*') else {
            return Err(perr(
                line,
                "GSI-16 block must start with '*' (GSI-8 is not supported)".to_string(),
            ));
        };
        let mut id: Option<String> = None;
        let mut enh: [Option<f64>; 3] = [None; 3];
        for word in body.split_whitespace() {
            if word.len() != 23 || !word.is_ascii() {
                return Err(perr(
                    line,
                    format!(
                        "word '{word}' is not 23 characters (GSI-16: WI, 4 info, sign, 16 data)"
                    ),
                ));
            }
            let wi = &word[0..2];
            let unit = word.as_bytes()[5] as char;
            let sign = word.as_bytes()[6] as char;
            let data = &word[7..23];
            match wi {
                "11" => id = Some(data.trim_start_matches('0').to_string()),
                "81" | "82" | "83" => {
                    let k = (wi.as_bytes()[1] - b'1') as usize;
                    let scale = gsi_unit_scale(unit).ok_or_else(|| {
                        perr(
                            line,
                            format!("word {wi}: unit code '{unit}' is not a length unit (0, 1, 6, 7, 8)"),
                        )
                    })?;
                    let counts: i64 = data.parse().map_err(|_| {
                        perr(line, format!("word {wi}: data '{data}' is not a number"))
                    })?;
                    let s = match sign {
                        '+' => 1.0,
                        '-' => -1.0,
                        _ => {
                            return Err(perr(
                                line,
                                format!("word {wi}: sign '{sign}' is not + or -"),
                            ))
                        }
                    };
                    enh[k] = Some(s * counts as f64 * scale);
                }
                _ => {}
            }
        }
        let id = id.ok_or_else(|| perr(line, "block has no point id (word 11)".to_string()))?;
        let id_for_decode = if id.is_empty() { "0".to_string() } else { id };
        let (station, marker, role) = decode_point_id(&id_for_decode).map_err(|m| perr(line, m))?;
        let names = ["81 (easting)", "82 (northing)", "83 (height)"];
        let mut xyz = [0.0; 3];
        for k in 0..3 {
            xyz[k] = enh[k].ok_or_else(|| perr(line, format!("block has no word {}", names[k])))?;
        }
        survey.push(
            &format!("S{station}"),
            Observation {
                marker,
                role,
                p_station: Point3::new(xyz[0], xyz[1], xyz[2]),
            },
        );
    }
    if survey.is_empty() {
        return Err(SurveyError::Content {
            path: path.to_path_buf(),
            message: "no GSI-16 blocks".to_string(),
        });
    }
    Ok(survey)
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
}
