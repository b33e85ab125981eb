//! The version-independent co-simulation instance: the variable values, the mode
//! machine of the standard, and the checks every call goes through.

use crate::{Causality, Model, Quirks, Variability};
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
    pub fn new(resources: Option<String>, log: Log) -> Result<Self, String> {
        let model = M::new(resources.as_deref())?;
        let quirks = model.quirks();
        if quirks.prints_stdout {
            let n = M::info().variables.len();
            print_line(format_args!("Instantiating a system with {n} unknowns."));
        }
        Ok(Slave {
            model,
            values: start_values::<M>(),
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
            self.values = start_values::<M>();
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
            return self.fail(Status::Error, &e);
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
            Err(e) => self.fail(Status::Error, &e),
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
            return self.fail(Status::Error, &e);
        }
        if let Err(e) = self.model.step(&mut self.values, t, h) {
            return self.fail(Status::Error, &e);
        }
        self.values[0] = t + h;
        self.check_outputs("the step")
    }

    /// Refuses values outside the declared `[min, max]` of variables of these causalities
    /// (fault magnitudes are declared in [0, 1]).
    fn check_ranges(&self, causalities: &[Causality]) -> Result<(), String> {
        for (v, &x) in M::info().variables.iter().zip(&self.values) {
            if !causalities.contains(&v.causality) {
                continue;
            }
            let (lo, hi) = (
                v.min.unwrap_or(f64::NEG_INFINITY),
                v.max.unwrap_or(f64::INFINITY),
            );
            if !(lo..=hi).contains(&x) {
                return Err(format!(
                    "{} `{}` = {x} is outside its range [{lo}, {hi}]",
                    v.causality.as_str(),
                    v.name
                ));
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
        self.values = start_values::<M>();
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

/// A line on the process's stdout; a closed or full stdout is ignored, never a panic.
fn print_line(line: std::fmt::Arguments) {
    let mut out = std::io::stdout().lock();
    let _ = out.write_fmt(line).and_then(|()| out.write_all(b"\n"));
    let _ = out.flush();
}

fn start_values<M: Model>() -> Vec<f64> {
    M::info()
        .variables
        .iter()
        .map(|v| v.start.unwrap_or(0.0))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Experiment, ModelInfo, Variable};

    static VARS: [Variable; 4] = [
        Variable::time(),
        Variable::parameter("p", 1.0, "", "offset"),
        Variable::input("u", 2.0, (-10.0, 10.0), "", "rate"),
        Variable::output("y", "", "p + u * elapsed time"),
    ];

    static INFO: ModelInfo = ModelInfo {
        model_name: "ramp",
        model_identifier: "ramp",
        description: "",
        experiment: Experiment {
            start: 0.0,
            stop: 1.0,
            step: 0.5,
        },
        variables: &VARS,
    };

    /// y = p + ∫u dt; its quirks are named by the `resources` argument.
    struct Ramp {
        quirks: Quirks,
    }

    impl Model for Ramp {
        fn info() -> &'static ModelInfo {
            &INFO
        }
        fn new(resources: Option<&str>) -> Result<Self, String> {
            let named = |q: &str| resources.is_some_and(|r| r.contains(q));
            Ok(Ramp {
                quirks: Quirks {
                    discard_before_setup: named("discard"),
                    lying_reset: named("lying"),
                    prints_stdout: named("prints"),
                },
            })
        }
        fn initialize(&mut self, v: &mut [f64], _start_time: f64) -> Result<(), String> {
            v[3] = v[1];
            Ok(())
        }
        fn step(&mut self, v: &mut [f64], _t: f64, h: f64) -> Result<(), String> {
            v[3] += v[2] * h;
            Ok(())
        }
        fn quirks(&self) -> Quirks {
            self.quirks
        }
    }

    fn slave(quirks: &str) -> Slave<Ramp> {
        Slave::new(Some(quirks.to_string()), Box::new(|_, _| {})).unwrap()
    }

    /// Sets p and u (before set-up when `early`), runs two steps of 0.5 and returns
    /// (time, y) after each communication point.
    fn run(s: &mut Slave<Ramp>, p: f64, u: f64, early: bool) -> Vec<(f64, f64)> {
        let mut points = Vec::new();
        let mut read = |s: &mut Slave<Ramp>| {
            let mut y = [0.0];
            assert_eq!(s.get(&[3], &mut y), Status::Ok);
            points.push((s.time(), y[0]));
        };
        if early {
            assert_eq!(s.set(&[1, 2], &[p, u]), Status::Ok);
        }
        assert_eq!(s.setup(0.0, Some(1.0)), Status::Ok);
        if !early {
            assert_eq!(s.set(&[1], &[p]), Status::Ok);
        }
        assert_eq!(s.enter_initialization(), Status::Ok);
        if !early {
            assert_eq!(s.set(&[2], &[u]), Status::Ok);
        }
        assert_eq!(s.exit_initialization(), Status::Ok);
        read(s);
        for t in [0.0, 0.5] {
            assert_eq!(s.do_step(t, 0.5), Status::Ok);
            read(s);
        }
        points
    }

    #[test]
    fn without_quirks_a_reset_instance_repeats_its_run() {
        let mut s = slave("");
        let first = run(&mut s, 3.0, 4.0, true);
        assert_eq!(first, [(0.0, 3.0), (0.5, 5.0), (1.0, 7.0)]);
        assert_eq!(s.terminate(), Status::Ok);
        assert_eq!(s.reset(), Status::Ok);
        assert_eq!(run(&mut s, 3.0, 4.0, true), first);
        assert_eq!(s.get_integer("get", &[], &mut []), Status::Ok);
        assert_eq!(s.get_integer("get", &[0], &mut [0]), Status::Error);
        assert_eq!(s.mode(), Mode::Failed);
    }

    #[test]
    fn discard_before_setup_forgets_only_what_was_set_before_it() {
        let mut s = slave("discard");
        // p and u go back to their starts, 1 and 2.
        assert_eq!(
            run(&mut s, 3.0, 4.0, true),
            [(0.0, 1.0), (0.5, 2.0), (1.0, 3.0)]
        );
        assert_eq!(s.reset(), Status::Ok);
        assert_eq!(
            run(&mut s, 3.0, 4.0, false),
            [(0.0, 3.0), (0.5, 5.0), (1.0, 7.0)]
        );
    }

    #[test]
    fn a_lying_reset_says_ok_but_the_next_runs_compute_nothing() {
        let mut s = slave("lying");
        assert_eq!(
            run(&mut s, 3.0, 4.0, true),
            [(0.0, 3.0), (0.5, 5.0), (1.0, 7.0)]
        );
        assert_eq!(s.terminate(), Status::Ok);
        for _ in 0..2 {
            assert_eq!(s.reset(), Status::Ok);
            assert_eq!(s.mode(), Mode::Instantiated);
            assert_eq!(
                run(&mut s, 0.0, 1.0, true),
                [(0.0, 7.0), (0.0, 7.0), (0.0, 7.0)]
            );
            assert_eq!(s.terminate(), Status::Ok);
        }
    }
}
