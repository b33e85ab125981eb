//! The settings a diagnoser is trained and reports with, and how a budget of plant
//! calls bounds them (the healthy machine and the sensitivity probes come first).

use serde::{Deserialize, Serialize};

/// How a diagnoser is trained and how it reports.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DiagnosisSettings {
    /// Simulated fault scenarios to learn from (plant calls; the healthy machine and the
    /// sensitivity probes add `1 + 3·causes` more).
    pub scenarios: usize,
    /// Passes over the scenarios, each under a fresh draw of the noise.
    pub epochs: usize,
    /// Pairs per Adam step.
    pub batch: usize,
    /// Adam's step size.
    pub learning_rate: f64,
    /// Hidden layers of the diagnoser's net.
    pub hidden: Vec<usize>,
    /// Probability that healthy symptoms are reported as a detected fault.
    pub false_alarm: f64,
    /// Candidates reported per diagnosis.
    pub candidates: usize,
    /// Two causes form an ambiguity group when, at half their range, the symptoms of one
    /// lie within this many noise standard deviations of those of the other at some
    /// magnitude.
    pub ambiguity: f64,
}

impl Default for DiagnosisSettings {
    fn default() -> Self {
        DiagnosisSettings {
            scenarios: 9_000,
            epochs: 60,
            batch: 32,
            learning_rate: 1e-3,
            hidden: vec![64, 64],
            false_alarm: 0.01,
            candidates: 5,
            ambiguity: 3.0,
        }
    }
}

/// The training budget [plant calls] when the user gives none (`gdmi diagnose` and
/// `gdmi evaluate --scenarios` without a model).
pub const DEFAULT_TRAINING_CALLS: usize = 10_000;

/// A training budget that leaves no plant call for a fault scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("a budget of {calls} plant calls leaves no fault scenario to train on: the healthy machine and the sensitivity probes take {overhead}")]
pub struct BudgetTooSmall {
    pub calls: usize,
    pub overhead: usize,
}

impl DiagnosisSettings {
    /// Plant calls training spends besides the scenarios on a machine of `causes`
    /// causes: the healthy machine and three sensitivity probes per cause.
    pub fn overhead(causes: usize) -> usize {
        1 + 3 * causes
    }

    /// These settings with no more scenarios than a budget of `calls` plant calls pays
    /// for on a machine of `causes` causes.
    pub fn within_budget(&self, calls: usize, causes: usize) -> Result<Self, BudgetTooSmall> {
        let overhead = Self::overhead(causes);
        if calls <= overhead {
            return Err(BudgetTooSmall { calls, overhead });
        }
        Ok(DiagnosisSettings {
            scenarios: self.scenarios.min(calls - overhead),
            ..self.clone()
        })
    }
}
