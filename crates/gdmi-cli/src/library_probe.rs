//! An FMU's library tried in another process before gdmi's own process loads it
//! (`gdmi worker --probe-library LIB`): loading a library runs its initialisers, and a
//! vendor's that crash, abort, exit or hang would otherwise end gdmi there, before any
//! plant call could be counted as failed.

use std::io::Read;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// What the child prints once the library is loaded.
pub const LOADED: &str = "gdmi: the library loaded";

/// How long a library may take to load.
pub const LOAD_LIMIT: Duration = Duration::from_secs(60);

/// Loads `library` in a child gdmi; `Err` says how that went wrong.
pub fn run(library: &Path) -> Result<(), String> {
    let exe = std::env::current_exe().map_err(|e| format!("cannot find gdmi itself: {e}"))?;
    let mut child = Command::new(exe)
        .args(["worker", "--probe-library"])
        .arg(library)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("cannot start a process to load it in: {e}"))?;
    let deadline = Instant::now() + LOAD_LIMIT;
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) if gdmi_core::status::interrupted() => {
                let _ = child.kill();
                let _ = child.wait();
                return Err("interrupted while the library was tried".into());
            }
            Ok(None) if Instant::now() < deadline => std::thread::sleep(Duration::from_millis(1)),
            Ok(None) | Err(_) => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(format!(
                    "loading the library did not end within {} s (its initialisers hang); it was not loaded into gdmi",
                    LOAD_LIMIT.as_secs()
                ));
            }
        }
    };
    // What the child printed (the library's own words, and ours when it loaded).
    let mut said = String::new();
    let pipes: [Option<Box<dyn Read>>; 2] = [
        child.stdout.take().map(|p| Box::new(p) as _),
        child.stderr.take().map(|p| Box::new(p) as _),
    ];
    for pipe in pipes.into_iter().flatten() {
        let mut text = String::new();
        let _ = pipe.take(64 << 10).read_to_string(&mut text);
        said.push_str(&text);
    }
    if status.success() && said.lines().any(|l| l == LOADED) {
        return Ok(());
    }
    let tail: Vec<&str> = said.lines().rev().take(5).collect();
    let tail: Vec<&str> = tail.into_iter().rev().collect();
    let how = {
        use std::os::unix::process::ExitStatusExt;
        match (status.signal(), status.code()) {
            (Some(sig), _) => format!("was killed by signal {sig} ({})", signal_name(sig)),
            (None, Some(0)) => "exited with status 0 before it finished loading".to_string(),
            (None, Some(code)) => format!("exited with status {code}"),
            _ => "ended".to_string(),
        }
    };
    Err(format!(
        "loading the library {how} in a process of its own, so it was not loaded into gdmi{}",
        if tail.is_empty() {
            String::new()
        } else {
            format!("; it said: {}", tail.join(" / "))
        }
    ))
}

fn signal_name(sig: i32) -> &'static str {
    match sig {
        libc::SIGSEGV => "SIGSEGV",
        libc::SIGABRT => "SIGABRT",
        libc::SIGBUS => "SIGBUS",
        libc::SIGILL => "SIGILL",
        libc::SIGFPE => "SIGFPE",
        libc::SIGKILL => "SIGKILL",
        _ => "a signal",
    }
}
