//! The FMU's shared library: found for this platform, loaded, and every FMI function
//! gdmi calls resolved when the FMU is opened — so that a missing system library, a
//! binary for another platform or a missing function is an error a user can act on at
//! `gdmi check`, never a panic inside the FMI bindings during a run.

use crate::description::{Description, FmiVersion};
use crate::value::ValueKind;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

/// The loaded library: kept loaded as long as the FMU is open.
pub struct Binary {
    /// The library's path inside the FMU (`binaries/linux64/<id>.so`).
    pub relative: PathBuf,
    /// FMI functions the library lacks among those gdmi may call besides the ones it
    /// needs (`fmi2Reset`, the getters and setters of types not used, ...).
    pub missing: BTreeSet<&'static str>,
    _library: libloading::Library,
}

/// The functions without which no co-simulation run is possible.
const FMI2_NEEDED: [&str; 9] = [
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2DoStep",
    "fmi2GetReal",
    "fmi2SetReal",
];
/// Called when used: reset (else a new instance per run), the types beside Real, and
/// the status queries after a discarded step.
const FMI2_OPTIONAL: [&str; 7] = [
    "fmi2Reset",
    "fmi2GetInteger",
    "fmi2SetInteger",
    "fmi2GetBoolean",
    "fmi2SetBoolean",
    "fmi2GetBooleanStatus",
    "fmi2GetRealStatus",
];
const FMI3_NEEDED: [&str; 8] = [
    "fmi3InstantiateCoSimulation",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3Terminate",
    "fmi3DoStep",
    "fmi3GetFloat64",
    "fmi3SetFloat64",
];
const FMI3_OPTIONAL: [&str; 21] = [
    "fmi3Reset",
    "fmi3GetFloat32",
    "fmi3SetFloat32",
    "fmi3GetInt8",
    "fmi3SetInt8",
    "fmi3GetUInt8",
    "fmi3SetUInt8",
    "fmi3GetInt16",
    "fmi3SetInt16",
    "fmi3GetUInt16",
    "fmi3SetUInt16",
    "fmi3GetInt32",
    "fmi3SetInt32",
    "fmi3GetUInt32",
    "fmi3SetUInt32",
    "fmi3GetInt64",
    "fmi3SetInt64",
    "fmi3GetUInt64",
    "fmi3SetUInt64",
    "fmi3GetBoolean",
    "fmi3SetBoolean",
];

/// The getter (`get`) or setter of a kind's values, by the standard's name.
pub fn accessor(version: FmiVersion, kind: ValueKind, get: bool) -> Option<&'static str> {
    use ValueKind::*;
    let verb = if get { 0 } else { 1 };
    let pair: [&'static str; 2] = match (version, kind) {
        (FmiVersion::V2, Float64) => ["fmi2GetReal", "fmi2SetReal"],
        (FmiVersion::V2, Int32 | Enumeration) => ["fmi2GetInteger", "fmi2SetInteger"],
        (FmiVersion::V2, Boolean) => ["fmi2GetBoolean", "fmi2SetBoolean"],
        (FmiVersion::V3, Float32) => ["fmi3GetFloat32", "fmi3SetFloat32"],
        (FmiVersion::V3, Float64) => ["fmi3GetFloat64", "fmi3SetFloat64"],
        (FmiVersion::V3, Int8) => ["fmi3GetInt8", "fmi3SetInt8"],
        (FmiVersion::V3, UInt8) => ["fmi3GetUInt8", "fmi3SetUInt8"],
        (FmiVersion::V3, Int16) => ["fmi3GetInt16", "fmi3SetInt16"],
        (FmiVersion::V3, UInt16) => ["fmi3GetUInt16", "fmi3SetUInt16"],
        (FmiVersion::V3, Int32) => ["fmi3GetInt32", "fmi3SetInt32"],
        (FmiVersion::V3, UInt32) => ["fmi3GetUInt32", "fmi3SetUInt32"],
        (FmiVersion::V3, Int64 | Enumeration) => ["fmi3GetInt64", "fmi3SetInt64"],
        (FmiVersion::V3, UInt64) => ["fmi3GetUInt64", "fmi3SetUInt64"],
        (FmiVersion::V3, Boolean) => ["fmi3GetBoolean", "fmi3SetBoolean"],
        _ => return None,
    };
    Some(pair[verb])
}

/// The platform folder of `binaries/` for this machine, as each FMI version names it.
pub fn platform_folder(version: FmiVersion) -> Option<&'static str> {
    use std::env::consts::{ARCH, OS};
    Some(match (version, OS, ARCH) {
        (FmiVersion::V2, "linux", "x86_64") => "linux64",
        (FmiVersion::V2, "linux", "x86") => "linux32",
        (FmiVersion::V2, "windows", "x86_64") => "win64",
        (FmiVersion::V2, "macos", _) => "darwin64",
        (FmiVersion::V3, "linux", "x86_64") => "x86_64-linux",
        (FmiVersion::V3, "linux", "aarch64") => "aarch64-linux",
        (FmiVersion::V3, "windows", "x86_64") => "x86_64-windows",
        (FmiVersion::V3, "macos", "x86_64") => "x86_64-darwin",
        (FmiVersion::V3, "macos", "aarch64") => "aarch64-darwin",
        _ => return None,
    })
}

fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|e| {
            e.flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    names
}

/// Why the co-simulation library of an FMU cannot be found, loaded or used: what is
/// missing, or what the loader said, in words a user can act on.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{0}")]
pub struct BinaryError(pub String);

/// What tries a library in another process before this one loads it (see
/// [`set_library_probe`]).
type Probe = fn(&Path) -> Result<(), BinaryError>;
static LIBRARY_PROBE: std::sync::OnceLock<Probe> = std::sync::OnceLock::new();

/// Has every later [`load`] try the library with `probe` first: the library loaded in
/// another process, `Err` with what happened when it crashed or hung there. gdmi sets
/// it in its main process (`gdmi worker --probe-library`), not in its workers.
pub fn set_library_probe(probe: Probe) {
    let _ = LIBRARY_PROBE.set(probe);
}

/// Finds, loads and checks the co-simulation library of the FMU unpacked in `dir`.
pub fn load(dir: &Path, d: &Description) -> Result<Binary, BinaryError> {
    use std::env::consts::{ARCH, DLL_SUFFIX, OS};
    let id = d.co_simulation.as_deref().unwrap_or_default();
    if id.is_empty() {
        return Err(BinaryError(
            "the co-simulation interface names no modelIdentifier".into(),
        ));
    }
    let Some(platform) = platform_folder(d.fmi_version) else {
        return Err(BinaryError(format!(
            "FMI {} names no binaries folder for this platform ({OS}/{ARCH})",
            d.fmi_version
        )));
    };
    let folder = dir.join("binaries").join(platform);
    let relative = Path::new("binaries")
        .join(platform)
        .join(format!("{id}{DLL_SUFFIX}"));
    if !folder.is_dir() {
        let platforms: Vec<String> = entries(&dir.join("binaries"))
            .into_iter()
            .filter(|p| dir.join("binaries").join(p).is_dir())
            .collect();
        return Err(BinaryError(if platforms.is_empty() {
            format!(
                "the FMU has no binaries (no binaries/ folder): it cannot run here; it needs binaries/{platform}/{id}{DLL_SUFFIX}"
            )
        } else {
            format!(
                "the FMU has no binary for this platform (binaries/{platform}), only for {}",
                platforms.join(", ")
            )
        }));
    }
    let path = dir.join(&relative);
    if !path.is_file() {
        let libraries: Vec<String> = entries(&folder)
            .into_iter()
            .filter(|n| n.ends_with(DLL_SUFFIX))
            .collect();
        return Err(BinaryError(format!(
            "{} is missing: the model identifier is `{id}`, and binaries/{platform} holds {}",
            relative.display(),
            if libraries.is_empty() {
                "no library".to_string()
            } else {
                libraries.join(", ")
            }
        )));
    }
    // Its initialisers run at the load: tried first in another process, where a crash
    // or a hang in them is reported instead of taking this one down.
    if let Some(probe) = LIBRARY_PROBE.get() {
        probe(&path).map_err(|e| BinaryError(format!("{}: {e}", relative.display())))?;
    }
    // SAFETY: loading a library runs its initialisers; an FMU's library is code the
    // user asked gdmi to run, and it is loaded the way every FMI importer loads it.
    let library = unsafe { libloading::Library::new(&path) }
        .map_err(|e| BinaryError(load_error(&relative, &e.to_string())))?;
    let (needed, optional): (&[&'static str], &[&'static str]) = match d.fmi_version {
        FmiVersion::V2 => (&FMI2_NEEDED, &FMI2_OPTIONAL),
        FmiVersion::V3 => (&FMI3_NEEDED, &FMI3_OPTIONAL),
    };
    let has = |name: &str| {
        // SAFETY: the symbol is only looked up, never called here.
        unsafe { library.get::<*const ()>(name.as_bytes()) }.is_ok()
    };
    let lacking: Vec<&str> = needed.iter().copied().filter(|n| !has(n)).collect();
    if !lacking.is_empty() {
        return Err(BinaryError(format!(
            "{} lacks FMI {} function{} {} (it is not an FMI {} co-simulation library, or an incomplete one)",
            relative.display(),
            d.fmi_version,
            if lacking.len() == 1 { "" } else { "s" },
            lacking.join(", "),
            d.fmi_version
        )));
    }
    let missing = optional.iter().copied().filter(|n| !has(n)).collect();
    Ok(Binary {
        relative,
        missing,
        _library: library,
    })
}

/// A loader's message in words a user can act on: the library the binary needs that is
/// not installed, or a binary for another machine.
fn load_error(relative: &Path, message: &str) -> String {
    let lib = relative.display();
    if let Some(idx) = message.find(": cannot open shared object file") {
        let needed = message[..idx].rsplit([' ', ':']).next().unwrap_or_default();
        if !needed.is_empty() && !message[..idx].ends_with(&*relative.to_string_lossy()) {
            return format!(
                "{lib} needs {needed}, which is not installed (the loader said: {message})"
            );
        }
    }
    if message.contains("wrong ELF class")
        || message.contains("invalid ELF header")
        || message.contains("file too short")
        || message.contains("cannot dynamically load executable")
    {
        return format!(
            "{lib} is not a shared library for this platform (the loader said: {message})"
        );
    }
    if message.contains("undefined symbol") {
        return format!(
            "{lib} needs a symbol no installed library provides (the loader said: {message})"
        );
    }
    format!("{lib} cannot be loaded: {message}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn loader_messages_become_actionable() {
        let rel = Path::new("binaries/linux64/m.so");
        let m = load_error(
            rel,
            "/tmp/x/binaries/linux64/m.so: libgfortran.so.3: cannot open shared object file: No such file or directory",
        );
        assert!(
            m.starts_with("binaries/linux64/m.so needs libgfortran.so.3, which is not installed"),
            "{m}"
        );
        let m = load_error(
            rel,
            "/tmp/x/binaries/linux64/m.so: wrong ELF class: ELFCLASS32",
        );
        assert!(m.contains("not a shared library for this platform"), "{m}");
        let m = load_error(rel, "/tmp/x/binaries/linux64/m.so: invalid ELF header");
        assert!(m.contains("not a shared library for this platform"), "{m}");
    }

    #[test]
    fn accessors_are_named_per_version() {
        assert_eq!(
            accessor(FmiVersion::V2, ValueKind::Enumeration, true),
            Some("fmi2GetInteger")
        );
        assert_eq!(
            accessor(FmiVersion::V3, ValueKind::UInt16, false),
            Some("fmi3SetUInt16")
        );
        assert_eq!(accessor(FmiVersion::V2, ValueKind::Int8, true), None);
        assert_eq!(accessor(FmiVersion::V3, ValueKind::String, true), None);
    }
}
