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

/// Why a library could not be tried, or how loading it went wrong in the child.
#[derive(Debug)]
pub enum ProbeError {
    /// gdmi's own executable, which the child runs, cannot be found.
    NoExecutable(std::io::Error),
    /// The child cannot be started.
    NoProcess(std::io::Error),
    /// gdmi was interrupted while the child loaded the library.
    Interrupted,
    /// Loading did not end within [`LOAD_LIMIT`].
    Hung,
    /// The child ended (`how`) without loading the library; `said` is the end of what it
    /// printed.
    Failed { how: String, said: Vec<String> },
}

impl std::fmt::Display for ProbeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ProbeError::NoExecutable(e) => write!(f, "cannot find gdmi itself: {e}"),
            ProbeError::NoProcess(e) => write!(f, "cannot start a process to load it in: {e}"),
            ProbeError::Interrupted => write!(f, "interrupted while the library was tried"),
            ProbeError::Hung => write!(
                f,
                "loading the library did not end within {} s (its initialisers hang); it was not loaded into gdmi",
                LOAD_LIMIT.as_secs()
            ),
            ProbeError::Failed { how, said } => {
                write!(
                    f,
                    "loading the library {how} in a process of its own, so it was not loaded into gdmi"
                )?;
                if !said.is_empty() {
                    write!(f, "; it said: {}", said.join(" / "))?;
                }
                Ok(())
            }
        }
    }
}

impl std::error::Error for ProbeError {}

/// Loads `library` in a child gdmi; `Err` says how that went wrong.
pub fn run(library: &Path) -> Result<(), ProbeError> {
    let exe = std::env::current_exe().map_err(ProbeError::NoExecutable)?;
    let mut child = Command::new(exe)
        .args(["worker", "--probe-library"])
        .arg(library)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(ProbeError::NoProcess)?;
    let deadline = Instant::now() + LOAD_LIMIT;
    let status = loop {
        match child.try_wait() {
            Ok(Some(status)) => break status,
            Ok(None) if gdmi_core::status::interrupted() => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(ProbeError::Interrupted);
            }
            Ok(None) if Instant::now() < deadline => std::thread::sleep(Duration::from_millis(1)),
            Ok(None) | Err(_) => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(ProbeError::Hung);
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
    let said = tail.into_iter().rev().map(str::to_string).collect();
    let how = {
        use std::os::unix::process::ExitStatusExt;
        match (status.signal(), status.code()) {
            (Some(sig), _) => format!("was killed by signal {sig} ({})", signal_name(sig)),
            (None, Some(0)) => "exited with status 0 before it finished loading".to_string(),
            (None, Some(code)) => format!("exited with status {code}"),
            _ => "ended".to_string(),
        }
    };
    Err(ProbeError::Failed { how, said })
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
