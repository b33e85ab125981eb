//! gdmi-diagnosis: fault diagnosis above gdmi-core (the seed's section 5): the faults are
//! the actions, the symptoms the goals. A diagnoser is trained on simulated fault scenarios under measurement noise
//! ([`train_diagnoser`]); [`Diagnoser::diagnose`] turns observed symptoms into ranked
//! fault candidates, ambiguity groups, per-cause fault probabilities and a detection
//! verdict; [`evaluate_scenarios`] scores it on sampled scenarios. Every simulation is a
//! counted plant call, gdmi-core's [`gdmi_core::method::counted_call`] through a
//! [`simulate::Simulator`].

pub mod diagnose;
pub mod metrics;
pub mod noise;
mod refine;
pub mod scenario;
pub mod simulate;
pub mod train;

#[cfg(test)]
mod budget_tests;
#[cfg(test)]
mod tests;

pub use diagnose::{Candidate, Diagnoser, Diagnosis};
pub use metrics::{evaluate_scenarios, run_scenarios, summarise, ScenarioMetrics, ScenarioRun};
pub use noise::NoiseModel;
pub use scenario::Scenario;
pub use train::{train_diagnoser, DiagnosisModel, DiagnosisSettings};
