//! The spec as written: serde structs that mirror the YAML, every one closed to unknown
//! fields. Nothing here is checked beyond types; `load` checks the rest.
//!
//! Tagged enums are avoided on purpose: serde buffers their contents and loses the line
//! and column of errors inside them. So `plant:` is read twice: here for its `kind`, then
//! by that kind's module as its own closed struct (`plants/`).

use crate::num::{Num, Pair};
use crate::plants::PlantKind;
use serde::Deserialize;
use std::collections::BTreeMap;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSpec {
    pub name: Option<String>,
    pub description: Option<String>,
    pub plant: PlantHead,
    pub actions: Vec<RawComponent>,
    pub goal: Vec<RawGoalComponent>,
    #[serde(default)]
    pub learner: RawLearner,
    #[serde(default)]
    pub solver: RawSolver,
    pub goals: Option<Vec<BTreeMap<String, Num>>>,
    #[serde(default)]
    pub evaluation: RawEvaluation,
    /// Linear constraints on the actions (checked in `constraints.rs`).
    pub constraints: Option<Vec<crate::constraints::RawConstraint>>,
    pub diagnosis: Option<crate::diagnosis::RawDiagnosis>,
}

/// `plant:` as far as the spec as a whole reads it: its `kind`. The kind's own module
/// reads the rest of the subtree (`plants/`), closed to the fields of other kinds.
#[derive(Debug, Deserialize)]
#[serde(expecting = "a mapping of the plant's fields (`kind` and that kind's own)")]
pub struct PlantHead {
    pub kind: PlantKind,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RawEncoding {
    Linear,
    Angle,
    Sincos,
    Log,
    /// Linear for the network, rounded to the nearest whole number (halves away from
    /// zero) before the plant gets it: an FMU's Integer or Enumeration variable.
    Integer,
    /// `integer` on the range [0, 1]: an FMU's Boolean variable.
    Boolean,
}

impl RawEncoding {
    /// `integer` or `boolean`: rounded before an FMU gets the value.
    pub fn is_rounded(self) -> bool {
        matches!(self, RawEncoding::Integer | RawEncoding::Boolean)
    }
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawComponent {
    pub name: String,
    #[serde(default)]
    pub unit: String,
    pub range: Pair,
    pub encoding: Option<RawEncoding>,
    /// Diagnosis specs: the cause's healthy value (default 0, or the range's end
    /// nearest 0).
    pub healthy: Option<Num>,
    /// The action's weight in `gdmi`'s pull toward home (`posture`); default 1.
    pub posture_weight: Option<Num>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawGoalComponent {
    pub name: String,
    #[serde(default)]
    pub unit: String,
    pub range: Pair,
    pub encoding: Option<RawEncoding>,
    /// Required of a target; the slack of a one-sided bound (default 0).
    pub tolerance: Option<Num>,
    /// A one-sided component: the outcome at least (`min`) or at most (`max`) this.
    pub min: Option<Num>,
    pub max: Option<Num>,
    /// Diagnosis specs: the measurement noise's standard deviation, in the unit.
    pub noise: Option<Num>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RawActivation {
    Tanh,
    Sigmoid,
    Linear,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LearnerKind {
    Mlp,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawLearner {
    pub kind: Option<LearnerKind>,
    pub hidden: Option<Vec<usize>>,
    pub activation: Option<RawActivation>,
    pub output: Option<RawActivation>,
    pub init_scale: Option<Num>,
    pub state_input: Option<bool>,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSolver {
    pub method: Option<String>,
    pub max_calls: Option<usize>,
    pub seed: Option<u64>,
    /// The method's settings, checked against `method` by the method itself.
    pub settings: Option<serde_yaml::Mapping>,
    // The seed loop's settings, once fields of `solver:` itself: read only to say
    // where they go now.
    pub learning_rate: Option<serde_yaml::Value>,
    pub stuck: Option<serde_yaml::Value>,
    pub perturbation: Option<serde_yaml::Value>,
    pub patience: Option<serde_yaml::Value>,
    pub jolt: Option<serde_yaml::Value>,
}

impl RawSolver {
    /// Which of the old fields are present, in the order of `solver::MOVED`.
    pub fn moved(&self) -> [bool; 5] {
        [
            self.learning_rate.is_some(),
            self.stuck.is_some(),
            self.perturbation.is_some(),
            self.patience.is_some(),
            self.jolt.is_some(),
        ]
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SampleKind {
    Actions,
    Disk,
    Box,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawEvaluation {
    pub goals: Option<usize>,
    pub sample: Option<RawSample>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSample {
    pub kind: SampleKind,
    /// disk: the centre (default: the arm's base, or the origin).
    pub center: Option<Pair>,
    /// disk: inner and outer radius (default: the arm's workspace).
    pub radius: Option<Pair>,
}
