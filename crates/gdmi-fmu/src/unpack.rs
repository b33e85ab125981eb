//! An FMU's archive unpacked into a temporary folder of gdmi's naming (`gdmi-fmu-PID-*`,
//! see gdmi-temp), within limits: a hostile archive (a zip bomb, a flood of entries, an
//! entry that points outside the folder or is a link) is refused by name before it
//! fills a disk. A process that starts others on the same FMU (an isolated plant's
//! workers, `fmu simulate`'s child) hands them its folder ([`shared_env`]): they link
//! to it instead of unpacking again.

use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

/// The most bytes an FMU may unpack to, and the largest FMU file gdmi opens: 1 GiB.
/// The FMUs of modelling tools unpack to a few to a few hundred MB (binaries for some
/// platforms, sources, resources); 1 GiB leaves them room and keeps a zip bomb (4 MB that
/// unpack to gigabytes) from filling the temporary folder.
pub const MAX_UNPACKED_BYTES: u64 = 1 << 30;

/// The most entries an FMU archive may have: as many as a zip archive holds without its
/// 64-bit extension. An FMU has a few (model description, a binary per platform) to a
/// few thousand (sources, documentation, resources).
pub const MAX_ENTRIES: u64 = 65_535;

/// With the path of the FMU (canonical), the folder it is unpacked in: what a process
/// hands the processes it starts on the same FMU ([`shared_env`]).
const SHARED_FROM: &str = "GDMI_FMU_UNPACKED_FROM";
const SHARED_AT: &str = "GDMI_FMU_UNPACKED_AT";

/// The environment that hands the FMU `fmu`, unpacked in `dir`, to a child process: a
/// child that opens the same file links to `dir` instead of unpacking it again. The
/// folder must outlive the child.
pub fn shared_env(fmu: &Path, dir: &Path) -> Vec<(std::ffi::OsString, std::ffi::OsString)> {
    let from = std::fs::canonicalize(fmu).unwrap_or_else(|_| fmu.to_path_buf());
    vec![
        (SHARED_FROM.into(), from.into_os_string()),
        (SHARED_AT.into(), dir.as_os_str().to_owned()),
    ]
}

/// The folder a parent process unpacked `fmu` in, if it handed this process one.
fn shared_dir(fmu: &Path) -> Option<PathBuf> {
    let from = std::env::var_os(SHARED_FROM)?;
    let at = PathBuf::from(std::env::var_os(SHARED_AT)?);
    let same = std::fs::canonicalize(fmu).ok()? == Path::new(&from);
    (same && at.join("modelDescription.xml").is_file()).then_some(at)
}

/// Why an FMU could not be unpacked, in words a user can act on.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub(crate) struct UnpackError(pub String);

impl From<String> for UnpackError {
    fn from(message: String) -> Self {
        UnpackError(message)
    }
}

/// `fmu` unpacked into a new temporary folder, or linked to the folder a parent
/// process unpacked it in.
pub(crate) fn unpack(fmu: &Path) -> Result<gdmi_temp::Dir, UnpackError> {
    let dir =
        gdmi_temp::Dir::new("fmu").map_err(|e| format!("cannot make a temporary folder: {e}"))?;
    match shared_dir(fmu) {
        Some(shared) => link_all(&shared, dir.path())
            .map_err(|e| format!("cannot link to {}: {e}", shared.display()))?,
        None => extract(fmu, dir.path())?,
    }
    Ok(dir)
}

/// Links each entry of `shared` into `dir`.
fn link_all(shared: &Path, dir: &Path) -> std::io::Result<()> {
    for e in std::fs::read_dir(shared)? {
        let e = e?;
        std::os::unix::fs::symlink(e.path(), dir.join(e.file_name()))?;
    }
    Ok(())
}

fn gib(bytes: u64) -> String {
    format!("{} GiB ({bytes} bytes)", bytes as f64 / (1u64 << 30) as f64)
}

/// Unpacks the archive `fmu` into `dir`: sizes, entry count and names are checked
/// first, from the archive's index, before anything is written; then the bytes actually
/// written are counted too, since an index can lie.
fn extract(fmu: &Path, dir: &Path) -> Result<(), UnpackError> {
    let mut file = std::fs::File::open(fmu).map_err(|e| format!("cannot open: {e}"))?;
    let size = file
        .metadata()
        .map_err(|e| format!("cannot open: {e}"))?
        .len();
    if size > MAX_UNPACKED_BYTES {
        return Err(UnpackError(format!(
            "the file has {size} bytes, more than the limit of {} on an FMU",
            gib(MAX_UNPACKED_BYTES)
        )));
    }
    // The index of a flood of entries takes memory to read: count them first.
    if let Some(n) = declared_entries(&mut file).filter(|n| *n > MAX_ENTRIES) {
        return Err(UnpackError(too_many(n)));
    }
    let mut archive =
        zip::ZipArchive::new(file).map_err(|e| format!("not an FMU (zip) archive: {e}"))?;
    let n = archive.len() as u64;
    if n > MAX_ENTRIES {
        return Err(UnpackError(too_many(n)));
    }
    let unreadable = |name: &str, e: &dyn std::fmt::Display| format!("cannot unpack `{name}`: {e}");
    let mut declared = 0u64;
    for i in 0..archive.len() {
        let f = archive
            .by_index_raw(i)
            .map_err(|e| unreadable(&format!("#{i}"), &e))?;
        let name = f.name().to_string();
        if f.is_symlink() {
            return Err(UnpackError(format!(
                "entry `{name}` is a symbolic link; gdmi does not unpack links out of an FMU"
            )));
        }
        // The zip crate makes an absolute name relative; a name written so is hostile.
        let drive =
            name.as_bytes().get(1) == Some(&b':') && name.as_bytes()[0].is_ascii_alphabetic();
        if f.enclosed_name().is_none() || name.starts_with(['/', '\\']) || drive {
            return Err(UnpackError(format!(
                "entry `{name}` would be written outside the folder the FMU is unpacked into (an absolute path, or `..`)"
            )));
        }
        declared = declared.saturating_add(f.size());
    }
    if declared > MAX_UNPACKED_BYTES {
        return Err(UnpackError(format!(
            "the archive's index says it unpacks to {declared} bytes, more than the limit of {} an FMU may unpack to",
            gib(MAX_UNPACKED_BYTES)
        )));
    }
    let mut written = 0u64;
    for i in 0..archive.len() {
        let mut f = archive
            .by_index(i)
            .map_err(|e| unreadable(&format!("#{i}"), &e))?;
        let name = f.name().to_string();
        let Some(rel) = f.enclosed_name() else {
            return Err(UnpackError(unreadable(&name, &"a name outside the folder")));
        };
        let out = dir.join(rel);
        if f.is_dir() {
            std::fs::create_dir_all(&out).map_err(|e| unreadable(&name, &e))?;
            continue;
        }
        if let Some(parent) = out.parent() {
            std::fs::create_dir_all(parent).map_err(|e| unreadable(&name, &e))?;
        }
        let mut w = std::fs::File::create(&out).map_err(|e| unreadable(&name, &e))?;
        let declared_size = f.size();
        // One byte more than the entry may hold shows that it holds more.
        let allowed = declared_size.min(MAX_UNPACKED_BYTES - written);
        let copied = std::io::copy(&mut (&mut f).take(allowed + 1), &mut w)
            .map_err(|e| unreadable(&name, &e))?;
        if copied > declared_size {
            return Err(UnpackError(format!(
                "entry `{name}` holds more than the {declared_size} bytes the archive's index declares for it: a damaged or hostile archive"
            )));
        }
        written += copied;
        if written > MAX_UNPACKED_BYTES {
            return Err(UnpackError(format!(
                "the archive unpacks to more than the limit of {} an FMU may unpack to",
                gib(MAX_UNPACKED_BYTES)
            )));
        }
        #[cfg(unix)]
        if let Some(mode) = f.unix_mode() {
            use std::os::unix::fs::PermissionsExt;
            // The owner may always read and write; no set-id bits, no writing by others.
            let mode = (mode & 0o755) | 0o600;
            let _ = std::fs::set_permissions(&out, std::fs::Permissions::from_mode(mode));
        }
    }
    Ok(())
}

fn too_many(n: u64) -> String {
    format!("the archive has {n} entries, more than the limit of {MAX_ENTRIES} on an FMU")
}

/// The number of entries the end of a zip archive declares (its end-of-central-directory
/// record, or the 64-bit one it points to), if it can be read.
fn declared_entries(file: &mut std::fs::File) -> Option<u64> {
    let len = file.metadata().ok()?.len();
    let tail_len = len.min(22 + 65_535);
    let mut tail = vec![0u8; tail_len as usize];
    file.seek(SeekFrom::Start(len - tail_len)).ok()?;
    file.read_exact(&mut tail).ok()?;
    file.seek(SeekFrom::Start(0)).ok()?;
    let at = (0..=tail.len().checked_sub(22)?)
        .rev()
        .find(|&i| tail[i..i + 4] == [0x50, 0x4b, 0x05, 0x06])?;
    let u16_at = |b: &[u8], i: usize| u16::from_le_bytes([b[i], b[i + 1]]);
    let entries = u16_at(&tail, at + 10);
    if entries != 0xFFFF {
        return Some(u64::from(entries));
    }
    // The 64-bit record, found through the locator just before the record.
    let locator = at.checked_sub(20)?;
    if tail[locator..locator + 4] != [0x50, 0x4b, 0x06, 0x07] {
        return Some(u64::from(entries));
    }
    let offset = u64::from_le_bytes(tail[locator + 8..locator + 16].try_into().ok()?);
    let mut record = [0u8; 40];
    file.seek(SeekFrom::Start(offset)).ok()?;
    file.read_exact(&mut record).ok()?;
    file.seek(SeekFrom::Start(0)).ok()?;
    if record[..4] != [0x50, 0x4b, 0x06, 0x06] {
        return None;
    }
    Some(u64::from_le_bytes(record[32..40].try_into().ok()?))
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Write;

    /// A file of a test archive: name, bytes, Unix mode.
    type File<'a> = (&'a str, &'a [u8], u32);
    /// A link of a test archive: name, target.
    type Link<'a> = (&'a str, &'a str);

    /// An archive of `files` and `links`.
    fn archive(dir: &Path, files: &[File], links: &[Link]) -> PathBuf {
        let path = dir.join("a.fmu");
        let mut z = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
        for (name, bytes, mode) in files {
            let options = zip::write::SimpleFileOptions::default().unix_permissions(*mode);
            if name.ends_with('/') {
                z.add_directory(*name, options).unwrap();
            } else {
                z.start_file(*name, options).unwrap();
                z.write_all(bytes).unwrap();
            }
        }
        for (name, target) in links {
            z.add_symlink(*name, *target, zip::write::SimpleFileOptions::default())
                .unwrap();
        }
        z.finish().unwrap();
        path
    }

    #[test]
    fn an_archive_unpacks_with_its_folders_and_without_set_id_bits() {
        let tmp = tempfile::tempdir().unwrap();
        let fmu = archive(
            tmp.path(),
            &[
                ("modelDescription.xml", b"<x/>", 0o644),
                ("binaries/", b"", 0o755),
                ("binaries/linux64/m.so", b"elf", 0o4777),
                ("resources/a/b.txt", b"b", 0o600),
            ],
            &[],
        );
        let mut file = std::fs::File::open(&fmu).unwrap();
        assert_eq!(declared_entries(&mut file), Some(4));
        let out = tmp.path().join("out");
        std::fs::create_dir(&out).unwrap();
        extract(&fmu, &out).unwrap();
        assert_eq!(
            std::fs::read(out.join("binaries/linux64/m.so")).unwrap(),
            b"elf"
        );
        assert_eq!(std::fs::read(out.join("resources/a/b.txt")).unwrap(), b"b");
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(out.join("binaries/linux64/m.so"))
            .unwrap()
            .permissions()
            .mode();
        assert_eq!(mode & 0o7777, 0o755, "{mode:o}");
    }

    #[test]
    fn links_and_names_outside_the_folder_are_refused_before_anything_is_written() {
        let tmp = tempfile::tempdir().unwrap();
        let refused = |files: &[File], links: &[Link], want: &str| {
            let fmu = archive(tmp.path(), files, links);
            let out = tmp.path().join("out");
            std::fs::create_dir(&out).unwrap();
            let e = extract(&fmu, &out).unwrap_err().0;
            assert!(e.contains(want), "{e}");
            assert_eq!(std::fs::read_dir(&out).unwrap().count(), 0, "{want}");
            std::fs::remove_dir(&out).unwrap();
        };
        let description: File = ("modelDescription.xml", b"x", 0o644);
        refused(
            &[description],
            &[("resources/l", "/etc/passwd")],
            "entry `resources/l` is a symbolic link",
        );
        for name in ["../up.txt", "/abs.txt", "C:/x.txt", "a/../../x"] {
            refused(
                &[description, (name, b"x", 0o644)],
                &[],
                &format!("entry `{name}` would be written outside"),
            );
        }
    }

    #[test]
    fn what_is_not_an_archive_has_no_entry_count_and_is_refused() {
        let tmp = tempfile::tempdir().unwrap();
        let path = tmp.path().join("x.fmu");
        std::fs::write(&path, "PK\x05\x06 too short").unwrap();
        assert_eq!(
            declared_entries(&mut std::fs::File::open(&path).unwrap()),
            None
        );
        let e = extract(&path, tmp.path()).unwrap_err().0;
        assert!(e.starts_with("not an FMU (zip) archive"), "{e}");
    }
}
