//! `footmark simulate --scenario hallway` writes a campaign that `footmark bench` scores.

use std::process::Command;

fn footmark() -> Command {
    Command::new(env!("CARGO_BIN_EXE_footmark"))
}

#[test]
fn hallway_scenario_writes_a_campaign_that_bench_scores() {
    let d = tempfile::tempdir().unwrap();
    let out = footmark()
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
        .arg("--json")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let index: serde_json::Value =
        serde_json::from_slice(&std::fs::read(d.path().join("hallway.json")).unwrap()).unwrap();
    let manifest = std::path::PathBuf::from(index["campaign"].as_str().unwrap());
    assert!(manifest.is_file(), "{}", manifest.display());
    // 1 subject x 3 kinds x 3 trials.
    assert_eq!(index["trials"].as_array().unwrap().len(), 9);
    let bench = footmark()
        .arg("bench")
        .arg(&manifest)
        .arg("--out")
        .arg(d.path().join("bench"))
        .arg("--json")
        .output()
        .unwrap();
    assert!(
        bench.status.success(),
        "{}",
        String::from_utf8_lossy(&bench.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&bench.stdout).unwrap();
    for kind in ["walking", "running", "run_walk"] {
        for col in ["gamma_walk", "gamma_run", "gamma_adapt"] {
            let e = v["table2"][kind][col].as_f64().unwrap();
            assert!(e.is_finite() && e > 0.0, "{kind} {col}: {e}");
        }
    }
}

#[test]
fn bench_on_a_missing_manifest_names_it_once() {
    let d = tempfile::tempdir().unwrap();
    let missing = d.path().join("nope.toml");
    let out = footmark()
        .arg("bench")
        .arg(&missing)
        .arg("--out")
        .arg(d.path().join("b"))
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("nope.toml: cannot read"), "{err}");
    assert_eq!(err.matches("os error 2").count(), 1, "{err}");
    assert!(!d.path().join("b").exists());
}
