//! gdmi-fmu: co-simulation FMUs (FMI 2.0 and 3.0) as gdmi plants.
//!
//! An [`Fmu`] is unpacked and imported once and shared by every worker; each worker makes
//! its own [`Instance`] (the `fmi` crate's instances are not `Send`) and reuses it with
//! a reset between rollouts once a reset has been seen to work ([`reset`]). A rollout
//! runs as FMPy's `simulateCS` runs one (`docs/fmu.md`), records output [`Trace`]s; the
//! outcome components are [`Feature`]s of those traces. A rollout that fails — an error
//! status, a non-finite output, a wall-clock limit — is a `PlantError` carrying what the
//! FMU logged, never a panic.

mod binary;
pub mod description;
mod import;
pub mod input;
mod instance;
mod logs;
pub mod plant;
pub mod reset;
pub mod simulate;
mod unpack;
pub mod value;

pub use binary::{platform_folder, set_library_probe, BinaryError};
pub use description::{Description, Dimension, FmiVersion, VariableInfo};
pub use features::{Direction, Feature, Window};
/// Features of traces are gdmi-core's, shared with the built-in diagnosis plants.
pub use gdmi_core::features;
pub use import::{Fmu, FmuError, Unpacked};
pub use input::{Input, InputError};
pub use instance::{CallError, Instance, Step};
pub use plant::{readable, schedulable, settable, BindError, FmuBinding, FmuPlantFactory, Outcome};
pub use reset::{ResetCheck, ResetMode};
pub use simulate::{
    to_csv, Column, Experiment, ExperimentError, RecordError, Recording, ResetPolicy, RunError,
    Runner, Schedule, Setup, StartValue, StartValueError, Trace,
};
pub use unpack::{MAX_ENTRIES, MAX_UNPACKED_BYTES};
pub use value::{python_float, NotSettable, ValueKind};
