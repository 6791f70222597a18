//! ROS bags as IMU recordings: ROS 2 MCAP (rosbag2's default storage),
//! `sensor_msgs/msg/Imu` in CDR, and ROS 1 bags (format 2.0), `sensor_msgs/Imu` (see
//! docs/bags.md).
//!
//! The container is read by the maintained `mcap` crate, streamed (one chunk in memory
//! at a time); the messages footmark needs are decoded by hand (`cdr`). The reader
//! passes over the file twice: once to list the topics (type, count, rate, span), once
//! to decode the chosen Imu topic: into an [`ImuLog`] ([`read_bag_imu`], the samples
//! held), or block by block in constant memory ([`BagStream`], what `footmark ins`
//! streams, through [`crate::CsvStream::open`]).
//!
//! Time: `header.stamp` by default ([`BagTime::Stamp`]) or the bag's log time
//! ([`BagTime::Log`]), in s relative to the first message's whole second (so that an
//! f64 keeps the nanoseconds; the origin is reported, [`BagReport::time_origin_s`]).
//! Frames: the message's `header.frame_id` (reported), nothing rotated. Units: as
//! `sensor_msgs/Imu` defines them, m/s^2 (`linear_acceleration`, gravity included) and
//! rad/s (`angular_velocity`). The orientation and the covariances are not read.

pub(crate) mod cdr;
mod folder;
mod mcap_io;
mod ros1;

pub use mcap_io::{write_imu_mcap, PoseMcap, POSE_FRAME, POSE_TOPIC};

use crate::ReadError;
use footmark_core::imu::{Finding, FindingKind};
use footmark_core::ImuLog;
use nalgebra::Vector3;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc::{sync_channel, Receiver, SyncSender};
use std::sync::Arc;

/// Which clock a bag's samples are timed by (`--time`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BagTime {
    /// `header.stamp` of each message (the driver's time of the sample).
    #[default]
    Stamp,
    /// The time the recorder logged the message (arrival at the recorder).
    Log,
}

impl BagTime {
    /// `stamp` or `log`.
    pub fn name(self) -> &'static str {
        match self {
            BagTime::Stamp => "stamp",
            BagTime::Log => "log",
        }
    }
}

/// The kind of a bag file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BagKind {
    /// ROS 2 bag in MCAP storage (`.mcap`, or the MCAP magic).
    Mcap,
    /// ROS 1 bag, format 2.0 (`.bag`, or its `#ROSBAG V2.0` line).
    Ros1,
    /// ROS 2 bag in SQLite storage (a `.db3` file, or a bag folder whose
    /// `metadata.yaml` names sqlite3 storage).
    Sqlite,
}

impl BagKind {
    /// The container's name in messages and in `footmark info`.
    pub fn name(self) -> &'static str {
        match self {
            BagKind::Mcap => "ROS 2 bag (MCAP)",
            BagKind::Ros1 => "ROS 1 bag (format 2.0)",
            BagKind::Sqlite => "ROS 2 bag (SQLite)",
        }
    }
}

/// The MCAP magic at the start of the file.
const MCAP_MAGIC: &[u8] = b"\x89MCAP0\r\n";

/// The kind of bag at `path`, if it is one: by its extension, else by its first bytes.
pub fn bag_kind(path: &Path) -> Option<BagKind> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase());
    if path.is_dir() {
        return match folder::folder(path).ok()?.storage.as_str() {
            "mcap" => Some(BagKind::Mcap),
            _ => Some(BagKind::Sqlite),
        };
    }
    match ext.as_deref() {
        Some("mcap") => return Some(BagKind::Mcap),
        Some("bag") => return Some(BagKind::Ros1),
        Some("db3") => return Some(BagKind::Sqlite),
        _ => {}
    }
    use std::io::Read;
    let mut head = Vec::with_capacity(16);
    let f = std::fs::File::open(path).ok()?;
    f.take(16).read_to_end(&mut head).ok()?;
    if head.starts_with(MCAP_MAGIC) {
        Some(BagKind::Mcap)
    } else if head.starts_with(ros1::MAGIC) {
        Some(BagKind::Ros1)
    } else if head.starts_with(b"SQLite format 3\0") {
        Some(BagKind::Sqlite)
    } else {
        None
    }
}

/// The kind of bag whose first line (up to its first CR or LF, without it) is `line`:
/// what a text reader sees of a bag given as a stream.
pub(crate) fn kind_of_first_line(line: &[u8]) -> Option<BagKind> {
    if line.starts_with(&MCAP_MAGIC[..6]) {
        Some(BagKind::Mcap)
    } else if line.starts_with(b"#ROSBAG V") {
        Some(BagKind::Ros1)
    } else if line.starts_with(b"SQLite format 3\0") {
        Some(BagKind::Sqlite)
    } else {
        None
    }
}

/// A topic of a bag as `footmark info` lists it. Times are the bag's log times.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TopicInfo {
    /// The topic's name (`/imu/data`).
    pub topic: String,
    /// The message type (`sensor_msgs/msg/Imu`).
    #[serde(rename = "type")]
    pub type_name: String,
    /// Messages.
    pub count: u64,
    /// Messages per second over the span (0 with fewer than two) \[Hz\].
    pub rate_hz: f64,
    /// Log time of the first message, since 1970 \[s\] (0 without messages).
    pub start_s: f64,
    /// Log time of the last message minus the first's \[s\].
    pub span_s: f64,
}

/// What was read from a bag, for `footmark info` (`"bag"` in `--json`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct BagReport {
    /// The container ([`BagKind::name`]).
    pub container: String,
    /// Every topic of the bag.
    pub topics: Vec<TopicInfo>,
    /// The Imu topic read.
    pub topic: String,
    /// Its `header.frame_id` (of the first message).
    pub frame_id: String,
    /// The clock the samples are timed by.
    pub time: BagTime,
    /// The whole second subtracted from every time (since 1970, on that clock) \[s\].
    pub time_origin_s: i64,
    /// Log time minus `header.stamp`, smallest and largest over the messages \[s\].
    pub log_minus_stamp_s: [f64; 2],
    /// What of each message is not read.
    pub ignored: &'static str,
}

/// The Imu type names of ROS 2 and ROS 1.
fn is_imu_type(t: &str) -> bool {
    matches!(t, "sensor_msgs/msg/Imu" | "sensor_msgs/Imu")
}

/// A topic of a bag as its container declares it.
#[derive(Debug, Clone)]
pub(crate) struct TopicDef {
    pub(crate) name: String,
    pub(crate) type_name: String,
    /// How the schema is written (`ros2msg`, `ros2idl`, `ros1msg`).
    pub(crate) schema_encoding: String,
    /// How the messages are serialized (`cdr`, `ros1`).
    pub(crate) message_encoding: String,
    pub(crate) count: u64,
    pub(crate) first_log_ns: u64,
    pub(crate) last_log_ns: u64,
}

impl TopicDef {
    fn info(&self) -> TopicInfo {
        let span = self.last_log_ns.saturating_sub(self.first_log_ns) as f64 * 1e-9;
        TopicInfo {
            topic: self.name.clone(),
            type_name: self.type_name.clone(),
            count: self.count,
            rate_hz: if self.count > 1 && span > 0.0 {
                (self.count - 1) as f64 / span
            } else {
                0.0
            },
            start_s: self.first_log_ns as f64 * 1e-9,
            span_s: span,
        }
    }

    /// The wire format of the topic's messages, or why it cannot be read.
    fn wire(&self) -> Result<cdr::Wire, String> {
        match (
            self.schema_encoding.as_str(),
            self.message_encoding.as_str(),
        ) {
            ("ros2msg" | "ros2idl" | "", "cdr") => Ok(cdr::Wire::Cdr),
            ("ros1msg" | "", "ros1") => Ok(cdr::Wire::Ros1),
            (s, m) => Err(format!(
                "schema encoding '{s}', message encoding '{m}': footmark reads ROS 2 CDR \
                 messages (schema ros2msg or ros2idl, messages cdr) and ROS 1 messages"
            )),
        }
    }
}

/// What is called on each message of a bag: its topic, its index in the topic, its log
/// time \[ns since 1970\] and its bytes.
pub(crate) type OnMessage<'a> = dyn FnMut(&TopicDef, u64, u64, &[u8]) -> Result<(), ReadError> + 'a;

/// The error `msg` at `place` (`topic '/imu', message 3: `) of the bag at `path`.
pub(crate) fn bag_err(path: &Path, place: String, msg: impl Into<String>) -> ReadError {
    ReadError::Bag {
        path: path.to_path_buf(),
        place,
        msg: msg.into(),
    }
}

/// The place of message `i` of `topic` in errors.
fn at_message(topic: &str, i: u64) -> String {
    format!("topic '{topic}', message {i}: ")
}

/// Calls `f` on every message of the bag at `path` in file order (its topic, its index
/// in the topic, its log time \[ns\] and bytes); returns every topic declared, with its
/// count and log-time span.
pub(crate) fn for_each_message(
    path: &Path,
    kind: BagKind,
    f: &mut OnMessage<'_>,
) -> Result<Vec<TopicDef>, ReadError> {
    if path.is_dir() {
        let dir = folder::folder(path)?;
        return match kind {
            BagKind::Sqlite => folder::for_each_sqlite(path, &dir.files, f),
            _ => merged(&dir.files, f, &mut |file, g| {
                mcap_io::for_each_message(file, g)
            }),
        };
    }
    match kind {
        BagKind::Mcap => mcap_io::for_each_message(path, f),
        BagKind::Ros1 => ros1::for_each_message(path, f),
        BagKind::Sqlite => folder::for_each_sqlite(path, &[path.to_path_buf()], f),
    }
}

/// The reading function of one storage file.
type PerFile<'a> = dyn FnMut(&Path, &mut OnMessage<'_>) -> Result<Vec<TopicDef>, ReadError> + 'a;

/// [`for_each_message`] over the storage `files` of a bag folder, one after the other
/// (each read by `one`): a topic's messages are numbered across the files, its counts
/// and spans summed.
fn merged(
    files: &[std::path::PathBuf],
    f: &mut OnMessage<'_>,
    one: &mut PerFile<'_>,
) -> Result<Vec<TopicDef>, ReadError> {
    let mut all: Vec<TopicDef> = Vec::new();
    for file in files {
        let offsets: std::collections::HashMap<String, u64> =
            all.iter().map(|t| (t.name.clone(), t.count)).collect();
        let topics = one(file, &mut |t, i, log, data| {
            f(t, offsets.get(&t.name).copied().unwrap_or(0) + i, log, data)
        })?;
        for t in topics {
            match all.iter_mut().find(|a| a.name == t.name) {
                Some(a) => {
                    if a.count == 0 {
                        a.first_log_ns = t.first_log_ns;
                    } else if t.count > 0 {
                        a.first_log_ns = a.first_log_ns.min(t.first_log_ns);
                    }
                    a.last_log_ns = a.last_log_ns.max(t.last_log_ns);
                    a.count += t.count;
                }
                None => all.push(t),
            }
        }
    }
    Ok(all)
}

/// The topics of the bag at `path` (type, count, rate, span), in the order the bag
/// declares them.
pub fn bag_topics(path: &Path) -> Result<Vec<TopicInfo>, ReadError> {
    let kind = bag_kind(path).ok_or_else(|| bag_err(path, String::new(), "not a ROS bag"))?;
    let topics = for_each_message(path, kind, &mut |_, _, _, _| Ok(()))?;
    Ok(topics.iter().map(TopicDef::info).collect())
}

/// The topic list of an error message: `'/a' (sensor_msgs/msg/Imu, 1200 messages,
/// 200.0 Hz)`, one after the other.
fn list(topics: &[&TopicDef]) -> String {
    topics
        .iter()
        .map(|t| {
            let i = t.info();
            format!(
                "'{}' ({}, {} messages, {:.1} Hz)",
                i.topic, i.type_name, i.count, i.rate_hz
            )
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The Imu topic to read: `want` (`--topic`), else the only one.
fn choose<'a>(
    path: &Path,
    topics: &'a [TopicDef],
    want: Option<&str>,
) -> Result<&'a TopicDef, ReadError> {
    let imu: Vec<&TopicDef> = topics
        .iter()
        .filter(|t| is_imu_type(&t.type_name))
        .collect();
    let chosen = match want {
        Some(w) => match topics.iter().find(|t| t.name == w) {
            Some(t) if is_imu_type(&t.type_name) => t,
            Some(t) => {
                return Err(ReadError::Option {
                    path: path.to_path_buf(),
                    option: "--topic",
                    msg: format!(
                        "topic '{w}' holds {}, not sensor_msgs/Imu (Imu topics: {})",
                        t.type_name,
                        if imu.is_empty() {
                            "none".to_string()
                        } else {
                            list(&imu)
                        }
                    ),
                })
            }
            None => {
                let all: Vec<&TopicDef> = topics.iter().collect();
                return Err(ReadError::Option {
                    path: path.to_path_buf(),
                    option: "--topic",
                    msg: format!("no topic '{w}' in the bag (topics: {})", list(&all)),
                });
            }
        },
        None => match imu.as_slice() {
            [one] => *one,
            [] => {
                let all: Vec<&TopicDef> = topics.iter().collect();
                return Err(bag_err(
                    path,
                    String::new(),
                    format!(
                        "no sensor_msgs/Imu topic in the bag (topics: {})",
                        if all.is_empty() {
                            "none".to_string()
                        } else {
                            list(&all)
                        }
                    ),
                ));
            }
            many => {
                return Err(bag_err(
                    path,
                    String::new(),
                    format!(
                        "{} sensor_msgs/Imu topics: {}; choose one with --topic NAME",
                        many.len(),
                        list(many)
                    ),
                ))
            }
        },
    };
    if chosen.count == 0 {
        return Err(bag_err(
            path,
            format!("topic '{}': ", chosen.name),
            format!(
                "no messages ({} declared, never published)",
                chosen.type_name
            ),
        ));
    }
    Ok(chosen)
}

/// Largest spread of log time minus `header.stamp` over a recording before it is
/// warned about \[s\]: beyond it the two clocks do not tell the same story (a driver
/// stamping late, messages queued, or a stamp from another clock).
pub const CLOCK_SPREAD_S: f64 = 0.1;

/// Reads the Imu topic of the bag at `path` (`topic`: `--topic`; `time`: the clock)
/// into a validated log (m/s^2, rad/s, the message's frame), with what was read and the
/// findings of the reading (the clocks' disagreement). The plausibility of the data is
/// checked by the caller ([`crate::read_imu_checked`]). The samples are held whole:
/// [`BagStream`] reads them block by block in constant memory.
pub fn read_bag_imu(
    path: &Path,
    topic: Option<&str>,
    time: BagTime,
) -> Result<(ImuLog, BagReport, Vec<Finding>), ReadError> {
    let kind = bag_kind(path).ok_or_else(|| bag_err(path, String::new(), "not a ROS bag"))?;
    let topics = for_each_message(path, kind, &mut |_, _, _, _| Ok(()))?;
    let chosen = choose(path, &topics, topic)?;
    let name = chosen.name.clone();
    let wire = chosen
        .wire()
        .map_err(|m| bag_err(path, format!("topic '{name}': "), m))?;
    let mut acc = Samples::default();
    for_each_message(path, kind, &mut |t, i, log_ns, data| {
        if t.name != name {
            return Ok(());
        }
        let m = cdr::decode_imu(data, wire).map_err(|e| bag_err(path, at_message(&name, i), e))?;
        acc.push(path, &name, i, &m, log_ns, time)
    })?;
    let end = acc.end();
    let log = ImuLog::new(acc.t, acc.accel, acc.gyro, None)
        .map_err(|cause| bag_err(path, format!("topic '{name}', "), cause.to_string()))?;
    let infos = topics.iter().map(TopicDef::info).collect();
    let (report, findings) = end.report(kind, infos, name, time);
    Ok((log, report, findings))
}

/// What is known of an Imu topic once all its messages are read.
#[derive(Debug, Clone)]
struct End {
    /// Messages read.
    n: u64,
    frame_id: String,
    /// The whole second of the first message on the clock read.
    origin: i64,
    /// Smallest and largest log time minus stamp \[ns\].
    offset_min: i128,
    offset_max: i128,
}

impl End {
    /// The report of the topic `name` of a bag of `kind` and the clocks' finding.
    fn report(
        &self,
        kind: BagKind,
        topics: Vec<TopicInfo>,
        name: String,
        time: BagTime,
    ) -> (BagReport, Vec<Finding>) {
        let (lo, hi) = (self.offset_min as f64 * 1e-9, self.offset_max as f64 * 1e-9);
        let n = self.n;
        let mut findings = Vec::new();
        if hi - lo > CLOCK_SPREAD_S {
            findings.push(Finding::warning(
                FindingKind::Clock,
                None,
                format!(
                    "topic '{name}': the log time minus header.stamp ranges from {lo:.6} s to \
                     {hi:.6} s over the {n} messages (more than {CLOCK_SPREAD_S} s apart): the \
                     two clocks disagree; the samples are timed by {} (--time {} for the other)",
                    match time {
                        BagTime::Stamp => "header.stamp",
                        BagTime::Log => "the log time",
                    },
                    match time {
                        BagTime::Stamp => "log",
                        BagTime::Log => "stamp",
                    }
                ),
            ));
        }
        let report = BagReport {
            container: kind.name().to_string(),
            topics,
            topic: name,
            frame_id: self.frame_id.clone(),
            time,
            time_origin_s: self.origin,
            log_minus_stamp_s: [lo, hi],
            ignored: "orientation and the three covariance matrices",
        };
        (report, findings)
    }
}

/// The topics of the bag at `path` (one pass, nothing decoded), with the first message
/// (log time \[ns\], bytes) of each Imu topic.
type FirstMessages = std::collections::HashMap<String, (u64, Vec<u8>)>;

fn list_topics(path: &Path, kind: BagKind) -> Result<(Vec<TopicDef>, FirstMessages), ReadError> {
    let mut first = FirstMessages::new();
    let topics = for_each_message(path, kind, &mut |t, i, log_ns, data| {
        if i == 0 && is_imu_type(&t.type_name) {
            first
                .entry(t.name.clone())
                .or_insert_with(|| (log_ns, data.to_vec()));
        }
        Ok(())
    })?;
    Ok((topics, first))
}

/// The whole second \[s since 1970\] of the first message of `topic` on the clock
/// `time`: what the times of its samples count from.
fn origin_of(
    path: &Path,
    first: &FirstMessages,
    topic: &str,
    wire: cdr::Wire,
    time: BagTime,
) -> Result<i64, ReadError> {
    let Some((log_ns, data)) = first.get(topic) else {
        return Err(bag_err(
            path,
            format!("topic '{topic}': "),
            "no messages (declared, never published)",
        ));
    };
    let m = cdr::decode_imu(data, wire).map_err(|e| bag_err(path, at_message(topic, 0), e))?;
    let ns = match time {
        BagTime::Stamp => m.sec as i128 * 1_000_000_000 + m.nsec as i128,
        BagTime::Log => *log_ns as i128,
    };
    Ok(ns.div_euclid(1_000_000_000) as i64)
}

/// The whole second \[s since 1970, on the clock `opts.bag_time`\] the times of the Imu
/// topic of a bag count from ([`BagReport::time_origin_s`]). The bag is read only up to
/// the first message of the topic (`opts.topic`, else the first Imu topic with a message:
/// in a bag the readers accept, the only one), which alone is decoded. `None` for a file
/// that is not a bag (its times are its own), or a bag whose first Imu message cannot be
/// found or decoded: the readers refuse it and say why. An output trajectory stamped with
/// it added lines up with the bag ([`crate::write_trajectory_blocks_at`]).
pub fn imu_time_origin(path: &Path, opts: &crate::CsvOptions) -> Option<i64> {
    let kind = bag_kind(path)?;
    let want = opts.topic.as_deref();
    let mut found: Option<(TopicDef, u64, Vec<u8>)> = None;
    // stopped by an error at the first message wanted: nothing after it is needed
    let _ = for_each_message(path, kind, &mut |t, i, log_ns, data| {
        let wanted = match want {
            Some(w) => t.name == w,
            None => is_imu_type(&t.type_name),
        };
        if wanted && i == 0 {
            found = Some((t.clone(), log_ns, data.to_vec()));
            return Err(bag_err(path, String::new(), "stop"));
        }
        Ok(())
    });
    let (topic, log_ns, data) = found.filter(|f| is_imu_type(&f.0.type_name))?;
    let wire = topic.wire().ok()?;
    let mut first = FirstMessages::new();
    first.insert(topic.name.clone(), (log_ns, data));
    origin_of(path, &first, &topic.name, wire, opts.bag_time).ok()
}

/// Samples per block of a [`BagStream`].
pub const BAG_BLOCK_SAMPLES: usize = 4096;

/// What the reading thread of a [`BagStream`] hands on.
enum Piece {
    Block(crate::SampleBlock),
    End(End),
}

/// Samples decoded by the reading thread and not yet handed to the caller: now and at
/// most.
#[derive(Default)]
struct Buffered {
    now: AtomicUsize,
    peak: AtomicUsize,
}

/// The Imu topic of a bag read in constant memory: a second thread decodes the messages
/// (one container chunk or SQLite row at a time) into blocks of [`BAG_BLOCK_SAMPLES`]
/// samples, at most two blocks ahead of the caller. The samples are those of
/// [`read_bag_imu`], bit for bit, with the same checks (decoding, unsorted or repeated
/// stamps, non-finite or impossible values) named by file, topic and message index; the
/// first defect in file order is reported. Times: s since the whole second of the first
/// message on the clock read ([`BagStream::report`], `time_origin_s`).
pub struct BagStream {
    path: PathBuf,
    kind: BagKind,
    topics: Vec<TopicInfo>,
    topic: String,
    time: BagTime,
    /// The whole second the times count from \[s since 1970\].
    origin: i64,
    rx: Receiver<Result<Piece, ReadError>>,
    buffered: Arc<Buffered>,
    samples: usize,
    end: Option<End>,
    eof: bool,
}

impl BagStream {
    /// Lists the topics of the bag at `path` (one pass over it, no sample held), chooses
    /// the Imu topic (`topic`: `--topic`, else the only one) and starts decoding it on
    /// `time`'s clock.
    pub fn open(path: &Path, topic: Option<&str>, time: BagTime) -> Result<Self, ReadError> {
        let kind = bag_kind(path).ok_or_else(|| bag_err(path, String::new(), "not a ROS bag"))?;
        let (topics, first) = list_topics(path, kind)?;
        let chosen = choose(path, &topics, topic)?;
        let name = chosen.name.clone();
        let wire = chosen
            .wire()
            .map_err(|m| bag_err(path, format!("topic '{name}': "), m))?;
        let origin = origin_of(path, &first, &name, wire, time)?;
        let (tx, rx) = sync_channel(1);
        let buffered = Arc::new(Buffered::default());
        let (p, n, b) = (path.to_path_buf(), name.clone(), buffered.clone());
        std::thread::Builder::new()
            .name("footmark bag reader".into())
            .spawn(move || produce(&p, kind, &n, wire, time, &b, &tx))
            .map_err(|e| ReadError::io(path, e))?;
        Ok(Self {
            path: path.to_path_buf(),
            kind,
            topics: topics.iter().map(TopicDef::info).collect(),
            topic: name,
            time,
            origin,
            rx,
            buffered,
            samples: 0,
            end: None,
            eof: false,
        })
    }

    /// The bag, as given.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The Imu topic read.
    pub fn topic(&self) -> &str {
        &self.topic
    }

    /// Samples handed on so far.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// The whole second \[s since 1970, on the clock read\] the times count from (known
    /// from the start: the first message's).
    pub fn time_origin_s(&self) -> i64 {
        self.origin
    }

    /// The next block of samples (at most [`BAG_BLOCK_SAMPLES`]), or `None` once every
    /// message of the topic is read; then call [`BagStream::finish`].
    pub fn next_block(&mut self) -> Result<Option<crate::SampleBlock>, ReadError> {
        if self.eof {
            return Ok(None);
        }
        match self.rx.recv() {
            Ok(Ok(Piece::Block(b))) => {
                self.samples += b.len();
                self.buffered.now.fetch_sub(b.len(), Ordering::SeqCst);
                Ok(Some(b))
            }
            Ok(Ok(Piece::End(e))) => {
                self.end = Some(e);
                self.eof = true;
                Ok(None)
            }
            Ok(Err(e)) => {
                self.eof = true;
                Err(e)
            }
            Err(_) => {
                self.eof = true;
                Err(bag_err(
                    &self.path,
                    format!("topic '{}': ", self.topic),
                    "the reading thread stopped",
                ))
            }
        }
    }

    /// Checks the end as [`read_bag_imu`] checks the whole topic: a single sample is too
    /// few.
    pub fn finish(&self) -> Result<(), ReadError> {
        match self.samples {
            0 | 1 => Err(bag_err(
                &self.path,
                format!("topic '{}', ", self.topic),
                footmark_core::ImuError::TooFewSamples(self.samples).to_string(),
            )),
            _ => Ok(()),
        }
    }

    /// What was read ([`read_bag_imu`]'s report), once the end is reached.
    pub fn report(&self) -> Option<BagReport> {
        let e = self.end.as_ref()?;
        Some(
            e.report(
                self.kind,
                self.topics.clone(),
                self.topic.clone(),
                self.time,
            )
            .0,
        )
    }

    /// The findings of the reading (the clocks' disagreement, as [`read_bag_imu`] gives
    /// them), once the end is reached; none before.
    pub fn findings(&self) -> Vec<Finding> {
        self.end.as_ref().map_or_else(Vec::new, |e| {
            e.report(
                self.kind,
                self.topics.clone(),
                self.topic.clone(),
                self.time,
            )
            .1
        })
    }

    /// Samples decoded and not yet handed to the caller, now.
    pub fn buffered(&self) -> usize {
        self.buffered.now.load(Ordering::SeqCst)
    }

    /// The most samples ever decoded and not yet handed to the caller: at most three
    /// blocks ([`BAG_BLOCK_SAMPLES`]) whatever the length of the bag.
    pub fn buffered_peak(&self) -> usize {
        self.buffered.peak.load(Ordering::SeqCst)
    }
}

/// The reading thread of a [`BagStream`]: decodes the messages of `topic`, sends them in
/// blocks, then the end (or the first error); stops when the receiver hangs up.
fn produce(
    path: &Path,
    kind: BagKind,
    topic: &str,
    wire: cdr::Wire,
    time: BagTime,
    buffered: &Buffered,
    tx: &SyncSender<Result<Piece, ReadError>>,
) {
    let mut acc = Samples::default();
    let mut first = 0usize;
    let mut hung_up = false;
    let r = for_each_message(path, kind, &mut |t, i, log_ns, data| {
        if t.name != topic {
            return Ok(());
        }
        let m = cdr::decode_imu(data, wire).map_err(|e| bag_err(path, at_message(topic, i), e))?;
        acc.push(path, topic, i, &m, log_ns, time)?;
        let k = acc.t.len() - 1;
        check_sample(i as usize, &acc.accel[k], &acc.gyro[k])
            .map_err(|cause| bag_err(path, format!("topic '{topic}', "), cause.to_string()))?;
        let now = buffered.now.fetch_add(1, Ordering::SeqCst) + 1;
        buffered.peak.fetch_max(now, Ordering::SeqCst);
        if acc.t.len() >= BAG_BLOCK_SAMPLES {
            let b = acc.take_block(&mut first);
            if tx.send(Ok(Piece::Block(b))).is_err() {
                hung_up = true;
                return Err(bag_err(path, String::new(), "the reader hung up"));
            }
        }
        Ok(())
    });
    if hung_up {
        return;
    }
    let last = match r {
        Err(e) => Err(e),
        Ok(_) => {
            let b = acc.take_block(&mut first);
            if !b.is_empty() && tx.send(Ok(Piece::Block(b))).is_err() {
                return;
            }
            Ok(Piece::End(acc.end()))
        }
    };
    let _ = tx.send(last);
}

/// The checks [`ImuLog::new`] makes of the values of sample `index` (finite, within
/// [`footmark_core::imu::ACCEL_LIMIT`] and [`footmark_core::imu::GYRO_LIMIT`]), with its
/// errors.
fn check_sample(
    index: usize,
    accel: &Vector3<f64>,
    gyro: &Vector3<f64>,
) -> Result<(), footmark_core::ImuError> {
    use footmark_core::imu::{ACCEL_LIMIT, GYRO_LIMIT};
    use footmark_core::ImuError;
    for (v, channel) in [(accel, "accel"), (gyro, "gyro")] {
        if let Some(&value) = v.iter().find(|c| !c.is_finite()) {
            return Err(ImuError::NonFinite {
                index,
                channel,
                value,
            });
        }
    }
    for (v, channel, unit, limit) in [
        (accel, "accel", "m/s^2", ACCEL_LIMIT),
        (gyro, "gyro", "rad/s", GYRO_LIMIT),
    ] {
        if let Some(&value) = v.iter().find(|c| c.abs() > limit) {
            return Err(ImuError::Impossible {
                index,
                channel,
                value,
                unit,
                limit,
            });
        }
    }
    Ok(())
}

/// The samples of one Imu topic read so far.
#[derive(Default)]
struct Samples {
    t: Vec<f64>,
    accel: Vec<Vector3<f64>>,
    gyro: Vec<Vector3<f64>>,
    /// Messages read (the samples may have been handed on in blocks).
    n: u64,
    /// The whole second of the first message on the clock read.
    origin: Option<i64>,
    frame_id: Option<String>,
    /// The previous message's time on the clock read \[ns since 1970\].
    prev_ns: Option<i128>,
    /// Smallest and largest log time minus stamp \[ns\].
    offset_min: i128,
    offset_max: i128,
}

impl Samples {
    fn push(
        &mut self,
        path: &Path,
        topic: &str,
        i: u64,
        m: &cdr::ImuMsg,
        log_ns: u64,
        time: BagTime,
    ) -> Result<(), ReadError> {
        let stamp_ns = m.sec as i128 * 1_000_000_000 + m.nsec as i128;
        let log = log_ns as i128;
        let offset = log - stamp_ns;
        if self.n == 0 {
            self.offset_min = offset;
            self.offset_max = offset;
        }
        self.offset_min = self.offset_min.min(offset);
        self.offset_max = self.offset_max.max(offset);
        let ns = match time {
            BagTime::Stamp => stamp_ns,
            BagTime::Log => log,
        };
        if let Some(prev) = self.prev_ns {
            if ns <= prev {
                // exact: whole seconds and nanoseconds
                let s = |x: i128| {
                    format!(
                        "{}.{:09}",
                        x.div_euclid(1_000_000_000),
                        x.rem_euclid(1_000_000_000)
                    )
                };
                let (what, hint) = match time {
                    BagTime::Stamp => (
                        "header.stamp",
                        " (unsorted or repeated stamps: --time log reads the bag's log times)",
                    ),
                    BagTime::Log => ("the log time", ""),
                };
                return Err(bag_err(
                    path,
                    at_message(topic, i),
                    format!(
                        "{what} {} s is not after the previous message's {} s{hint}",
                        s(ns),
                        s(prev)
                    ),
                ));
            }
        }
        self.prev_ns = Some(ns);
        self.n += 1;
        let sec = ns.div_euclid(1_000_000_000) as i64;
        let nsec = ns.rem_euclid(1_000_000_000) as u32;
        let origin = *self.origin.get_or_insert(sec);
        self.t.push(bag_seconds(sec, nsec, origin));
        self.frame_id.get_or_insert_with(|| m.frame_id.clone());
        self.accel.push(Vector3::from(m.accel));
        self.gyro.push(Vector3::from(m.gyro));
        Ok(())
    }

    /// The samples held, as a block starting at sample `*first` (advanced past them).
    fn take_block(&mut self, first: &mut usize) -> crate::SampleBlock {
        let b = crate::SampleBlock {
            first_index: *first,
            t: std::mem::take(&mut self.t),
            accel: std::mem::take(&mut self.accel),
            gyro: std::mem::take(&mut self.gyro),
            truth: Vec::new(),
        };
        *first += b.len();
        b
    }

    /// What is known at the end.
    fn end(&self) -> End {
        End {
            n: self.n,
            frame_id: self.frame_id.clone().unwrap_or_default(),
            origin: self.origin.unwrap_or(0),
            offset_min: self.offset_min,
            offset_max: self.offset_max,
        }
    }
}

/// The time \[s\] footmark gives a stamp of `sec`, `nsec` with the whole second `origin`
/// subtracted: what [`read_bag_imu`] computes for each message (a CSV written with these
/// times holds the same samples bit for bit).
pub fn bag_seconds(sec: i64, nsec: u32, origin: i64) -> f64 {
    // whole seconds since the origin plus the nanoseconds: every digit kept
    (sec - origin) as f64 + nsec as f64 * 1e-9
}

/// The stamp \[ns since 1970\] of the time `t` \[s\] after the whole second `origin_s`
/// (the inverse of [`bag_seconds`], to the nearest nanosecond), if a ROS time can hold
/// it (0 to 2^31 s).
pub(crate) fn seconds_to_ns(t: f64, origin_s: i64) -> Option<i128> {
    let whole = t.floor();
    if !t.is_finite() || whole.abs() > 1e12 {
        return None;
    }
    let mut sec = origin_s as i128 + whole as i128;
    let mut nsec = ((t - whole) * 1e9).round() as i128;
    if nsec >= 1_000_000_000 {
        sec += 1;
        nsec -= 1_000_000_000;
    }
    (0..(1i128 << 31))
        .contains(&sec)
        .then_some(sec * 1_000_000_000 + nsec)
}

/// The trajectory types read from a bag.
const TRAJ_TYPES: [&str; 6] = [
    "geometry_msgs/msg/PoseStamped",
    "nav_msgs/msg/Odometry",
    "nav_msgs/msg/Path",
    "geometry_msgs/PoseStamped",
    "nav_msgs/Odometry",
    "nav_msgs/Path",
];

/// Reads the trajectory topic of the bag at `path` (`topic`: `--topic`, else its only
/// `PoseStamped`, `Odometry` or `Path` topic; a `Path` topic's last message holds the
/// trajectory), positions \[m\] and attitudes converted from `frame` to footmark's z-up
/// frame. Times: `header.stamp` of each pose, in s since 1970 (an f64: about 0.2 us of
/// resolution).
pub(crate) fn read_trajectory_bag(
    path: &Path,
    frame: crate::TrajFrame,
    topic: Option<&str>,
) -> Result<crate::ExternalTrajectory, ReadError> {
    use footmark_core::{NavState, Trajectory};
    use nalgebra::{Quaternion, UnitQuaternion};
    let kind = bag_kind(path).ok_or_else(|| bag_err(path, String::new(), "not a ROS bag"))?;
    let topics = for_each_message(path, kind, &mut |_, _, _, _| Ok(()))?;
    let traj: Vec<&TopicDef> = topics
        .iter()
        .filter(|t| TRAJ_TYPES.contains(&t.type_name.as_str()))
        .collect();
    let listed = |v: &[&TopicDef]| {
        if v.is_empty() {
            "none".to_string()
        } else {
            list(v)
        }
    };
    let chosen = match (topic, traj.as_slice()) {
        (Some(w), _) => match topics.iter().find(|t| t.name == w) {
            Some(t) if TRAJ_TYPES.contains(&t.type_name.as_str()) => t,
            Some(t) => {
                return Err(ReadError::Option {
                    path: path.to_path_buf(),
                    option: "--topic",
                    msg: format!(
                        "topic '{w}' holds {}, not geometry_msgs/PoseStamped, nav_msgs/Odometry \
                         or nav_msgs/Path (trajectory topics: {})",
                        t.type_name,
                        listed(&traj)
                    ),
                })
            }
            None => {
                let all: Vec<&TopicDef> = topics.iter().collect();
                return Err(ReadError::Option {
                    path: path.to_path_buf(),
                    option: "--topic",
                    msg: format!("no topic '{w}' in the bag (topics: {})", listed(&all)),
                });
            }
        },
        (None, [one]) => *one,
        (None, []) => {
            let all: Vec<&TopicDef> = topics.iter().collect();
            return Err(bag_err(
                path,
                String::new(),
                format!(
                    "no geometry_msgs/PoseStamped, nav_msgs/Odometry or nav_msgs/Path topic \
                     in the bag (topics: {})",
                    listed(&all)
                ),
            ));
        }
        (None, many) => {
            return Err(bag_err(
                path,
                String::new(),
                format!(
                    "{} trajectory topics: {}; choose one with --topic NAME",
                    many.len(),
                    list(many)
                ),
            ))
        }
    };
    let name = chosen.name.clone();
    let type_name = chosen.type_name.clone();
    let wire = chosen
        .wire()
        .map_err(|m| bag_err(path, format!("topic '{name}': "), m))?;
    let kind_of = type_name.rsplit('/').next().unwrap_or_default().to_string();
    let mut poses: Vec<cdr::PoseMsg> = Vec::new();
    let mut last_path: Option<(u64, Vec<cdr::PoseMsg>)> = None;
    for_each_message(path, kind, &mut |t, i, _, data| {
        if t.name != name {
            return Ok(());
        }
        let place = || at_message(&name, i);
        match kind_of.as_str() {
            "PoseStamped" => poses
                .push(cdr::decode_pose_stamped(data, wire).map_err(|e| bag_err(path, place(), e))?),
            "Odometry" => {
                poses.push(cdr::decode_odometry(data, wire).map_err(|e| bag_err(path, place(), e))?)
            }
            _ => {
                last_path = Some((
                    i,
                    cdr::decode_path(data, wire).map_err(|e| bag_err(path, place(), e))?,
                ))
            }
        }
        Ok(())
    })?;
    let path_msg = last_path.as_ref().map(|(i, _)| *i);
    if let Some((_, p)) = last_path {
        poses = p;
    }
    let at = |k: usize| match path_msg {
        Some(i) => format!("topic '{name}', message {i}, pose {k}: "),
        None => at_message(&name, k as u64),
    };
    if poses.is_empty() {
        return Err(bag_err(
            path,
            format!("topic '{name}': "),
            format!("no poses ({type_name})"),
        ));
    }
    let mut t = Vec::with_capacity(poses.len());
    let mut states = Vec::with_capacity(poses.len());
    for (k, p) in poses.iter().enumerate() {
        let ti = p.sec as f64 + p.nsec as f64 * 1e-9;
        if k > 0 {
            let q = &poses[k - 1];
            if (p.sec, p.nsec) <= (q.sec, q.nsec) {
                return Err(bag_err(
                    path,
                    at(k),
                    format!(
                        "header.stamp {}.{:09} s is not after the previous pose's {}.{:09} s",
                        p.sec, p.nsec, q.sec, q.nsec
                    ),
                ));
            }
        }
        if p.position.iter().any(|x| !x.is_finite()) {
            return Err(bag_err(path, at(k), "pose.position is not finite"));
        }
        let [w, x, y, z] = p.orientation;
        let q = Quaternion::new(w, x, y, z);
        let norm = q.norm();
        if !(norm.is_finite() && norm > 0.0) {
            return Err(bag_err(
                path,
                at(k),
                format!("pose.orientation has norm {norm}, not a rotation"),
            ));
        }
        // unit to within 1e-12: kept bit for bit, as the text readers keep it
        let q = if (norm - 1.0).abs() <= 1e-12 {
            UnitQuaternion::new_unchecked(q)
        } else {
            UnitQuaternion::from_quaternion(q)
        };
        t.push(ti);
        states.push(NavState {
            p: frame.vector_to_z_up(Vector3::from(p.position)),
            v: Vector3::zeros(),
            q: frame.attitude_to_z_up(q),
        });
    }
    Ok(crate::ExternalTrajectory {
        traj: Trajectory { t, states },
        format: crate::TrajInFormat::Bag,
        frame,
        has_attitude: true,
        has_velocity: false,
        time_source: format!("header.stamp of {name} ({type_name})"),
    })
}

/// Errors of the container (`mcap` crate) with the place reached: after which message.
pub(crate) fn container_err(path: &Path, last: &Option<(String, u64)>, what: String) -> ReadError {
    let place = match last {
        Some((t, i)) => format!("after topic '{t}', message {i}: "),
        None => "before the first message: ".to_string(),
    };
    bag_err(path, place, what)
}
