//! ROS bags through the built binary: a shared Vicon trial as an MCAP bag gives the
//! trajectory of the CSV of its samples, bit for bit; `info` lists the topics; the
//! trajectory bag written by `ins --out traj.mcap` is scored like any trajectory.

#[path = "../../io/tests/bag_writers/mod.rs"]
mod bag_writers;
mod common;
use common::{footmark, run_err, run_json, shared};
use std::path::{Path, PathBuf};

/// The first Vicon trial written as an MCAP bag (stamped from 1 700 000 000 s) and as
/// the CSV of the same samples (the times footmark gives the stamps).
fn trial_as_bag_and_csv(dir: &Path) -> (PathBuf, PathBuf) {
    let mat = shared().join("data/pyshoe-vicon/2017-11-22-11-22-03.mat");
    let log = footmark_io::read_pyshoe_mat(&mat).unwrap().log;
    let bag = dir.join("trial.mcap");
    let f = std::fs::File::create(&bag).unwrap();
    footmark_io::write_imu_mcap(f, &log, "/foot/imu", "foot_link", 1_700_000_000).unwrap();
    // what the bag holds, read back, as the CSV of its samples
    let (back, _, _) = footmark_io::read_bag_imu(&bag, None, footmark_io::BagTime::Stamp).unwrap();
    let mut csv = String::from("t,ax,ay,az,gx,gy,gz\n");
    for i in 0..back.len() {
        let (a, g) = (back.accel()[i], back.gyro()[i]);
        csv += &format!(
            "{},{},{},{},{},{},{}\n",
            back.t()[i],
            a.x,
            a.y,
            a.z,
            g.x,
            g.y,
            g.z
        );
    }
    let p = dir.join("trial.csv");
    std::fs::write(&p, csv).unwrap();
    // the bag's samples are the trial's, bit for bit (times: to the nanosecond)
    assert_eq!(back.accel(), log.accel());
    assert_eq!(back.gyro(), log.gyro());
    (bag, p)
}

/// `footmark ins FILE --detector shoe --gamma 1e7 --json --out OUT`: the JSON and the
/// bytes of the trajectory.
fn ins(file: &Path, out: &Path, extra: &[&str]) -> (serde_json::Value, Vec<u8>) {
    let v = run_json(
        footmark()
            .args(["ins"])
            .arg(file)
            .args(["--detector", "shoe", "--gamma", "1e7", "--json", "--out"])
            .arg(out)
            .args(extra),
    );
    (v, std::fs::read(out).unwrap())
}

#[test]
fn a_vicon_trial_bag_gives_the_csv_trajectory_bit_for_bit() {
    let d = tempfile::tempdir().unwrap();
    let (bag, csv) = trial_as_bag_and_csv(d.path());
    let (va, ta) = ins(&bag, &d.path().join("bag.csv"), &[]);
    let (vb, tb) = ins(&csv, &d.path().join("csv.csv"), &[]);
    // both streamed in constant memory; the whole-file path gives the same bytes
    assert_eq!(va["mode"], "streamed");
    assert_eq!(vb["mode"], "streamed");
    assert!(ta.len() > 100_000);
    assert!(ta == tb, "the trajectories differ");
    assert_eq!(va["final_position_m"], vb["final_position_m"]);
    // read whole, the causal filter (the default there is the smoother)
    let (vc, tc) = ins(
        &bag,
        &d.path().join("batch.csv"),
        &["--in-memory", "--causal"],
    );
    assert_eq!(vc["mode"], "batch");
    assert!(tc == tb, "the batch trajectory differs");
}

#[test]
fn the_trial_as_ros1_and_sqlite_bags_streams_to_the_csv_trajectory() {
    // the trial's messages (stamps from 1 700 000 000 s, log 2 ms later) as a ROS 1 bag,
    // a rosbag2 SQLite folder, its .db3 alone, and the CSV of the same samples
    let d = tempfile::tempdir().unwrap();
    let (msgs, text) = bag_writers::vicon_messages();
    let csv = d.path().join("trial.csv");
    std::fs::write(&csv, text).unwrap();
    let ros1 = bag_writers::write_ros1(&d.path().join("t.bag"), &msgs, "sensor_msgs/Imu", 500);
    let folder = bag_writers::write_sqlite_folder(&d.path().join("rosbag2_t"), &msgs);
    let mcap = bag_writers::write_mcap(
        &d.path().join("t.mcap"),
        &[bag_writers::Topic::imu("/imu/data", &msgs)],
        1 << 16,
        Some(mcap::Compression::Lz4),
    );
    let (vc, want) = ins(&csv, &d.path().join("csv.csv"), &[]);
    assert_eq!(vc["mode"], "streamed");
    assert!(want.len() > 100_000);
    for (i, bag) in [ros1, folder.clone(), folder.join("bag_0.db3"), mcap]
        .iter()
        .enumerate()
    {
        let (v, got) = ins(bag, &d.path().join(format!("{i}.csv")), &[]);
        assert_eq!(v["mode"], "streamed", "{}", bag.display());
        assert_eq!(v["samples"], vc["samples"]);
        assert!(got == want, "{}: the trajectory differs", bag.display());
    }
}

#[test]
fn info_lists_the_topics_and_what_it_reads() {
    let d = tempfile::tempdir().unwrap();
    let (bag, csv) = trial_as_bag_and_csv(d.path());
    let v = run_json(footmark().arg("info").arg(&bag).arg("--json"));
    assert_eq!(v["layout"], "ROS 2 bag (MCAP)");
    // streamed like the CSV of the same samples: the same figures
    let vc = run_json(footmark().arg("info").arg(&csv).arg("--json"));
    for k in [
        "samples",
        "duration_s",
        "rate_hz",
        "gaps",
        "has_ground_truth",
    ] {
        assert_eq!(v[k], vc[k], "{k}");
    }
    let b = &v["bag"];
    assert_eq!(b["topic"], "/foot/imu");
    assert_eq!(b["frame_id"], "foot_link");
    assert_eq!(b["time"], "stamp");
    assert_eq!(b["time_origin_s"], 1_700_000_000);
    assert_eq!(
        b["ignored"],
        "orientation and the three covariance matrices"
    );
    let t = &b["topics"][0];
    assert_eq!(t["topic"], "/foot/imu");
    assert_eq!(t["type"], "sensor_msgs/msg/Imu");
    assert_eq!(t["count"], v["samples"]);
    assert!((t["rate_hz"].as_f64().unwrap() - 200.0).abs() < 1.0);
    let out = footmark().arg("info").arg(&bag).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("  topics\n    /foot/imu"), "{text}");
    assert!(text.contains("sensor_msgs/msg/Imu"), "{text}");
    assert!(
        text.contains("reads topic      /foot/imu (frame 'foot_link')"),
        "{text}"
    );
    assert!(text.contains("not read         orientation and the three covariance matrices"));
}

#[test]
fn the_trajectory_bag_is_scored_like_its_csv() {
    let d = tempfile::tempdir().unwrap();
    let mat = shared().join("data/pyshoe-vicon/2017-11-22-11-22-03.mat");
    let (m, c) = (d.path().join("traj.mcap"), d.path().join("traj.csv"));
    for out in [&m, &c] {
        run_json(
            footmark()
                .arg("ins")
                .arg(&mat)
                .args(["--detector", "shoe", "--gamma", "1e7", "--json", "--out"])
                .arg(out),
        );
    }
    let topics = footmark_io::bag_topics(&m).unwrap();
    assert_eq!(topics[0].topic, "/footmark/pose");
    assert_eq!(topics[0].type_name, "geometry_msgs/msg/PoseStamped");
    let score = |est: &Path| {
        run_json(
            footmark()
                .arg("score")
                .arg(est)
                .arg("--truth")
                .arg(&mat)
                .arg("--json"),
        )
    };
    let (sm, sc) = (score(&m), score(&c));
    assert_eq!(sm["estimate"]["format"], "bag");
    for k in ["armse_2d_m", "armse_3d_m"] {
        let (a, b) = (sm["dense"][k].as_f64(), sc["dense"][k].as_f64());
        assert!(a.is_some(), "{k}: {sm}");
        // stamps to the nanosecond: the same score to 1e-6 m
        assert!((a.unwrap() - b.unwrap()).abs() < 1e-6, "{k}: {a:?} {b:?}");
    }
}

/// The stamps \[ns since 1970\] and log times of the PoseStamped messages of the
/// trajectory bag `bytes` (CDR: 4 bytes of encapsulation, then `int32 sec`, `uint32
/// nanosec`).
fn pose_stamps(bytes: &[u8]) -> Vec<(i128, u64)> {
    mcap::MessageStream::new(bytes)
        .unwrap()
        .map(|m| {
            let m = m.unwrap();
            assert_eq!(m.channel.topic, "/footmark/pose");
            let d = &m.data;
            let sec = i32::from_le_bytes(d[4..8].try_into().unwrap());
            let nsec = u32::from_le_bytes(d[8..12].try_into().unwrap());
            (sec as i128 * 1_000_000_000 + nsec as i128, m.log_time)
        })
        .collect()
}

#[test]
fn the_trajectory_bag_of_a_bag_is_stamped_on_its_clock() {
    // the trial as a ROS 1 bag stamped from 1 700 000 000 s (log times 2 ms later): the
    // poses footmark writes carry the input's stamps (s since 1970), to 1 ns
    let d = tempfile::tempdir().unwrap();
    let (msgs, text) = bag_writers::vicon_messages();
    let bag = bag_writers::write_ros1(&d.path().join("t.bag"), &msgs, "sensor_msgs/Imu", 500);
    let (v, bytes) = ins(&bag, &d.path().join("traj.mcap"), &[]);
    assert_eq!(v["mode"], "streamed");
    assert_eq!(v["time_origin_s"], 1_700_000_000);
    let got = pose_stamps(&bytes);
    assert_eq!(got.len(), msgs.len());
    for (k, ((stamp, log), m)) in got.iter().zip(&msgs).enumerate() {
        let want = m.sec as i128 * 1_000_000_000 + m.nsec as i128;
        assert!(
            (stamp - want).abs() <= 1,
            "pose {k}: {stamp} ns, input {want} ns"
        );
        assert_eq!(*log as i128, *stamp);
    }
    // on the log clock (--time log): the log times, 2 ms after the stamps
    let (v, bytes) = ins(&bag, &d.path().join("log.mcap"), &["--time", "log"]);
    assert_eq!(v["time_origin_s"], 1_700_000_000);
    let got = pose_stamps(&bytes);
    for (k, ((stamp, _), m)) in got.iter().zip(&msgs).enumerate() {
        assert!((stamp - m.log_ns as i128).abs() <= 1, "pose {k}");
    }
    // batch (in memory) the same bytes
    let (vb, batch) = ins(
        &bag,
        &d.path().join("batch.mcap"),
        &["--in-memory", "--causal"],
    );
    assert_eq!(vb["mode"], "batch");
    assert_eq!(vb["time_origin_s"], 1_700_000_000);
    let streamed = std::fs::read(d.path().join("traj.mcap")).unwrap();
    assert!(
        batch == streamed,
        "batch and streamed trajectory bags differ"
    );
    // read back as a trajectory: the poses at the input's times since 1970
    let t = footmark_io::read_trajectory(&d.path().join("traj.mcap"), &Default::default()).unwrap();
    assert!((t.traj.t[0] - (msgs[0].sec as f64 + msgs[0].nsec as f64 * 1e-9)).abs() < 1e-6);
    // a CSV's trajectory: its own times, no origin
    let csv = d.path().join("t.csv");
    std::fs::write(&csv, text).unwrap();
    let (vc, bytes) = ins(&csv, &d.path().join("csv.mcap"), &[]);
    assert!(vc.get("time_origin_s").is_none(), "{vc}");
    let first = pose_stamps(&bytes)[0].0;
    assert!(first < 1_000_000_000, "{first}");
}

#[test]
fn score_reads_the_trajectory_topic_given_with_topic() {
    // footmark's trajectory bag of the trial, its poses copied onto two topics (/a: all,
    // /b: the first 1000): without --topic an error listing both, with it that topic
    let d = tempfile::tempdir().unwrap();
    let mat = shared().join("data/pyshoe-vicon/2017-11-22-11-22-03.mat");
    let one = d.path().join("one.mcap");
    ins(&mat, &one, &[]);
    let bytes = std::fs::read(&one).unwrap();
    let (mut data, mut log) = (Vec::new(), Vec::new());
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        data.push(m.data.to_vec());
        log.push(m.log_time);
    }
    let n = data.len();
    let pose = |name, k: usize| bag_writers::Topic {
        name,
        type_name: "geometry_msgs/msg/PoseStamped",
        schema_encoding: "ros2msg",
        message_encoding: "cdr",
        messages: data[..k].to_vec(),
        log_ns: log[..k].to_vec(),
    };
    let two = bag_writers::write_mcap(
        &d.path().join("two.mcap"),
        &[pose("/a", n), pose("/b", 1000)],
        1 << 20,
        None,
    );
    let score = |est: &Path, extra: &[&str]| {
        let mut c = footmark();
        c.arg("score")
            .arg(est)
            .arg("--truth")
            .arg(&mat)
            .arg("--json")
            .args(extra);
        c
    };
    let e = run_err(&mut score(&two, &[]));
    assert!(
        e.contains(&format!(
            "{}: 2 trajectory topics: '/a' (geometry_msgs/msg/PoseStamped, {n} messages",
            two.display()
        )) && e.contains("choose one with --topic NAME"),
        "{e}"
    );
    let (want, got) = (
        run_json(&mut score(&one, &[])),
        run_json(&mut score(&two, &["--topic", "/a"])),
    );
    assert_eq!(got["estimate"]["samples"], n);
    assert_eq!(got["dense"], want["dense"]);
    let b = run_json(&mut score(&two, &["--topic", "/b"]));
    assert_eq!(b["estimate"]["samples"], 1000);
    let e = run_err(&mut score(&two, &["--topic", "/c"]));
    assert!(
        e.contains("option --topic: no topic '/c' in the bag"),
        "{e}"
    );
}

#[test]
fn a_streamed_bag_whose_clocks_disagree_is_warned_about() {
    // the trial as an MCAP bag whose recorder logged the second half 0.3 s late: the
    // streamed run warns once at the end (as the batch reader does), --strict refuses it
    let d = tempfile::tempdir().unwrap();
    let (mut msgs, _) = bag_writers::vicon_messages();
    let half = msgs.len() / 2;
    for m in &mut msgs[half..] {
        m.log_ns += 300_000_000;
    }
    let bag = bag_writers::write_mcap(
        &d.path().join("late.mcap"),
        &[bag_writers::Topic::imu("/imu/data", &msgs)],
        1 << 16,
        None,
    );
    let out = footmark()
        .arg("ins")
        .arg(&bag)
        .args(["--detector", "shoe", "--gamma", "1e7", "--json", "--out"])
        .arg(d.path().join("t.csv"))
        .output()
        .unwrap();
    assert!(out.status.success());
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["mode"], "streamed");
    let err = String::from_utf8_lossy(&out.stderr);
    let want = format!(
        "{}: topic '/imu/data': the log time minus header.stamp ranges from 0.002000 s to \
         0.302000 s over the {} messages (more than 0.1 s apart): the two clocks disagree; \
         the samples are timed by header.stamp (--time log for the other)",
        bag.display(),
        msgs.len()
    );
    assert_eq!(err.matches(&want).count(), 1, "{err}");
    let e = run_err(
        footmark()
            .arg("ins")
            .arg(&bag)
            .args(["--detector", "shoe", "--gamma", "1e7", "--strict", "--out"])
            .arg(d.path().join("strict.csv")),
    );
    assert!(e.contains(&want), "{e}");
    assert!(!d.path().join("strict.csv").exists());
}
