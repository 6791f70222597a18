//! `footmark train --stand-speed --leave-one-trial-out` on the 9 labelled shared trials
//! (issue #28): the walk/run/stand classifier's leave-one-trial-out score as the report
//! gives it, and the errors of the new options. Needs the shared data (FOOTMARK_SHARED).

mod common;
use common::{footmark, run_err, run_json};
use footmark_testdata::pyshoe_vicon_dir;

/// `--class walk=... --class run=...` from labels.csv.
fn class_args() -> Vec<String> {
    let dir = pyshoe_vicon_dir().expect("shared data");
    let labels = std::fs::read_to_string(dir.join("labels.csv")).unwrap();
    let mut walk = Vec::new();
    let mut run = Vec::new();
    for l in labels.lines().skip(1).filter(|l| !l.trim().is_empty()) {
        let (name, motion) = l.split_once(',').unwrap();
        let p = dir.join(format!("{name}.mat")).display().to_string();
        match motion.trim() {
            "walk" => walk.push(p),
            _ => run.push(p),
        }
    }
    vec![
        "--class".into(),
        format!("walk={}", walk.join(",")),
        "--class".into(),
        format!("run={}", run.join(",")),
    ]
}

#[test]
fn gait_classifier_across_trials_as_reported() {
    let d = tempfile::tempdir().unwrap();
    let out = d.path().join("gait.json");
    let v = run_json(
        footmark()
            .arg("train")
            .args(class_args())
            .args([
                "--features",
                "gait",
                "--window-s",
                "2",
                "--stand-speed",
                "0.2",
            ])
            .args(["--crop", "0", "--windows", "100", "--folds", "0"])
            .args(["--leave-one-trial-out", "--json", "--out"])
            .arg(&out),
    );
    assert_eq!(v["classes"], serde_json::json!(["walk", "run", "stand"]));
    let l = &v["leave_one_trial_out"];
    assert_eq!(l["hop"], 40);
    let counts: Vec<Vec<u64>> = serde_json::from_value(l["pooled"]["confusion"].clone()).unwrap();
    let total: u64 = counts.iter().flatten().sum();
    let right: u64 = (0..3).map(|i| counts[i][i]).sum();
    assert_eq!((right, total), (1163, 1224), "{counts:?}");
    assert!(l["pooled"]["accuracy"].as_f64().unwrap() >= 0.95);
    assert_eq!(l["trials"].as_array().unwrap().len(), 9);
    // The saved model is a version-2 gait model with the standing class.
    let m: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(m["version"], 2);
    assert_eq!(m["features"]["kind"], "gait");
    // Without the option there is no such field.
    let v = run_json(
        footmark()
            .arg("train")
            .args(class_args())
            .args(["--windows", "20", "--folds", "0", "--json", "--out"])
            .arg(d.path().join("p.json")),
    );
    assert!(v.get("leave_one_trial_out").is_none());
}

#[test]
fn standing_needs_truth_and_a_free_class_name() {
    let d = tempfile::tempdir().unwrap();
    let csv = d.path().join("a.csv");
    let mut text = String::from("t,ax,ay,az,gx,gy,gz\n");
    for i in 0..2000 {
        let t = i as f64 / 100.0;
        text += &format!("{t},0,0,9.81,{},0,0\n", (t * 6.0).sin());
    }
    std::fs::write(&csv, text).unwrap();
    let out = d.path().join("m.json");
    let e = run_err(
        footmark()
            .arg("train")
            .args(["--class", &format!("walk={}", csv.display())])
            .args(["--class", &format!("run={}", csv.display())])
            .args(["--stand-speed", "0.2", "--out"])
            .arg(&out),
    );
    assert!(
        e.contains("--stand-speed labels standing from motion-capture positions, and")
            && e.contains("a.csv has none"),
        "{e}"
    );
    let e = run_err(
        footmark()
            .arg("train")
            .args(["--class", &format!("walk={}", csv.display())])
            .args(["--class", &format!("stand={}", csv.display())])
            .args(["--stand-speed", "0.2", "--out"])
            .arg(&out),
    );
    assert!(e.contains("a --class of that name is not allowed"), "{e}");
    let e = run_err(
        footmark()
            .arg("train")
            .args(["--class", &format!("walk={}", csv.display())])
            .args(["--class", &format!("run={}", csv.display())])
            .args(["--stand-speed=-1", "--out"])
            .arg(&out),
    );
    assert!(e.contains("--stand-speed -1: expected a speed > 0"), "{e}");
}
