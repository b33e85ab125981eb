//! An FMU as a gdmi plant: the actions set variables before initialisation, one run,
//! the outcome components are features of the recorded outputs.

use crate::description::{Description, VariableInfo};
use crate::features::Feature;
use crate::import::Fmu;
use crate::input::Input;
use crate::reset::{ResetCheck, ResetMode};
use crate::simulate::{Experiment, Recording, RunError, Runner, Schedule, Setup, StartValue};
use crate::value::ValueKind;
use gdmi_core::{plant::check_finite, Plant, PlantError, PlantFactory};
use std::sync::Arc;
use std::time::Duration;

/// Why a variable cannot be bound as asked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BindError {
    #[error("the FMU has no variable `{name}`; the closest names are {}", .closest.join(", "))]
    Unknown { name: String, closest: Vec<String> },
    #[error("`{name}` is of type {type_name}; gdmi binds numbers and Booleans (Real, Integer, Boolean, Enumeration; FMI 3.0's floats, integers and Boolean)")]
    NotNumeric { name: String, type_name: String },
    #[error("`{name}` is an array variable; gdmi binds scalars")]
    Array { name: String },
    #[error("the FMU's library has no {function}, which `{name}` ({kind}) needs")]
    MissingFunction {
        name: String,
        kind: ValueKind,
        function: &'static str,
    },
    #[error("`{name}` has causality `{causality}` and variability `{variability}`: it cannot be set; actions and fixed values set parameters (fixed or tunable) and inputs")]
    NotSettable {
        name: String,
        causality: String,
        variability: String,
    },
    #[error("`{name}` has causality `{causality}`: outcomes read outputs and local variables")]
    NotReadable { name: String, causality: String },
    #[error("`{name}` has causality `{causality}`: only inputs follow a schedule")]
    NotAnInput { name: String, causality: String },
    #[error("`{name}` is of type {type_name}; a schedule drives real inputs (an input file drives any type)")]
    ScheduleNotReal { name: String, type_name: String },
    #[error("{0}")]
    Record(#[from] crate::simulate::RecordError),
}

fn find<'a>(d: &'a Description, name: &str) -> Result<&'a VariableInfo, BindError> {
    let v = d.variable(name).ok_or_else(|| BindError::Unknown {
        name: name.to_string(),
        closest: d.suggestions(name),
    })?;
    if !v.is_numeric() {
        return Err(BindError::NotNumeric {
            name: name.to_string(),
            type_name: v.type_name.clone(),
        });
    }
    if !v.dimensions.is_empty() {
        return Err(BindError::Array {
            name: name.to_string(),
        });
    }
    Ok(v)
}

/// The variable `name`, if an action or a fixed value may set it before initialisation.
pub fn settable<'a>(d: &'a Description, name: &str) -> Result<&'a VariableInfo, BindError> {
    let v = find(d, name)?;
    let ok = match v.causality.as_str() {
        "input" => true,
        "parameter" => matches!(v.variability.as_str(), "fixed" | "tunable"),
        _ => false,
    } && (v.settable_when_instantiated() || v.settable_in_initialization());
    if ok {
        Ok(v)
    } else {
        Err(BindError::NotSettable {
            name: name.to_string(),
            causality: v.causality.clone(),
            variability: v.variability.clone(),
        })
    }
}

/// The variable `name`, if an outcome may read it.
pub fn readable<'a>(d: &'a Description, name: &str) -> Result<&'a VariableInfo, BindError> {
    let v = find(d, name)?;
    if matches!(v.causality.as_str(), "output" | "local") {
        Ok(v)
    } else {
        Err(BindError::NotReadable {
            name: name.to_string(),
            causality: v.causality.clone(),
        })
    }
}

/// The variable `name`, if it may follow a schedule during a run (an input).
pub fn schedulable<'a>(d: &'a Description, name: &str) -> Result<&'a VariableInfo, BindError> {
    let v = settable(d, name)?;
    if v.causality != "input" {
        Err(BindError::NotAnInput {
            name: name.to_string(),
            causality: v.causality.clone(),
        })
    } else if !v.is_real() {
        Err(BindError::ScheduleNotReal {
            name: name.to_string(),
            type_name: v.type_name.clone(),
        })
    } else {
        Ok(v)
    }
}

/// An outcome component: a feature of one variable's trace.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    pub variable: String,
    pub feature: Feature,
}

/// How a spec binds an FMU, with names; checked by [`FmuPlantFactory::new`].
#[derive(Clone)]
pub struct FmuBinding {
    pub fmu: Arc<Fmu>,
    pub experiment: Experiment,
    /// Values set before initialisation on every run.
    pub fixed: Vec<(String, f64)>,
    /// The variable each action component sets, in order.
    pub actions: Vec<String>,
    /// The outcome components, in order.
    pub outcomes: Vec<Outcome>,
    /// Inputs that follow a piecewise-constant schedule: (variable, [(time, value)]).
    pub schedules: Vec<(String, Vec<(f64, f64)>)>,
    /// Wall-clock limit of one run.
    pub time_limit: Option<Duration>,
    /// Inputs driven from a file, as FMPy drives them.
    pub input: Option<Arc<Input>>,
    /// How each rollout gets a clean instance.
    pub reset: ResetMode,
}

/// Makes one FMU plant per worker, all sharing one import.
pub struct FmuPlantFactory {
    binding: FmuBinding,
    /// Variable indices of the fixed values and of the actions.
    fixed: Vec<StartValue>,
    actions: Vec<usize>,
    /// What a rollout records; outcome `i` reads column `columns[i]`.
    recording: Recording,
    columns: Vec<usize>,
    schedules: Vec<Schedule>,
    reset: std::sync::OnceLock<ResetCheck>,
}

impl FmuPlantFactory {
    pub fn new(binding: FmuBinding) -> Result<Self, BindError> {
        let fmu = binding.fmu.clone();
        let d = &fmu.description;
        let index = |v: &VariableInfo| d.index_of(&v.name).expect("found by name");
        let needs = |v: &VariableInfo, get: bool| -> Result<(), BindError> {
            let kind = v.kind.unwrap_or(ValueKind::Float64);
            match crate::binary::accessor(d.fmi_version, kind, get) {
                Some(f) if fmu.has_function(f) => Ok(()),
                f => Err(BindError::MissingFunction {
                    name: v.name.clone(),
                    kind,
                    function: f.unwrap_or("a getter or setter"),
                }),
            }
        };
        let fixed = binding
            .fixed
            .iter()
            .map(|(n, x)| {
                let v = settable(d, n)?;
                needs(v, false)?;
                Ok(StartValue {
                    variable: index(v),
                    values: vec![*x],
                })
            })
            .collect::<Result<Vec<_>, BindError>>()?;
        let actions = binding
            .actions
            .iter()
            .map(|n| {
                let v = settable(d, n)?;
                needs(v, false)?;
                Ok(index(v))
            })
            .collect::<Result<Vec<_>, BindError>>()?;
        let schedules = binding
            .schedules
            .iter()
            .map(|(n, steps)| {
                Ok(Schedule {
                    vr: schedulable(d, n)?.value_reference,
                    steps: steps.clone(),
                })
            })
            .collect::<Result<Vec<_>, BindError>>()?;
        let mut names: Vec<String> = vec![];
        for o in &binding.outcomes {
            let v = readable(d, &o.variable)?;
            needs(v, true)?;
            if !names.contains(&v.name) {
                names.push(v.name.clone());
            }
        }
        let recording = Recording::new(d, Some(&names))?;
        let columns = binding
            .outcomes
            .iter()
            .map(|o| {
                recording
                    .columns
                    .iter()
                    .position(|c| c.name == o.variable)
                    .expect("recorded above")
            })
            .collect();
        Ok(FmuPlantFactory {
            binding,
            fixed,
            actions,
            recording,
            columns,
            schedules,
            reset: std::sync::OnceLock::new(),
        })
    }

    /// The reset policy and why, chosen the first time a plant is built or described:
    /// choosing runs the FMU, which an isolated plant does only in its worker.
    pub fn reset(&self) -> &ResetCheck {
        self.reset.get_or_init(|| {
            crate::reset::choose(
                &self.binding.fmu,
                self.binding.reset,
                &Setup {
                    experiment: &self.binding.experiment,
                    start_values: &self.fixed,
                    schedules: &self.schedules,
                    input: self.binding.input.as_deref(),
                    recording: &self.recording,
                    limit: self.binding.time_limit,
                },
            )
        })
    }

    pub fn binding(&self) -> &FmuBinding {
        &self.binding
    }

    /// What every rollout records (the outcomes' variables).
    pub fn recording(&self) -> &Recording {
        &self.recording
    }
}

impl PlantFactory for FmuPlantFactory {
    fn describe(&self) -> String {
        format!("{}; {}", self.fingerprint(), self.reset().summary())
    }

    /// The FMU and its run, without the reset policy (which changes no outcome).
    fn fingerprint(&self) -> String {
        let d = &self.binding.fmu.description;
        let e = &self.binding.experiment;
        format!(
            "FMU {} (FMI {}, co-simulation), {} to {} s in steps of {} s",
            d.model_name, d.fmi_version, e.start, e.stop, e.step
        )
    }

    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(FmuPlant {
            runner: Runner::with_policy(self.binding.fmu.clone(), self.reset().policy),
            experiment: self.binding.experiment,
            actions: self.actions.clone(),
            kinds: self
                .actions
                .iter()
                .map(|&i| {
                    self.binding.fmu.description.variables[i]
                        .kind
                        .unwrap_or(ValueKind::Float64)
                })
                .collect(),
            recording: self.recording.clone(),
            columns: self.columns.clone(),
            schedules: self.schedules.clone(),
            input: self.binding.input.clone(),
            features: self.binding.outcomes.iter().map(|o| o.feature).collect(),
            limit: self.binding.time_limit,
            start_values: self.fixed.clone(),
            fixed: self.fixed.len(),
        }))
    }
}

/// An action's value as it is set: an integer variable gets the nearest whole number
/// (halves away from zero), a Boolean true from 0.5 on; both clamped into their type.
pub fn rounded(kind: ValueKind, x: f64) -> f64 {
    if kind == ValueKind::Boolean {
        f64::from(u8::from(x >= 0.5))
    } else if let Some((lo, hi)) = kind.integer_range() {
        x.round().clamp(lo, hi)
    } else {
        x
    }
}

/// One worker's FMU plant: its own instance, reset between runs.
pub struct FmuPlant {
    runner: Runner,
    experiment: Experiment,
    /// Variable indices of the actions, and their kinds.
    actions: Vec<usize>,
    kinds: Vec<ValueKind>,
    recording: Recording,
    columns: Vec<usize>,
    schedules: Vec<Schedule>,
    input: Option<Arc<Input>>,
    features: Vec<Feature>,
    limit: Option<Duration>,
    /// The fixed values, then one per action.
    start_values: Vec<StartValue>,
    fixed: usize,
}

// The `fmi` crate's instances hold raw pointers and are not `Send`. The standard lets an
// instance be called from any thread as long as its calls do not overlap; a plant is
// owned by one worker at a time and `&mut self` serialises its calls.
unsafe impl Send for FmuPlant {}

impl Plant for FmuPlant {
    fn action_dim(&self) -> usize {
        self.actions.len()
    }

    fn outcome_dim(&self) -> usize {
        self.features.len()
    }

    fn execute(&mut self, action: &[f64], outcome: &mut [f64]) -> Result<(), PlantError> {
        if action.len() != self.actions.len() || outcome.len() != self.features.len() {
            return Err(PlantError::Failed(format!(
                "the FMU plant takes {} actions and gives {} outcomes, got {} and {}",
                self.actions.len(),
                self.features.len(),
                action.len(),
                outcome.len()
            )));
        }
        self.start_values.truncate(self.fixed);
        self.start_values
            .extend(self.actions.iter().zip(&self.kinds).zip(action).map(
                |((&variable, &kind), &x)| StartValue {
                    variable,
                    values: vec![rounded(kind, x)],
                },
            ));
        let trace = self
            .runner
            .run_setup(&Setup {
                experiment: &self.experiment,
                start_values: &self.start_values,
                schedules: &self.schedules,
                input: self.input.as_deref(),
                recording: &self.recording,
                limit: self.limit,
            })
            .map_err(|e| match e {
                RunError::Timeout { limit, .. } => PlantError::Timeout {
                    seconds: limit.as_secs_f64(),
                },
                other => PlantError::Failed(other.to_string()),
            })?;
        for ((o, f), &c) in outcome.iter_mut().zip(&self.features).zip(&self.columns) {
            *o = f.of(&trace.time, &trace.columns[c]);
        }
        check_finite(outcome)
    }

    /// The FMU's log messages of the call (a failed call's are in its error already).
    fn take_log(&mut self) -> Option<String> {
        let messages = crate::logs::drain();
        (!messages.is_empty()).then(|| messages.join("\n"))
    }
}
