//! Shared by the CLI tests: the built program and the checks of a run's outcome.
#![allow(dead_code)] // each test crate uses its own part

use serde_json::Value;
use std::process::{Command, Output};

/// The built `footmark`.
pub fn footmark() -> Command {
    Command::new(env!("CARGO_BIN_EXE_footmark"))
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
