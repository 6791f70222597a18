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
        err_text(format_args!("footmark: warning: {}\n", printable(&msg)));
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
    out_text(format_args!("{text}\n"))
}

/// Writes text on stdout as [`print_json`] does: a closed stdout ends the process as
/// killed by SIGPIPE (see `main`), any other failure (a full disk: `> /dev/full`) is an
/// error naming stdout, never a panic. Used through `outln!`.
pub fn out_text(args: std::fmt::Arguments<'_>) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    match out.write_fmt(args).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        // SIGPIPE handled (by the atomic writer's cleanup): end as killed by it all the same
        #[cfg(unix)]
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
            footmark_core::atomic::terminate_by(libc::SIGPIPE)
        }
        Err(e) => Err(anyhow::Error::new(e).context("writing to stdout")),
    }
}

/// Writes text on stderr (logs, warnings, the final error). A failing stderr (closed,
/// full) has nowhere to be reported: the text is dropped, the run goes on, never a
/// panic. Used through `errln!`.
pub fn err_text(args: std::fmt::Arguments<'_>) {
    let mut err = std::io::stderr().lock();
    let _ = err.write_fmt(args).and_then(|()| err.flush());
}

/// `s` with control characters (NUL, CR, tab, escape sequences a file's bytes may hold)
/// shown escaped (`\0`, `\r`, `\u{1b}`; line ends kept), so that a message quoting a file's text stays one
/// readable line and cannot drive the terminal.
pub fn printable(s: &str) -> std::borrow::Cow<'_, str> {
    let bad = |c: char| c.is_control() && c != '\n';
    if !s.chars().any(bad) {
        return std::borrow::Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len() + 8);
    for c in s.chars() {
        match c {
            '\0' => out.push_str("\\0"),
            c if bad(c) => out.extend(c.escape_default()),
            c => out.push(c),
        }
    }
    std::borrow::Cow::Owned(out)
}

/// `println!` that returns an error instead of panicking (see [`out_text`]): `outln!(...)?`.
macro_rules! outln {
    () => { $crate::json_out::out_text(format_args!("\n")) };
    ($($arg:tt)*) => {
        $crate::json_out::out_text(format_args!("{}\n", format_args!($($arg)*)))
    };
}

/// `eprintln!` that never panics (see [`err_text`]).
macro_rules! errln {
    ($($arg:tt)*) => {
        $crate::json_out::err_text(format_args!("{}\n", format_args!($($arg)*)))
    };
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
