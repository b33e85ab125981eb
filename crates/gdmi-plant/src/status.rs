//! What the whole process knows of its runs, for its exit code: whether it was asked to
//! stop (Ctrl-C, SIGTERM) — read before every plant call, so that a run ends at its next
//! call and still reports what it finished — and how many plant calls failed.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

static INTERRUPTED: AtomicBool = AtomicBool::new(false);
static FAILED_CALLS: AtomicUsize = AtomicUsize::new(0);
static FAILED_DRAWS: AtomicUsize = AtomicUsize::new(0);

/// Asks every run of this process to stop at its next plant call. Async-signal-safe.
pub fn interrupt() {
    INTERRUPTED.store(true, Ordering::SeqCst);
}

/// Whether the process was asked to stop.
pub fn interrupted() -> bool {
    INTERRUPTED.load(Ordering::Relaxed)
}

/// Notes a counted plant call that failed (an error status, a crash, a hang, NaN).
pub fn note_failed_call() {
    FAILED_CALLS.fetch_add(1, Ordering::Relaxed);
}

/// Counted plant calls that failed in this process so far.
pub fn failed_calls() -> usize {
    FAILED_CALLS.load(Ordering::Relaxed)
}

/// Notes a draw of a random goal on which the plant failed (it is drawn again; such
/// calls serve no method and are not counted as its calls).
pub fn note_failed_draw() {
    FAILED_DRAWS.fetch_add(1, Ordering::Relaxed);
}

/// Draws of random goals on which the plant failed, so far.
pub fn failed_draws() -> usize {
    FAILED_DRAWS.load(Ordering::Relaxed)
}
