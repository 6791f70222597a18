//! MATLAB level-5 files in pyshoe's layout (reading) and a small level-5 writer.

use super::ReadError;
use footmark_core::atomic::write_atomic;
use footmark_core::ImuLog;
use nalgebra::Vector3;
use std::collections::BTreeMap;
use std::path::Path;

/// A pyshoe trial file: the IMU log and whatever pyshoe stored beside it.
#[derive(Debug, Clone)]
pub struct PyshoeTrial {
    /// IMU samples; truth = `gt` \[m\] when `gt` has one row per sample.
    pub log: ImuLog,
    /// Stored zero-velocity flags per field name (`zv_shoe_opt`, ...), one per sample.
    pub zv: BTreeMap<String, Vec<bool>>,
    /// Stored scalar thresholds per field name (`G_shoe_opt`, ...).
    pub gammas: BTreeMap<String, f64>,
    /// `trial_error` (pyshoe's stored 2D RMSE per detector \[m\]) when present.
    pub trial_error: Option<Vec<f64>>,
    /// Sparse ground truth (pyshoe hallway layout): `gt_idx` sample indices (0-based)
    /// and the `gt` positions \[m\] at them, when `gt` does not have one row per sample.
    pub sparse_truth: Option<(Vec<usize>, Vec<Vector3<f64>>)>,
}

/// A numeric array of a level-5 file for [`write_mat`]; data in column-major order.
#[derive(Debug, Clone)]
pub enum MatValue {
    /// A `double` matrix (MATLAB's default numeric class).
    Double {
        /// Number of rows.
        rows: usize,
        /// Number of columns.
        cols: usize,
        /// The `rows * cols` values, column-major.
        data: Vec<f64>,
    },
    /// An `int64` matrix (e.g. sample indices).
    Int64 {
        /// Number of rows.
        rows: usize,
        /// Number of columns.
        cols: usize,
        /// The `rows * cols` values, column-major.
        data: Vec<i64>,
    },
}

struct Arrays<'a> {
    path: &'a Path,
    file: matfile::MatFile,
    /// The arrays the element walk found (by name), read or not by matfile.
    classes: BTreeMap<String, (u8, bool)>,
}

impl Arrays<'_> {
    /// A real numeric field as (rows, cols, column-major f64 data).
    fn get(&self, field: &str) -> Result<Option<(usize, usize, Vec<f64>)>, ReadError> {
        let Some(a) = self.file.find_by_name(field) else {
            if self.classes.contains_key(field) {
                // the element is there, but its contents did not parse
                return Err(ReadError::Mat {
                    path: self.path.to_path_buf(),
                    msg: format!(
                        "the array '{field}' is there but its contents are malformed (a corrupt length or data type)"
                    ),
                });
            }
            return Ok(None);
        };
        let size = a.size();
        if size.len() != 2 {
            return Err(self.field(
                field,
                format!("expected a 2-D matrix, found {} dimensions", size.len()),
            ));
        }
        use matfile::NumericData as D;
        let data: Vec<f64> = match a.data() {
            D::Double { real, .. } => real.clone(),
            D::Single { real, .. } => real.iter().map(|&x| x as f64).collect(),
            D::Int8 { real, .. } => real.iter().map(|&x| x as f64).collect(),
            D::UInt8 { real, .. } => real.iter().map(|&x| x as f64).collect(),
            D::Int16 { real, .. } => real.iter().map(|&x| x as f64).collect(),
            D::UInt16 { real, .. } => real.iter().map(|&x| x as f64).collect(),
            D::Int32 { real, .. } => real.iter().map(|&x| x as f64).collect(),
            D::UInt32 { real, .. } => real.iter().map(|&x| x as f64).collect(),
            D::Int64 { real, .. } => real.iter().map(|&x| x as f64).collect(),
            D::UInt64 { real, .. } => real.iter().map(|&x| x as f64).collect(),
        };
        if data.len() != size[0] * size[1] {
            return Err(self.field(field, "data length does not match its dimensions".into()));
        }
        Ok(Some((size[0], size[1], data)))
    }

    fn require(&self, field: &str) -> Result<(usize, usize, Vec<f64>), ReadError> {
        self.get(field)?
            .ok_or_else(|| self.field(field, "missing (a pyshoe trial needs imu and ts)".into()))
    }

    fn field(&self, field: &str, msg: String) -> ReadError {
        ReadError::Field {
            path: self.path.to_path_buf(),
            field: field.to_string(),
            msg,
        }
    }
}

/// Reads a pyshoe trial: `imu` (N x 6: specific force \[m/s^2\] then angular rate \[rad/s\],
/// sensor frame), `ts` (1 x N or N x 1 \[s\]), optional `gt` (N x 3 \[m\]; or M x 3 with
/// `gt_idx`), `zv_*` flags, `G_*` thresholds and `trial_error`.
pub fn read_pyshoe_mat(path: &Path) -> Result<PyshoeTrial, ReadError> {
    let bytes = std::fs::read(path).map_err(|e| ReadError::io(path, e))?;
    parse_pyshoe_mat(path, &bytes)
}

/// [`read_pyshoe_mat`] on the bytes of a file (`path` only names it in errors; for
/// fuzzing and in-memory data).
pub fn parse_pyshoe_mat(path: &Path, bytes: &[u8]) -> Result<PyshoeTrial, ReadError> {
    let big_endian = byte_order(path, bytes)?;
    let classes = check_elements(path, bytes, big_endian)?;
    check_classes(path, &classes)?;
    let file = matfile::MatFile::parse(bytes).map_err(|e| ReadError::Mat {
        path: path.to_path_buf(),
        msg: match e {
            matfile::Error::ConversionError => {
                "an array's data type does not match its class".into()
            }
            _ => "an array element is malformed".into(),
        },
    })?;
    let arrays = Arrays {
        path,
        file,
        classes,
    };
    let (ts, accel, gyro) = arrays.imu()?;
    let n = ts.len();
    let (truth, sparse_truth) = arrays.truth(n)?;
    let log = ImuLog::new(ts, accel, gyro, truth).map_err(|cause| ReadError::Invalid {
        path: path.to_path_buf(),
        cause,
    })?;
    let (log, _warnings) = super::check_plausible(path, log, false)?;
    let (zv, gammas) = arrays.stored(n)?;
    let trial_error = arrays.get("trial_error")?.map(|(_, _, v)| v);
    Ok(PyshoeTrial {
        log,
        zv,
        gammas,
        trial_error,
        sparse_truth,
    })
}

/// Whether a level-5 file is big-endian, from its 128-byte header; an empty file, a
/// v7.3 (HDF5) file or another header is an error.
fn byte_order(path: &Path, bytes: &[u8]) -> Result<bool, ReadError> {
    let bad = |msg: &str| ReadError::Mat {
        path: path.to_path_buf(),
        msg: msg.into(),
    };
    if bytes.is_empty() {
        return Err(ReadError::Empty {
            path: path.to_path_buf(),
        });
    }
    if bytes.starts_with(b"MATLAB 7.3") || bytes.get(512..516) == Some(b"\x89HDF") {
        return Err(bad(
            "a MATLAB v7.3 file (HDF5), which footmark does not read: re-save it as \
             level 5 with `save(FILE, '-v7')` in MATLAB (or scipy.io.savemat)",
        ));
    }
    if bytes.len() < 128 || !bytes[..116].is_ascii() || !bytes.starts_with(b"MATLAB 5.0") {
        return Err(bad("no MATLAB 5.0 header"));
    }
    match &bytes[126..128] {
        b"IM" => Ok(false),
        b"MI" => Ok(true),
        _ => Err(bad(
            "bytes 126-127 are neither 'IM' nor 'MI' (endianness indicator)",
        )),
    }
}

/// Refuses `imu`, `ts`, `gt` and `gt_idx` stored as anything but a real numeric matrix
/// (`classes`: class and complex flag of each named array).
fn check_classes(path: &Path, classes: &BTreeMap<String, (u8, bool)>) -> Result<(), ReadError> {
    for field in ["imu", "ts", "gt", "gt_idx"] {
        let Some(&(class, complex)) = classes.get(field) else {
            continue;
        };
        const INTS: [&str; 8] = [
            "int8", "uint8", "int16", "uint16", "int32", "uint32", "int64", "uint64",
        ];
        let int_name = (8..=15).contains(&class).then(|| INTS[class as usize - 8]);
        let int_text;
        let what = match class {
            1 => Some("a cell array"),
            2 => Some("a struct"),
            3 => Some("an object"),
            4 => Some("a character array (text)"),
            5 => Some("a sparse matrix"),
            12 if field == "gt_idx" => Some("an int32 array (store it as double: `double(x)`)"),
            // integers are raw counts (or whole seconds), not SI values: never guessed
            8..=15 if field != "gt_idx" => {
                int_text = format!(
                    "an {} array (raw sensor counts are not SI units: store {field} as double, \
                     converted to {})",
                    int_name.unwrap_or("integer"),
                    match field {
                        "imu" => "m/s^2 and rad/s",
                        "ts" => "s",
                        _ => "m",
                    }
                );
                Some(int_text.as_str())
            }
            6..=15 => None,
            _ => Some("an array of unknown class"),
        };
        let msg = match (what, complex) {
            (Some(what), _) => format!("is {what}; expected a real numeric (double) matrix"),
            (None, true) => "is complex-valued; expected a real matrix".into(),
            (None, false) => continue,
        };
        return Err(ReadError::Field {
            path: path.to_path_buf(),
            field: field.into(),
            msg,
        });
    }
    Ok(())
}

impl Arrays<'_> {
    /// `ts` \[s\], specific force \[m/s^2\] and angular rate \[rad/s\] of `imu` (N x 6).
    #[allow(clippy::type_complexity)]
    fn imu(&self) -> Result<(Vec<f64>, Vec<Vector3<f64>>, Vec<Vector3<f64>>), ReadError> {
        let (r, c, imu) = self.require("imu")?;
        if c != 6 {
            return Err(self.field("imu", format!("expected N x 6, found {r} x {c}")));
        }
        let n = r;
        let (tr, tc, ts) = self.require("ts")?;
        if !(tr == 1 || tc == 1) || ts.len() != n {
            return Err(self.field(
                "ts",
                format!("expected 1 x {n} (one time per imu row), found {tr} x {tc}"),
            ));
        }
        let col = |j: usize, i: usize| imu[j * n + i];
        let accel = (0..n)
            .map(|i| Vector3::new(col(0, i), col(1, i), col(2, i)))
            .collect();
        let gyro = (0..n)
            .map(|i| Vector3::new(col(3, i), col(4, i), col(5, i)))
            .collect();
        Ok((ts, accel, gyro))
    }

    /// `gt` \[m\] for `n` samples: dense (one row per sample) or sparse (with `gt_idx`).
    #[allow(clippy::type_complexity)]
    fn truth(
        &self,
        n: usize,
    ) -> Result<(Option<Vec<Vector3<f64>>>, Option<SparseTruth>), ReadError> {
        let Some((gr, gc, gt)) = self.get("gt")? else {
            return Ok((None, None));
        };
        if gc != 3 {
            return Err(self.field("gt", format!("expected N x 3, found {gr} x {gc}")));
        }
        let pts: Vec<Vector3<f64>> = (0..gr)
            .map(|i| Vector3::new(gt[i], gt[gr + i], gt[2 * gr + i]))
            .collect();
        if let Some((_, _, idx)) = self.get("gt_idx")? {
            return Ok((None, Some((self.sample_indices(&idx, gr, n)?, pts))));
        }
        if gr == n {
            return Ok((Some(pts), None));
        }
        Err(self.field(
            "gt",
            format!("expected {n} x 3 (one row per imu sample), found {gr} x {gc}, and no gt_idx"),
        ))
    }

    /// `gt_idx` as 0-based sample indices below `n`, one per `gt` row (`rows`).
    fn sample_indices(&self, idx: &[f64], rows: usize, n: usize) -> Result<Vec<usize>, ReadError> {
        if idx.len() != rows {
            return Err(self.field(
                "gt_idx",
                format!("{} indices for {rows} gt rows", idx.len()),
            ));
        }
        let mut out = Vec::with_capacity(idx.len());
        for &k in idx {
            if !(k >= 0.0 && k.fract() == 0.0 && (k as usize) < n) {
                return Err(self.field(
                    "gt_idx",
                    format!("index {k} is not a sample index below {n}"),
                ));
            }
            out.push(k as usize);
        }
        Ok(out)
    }

    /// The stored `zv_*` flags (one per sample of `n`) and `G_*` thresholds.
    #[allow(clippy::type_complexity)]
    fn stored(
        &self,
        n: usize,
    ) -> Result<(BTreeMap<String, Vec<bool>>, BTreeMap<String, f64>), ReadError> {
        let mut zv = BTreeMap::new();
        let mut gammas = BTreeMap::new();
        for a in self.file.arrays() {
            let name = a.name();
            if name.starts_with("zv_") {
                zv.insert(name.to_string(), self.flags(name, n)?);
            } else if name.starts_with("G_") {
                gammas.insert(name.to_string(), self.threshold(name)?);
            }
        }
        Ok((zv, gammas))
    }

    /// The zero-velocity flags `name`: `n` values each 0 or 1.
    fn flags(&self, name: &str, n: usize) -> Result<Vec<bool>, ReadError> {
        let (_, _, v) = self.require(name)?;
        if v.len() != n {
            return Err(self.field(name, format!("{} flags for {n} samples", v.len())));
        }
        if let Some(bad) = v.iter().position(|&x| x != 0.0 && x != 1.0) {
            return Err(self.field(name, format!("element {bad} is {}, not 0 or 1", v[bad])));
        }
        Ok(v.iter().map(|&x| x == 1.0).collect())
    }

    /// The detector threshold `name`: one finite number above 0.
    fn threshold(&self, name: &str) -> Result<f64, ReadError> {
        let (_, _, v) = self.require(name)?;
        if v.len() != 1 || !v[0].is_finite() {
            return Err(self.field(name, "expected one finite number".into()));
        }
        if v[0] <= 0.0 {
            return Err(self.field(
                name,
                format!(
                    "threshold {} is not positive (a detector threshold is > 0)",
                    v[0]
                ),
            ));
        }
        Ok(v[0])
    }
}

/// Sparse ground truth: 0-based sample indices and the positions \[m\] at them.
type SparseTruth = (Vec<usize>, Vec<Vector3<f64>>);

/// The 32-bit word at byte `at` of `b` in the file's byte order, if `b` holds it.
fn u32_in(b: &[u8], at: usize, big_endian: bool) -> Option<u32> {
    let w: [u8; 4] = b.get(at..at + 4)?.try_into().ok()?;
    Some(if big_endian {
        u32::from_be_bytes(w)
    } else {
        u32::from_le_bytes(w)
    })
}

/// Walks the top-level data elements (in the file's byte order) and returns the class
/// and complex flag of each named array. A tag whose length runs past the end of the file
/// means the file was cut short (matfile would silently drop that element); a compressed
/// element that does not inflate is corrupt (matfile would print a debug line).
fn check_elements(
    path: &Path,
    bytes: &[u8],
    big_endian: bool,
) -> Result<BTreeMap<String, (u8, bool)>, ReadError> {
    let bad = |msg: String| ReadError::Mat {
        path: path.to_path_buf(),
        msg,
    };
    let mut classes = BTreeMap::new();
    let mut at = 128usize;
    while at < bytes.len() {
        let (Some(dtype), Some(n)) = (
            u32_in(bytes, at, big_endian),
            u32_in(bytes, at + 4, big_endian),
        ) else {
            return Err(bad(format!(
                "truncated: a partial element tag at byte {at}"
            )));
        };
        let n = n as usize;
        let end = at + 8 + n;
        if end > bytes.len() {
            return Err(bad(format!(
                "truncated: the element at byte {at} needs {n} bytes, {} remain",
                bytes.len() - at - 8
            )));
        }
        let info = element_info(dtype, &bytes[at + 8..end], big_endian, at)
            .map_err(|why| bad(format!("the {why}")))?;
        let Some((name, class, complex)) = info else {
            return Err(bad(format!(
                "the array at byte {at} has a malformed header (flags, dimensions or name)"
            )));
        };
        classes.insert(name, (class, complex));
        // Uncompressed elements are padded to 8 bytes; compressed ones are not.
        at = if dtype == 15 {
            end
        } else {
            end.div_ceil(8) * 8
        };
    }
    Ok(classes)
}

/// (name, class, complex) of the array in an element of data type `dtype` with `body`
/// (`None`: a malformed array header); `Err` says what is wrong with the element.
fn element_info(
    dtype: u32,
    body: &[u8],
    big_endian: bool,
    at: usize,
) -> Result<Option<(String, u8, bool)>, String> {
    match dtype {
        14 => Ok(matrix_info(body, big_endian)),
        15 => {
            use std::io::Read;
            let mut inner = Vec::new();
            let inflated =
                libflate::zlib::Decoder::new(body).and_then(|mut d| d.read_to_end(&mut inner));
            if inflated.is_err() {
                return Err(format!(
                    "compressed element at byte {at} is corrupt (it does not inflate)"
                ));
            }
            match (u32_in(&inner, 0, big_endian), u32_in(&inner, 4, big_endian)) {
                (Some(14), Some(m)) if 8 + m as usize <= inner.len() => {
                    Ok(matrix_info(&inner[8..8 + m as usize], big_endian))
                }
                _ => Err(format!(
                    "compressed element at byte {at} does not hold a matrix"
                )),
            }
        }
        _ => Err(format!(
            "element at byte {at} has data type {dtype}, not a matrix (14) or \
             compressed (15)"
        )),
    }
}

/// (name, class, complex) of a miMATRIX element body: array flags, dimensions, name.
fn matrix_info(body: &[u8], big_endian: bool) -> Option<(String, u8, bool)> {
    let u32_at = |at: usize| u32_in(body, at, big_endian);
    // Flags sub-element: tag (miUINT32, 8 bytes), then flags and nzmax.
    let flags = u32_at(8)?;
    let class = (flags & 0xFF) as u8;
    let complex = flags & 0x0800 != 0;
    // Dimensions sub-element at byte 16: long format, padded to 8.
    let dims_len = u32_at(20)? as usize;
    // matfile multiplies the dimensions as i32 (and panics on overflow in debug builds)
    (0..dims_len / 4).try_fold(1i32, |count, k| {
        let d = u32_at(24 + 4 * k)? as i32;
        count.checked_mul(d).filter(|c| *c >= 0)
    })?;
    let name_at = 24 + dims_len.div_ceil(8) * 8;
    let first = u32_at(name_at)?;
    let name_bytes = if first >> 16 != 0 {
        // small element: size in the upper half, data in the next 4 bytes
        let len = (first >> 16) as usize;
        body.get(name_at + 4..name_at + 4 + len.min(4))?
    } else {
        let len = u32_at(name_at + 4)? as usize;
        body.get(name_at + 8..name_at + 8 + len)?
    };
    Some((
        String::from_utf8_lossy(name_bytes).into_owned(),
        class,
        complex,
    ))
}

/// Writes numeric arrays as an uncompressed MATLAB level-5 file (atomically), readable by
/// MATLAB, scipy.io.loadmat and [`read_pyshoe_mat`].
pub fn write_mat(path: &Path, arrays: &[(&str, MatValue)]) -> std::io::Result<()> {
    let mut buf: Vec<u8> = Vec::new();
    let mut header = format!(
        "MATLAB 5.0 MAT-file, Platform: footmark, Created by footmark-ins {}",
        env!("CARGO_PKG_VERSION")
    )
    .into_bytes();
    header.resize(116, b' ');
    buf.extend_from_slice(&header);
    buf.extend_from_slice(&[0u8; 8]);
    buf.extend_from_slice(&0x0100u16.to_le_bytes());
    buf.extend_from_slice(b"IM");
    for (name, value) in arrays {
        let (class, rows, cols, dtype, payload): (u32, usize, usize, u32, Vec<u8>) = match value {
            MatValue::Double { rows, cols, data } => (
                6,
                *rows,
                *cols,
                9,
                data.iter().flat_map(|x| x.to_le_bytes()).collect(),
            ),
            MatValue::Int64 { rows, cols, data } => (
                14,
                *rows,
                *cols,
                12,
                data.iter().flat_map(|x| x.to_le_bytes()).collect(),
            ),
        };
        if rows * cols * 8 != payload.len() {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!("array '{name}': {rows} x {cols} does not match its data"),
            ));
        }
        let mut body = Vec::new();
        sub_element(
            &mut body,
            6,
            &[class.to_le_bytes(), 0u32.to_le_bytes()].concat(),
        );
        sub_element(
            &mut body,
            5,
            &[(rows as i32).to_le_bytes(), (cols as i32).to_le_bytes()].concat(),
        );
        sub_element(&mut body, 1, name.as_bytes());
        sub_element(&mut body, dtype, &payload);
        buf.extend_from_slice(&14u32.to_le_bytes());
        buf.extend_from_slice(&(body.len() as u32).to_le_bytes());
        buf.extend_from_slice(&body);
    }
    write_atomic(path, |w| w.write_all(&buf))
}

fn sub_element(out: &mut Vec<u8>, dtype: u32, data: &[u8]) {
    out.extend_from_slice(&dtype.to_le_bytes());
    out.extend_from_slice(&(data.len() as u32).to_le_bytes());
    out.extend_from_slice(data);
    while !out.len().is_multiple_of(8) {
        out.push(0);
    }
}
