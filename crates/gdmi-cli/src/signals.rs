//! Ctrl-C and SIGTERM: the first asks the run to stop at its next plant call (it then
//! reports what it finished, ends its workers and removes its temporary files); a
//! second ends the process at once.

extern "C" fn on_signal(_: libc::c_int) {
    if gdmi_core::status::interrupted() {
        // SAFETY: _exit is async-signal-safe.
        unsafe { libc::_exit(130) };
    }
    gdmi_core::status::interrupt();
}

/// Installs the handler for SIGINT and SIGTERM.
pub fn install() {
    let handler: extern "C" fn(libc::c_int) = on_signal;
    for sig in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: the handler only touches an atomic, or calls _exit.
        unsafe {
            libc::signal(sig, handler as libc::sighandler_t);
        }
    }
}
