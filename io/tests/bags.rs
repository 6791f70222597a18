//! ROS 2 bags in MCAP storage, written here with the `mcap` crate and an Imu encoder by
//! hand (CDR as rosbag2 stores it): a real Vicon trial as a bag reads to the same samples,
//! bit for bit, as the CSV of those samples; malformed bags are errors naming the file,
//! the topic and the message; the trajectory output round-trips.

use footmark_core::imu::FindingKind;
use footmark_core::ImuLog;
use footmark_io::{
    bag_seconds, bag_topics, read_bag_imu, read_imu_checked, BagTime, CsvOptions, CsvStream,
    Layout, ReadError, BAG_BLOCK_SAMPLES,
};
mod bag_writers;
use bag_writers::*;
use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};

/// The same samples, bit for bit.
fn assert_same(a: &ImuLog, b: &ImuLog) {
    assert_eq!(a.len(), b.len());
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(a.t()), bits(b.t()));
    let vbits = |v: &[nalgebra::Vector3<f64>]| {
        v.iter()
            .flat_map(|x| x.iter().map(|c| c.to_bits()).collect::<Vec<_>>())
            .collect::<Vec<_>>()
    };
    assert_eq!(vbits(a.accel()), vbits(b.accel()));
    assert_eq!(vbits(a.gyro()), vbits(b.gyro()));
}

/// A short still recording at 100 Hz from 1 700 000 000 s (log time = stamp + 1 ms).
fn still(n: usize) -> Vec<Imu> {
    (0..n)
        .map(|i| {
            let ns = i as u64 * 10_000_000;
            Imu {
                sec: 1_700_000_000 + (ns / 1_000_000_000) as i32,
                nsec: (ns % 1_000_000_000) as u32,
                log_ns: 1_700_000_000_000_000_000 + ns + 1_000_000,
                accel: [0.01 * (i % 3) as f64, -0.02, 9.81],
                gyro: [0.001, 0.0, -0.001 * (i % 2) as f64],
            }
        })
        .collect()
}

fn opts(topic: Option<&str>, time: BagTime) -> CsvOptions {
    CsvOptions {
        topic: topic.map(String::from),
        bag_time: time,
        ..CsvOptions::default()
    }
}

/// The samples of the bag at `p` streamed ([`CsvStream::open`]) block by block, as a log,
/// with the stream at its end (`finish` checked; blocks numbered in order).
fn streamed(p: &Path, o: &CsvOptions) -> Result<(ImuLog, CsvStream<BufReader<File>>), ReadError> {
    let mut s = CsvStream::open(p, o)?;
    let (mut t, mut a, mut g) = (Vec::new(), Vec::new(), Vec::new());
    while let Some(b) = s.next_block(1 << 20)? {
        assert_eq!(b.first_index, t.len());
        assert!(b.len() <= BAG_BLOCK_SAMPLES);
        assert!(b.truth.is_empty());
        t.extend(b.t);
        a.extend(b.accel);
        g.extend(b.gyro);
    }
    assert_eq!(s.next_block(1 << 20)?, None);
    s.finish()?;
    assert_eq!(s.samples(), t.len());
    assert!(!s.has_truth());
    Ok((ImuLog::new(t, a, g, None).unwrap(), s))
}

/// The bag at `p` streamed gives `want` bit for bit, with the whole reader's report and
/// findings, holding at most three blocks.
fn assert_streams_as(p: &Path, o: &CsvOptions, want: &ImuLog) {
    let (log, s) = streamed(p, o).unwrap();
    assert_same(&log, want);
    let (_, report, findings) = read_bag_imu(p, o.topic.as_deref(), o.bag_time).unwrap();
    assert_eq!(s.bag_report(), Some(report));
    assert_eq!(s.findings(), findings);
    assert!(s.buffered_peak() <= 3 * BAG_BLOCK_SAMPLES);
}

#[test]
fn a_vicon_trial_as_an_mcap_bag_reads_as_the_csv_of_its_samples() {
    let (msgs, csv) = vicon_messages();
    let dir = tempfile::tempdir().unwrap();
    let csv_path = dir.path().join("trial.csv");
    std::fs::write(&csv_path, &csv).unwrap();
    let want = footmark_io::read_csv(&csv_path, &CsvOptions::default()).unwrap();
    for (name, compression) in [
        ("plain.mcap", None),
        ("zstd.mcap", Some(mcap::Compression::Zstd)),
        ("lz4.mcap", Some(mcap::Compression::Lz4)),
    ] {
        let p = write_mcap(
            &dir.path().join(name),
            &[Topic::imu("/imu/data", &msgs)],
            1 << 16,
            compression,
        );
        assert_eq!(
            footmark_io::layout_of(&p, &CsvOptions::default()).unwrap(),
            Layout::Bag(footmark_io::BagKind::Mcap)
        );
        let (log, findings) = read_imu_checked(&p, &CsvOptions::default(), true).unwrap();
        assert!(findings.is_empty(), "{findings:?}");
        assert_same(&log, &want);
        assert_streams_as(&p, &CsvOptions::default(), &want);
        assert_eq!(
            footmark_io::imu_time_origin(&p, &CsvOptions::default()),
            Some(1_700_000_000)
        );
        let (_, report, _) = read_bag_imu(&p, None, BagTime::Stamp).unwrap();
        assert_eq!(report.topic, "/imu/data");
        assert_eq!(report.frame_id, "imu_link");
        assert_eq!(report.time_origin_s, 1_700_000_000);
        // log time 2 ms after each stamp
        assert_eq!(report.log_minus_stamp_s, [0.002, 0.002]);
        assert_eq!(report.topics.len(), 1);
        assert_eq!(report.topics[0].count, msgs.len() as u64);
    }
}

#[test]
fn the_log_clock_and_its_disagreement_with_the_stamps() {
    let dir = tempfile::tempdir().unwrap();
    let mut msgs = still(300);
    let p = write_mcap(
        &dir.path().join("a.mcap"),
        &[Topic::imu("/imu", &msgs)],
        4096,
        None,
    );
    let (by_log, _, f) = read_bag_imu(&p, None, BagTime::Log).unwrap();
    assert!(f.is_empty());
    assert_streams_as(&p, &opts(None, BagTime::Log), &by_log);
    // log times 1 ms after the stamps: the same samples 1 ms later
    assert_eq!(by_log.t()[0], 0.001);
    assert_eq!(by_log.t()[299], bag_seconds(2, 991_000_000, 0));
    // a recorder that logged message 150 a quarter second late
    msgs[150].log_ns += 250_000_000;
    msgs[151].log_ns += 250_000_000;
    let p = write_mcap(
        &dir.path().join("b.mcap"),
        &[Topic::imu("/imu", &msgs)],
        4096,
        None,
    );
    let (whole, report, f) = read_bag_imu(&p, None, BagTime::Stamp).unwrap();
    // streamed: the same samples, report and warning (given at the end)
    assert_streams_as(&p, &opts(None, BagTime::Stamp), &whole);
    assert_eq!(report.log_minus_stamp_s, [0.001, 0.251]);
    assert_eq!(f.len(), 1);
    assert_eq!(f[0].kind, FindingKind::Clock);
    assert_eq!(
        f[0].message,
        "topic '/imu': the log time minus header.stamp ranges from 0.001000 s to 0.251000 s \
         over the 300 messages (more than 0.1 s apart): the two clocks disagree; the \
         samples are timed by header.stamp (--time log for the other)"
    );
    // under --strict, the warning stops the reading
    let e = read_imu_checked(&p, &opts(None, BagTime::Stamp), true)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(&format!("{}: topic '/imu': the log time", p.display())),
        "{e}"
    );
}

#[test]
fn topics_are_listed_and_the_imu_topic_chosen() {
    let dir = tempfile::tempdir().unwrap();
    let a = still(101);
    let b = still(51);
    let other = Topic {
        name: "/chatter",
        type_name: "std_msgs/msg/String",
        schema_encoding: "ros2msg",
        message_encoding: "cdr",
        messages: vec![vec![0, 1, 0, 0, 3, 0, 0, 0, b'h', b'i', 0]; 3],
        log_ns: vec![
            1_700_000_000_000_000_000,
            1_700_000_000_500_000_000,
            1_700_000_001_000_000_000,
        ],
    };
    let p = write_mcap(
        &dir.path().join("two.mcap"),
        &[
            Topic::imu("/left/imu", &a),
            Topic::imu("/right/imu", &b),
            other,
        ],
        4096,
        None,
    );
    let topics = bag_topics(&p).unwrap();
    let names: Vec<(&str, &str, u64)> = topics
        .iter()
        .map(|t| (t.topic.as_str(), t.type_name.as_str(), t.count))
        .collect();
    assert_eq!(
        names,
        [
            ("/left/imu", "sensor_msgs/msg/Imu", 101),
            ("/right/imu", "sensor_msgs/msg/Imu", 51),
            ("/chatter", "std_msgs/msg/String", 3)
        ]
    );
    // 100 Hz over 1 s; 2 Hz over 1 s
    assert!(
        (topics[0].rate_hz - 100.0).abs() < 1e-9,
        "{}",
        topics[0].rate_hz
    );
    assert!((topics[0].span_s - 1.0).abs() < 1e-9);
    assert!((topics[2].rate_hz - 2.0).abs() < 1e-9);
    let e = read_imu_checked(&p, &CsvOptions::default(), false)
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        format!(
            "{}: 2 sensor_msgs/Imu topics: '/left/imu' (sensor_msgs/msg/Imu, 101 messages, \
             100.0 Hz), '/right/imu' (sensor_msgs/msg/Imu, 51 messages, 100.0 Hz); choose \
             one with --topic NAME",
            p.display()
        )
    );
    let (log, _) = read_imu_checked(&p, &opts(Some("/right/imu"), BagTime::Stamp), false).unwrap();
    assert_eq!(log.len(), 51);
    let e = read_imu_checked(&p, &opts(Some("/chatter"), BagTime::Stamp), false)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(&format!(
            "{}: option --topic: topic '/chatter' holds std_msgs/msg/String, not sensor_msgs/Imu",
            p.display()
        )),
        "{e}"
    );
    let e = read_imu_checked(&p, &opts(Some("/nope"), BagTime::Stamp), false)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("option --topic: no topic '/nope' in the bag (topics: '/left/imu'"),
        "{e}"
    );
}

/// The error of reading the bag at `p` with the default options: the same whole
/// ([`read_imu_checked`]) and streamed ([`CsvStream`]).
fn err(p: &Path) -> String {
    let batch = match read_imu_checked(p, &CsvOptions::default(), false) {
        Err(e @ ReadError::Bag { .. }) => e.to_string(),
        Err(e) => panic!("not a bag error: {e:?}"),
        Ok(_) => panic!("{} read", p.display()),
    };
    match streamed(p, &CsvOptions::default()) {
        Err(e @ ReadError::Bag { .. }) => assert_eq!(e.to_string(), batch, "streamed"),
        Err(e) => panic!("streamed: not a bag error: {e:?}"),
        Ok(_) => panic!("{} streamed", p.display()),
    }
    batch
}

#[test]
fn malformed_bags_are_named_by_file_topic_and_message() {
    let dir = tempfile::tempdir().unwrap();
    let msgs = still(400);
    let good = write_mcap(
        &dir.path().join("good.mcap"),
        &[Topic::imu("/imu", &msgs)],
        4096,
        None,
    );
    let bytes = std::fs::read(&good).unwrap();
    // a truncated chunk: the file cut in the middle of its data
    let p = dir.path().join("cut.mcap");
    std::fs::write(&p, &bytes[..bytes.len() / 2]).unwrap();
    let e = err(&p);
    assert!(
        e.starts_with(&format!("{}: after topic '/imu', message ", p.display())),
        "{e}"
    );
    assert!(
        e.ends_with("MCAP: the file ends in the middle of a record (truncated)"),
        "{e}"
    );
    // the origin is read from the first message alone, before the cut
    assert_eq!(
        footmark_io::imu_time_origin(&p, &CsvOptions::default()),
        Some(1_700_000_000)
    );
    assert_eq!(
        footmark_io::imu_time_origin(&p, &opts(Some("/nope"), BagTime::Stamp)),
        None
    );
    // a flipped byte in a chunk: its CRC fails before any of its messages is used
    let mut bad = bytes.clone();
    let at = bytes
        .windows(8)
        .rposition(|w| w == 9.81f64.to_le_bytes())
        .unwrap();
    bad[at] ^= 1;
    let p = dir.path().join("crc.mcap");
    std::fs::write(&p, &bad).unwrap();
    let e = err(&p);
    assert!(
        e.starts_with(&format!("{}: after topic '/imu', message ", p.display())),
        "{e}"
    );
    assert!(e.contains("MCAP: Chunk CRC failed (expected "), "{e}");
    // an unknown schema encoding
    let mut t = Topic::imu("/imu", &msgs[..10]);
    t.schema_encoding = "jsonschema";
    t.message_encoding = "json";
    let p = write_mcap(&dir.path().join("json.mcap"), &[t], 4096, None);
    assert_eq!(
        err(&p),
        format!(
            "{}: topic '/imu': schema encoding 'jsonschema', message encoding 'json': \
             footmark reads ROS 2 CDR messages (schema ros2msg or ros2idl, messages cdr) and \
             ROS 1 messages",
            p.display()
        )
    );
    // an Imu topic with no messages
    let p = write_mcap(
        &dir.path().join("none.mcap"),
        &[Topic::imu("/imu", &[])],
        4096,
        None,
    );
    assert_eq!(
        err(&p),
        format!(
            "{}: topic '/imu': no messages (sensor_msgs/msg/Imu declared, never published)",
            p.display()
        )
    );
    // unsorted stamps: messages 6 and 7 swapped
    let mut un = msgs.clone();
    un.swap(6, 7);
    let p = write_mcap(
        &dir.path().join("unsorted.mcap"),
        &[Topic::imu("/imu", &un)],
        4096,
        None,
    );
    assert_eq!(
        err(&p),
        format!(
            "{}: topic '/imu', message 7: header.stamp 1700000000.060000000 s is not after \
             the previous message's 1700000000.070000000 s (unsorted or repeated stamps: \
             --time log reads the bag's log times)",
            p.display()
        )
    );
    // a message cut short: 28 bytes of header (4 + stamp 8 + frame 4 + 9, padded),
    // the orientation to byte 60, its covariance would end at 132
    let mut short = Topic::imu("/imu", &msgs[..20]);
    short.messages[12].truncate(100);
    let p = write_mcap(&dir.path().join("short.mcap"), &[short], 4096, None);
    assert_eq!(
        err(&p),
        format!(
            "{}: topic '/imu', message 12: the message ends (100 bytes) before its field \
             orientation_covariance",
            p.display()
        )
    );
    // a value no sensor reads
    let mut wild = msgs[..20].to_vec();
    wild[3].accel[1] = f64::NAN;
    let p = write_mcap(
        &dir.path().join("nan.mcap"),
        &[Topic::imu("/imu", &wild)],
        4096,
        None,
    );
    assert_eq!(
        err(&p),
        format!(
            "{}: topic '/imu', sample 3: accel is not finite (NaN)",
            p.display()
        )
    );
}

/// `n` samples at 1 kHz from 1 700 000 000 s, slowly turning (log time = stamp).
fn long(n: usize) -> Vec<Imu> {
    (0..n)
        .map(|i| {
            let ns = i as u64 * 1_000_000;
            let x = (i as f64 * 1e-3).sin();
            Imu {
                sec: 1_700_000_000 + (ns / 1_000_000_000) as i32,
                nsec: (ns % 1_000_000_000) as u32,
                log_ns: 1_700_000_000_000_000_000 + ns,
                accel: [0.1 * x, -0.2, 9.81],
                gyro: [0.01 * x, 0.0, 0.002],
            }
        })
        .collect()
}

#[test]
fn a_long_bag_streams_in_constant_memory() {
    // 120 000 samples (about 29 blocks) as MCAP, ROS 1 and SQLite bags: the stream holds
    // at most three blocks whatever the length (the whole reader holds all of them)
    let n = 120_000;
    let msgs = long(n);
    let dir = tempfile::tempdir().unwrap();
    let bags = [
        write_mcap(
            &dir.path().join("long.mcap"),
            &[Topic::imu("/imu/data", &msgs)],
            1 << 20,
            Some(mcap::Compression::Zstd),
        ),
        write_ros1(&dir.path().join("long.bag"), &msgs, "sensor_msgs/Imu", 2000),
        write_sqlite_folder(&dir.path().join("long_sqlite"), &msgs),
    ];
    for p in &bags {
        let mut s = CsvStream::open(p, &CsvOptions::default()).unwrap();
        let first = s.next_block(1 << 20).unwrap().unwrap();
        assert_eq!(first.len(), BAG_BLOCK_SAMPLES);
        // give the reading thread every chance to run ahead of a slow consumer
        std::thread::sleep(std::time::Duration::from_millis(300));
        let mut count = first.len();
        let mut last_t = *first.t.last().unwrap();
        while let Some(b) = s.next_block(1 << 20).unwrap() {
            assert_eq!(b.first_index, count);
            assert!(b.t[0] > last_t);
            last_t = *b.t.last().unwrap();
            count += b.len();
        }
        s.finish().unwrap();
        assert_eq!(count, n, "{}", p.display());
        assert_eq!(last_t, bag_seconds(119, 999_000_000, 0));
        let peak = s.buffered_peak();
        assert!(
            (BAG_BLOCK_SAMPLES..=3 * BAG_BLOCK_SAMPLES).contains(&peak),
            "{}: {peak} samples held at most",
            p.display()
        );
        assert!(peak * 10 < n);
    }
}

#[test]
fn a_bag_piped_to_the_line_reader_is_named_as_a_bag() {
    // `footmark ins bag --stream` (or a bag on standard input): the text reader sees its
    // first line and says what it is instead of failing on its bytes
    let dir = tempfile::tempdir().unwrap();
    let msgs = still(20);
    let bags = [
        (
            write_mcap(
                &dir.path().join("a.mcap"),
                &[Topic::imu("/imu", &msgs)],
                4096,
                None,
            ),
            "ROS 2 bag (MCAP)",
        ),
        (
            write_ros1(&dir.path().join("a.bag"), &msgs, "sensor_msgs/Imu", 10),
            "ROS 1 bag (format 2.0)",
        ),
        (
            write_sqlite_folder(&dir.path().join("s"), &msgs).join("bag_0.db3"),
            "ROS 2 bag (SQLite)",
        ),
    ];
    for (p, kind) in bags {
        let r: Box<dyn std::io::Read + Send> = Box::new(File::open(&p).unwrap());
        let e = CsvStream::from_reader(Path::new("<stdin>"), r, &CsvOptions::default())
            .err()
            .unwrap();
        assert_eq!(
            e.to_string(),
            format!(
                "<stdin>: a {kind} is not CSV text: it is not read line by line (--stream); \
                 given as a file without --stream, it is streamed in blocks"
            )
        );
    }
}

#[test]
fn a_stream_dropped_early_stops_its_reader() {
    // the consumer gives up after one block: the reading thread stops at its next block
    // (the receiver gone) instead of decoding the rest; nothing hangs or panics
    let dir = tempfile::tempdir().unwrap();
    let p = write_mcap(
        &dir.path().join("drop.mcap"),
        &[Topic::imu("/imu/data", &long(40_000))],
        1 << 20,
        None,
    );
    for _ in 0..3 {
        let mut s = CsvStream::open(&p, &CsvOptions::default()).unwrap();
        assert_eq!(s.next_block(1).unwrap().unwrap().len(), BAG_BLOCK_SAMPLES);
        assert!(s.bag_report().is_none());
        drop(s);
    }
    // a topic of one message: too few, as the whole reader says
    let one = write_mcap(
        &dir.path().join("one.mcap"),
        &[Topic::imu("/imu", &still(1))],
        4096,
        None,
    );
    assert_eq!(
        err(&one),
        format!(
            "{}: topic '/imu', at least 2 samples are needed, found 1",
            one.display()
        )
    );
}

#[test]
fn a_trajectory_topic_is_chosen_with_topic() {
    use footmark_core::{NavState, Trajectory};
    use footmark_io::{read_trajectory, read_trajectory_topic, TrajReadOptions};
    use nalgebra::{UnitQuaternion, Vector3};
    // footmark's own trajectory bag, its messages copied onto two PoseStamped topics (/a:
    // all 200 poses, /b: the first 80) beside an Imu topic, at 100 Hz from 3 s
    let traj = Trajectory {
        t: (0..200).map(|k| 3.0 + k as f64 * 0.01).collect(),
        states: (0..200)
            .map(|k| NavState {
                p: Vector3::new(k as f64 * 0.01, 0.5, 0.0),
                v: Vector3::zeros(),
                q: UnitQuaternion::from_euler_angles(0.0, 0.0, k as f64 * 1e-3),
            })
            .collect(),
    };
    let dir = tempfile::tempdir().unwrap();
    let one = dir.path().join("one.mcap");
    footmark_io::write_trajectory(&one, &traj).unwrap();
    let bytes = std::fs::read(&one).unwrap();
    let (mut data, mut log) = (Vec::new(), Vec::new());
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        data.push(m.data.to_vec());
        log.push(m.log_time);
    }
    let pose = |name, n: usize| Topic {
        name,
        type_name: "geometry_msgs/msg/PoseStamped",
        schema_encoding: "ros2msg",
        message_encoding: "cdr",
        messages: data[..n].to_vec(),
        log_ns: log[..n].to_vec(),
    };
    let p = write_mcap(
        &dir.path().join("two.mcap"),
        &[
            pose("/a", 200),
            pose("/b", 80),
            Topic::imu("/imu", &still(10)),
        ],
        1 << 16,
        None,
    );
    let o = TrajReadOptions::default();
    assert_eq!(
        read_trajectory(&p, &o).unwrap_err().to_string(),
        format!(
            "{}: 2 trajectory topics: '/a' (geometry_msgs/msg/PoseStamped, 200 messages, \
             100.0 Hz), '/b' (geometry_msgs/msg/PoseStamped, 80 messages, 100.0 Hz); choose \
             one with --topic NAME",
            p.display()
        )
    );
    for (topic, n) in [("/a", 200), ("/b", 80)] {
        let back = read_trajectory_topic(&p, &o, Some(topic)).unwrap();
        assert_eq!(back.traj.t.len(), n);
        assert_eq!(
            back.time_source,
            format!("header.stamp of {topic} (geometry_msgs/msg/PoseStamped)")
        );
        for k in 0..n {
            assert!((back.traj.t[k] - traj.t[k]).abs() < 1e-9, "{k}");
            assert_eq!(back.traj.states[k].p, traj.states[k].p, "{k}");
        }
    }
    assert_eq!(
        read_trajectory_topic(&p, &o, Some("/imu"))
            .unwrap_err()
            .to_string(),
        format!(
            "{}: option --topic: topic '/imu' holds sensor_msgs/msg/Imu, not \
             geometry_msgs/PoseStamped, nav_msgs/Odometry or nav_msgs/Path (trajectory \
             topics: '/a' (geometry_msgs/msg/PoseStamped, 200 messages, 100.0 Hz), '/b' \
             (geometry_msgs/msg/PoseStamped, 80 messages, 100.0 Hz))",
            p.display()
        )
    );
    let e = read_trajectory_topic(&p, &o, Some("/c"))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with(&format!(
            "{}: option --topic: no topic '/c' in the bag (topics: '/a' (",
            p.display()
        )),
        "{e}"
    );
    // a topic for a file without topics
    let csv = dir.path().join("t.csv");
    footmark_io::write_trajectory(&csv, &traj).unwrap();
    assert_eq!(
        read_trajectory_topic(&csv, &o, Some("/a"))
            .unwrap_err()
            .to_string(),
        format!(
            "{}: option --topic: '/a': only a ROS bag has topics",
            csv.display()
        )
    );
}

#[test]
fn the_trajectory_bag_round_trips() {
    use footmark_core::{NavState, Trajectory};
    use nalgebra::{UnitQuaternion, Vector3};
    let traj = Trajectory {
        t: (0..500).map(|k| 12.0 + k as f64 * 5e-3).collect(),
        states: (0..500)
            .map(|k| NavState {
                p: Vector3::new((k as f64 * 0.01).sin(), k as f64 * 1e-3, -0.25),
                v: Vector3::zeros(),
                q: UnitQuaternion::from_euler_angles(0.1, -0.2, k as f64 * 1e-2),
            })
            .collect(),
    };
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("traj.mcap");
    footmark_io::write_trajectory(&p, &traj).unwrap();
    let topics = bag_topics(&p).unwrap();
    assert_eq!(topics.len(), 1);
    assert_eq!(topics[0].topic, "/footmark/pose");
    assert_eq!(topics[0].type_name, "geometry_msgs/msg/PoseStamped");
    assert_eq!(topics[0].count, 500);
    let back = footmark_io::read_trajectory(&p, &footmark_io::TrajReadOptions::default()).unwrap();
    assert_eq!(back.format, footmark_io::TrajInFormat::Bag);
    assert!(back.has_attitude);
    let b = &back.traj;
    assert_eq!(b.t.len(), 500);
    for k in 0..500 {
        // stamps to the nanosecond; positions and attitudes bit for bit
        assert!((b.t[k] - traj.t[k]).abs() < 1e-9, "{k}");
        assert_eq!(b.states[k].p, traj.states[k].p, "{k}");
        assert_eq!(b.states[k].q, traj.states[k].q, "{k}");
    }
}

#[test]
fn a_vicon_trial_as_a_ros1_bag_reads_as_the_csv_of_its_samples() {
    let (msgs, csv) = vicon_messages();
    let dir = tempfile::tempdir().unwrap();
    let csv_path = dir.path().join("trial.csv");
    std::fs::write(&csv_path, &csv).unwrap();
    let want = footmark_io::read_csv(&csv_path, &CsvOptions::default()).unwrap();
    let p = write_ros1(&dir.path().join("trial.bag"), &msgs, "sensor_msgs/Imu", 500);
    assert_eq!(
        footmark_io::layout_of(&p, &CsvOptions::default()).unwrap(),
        Layout::Bag(footmark_io::BagKind::Ros1)
    );
    let (log, findings) = read_imu_checked(&p, &CsvOptions::default(), true).unwrap();
    assert!(findings.is_empty(), "{findings:?}");
    assert_same(&log, &want);
    assert_streams_as(&p, &CsvOptions::default(), &want);
    let (_, report, _) = read_bag_imu(&p, None, BagTime::Stamp).unwrap();
    assert_eq!(report.container, "ROS 1 bag (format 2.0)");
    assert_eq!(report.frame_id, "imu_link");
    assert_eq!(report.topics[0].type_name, "sensor_msgs/Imu");
    assert_eq!(report.log_minus_stamp_s, [0.002, 0.002]);
}

#[test]
fn malformed_ros1_bags_are_named_by_file_topic_and_message() {
    let dir = tempfile::tempdir().unwrap();
    let msgs = still(300);
    let good = write_ros1(&dir.path().join("good.bag"), &msgs, "sensor_msgs/Imu", 100);
    let bytes = std::fs::read(&good).unwrap();
    // truncated in its last chunk
    let p = dir.path().join("cut.bag");
    std::fs::write(&p, &bytes[..bytes.len() - 1000]).unwrap();
    let e = err(&p);
    assert!(
        e.starts_with(&format!(
            "{}: after topic '/imu', message 199: ROS 1 bag: the file ends inside a record data (",
            p.display()
        )),
        "{e}"
    );
    // bz2 chunks: named
    let p = dir.path().join("bz2.bag");
    let at = bytes
        .windows(16)
        .position(|w| w == b"compression=none")
        .unwrap();
    let mut bz = bytes.clone();
    bz.splice(at - 4..at + 16, {
        let mut f = 15u32.to_le_bytes().to_vec();
        f.extend_from_slice(b"compression=bz2");
        f
    });
    // the chunk's header (op field first: 4 + 4 bytes) is one byte shorter: its length
    let hl = at - 4 - 8 - 4;
    let old = u32::from_le_bytes(bz[hl..hl + 4].try_into().unwrap());
    bz[hl..hl + 4].copy_from_slice(&(old - 1).to_le_bytes());
    std::fs::write(&p, &bz).unwrap();
    assert_eq!(
        err(&p),
        format!(
            "{}: before the first message: ROS 1 bag: chunk compression 'bz2' is not supported \
             (footmark reads uncompressed and lz4 chunks: `rosbag decompress` the bag, or \
             `rosbag compress --lz4` it)",
            p.display()
        )
    );
    // unsorted stamps
    let mut un = msgs.clone();
    un.swap(150, 151);
    let p = write_ros1(
        &dir.path().join("unsorted.bag"),
        &un,
        "sensor_msgs/Imu",
        100,
    );
    assert!(
        err(&p).starts_with(&format!(
            "{}: topic '/imu', message 151: header.stamp 1700000001.500000000 s is not after",
            p.display()
        )),
        "{}",
        err(&p)
    );
    // not a bag of format 2.0
    let p = dir.path().join("v12.bag");
    std::fs::write(&p, b"#ROSBAG V1.2\n").unwrap();
    assert_eq!(
        err(&p),
        format!(
            "{}: before the first message: ROS 1 bag: no '#ROSBAG V2.0' line at the start (not \
             a ROS 1 bag of format 2.0)",
            p.display()
        )
    );
}

#[test]
fn a_vicon_trial_as_a_sqlite_bag_folder_reads_as_the_csv_of_its_samples() {
    let (msgs, csv) = vicon_messages();
    let dir = tempfile::tempdir().unwrap();
    let csv_path = dir.path().join("trial.csv");
    std::fs::write(&csv_path, &csv).unwrap();
    let want = footmark_io::read_csv(&csv_path, &CsvOptions::default()).unwrap();
    let bag = write_sqlite_folder(&dir.path().join("rosbag2_trial"), &msgs);
    for p in [bag.clone(), bag.join("bag_0.db3")] {
        assert_eq!(
            footmark_io::layout_of(&p, &CsvOptions::default()).unwrap(),
            Layout::Bag(footmark_io::BagKind::Sqlite),
            "{}",
            p.display()
        );
        let (log, findings) = read_imu_checked(&p, &CsvOptions::default(), true).unwrap();
        assert!(findings.is_empty(), "{findings:?}");
        assert_same(&log, &want);
        assert_streams_as(&p, &CsvOptions::default(), &want);
    }
    let (_, report, _) = read_bag_imu(&bag, None, BagTime::Stamp).unwrap();
    assert_eq!(report.container, "ROS 2 bag (SQLite)");
    assert_eq!(report.topic, "/imu/data");
    assert_eq!(report.topics[0].count, msgs.len() as u64);
    // a folder in MCAP storage: its .mcap files, as listed
    let mdir = dir.path().join("rosbag2_mcap");
    std::fs::create_dir_all(&mdir).unwrap();
    let half = msgs.len() / 2;
    write_mcap(
        &mdir.join("b_0.mcap"),
        &[Topic::imu("/imu/data", &msgs[..half])],
        1 << 16,
        None,
    );
    write_mcap(
        &mdir.join("b_1.mcap"),
        &[Topic::imu("/imu/data", &msgs[half..])],
        1 << 16,
        None,
    );
    std::fs::write(
        mdir.join("metadata.yaml"),
        "rosbag2_bagfile_information:\n  version: 8\n  storage_identifier: mcap\n  \
         relative_file_paths:\n    - b_0.mcap\n    - b_1.mcap\n",
    )
    .unwrap();
    let (log, _) = read_imu_checked(&mdir, &CsvOptions::default(), true).unwrap();
    assert_same(&log, &want);
    assert_streams_as(&mdir, &CsvOptions::default(), &want);
    // a malformed message is named by its index across the files
    let mut bad = msgs[half..half + 20].to_vec();
    bad[5].accel[0] = f64::INFINITY;
    write_mcap(
        &mdir.join("b_1.mcap"),
        &[Topic::imu("/imu/data", &bad)],
        1 << 16,
        None,
    );
    assert_eq!(
        err(&mdir),
        format!(
            "{}: topic '/imu/data', sample {}: accel is not finite (inf)",
            mdir.display(),
            half + 5
        )
    );
}

/// A `.db3` made by the SQL `script` (the tables as a test wants them).
fn db3(path: &Path, script: &str) -> PathBuf {
    let db = rusqlite::Connection::open(path).unwrap();
    db.execute_batch(script).unwrap();
    drop(db);
    path.to_path_buf()
}

#[test]
fn corrupt_sqlite_bags_are_named_by_file_and_cause() {
    let dir = tempfile::tempdir().unwrap();
    let msgs = still(300);
    let folder = write_sqlite_folder(&dir.path().join("good"), &msgs);
    let bytes = std::fs::read(folder.join("bag_0.db3")).unwrap();
    // truncated: the second half of its pages gone
    let p = dir.path().join("cut.db3");
    std::fs::write(&p, &bytes[..bytes.len() / 2]).unwrap();
    assert_eq!(
        err(&p),
        format!(
            "{}: before the first message: SQLite: the database is truncated or corrupt \
             (database disk image is malformed)",
            p.display()
        )
    );
    // garbage in the header
    let mut g = bytes.clone();
    g[..16].copy_from_slice(b"garbage garbage!");
    let p = dir.path().join("garbage.db3");
    std::fs::write(&p, &g).unwrap();
    assert_eq!(
        err(&p),
        format!(
            "{}: before the first message: SQLite: not an SQLite database: its header is not \
             SQLite's (file is not a database)",
            p.display()
        )
    );
    // the same file in a bag folder: the folder named first, then its storage file
    let gdir = dir.path().join("garbage_folder");
    std::fs::create_dir_all(&gdir).unwrap();
    std::fs::write(gdir.join("bag_0.db3"), &g).unwrap();
    std::fs::copy(folder.join("metadata.yaml"), gdir.join("metadata.yaml")).unwrap();
    assert_eq!(
        err(&gdir),
        format!(
            "{}: before the first message: SQLite storage {}: not an SQLite database: its \
             header is not SQLite's (file is not a database)",
            gdir.display(),
            gdir.join("bag_0.db3").display()
        )
    );
    // a messages table without its data column
    let rosbag2_topics = "CREATE TABLE topics(id INTEGER PRIMARY KEY, name TEXT NOT NULL, \
         type TEXT NOT NULL, serialization_format TEXT NOT NULL, offered_qos_profiles TEXT);";
    let p = db3(
        &dir.path().join("nodata.db3"),
        &format!(
            "{rosbag2_topics}
             CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER, timestamp INTEGER);
             INSERT INTO topics VALUES (1, '/imu', 'sensor_msgs/msg/Imu', 'cdr', '');
             INSERT INTO messages VALUES (1, 1, 5);"
        ),
    );
    assert_eq!(
        err(&p),
        format!(
            "{}: before the first message: SQLite: the table 'messages' has no column 'data' \
             (it has id, topic_id, timestamp; rosbag2 writes topic_id, timestamp, data, id)",
            p.display()
        )
    );
    // no messages table at all
    let p = db3(&dir.path().join("notable.db3"), rosbag2_topics);
    assert_eq!(
        err(&p),
        format!(
            "{}: before the first message: SQLite: no table 'messages' (a rosbag2 SQLite bag \
             has the tables topics and messages)",
            p.display()
        )
    );
    // a topic of a type footmark does not read: listed, with its count and rate
    let mut script = format!(
        "{rosbag2_topics}
         CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER, timestamp INTEGER, \
           data BLOB);
         INSERT INTO topics VALUES (1, '/odd', 'my_msgs/msg/Odd', 'cdr', '');"
    );
    for k in 0..3 {
        script += &format!(
            "INSERT INTO messages (topic_id, timestamp, data) VALUES (1, {}, x'00010000');",
            1_700_000_000_000_000_000u64 + k * 500_000_000
        );
    }
    let p = db3(&dir.path().join("odd.db3"), &script);
    assert_eq!(
        err(&p),
        format!(
            "{}: no sensor_msgs/Imu topic in the bag (topics: '/odd' (my_msgs/msg/Odd, 3 \
             messages, 2.0 Hz))",
            p.display()
        )
    );
    let e = read_imu_checked(&p, &opts(Some("/odd"), BagTime::Stamp), false)
        .unwrap_err()
        .to_string();
    assert_eq!(
        e,
        format!(
            "{}: option --topic: topic '/odd' holds my_msgs/msg/Odd, not sensor_msgs/Imu (Imu \
             topics: none)",
            p.display()
        )
    );
    // an Imu topic serialized other than in CDR
    let p = db3(
        &dir.path().join("json.db3"),
        &script.replace("'my_msgs/msg/Odd', 'cdr'", "'sensor_msgs/msg/Imu', 'json'"),
    );
    assert_eq!(
        err(&p),
        format!(
            "{}: topic '/odd': schema encoding '', message encoding 'json': footmark reads ROS \
             2 CDR messages (schema ros2msg or ros2idl, messages cdr) and ROS 1 messages",
            p.display()
        )
    );
    // a message whose data is not a BLOB: named by topic and message index
    let mut rows = String::new();
    for (k, m) in msgs[..10].iter().enumerate() {
        let hex: String = imu_cdr(m).iter().map(|b| format!("{b:02x}")).collect();
        let data = if k == 4 {
            "NULL".to_string()
        } else {
            format!("x'{hex}'")
        };
        rows += &format!(
            "INSERT INTO messages (topic_id, timestamp, data) VALUES (1, {}, {data});",
            m.log_ns
        );
    }
    let p = db3(
        &dir.path().join("null.db3"),
        &format!(
            "{rosbag2_topics}
             CREATE TABLE messages(id INTEGER PRIMARY KEY, topic_id INTEGER, timestamp INTEGER, \
               data BLOB);
             INSERT INTO topics VALUES (1, '/imu', 'sensor_msgs/msg/Imu', 'cdr', '');
             {rows}"
        ),
    );
    assert_eq!(
        err(&p),
        format!(
            "{}: topic '/imu', message 4: SQLite: the data column holds NULL, not the \
             message's bytes (a BLOB)",
            p.display()
        )
    );
}

/// A ROS 1 bag of the messages `data` (log time, bytes) of type `ty` on `topic`, in
/// one uncompressed chunk.
fn write_ros1_raw(path: &Path, topic: &str, ty: &str, data: &[(u64, Vec<u8>)]) -> PathBuf {
    let mut out = b"#ROSBAG V2.0\n".to_vec();
    let mut conn = Vec::new();
    for (k, v) in [("topic", topic), ("type", ty)] {
        conn.extend_from_slice(&((k.len() + 1 + v.len()) as u32).to_le_bytes());
        conn.extend_from_slice(k.as_bytes());
        conn.push(b'=');
        conn.extend_from_slice(v.as_bytes());
    }
    let mut chunk = Vec::new();
    ros1_record(
        &mut chunk,
        &[
            ("op", &[0x07]),
            ("conn", &7u32.to_le_bytes()),
            ("topic", topic.as_bytes()),
        ],
        &conn,
    );
    for (log, d) in data {
        let time = [
            ((log / 1_000_000_000) as u32).to_le_bytes(),
            ((log % 1_000_000_000) as u32).to_le_bytes(),
        ]
        .concat();
        ros1_record(
            &mut chunk,
            &[
                ("op", &[0x02]),
                ("conn", &7u32.to_le_bytes()),
                ("time", &time),
            ],
            d,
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
    std::fs::write(path, &out).unwrap();
    path.to_path_buf()
}

/// A ROS 1 `std_msgs/Header` then a pose (position, orientation x y z w).
fn ros1_header_pose(b: &mut Vec<u8>, sec: u32, nsec: u32, p: [f64; 3], q: [f64; 4]) {
    b.extend_from_slice(&0u32.to_le_bytes());
    b.extend_from_slice(&sec.to_le_bytes());
    b.extend_from_slice(&nsec.to_le_bytes());
    b.extend_from_slice(&3u32.to_le_bytes());
    b.extend_from_slice(b"map");
    for v in p.into_iter().chain(q) {
        b.extend_from_slice(&v.to_le_bytes());
    }
}

#[test]
fn ros1_odometry_and_path_bags_read_as_trajectories() {
    let dir = tempfile::tempdir().unwrap();
    let pose = |k: usize| {
        let a = k as f64 * 0.1;
        (
            [k as f64, -0.5 * k as f64, 0.25],
            [0.0, 0.0, (a / 2.0).sin(), (a / 2.0).cos()],
        )
    };
    // Odometry: header, child_frame_id, pose (then its covariance and the twist)
    let odom: Vec<(u64, Vec<u8>)> = (0..20)
        .map(|k| {
            let (p, q) = pose(k);
            let mut b = Vec::new();
            // header, then child_frame_id before the pose
            b.extend_from_slice(&0u32.to_le_bytes());
            b.extend_from_slice(&(100 + k as u32 / 10).to_le_bytes());
            b.extend_from_slice(&((k as u32 % 10) * 100_000_000).to_le_bytes());
            b.extend_from_slice(&4u32.to_le_bytes());
            b.extend_from_slice(b"odom");
            b.extend_from_slice(&9u32.to_le_bytes());
            b.extend_from_slice(b"base_link");
            for v in p.into_iter().chain(q) {
                b.extend_from_slice(&v.to_le_bytes());
            }
            b.extend_from_slice(&[0u8; 8 * (36 + 6 + 36)]);
            (k as u64 * 100_000_000, b)
        })
        .collect();
    let p = write_ros1_raw(
        &dir.path().join("odom.bag"),
        "/odom",
        "nav_msgs/Odometry",
        &odom,
    );
    let t = footmark_io::read_trajectory(&p, &Default::default()).unwrap();
    assert_eq!(t.format, footmark_io::TrajInFormat::Bag);
    assert_eq!(t.time_source, "header.stamp of /odom (nav_msgs/Odometry)");
    assert_eq!(t.traj.t.len(), 20);
    assert!((t.traj.t[13] - 101.3).abs() < 1e-12);
    assert_eq!(
        t.traj.states[13].p,
        nalgebra::Vector3::new(13.0, -6.5, 0.25)
    );
    let (_, q) = pose(13);
    assert_eq!(t.traj.states[13].q.quaternion().coords.as_slice(), &q);
    // Path: its last message holds the trajectory (earlier ones are its beginnings)
    let path_msg = |n: usize| {
        let mut b = Vec::new();
        ros1_header_pose(&mut b, 0, 0, [0.0; 3], [0.0, 0.0, 0.0, 1.0]);
        b.truncate(4 + 4 + 4 + 4 + 3);
        b.extend_from_slice(&(n as u32).to_le_bytes());
        for k in 0..n {
            let (p, q) = pose(k);
            ros1_header_pose(&mut b, 50, k as u32 * 10_000_000, p, q);
        }
        b
    };
    let msgs = vec![(1, path_msg(3)), (2, path_msg(12))];
    let p = write_ros1_raw(
        &dir.path().join("path.bag"),
        "/path",
        "nav_msgs/Path",
        &msgs,
    );
    let t = footmark_io::read_trajectory(&p, &Default::default()).unwrap();
    assert_eq!(t.traj.t.len(), 12);
    assert!((t.traj.t[11] - 50.11).abs() < 1e-12);
    assert_eq!(
        t.traj.states[11].p,
        nalgebra::Vector3::new(11.0, -5.5, 0.25)
    );
    // a pose going back in time: named by message and pose
    let mut bad = path_msg(5);
    let n = bad.len();
    // the last pose's stamp (nsec) set to 0, before pose 3's
    let at = n - 7 * 8 - 3 - 4 - 4;
    bad[at..at + 4].copy_from_slice(&0u32.to_le_bytes());
    let p = write_ros1_raw(
        &dir.path().join("bad.bag"),
        "/path",
        "nav_msgs/Path",
        &[(1, bad)],
    );
    assert_eq!(
        footmark_io::read_trajectory(&p, &Default::default())
            .unwrap_err()
            .to_string(),
        format!(
            "{}: topic '/path', message 0, pose 4: header.stamp 50.000000000 s is not after \
             the previous pose's 50.030000000 s",
            p.display()
        )
    );
}
