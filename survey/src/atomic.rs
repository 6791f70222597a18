//! Atomic file output: the suite's shared writer (`footmark_core::atomic`: temporary file in the
//! same folder, then rename; removed on failure and on SIGINT/SIGTERM/SIGHUP; ordinary
//! file mode, umask respected).

use crate::error::{Result, SurveyError};
use std::io::Write;
use std::path::Path;

/// Writes `path` atomically: `fill` writes into a temporary file beside `path`, which is
/// then synced and renamed over `path`. On any error the temporary file is removed and
/// `path` is untouched.
pub fn write_atomic<F>(path: &Path, fill: F) -> Result<()>
where
    F: FnOnce(&mut dyn Write) -> std::io::Result<()>,
{
    footmark_core::atomic::write_atomic(path, fill).map_err(|source| SurveyError::Io {
        path: path.to_path_buf(),
        source,
    })
}
