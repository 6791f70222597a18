//! IMU CSV read in pieces, in constant memory: from a file or from standard input as a
//! sensor driver writes it.
//!
//! The header and the rows are parsed by the same code as [`super::read_csv`] (same column
//! names, units, comments, delimiters, numbers bit for bit, and the same error for the same
//! defect, naming the file, the line and the column), but the samples come out in blocks
//! ([`CsvStream::next_block`]) or one line at a time ([`CsvStream::next_line`]) instead of
//! as one [`footmark_core::ImuLog`]. Only the block being parsed is held in memory.

use super::csv_imu::{is_content, parse_header, Chunk, Header};
use super::{CsvOptions, ReadError};
use nalgebra::Vector3;
use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};

/// Consecutive samples of a [`CsvStream`]: time \[s\], specific force \[m/s^2\] and angular
/// rate \[rad/s\] in the sensor frame, SI units after the header's or the options' units.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SampleBlock {
    /// Index of the first sample in the whole stream (0-based).
    pub first_index: usize,
    /// Sample times \[s\], one per sample.
    pub t: Vec<f64>,
    /// Specific force \[m/s^2\] in the body frame (sensor axes), one per sample.
    pub accel: Vec<Vector3<f64>>,
    /// Angular rate \[rad/s\] in the body frame (sensor axes), one per sample.
    pub gyro: Vec<Vector3<f64>>,
    /// Truth positions \[m\] when the file has them (NaN rows: dropouts), else empty.
    pub truth: Vec<Vector3<f64>>,
}

impl SampleBlock {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.t.len()
    }

    /// True when the block has no sample.
    pub fn is_empty(&self) -> bool {
        self.t.is_empty()
    }
}

/// Bytes of text parsed by one task of [`CsvStream::next_block`].
const TASK_BYTES: usize = 1 << 18;

/// The longest line \[bytes\] the streamed reader accepts: far beyond any CSV row of
/// IMU samples (a few hundred bytes), so that an input without line ends (or a runaway
/// writer) is an error naming its line instead of unbounded memory.
pub const MAX_LINE_BYTES: usize = 1 << 16;

fn too_long(path: &Path, line: u64) -> ReadError {
    ReadError::Line {
        path: path.to_path_buf(),
        line,
        msg: format!(
            "longer than {MAX_LINE_BYTES} bytes without a line end: not a row of IMU samples"
        ),
    }
}

/// Reads one line into `buf` (cleared first), without its end: LF, CR LF or CR alone
/// (classic Mac text), as [`super::read_csv`] reads them. `Ok(false)` at the end of the
/// input; a line over [`MAX_LINE_BYTES`] is [`too_long`] (`line`: its number). After a
/// CR the next byte is looked at (a CR LF is one line end), which on a live stream waits
/// for that byte.
fn read_line_any<R: BufRead>(
    reader: &mut R,
    buf: &mut Vec<u8>,
    path: &Path,
    line: u64,
) -> Result<bool, ReadError> {
    buf.clear();
    let mut any = false;
    loop {
        let avail = match reader.fill_buf() {
            Ok(a) => a,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(ReadError::io(path, e)),
        };
        if avail.is_empty() {
            return Ok(any);
        }
        any = true;
        match avail.iter().position(|&b| b == b'\n' || b == b'\r') {
            Some(p) => {
                let cr = avail[p] == b'\r';
                buf.extend_from_slice(&avail[..p]);
                reader.consume(p + 1);
                if buf.len() > MAX_LINE_BYTES {
                    return Err(too_long(path, line));
                }
                if cr {
                    let next = loop {
                        match reader.fill_buf() {
                            Ok(a) => break a.first().copied(),
                            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                            Err(e) => return Err(ReadError::io(path, e)),
                        }
                    };
                    if next == Some(b'\n') {
                        reader.consume(1);
                    }
                }
                return Ok(true);
            }
            None => {
                let n = avail.len();
                buf.extend_from_slice(avail);
                reader.consume(n);
                if buf.len() > MAX_LINE_BYTES {
                    return Err(too_long(path, line));
                }
            }
        }
    }
}

/// A CSV of IMU samples read piece by piece: the text behind a [`CsvStream`].
struct TextStream<R> {
    path: PathBuf,
    reader: R,
    header: Header,
    rate_hz: Option<f64>,
    /// Line number of the next line to read (1-based).
    next_line: u64,
    /// Samples returned so far.
    samples: usize,
    prev_t: Option<f64>,
    /// Reused line buffer ([`CsvStream::next_line`]).
    bytes: Vec<u8>,
    /// The text after the last newline of the previous block ([`CsvStream::next_block`]).
    carry: Vec<u8>,
    eof: bool,
}

impl TextStream<BufReader<std::fs::File>> {
    fn open(path: &Path, opts: &CsvOptions) -> Result<Self, ReadError> {
        if is_cr_only(path)? {
            return Err(ReadError::BareCr {
                path: path.to_path_buf(),
            });
        }
        match super::layout_of(path, opts)? {
            super::Layout::Plain => {}
            layout => {
                return Err(ReadError::VendorLayout {
                    path: path.to_path_buf(),
                    layout: layout.name(),
                })
            }
        }
        let f = std::fs::File::open(path).map_err(|e| ReadError::io(path, e))?;
        Self::new(path, BufReader::with_capacity(1 << 20, f), opts)
    }
}

impl<R: BufRead> TextStream<R> {
    fn new(path: &Path, mut reader: R, opts: &CsvOptions) -> Result<Self, ReadError> {
        super::csv_imu::check_rate_option(path, opts)?;
        let mut bytes = Vec::new();
        let mut line = 0u64;
        let (header_line, header) = loop {
            if !read_line_any(&mut reader, &mut bytes, path, line + 1)? {
                return Err(ReadError::Empty {
                    path: path.to_path_buf(),
                });
            }
            line += 1;
            if line == 1 {
                if let Some(kind) = crate::bag::kind_of_first_line(&bytes) {
                    return Err(crate::bag::bag_err(
                        path,
                        String::new(),
                        format!(
                            "a {} is not CSV text: it is not read line by line (--stream); \
                             given as a file without --stream, it is streamed in blocks",
                            kind.name()
                        ),
                    ));
                }
            }
            let text = utf8(path, line, &bytes)?;
            let l = if line == 1 {
                text.strip_prefix('\u{feff}').unwrap_or(text)
            } else {
                text
            };
            if is_content(l) {
                break (line, l.to_string());
            }
        };
        // a vendor's export told by its first line (the whole-file reader reads it)
        match super::vendor::detect(&header, opts) {
            super::Layout::Plain | super::Layout::PyshoeMat => {}
            layout => {
                return Err(ReadError::VendorLayout {
                    path: path.to_path_buf(),
                    layout: layout.name(),
                })
            }
        }
        let header = parse_header(path, header_line, &header, opts)?;
        Ok(Self {
            path: path.to_path_buf(),
            reader,
            header,
            rate_hz: opts.rate_hz,
            next_line: header_line + 1,
            samples: 0,
            prev_t: None,
            bytes: Vec::new(),
            carry: Vec::new(),
            eof: false,
        })
    }

    /// The file's name as errors give it.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// True when the file has truth positions (px, py, pz).
    pub fn has_truth(&self) -> bool {
        self.header.truth
    }

    /// Samples returned so far.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// The next block of about `bytes` bytes of text (do not mix with
    /// [`CsvStream::next_line`] on one stream) (whole lines; parsed on rayon's
    /// threads in pieces of 256 KiB), or `None` at the end of the input. A block may hold
    /// no sample (comment lines only). The first defect in file order is reported, as
    /// [`super::read_csv`] reports it. After the end, call [`CsvStream::finish`].
    pub fn next_block(&mut self, bytes: usize) -> Result<Option<SampleBlock>, ReadError> {
        if self.eof {
            return Ok(None);
        }
        // whole lines: read about `bytes`, keep what follows the last newline for the next
        // block (no per-line read calls)
        let mut text = std::mem::take(&mut self.carry);
        text.reserve(bytes.saturating_sub(text.len()) + 1);
        loop {
            let want = match bytes.saturating_sub(text.len()) {
                0 => bytes.max(1),
                n => n,
            } as u64;
            let n = (&mut self.reader)
                .take(want)
                .read_to_end(&mut text)
                .map_err(|e| ReadError::io(&self.path, e))?;
            if n == 0 {
                self.eof = true;
                break;
            }
            let last_end = text.iter().rposition(|&b| b == b'\n');
            let tail = last_end.map_or(text.len(), |i| text.len() - i - 1);
            if tail > MAX_LINE_BYTES {
                let head = last_end.map_or(0, |i| i + 1);
                let ends = text[..head].iter().filter(|&&b| b == b'\n').count() as u64;
                return Err(too_long(&self.path, self.next_line + ends));
            }
            if text.len() >= bytes && last_end.is_some() {
                break;
            }
        }
        if !self.eof {
            let cut = text.iter().rposition(|&b| b == b'\n').map_or(0, |i| i + 1);
            self.carry = text.split_off(cut);
        }
        if text.is_empty() {
            return Ok(None);
        }
        let text = match String::from_utf8(text) {
            Ok(t) => t,
            Err(e) => {
                let bad = e.utf8_error().valid_up_to();
                let b = e.as_bytes();
                let ends = b[..bad].iter().filter(|&&c| c == b'\n').count() as u64;
                let col = bad
                    - b[..bad]
                        .iter()
                        .rposition(|&c| c == b'\n')
                        .map_or(0, |i| i + 1);
                return Err(utf8_error(&self.path, self.next_line + ends, col));
            }
        };
        let pieces = crate::csv_imu::split_lines(&text, TASK_BYTES, self.next_line);
        self.next_line += text.bytes().filter(|&b| b == b'\n').count() as u64;
        let ctx = self.header.rows(&self.path);
        let parsed: Vec<Chunk> = if pieces.len() == 1 {
            vec![ctx.parse_rows(pieces[0].0, pieces[0].1)]
        } else {
            use rayon::prelude::*;
            pieces
                .par_iter()
                .map(|&(p, line)| ctx.parse_rows(p, line))
                .collect()
        };
        let mut out = SampleBlock {
            first_index: self.samples,
            ..SampleBlock::default()
        };
        for c in parsed {
            self.take(c, &mut out)?;
        }
        Ok(Some(out))
    }

    /// The next sample, read line by line (comment and blank lines skipped), or `None`
    /// at the end of the input: for a live sensor stream, where a block would wait for
    /// more lines than have been written.
    pub fn next_line(&mut self) -> Result<Option<SampleBlock>, ReadError> {
        loop {
            if self.eof {
                return Ok(None);
            }
            let line = self.next_line;
            if !read_line_any(&mut self.reader, &mut self.bytes, &self.path, line)? {
                self.eof = true;
                return Ok(None);
            }
            self.next_line += 1;
            let bytes = std::mem::take(&mut self.bytes);
            let text = utf8(&self.path, line, &bytes)?;
            let l = text;
            if !is_content(l) {
                self.bytes = bytes;
                continue;
            }
            let c = self.header.rows(&self.path).parse_rows(l, line);
            let mut out = SampleBlock {
                first_index: self.samples,
                ..SampleBlock::default()
            };
            self.take(c, &mut out)?;
            self.bytes = bytes;
            return Ok(Some(out));
        }
    }

    /// Checks the end of the input as [`super::read_csv`] checks a whole file: no data
    /// row is [`ReadError::Empty`], a single one too few samples.
    pub fn finish(&self) -> Result<(), ReadError> {
        match self.samples {
            0 => Err(ReadError::Empty {
                path: self.path.clone(),
            }),
            1 => Err(ReadError::Invalid {
                path: self.path.clone(),
                cause: footmark_core::ImuError::TooFewSamples(1),
            }),
            _ => Ok(()),
        }
    }

    /// Appends the rows of `c` to `out` after the checks across pieces (time order), in
    /// the order [`super::read_csv`] makes them.
    fn take(&mut self, c: Chunk, out: &mut SampleBlock) -> Result<(), ReadError> {
        let ctx = self.header.rows(&self.path);
        if let (Some(prev), Some(&first)) = (self.prev_t, c.t.first()) {
            if self.header.has_time && first <= prev {
                return Err(ctx.time_error(c.first_row_line, first, prev));
            }
        }
        if let Some(e) = c.error {
            return Err(e);
        }
        let start = self.samples;
        if self.header.has_time {
            out.t.extend_from_slice(&c.t);
        } else {
            // the batch reader's numbering: sample i at i / rate
            let rate = self.rate_hz.unwrap_or(1.0);
            out.t
                .extend((0..c.t.len()).map(|i| (start + i) as f64 / rate));
        }
        self.samples += c.t.len();
        if let Some(&last) = out.t.last() {
            self.prev_t = Some(last);
        }
        // a truth row is all NaN (a dropout) or finite, as ImuLog checks it
        if let Some(i) = c
            .pos
            .iter()
            .position(|p| p.iter().any(|x| x.is_nan()) && !p.iter().all(|x| x.is_nan()))
        {
            let value = c.pos[i]
                .iter()
                .copied()
                .find(|x| !x.is_finite())
                .unwrap_or(f64::NAN);
            return Err(ReadError::Invalid {
                path: self.path.clone(),
                cause: footmark_core::ImuError::NonFinite {
                    index: start + i,
                    channel: "truth",
                    value,
                },
            });
        }
        out.accel.extend_from_slice(&c.acc);
        out.gyro.extend_from_slice(&c.gyr);
        out.truth.extend_from_slice(&c.pos);
        Ok(())
    }
}

/// IMU samples read piece by piece, in constant memory (see the module documentation):
/// the rows of a CSV, or the Imu messages of a ROS bag ([`crate::BagStream`]).
pub struct CsvStream<R> {
    src: Src<R>,
}

/// What a [`CsvStream`] reads.
enum Src<R> {
    Text(TextStream<R>),
    Bag(crate::BagStream),
}

impl CsvStream<BufReader<std::fs::File>> {
    /// Opens `path` and parses its header. A ROS bag ([`crate::bag_kind`]) is streamed
    /// message by message ([`crate::BagStream`], its topic and clock from `opts.topic` and
    /// `opts.bag_time`). A vendor's export ([`super::Layout`]) is refused
    /// ([`ReadError::VendorLayout`]): [`super::read_csv`] reads it whole.
    pub fn open(path: &Path, opts: &CsvOptions) -> Result<Self, ReadError> {
        if super::bag_kind(path).is_some() {
            let b = crate::BagStream::open(path, opts.topic.as_deref(), opts.bag_time)?;
            return Ok(Self { src: Src::Bag(b) });
        }
        Ok(Self {
            src: Src::Text(TextStream::open(path, opts)?),
        })
    }
}

impl CsvStream<BufReader<Box<dyn Read + Send>>> {
    /// A stream over any reader (standard input: `Box::new(std::io::stdin())`), with a
    /// small buffer so that lines are parsed as they arrive.
    pub fn from_reader(
        path: &Path,
        reader: Box<dyn Read + Send>,
        opts: &CsvOptions,
    ) -> Result<Self, ReadError> {
        Self::new(path, BufReader::with_capacity(1 << 16, reader), opts)
    }
}

impl<R: BufRead> CsvStream<R> {
    /// A CSV stream over `reader`, named `path` in errors (`-` or `<stdin>` for standard
    /// input); reads up to and including the header line.
    pub fn new(path: &Path, reader: R, opts: &CsvOptions) -> Result<Self, ReadError> {
        Ok(Self {
            src: Src::Text(TextStream::new(path, reader, opts)?),
        })
    }

    /// The file's name as errors give it.
    pub fn path(&self) -> &Path {
        match &self.src {
            Src::Text(s) => s.path(),
            Src::Bag(b) => b.path(),
        }
    }

    /// True when the file has truth positions (px, py, pz); never for a bag.
    pub fn has_truth(&self) -> bool {
        match &self.src {
            Src::Text(s) => s.has_truth(),
            Src::Bag(_) => false,
        }
    }

    /// Samples returned so far.
    pub fn samples(&self) -> usize {
        match &self.src {
            Src::Text(s) => s.samples(),
            Src::Bag(b) => b.samples(),
        }
    }

    /// The next block of about `bytes` bytes of text (do not mix with
    /// [`CsvStream::next_line`] on one stream) (whole lines; parsed on rayon's
    /// threads in pieces of 256 KiB), or `None` at the end of the input. A block may hold
    /// no sample (comment lines only). The first defect in file order is reported, as
    /// [`super::read_csv`] reports it. After the end, call [`CsvStream::finish`]. A bag's
    /// blocks are of [`crate::BAG_BLOCK_SAMPLES`] samples, whatever `bytes`.
    pub fn next_block(&mut self, bytes: usize) -> Result<Option<SampleBlock>, ReadError> {
        match &mut self.src {
            Src::Text(s) => s.next_block(bytes),
            Src::Bag(b) => b.next_block(),
        }
    }

    /// The next sample, read line by line (comment and blank lines skipped), or `None`
    /// at the end of the input: for a live sensor stream, where a block would wait for
    /// more lines than have been written. A bag gives its blocks
    /// ([`CsvStream::next_block`]).
    pub fn next_line(&mut self) -> Result<Option<SampleBlock>, ReadError> {
        match &mut self.src {
            Src::Text(s) => s.next_line(),
            Src::Bag(b) => b.next_block(),
        }
    }

    /// Checks the end of the input as [`super::read_csv`] checks a whole file: no data
    /// row is [`ReadError::Empty`], a single one too few samples.
    pub fn finish(&self) -> Result<(), ReadError> {
        match &self.src {
            Src::Text(s) => s.finish(),
            Src::Bag(b) => b.finish(),
        }
    }

    /// The findings of the reading once the end is reached (a bag's clocks that
    /// disagree: [`crate::read_bag_imu`]'s findings); none for a CSV.
    pub fn findings(&self) -> Vec<footmark_core::imu::Finding> {
        match &self.src {
            Src::Text(_) => Vec::new(),
            Src::Bag(b) => b.findings(),
        }
    }

    /// What was read of a bag ([`crate::BagStream::report`]), once its end is reached.
    pub fn bag_report(&self) -> Option<crate::BagReport> {
        match &self.src {
            Src::Text(_) => None,
            Src::Bag(b) => b.report(),
        }
    }

    /// A bag's time origin ([`crate::BagStream::time_origin_s`]); `None` for a CSV.
    pub fn time_origin_s(&self) -> Option<i64> {
        match &self.src {
            Src::Text(_) => None,
            Src::Bag(b) => Some(b.time_origin_s()),
        }
    }

    /// The most samples decoded ahead of the caller (a bag: at most three blocks of
    /// [`crate::BAG_BLOCK_SAMPLES`]); 0 for a CSV, whose rows are parsed when asked for.
    pub fn buffered_peak(&self) -> usize {
        match &self.src {
            Src::Text(_) => 0,
            Src::Bag(b) => b.buffered_peak(),
        }
    }
}

/// Whether the text file `path` ends some of its lines in CR alone (classic Mac text, or
/// a mix of CR, LF and CRLF): such files are read whole ([`crate::read_csv`] handles
/// them), not streamed, whose lines end at LF. One pass over the file's bytes.
pub fn is_cr_only(path: &Path) -> Result<bool, ReadError> {
    use std::io::Read as _;
    let mut f = std::fs::File::open(path).map_err(|e| ReadError::io(path, e))?;
    let mut buf = vec![0u8; 1 << 20];
    let mut cr_last = false; // the previous buffer ended in CR
    loop {
        let n = f.read(&mut buf).map_err(|e| ReadError::io(path, e))?;
        if n == 0 {
            return Ok(cr_last);
        }
        let b = &buf[..n];
        if cr_last && b[0] != b'\n' {
            return Ok(true);
        }
        let mut i = 0;
        while let Some(p) = b[i..].iter().position(|&c| c == b'\r') {
            let k = i + p;
            if k + 1 < n && b[k + 1] != b'\n' {
                return Ok(true);
            }
            i = k + 1;
        }
        cr_last = b[n - 1] == b'\r';
    }
}

/// Invalid UTF-8 at byte `col` (0-based) of line `line`.
fn utf8_error(path: &Path, line: u64, col: usize) -> ReadError {
    ReadError::Line {
        path: path.to_path_buf(),
        line,
        msg: format!("byte {}: not valid UTF-8 text", col + 1),
    }
}

fn utf8<'a>(path: &Path, line: u64, b: &'a [u8]) -> Result<&'a str, ReadError> {
    std::str::from_utf8(b).map_err(|e| utf8_error(path, line, e.valid_up_to()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn csv(n: usize) -> String {
        let mut s = String::from("# comment\n\nt [ms],ax,ay,az,gx,gy,gz\n");
        for k in 0..n {
            if k % 37 == 3 {
                s.push_str("# note\n");
            }
            let x = (k as f64 * 0.37).sin();
            s.push_str(&format!(
                "{},{x},{},9.81,{},0.001,-0.002\r\n",
                k * 5,
                -x,
                x * 1e-3
            ));
        }
        s
    }

    fn read_all(text: &str, block: Option<usize>) -> Result<SampleBlock, ReadError> {
        let r: Box<dyn Read + Send> = Box::new(std::io::Cursor::new(text.as_bytes().to_vec()));
        let mut s = CsvStream::from_reader(Path::new("x.csv"), r, &CsvOptions::default())?;
        let mut all = SampleBlock::default();
        loop {
            let b = match block {
                Some(n) => s.next_block(n)?,
                None => s.next_line()?,
            };
            let Some(b) = b else { break };
            assert_eq!(b.first_index, all.len());
            all.t.extend(b.t);
            all.accel.extend(b.accel);
            all.gyro.extend(b.gyro);
        }
        s.finish()?;
        Ok(all)
    }

    #[test]
    fn blocks_and_lines_give_the_batch_reader_samples_bit_for_bit() {
        let text = csv(3000);
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("x.csv");
        std::fs::write(&p, &text).unwrap();
        let log = super::super::read_csv(&p, &CsvOptions::default()).unwrap();
        for block in [Some(1), Some(100), Some(4096), Some(1 << 30), None] {
            let s = read_all(&text, block).unwrap();
            assert_eq!(s.t, log.t(), "{block:?}");
            assert_eq!(s.accel, log.accel());
            assert_eq!(s.gyro, log.gyro());
        }
    }

    #[test]
    fn defects_are_reported_as_the_batch_reader_reports_them() {
        let good = csv(500);
        let mut lines: Vec<String> = good.lines().map(String::from).collect();
        // a step back in time, then a bad cell later
        lines[200] = "5,0,0,9.81,0,0,0".into();
        lines[300] = "9999999,0,zz,9.81,0,0,0".into();
        let text = lines.join("\n") + "\n";
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("x.csv");
        std::fs::write(&p, &text).unwrap();
        let want = super::super::read_csv(&p, &CsvOptions::default())
            .unwrap_err()
            .to_string()
            .replace(&format!("{}/", d.path().display()), "");
        assert!(want.contains("line 201"), "{want}");
        for block in [Some(1), Some(64), Some(1 << 20), None] {
            assert_eq!(read_all(&text, block).unwrap_err().to_string(), want);
        }
        for (text, want) in [
            ("", "x.csv: the file is empty"),
            ("t,ax,ay,az,gx,gy,gz\n", "x.csv: the file is empty"),
            (
                "t,ax,ay,az,gx,gy,gz\n0,0,0,0,0,0,0\n",
                "x.csv: at least 2 samples are needed, found 1",
            ),
        ] {
            assert_eq!(read_all(text, Some(10)).unwrap_err().to_string(), want);
        }
    }
}
