//! gdmi-spec: a YAML spec becomes a validated, ready [`Spec`] in one place.
//!
//! Every error names the file, the line and column, the field, and what was expected
//! ([`SpecError`]). Nothing downstream re-reads the file or re-checks what is here.

mod constraints;
mod diagnosis;
pub mod error;
mod fmu;
mod load;
pub mod model;
mod num;
mod plants;
mod raw;
mod symptoms;
pub mod yaml;

pub use diagnosis::DiagnosisSpec;
pub use error::SpecError;
pub use fmu::FmuPlantInfo;
/// The arm of a `kind: arm` spec ([`PlantBinding::Arm`]), for those that draw it or
/// reason about its joints: the binary reaches the arm through the spec, not directly.
pub use gdmi_arm::{Arm, ArmConfig};
pub use load::{load, load_str, PlantBinding, Spec};
pub use model::{Model, TrainingInfo};
pub use plants::DiagnosisPlantInfo;
pub use symptoms::read_symptoms;
