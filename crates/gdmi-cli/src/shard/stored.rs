//! What a results file holds of each finished item, every number as it was computed:
//! a goal's result, a diagnosed scenario, a simulated training scenario.

use super::file::Line;
use gdmi_core::{GoalOutcome, GoalResult};
use gdmi_diagnosis::{Candidate, Diagnosis, Scenario, ScenarioRun, SimulatedScenario};
use serde::{Deserialize, Serialize};
use std::sync::Mutex;

/// A number as it was computed: finite ones as JSON numbers (read back to the bit),
/// others as the strings `NaN`, `inf`, `-inf`.
#[derive(Debug, Clone, Copy)]
pub struct Num(f64);

impl Serialize for Num {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let x = self.0;
        if x.is_finite() {
            s.serialize_f64(x)
        } else if x.is_nan() {
            s.serialize_str("NaN")
        } else if x > 0.0 {
            s.serialize_str("inf")
        } else {
            s.serialize_str("-inf")
        }
    }
}

impl<'de> Deserialize<'de> for Num {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        #[derive(Deserialize)]
        #[serde(untagged)]
        enum Repr {
            N(f64),
            S(String),
        }
        match Repr::deserialize(d)? {
            Repr::N(x) => Ok(Num(x)),
            Repr::S(s) => match s.as_str() {
                "NaN" => Ok(Num(f64::NAN)),
                "inf" => Ok(Num(f64::INFINITY)),
                "-inf" => Ok(Num(f64::NEG_INFINITY)),
                _ => Err(serde::de::Error::custom(format!(
                    "`{s}` is not a number (expected a number, NaN, inf or -inf)"
                ))),
            },
        }
    }
}

fn nums(v: &[f64]) -> Vec<Num> {
    v.iter().copied().map(Num).collect()
}

fn floats(v: Vec<Num>) -> Vec<f64> {
    v.into_iter().map(|n| n.0).collect()
}

/// A goal's result as stored: everything [`GoalResult`] holds.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StoredResult {
    goal: Vec<Num>,
    outcome: GoalOutcome,
    plant_calls: usize,
    error: Num,
    action: Vec<Num>,
    reached_outcome: Vec<Num>,
    extras: Vec<(String, usize)>,
}

/// A counter's name as a `&'static str`, as methods name theirs: each distinct name is
/// kept once for the process.
fn intern(name: String) -> &'static str {
    static NAMES: Mutex<Vec<&'static str>> = Mutex::new(Vec::new());
    let mut names = NAMES.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(n) = names.iter().find(|n| **n == name) {
        return n;
    }
    let leaked: &'static str = Box::leak(name.into_boxed_str());
    names.push(leaked);
    leaked
}

impl StoredResult {
    pub(super) fn of(r: &GoalResult) -> Self {
        StoredResult {
            goal: nums(&r.goal),
            outcome: r.outcome.clone(),
            plant_calls: r.plant_calls,
            error: Num(r.error),
            action: nums(&r.action),
            reached_outcome: nums(&r.reached_outcome),
            extras: r
                .extras
                .0
                .iter()
                .map(|(k, v)| (k.to_string(), *v))
                .collect(),
        }
    }

    pub(super) fn into_result(self) -> GoalResult {
        GoalResult {
            goal: floats(self.goal),
            outcome: self.outcome,
            plant_calls: self.plant_calls,
            error: self.error.0,
            action: floats(self.action),
            reached_outcome: floats(self.reached_outcome),
            extras: gdmi_core::Extras(
                self.extras
                    .into_iter()
                    .map(|(k, v)| (intern(k), v))
                    .collect(),
            ),
        }
    }
}

fn num_opt(x: Option<f64>) -> Option<Num> {
    x.map(Num)
}

/// A scenario as stored.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StoredScenario {
    causes: Vec<Num>,
    faulty: Vec<usize>,
}

impl StoredScenario {
    fn of(s: &Scenario) -> Self {
        StoredScenario {
            causes: nums(&s.causes),
            faulty: s.faulty.clone(),
        }
    }

    fn into_scenario(self) -> Scenario {
        Scenario {
            causes: floats(self.causes),
            faulty: self.faulty,
        }
    }
}

/// A candidate as stored.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct StoredCandidate {
    faulty: Vec<usize>,
    causes: Vec<Num>,
    weight: Num,
    residual: Num,
    plant_calls: usize,
    predicted: bool,
}

/// A diagnosis as stored.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StoredDiagnosis {
    detected: bool,
    statistic: Num,
    threshold: Num,
    candidates: Vec<StoredCandidate>,
    ambiguity_groups: Vec<Vec<usize>>,
    health: Vec<Num>,
    plant_calls: usize,
    fits: Option<bool>,
    fit_threshold: Option<Num>,
    latency_ms: Num,
}

impl StoredDiagnosis {
    fn of(d: &Diagnosis, latency_ms: f64) -> Self {
        StoredDiagnosis {
            detected: d.detected,
            statistic: Num(d.statistic),
            threshold: Num(d.threshold),
            candidates: d
                .candidates
                .iter()
                .map(|c| StoredCandidate {
                    faulty: c.faulty.clone(),
                    causes: nums(&c.causes),
                    weight: Num(c.weight),
                    residual: Num(c.residual),
                    plant_calls: c.plant_calls,
                    predicted: c.predicted,
                })
                .collect(),
            ambiguity_groups: d.ambiguity_groups.clone(),
            health: nums(&d.health),
            plant_calls: d.plant_calls,
            fits: d.fits,
            fit_threshold: num_opt(d.fit_threshold),
            latency_ms: Num(latency_ms),
        }
    }

    fn into_diagnosis(self) -> (Diagnosis, f64) {
        let d = Diagnosis {
            detected: self.detected,
            statistic: self.statistic.0,
            threshold: self.threshold.0,
            candidates: self
                .candidates
                .into_iter()
                .map(|c| Candidate {
                    faulty: c.faulty,
                    causes: floats(c.causes),
                    weight: c.weight.0,
                    residual: c.residual.0,
                    plant_calls: c.plant_calls,
                    predicted: c.predicted,
                })
                .collect(),
            ambiguity_groups: self.ambiguity_groups,
            health: floats(self.health),
            plant_calls: self.plant_calls,
            fits: self.fits,
            fit_threshold: self.fit_threshold.map(|n| n.0),
        };
        (d, self.latency_ms.0)
    }
}

/// One finished item of a run, as read back.
#[derive(Debug, Clone)]
pub enum Item {
    Goal(GoalResult),
    Scenario(ScenarioRun),
    Simulated(SimulatedScenario),
    /// An experiment's job, its record as the experiment wrote it.
    Job(serde_json::Value),
}

/// An item a run records as it finishes: its line, and itself read back from a file.
pub trait Record: Clone + Send + Sync + Sized {
    /// The line of item `item` (under `key`, a goal's method), `None` for an item that
    /// must not be recorded (a goal cut short by Ctrl-C).
    fn line(&self, key: &str, item: usize) -> Option<Line>;
    fn of_item(item: &Item) -> Option<&Self>;
    /// Whether the plant failed on the item (its goal `plant_failed`, its scenario not
    /// simulated): an item read back from a file counts for the exit code as it did in
    /// the run that made it.
    fn plant_failed(&self) -> bool;
}

impl Item {
    pub fn plant_failed(&self) -> bool {
        match self {
            Item::Goal(r) => r.plant_failed(),
            Item::Scenario(r) => r.plant_failed(),
            Item::Simulated(r) => r.plant_failed(),
            // A failed leg is in the record; the experiment's report counts it.
            Item::Job(_) => false,
        }
    }
}

impl Record for GoalResult {
    fn line(&self, key: &str, item: usize) -> Option<Line> {
        (!matches!(self.outcome, GoalOutcome::Interrupted)).then(|| Line::Goal {
            method: key.to_string(),
            item,
            result: StoredResult::of(self),
        })
    }

    fn of_item(item: &Item) -> Option<&Self> {
        match item {
            Item::Goal(r) => Some(r),
            _ => None,
        }
    }

    fn plant_failed(&self) -> bool {
        matches!(self.outcome, GoalOutcome::PlantFailed { .. })
    }
}

impl Record for ScenarioRun {
    fn line(&self, _key: &str, item: usize) -> Option<Line> {
        Some(Line::Scenario {
            item,
            scenario: StoredScenario::of(&self.0),
            diagnosis: self.1.as_ref().map(|(d, ms)| StoredDiagnosis::of(d, *ms)),
        })
    }

    fn of_item(item: &Item) -> Option<&Self> {
        match item {
            Item::Scenario(r) => Some(r),
            _ => None,
        }
    }

    fn plant_failed(&self) -> bool {
        self.1.is_none()
    }
}

impl Record for SimulatedScenario {
    fn line(&self, _key: &str, item: usize) -> Option<Line> {
        Some(Line::Simulated {
            item,
            calls: self.calls,
            scenario: self.simulated.as_ref().map(|(s, _)| StoredScenario::of(s)),
            symptoms: self.simulated.as_ref().map(|(_, y)| nums(y)),
        })
    }

    fn of_item(item: &Item) -> Option<&Self> {
        match item {
            Item::Simulated(r) => Some(r),
            _ => None,
        }
    }

    fn plant_failed(&self) -> bool {
        self.simulated.is_none() && self.calls > 0
    }
}

/// The item a line holds, and the key it is under (a goal's method; empty otherwise);
/// `None` for the lines that hold none.
pub(super) fn item_of(line: Line) -> Option<(String, usize, Item)> {
    match line {
        Line::Goal {
            method,
            item,
            result,
        } => Some((method, item, Item::Goal(result.into_result()))),
        Line::Scenario {
            item,
            scenario,
            diagnosis,
        } => Some((
            String::new(),
            item,
            Item::Scenario((
                scenario.into_scenario(),
                diagnosis.map(StoredDiagnosis::into_diagnosis),
            )),
        )),
        Line::Simulated {
            item,
            calls,
            scenario,
            symptoms,
        } => {
            let simulated = match (scenario, symptoms) {
                (Some(s), Some(y)) => Some((s.into_scenario(), floats(y))),
                _ => None,
            };
            Some((
                String::new(),
                item,
                Item::Simulated(SimulatedScenario { calls, simulated }),
            ))
        }
        Line::Job { item, record } => Some((String::new(), item, Item::Job(record))),
        _ => None,
    }
}
