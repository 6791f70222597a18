//! Atomic output files shared by footmark's crates (`footmark-ins`, `footmark-survey`,
//! `footmark-tags`).
//!
//! [`write_atomic`] writes into a hidden temporary file beside the target
//! (`.<name>.<pid>.<n>.tmp`), syncs it and renames it over the target only when everything
//! succeeded: readers see the old file or the whole new one, never a part. The temporary
//! file is created with the ordinary mode of new files (0666 less the process umask, so
//! 0644 under the usual umask 022), like any file the user creates.
//!
//! Cleanup: a temporary file is removed when writing fails, when the writer panics, and
//! when the process receives SIGINT, SIGTERM or SIGHUP while the file is being written
//! (the first atomic write installs handlers for those three signals; on a signal they
//! remove every live temporary file, then let the signal take its default action, so the
//! exit status is the conventional one, e.g. 130 for SIGINT in a shell). An existing target
//! file survives any of these. A temporary file left by a process killed with SIGKILL is
//! never opened, renamed or mistaken for output: new names are created with `O_EXCL` and
//! include the writer's process id and a counter.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, Once};

/// Temporary files being written now, removed by the signal handler.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
static HANDLERS: Once = Once::new();

/// Installs (once per process) the SIGINT/SIGTERM/SIGHUP handlers that remove live
/// temporary files. Called by [`write_atomic`]; a program may call it earlier.
pub fn install_cleanup_handlers() {
    HANDLERS.call_once(|| {
        #[cfg(unix)]
        {
            use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
            if let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])
            {
                let spawned = std::thread::Builder::new()
                    .name("footmark-tmp-cleanup".into())
                    .spawn(move || {
                        if let Some(sig) = signals.forever().next() {
                            remove_live();
                            // Default action: the process ends as killed by `sig`.
                            let _ = signal_hook::low_level::emulate_default_handler(sig);
                            std::process::exit(128 + sig);
                        }
                    });
                drop(spawned);
            }
        }
    });
}

fn remove_live() {
    let live = LIVE.lock().unwrap_or_else(|e| e.into_inner());
    for p in live.iter() {
        let _ = std::fs::remove_file(p);
    }
}

/// A registered temporary file: unregistered (and removed unless persisted) on drop.
struct Live {
    path: PathBuf,
    persisted: bool,
}

impl Live {
    /// Creates a new temporary file beside `target` (never an existing one).
    fn create(target: &Path) -> std::io::Result<(Self, std::fs::File)> {
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = target.file_name().ok_or_else(|| {
            std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!("{}: not a file name", target.display()),
            )
        })?;
        let pid = std::process::id();
        let mut n = 0u32;
        loop {
            let path = dir.join(format!(".{}.{pid}.{n}.tmp", name.to_string_lossy()));
            // Registered before it exists, so a signal between create and push cannot
            // leave it behind (removing a missing file is harmless).
            LIVE.lock()
                .unwrap_or_else(|e| e.into_inner())
                .push(path.clone());
            let live = Live {
                path,
                persisted: false,
            };
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&live.path)
            {
                Ok(f) => return Ok((live, f)),
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && n < 1000 => {
                    // Not ours (another writer, or a stale file): leave it, try the next.
                    let mut l = live;
                    l.persisted = true; // do not remove someone else's file
                    drop(l);
                    n += 1;
                }
                Err(e) => {
                    let mut l = live;
                    l.persisted = true;
                    return Err(e);
                }
            }
        }
    }
}

impl Drop for Live {
    fn drop(&mut self) {
        let mut live = LIVE.lock().unwrap_or_else(|e| e.into_inner());
        if !self.persisted {
            let _ = std::fs::remove_file(&self.path);
        }
        if let Some(i) = live.iter().rposition(|p| p == &self.path) {
            live.swap_remove(i);
        }
    }
}

/// Writes `path` atomically: `fill` writes into a temporary file in the same folder,
/// which is synced and renamed over `path` only when everything succeeded. On failure,
/// panic or SIGINT/SIGTERM/SIGHUP the temporary file is removed and any existing `path`
/// is left untouched. The new file has the ordinary mode (0666 less the umask).
pub fn write_atomic<F>(path: &Path, fill: F) -> std::io::Result<()>
where
    F: FnOnce(&mut dyn Write) -> std::io::Result<()>,
{
    install_cleanup_handlers();
    let (mut live, f) = Live::create(path)?;
    let mut w = BufWriter::with_capacity(1 << 16, f);
    fill(&mut w)?;
    let f = w.into_inner().map_err(|e| e.into_error())?;
    f.sync_all()?;
    drop(f);
    // Rename under the lock: the signal handler either runs before (and removes the
    // temporary file, leaving the old target) or after (nothing left to remove).
    let lock = LIVE.lock().unwrap_or_else(|e| e.into_inner());
    let renamed = std::fs::rename(&live.path, path);
    drop(lock);
    if renamed.is_ok() {
        live.persisted = true;
    }
    renamed
}

/// Writes `bytes` to `path` atomically (see [`write_atomic`]).
pub fn write_bytes_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_atomic(path, |w| w.write_all(bytes))
}

/// True for the name of a temporary file of [`write_atomic`] (`.<name>.<pid>.<n>.tmp`),
/// so that folder scanners can skip them.
pub fn is_temporary_name(name: &str) -> bool {
    name.starts_with('.') && name.ends_with(".tmp")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failure_leaves_old_file_and_no_litter() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("x.txt");
        std::fs::write(&p, "old").unwrap();
        let r = write_atomic(&p, |w| {
            w.write_all(b"half")?;
            Err(std::io::Error::other("boom"))
        });
        assert!(r.is_err());
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "old");
        assert_eq!(std::fs::read_dir(d.path()).unwrap().count(), 1);
        write_atomic(&p, |w| w.write_all(b"new")).unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "new");
        assert_eq!(std::fs::read_dir(d.path()).unwrap().count(), 1);
    }

    #[test]
    fn panic_in_fill_removes_temporary() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("y.txt");
        let r = std::panic::catch_unwind(|| {
            let _ = write_atomic(&p, |w| {
                w.write_all(b"x")?;
                panic!("writer failed");
            });
        });
        assert!(r.is_err());
        assert_eq!(std::fs::read_dir(d.path()).unwrap().count(), 0);
    }

    #[test]
    fn stale_temporary_is_left_alone_and_not_output() {
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("z.txt");
        let stale = d
            .path()
            .join(format!(".z.txt.{}.0.tmp", std::process::id()));
        std::fs::write(&stale, "stale half").unwrap();
        write_bytes_atomic(&p, b"fresh").unwrap();
        assert_eq!(std::fs::read_to_string(&p).unwrap(), "fresh");
        assert_eq!(std::fs::read_to_string(&stale).unwrap(), "stale half");
        assert!(is_temporary_name(".z.txt.1.0.tmp"));
        assert!(!is_temporary_name("z.txt"));
    }

    #[cfg(unix)]
    #[test]
    fn ordinary_permissions() {
        use std::os::unix::fs::PermissionsExt;
        let d = tempfile::tempdir().unwrap();
        let p = d.path().join("m.txt");
        write_bytes_atomic(&p, b"x").unwrap();
        let mode = std::fs::metadata(&p).unwrap().permissions().mode() & 0o777;
        // 0666 less the umask: group/other readable under the usual umask 022 or 002.
        assert_eq!(mode & 0o600, 0o600);
        assert_ne!(mode, 0o600, "tempfile's private 0600 leaked into an output");
    }
}
