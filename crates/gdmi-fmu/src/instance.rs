//! One co-simulation instance of an FMU, over either FMI version, with errors that carry
//! the FMU's own log messages. Values of every numeric and Boolean type go in and out as
//! `f64`; a function the library lacks is an error here, never a call into nothing.

use crate::binary::accessor;
use crate::description::FmiVersion;
use crate::import::{Fmu, Import};
use crate::logs;
use crate::value::{fmi3_ints, ValueKind};
use fmi::fmi2::instance::{CoSimulation as _, Common as V2Common, InstanceCS as V2Instance};
use fmi::fmi3::instance::InstanceCS as V3Instance;
use fmi::fmi3::{CoSimulation as _, Common as V3Common, Fmi3Model as _, GetSet as _};
use std::collections::BTreeSet;

enum Inner {
    V2(Box<V2Instance>),
    V3(Box<V3Instance>),
}

/// An instance. Not shared between threads; one per worker.
pub struct Instance {
    inner: Inner,
    missing: BTreeSet<&'static str>,
    /// Scratch buffers for the conversions to and from `f64`.
    ints: Vec<i64>,
    uints: Vec<u64>,
}

/// What failed in a call: the call, the status, and what the FMU logged meanwhile.
#[derive(Debug, Clone, PartialEq)]
pub struct CallError(pub String);

impl std::fmt::Display for CallError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

fn failed(call: &str, status: impl std::fmt::Debug) -> CallError {
    let logged = logs::drain();
    if logged.is_empty() {
        CallError(format!("{call} returned {status:?}"))
    } else {
        CallError(format!(
            "{call} returned {status:?}; the FMU said: {}",
            logged.join(" | ")
        ))
    }
}

fn check<T, E: std::fmt::Debug>(call: &str, r: Result<T, E>) -> Result<(), CallError> {
    r.map(|_| ()).map_err(|e| failed(call, e))
}

/// How a communication step ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Step {
    /// The step reached its end.
    Done,
    /// The FMU asked to end the simulation; it got as far as `time`.
    Terminated { time: f64 },
}

impl Instance {
    /// A new co-simulation instance of `fmu`, with the FMU's logging on (so that its
    /// messages can explain a failure).
    pub fn new(fmu: &Fmu, name: &str) -> Result<Self, CallError> {
        logs::drain();
        let inner = match &fmu.import {
            Import::V2(i) => i
                .instantiate_cs(name, false, true)
                .map(|i| Inner::V2(Box::new(i))),
            Import::V3(i) => i
                .instantiate_cs(name, false, true, false, false, &[])
                .map(|i| Inner::V3(Box::new(i))),
        }
        .map_err(|e| failed("instantiation", e))?;
        Ok(Instance {
            inner,
            missing: fmu.binary.missing.clone(),
            ints: vec![],
            uints: vec![],
        })
    }

    fn version(&self) -> FmiVersion {
        match self.inner {
            Inner::V2(_) => FmiVersion::V2,
            Inner::V3(_) => FmiVersion::V3,
        }
    }

    /// The FMI function that reads (`get`) or writes values of `kind`, if the library
    /// has it.
    fn accessor(&self, kind: ValueKind, get: bool) -> Result<&'static str, CallError> {
        let name = accessor(self.version(), kind, get).ok_or_else(|| {
            CallError(format!(
                "FMI {} has no {} for values of type {kind}",
                self.version(),
                if get { "getter" } else { "setter" }
            ))
        })?;
        if self.missing.contains(name) {
            return Err(CallError(format!(
                "the FMU's library has no {name}, needed for its {kind} variables"
            )));
        }
        Ok(name)
    }

    /// Sets variables of one kind: `values` holds `n` values in all for the value
    /// references `vrs` (more than one per reference for FMI 3.0 arrays). Each value
    /// must be one the kind holds exactly (see [`ValueKind::check_settable`]).
    pub fn set(&mut self, kind: ValueKind, vrs: &[u32], values: &[f64]) -> Result<(), CallError> {
        let call = self.accessor(kind, false)?;
        if values.len() < vrs.len()
            || (self.version() == FmiVersion::V2 && values.len() != vrs.len())
        {
            return Err(CallError(format!(
                "{call}: {} value references but {} values",
                vrs.len(),
                values.len()
            )));
        }
        for &x in values {
            kind.check_settable(x)
                .map_err(|e| CallError(format!("{call}: {e}")))?;
        }
        self.ints.clear();
        self.ints.extend(values.iter().map(|&x| x as i64));
        let ints = &self.ints;
        macro_rules! v3 {
            ($i:expr, $f:ident, $t:ty) => {{
                let v: Vec<$t> = ints.iter().map(|&x| x as $t).collect();
                check(call, $i.$f(vrs, &v))
            }};
        }
        match &mut self.inner {
            Inner::V2(i) => match kind {
                ValueKind::Float64 => check(call, i.set_real(vrs, values)),
                ValueKind::Boolean => {
                    let v: Vec<i32> = ints.iter().map(|&x| i32::from(x != 0)).collect();
                    check(call, i.set_boolean(vrs, &v))
                }
                _ => {
                    let v: Vec<i32> = ints.iter().map(|&x| x as i32).collect();
                    check(call, i.set_integer(vrs, &v))
                }
            },
            Inner::V3(i) => match kind {
                ValueKind::Float64 => check(call, i.set_float64(vrs, values)),
                ValueKind::Float32 => {
                    let v: Vec<f32> = values.iter().map(|&x| x as f32).collect();
                    check(call, i.set_float32(vrs, &v))
                }
                ValueKind::Boolean => {
                    let v: Vec<bool> = ints.iter().map(|&x| x != 0).collect();
                    check(call, i.set_boolean(vrs, &v))
                }
                ValueKind::UInt64 => v3!(i, set_uint64, u64),
                _ => fmi3_ints!(set kind, v3!(i), _ => v3!(i, set_int64, i64)),
            },
        }
    }

    /// Reads variables of one kind into `out` (its length: all their values; FMI 2.0
    /// has one per reference). An integer beyond ±2^53 is an error: an `f64` cannot
    /// hold it exactly.
    pub fn get(&mut self, kind: ValueKind, vrs: &[u32], out: &mut [f64]) -> Result<(), CallError> {
        let call = self.accessor(kind, true)?;
        if out.len() < vrs.len() || (self.version() == FmiVersion::V2 && out.len() != vrs.len()) {
            return Err(CallError(format!(
                "{call}: {} value references but room for {} values",
                vrs.len(),
                out.len()
            )));
        }
        let n = out.len();
        macro_rules! ints {
            ($i:expr, $f:ident, $t:ty) => {{
                let mut v: Vec<$t> = vec![0 as $t; n];
                check(call, $i.$f(vrs, &mut v))?;
                self.ints.clear();
                self.ints.extend(v.iter().map(|&x| x as i64));
            }};
        }
        match &mut self.inner {
            Inner::V2(i) => match kind {
                ValueKind::Float64 => return check(call, i.get_real(vrs, out)),
                ValueKind::Boolean => ints!(i, get_boolean, i32),
                _ => ints!(i, get_integer, i32),
            },
            Inner::V3(i) => match kind {
                ValueKind::Float64 => return check(call, i.get_float64(vrs, out)),
                ValueKind::Float32 => {
                    let mut v = vec![0f32; n];
                    check(call, i.get_float32(vrs, &mut v))?;
                    for (o, x) in out.iter_mut().zip(v) {
                        *o = f64::from(x);
                    }
                    return Ok(());
                }
                ValueKind::Boolean => {
                    let mut v = vec![false; n];
                    check(call, i.get_boolean(vrs, &mut v))?;
                    for (o, x) in out.iter_mut().zip(v) {
                        *o = if x { 1.0 } else { 0.0 };
                    }
                    return Ok(());
                }
                ValueKind::UInt64 => {
                    self.uints.resize(n, 0);
                    check(call, i.get_uint64(vrs, &mut self.uints))?;
                    for (o, &x) in out.iter_mut().zip(&self.uints) {
                        if x > 1 << 53 {
                            return Err(CallError(format!(
                                "{call}: the value {x} cannot be held exactly by gdmi (beyond 2^53)"
                            )));
                        }
                        *o = x as f64;
                    }
                    return Ok(());
                }
                _ => fmi3_ints!(get kind, ints!(i), _ => ints!(i, get_int64, i64)),
            },
        }
        for (o, &x) in out.iter_mut().zip(&self.ints) {
            if x.unsigned_abs() > 1 << 53 {
                return Err(CallError(format!(
                    "{call}: the value {x} cannot be held exactly by gdmi (beyond ±2^53)"
                )));
            }
            *o = if kind == ValueKind::Boolean {
                f64::from(u8::from(x != 0))
            } else {
                x as f64
            };
        }
        Ok(())
    }

    /// Sets real variables (value references and values of equal length).
    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), CallError> {
        self.set(ValueKind::Float64, vrs, values)
    }

    /// Reads real variables.
    pub fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), CallError> {
        self.get(ValueKind::Float64, vrs, out)
    }

    /// FMI 2.0's `fmi2SetupExperiment`; FMI 3.0 passes the same to
    /// [`enter_initialization`](Self::enter_initialization) and has nothing to do here.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), CallError> {
        match &mut self.inner {
            Inner::V2(i) => check(
                "fmi2SetupExperiment",
                i.setup_experiment(tolerance, start, stop),
            ),
            Inner::V3(_) => Ok(()),
        }
    }

    /// Enters initialization mode (FMI 3.0 with the experiment's tolerance, start and
    /// stop; FMI 2.0 got them from [`setup_experiment`](Self::setup_experiment)).
    pub fn enter_initialization(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), CallError> {
        self.either(
            (
                "fmi2EnterInitializationMode",
                V2Common::enter_initialization_mode,
            ),
            ("fmi3EnterInitializationMode", |i| {
                V3Common::enter_initialization_mode(i, tolerance, start, stop)
            }),
        )
    }

    pub fn exit_initialization(&mut self) -> Result<(), CallError> {
        self.either(
            (
                "fmi2ExitInitializationMode",
                V2Common::exit_initialization_mode,
            ),
            (
                "fmi3ExitInitializationMode",
                V3Common::exit_initialization_mode,
            ),
        )
    }

    /// A call both versions have: FMI 2.0's `v2` or FMI 3.0's `v3`, each with the name
    /// of the FMI function it calls.
    fn either<A, B, E2: std::fmt::Debug, E3: std::fmt::Debug>(
        &mut self,
        v2: (&str, impl FnOnce(&mut V2Instance) -> Result<A, E2>),
        v3: (&str, impl FnOnce(&mut V3Instance) -> Result<B, E3>),
    ) -> Result<(), CallError> {
        match &mut self.inner {
            Inner::V2(i) => check(v2.0, v2.1(i)),
            Inner::V3(i) => check(v3.0, v3.1(i)),
        }
    }

    /// One communication step. As FMPy: an FMU that asks to terminate (FMI 3.0
    /// `terminateSimulation`; FMI 2.0 a discarded step with `fmi2Terminated`) ends the
    /// run where it got to; an early return (not allowed at instantiation) fails it.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<Step, CallError> {
        let missing = &self.missing;
        match &mut self.inner {
            Inner::V2(i) => match i.do_step(t, h, true) {
                Ok(_) => Ok(Step::Done),
                Err(fmi::fmi2::Fmi2Error::Discard) => {
                    let discarded = failed("fmi2DoStep", "Discard");
                    if missing.contains("fmi2GetBooleanStatus")
                        || missing.contains("fmi2GetRealStatus")
                    {
                        return Err(discarded);
                    }
                    match i.terminated() {
                        Ok(true) => {
                            let time = i.last_successful_time().map_err(|e| {
                                failed("fmi2GetRealStatus(fmi2LastSuccessfulTime)", e)
                            })?;
                            Ok(Step::Terminated { time })
                        }
                        _ => Err(discarded),
                    }
                }
                Err(e) => Err(failed("fmi2DoStep", e)),
            },
            Inner::V3(i) => {
                let (mut event, mut terminate, mut early, mut last) = (false, false, false, t);
                let r = i.do_step(
                    t,
                    h,
                    true,
                    &mut event,
                    &mut terminate,
                    &mut early,
                    &mut last,
                );
                check("fmi3DoStep", r)?;
                if early {
                    return Err(failed(
                        "fmi3DoStep",
                        format!("an early return at {last}, which gdmi did not allow"),
                    ));
                }
                if terminate {
                    return Ok(Step::Terminated { time: t + h });
                }
                Ok(Step::Done)
            }
        }
    }

    pub fn terminate(&mut self) -> Result<(), CallError> {
        self.either(
            ("fmi2Terminate", V2Common::terminate),
            ("fmi3Terminate", V3Common::terminate),
        )
    }

    /// Back to the state right after instantiation, as the FMU claims (see the reset
    /// policy of [`Runner`](crate::Runner): a claim gdmi checks once).
    pub fn reset(&mut self) -> Result<(), CallError> {
        let name = match self.inner {
            Inner::V2(_) => "fmi2Reset",
            Inner::V3(_) => "fmi3Reset",
        };
        if self.missing.contains(name) {
            return Err(CallError(format!("the FMU's library has no {name}")));
        }
        self.either((name, V2Common::reset), (name, V3Common::reset))
    }
}
