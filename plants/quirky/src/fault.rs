//! Faults on request, for the tests of isolation: `GDMI_QUIRKY_FAULT=MODE` (`segfault`,
//! `abort`, `exit0`, `hang`) strikes in the first `fmi2DoStep` of the rollouts it is
//! armed for: the one numbered `GDMI_QUIRKY_FAULT_ON`, or every one from
//! `GDMI_QUIRKY_FAULT_FROM` (default 1). A rollout is an initialisation; they are
//! numbered in the process, or over every process that shares the file
//! `GDMI_QUIRKY_FAULT_COUNT` (one byte appended per rollout), so that "the 30th rollout
//! of the run" survives the process that hosts the FMU being replaced.

use std::io::{Seek, Write};

/// How a rollout ends.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fault {
    Segfault,
    Abort,
    Exit0,
    Hang,
}

impl Fault {
    fn parse(s: &str) -> Option<Fault> {
        Some(match s {
            "segfault" => Fault::Segfault,
            "abort" => Fault::Abort,
            "exit0" => Fault::Exit0,
            "hang" => Fault::Hang,
            _ => return None,
        })
    }

    /// Does it, in fmi2DoStep.
    pub fn strike(self) {
        self.strike_in("fmi2DoStep");
    }

    /// Does it, saying where.
    pub fn strike_in(self, place: &str) {
        eprintln!("quirky: {self:?} in {place}, as asked");
        match self {
            // SAFETY: none — a real segmentation fault is the point.
            Fault::Segfault => unsafe { std::ptr::write_volatile(std::ptr::null_mut::<u8>(), 1) },
            Fault::Abort => std::process::abort(),
            Fault::Exit0 => std::process::exit(0),
            Fault::Hang => loop {
                std::thread::sleep(std::time::Duration::from_secs(3600));
            },
        }
    }
}

/// `GDMI_QUIRKY_FAULT_ON_LOAD=MODE`: the fault strikes while the library loads (from its
/// constructor, before any FMI call), as a vendor library's static initialisers may.
pub fn on_load() {
    if let Some(f) = std::env::var("GDMI_QUIRKY_FAULT_ON_LOAD")
        .ok()
        .and_then(|m| Fault::parse(&m))
    {
        f.strike_in("the library's constructor");
    }
}

/// The fault of the rollout that starts now, if the environment arms one.
pub fn armed() -> Option<Fault> {
    let fault = Fault::parse(&std::env::var("GDMI_QUIRKY_FAULT").ok()?)?;
    let number = |var: &str| std::env::var(var).ok().and_then(|v| v.parse::<u64>().ok());
    let n = rollout_number();
    let hit = match (
        number("GDMI_QUIRKY_FAULT_ON"),
        number("GDMI_QUIRKY_FAULT_FROM"),
    ) {
        (Some(on), _) => n == on,
        (None, from) => n >= from.unwrap_or(1),
    };
    hit.then_some(fault)
}

/// This rollout's number, from 1.
fn rollout_number() -> u64 {
    static IN_PROCESS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);
    let shared = std::env::var_os("GDMI_QUIRKY_FAULT_COUNT").and_then(|path| {
        let mut f = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .ok()?;
        f.write_all(b".").ok()?;
        f.stream_position().ok()
    });
    shared.unwrap_or_else(|| IN_PROCESS.fetch_add(1, std::sync::atomic::Ordering::SeqCst) + 1)
}
