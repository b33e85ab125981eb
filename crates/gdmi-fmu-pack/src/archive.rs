//! The archives: an FMU's entries in the layout of the standard, written so that a
//! reader never sees half an archive.

use crate::{platform_folder, FmuSource, PackError};
use std::io::Write;
use std::path::Path;

/// Where the standard puts the shared library in the archive.
pub(crate) fn binary_entry(fmi_version: u8, model_identifier: &str) -> Result<String, PackError> {
    Ok(format!(
        "binaries/{}/{model_identifier}{}",
        platform_folder(fmi_version)?,
        std::env::consts::DLL_SUFFIX
    ))
}

/// Zips one FMU: model description, binary, resources. Written beside `path` first and
/// renamed, so a reader never sees half an archive.
pub fn zip_fmu(fmu: &FmuSource, library: &Path, path: &Path) -> Result<(), PackError> {
    let io = |p: &Path| {
        let p = p.to_path_buf();
        move |source| PackError::Io { path: p, source }
    };
    let binary = std::fs::read(library).map_err(io(library))?;
    let entries: Vec<(String, Vec<u8>)> = std::iter::once((
        "modelDescription.xml".to_string(),
        (fmu.model_description)().into_bytes(),
    ))
    .chain(std::iter::once((
        binary_entry(fmu.fmi_version, fmu.model_identifier)?,
        binary,
    )))
    .chain(
        (fmu.resources)()
            .into_iter()
            .map(|(name, text)| (format!("resources/{name}"), text.as_bytes().to_vec())),
    )
    .collect();
    write_archive(path, &entries)
}

/// A copy of the FMU `src` written to `out`, each entry passed through `edit` (its name
/// and bytes in; the entry to write, or `None` to leave it out): for tests that need an
/// FMU broken in one way.
pub fn repacked(
    src: &Path,
    out: &Path,
    edit: impl Fn(&str, Vec<u8>) -> Option<(String, Vec<u8>)>,
) -> Result<(), PackError> {
    use std::io::Read;
    let io = |source| PackError::Io {
        path: src.to_path_buf(),
        source,
    };
    let zip_err = |source| PackError::Zip {
        path: src.to_path_buf(),
        source,
    };
    let mut z = zip::ZipArchive::new(std::fs::File::open(src).map_err(io)?).map_err(zip_err)?;
    let mut entries = vec![];
    for i in 0..z.len() {
        let mut f = z.by_index(i).map_err(zip_err)?;
        let mut bytes = vec![];
        f.read_to_end(&mut bytes).map_err(io)?;
        let name = f.name().to_string();
        entries.extend(edit(&name, bytes));
    }
    write_archive(out, &entries)
}

/// Writes an archive of `entries` (name, bytes; files only, no folder entries), beside
/// `path` first and renamed, so a reader never sees half an archive.
pub(crate) fn write_archive(path: &Path, entries: &[(String, Vec<u8>)]) -> Result<(), PackError> {
    let io = |p: &Path| {
        let p = p.to_path_buf();
        move |source| PackError::Io { path: p, source }
    };
    let tmp = path.with_extension(format!("fmu.{}.tmp", std::process::id()));
    let file = std::fs::File::create(&tmp).map_err(io(&tmp))?;
    let zip_err = |source| PackError::Zip {
        path: path.to_path_buf(),
        source,
    };
    let mut z = zip::ZipWriter::new(file);
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    for (name, bytes) in entries {
        z.start_file(name.as_str(), options).map_err(zip_err)?;
        z.write_all(bytes).map_err(io(path))?;
    }
    z.finish().map_err(zip_err)?;
    std::fs::rename(&tmp, path).map_err(io(path))
}
