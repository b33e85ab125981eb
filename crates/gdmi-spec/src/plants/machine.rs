//! The built-in diagnosis plants (`kind: three-tank`, `kind: dc-motor`, one module each):
//! every action names a fault of the machine, every goal component a symptom (a built-in
//! one, or one defined under `outcomes` in the FMU plant's vocabulary), and the scripted
//! experiment (`stop_time`, `step`, `schedule`) defaults to the machine's own.

use super::outcome::{RawOutcome, Run};
use super::{Bound, Components, PlantBinding};
use crate::error::FieldPath;
use crate::load::{Checker, R};
use crate::num::{Num, Pair};
use gdmi_core::features::Feature;
use gdmi_core::script::{Script, Symptom};
use gdmi_core::script_plant::{FaultMachine, ScriptedDiagnosis};
use gdmi_core::{Component, PlantFactory};
use serde::de::IgnoredAny;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::sync::Arc;

/// `plant:` of a built-in diagnosis plant.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawMachine {
    #[serde(rename = "kind")]
    _kind: IgnoredAny,
    /// Stop time and step of the scripted experiment [s] (default: the machine's).
    pub stop_time: Option<Num>,
    pub step: Option<Num>,
    /// Constants and initial state, by the FMU's parameter names.
    pub set: Option<BTreeMap<String, Num>>,
    /// Inputs that follow a piecewise-constant schedule, `[[time, value], ...]`
    /// (default: the machine's experiment).
    pub schedule: Option<BTreeMap<String, Vec<Pair>>>,
    /// Symptoms beyond the built-in ones.
    pub outcomes: Option<BTreeMap<String, RawOutcome>>,
}

/// What a spec says a built-in diagnosis plant is, kept for describing it.
#[derive(Debug, Clone)]
pub struct DiagnosisPlantInfo {
    /// `three-tank` or `dc-motor`.
    pub kind: String,
    /// The fault each action component sets, in order.
    pub faults: Vec<String>,
    /// The symptom each goal component reads, in order.
    pub symptoms: Vec<Symptom>,
    /// The machine's recorded signals, by the FMU's names ([`Symptom::signal`] indexes
    /// them).
    pub signals: Vec<String>,
    /// The experiment of one plant call.
    pub script: Script,
}

/// A machine's names and defaults.
pub(crate) struct Machine {
    pub kind: &'static str,
    pub faults: &'static [&'static str],
    pub parameters: &'static [&'static str],
    pub inputs: &'static [(&'static str, f64, (f64, f64))],
    pub signals: &'static [&'static str],
    pub script: Script,
    pub symptoms: Vec<Symptom>,
}

/// The window a feature reads, when it has one, or its instant.
fn span(f: &Feature) -> Option<(Option<f64>, Option<f64>)> {
    match *f {
        Feature::Final => None,
        Feature::At(t) => Some((Some(t), Some(t))),
        Feature::Mean(w)
        | Feature::Min(w)
        | Feature::Max(w)
        | Feature::Rms(w)
        | Feature::Integral(w)
        | Feature::Crossing { window: w, .. } => Some((w.from, w.to)),
    }
}

impl Checker<'_> {
    /// The diagnosis plant of machine `M`, described by `m`.
    pub(crate) fn machine<M: FaultMachine>(
        &self,
        plant: &RawMachine,
        m: Machine,
        parts: &Components,
    ) -> R<Bound> {
        let faults = self.diagnosis_faults(&m, parts.actions)?;
        let script = self.diagnosis_script(&m, plant)?;
        let symptoms = self.diagnosis_symptoms(&m, plant, parts.goal_names, &script)?;
        let factory = self.scripted::<M>(plant, &m, &script, &faults, &symptoms)?;
        let info = DiagnosisPlantInfo {
            kind: m.kind.to_string(),
            faults: faults.iter().map(|&i| m.faults[i].to_string()).collect(),
            symptoms,
            signals: m.signals.iter().map(|s| s.to_string()).collect(),
            script,
        };
        Ok(Bound {
            binding: PlantBinding::Diagnosis(Box::new(info)),
            factory,
            state_dim: 0,
            worker: None,
        })
    }

    /// The diagnosis plant of machine `M`: the spec's experiment, faults and symptoms, and
    /// its `set:` values (the machine's constants and initial state, by the FMU's
    /// parameter names).
    fn scripted<M: FaultMachine>(
        &self,
        plant: &RawMachine,
        m: &Machine,
        script: &Script,
        faults: &[usize],
        symptoms: &[Symptom],
    ) -> R<Arc<dyn PlantFactory>> {
        let mut d = ScriptedDiagnosis::<M> {
            params: Default::default(),
            script: script.clone(),
            faults: faults.to_vec(),
            symptoms: symptoms.to_vec(),
            initial: Default::default(),
        };
        self.diagnosis_set(plant, m, |n, v| d.set_parameter(n, v))?;
        Ok(Arc::new(d))
    }

    fn diagnosis_set<E: std::fmt::Display>(
        &self,
        plant: &RawMachine,
        m: &Machine,
        mut set: impl FnMut(&str, f64) -> Result<(), E>,
    ) -> R<()> {
        let (kind, known) = (m.kind, m.parameters);
        let at = FieldPath::root().key("plant").key("set");
        for (name, &v) in plant.set.iter().flatten() {
            let f = at.key(name);
            if !known.contains(&name.as_str()) {
                return Err(self.err_key(
                    &f,
                    format!(
                        "the {kind} plant has no parameter `{name}`; expected one of {}",
                        known.join(", ")
                    ),
                ));
            }
            let x = self.finite(&f, v)?;
            set(name, x).map_err(|e| self.err(&f, e.to_string()))?;
        }
        Ok(())
    }

    /// Each action names a fault, its range within the magnitudes [0, 1].
    fn diagnosis_faults(&self, m: &Machine, actions: &[Component]) -> R<Vec<usize>> {
        let at = FieldPath::root().key("actions");
        actions
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let Some(f) = m.faults.iter().position(|f| *f == c.name) else {
                    return Err(self.err(
                        &at.index(i).key("name"),
                        format!(
                            "the {} plant has no fault `{}`; expected one of {}",
                            m.kind,
                            c.name,
                            m.faults.join(", ")
                        ),
                    ));
                };
                // A declared 0 within the range is the default rule's, so no declaration.
                if c.healthy.is_some() {
                    return Err(self.err(
                        &at.index(i).key("healthy"),
                        format!(
                            "the {} plant's fault `{}` is a magnitude: 0 is healthy (leave `healthy` out, or give 0)",
                            m.kind, c.name
                        ),
                    ));
                }
                if c.lo < 0.0 || c.hi > 1.0 {
                    return Err(self.err(
                        &at.index(i).key("range"),
                        format!(
                            "[{}, {}] leaves the magnitudes [0, 1] of fault `{}` (0 is healthy, 1 the largest fault)",
                            c.lo, c.hi, c.name
                        ),
                    ));
                }
                Ok(f)
            })
            .collect()
    }

    /// `stop_time`, `step` and `schedule`, each defaulting to the machine's experiment.
    fn diagnosis_script(&self, m: &Machine, plant: &RawMachine) -> R<Script> {
        let at = FieldPath::root().key("plant");
        let mut script = m.script.clone();
        if let Some(v) = plant.stop_time {
            script.stop = self.positive(&at.key("stop_time"), v)?;
        }
        if let Some(v) = plant.step {
            script.step = self.positive(&at.key("step"), v)?;
        }
        if script.step > script.stop {
            return Err(self.err(
                &at.key(if plant.step.is_some() {
                    "step"
                } else {
                    "stop_time"
                }),
                format!(
                    "the communication step ({} s) is longer than the run ({} s)",
                    script.step, script.stop
                ),
            ));
        }
        let names: Vec<&str> = m.inputs.iter().map(|(n, _, _)| *n).collect();
        let s_at = at.key("schedule");
        if let Some(schedule) = &plant.schedule {
            if let Some(extra) = schedule.keys().find(|k| !names.contains(&k.as_str())) {
                return Err(self.err_key(
                    &s_at.key(extra),
                    format!(
                        "the {} plant has no input `{extra}`; expected one of {}",
                        m.kind,
                        names.join(", ")
                    ),
                ));
            }
        }
        for (i, &(name, _, (lo, hi))) in m.inputs.iter().enumerate() {
            let Some(steps) = plant.schedule.as_ref().and_then(|s| s.get(name)) else {
                // The machine's own schedule, checked against a changed stop time below.
                continue;
            };
            let i_at = s_at.key(name);
            if steps.is_empty() {
                return Err(self.err(&i_at, "expected at least one [time, value] step"));
            }
            let mut checked: Vec<(f64, f64)> = vec![];
            for (k, p) in steps.iter().enumerate() {
                let t = self.finite(&i_at.index(k).index(0), p.0)?;
                let v = self.finite(&i_at.index(k).index(1), p.1)?;
                if t < 0.0 || t > script.stop {
                    return Err(self.err(
                        &i_at.index(k).index(0),
                        format!("{t} s is outside the run, from 0 to {} s", script.stop),
                    ));
                }
                if checked.last().is_some_and(|&(last, _)| t < last) {
                    return Err(self.err(
                        &i_at.index(k).index(0),
                        format!("the step at {t} s comes before the one above it"),
                    ));
                }
                if !(lo..=hi).contains(&v) {
                    return Err(self.err(
                        &i_at.index(k).index(1),
                        format!("{v} is outside the range [{lo}, {hi}] of input `{name}`"),
                    ));
                }
                checked.push((t, v));
            }
            script.inputs[i] = checked;
        }
        // A shortened run drops the default steps after its end.
        for steps in &mut script.inputs {
            steps.retain(|&(t, _)| t <= script.stop);
        }
        script
            .check(&names)
            .map_err(|e| self.err(&at, e.to_string()))?;
        Ok(script)
    }

    /// Each goal component reads a symptom: one defined under `outcomes` (a feature of one
    /// of the machine's signals), or a built-in one of its own name.
    fn diagnosis_symptoms(
        &self,
        m: &Machine,
        plant: &RawMachine,
        goal_names: &[&str],
        script: &Script,
    ) -> R<Vec<Symptom>> {
        let at = FieldPath::root().key("plant").key("outcomes");
        if let Some(outcomes) = &plant.outcomes {
            if let Some(extra) = outcomes.keys().find(|k| !goal_names.contains(&k.as_str())) {
                return Err(self.err_key(
                    &at.key(extra),
                    format!(
                        "`{extra}` is not a goal component; expected one of {}",
                        goal_names.join(", ")
                    ),
                ));
            }
        }
        let run = Run {
            start: 0.0,
            stop: script.stop,
        };
        let known: Vec<&str> = m.symptoms.iter().map(|s| s.name.as_str()).collect();
        let mut out = vec![];
        for (i, name) in goal_names.iter().enumerate() {
            let g_at = FieldPath::root().key("goal").index(i).key("name");
            if let Some(raw) = plant.outcomes.as_ref().and_then(|o| o.get(*name)) {
                let o_at = at.key(name);
                let (variable, place) = match &raw.variable {
                    Some(v) => (v.as_str(), o_at.key("variable")),
                    None => (*name, g_at.clone()),
                };
                let Some(signal) = m.signals.iter().position(|s| *s == variable) else {
                    return Err(self.err(
                        &place,
                        format!(
                            "the {} plant has no signal `{variable}`; expected one of {}",
                            m.kind,
                            m.signals.join(", ")
                        ),
                    ));
                };
                let feature = self.feature(&o_at, raw, &run)?;
                out.push(Symptom {
                    name: name.to_string(),
                    signal,
                    feature,
                });
                continue;
            }
            let Some(s) = m.symptoms.iter().find(|s| s.name == *name) else {
                return Err(self.err(
                    &g_at,
                    format!(
                        "the {} plant has no symptom `{name}`; expected one of {} (or define it under `plant.outcomes`)",
                        m.kind,
                        known.join(", ")
                    ),
                ));
            };
            if let Some((from, to)) = span(&s.feature) {
                let late = [from, to].into_iter().flatten().find(|&t| t > script.stop);
                if let Some(t) = late {
                    return Err(self.err(
                        &g_at,
                        format!(
                            "the symptom `{name}` reads the signal at {t} s, after the run ends ({} s); define it under `plant.outcomes` for this experiment",
                            script.stop
                        ),
                    ));
                }
            }
            out.push(s.clone());
        }
        Ok(out)
    }
}

#[cfg(test)]
#[path = "machine_tests.rs"]
mod tests;
