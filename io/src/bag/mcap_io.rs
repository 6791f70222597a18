//! MCAP files through the `mcap` crate: its sans-I/O linear reader (the file read in
//! pieces, one chunk decompressed at a time, chunk CRCs checked) and its writer.

use super::cdr::{
    encode_imu, encode_pose_stamped, ImuMsg, PoseMsg, IMU_ROS2MSG, POSE_STAMPED_ROS2MSG,
};
use super::{container_err, OnMessage, TopicDef};
use crate::ReadError;
use mcap::records::Record;
use mcap::sans_io::linear_reader::{LinearReadEvent, LinearReader, LinearReaderOptions};
use std::collections::HashMap;
use std::io::{Read, Write};
use std::path::Path;

/// Largest record (a chunk compressed or not) accepted \[bytes\]: rosbag2 writes chunks
/// of a few MiB; a larger length is a corrupt file, refused before any allocation.
const MAX_RECORD: usize = 256 << 20;

/// Calls `f` on every message of the MCAP file at `path` (see
/// [`super::for_each_message`]).
pub(super) fn for_each_message(
    path: &Path,
    f: &mut OnMessage<'_>,
) -> Result<Vec<TopicDef>, ReadError> {
    let mut file = std::fs::File::open(path).map_err(|e| ReadError::io(path, e))?;
    let mut reader = LinearReader::new_with_options(
        LinearReaderOptions::default()
            .with_validate_chunk_crcs(true)
            .with_prevalidate_chunk_crcs(true)
            .with_record_length_limit(MAX_RECORD)
            .with_validate_data_section_crc(true)
            .with_validate_summary_section_crc(true),
    );
    // schema id -> (name, encoding); channel id -> index in `topics`
    let mut schemas: HashMap<u16, (String, String)> = HashMap::new();
    let mut channels: HashMap<u16, usize> = HashMap::new();
    let mut topics: Vec<TopicDef> = Vec::new();
    let mut last: Option<(String, u64)> = None;
    let mut seen_header = false;
    while let Some(event) = reader.next_event() {
        let event = event.map_err(|e| container_err(path, &last, mcap_text(&e)))?;
        match event {
            LinearReadEvent::ReadRequest(need) => {
                // the reader asks for what a record's length field says: read in pieces
                // of at most 1 MiB, so that a corrupt length costs no memory the file
                // does not fill
                let n = file
                    .read(reader.insert(need.min(1 << 20)))
                    .map_err(|e| ReadError::io(path, e))?;
                reader.notify_read(n);
            }
            LinearReadEvent::Record { opcode, data } => {
                let rec = mcap::parse_record(opcode, data)
                    .map_err(|e| container_err(path, &last, mcap_text(&e)))?;
                match rec {
                    Record::Header(_) => seen_header = true,
                    Record::Schema { header, .. } => {
                        schemas.insert(header.id, (header.name, header.encoding));
                    }
                    Record::Channel(c) => {
                        if channels.contains_key(&c.id) {
                            continue;
                        }
                        let (type_name, schema_encoding) = match c.schema_id {
                            0 => (String::new(), String::new()),
                            id => schemas.get(&id).cloned().ok_or_else(|| {
                                container_err(
                                    path,
                                    &last,
                                    format!(
                                        "channel of topic '{}' names schema {id}, which the \
                                         file does not define before it",
                                        c.topic
                                    ),
                                )
                            })?,
                        };
                        channels.insert(c.id, topics.len());
                        topics.push(TopicDef {
                            name: c.topic,
                            type_name,
                            schema_encoding,
                            message_encoding: c.message_encoding,
                            count: 0,
                            first_log_ns: 0,
                            last_log_ns: 0,
                        });
                    }
                    Record::Message { header, data } => {
                        let Some(&k) = channels.get(&header.channel_id) else {
                            return Err(container_err(
                                path,
                                &last,
                                format!(
                                    "a message on channel {}, which the file does not define \
                                     before it",
                                    header.channel_id
                                ),
                            ));
                        };
                        let t = &mut topics[k];
                        let i = t.count;
                        if i == 0 {
                            t.first_log_ns = header.log_time;
                        }
                        t.first_log_ns = t.first_log_ns.min(header.log_time);
                        t.last_log_ns = t.last_log_ns.max(header.log_time);
                        t.count += 1;
                        f(&topics[k], i, header.log_time, &data[..])?;
                        last = Some((topics[k].name.clone(), i));
                    }
                    _ => {}
                }
            }
        }
    }
    if !seen_header {
        return Err(container_err(path, &last, "no MCAP header record".into()));
    }
    Ok(topics)
}

/// The text of an `mcap` error, with its source (binrw's parse errors) when it has one.
fn mcap_text(e: &mcap::McapError) -> String {
    let what = match e {
        mcap::McapError::UnexpectedEof => {
            "the file ends in the middle of a record (truncated)".to_string()
        }
        mcap::McapError::UnexpectedEoc => {
            "a chunk ends in the middle of a record (truncated or corrupt chunk)".to_string()
        }
        mcap::McapError::BadMagic => "not an MCAP file (no MCAP magic)".to_string(),
        mcap::McapError::UnsupportedCompression(c) => format!(
            "chunk compression '{c}' is not supported (footmark reads uncompressed, zstd and \
             lz4 chunks)"
        ),
        e => e.to_string(),
    };
    match std::error::Error::source(e) {
        Some(s) if !matches!(e, mcap::McapError::Io(_)) => format!("MCAP: {what}: {s}"),
        _ => format!("MCAP: {what}"),
    }
}

/// The topic, frame and type of the poses footmark writes.
pub const POSE_TOPIC: &str = "/footmark/pose";
/// The frame of the poses footmark writes (the navigation frame, z up).
pub const POSE_FRAME: &str = "map";

/// A trajectory written as an MCAP file of `geometry_msgs/msg/PoseStamped` on
/// [`POSE_TOPIC`] in frame [`POSE_FRAME`] (the navigation frame, z up), one message per
/// state (log time = stamp), uncompressed chunks, as rosbag2 stores a ROS 2 bag; written
/// front to back (no seeking), so any writer takes it.
pub struct PoseMcap<W: Write> {
    m: mcap::Writer<mcap::write::NoSeek<W>>,
    channel: u16,
    seq: u32,
    /// Whole seconds added to every time \[s since 1970\].
    origin_s: i64,
}

fn mcap_io_error(e: mcap::McapError) -> std::io::Error {
    match e {
        mcap::McapError::Io(e) => e,
        e => std::io::Error::other(e.to_string()),
    }
}

impl<W: Write> PoseMcap<W> {
    /// Starts the file (header, schema, channel) on `w`; every time \[s\] pushed is
    /// stamped `origin_s` whole seconds later (0: the times as they are).
    pub fn new(w: W, origin_s: i64) -> std::io::Result<Self> {
        let opts = mcap::WriteOptions::new()
            .compression(None)
            .profile("ros2")
            .library(concat!("footmark ", env!("CARGO_PKG_VERSION")))
            .disable_seeking(true);
        let mut m = opts
            .create(mcap::write::NoSeek::new(w))
            .map_err(mcap_io_error)?;
        let schema = m
            .add_schema(
                "geometry_msgs/msg/PoseStamped",
                "ros2msg",
                POSE_STAMPED_ROS2MSG.as_bytes(),
            )
            .map_err(mcap_io_error)?;
        let meta = std::collections::BTreeMap::new();
        let channel = m
            .add_channel(schema, POSE_TOPIC, "cdr", &meta)
            .map_err(mcap_io_error)?;
        Ok(Self {
            m,
            channel,
            seq: 0,
            origin_s,
        })
    }

    /// Writes the pose at `t` \[s\]: position \[m\] and orientation (w, x, y, z), body
    /// to navigation frame.
    pub fn push(
        &mut self,
        t: f64,
        position: [f64; 3],
        orientation: [f64; 4],
    ) -> std::io::Result<()> {
        let ns = super::seconds_to_ns(t, self.origin_s).ok_or_else(|| {
            std::io::Error::other(format!("time {t} s cannot be a ROS time stamp"))
        })?;
        let msg = PoseMsg {
            sec: ns.div_euclid(1_000_000_000) as i64,
            nsec: ns.rem_euclid(1_000_000_000) as u32,
            position,
            orientation,
        };
        let data = encode_pose_stamped(&msg, POSE_FRAME);
        let header = mcap::records::MessageHeader {
            channel_id: self.channel,
            sequence: self.seq,
            log_time: ns as u64,
            publish_time: ns as u64,
        };
        self.seq = self.seq.wrapping_add(1);
        self.m
            .write_to_known_channel(&header, &data)
            .map_err(mcap_io_error)
    }

    /// Ends the file (summary, footer) and returns the writer.
    pub fn finish(mut self) -> std::io::Result<W> {
        self.m.finish().map_err(mcap_io_error)?;
        Ok(self.m.into_inner().into_inner())
    }
}

/// Writes `log` to `w` as a ROS 2 bag in MCAP storage: one `sensor_msgs/msg/Imu` per
/// sample on `topic`, `header.frame_id` `frame_id`, stamped `origin_s` whole seconds
/// (since 1970) plus the sample's time to the nearest nanosecond (log time = stamp), in
/// chunks of about 1 MiB compressed with zstd. The samples read back (with
/// [`crate::read_bag_imu`]) at the times [`crate::bag_seconds`] gives their stamps.
pub fn write_imu_mcap<W: Write>(
    w: W,
    log: &footmark_core::ImuLog,
    topic: &str,
    frame_id: &str,
    origin_s: i64,
) -> std::io::Result<W> {
    let opts = mcap::WriteOptions::new()
        .compression(Some(mcap::Compression::Zstd))
        .profile("ros2")
        .library(concat!("footmark ", env!("CARGO_PKG_VERSION")))
        .disable_seeking(true);
    let mut m = opts
        .create(mcap::write::NoSeek::new(w))
        .map_err(mcap_io_error)?;
    let schema = m
        .add_schema("sensor_msgs/msg/Imu", "ros2msg", IMU_ROS2MSG.as_bytes())
        .map_err(mcap_io_error)?;
    let channel = m
        .add_channel(schema, topic, "cdr", &Default::default())
        .map_err(mcap_io_error)?;
    for i in 0..log.len() {
        let t = log.t()[i];
        let ns = super::seconds_to_ns(t, origin_s).ok_or_else(|| {
            std::io::Error::other(format!("time {t} s cannot be a ROS time stamp"))
        })?;
        let (a, g) = (log.accel()[i], log.gyro()[i]);
        let msg = ImuMsg {
            sec: ns.div_euclid(1_000_000_000) as i64,
            nsec: ns.rem_euclid(1_000_000_000) as u32,
            frame_id: frame_id.to_string(),
            gyro: [g.x, g.y, g.z],
            accel: [a.x, a.y, a.z],
        };
        let header = mcap::records::MessageHeader {
            channel_id: channel,
            sequence: i as u32,
            log_time: ns as u64,
            publish_time: ns as u64,
        };
        m.write_to_known_channel(&header, &encode_imu(&msg))
            .map_err(mcap_io_error)?;
    }
    m.finish().map_err(mcap_io_error)?;
    Ok(m.into_inner().into_inner())
}
