//! The `--json` contract, shared by `footmark` and `footmark-vision`, and the warnings a
//! run collects (printed on stderr at once, and added to its JSON object).

use std::io::Write;
use std::sync::Mutex;

static WARNINGS: Mutex<Vec<String>> = Mutex::new(Vec::new());

/// Prints `msg` on stderr as a warning and keeps it for the `--json` object's "warnings",
/// once: a file read twice in a run (vicon-eval's tuning, then scoring) warns once.
#[allow(dead_code)] // footmark-vision has no IMU input
pub fn warn(msg: String) {
    let mut w = WARNINGS.lock().unwrap_or_else(|e| e.into_inner());
    if !w.contains(&msg) {
        eprintln!("footmark: warning: {msg}");
        w.push(msg);
    }
}

/// Prints one JSON object on stdout (logs and progress go to stderr), with the run's
/// warnings under "warnings" when there are any. A closed stdout ends the process as
/// killed by SIGPIPE (see `main`); other write failures are errors.
pub fn print_json(value: &serde_json::Value) -> anyhow::Result<()> {
    let warnings = WARNINGS.lock().unwrap_or_else(|e| e.into_inner()).clone();
    let text = match value {
        serde_json::Value::Object(m) if !warnings.is_empty() => {
            let mut m = m.clone();
            m.insert("warnings".into(), serde_json::json!(warnings));
            serde_json::to_string_pretty(&serde_json::Value::Object(m))?
        }
        _ => serde_json::to_string_pretty(value)?,
    };
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{text}").and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e.into()),
        _ => Ok(()),
    }
}

/// Restores the default action of SIGPIPE (Rust ignores it), so that a closed stdout or
/// stderr (`footmark info FILE | head -1`) ends the program quietly with the conventional
/// status (killed by SIGPIPE, 141 in a shell) instead of a "Broken pipe" panic.
pub fn default_sigpipe() {
    #[cfg(unix)]
    // SAFETY: setting a signal disposition to SIG_DFL at start-up, before other threads.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}
