//! One FMU, unpacked and imported once: shared by every worker, which each make their
//! own instance of it (and with the worker processes of an isolated plant, which link
//! to its folder).

use crate::binary::{self, Binary};
use crate::description::{minimal_for_fmi_crate, reduced_for_fmi_crate, Description, FmiVersion};
use crate::logs;
use fmi::schema::traits::FmiModelDescription as _;
use fmi::traits::FmiImport;
use std::path::{Path, PathBuf};

/// Why an FMU could not be opened.
#[derive(Debug, thiserror::Error)]
pub enum FmuError {
    #[error("{path}: {message}")]
    Open { path: PathBuf, message: String },
}

/// An FMU unpacked and its model description read, nothing loaded: what `gdmi fmu
/// info` shows of any FMU, co-simulation or not.
pub struct Unpacked {
    dir: gdmi_temp::Dir,
    pub description: Description,
    /// The model description's text, decoded.
    pub xml: String,
}

impl Unpacked {
    /// Unpacks the FMU at `path` within the limits of `unpack.rs` (or links to the
    /// folder a parent process unpacked it in) and reads its model description.
    pub fn new(path: &Path) -> Result<Self, FmuError> {
        let err = |message: String| FmuError::Open {
            path: path.to_path_buf(),
            message,
        };
        let dir = crate::unpack::unpack(path).map_err(|e| err(e.0))?;
        let bytes = std::fs::read(dir.path().join("modelDescription.xml"))
            .map_err(|e| err(format!("no readable modelDescription.xml: {e}")))?;
        let xml = crate::description::decode(&bytes).map_err(|e| err(e.to_string()))?;
        let description = Description::parse(&xml).map_err(|e| err(e.to_string()))?;
        Ok(Unpacked {
            dir,
            description,
            xml,
        })
    }

    /// The folder the FMU is unpacked in.
    pub fn dir(&self) -> &Path {
        self.dir.path()
    }
}

/// The `fmi` crate's import of one FMI version.
pub(crate) enum Import {
    V2(fmi::fmi2::import::Fmi2Import),
    V3(fmi::fmi3::import::Fmi3Import),
}

/// An FMU file, unpacked into a temporary folder that lives as long as this value.
pub struct Fmu {
    pub path: PathBuf,
    pub description: Description,
    pub(crate) import: Import,
    /// The `fmi` crate refused the model description as written, and was given it with
    /// the parts it cannot read removed (see [`reduced_for_fmi_crate`]), or only what
    /// instantiation needs ([`minimal_for_fmi_crate`]).
    pub reduced_description: bool,
    /// The co-simulation library, loaded and checked.
    pub binary: Binary,
    /// Held around every instance's life when the FMU can be instantiated only once per
    /// process, so that workers take turns.
    pub(crate) exclusive: std::sync::Mutex<()>,
    /// The lock of the unpacked folder (see gdmi-temp), let go after the import, which
    /// removes the folder.
    _lock: gdmi_temp::Lock,
}

impl Fmu {
    /// Unpacks and imports the FMU at `path`. It must offer co-simulation.
    pub fn open(path: &Path) -> Result<Self, FmuError> {
        Fmu::load(path, Unpacked::new(path)?)
    }

    /// Imports the FMU at `path`, already unpacked. It must offer co-simulation.
    pub fn load(path: &Path, unpacked: Unpacked) -> Result<Self, FmuError> {
        logs::install();
        let err = |message: String| FmuError::Open {
            path: path.to_path_buf(),
            message,
        };
        let Unpacked {
            dir,
            description,
            xml,
        } = unpacked;
        let (dir, lock) = dir.into_parts();
        if description.co_simulation.is_none() {
            let offers = description.interfaces().join(", ");
            let why = if description.scheduled_execution.is_some() {
                "; its clocks must be activated by the importer (scheduled execution), which gdmi does not do"
            } else if description.model_exchange.is_some() {
                "; gdmi runs co-simulation FMUs, whose own solver steps them (model exchange needs the importer's)"
            } else {
                ""
            };
            return Err(err(format!(
                "the FMU offers no co-simulation interface (it offers: {}){why}",
                if offers.is_empty() {
                    "none".to_string()
                } else {
                    offers
                }
            )));
        }
        // What the `fmi` crate's strict parser accepts: the file, or the file without
        // what it cannot read.
        let accepted = |x: &str| match description.fmi_version {
            FmiVersion::V2 => x.parse::<fmi::fmi2::schema::Fmi2ModelDescription>().is_ok(),
            FmiVersion::V3 => fmi::fmi3::schema::Fmi3ModelDescription::deserialize(x).is_ok(),
        };
        let (xml, reduced_description) = if accepted(&xml) {
            (xml, false)
        } else {
            let reduced = reduced_for_fmi_crate(&xml, description.fmi_version);
            if accepted(&reduced) {
                (reduced, true)
            } else {
                (minimal_for_fmi_crate(&description), true)
            }
        };
        let binary = binary::load(dir.path(), &description).map_err(|e| err(e.0))?;
        if description.fmi_version == FmiVersion::V3 {
            link_resources_without_separator(dir.path());
        }
        let import = match description.fmi_version {
            FmiVersion::V2 => fmi::fmi2::import::Fmi2Import::new(dir, &xml).map(Import::V2),
            FmiVersion::V3 => fmi::fmi3::import::Fmi3Import::new(dir, &xml).map(Import::V3),
        }
        .map_err(|e| {
            err(format!(
                "the fmi crate cannot read the model description: {e}"
            ))
        })?;
        Ok(Fmu {
            path: path.to_path_buf(),
            description,
            import,
            reduced_description,
            binary,
            exclusive: std::sync::Mutex::new(()),
            _lock: lock,
        })
    }
}

impl Fmu {
    /// Whether the library has the FMI function `name` (every function gdmi cannot do
    /// without was checked when the FMU was opened).
    pub fn has_function(&self, name: &str) -> bool {
        !self.binary.missing.contains(name)
    }

    /// The folder the FMU was unpacked into.
    pub fn unpacked_dir(&self) -> &Path {
        match &self.import {
            Import::V2(i) => i.archive_path(),
            Import::V3(i) => i.archive_path(),
        }
    }

    /// The environment that hands this FMU, as unpacked, to a child process that opens
    /// the same file: it links to this folder instead of unpacking the archive again.
    /// This value must outlive the child.
    pub fn shared_env(&self) -> Vec<(std::ffi::OsString, std::ffi::OsString)> {
        crate::unpack::shared_env(&self.path, self.unpacked_dir())
    }
}

/// The `fmi` crate 0.8 hands FMI 3.0 instances the resources path without the trailing
/// separator the standard promises, so an FMU that appends a file name to it looks for
/// `.../resourcesNAME`. We make those names exist: a link beside `resources/` for each
/// of its entries.
fn link_resources_without_separator(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir.join("resources")) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name();
        let link = dir.join(format!("resources{}", name.to_string_lossy()));
        if link.exists() {
            continue;
        }
        #[cfg(unix)]
        let _ = std::os::unix::fs::symlink(Path::new("resources").join(&name), &link);
        #[cfg(not(unix))]
        let _ = std::fs::copy(e.path(), &link);
    }
}
