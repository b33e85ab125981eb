//! A machine with faults as a diagnosis plant: fault magnitudes in, symptoms out.
//!
//! One plant call sets the faults an action names, runs a [`Script`] on the machine from
//! its initial state and reads the named [`Symptom`]s off the recorded signals. What a
//! machine brings (its faults, constants, initial state and how to run it) is a
//! [`FaultMachine`]; [`ScriptedDiagnosis`] is the plant and its factory, the same for
//! every machine.

use crate::plant::{Plant, PlantError, PlantFactory};
use crate::script::{fault_magnitude, Recording, Script, Symptom};
use std::fmt::Debug;
use thiserror::Error;

/// Why a machine's constant or initial state cannot be set.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ParameterError {
    /// The machine has no parameter of that name.
    #[error("the {machine} plant has no parameter `{name}`; expected one of {}", .expected.join(", "))]
    Unknown {
        /// The machine's name ([`FaultMachine::NAME`]).
        machine: &'static str,
        name: String,
        expected: &'static [&'static str],
    },
    /// A value the parameter cannot take; `expected` says what it can ("above 0").
    #[error("`{name}` must be {expected}, found {value}")]
    OutOfRange {
        name: String,
        expected: String,
        value: f64,
    },
}

/// A simulated machine that faults can be set on and a script can drive.
pub trait FaultMachine: 'static {
    /// The machine's constants.
    type Params: Debug + Clone + PartialEq + Default + Send + Sync;
    /// The state at the start of an experiment (by default the machine's own).
    type Initial: Debug + Clone + PartialEq + Default + Send + Sync;
    /// The fault magnitudes (all 0 by default: the healthy machine).
    type Faults: Default;
    /// The name in fingerprints ("dc-motor").
    const NAME: &'static str;
    /// The machine in descriptions ("DC motor").
    const DESCRIPTION: &'static str;
    /// The faults by name, in the order of [`FaultMachine::set_fault`].
    const FAULTS: &'static [&'static str];
    /// The number of signals a run records.
    const SIGNALS: usize;
    /// The default experiment.
    fn default_script() -> Script;
    /// The default symptoms, each defined on the default experiment.
    fn default_symptoms() -> Vec<Symptom>;
    /// Sets a constant or the initial state by its name (as the FMU's parameter of that
    /// name would be set).
    fn set_parameter(
        params: &mut Self::Params,
        initial: &mut Self::Initial,
        name: &str,
        value: f64,
    ) -> Result<(), ParameterError>;
    /// Sets fault `index` of [`FaultMachine::FAULTS`] to `value`.
    fn set_fault(faults: &mut Self::Faults, index: usize, value: f64);
    /// Runs `script` on the machine with `faults` from `initial`, recording its signals.
    fn record(
        params: &Self::Params,
        initial: &Self::Initial,
        faults: Self::Faults,
        script: &Script,
        rec: &mut Recording,
    );
}

/// Everything that defines the diagnosis plant: the machine, the experiment, the faults
/// the actions set and the symptoms the outcome holds.
pub struct ScriptedDiagnosis<M: FaultMachine> {
    pub params: M::Params,
    pub script: Script,
    /// Indices into [`FaultMachine::FAULTS`], one per action component.
    pub faults: Vec<usize>,
    /// The outcome components.
    pub symptoms: Vec<Symptom>,
    /// The state at the start of the experiment.
    pub initial: M::Initial,
}

// By hand, not derived: a derive would ask the same of `M`, which is only a name.
impl<M: FaultMachine> Clone for ScriptedDiagnosis<M> {
    fn clone(&self) -> Self {
        ScriptedDiagnosis {
            params: self.params.clone(),
            script: self.script.clone(),
            faults: self.faults.clone(),
            symptoms: self.symptoms.clone(),
            initial: self.initial.clone(),
        }
    }
}

impl<M: FaultMachine> PartialEq for ScriptedDiagnosis<M> {
    fn eq(&self, o: &Self) -> bool {
        self.params == o.params
            && self.script == o.script
            && self.faults == o.faults
            && self.symptoms == o.symptoms
            && self.initial == o.initial
    }
}

impl<M: FaultMachine> Debug for ScriptedDiagnosis<M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Diagnosis")
            .field("params", &self.params)
            .field("script", &self.script)
            .field("faults", &self.faults)
            .field("symptoms", &self.symptoms)
            .field("initial", &self.initial)
            .finish()
    }
}

impl<M: FaultMachine> ScriptedDiagnosis<M> {
    /// The default machine and experiment with the named faults and default symptoms;
    /// `None` when a name is unknown.
    pub fn named(faults: &[&str], symptoms: &[&str]) -> Option<Self> {
        let all = M::default_symptoms();
        Some(ScriptedDiagnosis {
            params: M::Params::default(),
            script: M::default_script(),
            faults: faults
                .iter()
                .map(|n| M::FAULTS.iter().position(|f| f == n))
                .collect::<Option<_>>()?,
            symptoms: symptoms
                .iter()
                .map(|n| all.iter().find(|s| s.name == *n).cloned())
                .collect::<Option<_>>()?,
            initial: M::Initial::default(),
        })
    }

    /// The default machine and experiment with every fault and every default symptom.
    pub fn every() -> Self {
        let all = M::default_symptoms();
        let names: Vec<&str> = all.iter().map(|s| s.name.as_str()).collect();
        Self::named(M::FAULTS, &names).expect("the machine's own names")
    }

    /// The outcome of one run on a fresh plant: the symptoms with the faults of `action`.
    pub fn outcome(&self, action: &[f64]) -> Result<Vec<f64>, PlantError> {
        let mut out = vec![0.0; self.symptoms.len()];
        self.build()?.execute(action, &mut out)?;
        Ok(out)
    }

    /// The symptoms' sensitivity to the faults at `base`: forward differences of step `h`,
    /// each row (symptom `s`) divided by `scale(s)`, its noise level say, so that a
    /// diagnosability judgement (rank, singular values) is in units of what the sensors
    /// can tell apart. One row per symptom, one column per fault of the action.
    pub fn sensitivity(
        &self,
        base: &[f64],
        h: f64,
        scale: impl Fn(&Symptom) -> f64,
    ) -> Result<Vec<Vec<f64>>, PlantError> {
        let s0 = self.outcome(base)?;
        let mut j = vec![vec![0.0; base.len()]; s0.len()];
        for k in 0..base.len() {
            let mut a = base.to_vec();
            a[k] += h;
            for (i, s) in self.outcome(&a)?.iter().enumerate() {
                j[i][k] = (s - s0[i]) / h / scale(&self.symptoms[i]);
            }
        }
        Ok(j)
    }

    /// Sets a constant or the initial state by its name ([`FaultMachine::set_parameter`]).
    pub fn set_parameter(&mut self, name: &str, value: f64) -> Result<(), ParameterError> {
        M::set_parameter(&mut self.params, &mut self.initial, name, value)
    }

    /// Runs the experiment on the machine with `faults` and records its signals.
    pub fn record(&self, faults: M::Faults, rec: &mut Recording) {
        M::record(&self.params, &self.initial, faults, &self.script, rec);
    }

    /// The faults of an action (magnitudes of the faults in `self.faults`).
    pub fn faults_of(&self, action: &[f64]) -> Result<M::Faults, PlantError> {
        let mut f = M::Faults::default();
        for (&i, &v) in self.faults.iter().zip(action) {
            M::set_fault(&mut f, i, fault_magnitude(M::FAULTS[i], v)?);
        }
        Ok(f)
    }
}

/// One worker's diagnosis plant.
pub struct DiagnosisPlant<M: FaultMachine> {
    diagnosis: ScriptedDiagnosis<M>,
    rec: Recording,
}

impl<M: FaultMachine> Plant for DiagnosisPlant<M> {
    fn action_dim(&self) -> usize {
        self.diagnosis.faults.len()
    }
    fn outcome_dim(&self) -> usize {
        self.diagnosis.symptoms.len()
    }
    fn execute(&mut self, action: &[f64], outcome: &mut [f64]) -> Result<(), PlantError> {
        let faults = self.diagnosis.faults_of(action)?;
        self.diagnosis.record(faults, &mut self.rec);
        for (o, s) in outcome.iter_mut().zip(&self.diagnosis.symptoms) {
            *o = self.rec.symptom(s);
        }
        Ok(())
    }
}

impl<M: FaultMachine> PlantFactory for ScriptedDiagnosis<M> {
    fn describe(&self) -> String {
        format!(
            "{}, {} faults, {} symptoms",
            M::DESCRIPTION,
            self.faults.len(),
            self.symptoms.len()
        )
    }
    fn fingerprint(&self) -> String {
        let faults: Vec<&str> = self.faults.iter().map(|&i| M::FAULTS[i]).collect();
        format!(
            "{} {:?} from {:?} {:?} faults {faults:?} symptoms {:?}",
            M::NAME,
            self.params,
            self.initial,
            self.script,
            self.symptoms
        )
    }
    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(DiagnosisPlant {
            diagnosis: self.clone(),
            rec: Recording::new(M::SIGNALS),
        }))
    }
}

#[cfg(test)]
mod tests {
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
}
