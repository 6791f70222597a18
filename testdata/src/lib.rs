//! Location of the shared real data (`../shared` beside the workspace), for tests,
//! benchmarks and examples. `FOOTMARK_SHARED` overrides it.

use std::path::PathBuf;

/// The shared folder: `$FOOTMARK_SHARED`, else `../shared` next to the workspace root.
pub fn shared_dir() -> PathBuf {
    match std::env::var_os("FOOTMARK_SHARED") {
        Some(p) => PathBuf::from(p),
        None => PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared"),
    }
}

/// `shared/data/pyshoe-vicon`, checked to exist (a missing folder is an error, never a skip).
pub fn pyshoe_vicon_dir() -> Result<PathBuf, String> {
    let d = shared_dir().join("data/pyshoe-vicon");
    if d.is_dir() {
        Ok(d)
    } else {
        Err(format!(
            "shared data not found at {} (set FOOTMARK_SHARED to the shared folder)",
            d.display()
        ))
    }
}

/// The 44 real trial files of `pyshoe-vicon`, sorted by name.
pub fn pyshoe_vicon_trials() -> Result<Vec<PathBuf>, String> {
    let d = pyshoe_vicon_dir()?;
    let mut v: Vec<PathBuf> = std::fs::read_dir(&d)
        .map_err(|e| format!("{}: {e}", d.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "mat"))
        .collect();
    v.sort();
    Ok(v)
}
