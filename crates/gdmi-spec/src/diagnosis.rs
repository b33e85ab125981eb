//! The diagnosis part of a spec: measurement noise on the goal components (`noise:`, the
//! standard deviation in the component's unit, or a sensor's under `diagnosis.sensors`:
//! crate::sensors) and a `diagnosis:` block. A spec with a
//! `diagnosis:` block is a diagnosis spec: its actions are the causes (faults), its goal
//! components the symptoms.

use crate::error::FieldPath;
use crate::load::{Checker, R};
use crate::num::Num;
use crate::plants::TraceReading;
use gdmi_core::GoalComponent;
use gdmi_diagnosis::{DiagnosisSettings, NoiseModel};
use serde::Deserialize;
use std::collections::BTreeMap;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawDiagnosis {
    /// Simulated fault scenarios to train on (default 9000).
    pub scenarios: Option<usize>,
    pub epochs: Option<usize>,
    pub batch: Option<usize>,
    pub learning_rate: Option<Num>,
    pub hidden: Option<Vec<usize>>,
    /// Probability of a false alarm on the healthy machine (default 0.01).
    pub false_alarm: Option<Num>,
    /// Candidates reported per diagnosis (default 5).
    pub candidates: Option<usize>,
    /// Noise standard deviations within which two causes' symptoms count as alike.
    pub ambiguity: Option<Num>,
    /// Plant calls a diagnosis spends refining on the plant (default
    /// [`gdmi_diagnosis::DEFAULT_REFINE_CALLS`]; 0: the trained net alone).
    pub refine_calls: Option<usize>,
    /// The smallest fault refinement fits, a fraction of the way from healthy to a
    /// cause's range end (default [`gdmi_diagnosis::SMALLEST_FAULT`]).
    pub smallest_fault: Option<Num>,
    /// The sensors' noise per sample of their signals, `{signal: {noise, bias, drift}}`
    /// (the symptoms read off them get theirs from it: crate::sensors).
    pub sensors: Option<BTreeMap<String, crate::sensors::RawSensor>>,
    /// Named sets of observed symptoms, `{name: {symptom: value, ...}}`.
    pub symptoms: Option<BTreeMap<String, BTreeMap<String, Num>>>,
}

/// The checked diagnosis part of a spec.
#[derive(Debug, Clone, PartialEq)]
pub struct DiagnosisSpec {
    pub noise: NoiseModel,
    pub settings: DiagnosisSettings,
    pub refine_calls: usize,
    /// The smallest fault refinement fits ([`gdmi_diagnosis::Diagnoser::smallest_fault`]).
    pub smallest_fault: f64,
    /// The spec's named symptom sets, values in the order of the goal components.
    pub symptoms: Vec<(String, Vec<f64>)>,
}

impl Checker<'_> {
    /// Checks the `diagnosis:` block and the goal components' `noise:` fields.
    pub(crate) fn diagnosis(
        &self,
        raw: Option<&RawDiagnosis>,
        noise: &[Option<Num>],
        goal: &[GoalComponent],
        causes: usize,
        reading: Option<&TraceReading>,
    ) -> R<Option<DiagnosisSpec>> {
        let root = FieldPath::root();
        let Some(raw) = raw else {
            if let Some(i) = noise.iter().position(Option::is_some) {
                return Err(self.err_key(
                    &root.key("goal").index(i).key("noise"),
                    "`noise` is read by diagnosis specs only; add a `diagnosis:` block, or leave `noise` out",
                ));
            }
            return Ok(None);
        };
        let noise = self.noise_model(raw.sensors.as_ref(), noise, goal, reading)?;
        let at = root.key("diagnosis");
        let defaults = DiagnosisSettings::default();
        use crate::limits::{at_most, MAX_CANDIDATES, MAX_EPOCHS, MAX_SCENARIOS};
        // A count of at least 1 and at most `max` (`what` names it in the message).
        let count = |v: Option<usize>, name: &str, default: usize, max: usize| -> R<usize> {
            match v {
                Some(0) => Err(self.err(&at.key(name), "expected at least 1")),
                Some(v) => at_most(v, max, name).map_err(|e| self.err(&at.key(name), e)),
                None => Ok(default),
            }
        };
        let scenarios = count(
            raw.scenarios,
            "scenarios",
            defaults.scenarios,
            MAX_SCENARIOS,
        )?;
        let false_alarm = match raw.false_alarm {
            Some(v) => {
                let p = self.positive(&at.key("false_alarm"), v)?;
                if p >= 0.5 {
                    return Err(self.err(
                        &at.key("false_alarm"),
                        format!("expected a probability below 0.5, found {p}"),
                    ));
                }
                p
            }
            None => defaults.false_alarm,
        };
        if let Some(h) = &raw.hidden {
            if let Some(i) = h.iter().position(|&n| n == 0) {
                return Err(self.err(
                    &at.key("hidden").index(i),
                    "expected a layer size of at least 1",
                ));
            }
            // The diagnoser maps the symptoms to the causes (at least).
            let layers: Vec<usize> = std::iter::once(goal.len())
                .chain(h.iter().copied())
                .chain(std::iter::once(causes))
                .collect();
            crate::limits::net_size(&layers).map_err(|e| self.err(&at.key("hidden"), e))?;
        }
        let settings = DiagnosisSettings {
            scenarios,
            epochs: count(raw.epochs, "epochs", defaults.epochs, MAX_EPOCHS)?,
            batch: count(raw.batch, "batch", defaults.batch, MAX_SCENARIOS)?,
            learning_rate: match raw.learning_rate {
                Some(v) => self.positive(&at.key("learning_rate"), v)?,
                None => defaults.learning_rate,
            },
            hidden: raw.hidden.clone().unwrap_or(defaults.hidden),
            false_alarm,
            candidates: count(
                raw.candidates,
                "candidates",
                defaults.candidates,
                MAX_CANDIDATES,
            )?,
            ambiguity: match raw.ambiguity {
                Some(v) => self.positive(&at.key("ambiguity"), v)?,
                None => defaults.ambiguity,
            },
        };
        let names: Vec<&str> = goal.iter().map(|g| g.component.name.as_str()).collect();
        let mut symptoms = vec![];
        for (name, set) in raw.symptoms.iter().flatten() {
            let si = at.key("symptoms").key(name);
            if let Some(extra) = set.keys().find(|k| !names.contains(&k.as_str())) {
                return Err(self.err_key(
                    &si.key(extra),
                    format!(
                        "`{extra}` is not a symptom (goal component); expected {}",
                        names.join(", ")
                    ),
                ));
            }
            let values = names
                .iter()
                .zip(goal)
                .map(|(n, g)| match set.get(*n) {
                    Some(&v) => {
                        let x = self.finite(&si.key(n), v)?;
                        crate::symptoms::plausible(x, &g.component)
                            .map_err(|m| self.err(&si.key(n), m))?;
                        Ok(x)
                    }
                    None => Err(self.err(&si, format!("missing symptom `{n}`"))),
                })
                .collect::<R<Vec<f64>>>()?;
            symptoms.push((name.clone(), values));
        }
        Ok(Some(DiagnosisSpec {
            noise,
            settings,
            refine_calls: match raw.refine_calls {
                Some(n) => at_most(n, crate::limits::MAX_CALLS_PER_GOAL, "refine calls")
                    .map_err(|e| self.err(&at.key("refine_calls"), e))?,
                None => gdmi_diagnosis::DEFAULT_REFINE_CALLS,
            },
            smallest_fault: match raw.smallest_fault {
                None => gdmi_diagnosis::SMALLEST_FAULT,
                Some(v) => {
                    let place = at.key("smallest_fault");
                    let x = self.finite(&place, v)?;
                    if !(x > 0.0 && x < 1.0) {
                        return Err(self.err(
                            &place,
                            format!("expected a fraction of the way to a range's end above 0 and below 1 (0.05: the training mix's smallest fault), found {x}"),
                        ));
                    }
                    x
                }
            },
            symptoms,
        }))
    }
}
