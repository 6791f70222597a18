//! `footmark tags|detect-tags|camera-gt` run the OpenCV-linked `footmark-vision` program:
//! arguments, output and exit status pass through; a missing program is a clear error.

mod common;
use common::{run_err, run_json, run_ok};
use std::process::Command;

/// The built `footmark`, forwarding to the built `footmark-vision`.
fn footmark() -> Command {
    let mut c = common::footmark();
    c.env("FOOTMARK_VISION", env!("CARGO_BIN_EXE_footmark-vision"));
    c
}

#[test]
fn tags_run_through_footmark_vision() {
    let d = tempfile::tempdir().unwrap();
    let v = run_json(
        footmark()
            .args(["tags", "--ids", "3", "--size", "0.1", "--json", "--out"])
            .arg(d.path()),
    );
    assert!(v.is_object(), "{v}");
    for f in ["tag36h11-3.svg", "tag36h11-3.pdf"] {
        assert!(d.path().join(f).metadata().unwrap().len() > 1000, "{f}");
    }
    // help is the vision program's, reached through footmark
    let help = run_ok(footmark().args(["detect-tags", "--help"]));
    assert!(String::from_utf8_lossy(&help.stdout).contains("Usage: footmark-vision detect-tags"));
}

#[test]
fn vision_errors_pass_through_and_a_missing_program_is_named() {
    let err = run_err(footmark().args(["detect-tags", "/nonexistent/photo.png"]));
    assert!(err.contains("/nonexistent/photo.png"), "{err}");

    let err = run_err(
        footmark()
            .env("FOOTMARK_VISION", "/nonexistent/footmark-vision")
            .args(["tags", "--out", "x"]),
    );
    assert!(
        err.contains("/nonexistent/footmark-vision") && err.contains("FOOTMARK_VISION"),
        "{err}"
    );
}
