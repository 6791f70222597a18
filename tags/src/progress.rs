//! Progress bars for long runs: on stderr, hidden when stderr is not a terminal
//! (`footmark_core::progress`).

use indicatif::ProgressBar;

/// A bar over `len` items (a spinner when `len` is unknown) labelled `what`, drawn on
/// stderr only when stderr is a terminal.
pub fn bar(len: Option<usize>, what: &str) -> ProgressBar {
    let pb = footmark_core::progress::with_template(
        footmark_core::progress::bar(len),
        "{msg} [{bar:40}] {pos}/{len} ({eta})",
    );
    pb.set_message(what.to_string());
    pb
}
