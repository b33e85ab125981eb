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
mod solver;
mod symptoms;
pub mod yaml;

pub use diagnosis::DiagnosisSpec;
pub use error::SpecError;
pub use fmu::FmuPlantInfo;
pub use load::{load, load_str, PlantBinding, Spec};
pub use model::{Model, TrainingInfo};
pub use plants::DiagnosisPlantInfo;
pub use symptoms::read_symptoms;
