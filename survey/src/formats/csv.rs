//! The observation CSV (docs/survey.md): a header `station,marker,role,x_m,y_m,z_m` (or
//! `x_mm, ...`), one surveyed point per row in the station frame. Reader and writer.

use crate::error::{Result, SurveyError};
use crate::obs::{Observation, Survey};
use crate::role::Role;
use footmark_core::atomic::write_atomic;
use nalgebra::Point3;
use std::path::Path;

/// Length unit of CSV coordinates, from the column names (`x_m` or `x_mm`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum CsvUnit {
    Metre,
    Millimetre,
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
        crate::records::check_coordinate(axis, x).map_err(perr)?;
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
