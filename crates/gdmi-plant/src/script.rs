//! A scripted experiment on a simulator: inputs that follow piecewise-constant schedules,
//! communication steps from 0 to the stop time, signals recorded at every communication
//! point, and named symptoms read off them as [`Feature`]s.
//!
//! The steps are taken exactly as gdmi's FMU runner takes them (the same communication
//! times, schedule changes applied at the same points), so a built-in plant and the FMU
//! of the same machine record the same traces and give the same symptoms.

use crate::features::{Feature, Window};
use crate::plant::PlantError;
use thiserror::Error;

/// A simulator that a script can drive: inputs set between steps, signals read after.
pub trait Scripted {
    /// Sets input `index` (in the machine's order of inputs).
    fn set_input(&mut self, index: usize, value: f64);
    /// Advances by `dt` seconds with the inputs held.
    fn advance(&mut self, dt: f64);
    /// Writes the present value of every signal, in the machine's order.
    fn read(&self, signals: &mut [f64]);
}

/// The experiment: a stop time, a communication step, and a schedule per input.
#[derive(Debug, Clone, PartialEq)]
pub struct Script {
    /// The run goes from 0 to `stop` [s].
    pub stop: f64,
    /// The communication step [s]: signals are recorded every `step`.
    pub step: f64,
    /// Per input, in the machine's order: `(time, value)` steps, times not decreasing.
    /// Before its first step an input holds its default (the FMU's start value); an empty
    /// schedule holds the default throughout.
    pub inputs: Vec<Vec<(f64, f64)>>,
}

/// Why a script cannot run: what is wrong with its times or schedules.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ScriptError {
    #[error("the stop time must be a finite time after 0, found {stop}")]
    StopTime { stop: f64 },
    #[error("the communication step must be above 0 and at most the stop time, found {step}")]
    Step { step: f64 },
    #[error(
        "expected a schedule for each of the {} inputs ({}), found {found}",
        .inputs.len(),
        .inputs.join(", ")
    )]
    Schedules { inputs: Vec<String>, found: usize },
    #[error("input `{input}`: expected finite times and values")]
    NotFinite { input: String },
    #[error(
        "input `{input}`: the step at {time} s is out of order or outside the run (0 to {stop} s)"
    )]
    OutOfOrder { input: String, time: f64, stop: f64 },
}

impl Script {
    /// Checks the times and values; `names` are the inputs' names, for the message.
    pub fn check(&self, names: &[&str]) -> Result<(), ScriptError> {
        if !(self.stop.is_finite() && self.stop > 0.0) {
            return Err(ScriptError::StopTime { stop: self.stop });
        }
        if !(self.step.is_finite() && self.step > 0.0 && self.step <= self.stop) {
            return Err(ScriptError::Step { step: self.step });
        }
        if self.inputs.len() != names.len() {
            return Err(ScriptError::Schedules {
                inputs: names.iter().map(|n| n.to_string()).collect(),
                found: self.inputs.len(),
            });
        }
        for (steps, name) in self.inputs.iter().zip(names) {
            let mut last = 0.0;
            for &(t, v) in steps {
                if !(t.is_finite() && v.is_finite()) {
                    return Err(ScriptError::NotFinite {
                        input: name.to_string(),
                    });
                }
                if t < last || t > self.stop {
                    return Err(ScriptError::OutOfOrder {
                        input: name.to_string(),
                        time: t,
                        stop: self.stop,
                    });
                }
                last = t;
            }
        }
        Ok(())
    }

    /// Number of communication steps of a run.
    pub fn steps(&self) -> usize {
        (self.stop / self.step * (1.0 + 1e-9)).ceil() as usize
    }

    /// Runs the script on `machine` (already in its initial condition, with the inputs'
    /// `defaults`), recording every signal at every communication point into `rec`.
    pub fn run(&self, machine: &mut impl Scripted, defaults: &[f64], rec: &mut Recording) {
        rec.clear();
        let mut applied: Vec<Option<f64>> = self.inputs.iter().map(|s| value_at(s, 0.0)).collect();
        for (i, d) in defaults.iter().enumerate() {
            let v = applied.get(i).copied().flatten().unwrap_or(*d);
            machine.set_input(i, v);
        }
        rec.sample(machine, 0.0);
        let mut time = 0.0;
        let mut n = 0u64;
        loop {
            if time > self.stop || isclose(time, self.stop) {
                break;
            }
            let regular = (n + 1) as f64 * self.step;
            let mut next = regular;
            if next > self.stop && !isclose(next, self.stop) {
                next = self.stop;
            }
            for (i, (s, last)) in self.inputs.iter().zip(applied.iter_mut()).enumerate() {
                let now = value_at(s, time);
                if now != *last {
                    if let Some(v) = now {
                        machine.set_input(i, v);
                    }
                    *last = now;
                }
            }
            machine.advance(next - time);
            time = next;
            rec.sample(machine, time);
            if isclose(time, regular) {
                n += 1;
            }
        }
    }
}

/// A phase of an experiment on a machine with two inputs: its name, its start [s] and
/// the two inputs' values from then on.
pub type Phase = (&'static str, f64, f64, f64);

impl Script {
    /// The experiment of `phases`, one after the other, each `length` seconds long,
    /// recorded every `step`: each input steps to its value of a phase at its start.
    pub fn phased(phases: &[Phase], length: f64, step: f64) -> Script {
        Script {
            stop: phases.len() as f64 * length,
            step,
            inputs: vec![
                phases.iter().map(|&(_, t, a, _)| (t, a)).collect(),
                phases.iter().map(|&(_, t, _, b)| (t, b)).collect(),
            ],
        }
    }
}

/// The symptoms of [`Script::phased`]'s experiment, for each of `sensors` (sensor `i` is
/// signal `i`), named `<sensor>_<feature>`: the feature `first`, then per phase
/// `<phase>` the mean over its last `end` seconds (its steady reading) and
/// `<phase>_rise` the mean over its first `rise` seconds (the transient). Features
/// outermost, sensors within.
pub fn phase_symptoms(
    sensors: &[&str],
    first: (&str, Feature),
    phases: &[Phase],
    length: f64,
    end: f64,
    rise: f64,
) -> Vec<Symptom> {
    let mean = |from: f64, to: f64| Feature::Mean(Window::between(from, to));
    let mut features = vec![(first.0.to_string(), first.1)];
    for (phase, t, _, _) in phases {
        features.push((phase.to_string(), mean(t + length - end, t + length)));
        features.push((format!("{phase}_rise"), mean(*t, t + rise)));
    }
    let mut out = vec![];
    for (suffix, feature) in features {
        for (signal, s) in sensors.iter().enumerate() {
            out.push(Symptom {
                name: format!("{s}_{suffix}"),
                signal,
                feature,
            });
        }
    }
    out
}

/// The value a schedule gives at communication point `t`, if it has begun (as the FMU
/// runner reads a schedule).
fn value_at(steps: &[(f64, f64)], t: f64) -> Option<f64> {
    steps
        .iter()
        .take_while(|(time, _)| *time <= t || isclose(*time, t))
        .last()
        .map(|&(_, v)| v)
}

/// Python's `math.isclose` with its default relative tolerance (as the FMU runner).
fn isclose(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// The recorded signals of a run: `time`, and one column per signal. Reused between runs
/// so that a plant call allocates nothing.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Recording {
    pub time: Vec<f64>,
    pub columns: Vec<Vec<f64>>,
    row: Vec<f64>,
}

impl Recording {
    /// An empty recording of `signals` signals.
    pub fn new(signals: usize) -> Self {
        Recording {
            time: vec![],
            columns: vec![vec![]; signals],
            row: vec![0.0; signals],
        }
    }

    fn clear(&mut self) {
        self.time.clear();
        self.columns.iter_mut().for_each(Vec::clear);
    }

    fn sample(&mut self, machine: &impl Scripted, time: f64) {
        machine.read(&mut self.row);
        self.time.push(time);
        for (c, &v) in self.columns.iter_mut().zip(&self.row) {
            c.push(v);
        }
    }

    /// The symptom's value on this recording.
    pub fn symptom(&self, s: &Symptom) -> f64 {
        s.feature.of(&self.time, &self.columns[s.signal])
    }
}

/// A named symptom: a feature of one recorded signal.
#[derive(Debug, Clone, PartialEq)]
pub struct Symptom {
    pub name: String,
    /// The signal's index, in the machine's order of signals.
    pub signal: usize,
    pub feature: Feature,
}

/// A fault magnitude of an action, checked to lie in [0, 1] (rounding within 1e-9 of an
/// end is clamped); a diagnosis plant refuses other values as a failed call.
pub fn fault_magnitude(name: &str, v: f64) -> Result<f64, PlantError> {
    if v.is_finite() && (-1e-9..=1.0 + 1e-9).contains(&v) {
        Ok(v.clamp(0.0, 1.0))
    } else {
        Err(PlantError::Failed(format!(
            "fault `{name}` = {v} is outside its range [0, 1]"
        )))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::features::Window;

    /// dx/dt = u, read as x and u.
    struct Integrator {
        x: f64,
        u: f64,
    }

    impl Scripted for Integrator {
        fn set_input(&mut self, _: usize, value: f64) {
            self.u = value;
        }
        fn advance(&mut self, dt: f64) {
            self.x += self.u * dt;
        }
        fn read(&self, s: &mut [f64]) {
            s[0] = self.x;
            s[1] = self.u;
        }
    }

    #[test]
    fn schedules_change_inputs_at_communication_points() {
        let script = Script {
            stop: 1.0,
            step: 0.25,
            inputs: vec![vec![(0.5, 2.0), (0.6, 4.0)]],
        };
        assert!(script.check(&["u"]).is_ok());
        let mut m = Integrator { x: 0.0, u: 0.0 };
        let mut rec = Recording::new(2);
        script.run(&mut m, &[1.0], &mut rec);
        assert_eq!(rec.time, vec![0.0, 0.25, 0.5, 0.75, 1.0]);
        // The default 1 until 0.5; 2 from 0.5; the change at 0.6 takes effect at 0.75.
        // A point records the input held over the step that ended there (as an FMU's
        // input reads before the runner sets the next value).
        assert_eq!(rec.columns[1], vec![1.0, 1.0, 1.0, 2.0, 4.0]);
        assert_eq!(rec.columns[0], vec![0.0, 0.25, 0.5, 1.0, 2.0]);
        let s = Symptom {
            name: "x_end".into(),
            signal: 0,
            feature: Feature::Mean(Window {
                from: Some(0.75),
                to: Some(1.0),
            }),
        };
        assert_eq!(rec.symptom(&s), 1.5);
        // A last step shorter than the others ends exactly at the stop time.
        let short = Script {
            stop: 0.6,
            ..script.clone()
        };
        short.run(&mut Integrator { x: 0.0, u: 0.0 }, &[1.0], &mut rec);
        assert_eq!(rec.time, vec![0.0, 0.25, 0.5, 0.6]);
    }

    #[test]
    fn malformed_scripts_are_refused() {
        let ok = Script {
            stop: 1.0,
            step: 0.1,
            inputs: vec![vec![(0.0, 1.0)]],
        };
        assert!(ok.check(&["u"]).is_ok());
        let bad = |s: Script| s.check(&["u"]).unwrap_err().to_string();
        assert!(bad(Script {
            stop: 0.0,
            ..ok.clone()
        })
        .contains("stop time"));
        assert!(bad(Script {
            step: 2.0,
            ..ok.clone()
        })
        .contains("communication step"));
        assert!(bad(Script {
            inputs: vec![vec![(0.5, 1.0), (0.2, 1.0)]],
            ..ok.clone()
        })
        .contains("out of order"));
        assert!(bad(Script {
            inputs: vec![],
            ..ok.clone()
        })
        .contains("each of the 1 inputs"));
    }
}
