//! The three-tank machine as an FMI 2.0 co-simulation FMU (`three_tank`).
//!
//! Inputs: the pump flows. Parameters: the initial levels, the fault magnitudes and the
//! integrator's step. Outputs: the sensor readings y1..y3 and the true levels h1..h3.
//! The physics is `gdmi-three-tank`'s; this crate only binds it to variables.

use gdmi_fmu_export::{export_fmi2, Experiment, Model, ModelError, ModelInfo, Variable};
use gdmi_three_tank::{Faults, Params, ThreeTank};

/// The variables, by value reference.
pub static VARIABLES: [Variable; 23] = [
    Variable::time(),
    Variable::input(
        "Q1",
        25.0,
        (0.0, 150.0),
        "cm3/s",
        "flow of pump 1 into tank 1",
    ),
    Variable::input(
        "Q2",
        25.0,
        (0.0, 150.0),
        "cm3/s",
        "flow of pump 2 into tank 2",
    ),
    Variable::parameter("h1_0", 0.0, "cm", "initial level of tank 1"),
    Variable::parameter("h2_0", 0.0, "cm", "initial level of tank 2"),
    Variable::parameter("h3_0", 0.0, "cm", "initial level of tank 3"),
    Variable::fault("leak1", "leak of tank 1 (fraction of the pipe section)"),
    Variable::fault("leak2", "leak of tank 2 (fraction of the pipe section)"),
    Variable::fault("leak3", "leak of tank 3 (fraction of the pipe section)"),
    Variable::fault("clog13", "clogging of the pipe from tank 1 to tank 3"),
    Variable::fault("clog32", "clogging of the pipe from tank 3 to tank 2"),
    Variable::fault("clog20", "clogging of the outflow pipe of tank 2"),
    Variable::fault("loss1", "loss of pump 1 (fraction of its flow)"),
    Variable::fault("loss2", "loss of pump 2 (fraction of its flow)"),
    Variable::fault("bias1", "bias of level sensor 1 (fraction of 5 cm)"),
    Variable::fault("bias2", "bias of level sensor 2 (fraction of 5 cm)"),
    Variable::fault("bias3", "bias of level sensor 3 (fraction of 5 cm)"),
    Variable::output("y1", "cm", "level sensor 1"),
    Variable::output("y2", "cm", "level sensor 2"),
    Variable::output("y3", "cm", "level sensor 3"),
    Variable::output("h1", "cm", "true level of tank 1"),
    Variable::output("h2", "cm", "true level of tank 2"),
    Variable::output("h3", "cm", "true level of tank 3"),
];

pub static INFO: ModelInfo = ModelInfo::new(
    "three_tank",
    "Amira DTS200 three-tank system with leak, clogging, pump-loss and sensor-bias faults",
    Experiment {
        start: 0.0,
        stop: 1500.0,
        step: 10.0,
    },
    &VARIABLES,
);

const Q1: usize = 1;
const H0: usize = 3;
const LEAK: usize = 6;
const CLOG: usize = 9;
const LOSS: usize = 12;
const BIAS: usize = 14;
const Y: usize = 17;
const H: usize = 20;

/// The FMU's model: the physics crate's machine.
pub struct ThreeTankFmu {
    machine: ThreeTank,
}

impl ThreeTankFmu {
    fn outputs(&self, values: &mut [f64]) {
        values[Y..Y + 3].copy_from_slice(&self.machine.measured());
        values[H..H + 3].copy_from_slice(&self.machine.levels());
    }
}

impl Model for ThreeTankFmu {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn new(_resources: Option<&str>) -> Result<Self, ModelError> {
        Ok(ThreeTankFmu {
            machine: ThreeTank::new(Params::default(), Faults::default()),
        })
    }

    fn initialize(&mut self, v: &mut [f64], start_time: f64) -> Result<(), ModelError> {
        let faults = Faults {
            leak: [v[LEAK], v[LEAK + 1], v[LEAK + 2]],
            clog13: v[CLOG],
            clog32: v[CLOG + 1],
            clog20: v[CLOG + 2],
            pump_loss: [v[LOSS], v[LOSS + 1]],
            bias: [v[BIAS], v[BIAS + 1], v[BIAS + 2]],
        };
        self.machine = ThreeTank::new(Params::default(), faults);
        self.machine
            .set_levels([v[H0], v[H0 + 1], v[H0 + 2]], start_time);
        self.outputs(v);
        Ok(())
    }

    fn step(&mut self, v: &mut [f64], _t: f64, h: f64) -> Result<(), ModelError> {
        self.machine.q = [v[Q1], v[Q1 + 1]];
        self.machine.step(h);
        self.outputs(v);
        Ok(())
    }
}

export_fmi2!(ThreeTankFmu);

/// The FMU's `modelDescription.xml`.
pub fn model_description() -> String {
    gdmi_fmu_export::description::fmi2(&INFO)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_variable_indices_match_the_names() {
        for (i, name) in [(Q1, "Q1"), (H0, "h1_0"), (LEAK, "leak1"), (CLOG, "clog13")] {
            assert_eq!(VARIABLES[i].name, name);
        }
        for (i, name) in [(LOSS, "loss1"), (BIAS, "bias1"), (Y, "y1"), (H, "h1")] {
            assert_eq!(VARIABLES[i].name, name);
        }
        assert_eq!(VARIABLES.len(), H + 3);
    }

    #[test]
    fn the_model_steps_the_physics() {
        let mut m = ThreeTankFmu::new(None).unwrap();
        let mut v = INFO.start_values();
        v[BIAS] = 1.0;
        m.initialize(&mut v, 0.0).unwrap();
        assert_eq!(&v[Y..Y + 3], &[5.0, 0.0, 0.0]);
        m.step(&mut v, 0.0, 100.0).unwrap();
        let mut physics = ThreeTank::new(
            Params::default(),
            Faults {
                bias: [1.0, 0.0, 0.0],
                ..Faults::default()
            },
        );
        physics.q = [25.0, 25.0];
        physics.step(100.0);
        assert_eq!(&v[H..H + 3], &physics.levels());
    }
}
