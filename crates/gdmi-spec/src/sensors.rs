//! The symptoms' noise of a diagnosis spec: where it physically lives. A sensor under
//! `diagnosis.sensors` (`y1: {noise: 0.3, bias: 0.05, drift: 1e-4}`) declares the white
//! noise on each sample of a recorded signal, and optionally a bias and a drift rate per
//! run; every symptom that is a linear feature of that signal (`final`, `at`, `mean`,
//! `integral`) gets its noise from it, correlated with the other symptoms of the same
//! samples. A symptom that reads no declared sensor, or reads it through a feature that is
//! not linear in its samples (`min`, `max`, `rms`, `crossing`), declares its own `noise:`.

use crate::error::FieldPath;
use crate::load::{Checker, R};
use crate::num::Num;
use crate::plants::TraceReading;
use gdmi_core::features::Feature;
use gdmi_core::GoalComponent;
use gdmi_diagnosis::noise::{Reading, Sensor};
use gdmi_diagnosis::NoiseModel;
use serde::Deserialize;
use std::collections::BTreeMap;

/// One sensor's noise: standard deviations in its signal's unit (the drift's per second).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RawSensor {
    pub noise: Num,
    pub bias: Option<Num>,
    pub drift: Option<Num>,
}

/// The most samples a run with sensors may record.
const MAX_SAMPLES: usize = 1_000_000;

fn feature_name(f: &Feature) -> &'static str {
    match f {
        Feature::Final => "final value",
        Feature::At(_) => "value at a time",
        Feature::Mean(_) => "mean",
        Feature::Min(_) => "minimum",
        Feature::Max(_) => "maximum",
        Feature::Rms(_) => "root mean square",
        Feature::Integral(_) => "integral",
        Feature::Crossing { .. } => "crossing time",
    }
}

impl Checker<'_> {
    /// The symptoms' noise model from the goal components' `noise:` and the sensors.
    pub(crate) fn noise_model(
        &self,
        sensors: Option<&BTreeMap<String, RawSensor>>,
        noise: &[Option<Num>],
        goal: &[GoalComponent],
        reading: Option<&TraceReading>,
    ) -> R<NoiseModel> {
        let root = FieldPath::root();
        let at = root.key("diagnosis").key("sensors");
        let mut declared: Vec<Sensor> = vec![];
        for (name, raw) in sensors.into_iter().flatten() {
            let si = at.key(name);
            let Some(reading) = reading else {
                return Err(self.err_key(
                    &at,
                    "sensors are read off a recorded run, and this plant's outcomes are computed whole (its symptoms are not features of a signal): declare `noise` on each symptom instead",
                ));
            };
            if !reading.symptoms.iter().any(|(s, _)| s == name) {
                let mut read: Vec<&str> =
                    reading.symptoms.iter().map(|(s, _)| s.as_str()).collect();
                read.sort_unstable();
                read.dedup();
                return Err(self.err_key(
                    &si,
                    format!(
                        "no symptom reads `{name}`; the symptoms read {}",
                        read.join(", ")
                    ),
                ));
            }
            let optional = |field: &str, v: Option<Num>| -> R<f64> {
                v.map_or(Ok(0.0), |v| self.non_negative(&si.key(field), v))
            };
            declared.push(Sensor {
                signal: name.clone(),
                noise: self.positive(&si.key("noise"), raw.noise)?,
                bias: optional("bias", raw.bias)?,
                drift: optional("drift", raw.drift)?,
                samples: 0,
                reads: vec![],
            });
        }
        let times = match reading {
            Some(r) if !declared.is_empty() => {
                let t = r.times(MAX_SAMPLES + 1);
                if t.len() > MAX_SAMPLES {
                    return Err(self.err_key(
                        &at,
                        format!("the run records more than {MAX_SAMPLES} samples of each signal; sensors are read per sample: declare `noise` on each symptom instead, or take longer communication steps"),
                    ));
                }
                t
            }
            _ => vec![],
        };
        for s in &mut declared {
            s.samples = times.len();
        }
        let mut own = vec![1.0; goal.len()];
        for (j, g) in goal.iter().enumerate() {
            let gp = root.key("goal").index(j);
            let name = &g.component.name;
            let read = reading.map(|r| &r.symptoms[j]);
            let sensor =
                read.and_then(|(signal, _)| declared.iter().position(|s| &s.signal == signal));
            match (sensor, read) {
                (Some(k), Some((signal, feature))) => match (feature.weights(&times), noise[j]) {
                    (Some((first, w)), None) => {
                        declared[k].reads.push(Reading::new(j, first, w, &times));
                    }
                    (Some((first, w)), Some(_)) => {
                        let alone = Sensor {
                            reads: vec![Reading::new(j, first, w, &times)],
                            ..declared[k].clone()
                        };
                        let sd = alone.variances().next().unwrap_or(0.0).sqrt();
                        return Err(self.err_key(
                            &gp.key("noise"),
                            format!("`{name}` is the {} of `{signal}`, whose sensor under `diagnosis.sensors` gives it its noise ({sd:.3e}); leave `noise` out, or the sensor", feature_name(feature)),
                        ));
                    }
                    (None, Some(v)) => own[j] = self.positive(&gp.key("noise"), v)?,
                    (None, None) => {
                        return Err(self.err(
                            &gp,
                            format!("`{name}` is the {} of `{signal}`, which is not linear in its samples: its noise does not follow from the sensor's; declare `noise` (its standard deviation, in {})", feature_name(feature), unit(g)),
                        ))
                    }
                },
                _ => match noise[j] {
                    Some(v) => own[j] = self.positive(&gp.key("noise"), v)?,
                    None => {
                        let sensor = match read {
                            Some((signal, _)) => format!(", or a sensor for `{signal}` under `diagnosis.sensors`"),
                            None => String::new(),
                        };
                        return Err(self.err(
                            &gp,
                            format!(
                                "a diagnosis spec needs `noise` on every symptom: the measurement noise's standard deviation of `{name}`, in {}{sensor}",
                                unit(g)
                            ),
                        ));
                    }
                },
            }
        }
        if let Some(idle) = declared.iter().find(|s| s.reads.is_empty()) {
            return Err(self.err_key(
                &at.key(&idle.signal),
                format!("the sensor of `{}` gives no symptom its noise: each symptom of it is a feature that is not linear in its samples and declares its own `noise`; leave the sensor out", idle.signal),
            ));
        }
        if declared.is_empty() {
            return Ok(NoiseModel::independent(own));
        }
        for s in &declared {
            for (r, var) in s.reads.iter().zip(s.variances()) {
                let sd = var.sqrt();
                if !(sd.is_normal() && sd > 0.0) {
                    return Err(self.err(
                        &at.key(&s.signal).key("noise"),
                        format!(
                            "gives `{}` a noise of standard deviation {sd}: expected one a number can hold, finite and above 0",
                            goal[r.symptom].component.name
                        ),
                    ));
                }
            }
        }
        NoiseModel::with_sensors(&own, declared).map_err(|e| {
            let why = if e.field == "noise.sensors" {
                "some symptoms read their sensor's samples in ways that are combinations of each other's (two means over the same window, say), so their noise is one and the same and the symptoms' covariance singular: leave one out".to_string()
            } else {
                e.to_string()
            };
            self.err_key(&at, format!("the symptoms' noise from these sensors: {why}"))
        })
    }
}

fn unit(g: &GoalComponent) -> &str {
    if g.component.unit.is_empty() {
        "its unit"
    } else {
        &g.component.unit
    }
}
