//! gdmi-spec: a YAML spec becomes a validated, ready [`Spec`] in one place.
//!
//! Every error names the file, the line and column, the field, and what was expected
//! ([`SpecError`]). Nothing downstream re-reads the file or re-checks what is here.

mod components;
mod constraints;
mod diagnosis;
pub mod error;
mod evaluation;
mod goals;
mod learner;
pub mod limits;
mod load;
pub mod model;
mod named_files;
mod num;
mod plants;
mod raw;
mod sensors;
mod solver;
mod symptoms;
mod trace;
mod trace_faults;
pub mod yaml;

pub use diagnosis::DiagnosisSpec;
pub use error::{GoalError, ModelError, SpecError};
/// The arm of a `kind: arm` spec ([`PlantBinding::Arm`]), for those that draw it or
/// reason about its joints: the binary reaches the arm through the spec, not directly.
pub use gdmi_arm::{Arm, ArmConfig};
pub use gdmi_worker::Hello;
pub use load::{load, load_str, PlantStartError, Spec};
pub use model::{Model, TrainingInfo};
pub use named_files::files_named_by;
pub use plants::{
    host_plants_in_process, missing_fmu_hint, CommandPlantInfo, DiagnosisPlantInfo, FmuPlantInfo,
    LinearPlant, PlantBinding, PlantWorker, TraceReading,
};
pub use symptoms::read_symptoms;
pub use trace::{read_trace, GRID_JITTER};
pub use trace_faults::{read_faults, TracedFaults, FAULTS_FILE};
