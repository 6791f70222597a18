//! Every result a command prints or writes names its format and version (issue #15), and
//! the readers of map.json check them: a map of another format is an error naming the
//! file and the field; a map of an older version (no `format`) still reads.

mod common;
use common::{footmark, run_err, run_json, simulate_hallway, trial};
use serde_json::Value;
use std::path::Path;

fn assert_format(v: &Value, name: &str) {
    assert_eq!(v["format"], name, "{v}");
    assert_eq!(v["version"], 1, "{v}");
}

fn survey_json(dir: &Path, truth: &Path, out: &str) -> Value {
    run_json(
        footmark()
            .arg("survey")
            .arg(dir.join("forward.csv"))
            .arg("--backward")
            .arg(dir.join("backward.csv"))
            .arg("--layout")
            .arg(dir.join("layout.json"))
            .args(["--mc-samples", "0", "--json", "--out"])
            .arg(dir.join(out))
            .arg("--truth")
            .arg(truth),
    )
}

#[test]
fn survey_results_are_typed_and_older_maps_still_read() {
    let d = tempfile::tempdir().unwrap();
    let dir = d.path();
    let sim = run_json(
        footmark()
            .args(["simulate", "--scenario", "survey", "--seed", "2", "--json"])
            .arg("--out")
            .arg(dir),
    );
    assert_format(&sim, "footmark-simulate");
    let truth = dir.join("truth.json");
    let s = survey_json(dir, &truth, "map.json");
    assert_format(&s, "footmark-survey");
    let map: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("map.json")).unwrap()).unwrap();
    assert_format(&map, "footmark-map");
    assert_eq!(map["schema_version"], 1);

    // the truth as an older footmark wrote it (no format, no version) gives the same errors
    let text = std::fs::read_to_string(&truth).unwrap();
    let legacy = text
        .replacen("  \"format\": \"footmark-map\",\n", "", 1)
        .replacen("  \"version\": 1,\n", "", 1);
    assert_ne!(legacy, text);
    let old = dir.join("old-truth.json");
    std::fs::write(&old, legacy).unwrap();
    let s_old = survey_json(dir, &old, "map2.json");
    assert_eq!(s_old["truth_errors"], s["truth_errors"]);
    assert!(s["truth_errors"]["map"]["mean_m"].as_f64().unwrap() > 0.0);

    // another command's result given as a map: the file, the field, the cause
    let survey_err = |truth: &Path| {
        run_err(
            footmark()
                .arg("survey")
                .arg(dir.join("forward.csv"))
                .arg("--layout")
                .arg(dir.join("layout.json"))
                .args(["--mc-samples", "0", "--out"])
                .arg(dir.join("map3.json"))
                .arg("--truth")
                .arg(truth),
        )
    };
    let tune = dir.join("tune.json");
    std::fs::write(&tune, text.replacen("footmark-map", "footmark-tune", 1)).unwrap();
    let e = survey_err(&tune);
    assert!(
        e.contains(&format!(
            "{}: `format`: \"footmark-tune\" is not a marker map (expected \"footmark-map\")",
            tune.display()
        )),
        "{e}"
    );
    let v2 = dir.join("v2.json");
    std::fs::write(&v2, text.replacen("\"version\": 1,", "\"version\": 2,", 1)).unwrap();
    let e = survey_err(&v2);
    assert!(
        e.contains(&format!(
            "{}: `version`: footmark-map version 2 is not supported (this program reads version 1)",
            v2.display()
        )),
        "{e}"
    );

    let p = run_json(
        footmark()
            .arg("points")
            .arg(dir.join("forward.gsi"))
            .arg("--json"),
    );
    assert_format(&p, "footmark-points");
    assert_eq!(p["file_format"], "GSI-16");
}

#[test]
fn info_detect_and_ins_on_a_real_trial_are_typed() {
    let d = tempfile::tempdir().unwrap();
    let t = trial();
    let info = run_json(footmark().arg("info").arg(&t).arg("--json"));
    assert_format(&info, "footmark-info");
    assert_eq!(info["samples"], 6490);
    let zv = d.path().join("zv.csv");
    let det = run_json(
        footmark()
            .arg("detect")
            .arg(&t)
            .args(["--gamma", "1e7", "--json", "--out"])
            .arg(&zv),
    );
    assert_format(&det, "footmark-detect");
    let ins = run_json(
        footmark()
            .arg("ins")
            .arg(&t)
            .arg("--zv")
            .arg(&zv)
            .arg("--json")
            .arg("--out")
            .arg(d.path().join("traj.csv")),
    );
    assert_format(&ins, "footmark-ins");
    assert_eq!(ins["mode"], "batch");
    assert_eq!(ins["zero_velocity"]["file"], zv.display().to_string());
    assert_eq!(
        ins["zero_velocity_fraction"], det["zero_velocity_fraction"],
        "the flags of detect, used by ins"
    );
}

#[test]
fn classify_and_live_ins_on_a_simulated_trial_are_typed() {
    let d = tempfile::tempdir().unwrap();
    simulate_hallway(d.path());
    let imu = d.path().join("trials/s1_run_walk_1.csv");
    let model = d.path().join("campaign/models/subject1.json");
    let c = run_json(
        footmark()
            .arg("classify")
            .arg(&model)
            .arg(&imu)
            .arg("--json"),
    );
    assert_format(&c, "footmark-classify");
    let windows = c["windows"].as_u64().unwrap();
    let counted: u64 = (c["counts"].as_object().unwrap().values())
        .map(|n| n.as_u64().unwrap())
        .sum();
    assert_eq!(counted, windows);
    let ins = run_json(
        footmark()
            .arg("ins")
            .arg(&imu)
            .args(["--stream", "--json", "--out"])
            .arg(d.path().join("live.csv")),
    );
    assert_format(&ins, "footmark-ins");
    assert_eq!(ins["mode"], "live");
    assert!(ins["lag"]["nominal_samples"].as_u64().is_some(), "{ins}");
}
