//! The test FMUs of `gdmi-quirky-fmu`: one binary under descriptions and resources that
//! make it misbehave as vendor FMUs do.

use crate::archive::{binary_entry, write_archive};
use crate::{build, create_dir, library, workspace_root, PackError, TestFmusError};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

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
    let library = library(
        &build(&[QUIRKY_PACKAGE], release, crate::Progress::Quiet)?,
        QUIRKY_PACKAGE,
    );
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

/// The quirky test FMUs packed once per process into `target/test-fmus/quirky` (debug
/// build).
pub fn quirky_for_tests() -> Result<&'static QuirkyFmus, TestFmusError> {
    static PACKED: OnceLock<Result<QuirkyFmus, TestFmusError>> = OnceLock::new();
    PACKED
        .get_or_init(|| {
            let out = workspace_root()
                .join("target")
                .join("test-fmus")
                .join("quirky");
            pack_quirky(&out, false).map_err(TestFmusError::from)
        })
        .as_ref()
        .map_err(Clone::clone)
}
