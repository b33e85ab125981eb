//! A co-simulation run: start values, initialisation, communication steps from start to
//! stop, outputs recorded at every communication point — the way FMPy's `simulate_fmu`
//! does it, so that both give the same numbers on the same FMU.

use crate::description::{Description, Dimension, FmiVersion, VariableInfo};
use crate::import::Fmu;
use crate::input::{isclose, Input};
use crate::instance::{CallError, Instance, Step};
use crate::value::{format_g, python_float, ValueKind};
use std::sync::Arc;
use std::time::{Duration, Instant};

/// Start, stop and communication step of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Experiment {
    pub start: f64,
    pub stop: f64,
    /// The communication step (FMPy's output interval).
    pub step: f64,
    pub tolerance: Option<f64>,
}

impl Experiment {
    /// FMPy's defaults for what is not given: start from the default experiment or 0,
    /// stop from it or start + 1, step from the FMU's fixed internal step, else from the
    /// default experiment, else an automatic interval; a defaulted step doubles until the
    /// run has at most 1000 steps.
    pub fn with_defaults(
        d: &Description,
        start: Option<f64>,
        stop: Option<f64>,
        step: Option<f64>,
    ) -> Result<Self, String> {
        let de = d.default_experiment;
        let start = start.or(de.start).unwrap_or(0.0);
        let stop = stop.or(de.stop).unwrap_or(start + 1.0);
        let step = match step {
            Some(h) => h,
            None => {
                let mut h = d
                    .fixed_internal_step
                    .or(de.step)
                    .unwrap_or_else(|| auto_interval(stop - start));
                while (stop - start) / h > 1000.0 {
                    h *= 2.0;
                }
                h
            }
        };
        if !(start.is_finite() && stop.is_finite() && stop > start) {
            return Err(format!(
                "the stop time ({stop}) must be a finite time after the start time ({start})"
            ));
        }
        if !(step.is_finite() && step > 0.0) {
            return Err(format!(
                "the communication step must be above 0, found {step}"
            ));
        }
        Ok(Experiment {
            start,
            stop,
            step,
            tolerance: de.tolerance,
        })
    }

    /// Refuses a communication step that is not a whole multiple of the FMU's declared
    /// fixed internal step: some FMUs silently truncate such steps.
    pub fn check_step(&self, d: &Description) -> Result<(), String> {
        let Some(h) = d.fixed_internal_step else {
            return Ok(());
        };
        let r = self.step / h;
        if r.round() >= 1.0 && (r - r.round()).abs() <= 1e-9 * r {
            Ok(())
        } else {
            Err(format!(
                "the FMU steps internally by {h} s; a communication step of {} s is not a multiple of it (some FMUs silently truncate such steps)",
                self.step
            ))
        }
    }

    /// Refuses a run that would take the FMU more than [`MAX_INTERNAL_STEPS`] of its
    /// declared fixed internal steps: it would not end in any time a user waits for
    /// (the Reference FMU Roberts' default experiment, 1e8 s at 1e-3 s, takes 1e11).
    pub fn check_effort(&self, d: &Description) -> Result<(), String> {
        let Some(h) = d.fixed_internal_step.filter(|h| *h > 0.0) else {
            return Ok(());
        };
        let n = (self.stop - self.start) / h;
        if n > MAX_INTERNAL_STEPS {
            Err(format!(
                "the run from {} to {} s takes {n:.3e} of the FMU's fixed internal steps of {h} s (more than {MAX_INTERNAL_STEPS:e}); it would not end: give a shorter stop time",
                self.start, self.stop
            ))
        } else {
            Ok(())
        }
    }

    /// Number of communication steps of a run.
    pub fn steps(&self) -> usize {
        ((self.stop - self.start) / self.step * (1.0 + 1e-9)).ceil() as usize
    }
}

/// The most fixed internal steps of the FMU a run may take (see
/// [`Experiment::check_effort`]).
pub const MAX_INTERNAL_STEPS: f64 = 1e9;

/// FMPy's `auto_interval`: a round interval giving 500 to 1000 points.
fn auto_interval(t: f64) -> f64 {
    let h = 10f64.powf(t.log10().round_ties_even() - 3.0);
    let n = t / h;
    if n >= 2500.0 {
        h * 5.0
    } else if n >= 2000.0 {
        h * 4.0
    } else if n >= 1000.0 {
        h * 2.0
    } else if n <= 200.0 {
        h / 5.0
    } else if n <= 250.0 {
        h / 4.0
    } else if n <= 500.0 {
        h / 2.0
    } else {
        h
    }
}

/// Recorded signals: `time` and one column per recorded variable (an array variable's
/// column holds its `width` values per row, one row after another).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trace {
    pub time: Vec<f64>,
    pub columns: Vec<Vec<f64>>,
}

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

/// Why variables cannot be recorded.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RecordError {
    #[error("the FMU has no variable `{name}`; the closest names are {}", .closest.join(", "))]
    Unknown { name: String, closest: Vec<String> },
    #[error(
        "`{name}` is of type {type_name}, which FMPy does not record (numbers and Booleans are)"
    )]
    NotRecordable { name: String, type_name: String },
    #[error("`{name}` is an array whose size is held by value reference {vr}, which no variable of the FMU has")]
    NoSize { name: String, vr: u32 },
    #[error("nothing would be recorded: {0}")]
    Nothing(String),
}

/// One recorded column.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    pub name: String,
    pub kind: ValueKind,
    /// Values per row: 1 for a scalar, the product of an array's dimensions.
    pub width: usize,
}

/// Variables read at each communication point, in FMPy's column order: grouped by type
/// (FMI 2.0: Real, Integer with Enumeration, Boolean; FMI 3.0: Float32, Float64, Int8,
/// UInt8, ..., Int64 with Enumeration, UInt64, Boolean), in the model's order within a
/// type. `time` is never a column of its own.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    pub columns: Vec<Column>,
    /// One getter call per type: its kind, value references and the columns it fills.
    groups: Vec<(ValueKind, Vec<u32>, Vec<usize>)>,
}

/// The number of values of variable `v`: the product of its dimensions, each fixed or
/// held by a structural parameter's start value.
pub fn width(d: &Description, v: &VariableInfo) -> Result<usize, RecordError> {
    let mut n = 1usize;
    for dim in &v.dimensions {
        let size = match *dim {
            Dimension::Fixed(k) => k,
            Dimension::Variable(vr) => d
                .variables
                .iter()
                .find(|p| p.value_reference == vr)
                .and_then(|p| p.start.as_deref())
                .and_then(|s| s.trim().parse::<usize>().ok())
                .ok_or_else(|| RecordError::NoSize {
                    name: v.name.clone(),
                    vr,
                })?,
        };
        n = n.saturating_mul(size);
    }
    Ok(n)
}

impl Recording {
    /// FMPy's default outputs: every variable of causality `output`; when there are
    /// none, the first five continuous states (the derivatives' state variables), else
    /// the first five variables of the model (FMPy's rule for local variables compares
    /// the variability with `local`, which never holds, so it never applies; nor here).
    pub fn default_names(d: &Description) -> Vec<String> {
        let outputs: Vec<String> = d
            .variables
            .iter()
            .filter(|v| v.causality == "output")
            .map(|v| v.name.clone())
            .collect();
        if !outputs.is_empty() {
            return outputs;
        }
        let states: Vec<String> = d
            .derivatives
            .iter()
            .filter_map(|&i| {
                let der = &d.variables[i];
                let state = der.derivative?;
                match d.fmi_version {
                    FmiVersion::V2 => d.variables.get((state as usize).checked_sub(1)?),
                    FmiVersion::V3 => d.variables.iter().find(|v| v.value_reference == state),
                }
                .map(|v| v.name.clone())
            })
            .take(5)
            .collect();
        if !states.is_empty() {
            return states;
        }
        d.variables.iter().take(5).map(|v| v.name.clone()).collect()
    }

    /// The variables called `names` (FMPy's default outputs when `None`), as FMPy's
    /// recorder orders them. A variable FMPy cannot record (String, Binary, Clock) is
    /// an error when named, and left out of the defaults, as FMPy leaves it out.
    pub fn new(d: &Description, names: Option<&[String]>) -> Result<Self, RecordError> {
        let fmi2 = d.fmi_version == FmiVersion::V2;
        let defaults;
        let wanted: &[String] = match names {
            Some(n) => {
                for name in n {
                    let Some(v) = d.variable(name) else {
                        return Err(RecordError::Unknown {
                            name: name.clone(),
                            closest: d
                                .closest_names(name, 3)
                                .into_iter()
                                .map(str::to_string)
                                .collect(),
                        });
                    };
                    if v.kind.and_then(|k| k.record_order(fmi2)).is_none() && name != "time" {
                        return Err(RecordError::NotRecordable {
                            name: name.clone(),
                            type_name: v.type_name.clone(),
                        });
                    }
                }
                n
            }
            None => {
                defaults = Self::default_names(d);
                &defaults
            }
        };
        let mut chosen: Vec<(usize, usize, Column, u32)> = vec![];
        for (i, v) in d.variables.iter().enumerate() {
            if v.name == "time" || !wanted.contains(&v.name) {
                continue;
            }
            // The first variable of a name is the one FMPy's lookup by name finds.
            if d.index_of(&v.name) != Some(i) {
                continue;
            }
            let Some(kind) = v.kind else { continue };
            let Some(order) = kind.record_order(fmi2) else {
                continue;
            };
            chosen.push((
                order,
                i,
                Column {
                    name: v.name.clone(),
                    kind,
                    width: width(d, v)?,
                },
                v.value_reference,
            ));
        }
        chosen.sort_by_key(|c| (c.0, c.1));
        let mut groups: Vec<(ValueKind, Vec<u32>, Vec<usize>)> = vec![];
        let mut columns = vec![];
        for (order, _, col, vr) in chosen {
            let kind = col.kind.recorded_as(fmi2);
            match groups.last_mut() {
                Some(g) if g.0.record_order(fmi2) == Some(order) => {
                    g.1.push(vr);
                    g.2.push(columns.len());
                }
                _ => groups.push((kind, vec![vr], vec![columns.len()])),
            }
            columns.push(col);
        }
        Ok(Recording { columns, groups })
    }

    /// Exactly the given real variables by value reference, in this order (the plants'
    /// outcomes).
    pub fn reals(d: &Description, vrs: &[u32]) -> Self {
        let columns = vrs
            .iter()
            .map(|vr| Column {
                name: d
                    .variables
                    .iter()
                    .find(|v| v.value_reference == *vr && v.is_real())
                    .map_or_else(|| format!("#{vr}"), |v| v.name.clone()),
                kind: ValueKind::Float64,
                width: 1,
            })
            .collect();
        Recording {
            columns,
            groups: if vrs.is_empty() {
                vec![]
            } else {
                vec![(ValueKind::Float64, vrs.to_vec(), (0..vrs.len()).collect())]
            },
        }
    }

    /// The named columns, in order.
    pub fn names(&self) -> Vec<&str> {
        self.columns.iter().map(|c| c.name.as_str()).collect()
    }

    /// A getter this recording calls that the FMU's library lacks, if any.
    pub fn missing_getter(&self, fmu: &Fmu) -> Option<&'static str> {
        self.groups
            .iter()
            .filter_map(|g| crate::binary::accessor(fmu.description.fmi_version, g.0, true))
            .find(|f| !fmu.has_function(f))
    }
}

/// A start value: the variable (by index in the model description) and its values (one,
/// or an array's).
#[derive(Debug, Clone, PartialEq)]
pub struct StartValue {
    pub variable: usize,
    pub values: Vec<f64>,
}

impl StartValue {
    /// A start value given as text, as FMPy's `apply_start_values` takes one: any
    /// variable that may be set when instantiated or in initialization mode; Booleans
    /// as `true`/`false` (or 1/0), arrays as their values separated by spaces.
    pub fn parse(d: &Description, name: &str, text: &str) -> Result<Self, String> {
        let Some(index) = d.index_of(name) else {
            return Err(format!(
                "the FMU has no variable `{name}`; the closest names are {}",
                d.closest_names(name, 3).join(", ")
            ));
        };
        let v = &d.variables[index];
        let Some(kind) = v.kind.filter(|k| k.is_numeric()) else {
            return Err(format!(
                "`{name}` is of type {}; gdmi sets numbers and Booleans",
                v.type_name
            ));
        };
        if !(v.settable_when_instantiated() || v.settable_in_initialization()) {
            return Err(format!(
                "`{name}` (causality `{}`, variability `{}`, initial `{}`) cannot be set, neither when instantiated nor in initialization mode",
                v.causality,
                v.variability,
                v.initial().unwrap_or("none")
            ));
        }
        let values = text
            .split_whitespace()
            .map(|t| {
                let x = match (kind, t.to_ascii_lowercase().as_str()) {
                    (ValueKind::Boolean, "true") => 1.0,
                    (ValueKind::Boolean, "false") => 0.0,
                    _ => t
                        .parse::<f64>()
                        .map_err(|_| format!("`{t}` is not a number"))?,
                };
                kind.check_settable(x).map(|()| x)
            })
            .collect::<Result<Vec<f64>, String>>()?;
        let width = width(d, v).map_err(|e| e.to_string())?;
        if values.len() != width {
            return Err(format!(
                "`{name}` takes {width} value{}, found {}",
                if width == 1 { "" } else { "s" },
                values.len()
            ));
        }
        Ok(StartValue {
            variable: index,
            values,
        })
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
        loop {
            if time > e.stop || isclose(time, e.stop) {
                break;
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

/// A trace as FMPy's `write_csv` writes it: a quoted header `"time","<name>",...`, then
/// one row per communication point; scalars as NumPy's `str` writes them, arrays as
/// their elements in `%.16g` separated by spaces.
pub fn to_csv(trace: &Trace, columns: &[Column]) -> String {
    let mut out = String::from("\"time\"");
    for c in columns {
        out.push_str(&format!(",\"{}\"", c.name));
    }
    out.push('\n');
    for (i, t) in trace.time.iter().enumerate() {
        out.push_str(&python_float(*t));
        for (c, col) in trace.columns.iter().zip(columns) {
            out.push(',');
            let values = &col_values(c, col.width, i);
            if col.width == 1 {
                out.push_str(&col.kind.csv_scalar(values[0]));
            } else {
                let cells: Vec<String> = values.iter().map(|&x| format_g(x, 16)).collect();
                out.push_str(&cells.join(" "));
            }
        }
        out.push('\n');
    }
    out
}

fn col_values(c: &[f64], width: usize, row: usize) -> &[f64] {
    &c[row * width..(row + 1) * width]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_follow_fmpy() {
        let mut d = crate::Description::parse(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g">
<DefaultExperiment stopTime="5000" stepSize="1"/></fmiModelDescription>"#,
        )
        .unwrap();
        let e = Experiment::with_defaults(&d, None, None, None).unwrap();
        assert_eq!((e.start, e.stop), (0.0, 5000.0));
        assert_eq!(e.step, 8.0, "1 doubled until at most 1000 steps");
        assert_eq!(
            Experiment::with_defaults(&d, None, None, Some(0.5))
                .unwrap()
                .step,
            0.5
        );
        d.fixed_internal_step = Some(0.25);
        let e = Experiment::with_defaults(&d, None, Some(10.0), None).unwrap();
        assert_eq!(e.step, 0.25);
        assert!(e.check_step(&d).is_ok());
        let e = Experiment::with_defaults(&d, None, Some(10.0), Some(0.75)).unwrap();
        assert!(e.check_step(&d).is_ok());
        let e = Experiment::with_defaults(&d, None, Some(10.0), Some(0.3)).unwrap();
        assert!(e.check_step(&d).unwrap_err().contains("not a multiple"));
        let e = Experiment::with_defaults(&d, None, Some(10.0), Some(0.1)).unwrap();
        assert!(e.check_step(&d).is_err(), "a step below the internal step");
        d.fixed_internal_step = None;
        d.default_experiment = Default::default();
        let e = Experiment::with_defaults(&d, Some(2.0), None, None).unwrap();
        assert_eq!((e.start, e.stop, e.step), (2.0, 3.0, 0.002));
        assert!(Experiment::with_defaults(&d, Some(2.0), Some(1.0), None).is_err());
        // FMPy's auto_interval: 1 s → 0.002, 1500 s → 2, 5000 s → 5.
        assert_eq!(auto_interval(1.0), 0.002);
        assert_eq!(auto_interval(1500.0), 2.0);
        assert_eq!(auto_interval(5000.0), 5.0);
        assert!(Experiment::with_defaults(&d, None, None, Some(0.0)).is_err());
        assert_eq!(
            Experiment::with_defaults(&d, None, Some(1.0), Some(0.3))
                .unwrap()
                .steps(),
            4
        );
    }
}
