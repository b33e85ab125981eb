//! A run asked to stop (Ctrl-C, SIGTERM): one flag for the whole process, set by the
//! command line's signal handler and read before every plant call, so that a run ends
//! at its next call and still reports what it finished.

use std::sync::atomic::{AtomicBool, Ordering};

static INTERRUPTED: AtomicBool = AtomicBool::new(false);

/// Asks every run of this process to stop at its next plant call.
pub fn interrupt() {
    INTERRUPTED.store(true, Ordering::SeqCst);
}

/// Whether the process was asked to stop.
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::Relaxed)
}
