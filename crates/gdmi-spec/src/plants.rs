//! The built-in diagnosis plants, `kind: three-tank` and `kind: dc-motor`: every action
//! names a fault of the machine, every goal component a symptom (a built-in one, or one
//! defined under `outcomes` in the FMU plant's vocabulary), and the scripted experiment
//! (`stop_time`, `step`, `schedule`) defaults to the machine's own.

use crate::error::FieldPath;
use crate::load::{Checker, PlantBinding, R};
use crate::raw::{PlantKind, RawPlant};
use gdmi_core::features::Feature;
use gdmi_core::script::{Script, Symptom};
use gdmi_core::script_plant::{FaultMachine, ParameterError, ScriptedDiagnosis};
use gdmi_core::{Component, PlantFactory};
use gdmi_dc_motor::diagnosis as motor;
use gdmi_three_tank::diagnosis as tank;
use std::sync::Arc;

/// What a spec says a built-in diagnosis plant is, kept for describing it.
#[derive(Debug, Clone)]
pub struct DiagnosisPlantInfo {
    /// `three-tank` or `dc-motor`.
    pub kind: String,
    /// The fault each action component sets, in order.
    pub faults: Vec<String>,
    /// The symptom each goal component reads, in order.
    pub symptoms: Vec<Symptom>,
    /// The experiment of one plant call.
    pub script: Script,
}

/// A machine's names and defaults, whichever kind.
struct Machine {
    kind: &'static str,
    faults: &'static [&'static str],
    inputs: &'static [(&'static str, f64, (f64, f64))],
    signals: &'static [&'static str],
    script: Script,
    symptoms: Vec<Symptom>,
}

impl Machine {
    fn of(kind: PlantKind) -> Machine {
        match kind {
            PlantKind::DcMotor => Machine {
                kind: "dc-motor",
                faults: &motor::FAULTS,
                inputs: &motor::INPUTS,
                signals: &motor::SIGNALS,
                script: motor::default_script(),
                symptoms: motor::default_symptoms(),
            },
            _ => Machine {
                kind: "three-tank",
                faults: &tank::FAULTS,
                inputs: &tank::INPUTS,
                signals: &tank::SIGNALS,
                script: tank::default_script(),
                symptoms: tank::default_symptoms(),
            },
        }
    }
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
    pub(crate) fn diagnosis_plant(
        &self,
        kind: PlantKind,
        plant: &RawPlant,
        actions: &[Component],
        goal_names: &[&str],
    ) -> R<(PlantBinding, Arc<dyn PlantFactory>, usize)> {
        let m = Machine::of(kind);
        self.foreign_fields(&plant.arm_fields(), "arm", m.kind)?;
        self.foreign_fields(
            &[
                (plant.path.is_some(), "path"),
                (plant.start_time.is_some(), "start_time"),
                (plant.timeout.is_some(), "timeout"),
                (plant.reset.is_some(), "reset"),
                (plant.input_file.is_some(), "input_file"),
                (plant.bind.is_some(), "bind"),
            ],
            "fmu",
            m.kind,
        )?;
        let faults = self.diagnosis_faults(&m, actions)?;
        let script = self.diagnosis_script(&m, plant)?;
        let symptoms = self.diagnosis_symptoms(&m, plant, goal_names, &script)?;
        let factory = match kind {
            PlantKind::DcMotor => self.scripted::<motor::Motor>(
                plant,
                m.kind,
                &motor::PARAMETERS,
                &script,
                &faults,
                &symptoms,
            )?,
            _ => self.scripted::<tank::Tank>(
                plant,
                m.kind,
                &tank::PARAMETERS,
                &script,
                &faults,
                &symptoms,
            )?,
        };
        let info = DiagnosisPlantInfo {
            kind: m.kind.to_string(),
            faults: faults.iter().map(|&i| m.faults[i].to_string()).collect(),
            symptoms,
            script,
        };
        Ok((PlantBinding::Diagnosis(Box::new(info)), factory, 0))
    }

    /// `set`: the machine's constants and initial state, by the FMU's parameter names.
    /// The diagnosis plant of machine `M`: the spec's experiment, faults and symptoms, and
    /// its `set:` values among `known`.
    fn scripted<M: FaultMachine>(
        &self,
        plant: &RawPlant,
        kind: &str,
        known: &[&str],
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
        self.diagnosis_set(plant, kind, known, |n, v| d.set_parameter(n, v))?;
        Ok(Arc::new(d))
    }

    fn diagnosis_set(
        &self,
        plant: &RawPlant,
        kind: &str,
        known: &[&str],
        mut set: impl FnMut(&str, f64) -> Result<(), ParameterError>,
    ) -> R<()> {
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
    fn diagnosis_script(&self, m: &Machine, plant: &RawPlant) -> R<Script> {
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
        plant: &RawPlant,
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
        let experiment = gdmi_fmu::Experiment {
            start: 0.0,
            stop: script.stop,
            step: script.step,
            tolerance: None,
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
                let feature = self.feature(&o_at, raw, &experiment)?;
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
#[path = "plants_tests.rs"]
mod tests;
