//! End-to-end: hostile model files. A generated corpus of broken, changed and forged
//! model files — bit flips at seeded places, one-digit edits of parameters, every field
//! of a diagnoser out of its domain (with the checksum recomputed, as a forger would),
//! truncations, wrong formats and versions, non-JSON, huge numbers, duplicated keys —
//! each given to the real `gdmi` binary (`solve`/`evaluate --model` for a goal model,
//! `diagnose`/`evaluate --scenarios --model` for a diagnoser). Each case asserts the exit
//! code, the first line of stderr and that no input (the model, the spec, the symptoms)
//! and no earlier output (a `--trace` or `--csv` file from before) was changed.
//!
//! A change that is no change of content (a byte order mark, CRLF line ends, another
//! layout or order of keys) is accepted: the checksum covers the model's values, not the
//! file's layout.

#[path = "../common/mod.rs"]
mod common;

use common::{gdmi, stderr, text};
use gdmi_spec::Model;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// What every refused case's first line of stderr may say when the change is random.
const ANY_REFUSAL: &[&str] = &[
    "checksum mismatch: the file was changed after gdmi wrote it",
    "not a gdmi model file",
    "this gdmi reads `gdmi-model` version 2",
    "`checksum`: expected `sha256:`",
];

const SYMPTOMS: &str = "specs/symptoms/three_tank_leak2.yaml";
const ARM: &str = "specs/arm2.yaml";

/// The models the corpus is made from, trained once per test binary.
struct Trained {
    dir: PathBuf,
    /// `gdmi train specs/arm2.yaml --calls 300`.
    arm: Vec<u8>,
    /// A small three-tank diagnosis spec and its diagnoser.
    tank_spec: String,
    tank: Vec<u8>,
}

fn trained() -> &'static Trained {
    static TRAINED: OnceLock<Trained> = OnceLock::new();
    TRAINED.get_or_init(|| {
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join(format!("hostile-models-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let arm = dir.join("arm2.model.json");
        let out = gdmi(&[
            "train",
            ARM,
            "--calls",
            "300",
            "--out",
            arm.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));

        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let spec = std::fs::read_to_string(root.join("specs/three_tank_diagnosis.yaml")).unwrap();
        let tank_spec = dir.join("tank.yaml");
        std::fs::write(
            &tank_spec,
            common::diagnosis::with_settings(&spec, &["scenarios: 40", "epochs: 2", "hidden: [6]"]),
        )
        .unwrap();
        let tank = dir.join("tank.model.json");
        let out = gdmi(&[
            "train",
            tank_spec.to_str().unwrap(),
            "--out",
            tank.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        Trained {
            arm: std::fs::read(&arm).unwrap(),
            tank: std::fs::read(&tank).unwrap(),
            tank_spec: tank_spec.display().to_string(),
            dir,
        }
    })
}

/// Which spec a case's model is given to.
#[derive(Clone, Copy, PartialEq, Debug)]
enum Kind {
    /// `solve` or `evaluate` on specs/arm2.yaml.
    Goal,
    /// `diagnose` or `evaluate --scenarios` on the small three-tank diagnosis spec.
    Diagnosis,
    /// Goal-directed `evaluate` on the three-tank diagnosis spec.
    EvaluateOnTank,
}

/// One model file and what gdmi must do with it.
struct Case {
    name: String,
    kind: Kind,
    bytes: Vec<u8>,
    /// The exit code, and what the first line of stderr must say (any one of these).
    code: i32,
    says: Vec<String>,
}

fn refused(name: &str, kind: Kind, bytes: Vec<u8>, says: &str) -> Case {
    Case {
        name: name.into(),
        kind,
        bytes,
        code: 2,
        says: vec![says.into()],
    }
}

fn accepted(name: &str, kind: Kind, bytes: Vec<u8>) -> Case {
    Case {
        name: name.into(),
        kind,
        bytes,
        code: 0,
        says: vec![],
    }
}

/// Runs every case; returns what went wrong, one line per failed case.
fn run(cases: &[Case], family: &str) -> Vec<String> {
    let t = trained();
    let mut failed = vec![];
    for (i, case) in cases.iter().enumerate() {
        let dir = t.dir.join(format!("{family}-{i:03}"));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let model = dir.join("model.json");
        std::fs::write(&model, &case.bytes).unwrap();
        let earlier = dir.join("earlier-output");
        std::fs::write(&earlier, b"earlier output\n").unwrap();
        let (m, e) = (model.to_str().unwrap(), earlier.to_str().unwrap());
        let spec = match case.kind {
            Kind::Goal => ARM.to_string(),
            Kind::Diagnosis | Kind::EvaluateOnTank => t.tank_spec.clone(),
        };
        // A refused model goes with an output from before that must stay; an accepted
        // one runs without outputs.
        let refusing = case.code != 0;
        let args: Vec<&str> = match (case.kind, refusing, i % 2) {
            (Kind::Goal, true, 0) => vec!["solve", ARM, "--model", m, "--trace", e],
            (Kind::Goal, true, _) => {
                vec!["evaluate", ARM, "--goals", "2", "--model", m, "--csv", e]
            }
            (Kind::Goal, false, _) => vec!["solve", ARM, "--model", m],
            (Kind::EvaluateOnTank, _, _) => {
                vec!["evaluate", &spec, "--goals", "2", "--model", m, "--csv", e]
            }
            (Kind::Diagnosis, true, 1) => {
                vec![
                    "evaluate",
                    &spec,
                    "--model",
                    m,
                    "--scenarios",
                    "2",
                    "--csv",
                    e,
                ]
            }
            (Kind::Diagnosis, _, _) => vec![
                "diagnose",
                &spec,
                "--model",
                m,
                "--symptoms",
                SYMPTOMS,
                "--refine-calls",
                "0",
            ],
        };
        let inputs = [spec.as_str(), SYMPTOMS];
        let before: Vec<Vec<u8>> = inputs.iter().map(|p| read(p)).collect();
        let out = gdmi(&args);
        let err = stderr(&out);
        let first = err.lines().next().unwrap_or_default();
        let mut wrong = vec![];
        if out.status.code() != Some(case.code) {
            wrong.push(format!(
                "exit {:?}, expected {}",
                out.status.code(),
                case.code
            ));
        }
        if refusing {
            let prefix = format!("error: {m}");
            if !first.starts_with(&prefix) {
                wrong.push(format!("the first line does not start with `{prefix}`"));
            }
            if !case.says.iter().any(|s| first.contains(s.as_str())) {
                wrong.push(format!("the first line says none of {:?}", case.says));
            }
            if std::fs::read(&earlier).unwrap() != b"earlier output\n" {
                wrong.push("the earlier output was changed".into());
            }
        } else if text(&out.stdout).trim().is_empty() {
            wrong.push("no report on stdout".into());
        }
        if std::fs::read(&model).unwrap() != case.bytes {
            wrong.push("the model file was changed".into());
        }
        for (p, b) in inputs.iter().zip(&before) {
            if read(p) != *b {
                wrong.push(format!("{p} was changed"));
            }
        }
        if !wrong.is_empty() {
            failed.push(format!(
                "{family} #{i} {} ({:?}): {}\n    stderr: {first}",
                case.name,
                args,
                wrong.join("; ")
            ));
        }
    }
    failed
}

fn read(p: &str) -> Vec<u8> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    std::fs::read(root.join(p)).unwrap()
}

fn check(cases: Vec<Case>, family: &str, at_least: usize) {
    assert!(cases.len() >= at_least, "{family}: {} cases", cases.len());
    let refusals = cases.iter().filter(|c| c.code != 0).count();
    eprintln!("{family}: {} cases, {refusals} refused", cases.len());
    let failed = run(&cases, family);
    assert!(failed.is_empty(), "{}", failed.join("\n"));
}

/// A seeded stream of numbers (SplitMix64): the same places every run.
struct Stream(u64);

impl Stream {
    fn below(&mut self, n: usize) -> usize {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) % n as u64) as usize
    }
}

/// The file's JSON values, if it is JSON (numbers compared as the `f64` they read as).
fn values(bytes: &[u8]) -> Option<Value> {
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    serde_json::from_slice(bytes).ok()
}

/// A model file as the struct, changed by `change`, written again with a matching
/// checksum: a forger's file.
fn forged(bytes: &[u8], change: impl FnOnce(&mut Model)) -> Vec<u8> {
    let mut model = Model::parse(Path::new("m.json"), bytes).unwrap();
    change(&mut model);
    model.to_json().into_bytes()
}

/// `bytes` as text with the first `from` replaced by `to` (which must be there).
fn replaced(bytes: &[u8], from: &str, to: &str) -> Vec<u8> {
    let text = String::from_utf8(bytes.to_vec()).unwrap();
    assert!(text.contains(from), "`{from}` is not in the model file");
    text.replacen(from, to, 1).into_bytes()
}

mod bits;
mod digits;
mod domains;
mod files;

use bits::*;
use digits::*;
use domains::*;
