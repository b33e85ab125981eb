//! The DC motor as a diagnosis plant: fault magnitudes in, symptoms out.
//!
//! One plant call runs a scripted experiment from rest — start-up at 24 V, reversal to
//! −24 V, back to 24 V under a 1 N·m test load, then 60 V under the same load — and reads
//! named symptom features off the current and speed traces. Faults that look alike in
//! one steady state separate across the phases: Coulomb friction adds the same current
//! at 24 V and 60 V while viscous friction grows with speed; Coulomb friction turns
//! with the motor while a load torque does not (the reversal); a resistance rise barely
//! shows at no load but does under load and in the start-up current; sensor offsets show
//! at rest, sensor gains scale with the reading.

use crate::{DcMotor, Faults, Params};
use gdmi_plant::features::Feature;
use gdmi_plant::script::{phase_symptoms, Phase, Recording, Script, Scripted, Symptom};
use gdmi_plant::script_plant::{FaultMachine, ParameterError, ScriptedDiagnosis};

/// The faults by name, in the order of [`Motor`]'s
/// [`set_fault`](FaultMachine::set_fault); magnitudes in [0, 1].
pub const FAULTS: [&str; 9] = [
    "resistance",
    "coulomb",
    "viscous",
    "flux_loss",
    "current_offset",
    "current_gain",
    "speed_offset",
    "speed_gain",
    "load",
];

/// The FMU parameter of each fault of [`FAULTS`] (`dc_motor.fmu`).
pub const FMU_FAULTS: [&str; 9] = [
    "f_R",
    "f_F0",
    "f_F1",
    "f_Psi",
    "f_I_offset",
    "f_I_gain",
    "f_w_offset",
    "f_w_gain",
    "f_M_L",
];

/// The inputs a script drives, with their defaults (the FMU's start values) and ranges:
/// the armature voltage [V] and the test load torque [N·m].
pub const INPUTS: [(&str, f64, (f64, f64)); 2] =
    [("U", 24.0, (-100.0, 100.0)), ("M_L", 0.5, (0.0, 3.0))];

/// The signals recorded at every communication point (the FMU's outputs of the same
/// names): what the current [A] and speed [rad/s] sensors read, the load torque [N·m].
pub const SIGNALS: [&str; 3] = ["I", "w", "M_load"];

/// The motor's constants and initial state a spec may set, by the FMU's parameter names:
/// R, L, Psi, K_B, J, M_F1, M_F0 (SI units, above 0) and the initial current I_0 [A]
/// and speed w_0 [rad/s].
pub const PARAMETERS: [&str; 9] = ["R", "L", "Psi", "K_B", "J", "M_F1", "M_F0", "I_0", "w_0"];

/// The phases of the default experiment: name, start [s], voltage U [V], test load M_L
/// [N·m]. Each lasts [`PHASE`] seconds. The test load starts at 0.5 s, where the FMU's
/// load profile steps from 0 to 1, so that the FMU applies the same load.
pub const PHASES: [Phase; 4] = [
    ("start", 0.0, 24.0, 0.0),
    ("rev", 0.25, -24.0, 0.0),
    ("load", 0.5, 24.0, 1.0),
    ("high", 0.75, 60.0, 1.0),
];

/// Duration of a phase of the default experiment [s].
pub const PHASE: f64 = 0.25;

/// The motor as a script drives it (a constant load profile: the script shapes the load).
struct Machine(DcMotor);

impl Scripted for Machine {
    fn set_input(&mut self, index: usize, value: f64) {
        match index {
            0 => self.0.voltage = value,
            _ => self.0.load = value,
        }
    }
    fn advance(&mut self, dt: f64) {
        self.0.step(dt);
    }
    fn read(&self, s: &mut [f64]) {
        let (i, w) = self.0.measured();
        s[0] = i;
        s[1] = w;
        s[2] = self.0.load_at(self.0.time());
    }
}

/// The motor as a diagnosis plant ([`ScriptedDiagnosis`]): its faults, constants and
/// initial state, and how a script runs on it.
#[derive(Debug, Clone, PartialEq)]
pub struct Motor;

/// Everything that defines the diagnosis plant: the motor, the experiment, the faults the
/// actions set and the symptoms the outcome holds; the initial state is the current [A]
/// and speed [rad/s] at the start of the experiment.
pub type Diagnosis = ScriptedDiagnosis<Motor>;

impl FaultMachine for Motor {
    type Params = Params;
    type Initial = [f64; 2];
    type Faults = Faults;
    const NAME: &'static str = "dc-motor";
    const DESCRIPTION: &'static str = "DC motor";
    const FAULTS: &'static [&'static str] = &FAULTS;
    const SIGNALS: usize = SIGNALS.len();

    /// The default experiment (1 s from rest, recorded every 1 ms; [`PHASES`]).
    fn default_script() -> Script {
        Script::phased(&PHASES, PHASE, 1e-3)
    }

    /// The default symptoms, each defined on the default experiment, by name (`<s>` is one of
    /// the sensors I, w):
    /// `<s>_rest` the reading at rest, at time 0;
    /// `<s>_<phase>` the steady reading at the end of a phase, the mean over its last 50 ms;
    /// `<s>_<phase>_rise` the mean over the first 50 ms of a phase (the transient).
    fn default_symptoms() -> Vec<Symptom> {
        let rest = ("rest", Feature::At(0.0));
        phase_symptoms(&SIGNALS[..2], rest, &PHASES, PHASE, 0.05, 0.05)
    }

    /// Sets a constant or the initial state by its name in [`PARAMETERS`].
    fn set_parameter(
        p: &mut Params,
        initial: &mut [f64; 2],
        name: &str,
        value: f64,
    ) -> Result<(), ParameterError> {
        let out_of_range = |expected: &str| ParameterError::OutOfRange {
            name: name.into(),
            expected: expected.into(),
            value,
        };
        if !value.is_finite() {
            return Err(out_of_range("a finite number"));
        }
        let constant = match name {
            "I_0" | "w_0" => {
                initial[usize::from(name == "w_0")] = value;
                return Ok(());
            }
            "R" => &mut p.r,
            "L" => &mut p.l,
            "Psi" => &mut p.psi,
            "K_B" => &mut p.k_b,
            "J" => &mut p.j,
            "M_F1" => &mut p.m_f1,
            "M_F0" => &mut p.m_f0,
            _ => {
                return Err(ParameterError::Unknown {
                    machine: Self::NAME,
                    name: name.into(),
                    expected: &PARAMETERS,
                })
            }
        };
        if value <= 0.0 {
            return Err(out_of_range("above 0"));
        }
        *constant = value;
        Ok(())
    }

    /// Sets fault `index` of [`FAULTS`] to `value`.
    fn set_fault(f: &mut Faults, index: usize, value: f64) {
        let field = match index {
            0 => &mut f.resistance,
            1 => &mut f.coulomb,
            2 => &mut f.viscous,
            3 => &mut f.flux_loss,
            4 => &mut f.current_offset,
            5 => &mut f.current_gain,
            6 => &mut f.speed_offset,
            7 => &mut f.speed_gain,
            8 => &mut f.load,
            _ => panic!("no fault {index}"),
        };
        *field = value;
    }

    fn record(
        params: &Params,
        initial: &[f64; 2],
        faults: Faults,
        script: &Script,
        rec: &mut Recording,
    ) {
        let mut m = Machine(DcMotor::new(params.clone(), faults));
        m.0.set_state(initial[0], initial[1], 0.0);
        let defaults = INPUTS.map(|(_, d, _)| d);
        script.run(&mut m, &defaults, rec);
    }

    /// The faults without the current and speed sensors' offsets and gains.
    fn dynamics(faults: &Faults) -> Faults {
        Faults {
            current_offset: 0.0,
            current_gain: 0.0,
            speed_offset: 0.0,
            speed_gain: 0.0,
            ..*faults
        }
    }

    /// The sensors' gains and offsets on the current and speed columns, as
    /// [`DcMotor::measured`] applies them to the state.
    fn sense(params: &Params, faults: &Faults, rec: &mut Recording) {
        let motor = DcMotor::new(params.clone(), *faults);
        let (current, rest) = rec.columns.split_at_mut(1);
        for (i, w) in current[0].iter_mut().zip(&mut rest[0]) {
            (*i, *w) = motor.sense(*i, *w);
        }
    }
}

#[cfg(test)]
#[path = "diagnosis_tests.rs"]
mod tests;
