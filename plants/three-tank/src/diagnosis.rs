//! The three-tank machine as a diagnosis plant: fault magnitudes in, symptoms out.
//!
//! One plant call runs a scripted experiment from empty tanks — filling at a steady pump
//! setting, then pump 2 off, then pump 1 up — and reads named symptom features off the
//! sensor traces. Faults that look alike at one steady state separate across the phases:
//! with pump 2 off a pump-2 loss no longer matters while a tank-2 leak still drains;
//! the clogging of the 1→3 pipe grows with pump 1's flow while a sensor-1 bias is the
//! same at every level (and shows on its own in the empty tank at the start).

use crate::{Faults, Params, ThreeTank};
use gdmi_plant::features::{Feature, Window};
use gdmi_plant::script::{phase_symptoms, Phase, Recording, Script, Scripted, Symptom};
use gdmi_plant::script_plant::{FaultMachine, ParameterError, ScriptedDiagnosis};

/// The faults by name, in the order of [`Tank`]'s
/// [`set_fault`](FaultMachine::set_fault); magnitudes in [0, 1].
pub const FAULTS: [&str; 11] = [
    "leak1",
    "leak2",
    "leak3",
    "clog13",
    "clog32",
    "clog20",
    "pump_loss1",
    "pump_loss2",
    "bias1",
    "bias2",
    "bias3",
];

/// The FMU parameter of each fault of [`FAULTS`] (`three_tank.fmu`).
pub const FMU_FAULTS: [&str; 11] = [
    "leak1", "leak2", "leak3", "clog13", "clog32", "clog20", "loss1", "loss2", "bias1", "bias2",
    "bias3",
];

/// The inputs a script drives, with their defaults (the FMU's start values) and ranges.
pub const INPUTS: [(&str, f64, (f64, f64)); 2] =
    [("Q1", 25.0, (0.0, 150.0)), ("Q2", 25.0, (0.0, 150.0))];

/// The signals recorded at every communication point: the sensor readings and the true
/// levels (the FMU's outputs of the same names) [cm].
pub const SIGNALS: [&str; 6] = ["y1", "y2", "y3", "h1", "h2", "h3"];

/// The initial state a spec may set, by the FMU's parameter names: the levels h1_0,
/// h2_0, h3_0 [cm] at the start of the experiment (default: empty tanks).
pub const PARAMETERS: [&str; 3] = ["h1_0", "h2_0", "h3_0"];

/// The phases of the default experiment: name, start [s], pump flows Q1, Q2 [cm³/s].
/// Each lasts [`PHASE`] seconds.
pub const PHASES: [Phase; 4] = [
    ("q1", 0.0, 35.0, 0.0),
    ("q2", 800.0, 0.0, 35.0),
    ("both", 1600.0, 25.0, 25.0),
    ("low", 2400.0, 10.0, 10.0),
];

/// Duration of a phase of the default experiment [s].
pub const PHASE: f64 = 800.0;

/// The machine as a script drives it.
struct Machine(ThreeTank);

impl Scripted for Machine {
    fn set_input(&mut self, index: usize, value: f64) {
        self.0.q[index] = value;
    }
    fn advance(&mut self, dt: f64) {
        self.0.step(dt);
    }
    fn read(&self, s: &mut [f64]) {
        s[..3].copy_from_slice(&self.0.measured());
        s[3..6].copy_from_slice(&self.0.levels());
    }
}

/// The machine as a diagnosis plant ([`ScriptedDiagnosis`]): its faults and initial
/// state, and how a script runs on it.
#[derive(Debug, Clone, PartialEq)]
pub struct Tank;

/// Everything that defines the diagnosis plant: the machine, the experiment, the faults
/// the actions set and the symptoms the outcome holds; the initial state is the levels
/// at the start of the experiment [cm].
pub type Diagnosis = ScriptedDiagnosis<Tank>;

impl FaultMachine for Tank {
    type Params = Params;
    type Initial = [f64; 3];
    type Faults = Faults;
    const NAME: &'static str = "three-tank";
    const DESCRIPTION: &'static str = "three-tank machine";
    const FAULTS: &'static [&'static str] = &FAULTS;
    const SIGNALS: usize = SIGNALS.len();

    /// The default experiment (3200 s from empty tanks, recorded every 10 s): pump 1 alone,
    /// pump 2 alone, both at the benchmark's operating point, both low ([`PHASES`]).
    fn default_script() -> Script {
        Script::phased(&PHASES, PHASE, 10.0)
    }

    /// The default symptoms, each defined on the default experiment, by name (`<y>` is one of
    /// the sensors y1, y2, y3):
    /// `<y>_empty` the reading of the (nearly) empty tank, the mean over the first 10 s;
    /// `<y>_<phase>` the level at the end of a phase, the mean over its last 100 s;
    /// `<y>_<phase>_rise` the mean over the first 200 s of a phase (how the level moves).
    fn default_symptoms() -> Vec<Symptom> {
        let empty = ("empty", Feature::Mean(Window::between(0.0, 10.0)));
        phase_symptoms(&SIGNALS[..3], empty, &PHASES, PHASE, 100.0, 200.0)
    }

    /// Sets an initial level by its name in [`PARAMETERS`].
    fn set_parameter(
        params: &mut Params,
        initial: &mut [f64; 3],
        name: &str,
        value: f64,
    ) -> Result<(), ParameterError> {
        let Some(i) = PARAMETERS.iter().position(|p| *p == name) else {
            return Err(ParameterError::Unknown {
                machine: Self::NAME,
                name: name.into(),
                expected: &PARAMETERS,
            });
        };
        let height = params.height;
        if !(0.0..=height).contains(&value) {
            return Err(ParameterError::OutOfRange {
                name: name.into(),
                expected: format!("a level within [0, {height}] cm"),
                value,
            });
        }
        initial[i] = value;
        Ok(())
    }

    /// Sets fault `index` of [`FAULTS`] to `value`.
    fn set_fault(f: &mut Faults, index: usize, value: f64) {
        match index {
            0..=2 => f.leak[index] = value,
            3 => f.clog13 = value,
            4 => f.clog32 = value,
            5 => f.clog20 = value,
            6 | 7 => f.pump_loss[index - 6] = value,
            8..=10 => f.bias[index - 8] = value,
            _ => panic!("no fault {index}"),
        }
    }

    fn record(
        params: &Params,
        initial: &[f64; 3],
        faults: Faults,
        script: &Script,
        rec: &mut Recording,
    ) {
        let mut m = Machine(ThreeTank::new(params.clone(), faults));
        m.0.set_levels(*initial, 0.0);
        let defaults = INPUTS.map(|(_, d, _)| d);
        script.run(&mut m, &defaults, rec);
    }

    /// The faults without the level sensors' biases.
    fn dynamics(faults: &Faults) -> Faults {
        Faults {
            bias: [0.0; 3],
            ..*faults
        }
    }

    /// The sensors' biases on the measured levels, from the true levels the run also
    /// records (signals 3–5), as [`ThreeTank::measured`] reads them.
    fn sense(params: &Params, faults: &Faults, rec: &mut Recording) {
        let tank = ThreeTank::new(params.clone(), *faults);
        let (measured, levels) = rec.columns.split_at_mut(3);
        for t in 0..levels[0].len() {
            let read = tank.sense([levels[0][t], levels[1][t], levels[2][t]]);
            for (column, r) in measured.iter_mut().zip(read) {
                column[t] = r;
            }
        }
    }
}

#[cfg(test)]
#[path = "diagnosis_tests.rs"]
mod tests;
