//! Writing a run's results file: opened new (its header written) or resumed (checked to
//! be this run's, a cut-off last line cut), locked, then appended to line by line.

use super::file::{Header, Line, ShardFile};
use super::stored::Item;
use anyhow::{bail, Context};
use gdmi_diagnosis::threshold::DetectionLimits;
use std::collections::BTreeMap;
use std::fs::{File, OpenOptions};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// Where a run appends its lines, one write and a flush per line, from any thread.
pub struct Writer {
    file: Mutex<File>,
    path: PathBuf,
}

impl Writer {
    pub fn line(&self, line: &Line) -> anyhow::Result<()> {
        let mut text = serde_json::to_string(line)?;
        text.push('\n');
        let mut f = self.file.lock().unwrap_or_else(|e| e.into_inner());
        f.write_all(text.as_bytes())
            .and_then(|()| f.flush())
            .with_context(|| format!("cannot write {}", self.path.display()))
    }

    pub fn end(&self, wall_seconds: BTreeMap<String, f64>) -> anyhow::Result<()> {
        self.line(&Line::End { wall_seconds })?;
        let f = self.file.lock().unwrap_or_else(|e| e.into_inner());
        f.sync_all()
            .with_context(|| format!("cannot write {}", self.path.display()))
    }
}

/// A run's results file, opened: new (its header written), or resumed (what it holds).
pub struct Opened {
    pub writer: Writer,
    /// The items done before, by key and index (empty for a new file).
    pub done: BTreeMap<(String, usize), Item>,
    /// The detection limits the file holds.
    pub limits: Option<DetectionLimits>,
}

/// Opens `path` for a run with `header`: a new file, or with `resume` an existing one
/// whose header must be this run's (another spec, seed, method, shard or version is
/// refused, naming what differs); a last line cut short is cut off. Without `resume` an
/// existing file is refused: nothing in it is lost.
pub fn open(path: &Path, header: &Header, resume: bool) -> anyhow::Result<Opened> {
    let exists = path.exists();
    if exists && !resume {
        bail!(
            "{} exists: give --resume to go on with it, or another --results file",
            path.display()
        );
    }
    let file = if exists {
        OpenOptions::new().append(true).open(path)
    } else {
        OpenOptions::new().append(true).create_new(true).open(path)
    }
    .with_context(|| format!("cannot write {}", path.display()))?;
    // Held before the file is read: no other gdmi reads, cuts or writes it meanwhile.
    lock(&file, path)?;
    let (mut done, mut limits) = (BTreeMap::new(), None);
    // A file a killed gdmi created but had not written its header to is begun anew.
    let begun = exists && file.metadata().is_ok_and(|m| m.len() > 0);
    if begun {
        let old = ShardFile::read(path)?;
        let d = old.header.differences(header, true);
        if !d.is_empty() {
            bail!(
                "{}: cannot resume another run's results: {}",
                path.display(),
                d.join("; ")
            );
        }
        done = old.items;
        limits = old.limits;
        file.set_len(old.whole)
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    let writer = Writer {
        file: Mutex::new(file),
        path: path.to_path_buf(),
    };
    if !begun {
        writer.line(&Line::Header(header.clone()))?;
    }
    Ok(Opened {
        writer,
        done,
        limits,
    })
}

/// Holds `file` for this process alone (an advisory lock, released when it closes): a
/// second gdmi given the same results file — two shards named alike, a task requeued
/// while the first still runs — is refused instead of interleaving its lines.
fn lock(file: &File, path: &Path) -> anyhow::Result<()> {
    use std::os::fd::AsRawFd;
    // SAFETY: flock on a descriptor this function's caller owns.
    if unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) } != 0 {
        let e = std::io::Error::last_os_error();
        if e.kind() == std::io::ErrorKind::WouldBlock {
            bail!(
                "{}: another gdmi is writing this results file",
                path.display()
            );
        }
        // A file system without locks: go on, as without the check.
    }
    Ok(())
}
