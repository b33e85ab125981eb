//! gdmi-temp: the temporary files and folders gdmi makes, and the sweep of those that a
//! killed run left behind.
//!
//! Each is named for the process that owns it — folders `gdmi-<what>-<pid>-<random>` in
//! the temporary folder ([`Dir`]), files `.<name>.<pid>.tmp` beside the output they
//! become ([`TempFile`]) — and held under an advisory lock (`flock`) for as long as its
//! owner has it open; the lock goes with the process, however it ends. A sweep
//! ([`sweep`], and [`TempFile::beside`] beside its target) removes only what is stale:
//! no process of its owner's id exists *and* no one holds its lock. The lock keeps a
//! live run's files safe from a gdmi in another PID namespace that shares the folder
//! (where a live owner can look dead); the process id keeps them safe where a file
//! system does not keep locks. Nothing of another naming is ever touched.

use std::fs::File;
use std::io::{self, Write};
use std::os::fd::AsRawFd;
use std::path::{Path, PathBuf};

/// What every folder of [`Dir`] is named from.
const PREFIX: &str = "gdmi-";

/// An exclusive advisory lock on an open file or folder, held while this value lives.
#[derive(Debug)]
pub struct Lock(File);

impl Lock {
    /// Locks the open `file` at once, or `None` when another holds its lock.
    fn try_on(file: File) -> io::Result<Option<Lock>> {
        // SAFETY: flock on a descriptor this function owns.
        if unsafe { libc::flock(file.as_raw_fd(), libc::LOCK_EX | libc::LOCK_NB) } == 0 {
            return Ok(Some(Lock(file)));
        }
        let e = io::Error::last_os_error();
        if e.raw_os_error() == Some(libc::EWOULDBLOCK) {
            Ok(None)
        } else {
            Err(e)
        }
    }

    /// Locks the file or folder at `path` at once, or `None` when another holds it.
    fn try_path(path: &Path) -> io::Result<Option<Lock>> {
        Lock::try_on(File::open(path)?)
    }
}

/// A temporary folder of this process, `gdmi-<what>-<pid>-<random>`, locked while it
/// lives and removed when it is dropped.
#[derive(Debug)]
pub struct Dir {
    // Declared before the lock: the folder is removed before the lock is let go.
    dir: tempfile::TempDir,
    lock: Lock,
}

impl Dir {
    /// A new folder in the temporary folder (`$TMPDIR`, else `/tmp`). `what` says what
    /// it holds, in lowercase letters (`fmu`, `worker`).
    pub fn new(what: &str) -> io::Result<Dir> {
        Dir::new_in(&std::env::temp_dir(), what)
    }

    /// A new folder in `parent`.
    pub fn new_in(parent: &Path, what: &str) -> io::Result<Dir> {
        debug_assert!(!what.is_empty() && what.bytes().all(|b| b.is_ascii_lowercase()));
        let dir = tempfile::Builder::new()
            .prefix(&format!("{PREFIX}{what}-{}-", std::process::id()))
            .tempdir_in(parent)?;
        let lock = Lock::try_path(dir.path())?
            .ok_or_else(|| io::Error::other("a new temporary folder is locked by another"))?;
        Ok(Dir { dir, lock })
    }

    pub fn path(&self) -> &Path {
        self.dir.path()
    }

    /// The folder as `tempfile` holds it, and its lock: for a library that takes a
    /// `TempDir` (the `fmi` crate). Keep the lock until the folder is gone.
    pub fn into_parts(self) -> (tempfile::TempDir, Lock) {
        (self.dir, self.lock)
    }
}

/// Whether a process of id `pid` exists (a zombie does; one we may not signal does).
/// Our own id, and ids no process can have, count as alive: nothing of theirs is swept.
pub fn alive(pid: u32) -> bool {
    if pid == std::process::id() {
        return true;
    }
    let Ok(p) = libc::pid_t::try_from(pid) else {
        return true;
    };
    if p <= 0 {
        return true;
    }
    // SAFETY: signal 0 sends nothing; it only checks that the process exists.
    let r = unsafe { libc::kill(p, 0) };
    r == 0 || io::Error::last_os_error().raw_os_error() != Some(libc::ESRCH)
}

/// The lock of `path` when its owner `pid` is gone: no such process, and no one holds
/// the lock. Held while the file or folder is removed.
fn stale(path: &Path, pid: u32) -> Option<Lock> {
    if alive(pid) {
        return None;
    }
    Lock::try_path(path).ok().flatten()
}

/// The owner's process id in the name of one of [`Dir`]'s folders.
fn dir_owner(name: &str) -> Option<u32> {
    let rest = name.strip_prefix(PREFIX)?;
    let mut parts = rest.rsplitn(3, '-');
    let random = parts.next()?;
    let pid = parts.next()?;
    let what = parts.next()?;
    let letters = |s: &str, f: fn(&u8) -> bool| !s.is_empty() && s.bytes().all(|b| f(&b));
    if letters(what, u8::is_ascii_lowercase)
        && letters(random, u8::is_ascii_alphanumeric)
        && letters(pid, u8::is_ascii_digit)
    {
        pid.parse().ok()
    } else {
        None
    }
}

/// Removes from `folder` the folders of [`Dir`]'s naming whose owner is gone (see the
/// crate's documentation); returns how many. A link is never followed, a folder of
/// another naming never touched, and an error only leaves the folder where it is.
pub fn sweep(folder: &Path) -> usize {
    let Ok(entries) = std::fs::read_dir(folder) else {
        return 0;
    };
    let mut removed = 0;
    for entry in entries.flatten() {
        let Some(pid) = entry.file_name().to_str().and_then(dir_owner) else {
            continue;
        };
        if !entry.file_type().is_ok_and(|t| t.is_dir()) {
            continue;
        }
        let path = entry.path();
        if let Some(_lock) = stale(&path, pid) {
            if std::fs::remove_dir_all(&path).is_ok() {
                removed += 1;
            }
        }
    }
    removed
}

/// A file being written beside its target, `.<name>.<pid>.tmp`, locked while it is
/// open; it becomes the target with [`TempFile::persist`], and is removed if dropped
/// before.
#[derive(Debug)]
pub struct TempFile {
    path: PathBuf,
    file: Option<File>,
}

/// The folder and the file name of `target`.
fn split(target: &Path) -> io::Result<(&Path, &std::ffi::OsStr)> {
    let name = target.file_name().ok_or_else(|| {
        io::Error::new(
            io::ErrorKind::InvalidInput,
            format!("{}: not a file name", target.display()),
        )
    })?;
    let dir = match target.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    Ok((dir, name))
}

impl TempFile {
    /// A new temporary file beside `target`, after the stale ones of other processes
    /// for the same target are swept ([`sweep_beside`]).
    pub fn beside(target: &Path) -> io::Result<TempFile> {
        sweep_beside(target);
        let (dir, name) = split(target)?;
        let path = dir.join(format!(
            ".{}.{}.tmp",
            name.to_string_lossy(),
            std::process::id()
        ));
        let file = match Lock::try_on(File::create(&path)?) {
            Ok(Some(Lock(file))) => file,
            Ok(None) => {
                let _ = std::fs::remove_file(&path);
                return Err(io::Error::other(format!(
                    "{}: locked by another process",
                    path.display()
                )));
            }
            Err(e) => {
                let _ = std::fs::remove_file(&path);
                return Err(e);
            }
        };
        Ok(TempFile {
            path,
            file: Some(file),
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }

    pub fn write_all(&mut self, bytes: &[u8]) -> io::Result<()> {
        match &mut self.file {
            Some(f) => f.write_all(bytes),
            None => Err(io::Error::other("the temporary file is closed")),
        }
    }

    /// Flushes the file to disk and renames it to `target`.
    pub fn persist(mut self, target: &Path) -> io::Result<()> {
        let file = self.file.take();
        if let Some(f) = &file {
            f.sync_all()?;
        }
        std::fs::rename(&self.path, target)?;
        // Renamed: there is nothing left to remove.
        self.path = PathBuf::new();
        drop(file);
        Ok(())
    }
}

impl Drop for TempFile {
    fn drop(&mut self) {
        if !self.path.as_os_str().is_empty() {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

/// Removes the files `.<name>.<pid>.tmp` beside `target` that another process's
/// [`TempFile`] left, once that process is gone and no one holds the file's lock;
/// returns how many.
pub fn sweep_beside(target: &Path) -> usize {
    let Ok((dir, name)) = split(target) else {
        return 0;
    };
    let Some(name) = name.to_str() else {
        return 0;
    };
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    let mut removed = 0;
    for entry in entries.flatten() {
        let file_name = entry.file_name();
        let Some(pid) = file_name
            .to_str()
            .and_then(|n| n.strip_prefix('.'))
            .and_then(|n| n.strip_prefix(name))
            .and_then(|n| n.strip_prefix('.'))
            .and_then(|n| n.strip_suffix(".tmp"))
            .filter(|pid| !pid.is_empty() && pid.bytes().all(|b| b.is_ascii_digit()))
            .and_then(|pid| pid.parse::<u32>().ok())
        else {
            continue;
        };
        if !entry.file_type().is_ok_and(|t| t.is_file()) {
            continue;
        }
        let path = entry.path();
        if let Some(_lock) = stale(&path, pid) {
            if std::fs::remove_file(&path).is_ok() {
                removed += 1;
            }
        }
    }
    removed
}

#[cfg(test)]
mod tests;
