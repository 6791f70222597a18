//! The zero-velocity flags CSV: `t,statistic,zv` rows as `footmark detect` writes them,
//! and any CSV with a `zv` column (0/1 or true/false) as `footmark ins --zv` reads it.
//! Reader and writer side by side.

use crate::ReadError;
use std::io::Write;
use std::path::Path;

/// Writes `t,statistic,zv` rows (time \[s\], detector statistic, 0/1) atomically.
pub fn write_zv_flags(path: &Path, t: &[f64], stat: &[f64], zv: &[bool]) -> std::io::Result<()> {
    footmark_core::atomic::write_atomic(path, |w| {
        let mut w = std::io::BufWriter::new(w);
        writeln!(w, "t,statistic,zv")?;
        for ((t, s), z) in t.iter().zip(stat).zip(zv) {
            writeln!(w, "{t},{s},{}", u8::from(*z))?;
        }
        w.flush()
    })
}

/// Reads the `zv` column (0/1, or true/false) of a CSV with a header, one flag per data
/// row (blank lines skipped). Errors name the file, then the line.
pub fn read_zv_flags(path: &Path) -> Result<Vec<bool>, ReadError> {
    let text = std::fs::read_to_string(path).map_err(|cause| ReadError::Io {
        path: path.to_path_buf(),
        cause,
    })?;
    let mut lines = text.lines().enumerate();
    let Some((_, header)) = lines.next() else {
        return Err(ReadError::Empty {
            path: path.to_path_buf(),
        });
    };
    let col = (header
        .split(',')
        .position(|h| h.trim().eq_ignore_ascii_case("zv")))
    .ok_or_else(|| ReadError::Header {
        path: path.to_path_buf(),
        msg: "no 'zv' column".into(),
    })?;
    let mut out = Vec::new();
    for (i, line) in lines {
        if line.trim().is_empty() {
            continue;
        }
        out.push(match line.split(',').nth(col).map(str::trim) {
            Some("1") | Some("true") => true,
            Some("0") | Some("false") => false,
            other => {
                return Err(ReadError::Line {
                    path: path.to_path_buf(),
                    line: i as u64 + 1,
                    msg: format!("zv must be 0 or 1, found {:?}", other.unwrap_or("")),
                })
            }
        })
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flags_round_trip_and_bad_rows_are_named() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("zv.csv");
        let zv = [true, false, false, true];
        write_zv_flags(&p, &[0.0, 0.005, 0.01, 0.015], &[1.0, 2e7, 3e8, 0.5], &zv).unwrap();
        assert_eq!(read_zv_flags(&p).unwrap(), zv);
        std::fs::write(&p, "t,zv\n0,1\n\n0.1,2\n").unwrap();
        assert_eq!(
            read_zv_flags(&p).unwrap_err().to_string(),
            format!("{}: line 4: zv must be 0 or 1, found \"2\"", p.display())
        );
        std::fs::write(&p, "t,flag\n0,1\n").unwrap();
        assert_eq!(
            read_zv_flags(&p).unwrap_err().to_string(),
            format!("{}: header: no 'zv' column", p.display())
        );
        std::fs::write(&p, "").unwrap();
        assert_eq!(
            read_zv_flags(&p).unwrap_err().to_string(),
            format!("{}: the file is empty", p.display())
        );
    }
}
