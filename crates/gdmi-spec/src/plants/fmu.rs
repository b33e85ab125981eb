//! The `kind: fmu` plant: the FMU opened at load time and every binding checked against
//! its model description (`fmu_variables.rs`), with errors at the field of the spec that
//! names the variable.

use super::outcome::{RawOutcome, Run};
use super::{Bound, Components, Kind, PlantBinding};
use crate::error::FieldPath;
use crate::load::{Checker, R};
use crate::num::{Num, Pair};
use gdmi_core::PlantFactory;
use gdmi_fmu::{Description, Experiment, Fmu, FmuBinding, FmuPlantFactory, Input, ResetMode};
use gdmi_worker::{WorkerFactory, WorkerSpec};
use serde::de::IgnoredAny;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::Duration;

/// `plant:` of `kind: fmu`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawFmu {
    #[serde(rename = "kind")]
    _kind: IgnoredAny,
    /// The FMU file, relative to the spec's folder.
    pub path: Option<String>,
    /// Start and stop time and communication step [s] (default: the FMU's default
    /// experiment, as FMPy takes it).
    pub start_time: Option<Num>,
    pub stop_time: Option<Num>,
    pub step: Option<Num>,
    /// Wall-clock limit of one rollout [s].
    pub timeout: Option<Num>,
    /// How each rollout gets a clean instance: `auto` (reuse one when a reset is seen to
    /// work), `reuse`, `fresh`.
    pub reset: Option<RawReset>,
    /// Where the FMU runs: `process` (default: in a worker process of its own, so that
    /// a crash or a hang inside it is a failed plant call) or `none` (in gdmi's process:
    /// the fastest loop, no protection).
    pub isolation: Option<RawIsolation>,
    /// With isolation: limit of a worker's start [s], from its launch to its hello (it
    /// unpacks the FMU and, with `reset: auto`, checks the reset with two rollouts);
    /// default 30.
    pub startup_timeout: Option<Num>,
    /// Input signals from a CSV file in FMPy's format, relative to the spec.
    pub input_file: Option<String>,
    /// Values set before initialisation on every rollout (parameters, inputs).
    pub set: Option<BTreeMap<String, Num>>,
    /// Inputs that follow a piecewise-constant schedule, `[[time, value], ...]`.
    pub schedule: Option<BTreeMap<String, Vec<Pair>>>,
    /// The FMU variable each action component sets (default: its own name).
    pub bind: Option<BTreeMap<String, String>>,
    /// What each goal component reads (default: the final value of the variable of its
    /// own name).
    pub outcomes: Option<BTreeMap<String, RawOutcome>>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum RawReset {
    Auto,
    Reuse,
    Fresh,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub(crate) enum RawIsolation {
    Process,
    None,
}

/// Set in the plant host `gdmi worker`: it builds the spec's FMU in its own process,
/// whatever the spec's `isolation:` says (it is the isolation).
static HOSTING: std::sync::atomic::AtomicBool = std::sync::atomic::AtomicBool::new(false);

/// Makes this process build FMU plants in process (`gdmi worker` does, and tests that
/// run FMUs without the gdmi binary).
pub fn host_plants_in_process() {
    HOSTING.store(true, std::sync::atomic::Ordering::SeqCst);
}

/// What a spec says an FMU plant is, kept for describing it.
#[derive(Debug, Clone)]
pub struct FmuPlantInfo {
    pub path: std::path::PathBuf,
    pub description: gdmi_fmu::Description,
    pub experiment: Experiment,
    /// What each goal component reads off the run, in order.
    pub outcomes: Vec<gdmi_fmu::Outcome>,
    /// What the model description breaks of the standard, said as warnings.
    pub warnings: Vec<String>,
}

impl Kind for RawFmu {
    const ROUNDED_ACTIONS: bool = true;

    fn bind(self, c: &Checker, parts: &Components) -> R<Bound> {
        c.fmu(&self, parts)
    }
}

/// Where a run too large to hold or to wait for is refused: at the step when the spec
/// gives one, else at the stop time, else at the FMU (its default experiment).
fn size_field(plant: &RawFmu) -> FieldPath {
    FieldPath::root().key("plant").key(if plant.step.is_some() {
        "step"
    } else if plant.stop_time.is_some() {
        "stop_time"
    } else {
        "path"
    })
}

/// The time span features of an FMU's run may read.
pub(crate) fn run(e: &Experiment) -> Run {
    Run {
        start: e.start,
        stop: e.stop,
    }
}

/// What to add to the error of an FMU that cannot be opened: when it is one of the
/// project's own FMUs (`target/fmus/three_tank.fmu`, `dc_motor.fmu`), which are built,
/// never committed, and it is missing, how to build it; else nothing.
pub fn missing_fmu_hint(path: &std::path::Path) -> &'static str {
    let ours = ["three_tank.fmu", "dc_motor.fmu"]
        .iter()
        .any(|f| path.ends_with(std::path::Path::new("target/fmus").join(f)));
    if ours && !path.exists() {
        "; it is one of this project's FMUs: build it with `cargo run --release -p gdmi-fmu-pack`"
    } else {
        ""
    }
}

impl Checker<'_> {
    fn fmu(&self, plant: &RawFmu, parts: &Components) -> R<Bound> {
        let at = FieldPath::root().key("plant");
        let Some(rel) = &plant.path else {
            return Err(self.err(
                &at,
                "an fmu plant needs `path`: the FMU file, relative to the spec",
            ));
        };
        let path = self
            .file
            .parent()
            .unwrap_or_else(|| std::path::Path::new("."))
            .join(rel);
        let fmu = Fmu::open(&path)
            .map_err(|e| self.err(&at.key("path"), format!("{e}{}", missing_fmu_hint(&path))))?;
        let d = &fmu.description;
        let (experiment, time_limit) = self.fmu_experiment(plant, d)?;
        let fixed = self.fmu_fixed(plant, d)?;
        let action_vars = self.fmu_actions(plant, d, parts.actions, parts.encodings, &fixed)?;
        let schedules = self.fmu_schedules(plant, d, &action_vars, &fixed, &experiment)?;
        let outcomes = self.fmu_outcomes(plant, d, parts.goal_names, &experiment)?;
        let input = match &plant.input_file {
            None => None,
            Some(rel) => {
                let file = self
                    .file
                    .parent()
                    .unwrap_or_else(|| std::path::Path::new("."))
                    .join(rel);
                let place = at.key("input_file");
                let text = std::fs::read_to_string(&file).map_err(|e| {
                    self.err(&place, format!("{}: cannot read: {e}", file.display()))
                })?;
                let input = Input::parse(&text, d)
                    .map_err(|e| self.err(&place, format!("{}:{e}", file.display())))?;
                if let Some(s) = input.signals.iter().find(|s| {
                    action_vars.contains(&s.name) || fixed.iter().any(|(n, _)| *n == s.name)
                }) {
                    return Err(self.err(
                        &place,
                        format!(
                            "{}: column `{}` drives a variable an action or `set` already sets",
                            file.display(),
                            s.name
                        ),
                    ));
                }
                Some(Arc::new(input))
            }
        };
        let reset = match plant.reset {
            None | Some(RawReset::Auto) => ResetMode::Auto,
            Some(RawReset::Reuse) => ResetMode::Reuse,
            Some(RawReset::Fresh) => ResetMode::Fresh,
        };
        let info = FmuPlantInfo {
            path,
            description: d.clone(),
            experiment,
            outcomes: outcomes.clone(),
            warnings: d.warnings.clone(),
        };
        let model_name = d.model_name.clone();
        // Workers link to this process's unpacked folder instead of unpacking again.
        let shared_env = fmu.shared_env();
        let factory = FmuPlantFactory::new(FmuBinding {
            fmu: Arc::new(fmu),
            experiment,
            fixed,
            actions: action_vars,
            outcomes,
            time_limit,
            schedules,
            input,
            reset,
        })
        .map_err(|e| self.err(&at, e.to_string()))?;
        experiment
            .check_size(factory.recording().per_row())
            .map_err(|e| self.err(&size_field(plant), e))?;
        let isolated = plant.isolation != Some(RawIsolation::None)
            && !HOSTING.load(std::sync::atomic::Ordering::SeqCst);
        let startup_timeout =
            match plant.startup_timeout {
                // A start unpacks the FMU and may run the reset check's two rollouts.
                None => Duration::from_secs_f64(super::command::STARTUP_TIMEOUT)
                    .saturating_add(time_limit.unwrap_or_default().saturating_mul(2)),
                Some(_) if plant.isolation == Some(RawIsolation::None) => return Err(self.err(
                    &at.key("startup_timeout"),
                    "`startup_timeout` limits a worker's start, and `isolation: none` starts none",
                )),
                Some(v) => {
                    let s = self.positive(&at.key("startup_timeout"), v)?;
                    Duration::try_from_secs_f64(s).map_err(|_| {
                        self.err(
                            &at.key("startup_timeout"),
                            format!("{s} s is too long a time"),
                        )
                    })?
                }
            };
        if !isolated {
            return Ok(Bound {
                binding: PlantBinding::Fmu(Box::new(info)),
                factory: Arc::new(factory),
                state_dim: 0,
                worker: None,
            });
        }
        let spec_path =
            std::fs::canonicalize(self.file).unwrap_or_else(|_| self.file.to_path_buf());
        let fmu = factory.binding().fmu.clone();
        let workers = Arc::new(WorkerFactory::holding(
            WorkerSpec {
                program: Default::default(),
                args: vec!["worker".into(), "--spec".into(), spec_path.into()],
                cwd: None,
                env: shared_env,
                actions: parts.actions.iter().map(|a| a.name.clone()).collect(),
                outcomes: parts.goal_names.iter().map(|s| s.to_string()).collect(),
                fingerprint: Some(factory.fingerprint()),
                // The host keeps the FMU's own limit between steps, as in process (a slow
                // rollout that ends is the same failed call either way); this one, a
                // little later, holds inside a step that never returns.
                timeout: time_limit,
                grace: time_limit.map_or(Duration::ZERO, |t| t / 10 + Duration::from_secs(1)),
                startup_timeout,
                label: format!("FMU {model_name} (in a worker process)"),
            },
            fmu,
        ));
        Ok(Bound {
            binding: PlantBinding::Fmu(Box::new(info)),
            factory: workers.clone(),
            state_dim: 0,
            worker: Some(super::PlantWorker {
                factory: workers,
                at: self.err(&at.key("path"), ""),
            }),
        })
    }

    /// Start, stop, communication step (defaults as FMPy takes them) and time limit.
    fn fmu_experiment(&self, plant: &RawFmu, d: &Description) -> R<(Experiment, Option<Duration>)> {
        let at = FieldPath::root().key("plant");
        let time = |field: &str, v: Option<Num>| -> R<Option<f64>> {
            v.map(|v| self.finite(&at.key(field), v)).transpose()
        };
        let step = plant
            .step
            .map(|v| self.positive(&at.key("step"), v))
            .transpose()?;
        // A run that is wrong as a whole is the stop time's fault when the spec gives
        // one, else the FMU's default experiment's.
        let whole = at.key(if plant.stop_time.is_some() {
            "stop_time"
        } else {
            "path"
        });
        let size = size_field(plant);
        let experiment = Experiment::with_defaults(
            d,
            time("start_time", plant.start_time)?,
            time("stop_time", plant.stop_time)?,
            step,
        )
        .map_err(|e| match e {
            // A start time past the limit is the start time's fault.
            gdmi_fmu::ExperimentError::FarTimes { start, .. }
                if plant.start_time.is_some() && start.abs() > gdmi_fmu::simulate::MAX_TIME =>
            {
                self.err(&at.key("start_time"), e)
            }
            // So is a declared default step that is no step the FMU's.
            gdmi_fmu::ExperimentError::DeclaredStep { .. } => {
                self.err(&at.key("path"), format!("{e} as `step`"))
            }
            _ => self.err(&whole, e),
        })?;
        experiment
            .check_step(d)
            .map_err(|e| self.err(&at.key("step"), e))?;
        experiment
            .check_effort(d)
            .map_err(|e| self.err(&whole, e))?;
        // The communication steps now; the numbers recorded once the outcomes are known.
        experiment.check_size(1).map_err(|e| self.err(&size, e))?;
        let time_limit = plant
            .timeout
            .map(|v| {
                let s = self.positive(&at.key("timeout"), v)?;
                Duration::try_from_secs_f64(s)
                    .map_err(|_| self.err(&at.key("timeout"), format!("{s} s is too long a time")))
            })
            .transpose()?;
        Ok((experiment, time_limit))
    }

    /// `set`: values fixed before initialisation, within their declared bounds.
    fn fmu_fixed(&self, plant: &RawFmu, d: &Description) -> R<Vec<(String, f64)>> {
        let at = FieldPath::root().key("plant").key("set");
        let mut fixed = vec![];
        for (name, &v) in plant.set.iter().flatten() {
            let f = at.key(name);
            let var = gdmi_fmu::settable(d, name).map_err(|e| self.err_key(&f, e.to_string()))?;
            let x = self.finite(&f, v)?;
            if let Some(kind) = var.kind {
                kind.check_settable(x)
                    .map_err(|e| self.err(&f, format!("`{name}` is {kind}: {e}")))?;
            }
            let (lo, hi) = var.bounds();
            if !(lo..=hi).contains(&x) {
                return Err(self.err(
                    &f,
                    format!("{x} is outside the range [{lo}, {hi}] the FMU declares for `{name}`"),
                ));
            }
            fixed.push((name.clone(), x));
        }
        Ok(fixed)
    }
}

#[cfg(test)]
#[path = "fmu_tests.rs"]
mod tests;
