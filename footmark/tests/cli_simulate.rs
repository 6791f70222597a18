//! `footmark simulate --scenario hallway` writes a campaign that `footmark bench` scores.

mod common;
use common::{footmark, run_err, run_json, run_ok};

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
    let index: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.path().join("hallway.json")).unwrap()).unwrap();
    let manifest = std::path::PathBuf::from(index["campaign"].as_str().unwrap());
    assert!(manifest.is_file(), "{}", manifest.display());
    // 1 subject x 3 kinds x 3 trials.
    assert_eq!(index["trials"].as_array().unwrap().len(), 9);
    let v = run_json(
        footmark()
            .arg("bench")
            .arg(&manifest)
            .arg("--out")
            .arg(d.path().join("bench"))
            .arg("--json"),
    );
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
