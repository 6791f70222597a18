//! Bags written by the tests (shared by io/tests/bags.rs, io/tests/fuzz_readers.rs and
//! footmark/tests/cli_bags.rs): Imu messages in CDR and ROS 1 serialization, MCAP files
//! through the `mcap` crate, ROS 1 bags (format 2.0) and rosbag2 SQLite folders by hand,
//! and the first shared Vicon trial as messages with the CSV of the same samples.
#![allow(dead_code)]

use footmark_io::bag_seconds;
use std::path::{Path, PathBuf};

/// One Imu message: stamp (s, ns), log time \[ns\], frame, specific force, angular rate.
#[derive(Clone)]
pub struct Imu {
    pub sec: i32,
    pub nsec: u32,
    pub log_ns: u64,
    pub accel: [f64; 3],
    pub gyro: [f64; 3],
}

/// `sensor_msgs/msg/Imu` in little-endian CDR, frame `imu_link` (8 bytes + NUL: the
/// doubles after it need 4 bytes of padding).
pub fn imu_cdr(m: &Imu) -> Vec<u8> {
    let mut b = vec![0u8, 1, 0, 0];
    b.extend_from_slice(&m.sec.to_le_bytes());
    b.extend_from_slice(&m.nsec.to_le_bytes());
    let frame = b"imu_link\0";
    b.extend_from_slice(&(frame.len() as u32).to_le_bytes());
    b.extend_from_slice(frame);
    while (b.len() - 4) % 8 != 0 {
        b.push(0);
    }
    let mut d = |v: f64| b.extend_from_slice(&v.to_le_bytes());
    for v in [0.0, 0.0, 0.0, 1.0] {
        d(v);
    }
    d(-1.0);
    for _ in 0..8 {
        d(0.0);
    }
    for v in m.gyro {
        d(v);
    }
    for _ in 0..9 {
        d(0.01);
    }
    for v in m.accel {
        d(v);
    }
    for _ in 0..9 {
        d(0.02);
    }
    b
}

pub const IMU_MSG: &str = "std_msgs/Header header\ngeometry_msgs/Quaternion orientation\nfloat64[9] orientation_covariance\ngeometry_msgs/Vector3 angular_velocity\nfloat64[9] angular_velocity_covariance\ngeometry_msgs/Vector3 linear_acceleration\nfloat64[9] linear_acceleration_covariance\n";

/// A topic to write: name, type, schema encoding, message encoding, messages.
pub struct Topic<'a> {
    pub name: &'a str,
    pub type_name: &'a str,
    pub schema_encoding: &'a str,
    pub message_encoding: &'a str,
    pub messages: Vec<Vec<u8>>,
    pub log_ns: Vec<u64>,
}

impl<'a> Topic<'a> {
    pub fn imu(name: &'a str, msgs: &[Imu]) -> Self {
        Self {
            name,
            type_name: "sensor_msgs/msg/Imu",
            schema_encoding: "ros2msg",
            message_encoding: "cdr",
            messages: msgs.iter().map(imu_cdr).collect(),
            log_ns: msgs.iter().map(|m| m.log_ns).collect(),
        }
    }
}

/// Writes the `topics` as an MCAP file (messages interleaved in turn, chunks of
/// `chunk` bytes, `compression`).
pub fn write_mcap(
    path: &Path,
    topics: &[Topic],
    chunk: u64,
    compression: Option<mcap::Compression>,
) -> PathBuf {
    let f = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    let mut w = mcap::WriteOptions::new()
        .profile("ros2")
        .chunk_size(Some(chunk))
        .compression(compression)
        .create(f)
        .unwrap();
    let mut ids = Vec::new();
    for t in topics {
        let s = w
            .add_schema(t.type_name, t.schema_encoding, IMU_MSG.as_bytes())
            .unwrap();
        let c = w
            .add_channel(s, t.name, t.message_encoding, &Default::default())
            .unwrap();
        ids.push(c);
    }
    let most = topics.iter().map(|t| t.messages.len()).max().unwrap_or(0);
    for i in 0..most {
        for (t, &c) in topics.iter().zip(&ids) {
            if let Some(m) = t.messages.get(i) {
                let h = mcap::records::MessageHeader {
                    channel_id: c,
                    sequence: i as u32,
                    log_time: t.log_ns[i],
                    publish_time: t.log_ns[i],
                };
                w.write_to_known_channel(&h, m).unwrap();
            }
        }
    }
    w.finish().unwrap();
    drop(w);
    path.to_path_buf()
}

/// The first shared Vicon trial's samples as Imu messages stamped from
/// 1 700 000 000 s (log time 2 ms later), and the CSV of the same samples (times as
/// footmark computes them from the stamps).
pub fn vicon_messages() -> (Vec<Imu>, String) {
    let trials = footmark_testdata::pyshoe_vicon_trials().expect("shared data");
    let trial = footmark_io::read_pyshoe_mat(&trials[0]).unwrap();
    let log = trial.log;
    let origin: i64 = 1_700_000_000;
    let mut msgs = Vec::new();
    let mut csv = String::from("t,ax,ay,az,gx,gy,gz\n");
    for i in 0..log.len() {
        let ns = (log.t()[i] * 1e9).round() as i64;
        let (sec, nsec) = (
            origin + ns.div_euclid(1_000_000_000),
            ns.rem_euclid(1_000_000_000),
        );
        let a = log.accel()[i];
        let g = log.gyro()[i];
        msgs.push(Imu {
            sec: sec as i32,
            nsec: nsec as u32,
            log_ns: (sec * 1_000_000_000 + nsec + 2_000_000) as u64,
            accel: [a.x, a.y, a.z],
            gyro: [g.x, g.y, g.z],
        });
        let t0 = (origin + (log.t()[0] * 1e9).round() as i64 / 1_000_000_000) as i64;
        csv += &format!(
            "{},{},{},{},{},{},{}\n",
            bag_seconds(sec, nsec as u32, t0),
            a.x,
            a.y,
            a.z,
            g.x,
            g.y,
            g.z
        );
    }
    (msgs, csv)
}

/// A ROS 1 record: header fields, then data.
pub fn ros1_record(out: &mut Vec<u8>, fields: &[(&str, &[u8])], data: &[u8]) {
    let mut h = Vec::new();
    for (k, v) in fields {
        h.extend_from_slice(&((k.len() + 1 + v.len()) as u32).to_le_bytes());
        h.extend_from_slice(k.as_bytes());
        h.push(b'=');
        h.extend_from_slice(v);
    }
    out.extend_from_slice(&(h.len() as u32).to_le_bytes());
    out.extend_from_slice(&h);
    out.extend_from_slice(&(data.len() as u32).to_le_bytes());
    out.extend_from_slice(data);
}

/// `sensor_msgs/Imu` in ROS 1 serialization (packed, little-endian, `seq` first).
pub fn imu_ros1(m: &Imu, seq: u32) -> Vec<u8> {
    let mut b = Vec::new();
    b.extend_from_slice(&seq.to_le_bytes());
    b.extend_from_slice(&(m.sec as u32).to_le_bytes());
    b.extend_from_slice(&m.nsec.to_le_bytes());
    b.extend_from_slice(&8u32.to_le_bytes());
    b.extend_from_slice(b"imu_link");
    let mut d = |v: f64| b.extend_from_slice(&v.to_le_bytes());
    for v in [0.0, 0.0, 0.0, 1.0] {
        d(v);
    }
    for _ in 0..9 {
        d(-1.0);
    }
    for v in m.gyro {
        d(v);
    }
    for _ in 0..9 {
        d(0.0);
    }
    for v in m.accel {
        d(v);
    }
    for _ in 0..9 {
        d(0.0);
    }
    b
}

/// A ROS 1 bag of `msgs` on `/imu` (type `ty`), in uncompressed chunks of `per_chunk`
/// messages, each chunk with its connection record (as rosbag writes it).
pub fn write_ros1(path: &Path, msgs: &[Imu], ty: &str, per_chunk: usize) -> PathBuf {
    let mut out = b"#ROSBAG V2.0\n".to_vec();
    ros1_record(
        &mut out,
        &[
            ("op", &[0x03]),
            ("index_pos", &0u64.to_le_bytes()),
            ("conn_count", &1u32.to_le_bytes()),
            ("chunk_count", &1u32.to_le_bytes()),
        ],
        &[b' '; 4000],
    );
    let conn_header = {
        let mut c = Vec::new();
        for (k, v) in [
            ("topic", "/imu"),
            ("type", ty),
            ("md5sum", "6a62c6daae103f4ff57a132d6f95cec2"),
        ] {
            c.extend_from_slice(&((k.len() + 1 + v.len()) as u32).to_le_bytes());
            c.extend_from_slice(k.as_bytes());
            c.push(b'=');
            c.extend_from_slice(v.as_bytes());
        }
        c
    };
    for (k, part) in msgs.chunks(per_chunk.max(1)).enumerate() {
        let mut chunk = Vec::new();
        ros1_record(
            &mut chunk,
            &[
                ("op", &[0x07]),
                ("conn", &0u32.to_le_bytes()),
                ("topic", b"/imu"),
            ],
            &conn_header,
        );
        for (j, m) in part.iter().enumerate() {
            let time = [
                ((m.log_ns / 1_000_000_000) as u32).to_le_bytes(),
                ((m.log_ns % 1_000_000_000) as u32).to_le_bytes(),
            ]
            .concat();
            ros1_record(
                &mut chunk,
                &[
                    ("op", &[0x02]),
                    ("conn", &0u32.to_le_bytes()),
                    ("time", &time),
                ],
                &imu_ros1(m, (k * per_chunk + j) as u32),
            );
        }
        ros1_record(
            &mut out,
            &[
                ("op", &[0x05]),
                ("compression", b"none"),
                ("size", &(chunk.len() as u32).to_le_bytes()),
            ],
            &chunk,
        );
    }
    std::fs::write(path, &out).unwrap();
    path.to_path_buf()
}

/// A rosbag2 folder in SQLite storage (`metadata.yaml` and one `.db3`, the tables as
/// rosbag2 creates them) holding `msgs` on `/imu/data`.
pub fn write_sqlite_folder(dir: &Path, msgs: &[Imu]) -> PathBuf {
    std::fs::create_dir_all(dir).unwrap();
    let db = rusqlite::Connection::open(dir.join("bag_0.db3")).unwrap();
    db.execute_batch(
        "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY, ros_distro TEXT NOT NULL);
         INSERT INTO schema VALUES (3, 'humble');
         CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, type TEXT NOT NULL,
           serialization_format TEXT NOT NULL, offered_qos_profiles TEXT NOT NULL);
         CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER NOT NULL,
           timestamp INTEGER NOT NULL, data BLOB NOT NULL);
         INSERT INTO topics VALUES (1, '/imu/data', 'sensor_msgs/msg/Imu', 'cdr', '');",
    )
    .unwrap();
    let tx = db.unchecked_transaction().unwrap();
    {
        let mut st = tx
            .prepare("INSERT INTO messages (topic_id, timestamp, data) VALUES (1, ?1, ?2)")
            .unwrap();
        for m in msgs {
            st.execute(rusqlite::params![m.log_ns as i64, imu_cdr(m)])
                .unwrap();
        }
    }
    tx.commit().unwrap();
    std::fs::write(
        dir.join("metadata.yaml"),
        "rosbag2_bagfile_information:\n  version: 5\n  storage_identifier: sqlite3\n  \
         relative_file_paths:\n    - bag_0.db3\n  duration:\n    nanoseconds: 0\n",
    )
    .unwrap();
    dir.to_path_buf()
}
