//! The one progress helper: bars on stderr, drawn only when stderr is a terminal (quiet in
//! pipes, files and CI), so stdout stays the result alone.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;

/// A bar over `len` items (a spinner when `len` is `None`) on stderr, hidden when stderr
/// is not a terminal.
pub fn bar(len: Option<usize>) -> ProgressBar {
    let pb = match len {
        Some(n) => ProgressBar::new(n as u64),
        None => ProgressBar::new_spinner(),
    };
    pb.set_draw_target(if std::io::stderr().is_terminal() {
        ProgressDrawTarget::stderr()
    } else {
        ProgressDrawTarget::hidden()
    });
    pb
}

/// [`bar`] when `show`, else a hidden bar.
pub fn bar_if(show: bool, len: Option<usize>) -> ProgressBar {
    if show {
        bar(len)
    } else {
        ProgressBar::hidden()
    }
}

/// Gives `pb` an indicatif `template` (bar characters `=> `); an invalid template keeps
/// the default style.
pub fn with_template(pb: ProgressBar, template: &str) -> ProgressBar {
    if let Ok(style) = ProgressStyle::with_template(template) {
        pb.set_style(style.progress_chars("=> "));
    }
    pb
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Tests run with stderr captured or piped: the bar is hidden, and a hidden or
    /// disabled bar still counts.
    #[test]
    fn bars_count_and_stay_quiet_off_a_terminal() {
        let pb = with_template(bar(Some(3)), "{msg} [{bar:40}] {pos}/{len}");
        pb.inc(2);
        assert_eq!(pb.position(), 2);
        assert_eq!(pb.length(), Some(3));
        if !std::io::stderr().is_terminal() {
            assert!(pb.is_hidden());
        }
        let off = bar_if(false, Some(5));
        assert!(off.is_hidden());
        assert_eq!(bar(None).length(), None);
    }
}
