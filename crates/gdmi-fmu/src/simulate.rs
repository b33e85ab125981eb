//! A co-simulation run: start values, initialisation, communication steps from start to
//! stop, outputs recorded at every communication point — the way FMPy's `simulate_fmu`
//! does it, so that both give the same numbers on the same FMU.

use crate::description::Description;
use crate::import::Fmu;
use crate::instance::{CallError, Instance};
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

    /// Number of communication steps of a run.
    pub fn steps(&self) -> usize {
        ((self.stop - self.start) / self.step * (1.0 + 1e-9)).ceil() as usize
    }
}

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

/// Python's `math.isclose` with its default relative tolerance (FMPy's loop uses it).
fn isclose(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// Recorded signals: `time` and one column per recorded variable.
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

/// Runs an FMU again and again on one instance, resetting it in between (and making a
/// new one when a reset fails).
pub struct Runner {
    fmu: Arc<Fmu>,
    instance: Option<Instance>,
    /// The instance has run since it was made or reset.
    used: bool,
}

impl Runner {
    pub fn new(fmu: Arc<Fmu>) -> Self {
        Runner {
            fmu,
            instance: None,
            used: false,
        }
    }

    pub fn fmu(&self) -> &Arc<Fmu> {
        &self.fmu
    }

    /// A fresh instance, reset or made anew.
    fn fresh(&mut self) -> Result<&mut Instance, CallError> {
        if self.used {
            self.used = false;
            let reset = match self.instance.as_mut() {
                Some(i) => i.reset().is_ok(),
                None => false,
            };
            if !reset {
                self.instance = None;
            }
        }
        if self.instance.is_none() {
            self.instance = Some(Instance::new(&self.fmu, &self.fmu.description.model_name)?);
        }
        self.used = true;
        Ok(self.instance.as_mut().expect("made above"))
    }

    /// One run: `start_values` (value reference, value) are set before initialisation
    /// (parameters, and inputs held for the whole run); `record` are read at every
    /// communication point and must be finite.
    pub fn run(
        &mut self,
        experiment: &Experiment,
        start_values: &[(u32, f64)],
        record: &[u32],
        limit: Option<Duration>,
    ) -> Result<Trace, RunError> {
        self.run_scheduled(experiment, start_values, &[], record, limit)
    }

    /// [`run`](Self::run), with inputs that follow `schedules` (set before
    /// initialisation when they have begun by the start time, then before the step from
    /// each communication point where their value changes).
    pub fn run_scheduled(
        &mut self,
        experiment: &Experiment,
        start_values: &[(u32, f64)],
        schedules: &[Schedule],
        record: &[u32],
        limit: Option<Duration>,
    ) -> Result<Trace, RunError> {
        let began = Instant::now();
        let names: Vec<String> = record
            .iter()
            .map(|vr| {
                self.fmu
                    .description
                    .variables
                    .iter()
                    .find(|v| v.value_reference == *vr)
                    .map_or_else(|| format!("#{vr}"), |v| v.name.clone())
            })
            .collect();
        let e = *experiment;
        // What the FMU logged before this run explains nothing in it.
        crate::logs::drain();
        let inst = self.fresh()?;
        let (vrs, values): (Vec<u32>, Vec<f64>) = start_values.iter().copied().unzip();
        inst.set_reals(&vrs, &values)?;
        let mut applied: Vec<Option<f64>> = schedules.iter().map(|s| s.value_at(e.start)).collect();
        for (s, v) in schedules.iter().zip(&applied) {
            if let Some(v) = v {
                inst.set_reals(&[s.vr], &[*v])?;
            }
        }
        inst.enter_initialization(e.tolerance, e.start, Some(e.stop))?;
        inst.exit_initialization()?;
        let mut trace = Trace {
            time: Vec::with_capacity(e.steps() + 1),
            columns: vec![Vec::with_capacity(e.steps() + 1); record.len()],
        };
        let mut row = vec![0.0; record.len()];
        let mut sample = |inst: &mut Instance, time: f64, trace: &mut Trace| {
            inst.get_reals(record, &mut row)?;
            if let Some(i) = row.iter().position(|v| !v.is_finite()) {
                return Err(RunError::NonFinite {
                    variable: names[i].clone(),
                    time,
                    value: row[i],
                });
            }
            trace.time.push(time);
            for (c, &v) in trace.columns.iter_mut().zip(&row) {
                c.push(v);
            }
            Ok(())
        };
        let mut time = e.start;
        sample(inst, time, &mut trace)?;
        let mut n = 0u64;
        loop {
            if time > e.stop || isclose(time, e.stop) {
                break;
            }
            if let Some(limit) = limit {
                if began.elapsed() > limit {
                    return Err(RunError::Timeout { limit, time });
                }
            }
            let regular = e.start + (n + 1) as f64 * e.step;
            let mut next = regular;
            if next > e.stop && !isclose(next, e.stop) {
                next = e.stop;
            }
            for (s, last) in schedules.iter().zip(applied.iter_mut()) {
                let now = s.value_at(time);
                if now != *last {
                    if let Some(v) = now {
                        inst.set_reals(&[s.vr], &[v])?;
                    }
                    *last = now;
                }
            }
            inst.do_step(time, next - time)?;
            time = next;
            sample(inst, time, &mut trace)?;
            if isclose(time, regular) {
                n += 1;
            }
        }
        inst.terminate()?;
        Ok(trace)
    }
}

/// A number the way Python's `repr` writes a float (FMPy's CSV): shortest round-trip
/// digits, fixed notation for exponents from −4 to 15, otherwise `1.5e-05`, `2e+16`.
pub fn python_float(x: f64) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    if x == 0.0 {
        return if x.is_sign_negative() {
            "-0.0".into()
        } else {
            "0.0".into()
        };
    }
    let sci = format!("{x:e}");
    let (mantissa, exp) = sci.split_once('e').expect("{:e} has an exponent");
    let exp: i32 = exp.parse().expect("an integer exponent");
    let (sign, mantissa) = match mantissa.strip_prefix('-') {
        Some(m) => ("-", m),
        None => ("", mantissa),
    };
    let digits: String = mantissa.chars().filter(|c| *c != '.').collect();
    if (-4..16).contains(&exp) {
        let point = exp + 1;
        let text = if point <= 0 {
            format!("0.{}{digits}", "0".repeat((-point) as usize))
        } else if point as usize >= digits.len() {
            format!("{digits}{}.0", "0".repeat(point as usize - digits.len()))
        } else {
            format!(
                "{}.{}",
                &digits[..point as usize],
                &digits[point as usize..]
            )
        };
        format!("{sign}{text}")
    } else {
        let rest = if digits.len() > 1 {
            format!(".{}", &digits[1..])
        } else {
            String::new()
        };
        let esign = if exp < 0 { '-' } else { '+' };
        format!("{sign}{}{rest}e{esign}{:02}", &digits[..1], exp.abs())
    }
}

/// A trace as FMPy's `write_csv` writes it: a quoted header `"time","<name>",...`, then
/// one row per communication point.
pub fn to_csv(trace: &Trace, names: &[&str]) -> String {
    let mut out = String::from("\"time\"");
    for n in names {
        out.push_str(&format!(",\"{n}\""));
    }
    out.push('\n');
    for (i, t) in trace.time.iter().enumerate() {
        out.push_str(&python_float(*t));
        for c in &trace.columns {
            out.push(',');
            out.push_str(&python_float(c[i]));
        }
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_are_written_as_python_writes_them() {
        for (x, want) in [
            (0.0, "0.0"),
            (1500.0, "1500.0"),
            (0.1, "0.1"),
            (-2.5, "-2.5"),
            (1e-5, "1e-05"),
            (0.0001, "0.0001"),
            (1.5e-7, "1.5e-07"),
            (1e16, "1e+16"),
            (123456789012345.6, "123456789012345.6"),
            (26.472015689_f64, "26.472015689"),
            (2.5e20, "2.5e+20"),
        ] {
            assert_eq!(python_float(x), want, "{x:e}");
        }
    }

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
