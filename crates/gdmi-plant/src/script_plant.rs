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

pub use crate::fault_machine::{FaultMachine, ParameterError};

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

    /// The first of `draws` actions spread through the cube of the faults (a Weyl
    /// sequence) whose faults [`ScriptedDiagnosis::senses_alike`] does not hold for (or
    /// that has no faults), or `None`: what the plant's kept runs rely on, checked over
    /// the machine's whole fault space. For a machine's tests.
    pub fn first_sensed_unlike(&self, draws: usize) -> Option<Vec<f64>> {
        (1..=draws).find_map(|k| {
            let a: Vec<f64> = (0..self.faults.len())
                .map(|i| (k as f64 * 0.618_034 + i as f64 * 0.414_214).fract())
                .collect();
            match self.faults_of(&a) {
                Ok(faults) if self.senses_alike(&faults) => None,
                _ => Some(a),
            }
        })
    }

    /// Whether the machine's dynamics of `faults` with their sensor faults added
    /// ([`FaultMachine::dynamics`], [`FaultMachine::sense`]) record, to the bit, what
    /// `faults` record.
    pub fn senses_alike(&self, faults: &M::Faults) -> bool {
        let mut direct = Recording::new(M::SIGNALS);
        self.record(faults.clone(), &mut direct);
        let mut sensed = Recording::new(M::SIGNALS);
        self.record(M::dynamics(faults), &mut sensed);
        M::sense(&self.params, faults, &mut sensed);
        let bits = |r: &Recording| -> Vec<u64> {
            let columns = r.columns.iter().flatten();
            r.time.iter().chain(columns).map(|v| v.to_bits()).collect()
        };
        bits(&direct) == bits(&sensed)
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

/// How many runs of the machine a worker's plant keeps, by their dynamics: a
/// finite-difference probe or screen of a sensor fault then reads its base point's run
/// again instead of simulating it (the last few points are what such probes start from).
const KEPT_RUNS: usize = 8;

/// One worker's diagnosis plant.
pub struct DiagnosisPlant<M: FaultMachine> {
    diagnosis: ScriptedDiagnosis<M>,
    rec: Recording,
    /// Recent runs, newest first: the dynamics ([`FaultMachine::dynamics`]) and what
    /// the machine recorded with them.
    runs: Vec<(M::Faults, Recording)>,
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
        let dynamics = M::dynamics(&faults);
        let run = match self.runs.iter().position(|(d, _)| *d == dynamics) {
            Some(i) => self.runs.remove(i),
            None => {
                let mut rec = match self.runs.len() {
                    KEPT_RUNS => self.runs.pop().expect("full").1,
                    _ => Recording::new(M::SIGNALS),
                };
                self.diagnosis.record(dynamics.clone(), &mut rec);
                (dynamics, rec)
            }
        };
        self.rec.clone_from(&run.1);
        self.runs.insert(0, run);
        M::sense(&self.diagnosis.params, &faults, &mut self.rec);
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
            runs: Vec::with_capacity(KEPT_RUNS),
        }))
    }
}

#[cfg(test)]
#[path = "script_plant_tests.rs"]
mod tests;
