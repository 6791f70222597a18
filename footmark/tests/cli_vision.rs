//! `footmark tags|detect-tags|camera-gt` run the OpenCV-linked `footmark-vision` program:
//! arguments, output and exit status pass through; a missing program is a clear error.

use std::process::Command;

fn footmark() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_footmark"));
    c.env("FOOTMARK_VISION", env!("CARGO_BIN_EXE_footmark-vision"));
    c
}

#[test]
fn tags_run_through_footmark_vision() {
    let d = tempfile::tempdir().unwrap();
    let out = footmark()
        .args(["tags", "--ids", "3", "--size", "0.1", "--json", "--out"])
        .arg(d.path())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert!(v.is_object(), "{v}");
    for f in ["tag36h11-3.svg", "tag36h11-3.pdf"] {
        assert!(d.path().join(f).metadata().unwrap().len() > 1000, "{f}");
    }
    // help is the vision program's, reached through footmark
    let help = footmark().args(["detect-tags", "--help"]).output().unwrap();
    assert!(help.status.success());
    assert!(String::from_utf8_lossy(&help.stdout).contains("Usage: footmark-vision detect-tags"));
}

#[test]
fn vision_errors_pass_through_and_a_missing_program_is_named() {
    let out = footmark()
        .args(["detect-tags", "/nonexistent/photo.png"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("/nonexistent/photo.png"), "{err}");

    let out = footmark()
        .env("FOOTMARK_VISION", "/nonexistent/footmark-vision")
        .args(["tags", "--out", "x"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("/nonexistent/footmark-vision") && err.contains("FOOTMARK_VISION"),
        "{err}"
    );
}
