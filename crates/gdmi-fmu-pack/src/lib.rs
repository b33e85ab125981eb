//! gdmi-fmu-pack: the project's FMUs as `.fmu` files.
//!
//! Builds the FMU crates' shared libraries with cargo (in a target folder of their own,
//! so that it can run while another cargo holds the workspace's), then zips each with
//! its `modelDescription.xml` and resources in the layout of the standard:
//! `binaries/linux64/<id>.so` for FMI 2.0, `binaries/x86_64-linux/<id>.so` for FMI 3.0.
//!
//! It also packs the test FMUs of `gdmi-quirky-fmu` ([`quirky_for_tests`]): one binary
//! under descriptions and resources that make it misbehave as vendor FMUs do.

mod archive;
mod quirky;

pub use archive::{repacked, zip_fmu};
pub use quirky::{pack_quirky, quirky_for_tests, QuirkyFmus};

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

/// How cargo's build of the FMU crates shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Progress {
    /// Quiet, its messages kept for the error (tests, a piped run).
    Quiet,
    /// cargo's own progress (its `Compiling` lines and bar) on this process's stderr,
    /// for a terminal: the first optimised build takes minutes.
    Shown,
}

/// Builds the shared libraries of `packages` with cargo into `target/fmu-build` and
/// returns the folder they are in.
fn build(packages: &[&str], release: bool, progress: Progress) -> Result<PathBuf, PackError> {
    let root = workspace_root();
    let target = root.join("target").join("fmu-build");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(&root)
        .arg("build")
        .arg("--target-dir")
        .arg(&target);
    for p in packages {
        cmd.args(["-p", p]);
    }
    if release {
        cmd.arg("--release");
    }
    let failed = match progress {
        Progress::Quiet => {
            let output = cmd.arg("--quiet").output().map_err(PackError::Cargo)?;
            (!output.status.success()).then(|| String::from_utf8_lossy(&output.stderr).into_owned())
        }
        Progress::Shown => {
            // cargo writes its progress and errors to stderr, which it shares.
            let status = cmd
                .stdout(std::process::Stdio::null())
                .status()
                .map_err(PackError::Cargo)?;
            (!status.success()).then(|| "(cargo's messages are above)".to_string())
        }
    };
    match failed {
        Some(messages) => Err(PackError::Build(messages)),
        None => Ok(target.join(if release { "release" } else { "debug" })),
    }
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

/// Builds every FMU crate and writes `<out>/<model_identifier>.fmu` for each; cargo
/// builds quietly.
pub fn pack_all(out: &Path, release: bool) -> Result<Vec<PathBuf>, PackError> {
    pack_all_showing(out, release, Progress::Quiet)
}

/// [`pack_all`], with cargo's build shown as `progress` says.
pub fn pack_all_showing(
    out: &Path,
    release: bool,
    progress: Progress,
) -> Result<Vec<PathBuf>, PackError> {
    let packages: Vec<&str> = FMUS.iter().map(|f| f.package).collect();
    let dir = build(&packages, release, progress)?;
    create_dir(out)?;
    FMUS.iter()
        .map(|f| {
            let path = out.join(format!("{}.fmu", f.model_identifier));
            zip_fmu(f, &library(&dir, f.package), &path)?;
            Ok(path)
        })
        .collect()
}

/// Why the FMUs for tests could not be packed: the message of the [`PackError`], kept
/// for every test of the process that asks.
#[derive(Clone, PartialEq, Eq, Error)]
#[error("{0}")]
pub struct TestFmusError(pub String);

impl From<PackError> for TestFmusError {
    fn from(e: PackError) -> Self {
        TestFmusError(e.to_string())
    }
}

/// As the message itself: what a test's `expect` shows.
impl std::fmt::Debug for TestFmusError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Debug::fmt(&self.0, f)
    }
}

/// The FMUs packed once per process into `target/fmus`, what tests use: optimised, as
/// the README's `gdmi-fmu-pack` builds them, so that the tests never leave slow debug
/// FMUs where the bundled specs find them (and after the README's command, cargo has
/// nothing left to build).
pub fn packed_for_tests() -> Result<&'static [PathBuf], TestFmusError> {
    static PACKED: OnceLock<Result<Vec<PathBuf>, TestFmusError>> = OnceLock::new();
    PACKED
        .get_or_init(|| {
            pack_all(&workspace_root().join("target").join("fmus"), true)
                .map_err(TestFmusError::from)
        })
        .as_ref()
        .map(|v| v.as_slice())
        .map_err(Clone::clone)
}

#[cfg(test)]
#[path = "lib_tests.rs"]
mod tests;
