//! The domain of every field of a [`DiagnosisModel`], checked when a model file is read:
//! a diagnoser read from a file must be one that [`super::train_diagnoser`] could have
//! written for a machine of this many causes and symptoms, or it gives wrong diagnoses
//! without a word (a zero or negative input scale, a mean of 1e308, a negative detection
//! threshold). What training computes exactly (the net's shape, the fault count, the
//! threshold) is recomputed and compared; what it measures (the means, the scales, the
//! healthy symptoms) is bounded.

use super::{learned_enough, max_faults, net_config, DiagnosisModel, DiagnosisSettings};
use crate::noise::NoiseModel;

/// The largest magnitude of a symptom value a model may hold (the healthy symptoms, the
/// input means): its square and its differences stay finite.
pub const MAX_MAGNITUDE: f64 = 1e150;

/// How far from the healthy symptoms the mean of the training symptoms may lie, in input
/// scales. Training measures both on the same machine and the scale is at least the
/// spread of the training symptoms, so a trained model lies within a few; a file beyond
/// this many was changed.
pub const MAX_MEAN_OFFSET: f64 = 1e6;

/// A field of a diagnosis model outside its domain: which field (a path such as
/// `input_scale[3]`), what was expected, and what was found.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{field}`: expected {expected}, found {found}")]
pub struct InvalidField {
    pub field: String,
    pub expected: String,
    pub found: String,
}

/// `x` for a message: plain decimals for ordinary magnitudes, an exponent beyond them.
pub fn number(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || (1e-4..1e15).contains(&a) || !x.is_finite() {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

fn invalid(
    field: impl Into<String>,
    expected: impl Into<String>,
    found: impl Into<String>,
) -> InvalidField {
    InvalidField {
        field: field.into(),
        expected: expected.into(),
        found: found.into(),
    }
}

/// `values` holds `len` numbers (`what` says what they are).
fn length(field: &str, values: &[f64], len: usize, what: &str) -> Result<(), InvalidField> {
    if values.len() == len {
        return Ok(());
    }
    Err(invalid(
        field,
        format!("{len} numbers ({what})"),
        values.len().to_string(),
    ))
}

/// Every one of `values` passes `ok`; else the first that does not, by its index.
fn each(
    field: &str,
    values: &[f64],
    expected: impl Fn(usize) -> String,
    ok: impl Fn(usize, f64) -> bool,
) -> Result<(), InvalidField> {
    match values.iter().enumerate().find(|&(i, &v)| !ok(i, v)) {
        Some((i, &v)) => Err(invalid(format!("{field}[{i}]"), expected(i), number(v))),
        None => Ok(()),
    }
}

impl DiagnosisSettings {
    /// The domain of each setting, as a spec's `diagnosis:` block has it.
    pub fn check(&self) -> Result<(), InvalidField> {
        let at_least_one = [
            ("scenarios", self.scenarios),
            ("epochs", self.epochs),
            ("batch", self.batch),
            ("candidates", self.candidates),
        ];
        for (name, v) in at_least_one {
            if v == 0 {
                return Err(invalid(format!("settings.{name}"), "at least 1", "0"));
            }
        }
        if let Some(i) = self.hidden.iter().position(|&h| h == 0) {
            return Err(invalid(
                format!("settings.hidden[{i}]"),
                "a layer size of at least 1",
                "0",
            ));
        }
        let positive = [
            ("learning_rate", self.learning_rate),
            ("ambiguity", self.ambiguity),
        ];
        for (name, v) in positive {
            if !(v.is_finite() && v > 0.0) {
                return Err(invalid(
                    format!("settings.{name}"),
                    "a finite number above 0",
                    number(v),
                ));
            }
        }
        let p = self.false_alarm;
        if !(p > 0.0 && p < 0.5) {
            return Err(invalid(
                "settings.false_alarm",
                "a probability above 0 and below 0.5",
                number(p),
            ));
        }
        Ok(())
    }
}

impl DiagnosisModel {
    /// Checks every field against its domain for a machine of `causes` causes and
    /// `symptoms` symptoms: the settings as a spec has them; the noise, the fault count,
    /// the net's shape and the detection threshold as training computes them from those;
    /// finite parameters, as many as the net has; input scales at least the noise (training
    /// adds the noise's variance to the symptoms'); healthy symptoms and input means of
    /// magnitude at most [`MAX_MAGNITUDE`], the means within [`MAX_MEAN_OFFSET`] input
    /// scales of the healthy symptoms; ambiguity groups of two or more distinct causes;
    /// counts of plant calls and failures that training could have made.
    pub fn check(&self, causes: usize, symptoms: usize) -> Result<(), InvalidField> {
        self.settings.check()?;
        self.noise.check(symptoms)?;
        let want = max_faults(causes);
        if self.max_faults != want {
            return Err(invalid(
                "max_faults",
                format!(
                    "{want} (the most faults at once a diagnoser of {causes} causes tells apart)"
                ),
                self.max_faults.to_string(),
            ));
        }
        self.check_net(causes, symptoms)?;
        self.check_symptoms(symptoms)?;
        self.check_threshold(symptoms)?;
        self.check_groups(causes)?;
        self.check_counts(causes)
    }

    fn check_net(&self, causes: usize, symptoms: usize) -> Result<(), InvalidField> {
        let want = net_config(symptoms, causes, &self.settings);
        let net = &self.net;
        if net.inputs != want.inputs {
            return Err(invalid(
                "net.inputs",
                format!("{} (one per symptom)", want.inputs),
                net.inputs.to_string(),
            ));
        }
        if net.outputs != want.outputs {
            return Err(invalid(
                "net.outputs",
                format!(
                    "{} (one per cause, and one per fault hypothesis of up to {} faults)",
                    want.outputs, self.max_faults
                ),
                net.outputs.to_string(),
            ));
        }
        if net.hidden != want.hidden {
            return Err(invalid(
                "net.hidden",
                format!("{:?} (settings.hidden)", want.hidden),
                format!("{:?}", net.hidden),
            ));
        }
        if net.hidden_activation != want.hidden_activation {
            return Err(invalid(
                "net.hidden_activation",
                format!("{:?}", want.hidden_activation).to_lowercase(),
                format!("{:?}", net.hidden_activation).to_lowercase(),
            ));
        }
        if net.output_activation != want.output_activation {
            return Err(invalid(
                "net.output_activation",
                format!("{:?}", want.output_activation).to_lowercase(),
                format!("{:?}", net.output_activation).to_lowercase(),
            ));
        }
        if !(net.init_scale.is_finite() && net.init_scale > 0.0) {
            return Err(invalid(
                "net.init_scale",
                "a finite number above 0",
                number(net.init_scale),
            ));
        }
        // The count from the layer sizes, without building the net: sizes from a file
        // may be far beyond what memory holds.
        let mut sizes = vec![net.inputs];
        sizes.extend(&net.hidden);
        sizes.push(net.outputs);
        let count = sizes.windows(2).try_fold(0usize, |total, w| {
            w[0].checked_add(1)?
                .checked_mul(w[1])
                .and_then(|layer| total.checked_add(layer))
        });
        if count != Some(self.params.len()) {
            return Err(invalid(
                "params",
                match count {
                    Some(c) => format!("{c} numbers (the parameters of the net {sizes:?})"),
                    None => format!("a net that memory can hold, not {sizes:?}"),
                },
                self.params.len().to_string(),
            ));
        }
        each(
            "params",
            &self.params,
            |_| "a finite number".into(),
            |_, p| p.is_finite(),
        )
    }

    fn check_symptoms(&self, symptoms: usize) -> Result<(), InvalidField> {
        let per_symptom = format!("one per symptom: {symptoms}");
        let bounded = |x: f64| x.is_finite() && x.abs() <= MAX_MAGNITUDE;
        let bound = |what: &str| {
            format!(
                "{what}, a finite number of magnitude at most {}",
                number(MAX_MAGNITUDE)
            )
        };
        length("nominal", &self.nominal, symptoms, &per_symptom)?;
        each(
            "nominal",
            &self.nominal,
            |_| bound("the healthy machine's symptom"),
            |_, x| bounded(x),
        )?;
        let std = &self.noise.std;
        length("input_scale", &self.input_scale, symptoms, &per_symptom)?;
        // Training's scale is sqrt(var + std²) ≥ std; the slack covers rounding only.
        each(
            "input_scale",
            &self.input_scale,
            |j| {
                format!(
                    "a finite number at least the symptom's noise standard deviation {}",
                    number(std[j])
                )
            },
            |j, s| s.is_finite() && s >= std[j] * (1.0 - 1e-12),
        )?;
        length("input_mean", &self.input_mean, symptoms, &per_symptom)?;
        each(
            "input_mean",
            &self.input_mean,
            |_| bound("the mean of the training symptoms"),
            |_, x| bounded(x),
        )?;
        let (mean, nominal, scale) = (&self.input_mean, &self.nominal, &self.input_scale);
        each(
            "input_mean",
            mean,
            |j| {
                format!(
                    "the mean of the training symptoms, within {} input scales ({}) of the healthy symptom nominal[{j}] = {}",
                    number(MAX_MEAN_OFFSET),
                    number(scale[j]),
                    number(nominal[j])
                )
            },
            |j, m| (m - nominal[j]).abs() <= MAX_MEAN_OFFSET * scale[j],
        )
    }

    fn check_threshold(&self, symptoms: usize) -> Result<(), InvalidField> {
        let want = NoiseModel::threshold(symptoms, self.settings.false_alarm);
        let t = self.threshold;
        if t.is_finite() && t >= 0.0 && (t - want).abs() <= 1e-9 * want.abs().max(1.0) {
            return Ok(());
        }
        Err(invalid(
            "threshold",
            format!(
                "{} (the χ² threshold of {symptoms} symptoms at settings.false_alarm = {})",
                number(want),
                number(self.settings.false_alarm)
            ),
            number(t),
        ))
    }

    fn check_groups(&self, causes: usize) -> Result<(), InvalidField> {
        let mut seen = vec![false; causes];
        for (g, group) in self.groups.iter().enumerate() {
            let field = format!("groups[{g}]");
            if group.len() < 2 {
                return Err(invalid(
                    field,
                    "a group of two or more causes",
                    format!("{group:?}"),
                ));
            }
            for (k, &i) in group.iter().enumerate() {
                if i >= causes {
                    return Err(invalid(
                        format!("{field}[{k}]"),
                        format!("a cause index below {causes}"),
                        i.to_string(),
                    ));
                }
                if k > 0 && i <= group[k - 1] {
                    return Err(invalid(
                        field,
                        "ascending cause indices",
                        format!("{group:?}"),
                    ));
                }
                if std::mem::replace(&mut seen[i], true) {
                    return Err(invalid(
                        format!("{field}[{k}]"),
                        "a cause in no other group",
                        i.to_string(),
                    ));
                }
            }
        }
        Ok(())
    }

    fn check_counts(&self, causes: usize) -> Result<(), InvalidField> {
        let scenarios = self.settings.scenarios;
        if !learned_enough(scenarios, self.plant_failures) {
            return Err(invalid(
                "plant_failures",
                format!(
                    "at most half of the {scenarios} scenarios (training keeps no diagnoser that learned from fewer)"
                ),
                self.plant_failures.to_string(),
            ));
        }
        let most = DiagnosisSettings::overhead(causes).saturating_add(scenarios);
        if self.training_calls > most {
            return Err(invalid(
                "training_calls",
                format!(
                    "at most {most} (the healthy machine, three probes per cause and {scenarios} scenarios)"
                ),
                self.training_calls.to_string(),
            ));
        }
        Ok(())
    }
}
