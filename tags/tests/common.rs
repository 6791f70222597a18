//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::PathBuf;

/// The shared data folder: $FOOTMARK_SHARED, else ../shared beside the workspace.
/// Panics (the test fails) when it is missing.
pub fn shared_dir() -> PathBuf {
    let dir = std::env::var_os("FOOTMARK_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared"));
    assert!(
        dir.join("data/apriltag-photos").is_dir(),
        "shared data not found at {} (set FOOTMARK_SHARED)",
        dir.display()
    );
    dir
}
