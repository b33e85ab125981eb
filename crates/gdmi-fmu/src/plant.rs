//! An FMU as a gdmi plant: the actions set variables before initialisation, one run,
//! the outcome components are features of the recorded outputs.

use crate::description::{Description, VariableInfo};
use crate::features::Feature;
use crate::import::Fmu;
use crate::simulate::{Experiment, RunError, Runner, Schedule};
use gdmi_core::{plant::check_finite, Plant, PlantError, PlantFactory};
use std::sync::Arc;
use std::time::Duration;

/// Why a variable cannot be bound as asked.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BindError {
    #[error("the FMU has no variable `{name}`; the closest names are {}", .closest.join(", "))]
    Unknown { name: String, closest: Vec<String> },
    #[error("`{name}` is of type {type_name}; gdmi binds real variables (Real, Float64)")]
    NotReal { name: String, type_name: String },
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
}

fn find<'a>(d: &'a Description, name: &str) -> Result<&'a VariableInfo, BindError> {
    let v = d.variable(name).ok_or_else(|| BindError::Unknown {
        name: name.to_string(),
        closest: d
            .closest_names(name, 3)
            .into_iter()
            .map(str::to_string)
            .collect(),
    })?;
    if !v.is_real() {
        return Err(BindError::NotReal {
            name: name.to_string(),
            type_name: v.type_name.clone(),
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
    };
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
    if v.causality == "input" {
        Ok(v)
    } else {
        Err(BindError::NotAnInput {
            name: name.to_string(),
            causality: v.causality.clone(),
        })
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
}

/// Makes one FMU plant per worker, all sharing one import.
pub struct FmuPlantFactory {
    binding: FmuBinding,
    fixed: Vec<(u32, f64)>,
    actions: Vec<u32>,
    /// Recorded value references; outcome `i` reads column `columns[i]`.
    record: Vec<u32>,
    columns: Vec<usize>,
    schedules: Vec<Schedule>,
}

impl FmuPlantFactory {
    pub fn new(binding: FmuBinding) -> Result<Self, BindError> {
        let d = &binding.fmu.description;
        let fixed = binding
            .fixed
            .iter()
            .map(|(n, x)| Ok((settable(d, n)?.value_reference, *x)))
            .collect::<Result<Vec<_>, BindError>>()?;
        let actions = binding
            .actions
            .iter()
            .map(|n| Ok(settable(d, n)?.value_reference))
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
        let mut record: Vec<u32> = vec![];
        let mut columns = vec![];
        for o in &binding.outcomes {
            let vr = readable(d, &o.variable)?.value_reference;
            let col = match record.iter().position(|&r| r == vr) {
                Some(c) => c,
                None => {
                    record.push(vr);
                    record.len() - 1
                }
            };
            columns.push(col);
        }
        Ok(FmuPlantFactory {
            binding,
            fixed,
            actions,
            record,
            columns,
            schedules,
        })
    }

    pub fn binding(&self) -> &FmuBinding {
        &self.binding
    }
}

impl PlantFactory for FmuPlantFactory {
    fn describe(&self) -> String {
        let d = &self.binding.fmu.description;
        let e = &self.binding.experiment;
        format!(
            "FMU {} (FMI {}, co-simulation), {} to {} s in steps of {} s",
            d.model_name, d.fmi_version, e.start, e.stop, e.step
        )
    }

    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(FmuPlant {
            runner: Runner::new(self.binding.fmu.clone()),
            experiment: self.binding.experiment,
            fixed: self.fixed.clone(),
            actions: self.actions.clone(),
            record: self.record.clone(),
            columns: self.columns.clone(),
            schedules: self.schedules.clone(),
            features: self.binding.outcomes.iter().map(|o| o.feature).collect(),
            limit: self.binding.time_limit,
            start_values: Vec::new(),
        }))
    }
}

/// One worker's FMU plant: its own instance, reset between runs.
pub struct FmuPlant {
    runner: Runner,
    experiment: Experiment,
    fixed: Vec<(u32, f64)>,
    actions: Vec<u32>,
    record: Vec<u32>,
    columns: Vec<usize>,
    schedules: Vec<Schedule>,
    features: Vec<Feature>,
    limit: Option<Duration>,
    start_values: Vec<(u32, f64)>,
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
        self.start_values.clear();
        self.start_values.extend_from_slice(&self.fixed);
        self.start_values
            .extend(self.actions.iter().copied().zip(action.iter().copied()));
        let trace = self
            .runner
            .run_scheduled(
                &self.experiment,
                &self.start_values,
                &self.schedules,
                &self.record,
                self.limit,
            )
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
}
