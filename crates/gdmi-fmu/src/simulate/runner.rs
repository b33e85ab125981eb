//! Runs of an FMU as FMPy's `simulateCS` makes them, one instance reset between runs
//! or made anew for each.

use super::{Experiment, Recording, StartValue, Trace};
use crate::description::VariableInfo;
use crate::import::Fmu;
use crate::input::{isclose, Input};
use crate::instance::{CallError, Instance, Step};
use crate::value::ValueKind;
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Why a run produced no trace.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    #[error("{0}")]
    Call(CallError),
    #[error("output `{variable}` is {value} at t = {time}")]
    NonFinite {
        variable: String,
        time: f64,
        value: f64,
    },
    #[error("the run exceeded its wall-clock limit of {} s (at t = {time})", .limit.as_secs_f64())]
    Timeout { limit: Duration, time: f64 },
    #[error("the start values of {} could not be set: the FMU has no such variable, or allows setting it neither when instantiated nor in initialization mode", .0.join(", "))]
    NotSet(Vec<String>),
    /// Refused before it started (callers check the size when they read the run).
    #[error("{0}")]
    TooLarge(super::ExperimentError),
    #[error("the run took {0} communication steps without reaching its stop time, more than it has; it was stopped")]
    Endless(u64),
}

impl From<CallError> for RunError {
    fn from(e: CallError) -> Self {
        RunError::Call(e)
    }
}

/// An input that follows a piecewise-constant schedule: from time `steps[i].0` on it
/// holds `steps[i].1` (before the first time, its start value). A change takes effect at
/// the first communication point at or after its time.
#[derive(Debug, Clone, PartialEq)]
pub struct Schedule {
    pub vr: u32,
    /// (time, value), times not decreasing.
    pub steps: Vec<(f64, f64)>,
}

impl Schedule {
    /// The value the schedule gives at communication point `t`, if it has begun.
    pub fn value_at(&self, t: f64) -> Option<f64> {
        self.steps
            .iter()
            .take_while(|(time, _)| *time <= t || isclose(*time, t))
            .last()
            .map(|&(_, v)| v)
    }
}

/// Everything a run needs besides the FMU.
#[derive(Debug, Clone, Copy)]
pub struct Setup<'a> {
    pub experiment: &'a Experiment,
    pub start_values: &'a [StartValue],
    pub schedules: &'a [Schedule],
    pub input: Option<&'a Input>,
    pub recording: &'a Recording,
    pub limit: Option<Duration>,
}

/// How a runner gets a clean instance for each run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ResetPolicy {
    /// One instance, reset between runs (after the reset was seen to work).
    Reuse,
    /// A new instance for every run (free, then instantiate).
    Fresh,
}

/// Runs an FMU again and again, resetting one instance between runs or making a new one
/// for each (see [`ResetPolicy`]; a reset that fails also gets a new instance).
pub struct Runner {
    fmu: Arc<Fmu>,
    policy: ResetPolicy,
    instance: Option<Instance>,
    /// The instance has run since it was made or reset.
    used: bool,
}

impl Runner {
    pub fn new(fmu: Arc<Fmu>) -> Self {
        Self::with_policy(fmu, ResetPolicy::Reuse)
    }

    pub fn with_policy(fmu: Arc<Fmu>, policy: ResetPolicy) -> Self {
        let policy = if crate::reset::forced_fresh(&fmu).is_some() {
            ResetPolicy::Fresh
        } else {
            policy
        };
        Runner {
            fmu,
            policy,
            instance: None,
            used: false,
        }
    }

    pub fn fmu(&self) -> &Arc<Fmu> {
        &self.fmu
    }

    pub fn policy(&self) -> ResetPolicy {
        self.policy
    }

    /// A clean instance: reset, or made anew.
    fn fresh(&mut self) -> Result<&mut Instance, CallError> {
        if self.used {
            self.used = false;
            let reset = self.policy == ResetPolicy::Reuse
                && self.instance.as_mut().is_some_and(|i| i.reset().is_ok());
            if !reset {
                // Free the old instance before the new one exists.
                self.instance = None;
            }
        }
        if self.instance.is_none() {
            self.instance = Some(Instance::new(&self.fmu, &self.fmu.description.model_name)?);
        }
        self.used = true;
        Ok(self.instance.as_mut().expect("made above"))
    }

    /// One run: `start_values` real (value reference, value) pairs; `record` real value
    /// references, read at every communication point and required to be finite.
    pub fn run(
        &mut self,
        experiment: &Experiment,
        start_values: &[(u32, f64)],
        record: &[u32],
        limit: Option<Duration>,
    ) -> Result<Trace, RunError> {
        self.run_scheduled(experiment, start_values, &[], record, limit)
    }

    /// [`run`](Self::run), with inputs that follow `schedules`.
    pub fn run_scheduled(
        &mut self,
        experiment: &Experiment,
        start_values: &[(u32, f64)],
        schedules: &[Schedule],
        record: &[u32],
        limit: Option<Duration>,
    ) -> Result<Trace, RunError> {
        let d = &self.fmu.description;
        let mut unknown = vec![];
        let start_values: Vec<StartValue> = start_values
            .iter()
            .filter_map(|&(vr, x)| {
                let variable = d
                    .variables
                    .iter()
                    .position(|v| v.value_reference == vr && v.is_real());
                if variable.is_none() {
                    unknown.push(format!("value reference {vr} (no Real variable has it)"));
                }
                Some(StartValue {
                    variable: variable?,
                    values: vec![x],
                })
            })
            .collect();
        if !unknown.is_empty() {
            return Err(RunError::NotSet(unknown));
        }
        let recording = Recording::reals(d, record);
        self.run_setup(&Setup {
            experiment,
            start_values: &start_values,
            schedules,
            input: None,
            recording: &recording,
            limit,
        })
    }

    /// One run as FMPy's `simulateCS` makes it: instantiate (or reset) → FMI 2.0
    /// setupExperiment → the start values settable when instantiated →
    /// enterInitializationMode (FMI 3.0 with the experiment) → the rest of the start
    /// values → inputs at the start time → exitInitializationMode; then communication
    /// steps from start to stop, inputs applied before each, the recording read after
    /// initialisation and after each step. A last, shorter step to the stop time (and
    /// steps to input events) only when the FMU can handle variable communication
    /// steps; an FMU that asks to terminate ends the run where it got to.
    pub fn run_setup(&mut self, s: &Setup) -> Result<Trace, RunError> {
        let fmu = self.fmu.clone();
        let _turn = if fmu.description.once_per_process {
            Some(fmu.exclusive.lock().unwrap_or_else(|p| p.into_inner()))
        } else {
            None
        };
        // The `fmi` crate panics on a status outside the standard's (`unreachable!`): on
        // a user's FMU that is a failed run, not a panic of gdmi's.
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| self.run_inner(s)))
            .unwrap_or_else(|panic| {
                let what = panic
                    .downcast_ref::<&str>()
                    .map(|s| s.to_string())
                    .or_else(|| panic.downcast_ref::<String>().cloned())
                    .unwrap_or_default();
                Err(RunError::Call(CallError(format!(
                    "the FMU returned what the FMI bindings cannot take ({what}); the instance is dropped"
                ))))
            });
        if self.policy == ResetPolicy::Fresh || result.is_err() {
            // A failed run leaves an instance in an unknown state: start anew.
            self.instance = None;
            self.used = false;
        }
        result
    }

    fn run_inner(&mut self, s: &Setup) -> Result<Trace, RunError> {
        let began = Instant::now();
        let fmu = self.fmu.clone();
        let d = &fmu.description;
        let e = *s.experiment;
        // Nothing is allocated, nor the FMU called, for a run too large to hold.
        e.check_size(s.recording.per_row())
            .map_err(RunError::TooLarge)?;
        // Every pass of the loop below ends a regular step or one at an input event: more
        // passes than both is a loop that does not end.
        let max_passes = (e.steps() as u64)
            .saturating_add(s.input.map_or(0, |i| i.events.len() as u64))
            .saturating_add(2);
        // What the FMU logged before this run explains nothing in it.
        crate::logs::drain();
        let inst = self.fresh()?;
        inst.setup_experiment(e.tolerance, e.start, Some(e.stop))?;
        let mut set = vec![false; s.start_values.len()];
        let apply = |inst: &mut Instance,
                     set: &mut [bool],
                     when: fn(&VariableInfo) -> bool|
         -> Result<(), RunError> {
            for (sv, done) in s.start_values.iter().zip(set.iter_mut()) {
                let Some(v) = d.variables.get(sv.variable) else {
                    continue;
                };
                if !*done && when(v) {
                    let kind = v.kind.unwrap_or(ValueKind::Float64);
                    inst.set(kind, &[v.value_reference], &sv.values)?;
                    *done = true;
                }
            }
            Ok(())
        };
        apply(inst, &mut set, VariableInfo::settable_when_instantiated)?;
        inst.enter_initialization(e.tolerance, e.start, Some(e.stop))?;
        apply(inst, &mut set, VariableInfo::settable_in_initialization)?;
        let not_set: Vec<String> = s
            .start_values
            .iter()
            .zip(&set)
            .filter(|(_, done)| !**done)
            .map(|(sv, _)| {
                d.variables
                    .get(sv.variable)
                    .map_or_else(|| format!("#{}", sv.variable), |v| v.name.clone())
            })
            .collect();
        if !not_set.is_empty() {
            return Err(RunError::NotSet(not_set));
        }
        let mut applied: Vec<Option<f64>> =
            s.schedules.iter().map(|sc| sc.value_at(e.start)).collect();
        for (sc, v) in s.schedules.iter().zip(&applied) {
            if let Some(v) = v {
                inst.set_reals(&[sc.vr], &[*v])?;
            }
        }
        if let Some(input) = s.input {
            apply_input(inst, input, e.start, false)?;
        }
        inst.exit_initialization()?;
        let rows = e.steps() + 1;
        let mut trace = Trace {
            time: Vec::with_capacity(rows),
            columns: s
                .recording
                .columns
                .iter()
                .map(|c| Vec::with_capacity(rows * c.width))
                .collect(),
        };
        let mut buffer: Vec<f64> = vec![];
        let mut sample = |inst: &mut Instance, time: f64, trace: &mut Trace| {
            for (kind, vrs, cols) in &s.recording.groups {
                let n: usize = cols.iter().map(|&c| s.recording.columns[c].width).sum();
                buffer.resize(n, 0.0);
                inst.get(*kind, vrs, &mut buffer)?;
                let mut at = 0;
                for &c in cols {
                    let w = s.recording.columns[c].width;
                    let values = &buffer[at..at + w];
                    if let Some(x) = values.iter().find(|x| !x.is_finite()) {
                        return Err(RunError::NonFinite {
                            variable: s.recording.columns[c].name.clone(),
                            time,
                            value: *x,
                        });
                    }
                    trace.columns[c].extend_from_slice(values);
                    at += w;
                }
            }
            trace.time.push(time);
            Ok(())
        };
        let mut time = e.start;
        sample(inst, time, &mut trace)?;
        let mut n = 0u64;
        let mut passes = 0u64;
        loop {
            if time > e.stop || isclose(time, e.stop) {
                break;
            }
            passes += 1;
            if passes > max_passes {
                return Err(RunError::Endless(passes - 1));
            }
            if let Some(limit) = s.limit {
                if began.elapsed() > limit {
                    return Err(RunError::Timeout { limit, time });
                }
            }
            let regular = e.start + (n + 1) as f64 * e.step;
            let mut next = regular;
            if d.variable_step {
                if let Some(event) = s.input.and_then(|i| i.next_event(time)) {
                    if next > event && !isclose(next, event) {
                        next = event;
                    }
                }
            }
            if next > e.stop && !isclose(next, e.stop) {
                if d.variable_step {
                    next = e.stop;
                } else {
                    break;
                }
            }
            for (sc, last) in s.schedules.iter().zip(applied.iter_mut()) {
                let now = sc.value_at(time);
                if now != *last {
                    if let Some(v) = now {
                        inst.set_reals(&[sc.vr], &[v])?;
                    }
                    *last = now;
                }
            }
            if let Some(input) = s.input {
                apply_input(inst, input, time, true)?;
            }
            match inst.do_step(time, next - time)? {
                Step::Done => time = next,
                Step::Terminated { time: t } => {
                    sample(inst, t, &mut trace)?;
                    break;
                }
            }
            sample(inst, time, &mut trace)?;
            if isclose(time, regular) {
                n += 1;
            }
        }
        inst.terminate()?;
        Ok(trace)
    }
}

/// Sets every signal of `input` to its value at `time` (FMPy's `Input.apply`).
fn apply_input(
    inst: &mut Instance,
    input: &Input,
    time: f64,
    after_event: bool,
) -> Result<(), CallError> {
    for sig in &input.signals {
        let x = input.value(sig, time, after_event);
        inst.set(sig.kind, &[sig.vr], &[x])?;
    }
    Ok(())
}
