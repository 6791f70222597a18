//! Issue #15, typed choices through the binary: unknown preset and detector names are
//! errors listing the valid ones (never a silent default), SHOE's noise figures are
//! refused for another detector, and a window in seconds is the window in samples at the
//! recording's rate.

mod common;
use common::{footmark, run_err, run_json, run_ok, trial};

#[test]
fn unknown_choices_are_errors_listing_the_valid_ones() {
    let t = trial();
    let out = std::env::temp_dir().join("footmark-cli-choices-unused.csv");
    for (flag, value, valid) in [
        (
            "--ekf",
            "tuned",
            "[possible values: footmark, paper, pyshoe]",
        ),
        (
            "--detector",
            "foo",
            "[possible values: shoe, ared, amvd, mbgtd]",
        ),
        ("--mode", "windows", "[possible values: sliding, block]"),
    ] {
        let err = run_err(
            footmark()
                .arg("ins")
                .arg(&t)
                .args([flag, value, "--gamma", "1e7"])
                .arg("--out")
                .arg(&out),
        );
        assert!(err.contains(&format!("invalid value '{value}'")), "{err}");
        assert!(err.contains(valid), "{flag}: {err}");
    }
    let err = run_err(footmark().args(["tune", "--preset", "footmark"]).arg(&t));
    assert!(err.contains("[possible values: paper, pyshoe]"), "{err}");
    // names stay case-insensitive, as before
    let d = tempfile::tempdir().unwrap();
    let zv = d.path().join("zv.csv");
    run_ok(
        footmark()
            .arg("detect")
            .arg(&t)
            .args(["--detector", "SHOE", "--gamma", "1e7", "--out"])
            .arg(&zv),
    );
}

#[test]
fn shoe_noise_figures_are_refused_for_another_detector() {
    let t = trial();
    let d = tempfile::tempdir().unwrap();
    let zv = d.path().join("zv.csv");
    let err = run_err(
        footmark()
            .arg("detect")
            .arg(&t)
            .args([
                "--detector",
                "ared",
                "--sigma-a",
                "0.01",
                "--gamma",
                "0.1",
                "--out",
            ])
            .arg(&zv),
    );
    assert!(
        err.contains("detector options: sigma_a is a parameter of the shoe detector, not of ared"),
        "{err}"
    );
    // ARED's JSON carries ARED's parameters only
    let v = run_json(
        footmark()
            .arg("detect")
            .arg(&t)
            .args(["--detector", "ared", "--gamma", "0.1", "--json", "--out"])
            .arg(&zv),
    );
    assert_eq!(
        v["detector"],
        serde_json::json!({"kind": "ared", "window": 5, "mode": "sliding"})
    );
}

#[test]
fn a_window_in_seconds_is_the_window_in_samples_at_the_rate() {
    let t = trial(); // 200 Hz
    let d = tempfile::tempdir().unwrap();
    let (by_n, by_s) = (d.path().join("n.csv"), d.path().join("s.csv"));
    run_ok(
        footmark()
            .arg("detect")
            .arg(&t)
            .args(["--window", "10", "--gamma", "1e7", "--out"])
            .arg(&by_n),
    );
    let v = run_json(
        footmark()
            .arg("detect")
            .arg(&t)
            .args(["--window-s", "0.05", "--gamma", "1e7", "--json", "--out"])
            .arg(&by_s),
    );
    assert_eq!(
        v["detector"]["window"],
        serde_json::json!({"seconds": 0.05})
    );
    assert_eq!(std::fs::read(&by_n).unwrap(), std::fs::read(&by_s).unwrap());
    let err = run_err(
        footmark()
            .arg("detect")
            .arg(&t)
            .args([
                "--window",
                "10",
                "--window-s",
                "0.05",
                "--gamma",
                "1e7",
                "--out",
            ])
            .arg(&by_s),
    );
    assert!(err.contains("cannot be used with"), "{err}");
}
