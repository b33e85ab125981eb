//! gdmi-fmu-pack: the project's FMUs as `.fmu` files.
//!
//! Builds the FMU crates' shared libraries with cargo (in a target folder of their own,
//! so that it can run while another cargo holds the workspace's), then zips each with
//! its `modelDescription.xml` and resources in the layout of the standard:
//! `binaries/linux64/<id>.so` for FMI 2.0, `binaries/x86_64-linux/<id>.so` for FMI 3.0.
//!
//! It also packs the test FMUs of `gdmi-quirky-fmu` ([`quirky_for_tests`]): one binary
//! under descriptions and resources that make it misbehave as vendor FMUs do.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use thiserror::Error;

/// One FMU this project builds.
#[derive(Debug, Clone, Copy)]
pub struct FmuSource {
    /// The cargo package whose `cdylib` is the FMU's binary.
    pub package: &'static str,
    pub model_identifier: &'static str,
    /// 2 or 3.
    pub fmi_version: u8,
    pub model_description: fn() -> String,
    pub resources: fn() -> Vec<(&'static str, &'static str)>,
}

/// The project's FMUs.
pub const FMUS: [FmuSource; 2] = [
    FmuSource {
        package: "gdmi-three-tank-fmu",
        model_identifier: "three_tank",
        fmi_version: 2,
        model_description: gdmi_three_tank_fmu::model_description,
        resources: Vec::new,
    },
    FmuSource {
        package: "gdmi-dc-motor-fmu",
        model_identifier: "dc_motor",
        fmi_version: 3,
        model_description: gdmi_dc_motor_fmu::model_description,
        resources: gdmi_dc_motor_fmu::resources,
    },
];

#[derive(Debug, Error)]
pub enum PackError {
    #[error("cannot run cargo to build the FMU binaries: {0}")]
    Cargo(std::io::Error),
    #[error("cargo failed to build the FMU binaries:\n{0}")]
    Build(String),
    #[error("this platform ({os}/{arch}) has no FMI platform folder here")]
    Platform { os: String, arch: String },
    #[error("{path}: {source}")]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{path}: cannot write the archive: {source}")]
    Zip {
        path: PathBuf,
        source: zip::result::ZipError,
    },
}

/// The binaries folder of the standard for this platform and FMI version.
pub fn platform_folder(fmi_version: u8) -> Result<&'static str, PackError> {
    use std::env::consts::{ARCH, OS};
    let folder = match (fmi_version, OS, ARCH) {
        (2, "linux", "x86_64") => "linux64",
        (2, "linux", "x86") => "linux32",
        (2, "windows", "x86_64") => "win64",
        (2, "macos", _) => "darwin64",
        (3, "linux", "x86_64") => "x86_64-linux",
        (3, "linux", "aarch64") => "aarch64-linux",
        (3, "windows", "x86_64") => "x86_64-windows",
        (3, "macos", "x86_64") => "x86_64-darwin",
        (3, "macos", "aarch64") => "aarch64-darwin",
        _ => {
            return Err(PackError::Platform {
                os: OS.into(),
                arch: ARCH.into(),
            })
        }
    };
    Ok(folder)
}

/// The workspace root (where `Cargo.toml` and `target/` are).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap_or_else(|_| Path::new(env!("CARGO_MANIFEST_DIR")).join("../.."))
}

/// Builds the shared libraries of `packages` with cargo into `target/fmu-build` and
/// returns the folder they are in.
fn build(packages: &[&str], release: bool) -> Result<PathBuf, PackError> {
    let root = workspace_root();
    let target = root.join("target").join("fmu-build");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(&root)
        .arg("build")
        .arg("--quiet")
        .arg("--target-dir")
        .arg(&target);
    for p in packages {
        cmd.args(["-p", p]);
    }
    if release {
        cmd.arg("--release");
    }
    let output = cmd.output().map_err(PackError::Cargo)?;
    if !output.status.success() {
        return Err(PackError::Build(
            String::from_utf8_lossy(&output.stderr).into_owned(),
        ));
    }
    Ok(target.join(if release { "release" } else { "debug" }))
}

/// The shared library cargo builds for `package` in `dir`.
fn library(dir: &Path, package: &str) -> PathBuf {
    dir.join(format!(
        "{}{}{}",
        std::env::consts::DLL_PREFIX,
        package.replace('-', "_"),
        std::env::consts::DLL_SUFFIX
    ))
}

fn create_dir(dir: &Path) -> Result<(), PackError> {
    std::fs::create_dir_all(dir).map_err(|source| PackError::Io {
        path: dir.to_path_buf(),
        source,
    })
}

/// Builds every FMU crate and writes `<out>/<model_identifier>.fmu` for each.
pub fn pack_all(out: &Path, release: bool) -> Result<Vec<PathBuf>, PackError> {
    let packages: Vec<&str> = FMUS.iter().map(|f| f.package).collect();
    let dir = build(&packages, release)?;
    create_dir(out)?;
    FMUS.iter()
        .map(|f| {
            let path = out.join(format!("{}.fmu", f.model_identifier));
            zip_fmu(f, &library(&dir, f.package), &path)?;
            Ok(path)
        })
        .collect()
}

/// The test FMUs of `gdmi-quirky-fmu` (model identifier `quirky`, a first-order decay):
/// one FMI 2.0 binary, packed seven ways.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct QuirkyFmus {
    /// No quirks.
    pub clean: PathBuf,
    /// `resources/quirks.txt` names `discard_before_setup`: values set before
    /// `fmi2SetupExperiment` are thrown away by it.
    pub discard_before_setup: PathBuf,
    /// `resources/quirks.txt` names `lying_reset`: after `fmi2Reset` (which says OK)
    /// nothing is computed any more.
    pub lying_reset: PathBuf,
    /// `resources/quirks.txt` names `prints_stdout`: instantiation and every step print a
    /// line to stdout.
    pub prints_stdout: PathBuf,
    /// Clean, but `<CoSimulation canBeInstantiatedOnlyOncePerProcess="true">`.
    pub once_per_process: PathBuf,
    /// The FMI 2.0 binary under an FMI 3.0 description, in `binaries/<FMI 3.0 platform>/`:
    /// every `fmi3*` function is missing from the library.
    pub missing_function: PathBuf,
    /// Clean, under the vendor-style ISO-8859-1 description of
    /// [`gdmi_quirky::vendor_model_description`].
    pub vendor: PathBuf,
}

/// The cargo package of the quirky test FMU.
const QUIRKY_PACKAGE: &str = "gdmi-quirky-fmu";

/// Builds `gdmi-quirky-fmu` and writes its variants into `out` as `<variant>.fmu`
/// (`clean.fmu`, `lying_reset.fmu`, ...).
pub fn pack_quirky(out: &Path, release: bool) -> Result<QuirkyFmus, PackError> {
    use gdmi_quirky::{self as q, Quirks};
    let library = library(&build(&[QUIRKY_PACKAGE], release)?, QUIRKY_PACKAGE);
    let binary = std::fs::read(&library).map_err(|source| PackError::Io {
        path: library.clone(),
        source,
    })?;
    create_dir(out)?;
    let pack = |name: &str, description: Vec<u8>, fmi_version: u8, quirks: Option<Quirks>| {
        let mut entries = vec![
            ("modelDescription.xml".to_string(), description),
            (
                binary_entry(fmi_version, q::INFO.model_identifier)?,
                binary.clone(),
            ),
        ];
        if let Some(quirks) = quirks {
            entries.push((
                format!("resources/{}", q::QUIRKS_FILE),
                q::quirks_file(quirks).into_bytes(),
            ));
        }
        let path = out.join(format!("{name}.fmu"));
        write_archive(&path, &entries)?;
        Ok::<_, PackError>(path)
    };
    let fmi2 = || q::model_description().into_bytes();
    let none = Quirks::default();
    Ok(QuirkyFmus {
        clean: pack("clean", fmi2(), 2, None)?,
        discard_before_setup: pack(
            "discard_before_setup",
            fmi2(),
            2,
            Some(Quirks {
                discard_before_setup: true,
                ..none
            }),
        )?,
        lying_reset: pack(
            "lying_reset",
            fmi2(),
            2,
            Some(Quirks {
                lying_reset: true,
                ..none
            }),
        )?,
        prints_stdout: pack(
            "prints_stdout",
            fmi2(),
            2,
            Some(Quirks {
                prints_stdout: true,
                ..none
            }),
        )?,
        once_per_process: pack(
            "once_per_process",
            q::once_per_process_description().into_bytes(),
            2,
            None,
        )?,
        missing_function: pack(
            "missing_function",
            q::fmi3_model_description().into_bytes(),
            3,
            None,
        )?,
        vendor: pack("vendor", q::vendor_model_description(), 2, None)?,
    })
}

/// The FMUs packed once per process into `target/fmus` (debug builds): what tests use.
pub fn packed_for_tests() -> Result<&'static [PathBuf], String> {
    static PACKED: OnceLock<Result<Vec<PathBuf>, String>> = OnceLock::new();
    PACKED
        .get_or_init(|| {
            pack_all(&workspace_root().join("target").join("fmus"), false)
                .map_err(|e| e.to_string())
        })
        .as_ref()
        .map(|v| v.as_slice())
        .map_err(Clone::clone)
}

/// The quirky test FMUs packed once per process into `target/test-fmus/quirky` (debug
/// build).
pub fn quirky_for_tests() -> Result<&'static QuirkyFmus, String> {
    static PACKED: OnceLock<Result<QuirkyFmus, String>> = OnceLock::new();
    PACKED
        .get_or_init(|| {
            let out = workspace_root()
                .join("target")
                .join("test-fmus")
                .join("quirky");
            pack_quirky(&out, false).map_err(|e| e.to_string())
        })
        .as_ref()
        .map_err(Clone::clone)
}

/// Where the standard puts the shared library in the archive.
fn binary_entry(fmi_version: u8, model_identifier: &str) -> Result<String, PackError> {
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

/// Writes an archive of `entries` (name, bytes; files only, no folder entries), beside
/// `path` first and renamed, so a reader never sees half an archive.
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

fn write_archive(path: &Path, entries: &[(String, Vec<u8>)]) -> Result<(), PackError> {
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

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Read;

    fn entries(path: &Path) -> Vec<String> {
        let mut z = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
        let mut names: Vec<String> = (0..z.len())
            .map(|i| z.by_index(i).unwrap().name().to_string())
            .collect();
        names.sort();
        let mut xml = String::new();
        z.by_name("modelDescription.xml")
            .unwrap()
            .read_to_string(&mut xml)
            .unwrap();
        assert!(xml.starts_with("<?xml"));
        names
    }

    #[test]
    fn the_fmus_have_the_layout_of_the_standard() {
        let paths = packed_for_tests().unwrap();
        assert_eq!(paths.len(), 2);
        #[cfg(all(target_os = "linux", target_arch = "x86_64"))]
        {
            assert_eq!(
                entries(&paths[0]),
                ["binaries/linux64/three_tank.so", "modelDescription.xml"]
            );
            assert_eq!(
                entries(&paths[1]),
                [
                    "binaries/x86_64-linux/dc_motor.so",
                    "modelDescription.xml",
                    "resources/load_profile.csv"
                ]
            );
        }
        assert_eq!(platform_folder(2).is_ok(), platform_folder(3).is_ok());
    }

    /// An archive's entries (sorted) with their bytes.
    fn contents(path: &Path) -> Vec<(String, Vec<u8>)> {
        let mut z = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
        let mut entries: Vec<(String, Vec<u8>)> = (0..z.len())
            .map(|i| {
                let mut f = z.by_index(i).unwrap();
                let mut bytes = Vec::new();
                f.read_to_end(&mut bytes).unwrap();
                (f.name().to_string(), bytes)
            })
            .collect();
        entries.sort();
        entries
    }

    #[test]
    fn the_quirky_fmus_are_one_binary_in_seven_archives() {
        let q = quirky_for_tests().unwrap();
        let dir = workspace_root()
            .join("target")
            .join("test-fmus")
            .join("quirky");
        let so = |v| binary_entry(v, "quirky").unwrap();
        let md = "modelDescription.xml".to_string();
        let txt = "resources/quirks.txt".to_string();
        let names = |p: &Path| -> Vec<String> { contents(p).into_iter().map(|e| e.0).collect() };
        let file = |p: &Path, name: &str| -> Vec<u8> {
            let entries = contents(p);
            entries.into_iter().find(|e| e.0 == name).unwrap().1
        };
        let mut plain = vec![so(2), md.clone()];
        plain.sort();
        let mut quirky = vec![so(2), md.clone(), txt.clone()];
        quirky.sort();
        for p in [&q.clean, &q.once_per_process, &q.vendor] {
            assert_eq!(names(p), plain, "{}", p.display());
        }
        for (p, quirk) in [
            (&q.discard_before_setup, "discard_before_setup\n"),
            (&q.lying_reset, "lying_reset\n"),
            (&q.prints_stdout, "prints_stdout\n"),
        ] {
            assert_eq!(names(p), quirky, "{}", p.display());
            assert_eq!(file(p, &txt), quirk.as_bytes());
        }
        let mut fmi3 = vec![so(3), md.clone()];
        fmi3.sort();
        assert_eq!(names(&q.missing_function), fmi3);
        #[cfg(all(target_os = "linux", target_arch = "x86_64"))]
        assert_eq!(so(3), "binaries/x86_64-linux/quirky.so");
        let binary = file(&q.clean, &so(2));
        assert_eq!(file(&q.missing_function, &so(3)), binary);
        for p in [&q.vendor, &q.lying_reset] {
            assert_eq!(file(p, &so(2)), binary);
        }
        for p in [
            &q.clean,
            &q.discard_before_setup,
            &q.lying_reset,
            &q.prints_stdout,
            &q.once_per_process,
            &q.missing_function,
            &q.vendor,
        ] {
            assert_eq!(p.parent(), Some(dir.as_path()));
            assert!(
                names(p).iter().all(|n| !n.ends_with('/')),
                "no folder entries"
            );
        }

        let text = |p: &Path| String::from_utf8(file(p, &md)).unwrap();
        assert!(!text(&q.clean).contains("canBeInstantiatedOnlyOncePerProcess"));
        assert!(text(&q.once_per_process).contains("canBeInstantiatedOnlyOncePerProcess=\"true\""));
        let v3 = text(&q.missing_function);
        assert!(v3.contains("fmiVersion=\"3.0\"") && v3.contains("instantiationToken="));
        let vendor = file(&q.vendor, &md);
        assert!(std::str::from_utf8(&vendor).is_err(), "ISO-8859-1 bytes");
        assert!(vendor.starts_with(b"<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>"));
        assert!(vendor.contains(&0xB0));
    }
}
