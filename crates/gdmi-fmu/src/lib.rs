//! gdmi-fmu: co-simulation FMUs (FMI 2.0 and 3.0) as gdmi plants.
//!
//! An [`Fmu`] is unpacked and imported once and shared by every worker; each worker makes
//! its own [`Instance`] (the `fmi` crate's instances are not `Send`) and reuses it with
//! a reset between rollouts. A rollout sets parameters and inputs before initialisation,
//! steps from start to stop in communication steps and records output [`Trace`]s; the
//! outcome components are [`Feature`]s of those traces. A rollout that fails — an error
//! status, a non-finite output, a wall-clock limit — is a `PlantError` carrying what the
//! FMU logged, never a panic.

pub mod description;
mod import;
mod instance;
mod logs;
pub mod plant;
pub mod simulate;

pub use description::{Description, FmiVersion, VariableInfo};
pub use features::{Direction, Feature, Window};
/// Features of traces are gdmi-core's, shared with the built-in diagnosis plants.
pub use gdmi_core::features;
pub use import::{Fmu, FmuError};
pub use instance::{CallError, Instance};
pub use plant::{readable, schedulable, settable, BindError, FmuBinding, FmuPlantFactory, Outcome};
pub use simulate::{python_float, to_csv, Experiment, RunError, Runner, Schedule, Trace};
