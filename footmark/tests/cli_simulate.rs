//! `footmark simulate --scenario hallway` writes a campaign that `footmark bench` scores;
//! every scenario's index file is typed (`format`, `version`) and reads back to itself.

mod common;
use common::{footmark, run_err, run_json, run_ok};
use footmark_study::simulate::{read_index, SimIndex};
use std::path::Path;

#[test]
fn hallway_scenario_writes_a_campaign_that_bench_scores() {
    let d = tempfile::tempdir().unwrap();
    run_ok(
        footmark()
            .args([
                "simulate",
                "--scenario",
                "hallway",
                "--subjects",
                "1",
                "--seed",
                "5",
            ])
            .arg("--out")
            .arg(d.path())
            .arg("--json"),
    );
    let path = d.path().join("hallway.json");
    let read = read_index(&path).unwrap();
    // The default sensor's index also writes back to the same bytes.
    let again = d.path().join("again.json");
    read.write(&again).unwrap();
    assert_eq!(
        std::fs::read(&again).unwrap(),
        std::fs::read(&path).unwrap()
    );
    let SimIndex::Hallway(index) = read else {
        panic!("hallway.json is not a hallway index")
    };
    let manifest = std::path::PathBuf::from(index.campaign.as_deref().unwrap());
    assert!(manifest.is_file(), "{}", manifest.display());
    // 1 subject x 3 kinds x 3 trials.
    assert_eq!(index.trials.len(), 9);
    assert!(index.trials.iter().all(|t| t.triggers.is_some()));
    let v = run_json(
        footmark()
            .arg("bench")
            .arg(&manifest)
            .arg("--out")
            .arg(d.path().join("bench"))
            .arg("--json"),
    );
    assert_eq!(v["format"], "footmark-bench");
    assert_eq!(v["version"], 1);
    assert_eq!(
        std::path::PathBuf::from(v["results"].as_str().unwrap()),
        d.path().join("bench").join("results.json")
    );
    assert_eq!(v["failed"], serde_json::json!([]));
    assert_eq!(
        v["table2"]["variants"],
        serde_json::json!(["gamma_walk", "gamma_run", "gamma_adapt"])
    );
    for kind in ["walking", "running", "run_walk"] {
        for col in 0..3 {
            let e = v["table2"][kind]["errors_m"][col].as_f64().unwrap();
            assert!(e.is_finite() && e > 0.0, "{kind} column {col}: {e}");
        }
    }
}

#[test]
fn bench_on_a_missing_manifest_names_it_once() {
    let d = tempfile::tempdir().unwrap();
    let missing = d.path().join("nope.toml");
    let err = run_err(
        footmark()
            .arg("bench")
            .arg(&missing)
            .arg("--out")
            .arg(d.path().join("b")),
    );
    assert!(err.contains("nope.toml: cannot read"), "{err}");
    assert_eq!(err.matches("os error 2").count(), 1, "{err}");
    assert!(!d.path().join("b").exists());
}

/// Simulates `scenario` (1 subject, seed 3, noise-free: no campaign) into `out`; returns
/// the index file's path.
fn simulate(scenario: &str, out: &Path) -> std::path::PathBuf {
    let v = run_json(
        footmark()
            .args(["simulate", "--scenario", scenario, "--subjects", "1"])
            .args(["--seed", "3", "--ideal", "--json", "--out"])
            .arg(out),
    );
    std::path::PathBuf::from(v["index"].as_str().unwrap())
}

#[test]
fn every_index_names_its_format_and_version_and_round_trips() {
    let d = tempfile::tempdir().unwrap();
    for (scenario, format) in [
        ("hallway", "footmark-sim-hallway"),
        ("mocap", "footmark-sim-mocap"),
        ("classifier", "footmark-sim-classifier"),
        ("survey", "footmark-sim-survey"),
    ] {
        let path = simulate(scenario, &d.path().join(scenario));
        let text = std::fs::read_to_string(&path).unwrap();
        let raw: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(raw["format"], format, "{}", path.display());
        assert_eq!(raw["version"], 1, "{}", path.display());
        assert_eq!(raw["scenario"], scenario, "{}", path.display());
        let index = read_index(&path).unwrap();
        assert_eq!(index.scenario(), scenario);
        // Written again, the struct gives the same bytes, and reads back equal.
        let again = d.path().join(format!("{scenario}-again.json"));
        index.write(&again).unwrap();
        assert_eq!(std::fs::read_to_string(&again).unwrap(), text, "{scenario}");
        assert_eq!(read_index(&again).unwrap(), index, "{scenario}");
    }
}

#[test]
fn circle_index_entries_carry_labels_and_their_files_exist() {
    let d = tempfile::tempdir().unwrap();
    let path = simulate("classifier", d.path());
    let SimIndex::Circle(index) = read_index(&path).unwrap() else {
        panic!("classifier.json is not a circle index")
    };
    assert_eq!(index.sensor, footmark_sim::SensorModel::ideal(125.0));
    assert_eq!(index.mocap, Some(footmark_sim::MocapModel::default()));
    // One subject, the six motion types.
    assert_eq!(index.trials.len(), 6);
    for t in &index.trials {
        assert!(t.label.is_some() && t.segments.is_none(), "{}", t.name);
        for f in [&t.imu_csv, &t.imu_mat, &t.motion_file, &t.truth_file] {
            assert!(d.path().join(f).is_file(), "{f}");
        }
    }
}

#[test]
fn an_index_of_another_format_is_refused_naming_the_file() {
    let d = tempfile::tempdir().unwrap();
    let path = d.path().join("hallway.json");
    std::fs::write(&path, r#"{"format": "footmark-map", "version": 1}"#).unwrap();
    let e = format!("{:#}", read_index(&path).unwrap_err());
    assert!(e.starts_with(&path.display().to_string()), "{e}");
    assert!(e.contains("`format`: footmark-map is not"), "{e}");
    assert_eq!(e.matches("hallway.json").count(), 1, "{e}");
}
