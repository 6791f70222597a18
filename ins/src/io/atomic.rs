//! Atomic output: the suite's shared writer (`footmark-fsutil`), which removes its
//! temporary file on failure, panic, SIGINT, SIGTERM and SIGHUP and writes files with the
//! ordinary mode (0666 less the umask).

pub use footmark_fsutil::write_atomic;
