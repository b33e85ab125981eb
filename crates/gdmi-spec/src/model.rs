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
use serde::de::IgnoredAny;
use serde::{Deserialize, Serialize};
use serde_json::Value;
use sha2::{Digest, Sha256};
use std::io::Read;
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

    /// Reads the model file at `path`: its format, version and checksum (not yet whether
    /// it fits a spec: [`Model::check`]).
    pub fn read(path: &Path) -> Result<Model, ModelError> {
        let unreadable = |source| ModelError::Unreadable {
            path: path.to_path_buf(),
            source,
        };
        let file = std::fs::File::open(path).map_err(unreadable)?;
        let mut bytes = vec![];
        file.take(MAX_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(unreadable)?;
        if bytes.len() as u64 > MAX_BYTES {
            return Err(ModelError::TooLarge {
                path: path.to_path_buf(),
                limit_mib: MAX_BYTES >> 20,
            });
        }
        Self::parse(path, &bytes)
    }

    /// [`Model::read`] of a file's content, `bytes`; `path` names it in messages.
    pub fn parse(path: &Path, bytes: &[u8]) -> Result<Model, ModelError> {
        let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
        let text = std::str::from_utf8(bytes).map_err(|e| {
            let (line, column) = position(&bytes[..e.valid_up_to()]);
            ModelError::NotText {
                path: path.to_path_buf(),
                line,
                column,
            }
        })?;
        let not_a_model = |e: serde_json::Error| {
            // The position leads the message, as in a spec's errors.
            let message = e.to_string();
            let suffix = format!(" at line {} column {}", e.line(), e.column());
            ModelError::NotAModel {
                path: path.to_path_buf(),
                line: e.line(),
                column: e.column(),
                message: message
                    .strip_suffix(&suffix)
                    .unwrap_or(&message)
                    .to_string(),
            }
        };
        let start = text.trim_start_matches([' ', '\t', '\n', '\r']);
        if start.is_empty() {
            return Err(ModelError::Empty {
                path: path.to_path_buf(),
            });
        }
        if !start.starts_with('{') {
            serde_json::from_str::<IgnoredAny>(text).map_err(not_a_model)?;
            let (line, column) = position(&bytes[..bytes.len() - start.len()]);
            return Err(ModelError::NotAnObject {
                path: path.to_path_buf(),
                line,
                column,
            });
        }
        let header: Header = serde_json::from_str(text).map_err(not_a_model)?;
        let format = match &header.format {
            Some(Value::String(f)) if f == FORMAT => f,
            other => {
                return Err(ModelError::Format {
                    path: path.to_path_buf(),
                    found: match other {
                        None => "a JSON file without a `format` field".into(),
                        Some(f) => format!("a file of format {f}"),
                    },
                })
            }
        };
        match header.version.as_ref().and_then(Value::as_u64) {
            Some(v) if v == u64::from(VERSION) => {}
            Some(1) => {
                return Err(ModelError::Version1 {
                    path: path.to_path_buf(),
                })
            }
            _ => {
                return Err(ModelError::Format {
                    path: path.to_path_buf(),
                    found: match &header.version {
                        None => format!("a `{format}` file without a `version` field"),
                        Some(v) => format!("a `{format}` file of version {v}"),
                    },
                })
            }
        }
        let mut model: Model = serde_json::from_str(text).map_err(not_a_model)?;
        let Some(stored) = model.checksum.take() else {
            return Err(ModelError::NoChecksum {
                path: path.to_path_buf(),
            });
        };
        let well_formed = stored.strip_prefix(CHECKSUM_PREFIX).is_some_and(|h| {
            h.len() == 64
                && h.bytes()
                    .all(|b| b.is_ascii_digit() || (b'a'..=b'f').contains(&b))
        });
        if !well_formed {
            return Err(ModelError::Field {
                path: path.to_path_buf(),
                field: "checksum".into(),
                expected: format!("`{CHECKSUM_PREFIX}` and 64 lowercase hexadecimal digits"),
                found: format!("{stored:?}"),
            });
        }
        if model.checksum() != stored {
            return Err(ModelError::ChecksumMismatch {
                path: path.to_path_buf(),
            });
        }
        Ok(model)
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
                trained: d.noise.std.clone(),
                spec: spec.path.clone(),
                declared: here.noise.std.clone(),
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

/// The 1-based line and column just past `before` (columns count characters).
fn position(before: &[u8]) -> (usize, usize) {
    let line_start = before
        .iter()
        .rposition(|&b| b == b'\n')
        .map_or(0, |i| i + 1);
    let line = 1 + before.iter().filter(|&&b| b == b'\n').count();
    let column = 1 + String::from_utf8_lossy(&before[line_start..])
        .chars()
        .count();
    (line, column)
}

/// The fields read before the rest: whether this is a model file of this version at all.
#[derive(Deserialize)]
struct Header {
    #[serde(default)]
    format: Option<Value>,
    #[serde(default)]
    version: Option<Value>,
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
        let refused = |text: &[u8]| {
            std::fs::write(&path, text).unwrap();
            Model::load(&path, &s).unwrap_err().to_string()
        };
        let e = refused(b"{\"format\": \"gdmi-model\"");
        assert!(e.contains("bad.json:1:23: not a gdmi model file"), "{e}");
        let e = refused(b"");
        assert!(e.contains("an empty file"), "{e}");
        let e = refused(b"{\"format\": \"gdmi\xff\"}");
        assert!(
            e.contains("bad.json:1:17: not a gdmi model file: not UTF-8"),
            "{e}"
        );
        let e = refused(b"\n  [1, 2]");
        assert!(
            e.contains("bad.json:2:3: not a gdmi model file: expected a JSON object"),
            "{e}"
        );

        let m = Model::new(&s, vec![0.0; 3], info());
        let e = refused(m.to_json().as_bytes());
        assert!(e.contains("`params`: expected 22 numbers"), "{e}");
        let mut m = Model::new(&s, vec![0.0; 22], info());
        m.version = 9;
        let e = refused(m.to_json().as_bytes());
        assert!(
            e.contains("of version 9; this gdmi reads `gdmi-model` version 2"),
            "{e}"
        );
        m.version = 1;
        let e = refused(m.to_json().as_bytes());
        assert!(
            e.contains("version 1, written before model files had a checksum"),
            "{e}"
        );
        assert!(Model::load(&dir.path().join("none.json"), &s)
            .unwrap_err()
            .to_string()
            .contains("cannot read"));
    }

    #[test]
    fn the_checksum_covers_every_value_but_not_the_layout() {
        let s = spec(SPEC);
        let model = Model::new(
            &s,
            (0..22).map(|i| (i as f64 - 7.0) / 3.0).collect(),
            info(),
        );
        let text = model.to_json();
        let path = Path::new("m.json");
        assert_eq!(Model::parse(path, text.as_bytes()).unwrap(), model);
        // Whitespace, the order of keys and a byte order mark are no change of content.
        let compact: Value = serde_json::from_str(&text).unwrap();
        let compact = serde_json::to_string(&compact).unwrap();
        assert_eq!(Model::parse(path, compact.as_bytes()).unwrap(), model);
        let bom = [&b"\xEF\xBB\xBF"[..], text.as_bytes()].concat();
        assert_eq!(Model::parse(path, &bom).unwrap(), model);
        // A changed value, an added key, a missing checksum are.
        let edited = text.replacen("\"seed\": 1", "\"seed\": 2", 1);
        assert_ne!(edited, text);
        let e = Model::parse(path, edited.as_bytes())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("m.json: checksum mismatch: the file was changed"),
            "{e}"
        );
        let added = text.replacen("\"hash\"", "\"extra\": 1, \"hash\"", 1);
        let e = Model::parse(path, added.as_bytes())
            .unwrap_err()
            .to_string();
        assert!(e.contains("unknown field `extra`"), "{e}");
        let at = text.find(",\n  \"checksum\"").unwrap();
        let bare = format!("{}\n}}", &text[..at]);
        let e = Model::parse(path, bare.as_bytes()).unwrap_err().to_string();
        assert!(e.contains("no `checksum` field"), "{e}");
        let upper = text.replace("sha256:", "SHA256:");
        let e = Model::parse(path, upper.as_bytes())
            .unwrap_err()
            .to_string();
        assert!(e.contains("`checksum`: expected `sha256:` and 64"), "{e}");
    }

    #[test]
    fn parameters_read_back_bit_for_bit() {
        let s = spec(SPEC);
        let awkward = [
            0.1,
            -0.0,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            -f64::MAX,
            1.0 / 3.0,
            2.0f64.sqrt(),
            1e21,
            1e-7,
            123_456_789.123_456_79,
        ];
        let params: Vec<f64> = (0..22).map(|i| awkward[i % awkward.len()]).collect();
        let model = Model::new(&s, params.clone(), info());
        let back = Model::parse(Path::new("m.json"), model.to_json().as_bytes()).unwrap();
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&back.params), bits(&params));
        back.check(Path::new("m.json"), &s).unwrap();
    }

    #[test]
    fn a_goal_model_with_training_counts_out_of_their_domain_is_refused() {
        let s = spec(SPEC);
        let mut m = Model::new(&s, vec![0.5; 22], info());
        m.training.reached = 3;
        let e = m.check(Path::new("m.json"), &s).unwrap_err().to_string();
        assert!(
            e.contains("`training.reached`: expected at most training.goals = 2, found 3"),
            "{e}"
        );
        let mut m = Model::new(&s, vec![0.5; 22], info());
        m.training.method = "direct".into();
        let e = m.check(Path::new("m.json"), &s).unwrap_err().to_string();
        assert!(e.contains("`training.method`"), "{e}");
    }
}
