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
//! when the process receives any catchable signal whose default action ends it (SIGHUP,
//! SIGINT, SIGQUIT, SIGPIPE, SIGALRM, SIGTERM, SIGUSR1, SIGUSR2, SIGVTALRM, SIGPROF,
//! SIGXCPU, SIGXFSZ) while the file is being written: the first atomic write installs
//! handlers for those signals; on a signal they remove every live temporary file, then let
//! the signal take its default action, so the exit status is the conventional one, e.g.
//! 130 for SIGINT in a shell. A signal whose disposition is "ignore" when the handlers are
//! installed (SIGHUP under `nohup`) is left ignored. An existing target
//! file survives any of these. A temporary file left by a process killed with SIGKILL is
//! never opened, renamed or mistaken for output: new names are created with `O_EXCL` and
//! include the writer's process id and a counter.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::{Mutex, Once};

/// Temporary files being written now, removed by the signal handler.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());
static HANDLERS: Once = Once::new();

/// The signals whose default action ends the process and that a process can catch:
/// on each, live temporary files are removed before the process ends as killed by it.
#[cfg(unix)]
pub const CLEANUP_SIGNALS: [i32; 12] = [
    libc::SIGHUP,
    libc::SIGINT,
    libc::SIGQUIT,
    libc::SIGPIPE,
    libc::SIGALRM,
    libc::SIGTERM,
    libc::SIGUSR1,
    libc::SIGUSR2,
    libc::SIGVTALRM,
    libc::SIGPROF,
    libc::SIGXCPU,
    libc::SIGXFSZ,
];

/// True when `sig`'s disposition is "ignore" (inherited from the parent, e.g. SIGHUP
/// under `nohup`, or set by the program).
#[cfg(unix)]
fn ignored(sig: i32) -> bool {
    // SAFETY: a query (null new action) into a zeroed sigaction we own.
    unsafe {
        let mut old: libc::sigaction = std::mem::zeroed();
        libc::sigaction(sig, std::ptr::null(), &mut old) == 0 && old.sa_sigaction == libc::SIG_IGN
    }
}

/// Installs (once per process) the handlers that remove live temporary files on every
/// signal of [`CLEANUP_SIGNALS`] whose disposition is not "ignore": an ignored signal
/// (SIGHUP under `nohup`, any signal a parent set to SIG_IGN) stays ignored, and the
/// run goes on. On a handled signal the temporaries are removed and the signal takes its
/// default action, so the process ends as killed by it. Called by [`write_atomic`]; a
/// program may call it earlier.
pub fn install_cleanup_handlers() {
    HANDLERS.call_once(|| {
        #[cfg(unix)]
        {
            let wanted: Vec<i32> = CLEANUP_SIGNALS
                .into_iter()
                .filter(|&s| !ignored(s))
                .collect();
            if let Ok(mut signals) = signal_hook::iterator::Signals::new(&wanted) {
                let spawned = std::thread::Builder::new()
                    .name("footmark-tmp-cleanup".into())
                    .spawn(move || {
                        if let Some(sig) = signals.forever().next() {
                            terminate_by(sig);
                        }
                    });
                drop(spawned);
            }
        }
    });
}

/// Removes every live temporary file, then ends the process as killed by `sig` (its
/// default action; exit status 128 + `sig` if that returns). For a program that sees a
/// signal's effect itself, e.g. a write into a closed pipe failing with EPIPE while
/// SIGPIPE is handled.
#[cfg(unix)]
pub fn terminate_by(sig: i32) -> ! {
    remove_live();
    let _ = signal_hook::low_level::emulate_default_handler(sig);
    std::process::exit(128 + sig);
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

/// Where [`write_atomic`] puts its output.
enum Target {
    /// A regular file (or none yet): temporary file, then rename over this path.
    File(PathBuf),
    /// A FIFO, character or block device: written through as a stream.
    Stream(PathBuf),
}

/// Follows `path` through symbolic links (a dangling link: to the file it names, to be
/// created) and tells a regular file from a FIFO or device.
fn resolve(path: &Path) -> std::io::Result<Target> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        let meta = match std::fs::symlink_metadata(&p) {
            Ok(m) => m,
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Target::File(p)),
            Err(e) => return Err(e),
        };
        let ft = meta.file_type();
        if ft.is_symlink() {
            let link = std::fs::read_link(&p)?;
            p = match p.parent() {
                Some(dir) if link.is_relative() => dir.join(link),
                _ => link,
            };
            continue;
        }
        #[cfg(unix)]
        {
            use std::os::unix::fs::FileTypeExt;
            if ft.is_fifo() || ft.is_char_device() || ft.is_block_device() {
                return Ok(Target::Stream(p));
            }
        }
        return Ok(Target::File(p));
    }
    Err(std::io::Error::new(
        std::io::ErrorKind::InvalidInput,
        format!("{}: too many levels of symbolic links", path.display()),
    ))
}

/// Writes `path` atomically: `fill` writes into a temporary file in the same folder,
/// which is synced and renamed over `path` only when everything succeeded. On failure,
/// panic or a terminating signal the temporary file is removed and any existing `path`
/// is left untouched. The new file has the ordinary mode (0666 less the umask).
///
/// What `path` is decides what is replaced:
/// - a symbolic link is followed (through every level) and its target is written
///   atomically, in the target's folder; the link itself stays a link;
/// - a FIFO or a device (`/dev/null`, `/dev/stdout`, a named pipe) is opened and written
///   through as a stream (nothing to make atomic, and the node is never replaced by a
///   regular file); a failure part way leaves what was already written;
/// - otherwise (a regular file, or nothing yet) the file is replaced as above.
pub fn write_atomic<F>(path: &Path, fill: F) -> std::io::Result<()>
where
    F: FnOnce(&mut dyn Write) -> std::io::Result<()>,
{
    install_cleanup_handlers();
    let path = match resolve(path)? {
        Target::File(p) => p,
        Target::Stream(p) => {
            let f = std::fs::OpenOptions::new().write(true).open(p)?;
            let mut w = BufWriter::with_capacity(1 << 16, f);
            fill(&mut w)?;
            return w.flush();
        }
    };
    let path = path.as_path();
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

    #[cfg(unix)]
    #[test]
    fn a_symlink_is_followed_and_its_target_replaced() {
        let d = tempfile::tempdir().unwrap();
        let sub = d.path().join("sub");
        std::fs::create_dir(&sub).unwrap();
        let target = sub.join("real.txt");
        std::fs::write(&target, "old").unwrap();
        let link = d.path().join("link.txt");
        std::os::unix::fs::symlink("sub/real.txt", &link).unwrap();
        write_bytes_atomic(&link, b"new").unwrap();
        assert!(std::fs::symlink_metadata(&link)
            .unwrap()
            .file_type()
            .is_symlink());
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
        assert_eq!(std::fs::read_dir(&sub).unwrap().count(), 1, "litter");
        // a dangling link: its target is created
        std::fs::remove_file(&target).unwrap();
        write_bytes_atomic(&link, b"created").unwrap();
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "created");
    }

    #[cfg(unix)]
    #[test]
    fn a_device_is_written_through_not_replaced() {
        use std::os::unix::fs::FileTypeExt;
        // /dev/null: writing succeeds, the node stays a character device
        write_bytes_atomic(Path::new("/dev/null"), b"x").unwrap();
        let ft = std::fs::metadata("/dev/null").unwrap().file_type();
        assert!(ft.is_char_device());
        // /dev/full: the write fails with ENOSPC (as a full disk), the node stays
        let e = write_bytes_atomic(Path::new("/dev/full"), &[0u8; 1 << 17]).unwrap_err();
        assert_eq!(e.raw_os_error(), Some(libc::ENOSPC), "{e}");
        assert!(std::fs::metadata("/dev/full")
            .unwrap()
            .file_type()
            .is_char_device());
    }
}
