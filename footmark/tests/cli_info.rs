//! `footmark info` end to end, through the built binary.

mod common;
use common::{footmark, run_err, run_json};

#[test]
fn info_json_on_every_real_trial() {
    let trials = footmark_testdata::pyshoe_vicon_trials().expect("shared data");
    assert_eq!(trials.len(), 44);
    for p in trials {
        let v = run_json(footmark().arg("info").arg(&p).arg("--json"));
        let rate = v["rate_hz"].as_f64().unwrap();
        assert!((rate - 200.0).abs() <= 1.0, "{}: {rate}", p.display());
        assert!(v["samples"].as_u64().unwrap() > 3000);
        assert_eq!(v["has_ground_truth"], true);
        assert!(v["gaps"]["count"].is_u64());
    }
}

#[test]
fn info_bad_input_exits_nonzero_with_cause() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("broken.csv");
    std::fs::write(
        &p,
        "t,ax,ay,az,gx,gy,gz\n0,0,0,9.8,0,0,0\n0.1,x,0,9.8,0,0,0\n",
    )
    .unwrap();
    let out = footmark().arg("info").arg(&p).output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("broken.csv") && err.contains("line 3") && err.contains("'ax'"),
        "{err}"
    );
    assert!(out.stdout.is_empty());
}

#[test]
fn info_without_time_column_needs_rate() {
    let d = tempfile::tempdir().unwrap();
    let p = d.path().join("notime.csv");
    std::fs::write(
        &p,
        "AccX,AccY,AccZ,GyroX,GyroY,GyroZ\n0,0,1,0,0,0\n0,0,1,0,0,0\n0,0,1,0,0,0\n",
    )
    .unwrap();
    assert!(run_err(footmark().arg("info").arg(&p)).contains("--rate HZ"));
    let v = run_json(
        footmark()
            .args(["info", "--rate", "125", "--accel-unit", "g", "--json"])
            .arg(&p),
    );
    assert!((v["rate_hz"].as_f64().unwrap() - 125.0).abs() < 1e-9);
    assert_eq!(v["samples"], 3);
}
