//! gdmi-diagnosis: fault diagnosis above gdmi-core (the seed's section 5): the faults are
//! the actions, the symptoms the goals. A diagnoser is trained on simulated fault scenarios under measurement noise
//! ([`train_diagnoser`]); [`Diagnoser::diagnose`] turns observed symptoms into ranked
//! fault candidates, ambiguity groups, per-cause fault probabilities and a detection
//! verdict; [`evaluate_scenarios`] scores it on sampled scenarios. Every simulation is a
//! counted plant call, through the executor's [`gdmi_core::run::CountedPlant`] in a
//! [`simulate::Simulator`].

pub mod diagnose;
mod magnitudes;
pub mod metrics;
pub mod noise;
mod refine;
pub mod scenario;
pub mod simulate;
pub mod threshold;
pub mod train;

#[cfg(test)]
mod budget_tests;
#[cfg(test)]
mod model_check_tests;
#[cfg(test)]
mod neighbour_tests;
#[cfg(test)]
mod tests;
#[cfg(test)]
mod threshold_tests;

pub use diagnose::{Candidate, Diagnoser, Diagnosis};

/// Plant calls a diagnosis spends refining its candidates on the plant unless the spec
/// or the command says otherwise: the net's guess alone is several times less accurate
/// (docs/diagnosis.md), and a diagnosis of the shipped machines needs a median of about
/// 25 calls, 70 at most.
pub const DEFAULT_REFINE_CALLS: usize = 100;
/// How close to healthy refinement may bring a cause it holds faulty unless the spec's
/// `diagnosis.smallest_fault` says otherwise ([`Diagnoser::smallest_fault`]), as a
/// fraction of the way to the end of its range: small enough that a fault the data shows
/// at any size is fitted at that size, and above 0 so that a fault set stays itself (the
/// set without the cause is its own hypothesis). It was the scenario prior's smallest
/// magnitude (5 %) until issue 17: a detected fault below that came out as other causes,
/// often a large pair along a direction the symptoms cannot see (docs/diagnosis.md,
/// "Small faults").
pub const SMALLEST_FAULT: f64 = 1e-4;
pub use metrics::{
    by_band, evaluate_scenarios, run_observed, run_scenario_items, run_scenarios, summarise,
    BandMetrics, Prior, ScenarioMetrics, ScenarioRun,
};
pub use metrics::{scenario_records, CauseValues, ScenarioRecord};
pub use noise::NoiseModel;
pub use scenario::Scenario;
pub use train::{
    simulate_training, train_diagnoser, train_diagnoser_showing, train_on_simulated,
    DiagnosisModel, DiagnosisSettings, InvalidField, SimulatedScenario, TrainError, TrainProgress,
};
