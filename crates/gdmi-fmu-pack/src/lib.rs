//! gdmi-fmu-pack: the project's FMUs as `.fmu` files.
//!
//! Builds the FMU crates' shared libraries with cargo (in a target folder of their own,
//! so that it can run while another cargo holds the workspace's), then zips each with
//! its `modelDescription.xml` and resources in the layout of the standard:
//! `binaries/linux64/<id>.so` for FMI 2.0, `binaries/x86_64-linux/<id>.so` for FMI 3.0.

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

/// Builds every FMU crate and writes `<out>/<model_identifier>.fmu` for each.
pub fn pack_all(out: &Path, release: bool) -> Result<Vec<PathBuf>, PackError> {
    let root = workspace_root();
    let target = root.join("target").join("fmu-build");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(&root)
        .arg("build")
        .arg("--quiet")
        .arg("--target-dir")
        .arg(&target);
    for f in FMUS {
        cmd.args(["-p", f.package]);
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
    let profile = if release { "release" } else { "debug" };
    std::fs::create_dir_all(out).map_err(|source| PackError::Io {
        path: out.to_path_buf(),
        source,
    })?;
    FMUS.iter()
        .map(|f| {
            let lib = target.join(profile).join(format!(
                "{}{}{}",
                std::env::consts::DLL_PREFIX,
                f.package.replace('-', "_"),
                std::env::consts::DLL_SUFFIX
            ));
            let path = out.join(format!("{}.fmu", f.model_identifier));
            zip_fmu(f, &lib, &path)?;
            Ok(path)
        })
        .collect()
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

/// Zips one FMU: model description, binary, resources. Written beside `path` first and
/// renamed, so a reader never sees half an archive.
pub fn zip_fmu(fmu: &FmuSource, library: &Path, path: &Path) -> Result<(), PackError> {
    let io = |p: &Path| {
        let p = p.to_path_buf();
        move |source| PackError::Io { path: p, source }
    };
    let binary = std::fs::read(library).map_err(io(library))?;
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
    let entries: Vec<(String, Vec<u8>)> = std::iter::once((
        "modelDescription.xml".to_string(),
        (fmu.model_description)().into_bytes(),
    ))
    .chain(std::iter::once((
        format!(
            "binaries/{}/{}{}",
            platform_folder(fmu.fmi_version)?,
            fmu.model_identifier,
            std::env::consts::DLL_SUFFIX
        ),
        binary,
    )))
    .chain(
        (fmu.resources)()
            .into_iter()
            .map(|(name, text)| (format!("resources/{name}"), text.as_bytes().to_vec())),
    )
    .collect();
    for (name, bytes) in &entries {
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
}
