//! The version-independent co-simulation instance: the variable values, the mode
//! machine of the standard, and the checks every call goes through.

use crate::{Causality, Model, ModelError, Quirks, Variability};
use std::io::Write;

/// The status every call returns, in the standard's order (FMI 2.0 and 3.0 share it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// The instance's mode (the standard's state machine, reduced to what a
/// co-simulation slave without events needs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Mode {
    Instantiated,
    Initialization,
    Step,
    Terminated,
    /// After an error: only reset, free and the getters are allowed.
    Failed,
}

/// Where a message goes: the importer's logger, with a status and a category.
pub type Log = Box<dyn Fn(Status, &str)>;

/// One instance of a model.
pub struct Slave<M: Model> {
    model: M,
    values: Vec<f64>,
    mode: Mode,
    start_time: f64,
    stop_time: Option<f64>,
    log: Log,
    quirks: Quirks,
    /// A [lying reset](Quirks::lying_reset) happened: nothing is computed any more.
    stuck: bool,
}

impl<M: Model> Slave<M> {
    /// A new instance with every variable at its start value.
    pub fn new(resources: Option<String>, log: Log) -> Result<Self, ModelError> {
        let model = M::new(resources.as_deref())?;
        let quirks = model.quirks();
        if quirks.prints_stdout {
            let n = M::info().variables.len();
            print_line(format_args!("Instantiating a system with {n} unknowns."));
        }
        Ok(Slave {
            model,
            values: M::info().start_values(),
            mode: Mode::Instantiated,
            start_time: 0.0,
            stop_time: None,
            log,
            quirks,
            stuck: false,
        })
    }

    pub fn mode(&self) -> Mode {
        self.mode
    }

    pub fn time(&self) -> f64 {
        self.values[0]
    }

    /// Logs `message` and returns `status`, failing the instance on an error.
    pub fn fail(&mut self, status: Status, message: &str) -> Status {
        (self.log)(status, message);
        if matches!(status, Status::Error | Status::Fatal) {
            self.mode = Mode::Failed;
        }
        status
    }

    /// Refuses a call in the wrong mode.
    fn require(&mut self, call: &str, allowed: &[Mode]) -> Result<(), Status> {
        if allowed.contains(&self.mode) {
            Ok(())
        } else {
            let message = format!("{call} is not allowed in mode {:?}", self.mode);
            Err(self.fail(Status::Error, &message))
        }
    }

    /// `SetupExperiment` (FMI 2.0) or the arguments of `EnterInitializationMode` (3.0).
    pub fn setup(&mut self, start_time: f64, stop_time: Option<f64>) -> Status {
        if let Err(s) = self.require("setting up the experiment", &[Mode::Instantiated]) {
            return s;
        }
        if !start_time.is_finite() || stop_time.is_some_and(|t| t.is_nan() || t < start_time) {
            return self.fail(
                Status::Error,
                &format!("bad experiment: start {start_time}, stop {stop_time:?}"),
            );
        }
        if self.quirks.discard_before_setup {
            self.values = M::info().start_values();
        }
        self.start_time = start_time;
        self.stop_time = stop_time;
        self.values[0] = start_time;
        Status::Ok
    }

    pub fn enter_initialization(&mut self) -> Status {
        match self.require("entering initialization mode", &[Mode::Instantiated]) {
            Ok(()) => {
                self.mode = Mode::Initialization;
                Status::Ok
            }
            Err(s) => s,
        }
    }

    pub fn exit_initialization(&mut self) -> Status {
        if let Err(s) = self.require("exiting initialization mode", &[Mode::Initialization]) {
            return s;
        }
        if let Err(e) = self.check_ranges(&[Causality::Parameter, Causality::Input]) {
            return self.fail(Status::Error, &e.to_string());
        }
        if self.stuck {
            self.mode = Mode::Step;
            return Status::Ok;
        }
        match self.model.initialize(&mut self.values, self.start_time) {
            Ok(()) => {
                self.mode = Mode::Step;
                self.check_outputs("initialization")
            }
            Err(e) => self.fail(Status::Error, &e.to_string()),
        }
    }

    /// One communication step from `t` by `h`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Status {
        if self.quirks.prints_stdout {
            print_line(format_args!("step at t={t}"));
        }
        if let Err(s) = self.require("a step", &[Mode::Step]) {
            return s;
        }
        if self.stuck {
            return Status::Ok;
        }
        let now = self.values[0];
        if h.is_nan() || h <= 0.0 || !h.is_finite() {
            return self.fail(Status::Error, &format!("bad communication step size {h}"));
        }
        if (t - now).abs() > 1e-9 * now.abs().max(1.0) {
            return self.fail(
                Status::Error,
                &format!("the step starts at {t}, but the model is at time {now}"),
            );
        }
        if let Some(stop) = self.stop_time {
            if t + h > stop + 1e-9 * stop.abs().max(1.0) {
                return self.fail(
                    Status::Error,
                    &format!("a step to {} goes past the stop time {stop}", t + h),
                );
            }
        }
        if let Err(e) = self.check_ranges(&[Causality::Input]) {
            return self.fail(Status::Error, &e.to_string());
        }
        if let Err(e) = self.model.step(&mut self.values, t, h) {
            return self.fail(Status::Error, &e.to_string());
        }
        self.values[0] = t + h;
        self.check_outputs("the step")
    }

    /// Refuses values outside the declared `[min, max]` of variables of these causalities
    /// (fault magnitudes are declared in [0, 1]).
    fn check_ranges(&self, causalities: &[Causality]) -> Result<(), RangeError> {
        for (v, &x) in M::info().variables.iter().zip(&self.values) {
            if !causalities.contains(&v.causality) {
                continue;
            }
            let (lo, hi) = (
                v.min.unwrap_or(f64::NEG_INFINITY),
                v.max.unwrap_or(f64::INFINITY),
            );
            if !(lo..=hi).contains(&x) {
                return Err(RangeError {
                    causality: v.causality,
                    name: v.name,
                    value: x,
                    min: lo,
                    max: hi,
                });
            }
        }
        Ok(())
    }

    fn check_outputs(&mut self, after: &str) -> Status {
        let vars = M::info().variables;
        let bad = vars
            .iter()
            .zip(&self.values)
            .find(|(v, x)| v.causality == Causality::Output && !x.is_finite());
        match bad {
            Some((v, x)) => {
                let message = format!("output `{}` is {x} after {after}", v.name);
                self.fail(Status::Error, &message)
            }
            None => Status::Ok,
        }
    }

    pub fn terminate(&mut self) -> Status {
        match self.require("terminate", &[Mode::Step]) {
            Ok(()) => {
                self.mode = Mode::Terminated;
                Status::Ok
            }
            Err(s) => s,
        }
    }

    /// Back to the state right after instantiation. The model is kept (what it read at
    /// instantiation, such as resource files, stays): `initialize` rebuilds its state.
    /// With [`Quirks::lying_reset`] only the mode goes back; the values stay and the
    /// instance is stuck.
    pub fn reset(&mut self) -> Status {
        if self.quirks.lying_reset {
            self.stuck = true;
            self.mode = Mode::Instantiated;
            return Status::Ok;
        }
        self.values = M::info().start_values();
        self.mode = Mode::Instantiated;
        self.start_time = 0.0;
        self.stop_time = None;
        Status::Ok
    }

    /// Sets real variables, refusing those whose causality, variability or the mode
    /// forbid it.
    pub fn set(&mut self, vrs: &[u32], values: &[f64]) -> Status {
        let vars = M::info().variables;
        for (&vr, &x) in vrs.iter().zip(values) {
            let Some(v) = vars.get(vr as usize) else {
                return self.fail(
                    Status::Error,
                    &format!("no variable has value reference {vr}"),
                );
            };
            let before_step = matches!(self.mode, Mode::Instantiated | Mode::Initialization);
            let ok = match (v.causality, v.variability) {
                (Causality::Input, _) => before_step || self.mode == Mode::Step,
                (Causality::Parameter, Variability::Tunable) => {
                    before_step || self.mode == Mode::Step
                }
                (Causality::Parameter, _) => before_step,
                _ => false,
            };
            if !ok {
                let message = format!(
                    "`{}` ({} {}) cannot be set in mode {:?}",
                    v.name,
                    v.variability.as_str(),
                    v.causality.as_str(),
                    self.mode
                );
                return self.fail(Status::Error, &message);
            }
            if !x.is_finite() {
                return self.fail(Status::Error, &format!("`{}` cannot be set to {x}", v.name));
            }
            self.values[vr as usize] = x;
        }
        Status::Ok
    }

    /// Reads integer variables (those the model answers for with [`Model::integer`]).
    pub fn get_integer(&mut self, call: &str, vrs: &[u32], out: &mut [i32]) -> Status {
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            match self.model.integer(vr) {
                Some(x) => *o = x,
                None => {
                    let message = format!("{call}: no integer variable has value reference {vr}");
                    return self.fail(Status::Error, &message);
                }
            }
        }
        Status::Ok
    }

    /// Reads real variables.
    pub fn get(&mut self, vrs: &[u32], out: &mut [f64]) -> Status {
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            match self.values.get(vr as usize) {
                Some(&x) => *o = x,
                None => {
                    let message = format!("no variable has value reference {vr}");
                    (self.log)(Status::Error, &message);
                    return Status::Error;
                }
            }
        }
        Status::Ok
    }
}

/// A parameter or input outside its declared `[min, max]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RangeError {
    pub causality: Causality,
    pub name: &'static str,
    pub value: f64,
    pub min: f64,
    pub max: f64,
}

impl std::fmt::Display for RangeError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} `{}` = {} is outside its range [{}, {}]",
            self.causality.as_str(),
            self.name,
            self.value,
            self.min,
            self.max
        )
    }
}

impl std::error::Error for RangeError {}

/// A line on the process's stdout; a closed or full stdout is ignored, never a panic.
fn print_line(line: std::fmt::Arguments) {
    let mut out = std::io::stdout().lock();
    let _ = out.write_fmt(line).and_then(|()| out.write_all(b"\n"));
    let _ = out.flush();
}

#[cfg(test)]
#[path = "slave_tests.rs"]
mod tests;
