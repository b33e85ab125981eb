//! The per-scenario rows of `gdmi evaluate --scenario-csv`: each scenario's true faults
//! beside what its diagnosis found, cause by cause.

use super::{top_error, true_set_weight, ScenarioRun};
use gdmi_core::encoding::Component;
use serde::Serialize;

/// One scenario of an evaluation and what its diagnosis found (the rows of
/// `gdmi evaluate --scenario-csv`, columns in this order). The diagnosis's fields are
/// `None` when the scenario's symptoms could not be simulated, the top candidate's when
/// there is none.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScenarioRecord {
    /// The scenario's index (its stream of the seed).
    pub scenario: usize,
    /// The true fault set: cause names joined by `+`, empty for the healthy machine.
    pub faults: String,
    pub detected: Option<bool>,
    /// The top candidate's fault set, as `faults`.
    pub top: Option<String>,
    pub top_weight: Option<f64>,
    /// The top candidate's χ² residual.
    pub top_residual: Option<f64>,
    /// The weight the diagnosis gives the true fault set.
    pub true_weight: Option<f64>,
    pub plant_calls: Option<usize>,
    /// Wall time of the diagnosis.
    pub latency_ms: Option<f64>,
    /// The top candidate's magnitude error: RMSE over the causes, % of their ranges.
    pub error_pct: Option<f64>,
    /// Each cause's true value and the top candidate's (physical units).
    #[serde(flatten)]
    pub causes: CauseValues,
}

/// Causes by name: the true value and the top candidate's, serialized as the entries
/// `name` and `name_top`.
#[derive(Debug, Clone, PartialEq)]
pub struct CauseValues(pub Vec<(String, f64, Option<f64>)>);

impl Serialize for CauseValues {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(2 * self.0.len()))?;
        for (name, value, top) in &self.0 {
            m.serialize_entry(name, value)?;
            m.serialize_entry(&format!("{name}_top"), top)?;
        }
        m.end()
    }
}

/// The [`ScenarioRecord`]s of `runs` (scenario `i` is `runs[i]`) on the causes `causes`.
pub fn scenario_records(causes: &[Component], runs: &[ScenarioRun]) -> Vec<ScenarioRecord> {
    let names = |set: &[usize]| {
        let names: Vec<&str> = set.iter().map(|&i| causes[i].name.as_str()).collect();
        names.join("+")
    };
    let rmse = |e: Vec<f64>| {
        let sq: f64 = e.iter().map(|e| e * e).sum();
        100.0 * (sq / causes.len() as f64).sqrt()
    };
    let record = |(i, (s, run)): (usize, &ScenarioRun)| {
        let d = run.as_ref().map(|(d, _)| d);
        let top = d.and_then(|d| d.candidates.first());
        let values = causes.iter().zip(&s.causes).enumerate();
        ScenarioRecord {
            scenario: i,
            faults: names(&s.faulty),
            detected: d.map(|d| d.detected),
            top: d.map(|_| top.map_or(String::new(), |t| names(&t.faulty))),
            top_weight: top.map(|t| t.weight),
            top_residual: top.map(|t| t.residual),
            true_weight: d.map(|d| true_set_weight(s, d)),
            plant_calls: d.map(|d| d.plant_calls),
            latency_ms: run.as_ref().map(|(_, ms)| *ms),
            error_pct: d.and_then(|d| top_error(causes, s, d)).map(rmse),
            causes: CauseValues(
                values
                    .map(|(k, (c, v))| (c.name.clone(), *v, top.map(|t| t.causes[k])))
                    .collect(),
            ),
        }
    };
    runs.iter().enumerate().map(record).collect()
}
