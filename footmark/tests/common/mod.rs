//! Shared by the CLI tests: the built program and the checks of a run's outcome.
#![allow(dead_code)] // each test crate uses its own part

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// The built `footmark`.
pub fn footmark() -> Command {
    Command::new(env!("CARGO_BIN_EXE_footmark"))
}

/// `footmark`, forwarding the vision commands to the built `footmark-vision`.
pub fn footmark_vision() -> Command {
    let mut c = footmark();
    c.env("FOOTMARK_VISION", env!("CARGO_BIN_EXE_footmark-vision"));
    c
}

/// The shared data folder (`FOOTMARK_SHARED`, default `../shared` beside the workspace);
/// fails, never skips, when it is missing.
pub fn shared() -> PathBuf {
    let d = PathBuf::from(std::env::var("FOOTMARK_SHARED").unwrap_or_else(|_| "../shared".into()));
    let d = if d.is_relative() {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(d)
    } else {
        d
    };
    assert!(
        d.join("data/pyshoe-vicon").is_dir(),
        "shared data missing at {} (set FOOTMARK_SHARED)",
        d.display()
    );
    d
}

/// `footmark simulate --scenario hallway` for one subject (seed 5) into `dir`: a campaign
/// with its manifest, trials, triggers and classifier models.
pub fn simulate_hallway(dir: &Path) {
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
            .arg(dir),
    );
}

/// The real walking trial most tests use.
pub fn trial() -> PathBuf {
    shared().join("data/pyshoe-vicon/2017-11-22-11-22-03.mat")
}

/// Runs `cmd`, asserts that it succeeded (showing its exit status and stderr otherwise)
/// and returns its output.
pub fn run_ok(cmd: &mut Command) -> Output {
    let out = cmd.output().expect("the program runs");
    assert!(
        out.status.success(),
        "exit {:?}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// [`run_ok`], then stdout as the one JSON object of `--json`.
pub fn run_json(cmd: &mut Command) -> Value {
    serde_json::from_slice(&run_ok(cmd).stdout).expect("one JSON object on stdout")
}

/// Runs `cmd`, asserts that it failed and returns its stderr.
pub fn run_err(cmd: &mut Command) -> String {
    let out = cmd.output().expect("the program runs");
    assert!(!out.status.success(), "{cmd:?} succeeded");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The text of a PDF as a reader extracts it (pdf-extract, a dev-dependency): the check
/// that the fonts were mapped, since svg2pdf drops unmapped text without an error.
pub fn pdf_text(name: &str, pdf: &[u8]) -> String {
    pdf_extract::extract_text_from_mem(pdf)
        .unwrap_or_else(|e| panic!("{name}: PDF text extraction failed: {e}"))
}
