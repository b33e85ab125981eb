//! Model files: a trained learner, with the identity of the problem it was trained on.
//!
//! Format (JSON, `format: "gdmi-model"`, `version: 1`):
//! ```text
//! {"format": "gdmi-model", "version": 1, "spec": NAME,
//!  "fingerprint": {"hash", "plant", "actions": [..], "goal": [..], "learner"},
//!  "training": {"method", "seed", "plant_calls", "goals", "reached"},
//!  "params": [..]}
//! ```
//! `hash` is FNV-1a (64 bit, hex) over the other fingerprint fields: an identity check,
//! not a signature. Loading a model against a spec whose fingerprint differs is refused
//! with the fields that differ.

use crate::error::ModelError;
use crate::Spec;
use gdmi_core::Component;
use serde::{Deserialize, Serialize};
use std::path::Path;

pub const FORMAT: &str = "gdmi-model";
pub const VERSION: u32 = 1;

/// What a learner depends on: the plant, the codings of actions and goals, the learner's
/// shape. Goal tolerances, solver settings and goal lists do not matter to it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Fingerprint {
    pub hash: String,
    pub plant: String,
    pub actions: Vec<String>,
    pub goal: Vec<String>,
    pub learner: String,
}

/// How the model was trained.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrainingInfo {
    pub method: String,
    pub seed: u64,
    pub plant_calls: usize,
    pub goals: usize,
    pub reached: usize,
}

/// A model file's contents.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Model {
    pub format: String,
    pub version: u32,
    pub spec: String,
    pub fingerprint: Fingerprint,
    pub training: TrainingInfo,
    pub params: Vec<f64>,
    /// A diagnosis spec's trained diagnoser (then `params` is empty).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub diagnosis: Option<gdmi_diagnosis::DiagnosisModel>,
}

fn component(c: &Component) -> String {
    format!(
        "{} [{}] {}..{} {:?}",
        c.name, c.unit, c.lo, c.hi, c.encoding
    )
    .to_lowercase()
}

fn fnv1a(parts: &[&str]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in parts {
        for b in p.bytes().chain(std::iter::once(0)) {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    format!("{h:016x}")
}

impl Fingerprint {
    /// The fingerprint of a spec's problem.
    pub fn of(spec: &Spec) -> Self {
        let p = &spec.problem;
        let plant = p.plant.fingerprint();
        let actions: Vec<String> = p.actions.components().iter().map(component).collect();
        let goal: Vec<String> = p.goal.iter().map(|g| component(&g.component)).collect();
        let l = &p.learner;
        let learner = format!(
            "mlp {} -> {:?} -> {}, {:?}/{:?}, state input {}",
            l.inputs, l.hidden, l.outputs, l.hidden_activation, l.output_activation, p.state_input
        )
        .to_lowercase();
        let mut parts: Vec<&str> = vec![&plant];
        parts.extend(actions.iter().map(String::as_str));
        parts.push("|");
        parts.extend(goal.iter().map(String::as_str));
        parts.push(&learner);
        Fingerprint {
            hash: fnv1a(&parts),
            plant,
            actions,
            goal,
            learner,
        }
    }

    /// What differs between the fingerprint a model was trained on (`self`) and a spec's.
    fn differences(&self, spec: &Fingerprint) -> Vec<String> {
        let mut d = vec![];
        if self.plant != spec.plant {
            d.push(format!(
                "the plant: trained on `{}`, the spec has `{}`",
                self.plant, spec.plant
            ));
        }
        if self.actions != spec.actions {
            d.push(format!(
                "the actions: trained on [{}], the spec has [{}]",
                self.actions.join("; "),
                spec.actions.join("; ")
            ));
        }
        if self.goal != spec.goal {
            d.push(format!(
                "the goal: trained on [{}], the spec has [{}]",
                self.goal.join("; "),
                spec.goal.join("; ")
            ));
        }
        if self.learner != spec.learner {
            d.push(format!(
                "the learner: trained as `{}`, the spec has `{}`",
                self.learner, spec.learner
            ));
        }
        if d.is_empty() && self.hash != spec.hash {
            d.push(format!(
                "the fingerprint hash: {} in the model, {} for the spec",
                self.hash, spec.hash
            ));
        }
        d
    }
}

impl Model {
    /// A model of `params` trained on `spec`.
    pub fn new(spec: &Spec, params: Vec<f64>, training: TrainingInfo) -> Self {
        Model {
            format: FORMAT.to_string(),
            version: VERSION,
            spec: spec.name.clone(),
            fingerprint: Fingerprint::of(spec),
            training,
            params,
            diagnosis: None,
        }
    }

    /// A model holding the diagnoser trained on the diagnosis spec `spec`.
    pub fn diagnosis(spec: &Spec, diagnoser: gdmi_diagnosis::DiagnosisModel) -> Self {
        let training = TrainingInfo {
            method: "gdmi-diagnosis".into(),
            seed: diagnoser.seed,
            plant_calls: diagnoser.training_calls,
            goals: diagnoser.settings.scenarios,
            reached: diagnoser.settings.scenarios - diagnoser.plant_failures,
        };
        Model {
            diagnosis: Some(diagnoser),
            ..Model::new(spec, vec![], training)
        }
    }

    /// Reads the diagnosis model at `path` and checks it against the diagnosis spec
    /// `spec`: the same problem, the same noise model, a net of the declared shape.
    pub fn load_diagnosis(
        path: &Path,
        spec: &Spec,
    ) -> Result<gdmi_diagnosis::DiagnosisModel, ModelError> {
        let model = Self::read(path, spec)?;
        let Some(d) = model.diagnosis else {
            return Err(ModelError::NotDiagnosis {
                path: path.to_path_buf(),
                spec: spec.path.clone(),
            });
        };
        let Some(here) = &spec.diagnosis else {
            return Err(ModelError::NoDiagnosisBlock {
                path: path.to_path_buf(),
                spec: spec.path.clone(),
            });
        };
        if d.noise != here.noise {
            return Err(ModelError::Noise {
                path: path.to_path_buf(),
                trained: d.noise.std.clone(),
                spec: spec.path.clone(),
                declared: here.noise.std.clone(),
            });
        }
        let n = spec.problem.action_dim();
        let classes = gdmi_diagnosis::scenario::hypotheses(n, d.max_faults).len();
        let want = gdmi_core::Mlp::new(&d.net, &mut gdmi_core::rng::stream(0, 0)).param_count();
        let d_in = spec.problem.goal_dim();
        if d.net.inputs != d_in
            || d.net.outputs != n + classes
            || d.params.len() != want
            || d.input_mean.len() != d_in
            || d.input_scale.len() != d_in
            || d.nominal.len() != d_in
            || d.groups.iter().flatten().any(|&i| i >= n)
        {
            return Err(ModelError::Shape {
                path: path.to_path_buf(),
                spec: spec.path.clone(),
                causes: n,
                symptoms: d_in,
            });
        }
        if let Some(index) = d.params.iter().position(|p| !p.is_finite()) {
            return Err(ModelError::NonFinite {
                path: path.to_path_buf(),
                index,
            });
        }
        Ok(d)
    }

    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("a model serialises")
    }

    /// Reads the model at `path` and checks that it was trained on `spec`'s problem.
    pub fn load(path: &Path, spec: &Spec) -> Result<Model, ModelError> {
        let model = Self::read(path, spec)?;
        if model.diagnosis.is_some() {
            return Err(ModelError::IsDiagnosis {
                path: path.to_path_buf(),
                spec: spec.path.clone(),
            });
        }
        let want = gdmi_core::Mlp::new(&spec.problem.learner, &mut gdmi_core::rng::stream(0, 0))
            .param_count();
        if model.params.len() != want {
            return Err(ModelError::ParamCount {
                path: path.to_path_buf(),
                found: model.params.len(),
                want,
            });
        }
        if let Some(index) = model.params.iter().position(|p| !p.is_finite()) {
            return Err(ModelError::NonFinite {
                path: path.to_path_buf(),
                index,
            });
        }
        Ok(model)
    }

    /// Reads a model file and checks its format and fingerprint against `spec`.
    fn read(path: &Path, spec: &Spec) -> Result<Model, ModelError> {
        let text = std::fs::read_to_string(path).map_err(|source| ModelError::Unreadable {
            path: path.to_path_buf(),
            source,
        })?;
        let model: Model = serde_json::from_str(&text).map_err(|e| ModelError::NotAModel {
            path: path.to_path_buf(),
            line: e.line(),
            column: e.column(),
            source: e,
        })?;
        if model.format != FORMAT || model.version != VERSION {
            return Err(ModelError::Format {
                path: path.to_path_buf(),
                format: model.format,
                version: model.version,
            });
        }
        let here = Fingerprint::of(spec);
        let diff = model.fingerprint.differences(&here);
        if !diff.is_empty() {
            return Err(ModelError::Mismatch {
                path: path.to_path_buf(),
                trained_on: model.spec,
                spec: spec.path.clone(),
                differences: diff,
            });
        }
        Ok(model)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPEC: &str = "plant: {kind: arm, links: [1.0, 0.5]}\nactions:\n  - {name: q1, range: [-pi, pi]}\n  - {name: q2, range: [-pi, pi]}\ngoal:\n  - {name: x, range: [-1.5, 1.5], tolerance: 0.01}\n  - {name: y, range: [-1.5, 1.5], tolerance: 0.01}\nlearner: {hidden: [4]}\n";

    fn spec(text: &str) -> Spec {
        crate::load_str(Path::new("m.yaml"), text).unwrap()
    }

    fn info() -> TrainingInfo {
        TrainingInfo {
            method: "gdmi".into(),
            seed: 1,
            plant_calls: 10,
            goals: 2,
            reached: 1,
        }
    }

    #[test]
    fn a_model_round_trips_and_refuses_another_plant() {
        let s = spec(SPEC);
        let n = 2 * 4 + 4 + 4 * 2 + 2;
        let model = Model::new(&s, (0..n).map(|i| i as f64 * 0.1).collect(), info());
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("m.json");
        std::fs::write(&path, model.to_json()).unwrap();
        assert_eq!(Model::load(&path, &s).unwrap(), model);

        let other = spec(&SPEC.replace("links: [1.0, 0.5]", "links: [1.0, 0.6]"));
        let e = Model::load(&path, &other).unwrap_err().to_string();
        assert!(e.contains("the plant") && e.contains("0.6"), "{e}");
        let other = spec(&SPEC.replace("hidden: [4]", "hidden: [5]"));
        let e = Model::load(&path, &other).unwrap_err().to_string();
        assert!(e.contains("the learner"), "{e}");
        let other = spec(&SPEC.replace(
            "{name: q2, range: [-pi, pi]}",
            "{name: q2, range: [-pi, pi], encoding: angle}",
        ));
        let e = Model::load(&path, &other).unwrap_err().to_string();
        assert!(e.contains("the actions") && e.contains("angle"), "{e}");
        // Tolerances do not matter to a learner.
        let looser = spec(&SPEC.replace("tolerance: 0.01", "tolerance: 0.05"));
        assert!(Model::load(&path, &looser).is_ok());
    }

    #[test]
    fn broken_files_are_refused_with_a_reason() {
        let s = spec(SPEC);
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bad.json");
        std::fs::write(&path, "{\"format\": \"gdmi-model\"").unwrap();
        assert!(Model::load(&path, &s)
            .unwrap_err()
            .to_string()
            .contains("not a gdmi model file"));
        let mut m = Model::new(&s, vec![0.0; 3], info());
        std::fs::write(&path, m.to_json()).unwrap();
        assert!(Model::load(&path, &s)
            .unwrap_err()
            .to_string()
            .contains("parameters"));
        m.version = 9;
        std::fs::write(&path, m.to_json()).unwrap();
        assert!(Model::load(&path, &s)
            .unwrap_err()
            .to_string()
            .contains("version"));
        assert!(Model::load(&dir.path().join("none.json"), &s)
            .unwrap_err()
            .to_string()
            .contains("cannot read"));
    }
}
