//! Files the commands write: always atomically (a temporary file beside the target,
//! then a rename), so an interrupted run never leaves half a file behind, and a killed
//! one's temporary file is swept by the next write of the same target.

use anyhow::Context;
use std::io::Write;
use std::path::Path;

/// Writes `contents` to `path` atomically. A special file (a FIFO, a device such as
/// `/dev/null`) is written in place: a rename would replace it with a regular file.
pub fn write_atomic(path: &Path, contents: &[u8]) -> anyhow::Result<()> {
    if std::fs::metadata(path).is_ok_and(|m| !m.is_file()) {
        return std::fs::OpenOptions::new()
            .write(true)
            .open(path)
            .and_then(|mut f| f.write_all(contents))
            .with_context(|| format!("cannot write {}", path.display()));
    }
    // `.NAME.PID.tmp`, locked while it is written; the stale ones of runs that were
    // killed before their rename are swept first (gdmi-temp).
    let result = (|| -> std::io::Result<()> {
        let mut tmp = gdmi_temp::TempFile::beside(path)?;
        tmp.write_all(contents)?;
        tmp.persist(path)
    })();
    result.with_context(|| format!("cannot write {}", path.display()))
}

/// gdmi's standard output once [`guard_stdout`] has moved file descriptor 1 aside.
static STDOUT: std::sync::OnceLock<std::sync::Mutex<std::fs::File>> = std::sync::OnceLock::new();
/// The first error writing to standard output (other than a closed pipe).
static STDOUT_FAILURE: std::sync::Mutex<Option<String>> = std::sync::Mutex::new(None);

/// Keeps what FMUs print out of gdmi's output. An FMU's library writes to the process's
/// standard output (`printf`, "Instantiating a system with 6 unknowns."), which would
/// land inside the CSV or JSON gdmi writes there. So gdmi keeps a private copy of file
/// descriptor 1 for its own output and points descriptor 1 at standard error, where
/// whatever else the process prints now goes.
pub fn guard_stdout() {
    #[cfg(unix)]
    {
        use std::os::fd::FromRawFd;
        // SAFETY: plain descriptor calls on descriptors this process owns; the copy is
        // owned by the `File` from then on.
        unsafe {
            let fd = libc::fcntl(1, libc::F_DUPFD_CLOEXEC, 3);
            if fd < 0 {
                return;
            }
            if libc::dup2(2, 1) < 0 {
                libc::close(fd);
                return;
            }
            let _ = STDOUT.set(std::sync::Mutex::new(std::fs::File::from_raw_fd(fd)));
        }
    }
}

fn write_stdout(text: &str) -> std::io::Result<()> {
    match STDOUT.get() {
        Some(f) => {
            let mut f = f.lock().unwrap_or_else(|p| p.into_inner());
            f.write_all(text.as_bytes())
        }
        None => {
            let mut out = std::io::stdout().lock();
            out.write_all(text.as_bytes()).and_then(|()| out.flush())
        }
    }
}

/// What `println!` does in this crate: writes to gdmi's standard output; a closed pipe
/// is not an error, any other failure is kept for [`stdout_failure`].
pub fn print_stdout(text: &str) {
    if let Err(e) = write_stdout(text) {
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            let mut f = STDOUT_FAILURE.lock().unwrap_or_else(|p| p.into_inner());
            f.get_or_insert_with(|| e.to_string());
        }
    }
}

/// The first failure to write to standard output, if any.
pub fn stdout_failure() -> Option<String> {
    STDOUT_FAILURE
        .lock()
        .unwrap_or_else(|p| p.into_inner())
        .clone()
}

/// `x` with `decimals` decimals for a text table; a number that is not one (the median
/// of no goals) as `—`, never `NaN`.
pub fn fixed(x: f64, decimals: usize) -> String {
    if x.is_finite() {
        format!("{x:.decimals$}")
    } else {
        "—".to_string()
    }
}

/// Writes `text` to standard output; a closed pipe (`gdmi ... | head`) is not an error.
pub fn emit(text: &str) -> anyhow::Result<()> {
    match write_stdout(text) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            let mut f = STDOUT_FAILURE.lock().unwrap_or_else(|p| p.into_inner());
            f.get_or_insert_with(|| e.to_string());
            Err(anyhow::Error::new(e).context("cannot write to standard output"))
        }
        _ => Ok(()),
    }
}

/// A CSV field, quoted when it needs to be.
pub fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// A number as CSV and JSON write it: shortest round-trip form, empty for NaN.
pub fn csv_number(x: f64) -> String {
    if x.is_nan() {
        String::new()
    } else {
        format!("{x}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn atomic_write_replaces_the_file_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.csv");
        write_atomic(&path, b"one").unwrap();
        write_atomic(&path, b"two").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "two");
        let names: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(names.len(), 1);
    }

    #[test]
    fn writing_into_a_missing_folder_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let err = write_atomic(&dir.path().join("no/such/out.csv"), b"x").unwrap_err();
        assert!(format!("{err:#}").contains("cannot write"));
    }

    #[test]
    fn fields_are_quoted_only_when_needed() {
        assert_eq!(csv_field("q1"), "q1");
        assert_eq!(csv_field("a,b"), "\"a,b\"");
        assert_eq!(csv_field("say \"hi\""), "\"say \"\"hi\"\"\"");
        assert_eq!(csv_number(f64::NAN), "");
        assert_eq!(csv_number(0.5), "0.5");
    }
}
