//! The spec as written: serde structs that mirror the YAML, every one closed to unknown
//! fields. Nothing here is checked beyond types; `load` checks the rest.
//!
//! Tagged enums are avoided on purpose: serde buffers their contents and loses the line
//! and column of errors inside them, so `kind` is a plain field beside the others.

use crate::num::{Num, Pair};
use serde::Deserialize;
use std::collections::BTreeMap;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSpec {
    pub name: Option<String>,
    pub description: Option<String>,
    pub plant: RawPlant,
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

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PlantKind {
    Arm,
    Fmu,
    /// The built-in three-tank diagnosis plant (faults in, symptoms out).
    #[serde(rename = "three-tank")]
    ThreeTank,
    /// The built-in DC-motor diagnosis plant.
    #[serde(rename = "dc-motor")]
    DcMotor,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawPlant {
    pub kind: PlantKind,
    /// arm: link lengths, base first.
    pub links: Option<Vec<Num>>,
    /// arm: position of the base.
    pub base: Option<Pair>,
    /// arm: joints frozen from the start, by action name.
    pub frozen: Option<BTreeMap<String, Num>>,
    /// arm: a joint that freezes during a run.
    pub freeze: Option<RawFreeze>,
    /// arm: discs the `clearance` outcome measures the distance to.
    pub obstacles: Option<Vec<RawObstacle>>,
    /// fmu: the FMU file, relative to the spec's folder.
    pub path: Option<String>,
    /// fmu: start and stop time and communication step [s] (default: the FMU's default
    /// experiment, as FMPy takes it). three-tank, dc-motor: stop time and step of the
    /// scripted experiment (default: the built-in experiment's).
    pub start_time: Option<Num>,
    pub stop_time: Option<Num>,
    pub step: Option<Num>,
    /// fmu: wall-clock limit of one rollout [s].
    pub timeout: Option<Num>,
    /// fmu: how each rollout gets a clean instance: `auto` (reuse one when a reset is
    /// seen to work), `reuse`, `fresh`.
    pub reset: Option<RawReset>,
    /// fmu: input signals from a CSV file in FMPy's format, relative to the spec.
    pub input_file: Option<String>,
    /// fmu: values set before initialisation on every rollout (parameters, inputs).
    /// three-tank, dc-motor: constants and initial state, by the FMU's parameter names.
    pub set: Option<BTreeMap<String, Num>>,
    /// fmu, three-tank, dc-motor: inputs that follow a piecewise-constant schedule,
    /// `[[time, value], ...]` (three-tank, dc-motor: default, the built-in experiment).
    pub schedule: Option<BTreeMap<String, Vec<Pair>>>,
    /// fmu: the FMU variable each action component sets (default: its own name).
    pub bind: Option<BTreeMap<String, String>>,
    /// fmu: what each goal component reads (default: the final value of the variable of
    /// its own name). three-tank, dc-motor: symptoms beyond the built-in ones.
    pub outcomes: Option<BTreeMap<String, RawOutcome>>,
}

impl RawPlant {
    /// The fields only an arm plant takes, each with whether it is present: what the
    /// other plant kinds refuse.
    pub fn arm_fields(&self) -> [(bool, &'static str); 5] {
        [
            (self.links.is_some(), "links"),
            (self.base.is_some(), "base"),
            (self.frozen.is_some(), "frozen"),
            (self.freeze.is_some(), "freeze"),
            (self.obstacles.is_some(), "obstacles"),
        ]
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RawFeature {
    Final,
    At,
    Mean,
    Min,
    Max,
    Rms,
    Integral,
    Crossing,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RawDirection {
    Up,
    Down,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawOutcome {
    /// The FMU variable (default: the goal component's name).
    pub variable: Option<String>,
    /// Default `final`.
    pub feature: Option<RawFeature>,
    /// at: the time [s].
    pub time: Option<Num>,
    /// mean, min, max, rms, integral, crossing: the window [from, to] in s.
    pub window: Option<Pair>,
    /// crossing: the level, and which way (default up).
    pub threshold: Option<Num>,
    pub direction: Option<RawDirection>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawObstacle {
    pub center: Pair,
    pub radius: Num,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawFreeze {
    pub joint: String,
    pub after_calls: usize,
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

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RawReset {
    Auto,
    Reuse,
    Fresh,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawComponent {
    pub name: String,
    #[serde(default)]
    pub unit: String,
    pub range: Pair,
    pub encoding: Option<RawEncoding>,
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
