//! The black box: a plant maps an action to an outcome, forward only.

use thiserror::Error;

/// Why a plant call produced no usable outcome. A failed call is still a counted call.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PlantError {
    /// The simulator reported an error (an FMU error status, an unreachable command, ...).
    #[error("plant failed: {0}")]
    Failed(String),
    /// The outcome holds NaN or an infinity in component `component`.
    #[error("plant returned a non-finite outcome ({value}) in component {component}")]
    NonFinite { component: usize, value: f64 },
    /// The call did not finish within its wall-clock limit.
    #[error("plant call exceeded its time limit of {seconds} s")]
    Timeout { seconds: f64 },
    /// The process was asked to stop (Ctrl-C) before this call: it never reached the
    /// plant, and is not counted.
    #[error("interrupted before this plant call (the run was asked to stop)")]
    Interrupted,
}

/// A forward-only simulator. `execute` is the one plant call that every method counts.
///
/// Actions and outcomes are in physical units, in the order of the problem's components.
pub trait Plant: Send {
    /// Number of action components the plant takes.
    fn action_dim(&self) -> usize;
    /// Number of outcome components the plant writes.
    fn outcome_dim(&self) -> usize;
    /// Run the plant once on `action`, writing the outcome.
    fn execute(&mut self, action: &[f64], outcome: &mut [f64]) -> Result<(), PlantError>;
    /// Width of the present state S the plant can report (0 when it has none).
    fn state_dim(&self) -> usize {
        0
    }
    /// The present state S, already coded for a network input (roughly within [-1, 1]).
    fn state(&self, _state: &mut [f64]) {}
    /// Return to the plant's initial condition, so that one instance serves many runs.
    fn reset(&mut self) {}
    /// What the plant printed or logged during its last call (a worker's stdout and
    /// stderr, an FMU's log messages), taken once; `None` when it said nothing or keeps
    /// no log.
    fn take_log(&mut self) -> Option<String> {
        None
    }
}

/// Builds plants: one per rayon worker, so that plants need only be `Send`.
pub trait PlantFactory: Send + Sync {
    /// A short description for messages ("arm with 3 links").
    fn describe(&self) -> String;
    /// Everything that makes this plant behave as it does (geometry, parameters, the
    /// model file's identity), as text: a learner trained on one plant is refused on a
    /// plant with another fingerprint.
    fn fingerprint(&self) -> String {
        self.describe()
    }
    /// A fresh plant in its initial condition.
    fn build(&self) -> Result<Box<dyn Plant>, PlantError>;
}

/// Checks an outcome for NaN and infinities: a plant's non-finite output is a failed call.
pub fn check_finite(outcome: &[f64]) -> Result<(), PlantError> {
    match outcome.iter().position(|v| !v.is_finite()) {
        Some(component) => Err(PlantError::NonFinite {
            component,
            value: outcome[component],
        }),
        None => Ok(()),
    }
}
