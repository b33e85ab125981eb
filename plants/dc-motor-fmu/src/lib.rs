//! Isermann's DC motor as an FMI 3.0 co-simulation FMU (`dc_motor`).
//!
//! Inputs: the armature voltage and the load torque; the load is shaped in time by the
//! table `resources/load_profile.csv`, read at instantiation (a missing or malformed
//! table fails the instantiation with a log message). Parameters: the motor's constants,
//! the initial state and the fault magnitudes. Outputs: what the current and speed
//! sensors read, and the load torque applied. The physics is `gdmi-dc-motor`'s.

use gdmi_dc_motor::{DcMotor, Faults, LoadProfile, Params};
use gdmi_fmu_export::{
    export_fmi3, read_resource, Experiment, Model, ModelError, ModelInfo, Variable,
};

/// The resource file holding the load profile.
pub const PROFILE_FILE: &str = "load_profile.csv";

/// The variables, by value reference.
pub static VARIABLES: [Variable; 24] = [
    Variable::time(),
    Variable::input("U", 24.0, (-100.0, 100.0), "V", "armature voltage"),
    Variable::input(
        "M_L",
        0.5,
        (0.0, 3.0),
        "N.m",
        "load torque (times the load profile)",
    ),
    Variable::parameter("R", 1.52, "Ohm", "armature resistance"),
    Variable::parameter("L", 6.82e-3, "H", "armature inductance"),
    Variable::parameter("Psi", 0.33, "V.s", "flux linkage"),
    Variable::parameter("K_B", 2.21e-3, "V.s/A", "brush voltage coefficient"),
    Variable::parameter("J", 1.92e-3, "kg.m2", "inertia"),
    Variable::parameter("M_F1", 0.36e-3, "N.m.s", "viscous friction"),
    Variable::parameter("M_F0", 0.11, "N.m", "Coulomb friction"),
    Variable::parameter("I_0", 0.0, "A", "initial armature current"),
    Variable::parameter("w_0", 0.0, "rad/s", "initial speed"),
    Variable::fault("f_R", "winding resistance rise (fraction of +100 %)"),
    Variable::fault("f_F0", "Coulomb friction rise (fraction of +200 %)"),
    Variable::fault("f_F1", "viscous friction rise (fraction of +200 %)"),
    Variable::fault("f_Psi", "flux loss (fraction of -50 %)"),
    Variable::fault("f_I_offset", "current sensor offset (fraction of 0.5 A)"),
    Variable::fault("f_I_gain", "current sensor gain error (fraction of 10 %)"),
    Variable::fault("f_w_offset", "speed sensor offset (fraction of 5 rad/s)"),
    Variable::fault("f_w_gain", "speed sensor gain error (fraction of 10 %)"),
    Variable::output("I", "A", "armature current, as the sensor reads it"),
    Variable::output("w", "rad/s", "speed, as the sensor reads it"),
    Variable::output("M_load", "N.m", "load torque applied"),
    // Added after the outputs so that the earlier value references stay as they were.
    Variable::fault("f_M_L", "extra load torque (fraction of 0.5 N.m)"),
];

pub static INFO: ModelInfo = ModelInfo::new(
    "dc_motor",
    "Isermann's 550 W permanent-magnet DC motor with winding, bearing, flux and sensor faults",
    Experiment {
        start: 0.0,
        stop: 1.0,
        step: 0.001,
    },
    &VARIABLES,
);

const U: usize = 1;
const PARAMS: usize = 3;
const STATE0: usize = 10;
const FAULTS: usize = 12;
const OUT: usize = 20;
const FAULT_LOAD: usize = 23;

/// The FMU's model: the physics crate's motor and the profile read from resources.
pub struct DcMotorFmu {
    motor: DcMotor,
    profile: LoadProfile,
}

impl DcMotorFmu {
    fn outputs(&self, values: &mut [f64]) {
        let (i, w) = self.motor.measured();
        values[OUT] = i;
        values[OUT + 1] = w;
        values[OUT + 2] = self.motor.load_at(self.motor.time());
    }
}

impl Model for DcMotorFmu {
    fn info() -> &'static ModelInfo {
        &INFO
    }

    fn new(resources: Option<&str>) -> Result<Self, ModelError> {
        let text = read_resource(resources, PROFILE_FILE)?;
        let profile = LoadProfile::parse(&text)
            .map_err(|e| ModelError(format!("resources/{PROFILE_FILE}: {e}")))?;
        Ok(DcMotorFmu {
            motor: DcMotor::new(Params::default(), Faults::default()),
            profile,
        })
    }

    fn initialize(&mut self, v: &mut [f64], start_time: f64) -> Result<(), ModelError> {
        for (i, var) in VARIABLES.iter().enumerate().take(STATE0).skip(PARAMS) {
            if v[i].is_nan() || v[i] <= 0.0 {
                return Err(ModelError(format!(
                    "parameter `{}` = {} must be above 0",
                    var.name, v[i]
                )));
            }
        }
        let params = Params {
            r: v[PARAMS],
            l: v[PARAMS + 1],
            psi: v[PARAMS + 2],
            k_b: v[PARAMS + 3],
            j: v[PARAMS + 4],
            m_f1: v[PARAMS + 5],
            m_f0: v[PARAMS + 6],
            ..Params::default()
        };
        let f = &v[FAULTS..OUT];
        let faults = Faults {
            resistance: f[0],
            coulomb: f[1],
            viscous: f[2],
            flux_loss: f[3],
            current_offset: f[4],
            current_gain: f[5],
            speed_offset: f[6],
            speed_gain: f[7],
            load: v[FAULT_LOAD],
        };
        self.motor = DcMotor::new(params, faults);
        self.motor.profile = self.profile.clone();
        self.motor.voltage = v[U];
        self.motor.load = v[U + 1];
        self.motor.set_state(v[STATE0], v[STATE0 + 1], start_time);
        self.outputs(v);
        Ok(())
    }

    fn step(&mut self, v: &mut [f64], _t: f64, h: f64) -> Result<(), ModelError> {
        self.motor.voltage = v[U];
        self.motor.load = v[U + 1];
        self.motor.step(h);
        self.outputs(v);
        Ok(())
    }
}

export_fmi3!(DcMotorFmu);

/// The FMU's `modelDescription.xml`.
pub fn model_description() -> String {
    gdmi_fmu_export::description::fmi3(&INFO)
}

/// The files of the FMU's `resources/` folder: (name, contents).
pub fn resources() -> Vec<(&'static str, &'static str)> {
    vec![(PROFILE_FILE, include_str!("../resources/load_profile.csv"))]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_variable_indices_match_the_names() {
        for (i, name) in [
            (U, "U"),
            (PARAMS, "R"),
            (STATE0, "I_0"),
            (FAULTS, "f_R"),
            (OUT, "I"),
        ] {
            assert_eq!(VARIABLES[i].name, name);
        }
        assert_eq!(VARIABLES[FAULTS + 7].name, "f_w_gain");
        assert_eq!(VARIABLES[FAULT_LOAD].name, "f_M_L");
        assert_eq!(VARIABLES.len(), FAULT_LOAD + 1);
    }

    #[test]
    fn the_profile_comes_from_the_resources_folder() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("resources");
        let with_slash = format!("{}/", dir.display());
        let mut m = DcMotorFmu::new(Some(&with_slash)).unwrap();
        let mut v = INFO.start_values();
        m.initialize(&mut v, 0.0).unwrap();
        assert_eq!(v[OUT + 2], 0.0, "no load before 0.5 s");
        m.step(&mut v, 0.0, 0.6).unwrap();
        assert_eq!(v[OUT + 2], 0.5, "the full M_L after the step");
        // Without the trailing separator the standard's concatenation misses the file.
        let e = DcMotorFmu::new(Some(&dir.display().to_string()))
            .err()
            .unwrap();
        assert!(e.0.contains("resourcesload_profile.csv"), "{e}");
        v[PARAMS] = 0.0;
        assert!(m.initialize(&mut v, 0.0).unwrap_err().0.contains("`R`"));
    }

    #[test]
    fn the_load_fault_adds_its_torque_in_either_direction() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("resources");
        let mut m = DcMotorFmu::new(Some(&format!("{}/", dir.display()))).unwrap();
        let mut v = INFO.start_values();
        v[FAULT_LOAD] = 0.5;
        v[U] = -24.0;
        m.initialize(&mut v, 0.0).unwrap();
        assert_eq!(
            v[OUT + 2],
            0.25,
            "half of 0.5 N·m, no test load before 0.5 s"
        );
        m.step(&mut v, 0.0, 0.3).unwrap();
        // Turning backwards against the fault's torque as well as friction.
        let mut physics = DcMotor::new(
            Params::default(),
            Faults {
                load: 0.5,
                ..Faults::default()
            },
        );
        physics.voltage = -24.0;
        physics.load = 0.5;
        physics.profile =
            LoadProfile::parse(include_str!("../resources/load_profile.csv")).unwrap();
        physics.step(0.3);
        assert_eq!(v[OUT + 1], physics.measured().1);
        assert!(v[OUT + 1] < -60.0);
    }
}
