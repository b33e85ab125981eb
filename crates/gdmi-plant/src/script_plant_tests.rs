//! Tests of the diagnosis plant on a leaky integrator with a biased sensor, a machine
//! written here.

use super::*;
use crate::features::Feature;
use crate::script::Scripted;

/// A leaky integrator with a sensor: dx/dt = u − leak·x, read as x + bias.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
struct Faults {
    leak: f64,
    bias: f64,
}

struct Leaky {
    x: f64,
    u: f64,
    f: Faults,
}

impl Scripted for Leaky {
    fn set_input(&mut self, _: usize, value: f64) {
        self.u = value;
    }
    fn advance(&mut self, dt: f64) {
        self.x += (self.u - self.f.leak * self.x) * dt;
    }
    fn read(&self, s: &mut [f64]) {
        s[0] = self.x + self.f.bias;
    }
}

struct Machine;

impl FaultMachine for Machine {
    type Params = ();
    type Initial = [f64; 1];
    type Faults = Faults;
    const NAME: &'static str = "leaky";
    const DESCRIPTION: &'static str = "leaky integrator";
    const FAULTS: &'static [&'static str] = &["leak", "bias"];
    const SIGNALS: usize = 1;
    fn default_script() -> Script {
        Script {
            stop: 1.0,
            step: 0.1,
            inputs: vec![vec![(0.0, 1.0)]],
        }
    }
    fn default_symptoms() -> Vec<Symptom> {
        let at = |name: &str, t: f64| Symptom {
            name: name.into(),
            signal: 0,
            feature: Feature::At(t),
        };
        vec![at("x_start", 0.0), at("x_end", 1.0)]
    }
    fn set_parameter(
        _: &mut (),
        initial: &mut [f64; 1],
        name: &str,
        value: f64,
    ) -> Result<(), ParameterError> {
        match name {
            "x_0" => initial[0] = value,
            _ => {
                return Err(ParameterError::Unknown {
                    machine: "leaky",
                    name: name.into(),
                    expected: &["x_0"],
                })
            }
        }
        Ok(())
    }
    fn set_fault(f: &mut Faults, index: usize, value: f64) {
        *[&mut f.leak, &mut f.bias][index] = value;
    }
    fn record(_: &(), initial: &[f64; 1], f: Faults, script: &Script, rec: &mut Recording) {
        let mut m = Leaky {
            x: initial[0],
            u: 0.0,
            f,
        };
        script.run(&mut m, &[0.0], rec);
    }
    fn dynamics(f: &Faults) -> Faults {
        Faults { bias: 0.0, ..*f }
    }
    fn sense(_: &(), f: &Faults, rec: &mut Recording) {
        rec.columns[0].iter_mut().for_each(|x| *x += f.bias);
    }
}

type Diagnosis = ScriptedDiagnosis<Machine>;

#[test]
fn names_pick_faults_and_symptoms_and_unknown_names_are_none() {
    let d = Diagnosis::named(&["bias"], &["x_end"]).unwrap();
    assert_eq!((d.faults.clone(), d.symptoms.len()), (vec![1], 1));
    assert!(Diagnosis::named(&["wear"], &["x_end"]).is_none());
    assert!(Diagnosis::named(&["bias"], &["x_middle"]).is_none());
    let every = Diagnosis::every();
    assert_eq!(
        (every.faults.clone(), every.symptoms.len()),
        (vec![0, 1], 2)
    );
    let plant = every.build().unwrap();
    assert_eq!((plant.action_dim(), plant.outcome_dim()), (2, 2));
}

#[test]
fn the_outcome_follows_the_faults_and_out_of_range_faults_fail_the_call() {
    let d = Diagnosis::every();
    let healthy = d.outcome(&[0.0, 0.0]).unwrap();
    assert_eq!(healthy[0], 0.0);
    assert!((healthy[1] - 1.0).abs() < 1e-9, "{healthy:?}");
    let biased = d.outcome(&[0.0, 0.5]).unwrap();
    assert_eq!(biased[0], 0.5);
    let leaky = d.outcome(&[1.0, 0.0]).unwrap();
    assert!(leaky[1] < healthy[1] - 0.2, "{leaky:?}");
    // A plant reused across calls gives what a fresh one does.
    let mut plant = d.build().unwrap();
    let mut out = [0.0; 2];
    plant.execute(&[1.0, 0.0], &mut out).unwrap();
    plant.execute(&[0.0, 0.5], &mut out).unwrap();
    assert_eq!(out.to_vec(), biased);
    for bad in [1.5, -0.1, f64::NAN] {
        let e = d.outcome(&[bad, 0.0]).unwrap_err();
        assert!(e.to_string().contains("fault `leak`"), "{e}");
    }
}

#[test]
fn parameters_set_the_start_and_show_in_the_fingerprint() {
    let mut d = Diagnosis::every();
    let before = d.fingerprint();
    assert!(before.starts_with("leaky "), "{before}");
    d.set_parameter("x_0", 2.0).unwrap();
    assert_eq!(d.outcome(&[0.0, 0.0]).unwrap()[0], 2.0);
    assert_ne!(d.fingerprint(), before);
    let e = d.set_parameter("y_0", 1.0).unwrap_err().to_string();
    assert_eq!(
        e,
        "the leaky plant has no parameter `y_0`; expected one of x_0"
    );
    assert_eq!(d.describe(), "leaky integrator, 2 faults, 2 symptoms");
    assert_eq!(d.clone(), d);
}

#[test]
fn the_sensitivity_is_the_symptoms_change_per_fault_in_units_of_the_scale() {
    let d = Diagnosis::every();
    let j = d.sensitivity(&[0.5, 0.0], 1e-6, |_| 0.5).unwrap();
    assert_eq!((j.len(), j[0].len()), (2, 2));
    // At the start only the bias shows, one for one (twice in units of 0.5).
    assert!(
        j[0][0].abs() < 1e-9 && (j[0][1] - 2.0).abs() < 1e-6,
        "{j:?}"
    );
    // At the end a stronger leak lowers the level.
    assert!(j[1][0] < -0.1 && (j[1][1] - 2.0).abs() < 1e-6, "{j:?}");
}

#[test]
fn a_run_kept_by_its_dynamics_gives_what_a_fresh_run_does_to_the_bit() {
    let d = Diagnosis::every();
    // Sensor-only changes (read off a kept run), repeats, and more dynamics than the
    // plant keeps, in one plant; each against a fresh plant's run.
    let mut actions = vec![[0.3, 0.0], [0.3, 0.7], [0.3, 0.2], [0.9, 0.2], [0.3, 0.1]];
    actions.extend((0..KEPT_RUNS + 2).map(|k| [k as f64 / 20.0, 0.5]));
    actions.extend([[0.0, 0.9], [0.3, 0.4], [0.3, 0.4]]);
    let mut plant = d.build().unwrap();
    let mut out = [0.0; 2];
    for a in &actions {
        assert!(d.senses_alike(&d.faults_of(a).unwrap()));
        plant.execute(a, &mut out).unwrap();
        let fresh = d.outcome(a).unwrap();
        assert_eq!(
            out.map(f64::to_bits).to_vec(),
            fresh.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            "{a:?}"
        );
    }
}
