//! The `--json` contract, shared by `footmark` and `footmark-vision`.

use std::io::Write;

/// Prints one JSON object on stdout (logs and progress go to stderr). A closed stdout
/// (`footmark ... --json | head`) is not an error; other write failures are.
pub fn print_json(value: &serde_json::Value) -> anyhow::Result<()> {
    let text = serde_json::to_string_pretty(value)?;
    let mut out = std::io::stdout().lock();
    match writeln!(out, "{text}").and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(e.into()),
        _ => Ok(()),
    }
}
