//! ROS 1 bags (format 2.0), read by hand: no maintained Rust crate reads them.
//!
//! The format (ROS wiki, "Bags/Format/2.0"): the line `#ROSBAG V2.0`, then records, each
//! a header (u32 length, then fields `u32 length, name=value`) and data (u32 length,
//! bytes), little-endian. The header's `op` field names the record: 0x03 bag header,
//! 0x05 chunk (its data: more records, compressed as its `compression` field says),
//! 0x07 connection (`conn` id and `topic`; its data: the connection header, with the
//! message `type`), 0x02 message data (`conn`, `time`: u32 s then u32 ns), 0x04 index
//! data and 0x06 chunk info (skipped). The file is read front to back, one chunk in
//! memory at a time.

use super::{container_err, OnMessage, TopicDef};
use crate::ReadError;
use std::collections::HashMap;
use std::io::Read;
use std::path::Path;

/// The first line of a ROS 1 bag, format 2.0.
pub(super) const MAGIC: &[u8] = b"#ROSBAG V2.0\n";

/// Largest record (header or data) accepted \[bytes\]: rosbag's chunks are about 768 KiB;
/// beyond this a length field is corrupt.
const MAX_RECORD: u32 = 1 << 30;

/// Why the file stopped being readable, and where.
struct Broken(String);

/// A record: its header fields (name -> value bytes) and its data.
type Record = (HashMap<String, Vec<u8>>, Vec<u8>);

/// The fields of a record header (name -> value bytes).
fn fields(header: &[u8]) -> Result<HashMap<String, Vec<u8>>, Broken> {
    let mut out = HashMap::new();
    let mut at = 0usize;
    while at < header.len() {
        let Some(len) = header.get(at..at + 4) else {
            return Err(Broken("a record header ends inside a field length".into()));
        };
        let len = u32::from_le_bytes(len.try_into().expect("4 bytes")) as usize;
        let Some(field) = header.get(at + 4..at + 4 + len) else {
            return Err(Broken(
                "a record header field runs past the end of its header".into(),
            ));
        };
        let Some(eq) = field.iter().position(|&b| b == b'=') else {
            return Err(Broken("a record header field has no '='".into()));
        };
        out.insert(
            String::from_utf8_lossy(&field[..eq]).into_owned(),
            field[eq + 1..].to_vec(),
        );
        at += 4 + len;
    }
    Ok(out)
}

fn u32_field(f: &HashMap<String, Vec<u8>>, name: &str) -> Result<u32, Broken> {
    f.get(name)
        .and_then(|v| v.as_slice().try_into().ok())
        .map(u32::from_le_bytes)
        .ok_or_else(|| Broken(format!("a record without a 4-byte '{name}' field")))
}

/// One record read from `r`: its header fields and data, or `None` at a clean end.
fn record<R: Read>(r: &mut R) -> Result<Option<Record>, Broken> {
    let mut len = [0u8; 4];
    match read_full(r, &mut len)? {
        0 => return Ok(None),
        4 => {}
        _ => {
            return Err(Broken(
                "the file ends inside a record length (truncated)".into(),
            ))
        }
    }
    let header = block(r, u32::from_le_bytes(len), "record header")?;
    let f = fields(&header)?;
    match read_full(r, &mut len)? {
        4 => {}
        _ => {
            return Err(Broken(
                "the file ends before a record's data (truncated)".into(),
            ))
        }
    }
    let data = block(r, u32::from_le_bytes(len), "record data")?;
    Ok(Some((f, data)))
}

/// Reads up to `buf.len()` bytes (fewer only at the end).
fn read_full<R: Read>(r: &mut R, buf: &mut [u8]) -> Result<usize, Broken> {
    let mut n = 0;
    while n < buf.len() {
        match r.read(&mut buf[n..]) {
            Ok(0) => break,
            Ok(k) => n += k,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(Broken(format!("cannot read: {e}"))),
        }
    }
    Ok(n)
}

fn block<R: Read>(r: &mut R, len: u32, what: &str) -> Result<Vec<u8>, Broken> {
    if len > MAX_RECORD {
        return Err(Broken(format!(
            "a {what} of {len} bytes (corrupt length: more than {MAX_RECORD})"
        )));
    }
    let mut b = Vec::new();
    let n = r
        .take(len as u64)
        .read_to_end(&mut b)
        .map_err(|e| Broken(format!("cannot read: {e}")))?;
    if n != len as usize {
        return Err(Broken(format!(
            "the file ends inside a {what} ({n} of {len} bytes; truncated)"
        )));
    }
    Ok(b)
}

/// What the reader keeps between records.
struct State<'f> {
    conns: HashMap<u32, usize>,
    topics: Vec<TopicDef>,
    last: Option<(String, u64)>,
    f: &'f mut OnMessage<'f>,
}

impl State<'_> {
    /// Handles one record (a chunk: each record inside it).
    fn handle(
        &mut self,
        path: &Path,
        f: HashMap<String, Vec<u8>>,
        data: Vec<u8>,
        in_chunk: bool,
    ) -> Result<(), ReadError> {
        let broken =
            |s: &Self, b: Broken| container_err(path, &s.last, format!("ROS 1 bag: {}", b.0));
        let op = f.get("op").and_then(|v| v.first().copied());
        match op {
            Some(0x05) if !in_chunk => {
                let compression = f
                    .get("compression")
                    .map(|c| String::from_utf8_lossy(c).into_owned())
                    .unwrap_or_default();
                let inner: Vec<u8> = match compression.as_str() {
                    "none" => data,
                    "lz4" => {
                        let mut out = Vec::new();
                        lz4::Decoder::new(&data[..])
                            .and_then(|mut d| d.read_to_end(&mut out))
                            .map_err(|e| {
                                broken(
                                    self,
                                    Broken(format!("an lz4 chunk does not decompress: {e}")),
                                )
                            })?;
                        out
                    }
                    other => {
                        return Err(broken(
                            self,
                            Broken(format!(
                                "chunk compression '{other}' is not supported (footmark reads \
                                 uncompressed and lz4 chunks: `rosbag decompress` the bag, or \
                                 `rosbag compress --lz4` it)"
                            )),
                        ))
                    }
                };
                let mut r = &inner[..];
                loop {
                    match record(&mut r) {
                        Ok(Some((f, d))) => self.handle(path, f, d, true)?,
                        Ok(None) => break,
                        Err(b) => return Err(broken(self, Broken(format!("in a chunk: {}", b.0)))),
                    }
                }
                Ok(())
            }
            Some(0x07) => {
                let conn = u32_field(&f, "conn").map_err(|b| broken(self, b))?;
                if self.conns.contains_key(&conn) {
                    return Ok(());
                }
                let topic = f
                    .get("topic")
                    .map(|t| String::from_utf8_lossy(t).into_owned())
                    .unwrap_or_default();
                let ch = fields(&data).map_err(|b| broken(self, b))?;
                let type_name = ch
                    .get("type")
                    .map(|t| String::from_utf8_lossy(t).into_owned())
                    .unwrap_or_default();
                self.conns.insert(conn, self.topics.len());
                self.topics.push(TopicDef {
                    name: topic,
                    type_name,
                    schema_encoding: "ros1msg".into(),
                    message_encoding: "ros1".into(),
                    count: 0,
                    first_log_ns: 0,
                    last_log_ns: 0,
                });
                Ok(())
            }
            Some(0x02) => {
                let conn = u32_field(&f, "conn").map_err(|b| broken(self, b))?;
                let time = f
                    .get("time")
                    .and_then(|v| <[u8; 8]>::try_from(v.as_slice()).ok())
                    .ok_or_else(|| {
                        broken(self, Broken("a message without an 8-byte 'time'".into()))
                    })?;
                let sec = u32::from_le_bytes(time[..4].try_into().expect("4")) as u64;
                let nsec = u32::from_le_bytes(time[4..].try_into().expect("4")) as u64;
                let log_ns = sec * 1_000_000_000 + nsec;
                let Some(&k) = self.conns.get(&conn) else {
                    return Err(broken(
                        self,
                        Broken(format!(
                            "a message on connection {conn}, which the bag does not define before it"
                        )),
                    ));
                };
                let t = &mut self.topics[k];
                let i = t.count;
                if i == 0 {
                    t.first_log_ns = log_ns;
                }
                t.first_log_ns = t.first_log_ns.min(log_ns);
                t.last_log_ns = t.last_log_ns.max(log_ns);
                t.count += 1;
                (self.f)(&self.topics[k], i, log_ns, &data)?;
                self.last = Some((self.topics[k].name.clone(), i));
                Ok(())
            }
            // bag header, index data, chunk info: nothing to read
            Some(0x03 | 0x04 | 0x06) => Ok(()),
            Some(op) => Err(broken(
                self,
                Broken(format!("a record of unknown op {op:#04x}")),
            )),
            None => Err(broken(
                self,
                Broken("a record without an 'op' field".into()),
            )),
        }
    }
}

/// Calls `f` on every message of the ROS 1 bag at `path` (see
/// [`super::for_each_message`]).
pub(super) fn for_each_message(
    path: &Path,
    f: &mut OnMessage<'_>,
) -> Result<Vec<TopicDef>, ReadError> {
    let file = std::fs::File::open(path).map_err(|e| ReadError::io(path, e))?;
    let mut r = std::io::BufReader::with_capacity(1 << 20, file);
    let mut magic = [0u8; 13];
    let n = read_full(&mut r, &mut magic).map_err(|b| container_err(path, &None, b.0))?;
    if magic[..n] != *MAGIC {
        return Err(container_err(
            path,
            &None,
            "ROS 1 bag: no '#ROSBAG V2.0' line at the start (not a ROS 1 bag of format 2.0)".into(),
        ));
    }
    let mut s = State {
        conns: HashMap::new(),
        topics: Vec::new(),
        last: None,
        f,
    };
    loop {
        match record(&mut r) {
            Ok(Some((fields, data))) => s.handle(path, fields, data, false)?,
            Ok(None) => break,
            Err(b) => return Err(container_err(path, &s.last, format!("ROS 1 bag: {}", b.0))),
        }
    }
    Ok(s.topics)
}
