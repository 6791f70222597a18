//! Threshold-sweep curves (`footmark tune --curves`): CSV `gamma,precision,recall,f_beta`,
//! one operating point per line, full precision. Reader and writer side by side.

use crate::ReadError;
use std::path::Path;

/// One operating point of a threshold sweep: the threshold (units of the detector's
/// statistic), precision, recall and F-beta (dimensionless, 0 to 1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePoint {
    /// The threshold.
    pub gamma: f64,
    /// Precision.
    pub precision: f64,
    /// Recall.
    pub recall: f64,
    /// F-beta.
    pub f_beta: f64,
}

/// The header of a curves file.
pub const CURVES_HEADER: [&str; 4] = ["gamma", "precision", "recall", "f_beta"];

/// Writes `points` atomically as a curves CSV.
pub fn write_curves_csv(
    path: &Path,
    points: impl IntoIterator<Item = CurvePoint>,
) -> std::io::Result<()> {
    footmark_core::atomic::write_atomic(path, |w| {
        writeln!(w, "gamma,precision,recall,f_beta")?;
        for p in points {
            writeln!(w, "{},{},{},{}", p.gamma, p.precision, p.recall, p.f_beta)?;
        }
        Ok(())
    })
}

/// Reads a curves CSV. Errors name the file, then the line and the column.
pub fn read_curves_csv(path: &Path) -> Result<Vec<CurvePoint>, ReadError> {
    let text = std::fs::read_to_string(path).map_err(|cause| ReadError::Io {
        path: path.to_path_buf(),
        cause,
    })?;
    let mut lines = text.lines().enumerate();
    let header = lines
        .next()
        .map(|(_, h)| h.trim_end_matches('\r'))
        .unwrap_or("");
    let names: Vec<&str> = header.split(',').map(str::trim).collect();
    if names != CURVES_HEADER {
        return Err(ReadError::Header {
            path: path.to_path_buf(),
            msg: format!("header is {header:?}, expected gamma,precision,recall,f_beta"),
        });
    }
    let mut out = Vec::new();
    for (i, l) in lines {
        let l = l.trim_end_matches('\r');
        if l.trim().is_empty() {
            continue;
        }
        let cells: Vec<&str> = l.split(',').collect();
        let mut v = [0.0; 4];
        for (k, x) in v.iter_mut().enumerate() {
            let cell = cells.get(k).copied().unwrap_or("");
            *x = cell.trim().parse().map_err(|_| ReadError::Line {
                path: path.to_path_buf(),
                line: i as u64 + 1,
                msg: format!("{} = '{cell}' is not a number", CURVES_HEADER[k]),
            })?;
        }
        out.push(CurvePoint {
            gamma: v[0],
            precision: v[1],
            recall: v[2],
            f_beta: v[3],
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curves_round_trip_and_bad_files_are_named() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("curves-run.csv");
        let pts: Vec<CurvePoint> = (1..=30)
            .map(|k| {
                let g = 1e3 * 1.3f64.powi(k);
                let (precision, recall) = (1.0 / (1.0 + g * 1e-6), 1.0 - 1.0 / (1.0 + g * 1e-4));
                CurvePoint {
                    gamma: g,
                    precision,
                    recall,
                    f_beta: 1.4 * precision * recall / (0.4 * precision + recall),
                }
            })
            .collect();
        write_curves_csv(&p, pts.iter().copied()).unwrap();
        assert_eq!(read_curves_csv(&p).unwrap(), pts);
        std::fs::write(
            &p,
            "gamma,precision,recall,f_beta\n100,0.5,0.5,0.5\n200,0.5,x,0.5\n",
        )
        .unwrap();
        assert_eq!(
            read_curves_csv(&p).unwrap_err().to_string(),
            format!("{}: line 3: recall = 'x' is not a number", p.display())
        );
        std::fs::write(&p, "g,p,r,f\n1,1,1,1\n").unwrap();
        let e = read_curves_csv(&p).unwrap_err().to_string();
        assert!(e.contains("expected gamma,precision,recall,f_beta"), "{e}");
    }
}
