//! One co-simulation instance of an FMU, over either FMI version, with errors that carry
//! the FMU's own log messages.

use crate::import::{Fmu, Import};
use crate::logs;
use fmi::fmi2::instance::{CoSimulation as _, Common as _};
use fmi::fmi3::{CoSimulation as _, Fmi3Model as _, GetSet as _};
use fmi::traits::FmiInstance;

enum Inner {
    V2(Box<fmi::fmi2::instance::InstanceCS>),
    V3(Box<fmi::fmi3::instance::InstanceCS>),
}

/// An instance. Not shared between threads; one per worker.
pub struct Instance {
    inner: Inner,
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
        Ok(Instance { inner })
    }

    /// Sets real variables (value references and values of equal length).
    pub fn set_reals(&mut self, vrs: &[u32], values: &[f64]) -> Result<(), CallError> {
        if vrs.len() != values.len() {
            return Err(CallError(format!(
                "{} value references but {} values",
                vrs.len(),
                values.len()
            )));
        }
        match &mut self.inner {
            Inner::V2(i) => check("fmi2SetReal", i.set_real(vrs, values)),
            Inner::V3(i) => check("fmi3SetFloat64", i.set_float64(vrs, values)),
        }
    }

    /// Reads real variables. The lengths are checked here: the `fmi` crate panics on a
    /// mismatch.
    pub fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), CallError> {
        if vrs.len() != out.len() {
            return Err(CallError(format!(
                "{} value references but room for {} values",
                vrs.len(),
                out.len()
            )));
        }
        match &mut self.inner {
            Inner::V2(i) => check("fmi2GetReal", i.get_real(vrs, out)),
            Inner::V3(i) => check("fmi3GetFloat64", i.get_float64(vrs, out)),
        }
    }

    /// Sets the experiment up and enters initialization mode (FMI 2.0 also sets the
    /// experiment up here, as FMI 3.0 does in one call).
    pub fn enter_initialization(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), CallError> {
        match &mut self.inner {
            Inner::V2(i) => check(
                "fmi2SetupExperiment/EnterInitializationMode",
                FmiInstance::enter_initialization_mode(&mut **i, tolerance, start, stop),
            ),
            Inner::V3(i) => check(
                "fmi3EnterInitializationMode",
                FmiInstance::enter_initialization_mode(&mut **i, tolerance, start, stop),
            ),
        }
    }

    pub fn exit_initialization(&mut self) -> Result<(), CallError> {
        match &mut self.inner {
            Inner::V2(i) => check(
                "fmi2ExitInitializationMode",
                FmiInstance::exit_initialization_mode(&mut **i),
            ),
            Inner::V3(i) => check(
                "fmi3ExitInitializationMode",
                FmiInstance::exit_initialization_mode(&mut **i),
            ),
        }
    }

    /// One communication step. An FMU that asks to stop early or returns early fails it.
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), CallError> {
        match &mut self.inner {
            Inner::V2(i) => check("fmi2DoStep", i.do_step(t, h, true)),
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
                if terminate || early {
                    return Err(failed(
                        "fmi3DoStep",
                        format!("terminateSimulation={terminate}, earlyReturn={early} at {last}"),
                    ));
                }
                Ok(())
            }
        }
    }

    pub fn terminate(&mut self) -> Result<(), CallError> {
        match &mut self.inner {
            Inner::V2(i) => check("fmi2Terminate", FmiInstance::terminate(&mut **i)),
            Inner::V3(i) => check("fmi3Terminate", FmiInstance::terminate(&mut **i)),
        }
    }

    /// Back to the state right after instantiation.
    pub fn reset(&mut self) -> Result<(), CallError> {
        match &mut self.inner {
            Inner::V2(i) => check("fmi2Reset", FmiInstance::reset(&mut **i)),
            Inner::V3(i) => check("fmi3Reset", FmiInstance::reset(&mut **i)),
        }
    }
}
