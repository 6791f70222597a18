//! A progress bar on stderr, hidden when stderr is not a terminal.

/// A bar of `n` steps, drawn only on a terminal.
pub(crate) fn bar(n: usize) -> indicatif::ProgressBar {
    use std::io::IsTerminal;
    if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(n as u64)
    } else {
        indicatif::ProgressBar::hidden()
    }
}
