//! Whether a model fits its spec and every field lies in its domain.

use super::{Model, DIAGNOSIS_METHOD, GDMI_METHOD};
use crate::error::ModelError;
use crate::Spec;
use std::path::Path;

impl Model {
    /// Checks that this model fits `spec` and that every field lies in its domain: what
    /// [`Model::load`] and [`Model::load_diagnosis`] check once the checksum matched, and
    /// what a model must pass before it is written. `path` names the file in messages.
    pub fn check(&self, path: &Path, spec: &Spec) -> Result<(), ModelError> {
        self.check_fingerprint(path, spec)?;
        let field = |field: &str, expected: String, found: String| ModelError::Field {
            path: path.to_path_buf(),
            field: field.to_string(),
            expected,
            found,
        };
        let t = &self.training;
        let Some(d) = &self.diagnosis else {
            if t.method != GDMI_METHOD {
                return Err(field(
                    "training.method",
                    format!("\"{GDMI_METHOD}\""),
                    format!("{:?}", t.method),
                ));
            }
            if t.reached > t.goals {
                return Err(field(
                    "training.reached",
                    format!("at most training.goals = {}", t.goals),
                    t.reached.to_string(),
                ));
            }
            let learner = &spec.problem.learner;
            let want = param_count(learner);
            if want != Some(self.params.len()) {
                return Err(field(
                    "params",
                    format!(
                        "{} numbers (the parameters of the learner {})",
                        want.map_or("more".into(), |w| w.to_string()),
                        self.fingerprint.learner
                    ),
                    self.params.len().to_string(),
                ));
            }
            if let Some(i) = self.params.iter().position(|p| !p.is_finite()) {
                return Err(field(
                    &format!("params[{i}]"),
                    "a finite number".into(),
                    self.params[i].to_string(),
                ));
            }
            return Ok(());
        };
        let Some(here) = &spec.diagnosis else {
            return Err(ModelError::NoDiagnosisBlock {
                path: path.to_path_buf(),
                spec: spec.path.clone(),
            });
        };
        if !self.params.is_empty() {
            return Err(field(
                "params",
                "[] (a diagnosis model keeps its net's parameters in `diagnosis.params`)".into(),
                format!("{} numbers", self.params.len()),
            ));
        }
        let (n, symptoms) = (spec.problem.action_dim(), spec.problem.goal_dim());
        d.check(n, symptoms)
            .map_err(|e| field(&format!("diagnosis.{}", e.field), e.expected, e.found))?;
        if d.noise != here.noise {
            return Err(ModelError::Noise {
                path: path.to_path_buf(),
                trained: described(&d.noise),
                spec: spec.path.clone(),
                declared: described(&here.noise),
            });
        }
        let consistent = [
            (
                "training.method",
                t.method == DIAGNOSIS_METHOD,
                format!("\"{DIAGNOSIS_METHOD}\""),
                format!("{:?}", t.method),
            ),
            (
                "training.seed",
                t.seed == d.seed,
                format!("diagnosis.seed = {}", d.seed),
                t.seed.to_string(),
            ),
            (
                "training.plant_calls",
                t.plant_calls == d.training_calls,
                format!("diagnosis.training_calls = {}", d.training_calls),
                t.plant_calls.to_string(),
            ),
            (
                "training.goals",
                t.goals == d.settings.scenarios,
                format!("diagnosis.settings.scenarios = {}", d.settings.scenarios),
                t.goals.to_string(),
            ),
            (
                "training.reached",
                t.reached == d.settings.scenarios - d.plant_failures,
                format!(
                    "the scenarios simulated, {}",
                    d.settings.scenarios - d.plant_failures
                ),
                t.reached.to_string(),
            ),
        ];
        for (name, ok, expected, found) in consistent {
            if !ok {
                return Err(field(name, expected, found));
            }
        }
        Ok(())
    }
}

/// The parameter count of a net of shape `config`, from its layer sizes (`None` beyond
/// what a `usize` counts).
fn param_count(config: &gdmi_core::MlpConfig) -> Option<usize> {
    let mut sizes = vec![config.inputs];
    sizes.extend(&config.hidden);
    sizes.push(config.outputs);
    sizes.windows(2).try_fold(0usize, |total, w| {
        w[0].checked_add(1)?
            .checked_mul(w[1])
            .and_then(|layer| total.checked_add(layer))
    })
}

/// A noise model in a message: the symptoms' standard deviations, and the sensors that
/// give them, if any.
fn described(noise: &gdmi_diagnosis::NoiseModel) -> String {
    let mut s = format!("{:?}", noise.std);
    for sensor in &noise.sensors {
        s += &format!(
            ", sensor {} (noise {}, bias {}, drift {}, {} samples, read by {} symptoms)",
            sensor.signal,
            sensor.noise,
            sensor.bias,
            sensor.drift,
            sensor.samples,
            sensor.reads.len()
        );
    }
    s
}
