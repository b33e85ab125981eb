//! Model files: a trained learner, with the identity of the problem it was trained on and
//! a checksum over all of it.
//!
//! Format (JSON, `format: "gdmi-model"`, `version: 2`):
//! ```text
//! {"format": "gdmi-model", "version": 2, "spec": NAME,
//!  "fingerprint": {"hash", "plant", "actions": [..], "goal": [..], "learner"},
//!  "training": {"method", "seed", "plant_calls", "goals", "reached"},
//!  "params": [..],
//!  "diagnosis": {..},                      (a diagnosis spec's diagnoser only)
//!  "checksum": "sha256:<64 hex digits>"}
//! ```
//! `hash` is FNV-1a (64 bit, hex) over the other fingerprint fields: an identity check,
//! not a signature. Loading a model against a spec whose fingerprint differs is refused
//! with the fields that differ.
//!
//! `checksum` is SHA-256 over the model's canonical form: the compact JSON that serde_json
//! writes for every other field (no whitespace; keys in the order above, nested ones in
//! their declared order; numbers in the shortest form that reads back as the same `f64`).
//! The reader parses the file, writes that form again and compares: any change to a value
//! after gdmi wrote the file (a bit flip, a one-digit edit, a truncated copy) is refused,
//! while whitespace and the order of keys do not matter. Parameters read back exactly
//! (serde_json's `float_roundtrip`), so the checksum of a file gdmi wrote always matches.
//! A UTF-8 byte order mark before the JSON is skipped, as an editor may add one.
//!
//! The checksum tells a changed file from the one written, not a file gdmi wrote from
//! one written to look like it: every field is also checked against its domain on load
//! ([`Model::check`]): as many finite parameters as the spec's learner has, and for a
//! diagnoser the domains of [`gdmi_diagnosis::DiagnosisModel::check`]. A refusal names
//! the field as a JSON path (`diagnosis.input_scale[3]`) and what was expected.
//!
//! Version 1 files (no checksum) are refused with a request to train again: nothing
//! could tell whether they were changed, and training again gives the same model.

use crate::error::ModelError;
use crate::Spec;
use gdmi_core::Component;
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};
use std::path::Path;

pub const FORMAT: &str = "gdmi-model";
pub const VERSION: u32 = 2;

/// The largest model file read: far beyond any net gdmi trains (a diagnoser of the
/// shipped specs is under 1 MiB), and short of what memory holds.
pub const MAX_BYTES: u64 = 256 << 20;

const CHECKSUM_PREFIX: &str = "sha256:";

/// `training.method` of a goal-solving model and of a diagnoser.
const GDMI_METHOD: &str = "gdmi";
const DIAGNOSIS_METHOD: &str = "gdmi-diagnosis";

/// What a learner depends on: the plant, the codings of actions and goals, the learner's
/// shape. Goal tolerances, solver settings and goal lists do not matter to it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Fingerprint {
    pub hash: String,
    pub plant: String,
    pub actions: Vec<String>,
    pub goal: Vec<String>,
    pub learner: String,
}

/// How the model was trained.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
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
    /// The file's checksum (see the module doc): computed when the file is written,
    /// compared and dropped when it is read; `None` in memory.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    checksum: Option<String>,
}

fn component(c: &Component) -> String {
    // A declared healthy value is part of what a diagnoser learned (absent, the
    // fingerprint is what it was before causes could declare one).
    let healthy = c
        .healthy
        .map(|h| format!(" healthy {h}"))
        .unwrap_or_default();
    format!(
        "{} [{}] {}..{} {:?}{healthy}",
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
            checksum: None,
        }
    }

    /// A model holding the diagnoser trained on the diagnosis spec `spec`.
    pub fn diagnosis(spec: &Spec, diagnoser: gdmi_diagnosis::DiagnosisModel) -> Self {
        let training = TrainingInfo {
            method: DIAGNOSIS_METHOD.into(),
            seed: diagnoser.seed,
            plant_calls: diagnoser.training_calls,
            goals: diagnoser.settings.scenarios,
            reached: diagnoser
                .settings
                .scenarios
                .saturating_sub(diagnoser.plant_failures),
        };
        Model {
            diagnosis: Some(diagnoser),
            ..Model::new(spec, vec![], training)
        }
    }

    /// The model file's text: pretty JSON with its checksum.
    pub fn to_json(&self) -> String {
        let file = Model {
            checksum: Some(self.checksum()),
            ..self.clone()
        };
        serde_json::to_string_pretty(&file).expect("a model serialises")
    }

    /// `sha256:` and the hex SHA-256 of the canonical form (see the module doc).
    fn checksum(&self) -> String {
        let canonical = Model {
            checksum: None,
            ..self.clone()
        };
        let bytes = serde_json::to_vec(&canonical).expect("a model serialises");
        let digest = Sha256::digest(&bytes);
        let mut hex = String::from(CHECKSUM_PREFIX);
        for b in digest.iter() {
            hex.push_str(&format!("{b:02x}"));
        }
        hex
    }

    /// Reads the model at `path` and checks that it was trained on `spec`'s problem.
    pub fn load(path: &Path, spec: &Spec) -> Result<Model, ModelError> {
        let model = Self::read(path)?;
        model.check_fingerprint(path, spec)?;
        if model.diagnosis.is_some() {
            return Err(ModelError::IsDiagnosis {
                path: path.to_path_buf(),
                spec: spec.path.clone(),
            });
        }
        model.check(path, spec)?;
        Ok(model)
    }

    /// Reads the diagnosis model at `path` and checks it against the diagnosis spec
    /// `spec`: the same problem, the same noise model, a net of the declared shape.
    pub fn load_diagnosis(
        path: &Path,
        spec: &Spec,
    ) -> Result<gdmi_diagnosis::DiagnosisModel, ModelError> {
        let model = Self::read(path)?;
        model.check_fingerprint(path, spec)?;
        if model.diagnosis.is_none() {
            return Err(ModelError::NotDiagnosis {
                path: path.to_path_buf(),
                spec: spec.path.clone(),
            });
        }
        model.check(path, spec)?;
        Ok(model.diagnosis.expect("checked above"))
    }

    /// Refuses a model trained on another problem than `spec`'s, saying what differs.
    fn check_fingerprint(&self, path: &Path, spec: &Spec) -> Result<(), ModelError> {
        let here = Fingerprint::of(spec);
        let differences = self.fingerprint.differences(&here);
        if differences.is_empty() {
            return Ok(());
        }
        Err(ModelError::Mismatch {
            path: path.to_path_buf(),
            trained_on: self.spec.clone(),
            spec: spec.path.clone(),
            differences,
        })
    }
}

mod check;
mod read;
#[cfg(test)]
mod tests;
