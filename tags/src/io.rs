//! Small output helpers: atomic writes through the suite's shared writer
//! (`footmark_core::atomic`: temporary file in the target folder, then rename; removed on
//! failure and on SIGINT/SIGTERM/SIGHUP; ordinary file mode, umask respected).

use crate::error::{Result, TagsError};
use std::path::Path;

/// Write `bytes` to `path` atomically: readers see the old file or the whole new one.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    footmark_core::atomic::write_bytes_atomic(path, bytes).map_err(|cause| TagsError::Write {
        path: path.to_path_buf(),
        cause,
    })
}
