//! The FMU's own log messages, caught per thread.
//!
//! The `fmi` crate hands what an FMU logs to the `log` facade (FMI 2.0 under the module
//! path `logger`, FMI 3.0 under `fmu`) and its errors carry no text. We install a sink
//! once that keeps those records in a buffer of the calling thread: an FMU logs during
//! the call that fails, on the thread that made it, so each worker reads its own.

use std::cell::RefCell;
use std::collections::VecDeque;
use std::sync::Once;

/// At most this many messages are kept per thread between two drains: the latest, since
/// the message that explains a failure comes last.
const KEEP: usize = 64;

thread_local! {
    static CAUGHT: RefCell<VecDeque<String>> = const { RefCell::new(VecDeque::new()) };
}

struct Sink;

impl log::Log for Sink {
    fn enabled(&self, _metadata: &log::Metadata) -> bool {
        true
    }

    fn log(&self, record: &log::Record) {
        if !matches!(record.module_path(), Some("fmu" | "logger")) {
            return;
        }
        let line = format!(
            "[{}] {}: {}",
            record.level().as_str().to_lowercase(),
            record.target(),
            record.args()
        );
        CAUGHT.with(|c| {
            let mut c = c.borrow_mut();
            if c.len() == KEEP {
                c.pop_front();
            }
            c.push_back(line);
        });
    }

    fn flush(&self) {}
}

/// Installs the sink (once per process). When another logger was installed first the
/// FMU's messages go there instead, and our errors carry only their status.
pub fn install() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        if log::set_logger(&Sink).is_ok() {
            log::set_max_level(log::LevelFilter::Trace);
        }
    });
}

/// The messages this thread caught since the last drain, emptied.
pub fn drain() -> Vec<String> {
    CAUGHT.with(|c| c.borrow_mut().drain(..).collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use log::Log as _;

    fn fmu_record(message: &str) {
        Sink.log(
            &log::Record::builder()
                .args(format_args!("{message}"))
                .level(log::Level::Error)
                .module_path(Some("fmu"))
                .target("logStatusError")
                .build(),
        );
    }

    #[test]
    fn the_latest_messages_of_this_thread_are_kept() {
        drain();
        for i in 0..(KEEP + 10) {
            fmu_record(&format!("m{i}"));
        }
        Sink.log(
            &log::Record::builder()
                .args(format_args!("not the FMU's"))
                .module_path(Some("fmi::fmi2"))
                .build(),
        );
        let got = drain();
        assert_eq!(got.len(), KEEP);
        assert_eq!(
            got[KEEP - 1],
            format!("[error] logStatusError: m{}", KEEP + 9)
        );
        assert!(drain().is_empty());
        std::thread::spawn(|| fmu_record("elsewhere"))
            .join()
            .unwrap();
        assert!(drain().is_empty(), "another thread's messages stay there");
    }
}
