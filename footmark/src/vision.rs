//! The vision commands (`tags`, `detect-tags`, `camera-gt`) are built into the separate
//! `footmark-vision` program: they need OpenCV, whose ~250 shared libraries cost
//! 0.1-0.2 s of start-up on every call of a program linked with them (measured in
//! docs/benchmarks/ins.md). `footmark` forwards those commands, arguments unchanged, to
//! `footmark-vision` beside its own executable, or to the path in `FOOTMARK_VISION`.

use anyhow::{bail, Context};
use std::ffi::OsString;
use std::path::PathBuf;
use std::process::{Command, ExitCode};

/// Arguments of a forwarded command, passed on as they are (`--help` included).
#[derive(clap::Args, Debug)]
pub struct Forwarded {
    #[arg(trailing_var_arg = true, allow_hyphen_values = true, num_args = 0..)]
    args: Vec<OsString>,
}

/// The `footmark-vision` executable: `FOOTMARK_VISION`, else the file of that name in the
/// folder of the running `footmark`.
fn program() -> anyhow::Result<PathBuf> {
    if let Some(p) = std::env::var_os("FOOTMARK_VISION") {
        return Ok(PathBuf::from(p));
    }
    let me = std::env::current_exe().context("locating the footmark executable")?;
    Ok(me.with_file_name(format!("footmark-vision{}", std::env::consts::EXE_SUFFIX)))
}

/// Runs `footmark-vision COMMAND ARGS...` in place of this process (Unix `exec`; elsewhere
/// as a child whose exit status is passed on).
pub fn forward(command: &str, f: Forwarded) -> anyhow::Result<ExitCode> {
    let path = program()?;
    if !path.is_file() {
        bail!(
            "`footmark {command}` runs {}, which does not exist: build it with \
             `cargo build --release -p footmark` (feature `vision`, on by default; needs \
             libapriltag and libopencv) or set FOOTMARK_VISION to its path",
            path.display()
        );
    }
    let mut cmd = Command::new(&path);
    cmd.arg(command).args(&f.args);
    #[cfg(unix)]
    {
        use std::os::unix::process::CommandExt;
        let e = cmd.exec();
        Err(e).with_context(|| format!("running {}", path.display()))
    }
    #[cfg(not(unix))]
    {
        let status = cmd
            .status()
            .with_context(|| format!("running {}", path.display()))?;
        Ok(ExitCode::from(
            status.code().unwrap_or(1).clamp(0, 255) as u8
        ))
    }
}
