//! `--smoother`, `--zaru-sigma` and `--level-sigma` on `footmark ins` and `vicon-eval`:
//! the smoothed trajectory ends where the forward one ends (RTS boundary), differs before,
//! the JSON names the choice, unknown values and ZARU without bias states are refused.

mod common;
use common::{footmark, run_err, run_json, shared};

#[test]
fn ins_smoother_rts_keeps_the_last_state_and_names_itself() {
    let trial = shared().join("data/pyshoe-vicon/2017-11-22-11-22-03.mat");
    let dir = tempfile::tempdir().unwrap();
    let mut out = vec![];
    for s in ["none", "rts"] {
        let path = dir.path().join(format!("{s}.csv"));
        let v = run_json(
            footmark()
                .args(["ins"])
                .arg(&trial)
                .args(["--smoother", s, "--json", "--out"])
                .arg(&path),
        );
        assert_eq!(v["smoother"], s);
        out.push((v, std::fs::read_to_string(&path).unwrap()));
    }
    assert_eq!(out[0].0["final_position_m"], out[1].0["final_position_m"]);
    let (a, b) = (&out[0].1, &out[1].1);
    assert_eq!(a.lines().count(), b.lines().count());
    assert_eq!(a.lines().last(), b.lines().last());
    assert_ne!(a, b);
}

#[test]
fn bad_smoother_options_are_refused() {
    let trial = shared().join("data/pyshoe-vicon/2017-11-22-11-22-03.mat");
    let err = run_err(footmark().args(["ins"]).arg(&trial).args([
        "--smoother",
        "rtss",
        "--out",
        "/tmp/x.csv",
    ]));
    assert!(err.contains("rtss") && err.contains("rts"), "{err}");
    let err = run_err(footmark().args(["ins"]).arg(&trial).args([
        "--zaru-sigma",
        "0.1",
        "--out",
        "/tmp/x.csv",
    ]));
    assert!(err.contains("--biases"), "{err}");
    let err = run_err(footmark().args(["ins"]).arg(&trial).args([
        "--level-sigma",
        "0",
        "--out",
        "/tmp/x.csv",
    ]));
    assert!(err.contains("level sigma"), "{err}");
}

#[test]
fn vicon_eval_smoother_with_level_floor_on_the_stored_flags() {
    let d = shared().join("data/pyshoe-vicon");
    let v = run_json(footmark().args(["vicon-eval"]).arg(&d).args([
        "--zv",
        "stored",
        "--smoother",
        "rts",
        "--level-sigma",
        "0.01",
        "--json",
    ]));
    assert_eq!(v["smoother"], "rts");
    assert_eq!(v["ekf"]["level"]["sigma"], 0.01);
    let fwd = run_json(
        footmark()
            .args(["vicon-eval"])
            .arg(&d)
            .args(["--zv", "stored", "--json"]),
    );
    assert_eq!(fwd["smoother"], "none");
    let m = |v: &serde_json::Value, k: &str| v[k].as_f64().unwrap();
    // smoothing and the level floor beat the forward filter in both columns
    assert!(m(&v, "mean_armse_2d") < m(&fwd, "mean_armse_2d"));
    assert!(m(&v, "mean_armse_3d") < 0.5 * m(&fwd, "mean_armse_3d"));
}
