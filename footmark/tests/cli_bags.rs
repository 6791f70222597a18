//! ROS bags through the built binary: a shared Vicon trial as an MCAP bag gives the
//! trajectory of the CSV of its samples, bit for bit; `info` lists the topics; the
//! trajectory bag written by `ins --out traj.mcap` is scored like any trajectory.

mod common;
use common::{footmark, run_json, shared};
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

#[test]
fn a_vicon_trial_bag_gives_the_csv_trajectory_bit_for_bit() {
    let d = tempfile::tempdir().unwrap();
    let (bag, csv) = trial_as_bag_and_csv(d.path());
    let (a, b) = (d.path().join("bag.csv"), d.path().join("csv.csv"));
    let va = run_json(
        footmark()
            .args(["ins"])
            .arg(&bag)
            .args(["--detector", "shoe", "--gamma", "1e7", "--json", "--out"])
            .arg(&a),
    );
    let vb = run_json(
        footmark()
            .args(["ins"])
            .arg(&csv)
            .args(["--detector", "shoe", "--gamma", "1e7", "--json", "--out"])
            .arg(&b),
    );
    assert_eq!(va["mode"], "batch");
    assert_eq!(vb["mode"], "streamed");
    let (ta, tb) = (std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    assert!(ta.len() > 100_000);
    assert!(ta == tb, "the trajectories differ");
    assert_eq!(va["final_position_m"], vb["final_position_m"]);
}

#[test]
fn info_lists_the_topics_and_what_it_reads() {
    let d = tempfile::tempdir().unwrap();
    let (bag, _) = trial_as_bag_and_csv(d.path());
    let v = run_json(footmark().arg("info").arg(&bag).arg("--json"));
    assert_eq!(v["layout"], "ROS 2 bag (MCAP)");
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
