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
        let at = spec.find("\ndiagnosis:").unwrap();
        let tank_spec = dir.join("tank.yaml");
        std::fs::write(
            &tank_spec,
            format!(
                "{}\ndiagnosis: {{scenarios: 40, epochs: 2, hidden: [6]}}\n",
                &spec[..at]
            ),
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

#[test]
fn bit_flips_at_seeded_places_are_refused() {
    let t = trained();
    let mut cases = vec![];
    let mut rng = Stream(16);
    let mut benign = 0;
    for (kind, bytes, n) in [(Kind::Goal, &t.arm, 16), (Kind::Diagnosis, &t.tank, 14)] {
        for _ in 0..n {
            let mut flipped = bytes.clone();
            let at = rng.below(flipped.len());
            let bit = rng.below(8);
            flipped[at] ^= 1 << bit;
            let name = format!("bit {bit} of byte {at}");
            // A flip that leaves every value as it was (`e` to `E` in an exponent) is
            // no change of content; every other one is refused.
            if values(&flipped).is_some() && values(&flipped) == values(bytes) {
                benign += 1;
                cases.push(accepted(&name, kind, flipped));
                continue;
            }
            cases.push(Case {
                name,
                kind,
                bytes: flipped,
                code: 2,
                says: ANY_REFUSAL.iter().map(|s| s.to_string()).collect(),
            });
        }
    }
    assert!(benign <= 2, "{benign} of the flips changed no value");
    check(cases, "flip", 30);
}

/// Each of the `picks` digits of the value after `key` (counted from its start, up to
/// `end`) changed to the next digit.
fn digit_edits(bytes: &[u8], key: &str, end: u8, picks: &[usize]) -> Vec<(String, Vec<u8>)> {
    let start = find(bytes, key) + key.len();
    let end = start + bytes[start..].iter().position(|&b| b == end).unwrap();
    let digits: Vec<usize> = (start..end)
        .filter(|&i| bytes[i].is_ascii_digit())
        .collect();
    picks
        .iter()
        .map(|&p| {
            let at = digits[p % digits.len()];
            let mut b = bytes.to_vec();
            b[at] = b'0' + (b[at] - b'0' + 1) % 10;
            (format!("digit at byte {at}"), b)
        })
        .collect()
}

fn find(bytes: &[u8], what: &str) -> usize {
    bytes
        .windows(what.len())
        .position(|w| w == what.as_bytes())
        .unwrap_or_else(|| panic!("`{what}` is not in the model file"))
}

#[test]
fn one_digit_edits_of_the_parameters_are_refused() {
    let t = trained();
    let mut cases = vec![];
    let mismatch = "checksum mismatch: the file was changed after gdmi wrote it";
    for (name, b) in digit_edits(&t.arm, "\"params\": [\n", b']', &[0, 7, 101, 555, 1999]) {
        cases.push(refused(&name, Kind::Goal, b, mismatch));
    }
    for (name, b) in digit_edits(&t.tank, "\"params\": [\n", b']', &[3, 250, 4000]) {
        cases.push(refused(&name, Kind::Diagnosis, b, mismatch));
    }
    for (name, b) in digit_edits(&t.tank, "\"input_scale\": [", b']', &[2, 40]) {
        cases.push(refused(&name, Kind::Diagnosis, b, mismatch));
    }
    for (name, b) in digit_edits(&t.tank, "\"threshold\": ", b',', &[0]) {
        cases.push(refused(&name, Kind::Diagnosis, b, mismatch));
    }
    check(cases, "digit", 11);
}

type Forgery = Box<dyn Fn(&mut Model)>;

/// A field out of its domain, the checksum recomputed: the field is named.
fn diagnosis_forgeries() -> Vec<(&'static str, &'static str, Forgery)> {
    fn d(m: &mut Model) -> &mut gdmi_diagnosis::DiagnosisModel {
        m.diagnosis.as_mut().unwrap()
    }
    vec![
        ("input_scale 0", "`diagnosis.input_scale[3]`: expected a finite number at least the symptom's noise standard deviation", Box::new(|m| d(m).input_scale[3] = 0.0)),
        ("a negated scale", "`diagnosis.input_scale[0]`: expected", Box::new(|m| d(m).input_scale[0] *= -1.0)),
        ("every scale negated", "`diagnosis.input_scale[0]`: expected", Box::new(|m| d(m).input_scale.iter_mut().for_each(|s| *s = -*s))),
        ("a scale below the noise", "`diagnosis.input_scale[5]`: expected", Box::new(|m| d(m).input_scale[5] = 1e-3)),
        ("input_mean 1e308", "`diagnosis.input_mean[2]`: expected the mean of the training symptoms, a finite number of magnitude at most 1e150, found 1e308", Box::new(|m| d(m).input_mean[2] = 1e308)),
        ("input_mean far from healthy", "`diagnosis.input_mean[7]`: expected the mean of the training symptoms, within 1000000 input scales", Box::new(|m| { let s = d(m).input_scale[7]; d(m).input_mean[7] += 2e6 * s; })),
        ("nominal -1e300", "`diagnosis.nominal[1]`: expected the healthy machine's symptom", Box::new(|m| d(m).nominal[1] = -1e300)),
        ("threshold -1", "`diagnosis.threshold`: expected", Box::new(|m| d(m).threshold = -1.0)),
        ("threshold 0", "`diagnosis.threshold`: expected", Box::new(|m| d(m).threshold = 0.0)),
        ("threshold doubled", "`diagnosis.threshold`: expected", Box::new(|m| d(m).threshold *= 2.0)),
        ("noise std 0", "`diagnosis.noise.std[4]`: expected a finite standard deviation above 0", Box::new(|m| d(m).noise.std[4] = 0.0)),
        ("other noise", "trained under the noise", Box::new(|m| d(m).noise.std[4] *= 2.0)),
        ("max_faults 11", "`diagnosis.max_faults`: expected 3", Box::new(|m| d(m).max_faults = 11)),
        ("net inputs", "`diagnosis.net.inputs`: expected 27", Box::new(|m| d(m).net.inputs = 26)),
        ("net outputs", "`diagnosis.net.outputs`: expected", Box::new(|m| d(m).net.outputs += 1)),
        ("a huge hidden layer", "`diagnosis.net.hidden`: expected [6]", Box::new(|m| d(m).net.hidden = vec![1 << 40])),
        ("a huge hidden layer in the settings too", "`diagnosis.params`: expected", Box::new(|m| { d(m).net.hidden = vec![1 << 40]; d(m).settings.hidden = vec![1 << 40]; })),
        ("sigmoid hidden units", "`diagnosis.net.hidden_activation`: expected tanh, found sigmoid", Box::new(|m| d(m).net.hidden_activation = gdmi_core::Activation::Sigmoid)),
        ("a parameter missing", "`diagnosis.params`: expected", Box::new(|m| { d(m).params.pop(); })),
        ("input_mean one short", "`diagnosis.input_mean`: expected 27 numbers", Box::new(|m| { d(m).input_mean.pop(); })),
        ("nominal one long", "`diagnosis.nominal`: expected 27 numbers", Box::new(|m| d(m).nominal.push(1.0))),
        ("a group of one", "`diagnosis.groups[0]`: expected a group of two or more causes", Box::new(|m| d(m).groups = vec![vec![2]])),
        ("a group past the causes", "`diagnosis.groups[0][1]`: expected a cause index below 11", Box::new(|m| d(m).groups = vec![vec![2, 99]])),
        ("overlapping groups", "`diagnosis.groups[1][0]`: expected a cause in no other group", Box::new(|m| d(m).groups = vec![vec![1, 2], vec![2, 3]])),
        ("false_alarm 0.9", "`diagnosis.settings.false_alarm`: expected a probability above 0 and below 0.5", Box::new(|m| d(m).settings.false_alarm = 0.9)),
        ("candidates 0", "`diagnosis.settings.candidates`: expected at least 1", Box::new(|m| d(m).settings.candidates = 0)),
        ("scenarios 0", "`diagnosis.settings.scenarios`: expected at least 1", Box::new(|m| d(m).settings.scenarios = 0)),
        ("most scenarios failed", "`diagnosis.plant_failures`: expected at most half", Box::new(|m| d(m).plant_failures = 30)),
        ("more calls than training makes", "`diagnosis.training_calls`: expected at most", Box::new(|m| d(m).training_calls = 1_000_000)),
        ("another seed in training", "`training.seed`: expected diagnosis.seed", Box::new(|m| m.training.seed += 1)),
        ("parameters outside the diagnoser", "`params`: expected []", Box::new(|m| m.params = vec![0.5])),
    ]
}

#[test]
fn fields_out_of_their_domain_are_refused_by_name_with_a_matching_checksum() {
    let t = trained();
    let mut cases = vec![];
    for (name, says, change) in diagnosis_forgeries() {
        cases.push(refused(
            name,
            Kind::Diagnosis,
            forged(&t.tank, change),
            says,
        ));
    }
    let count = Model::parse(Path::new("m.json"), &t.arm)
        .unwrap()
        .params
        .len();
    let expected = format!("`params`: expected {count} numbers");
    let goal: Vec<(&str, &str, Forgery)> = vec![
        (
            "a parameter missing",
            &expected,
            Box::new(|m| {
                m.params.pop();
            }),
        ),
        ("no parameters", &expected, Box::new(|m| m.params.clear())),
        (
            "more reached than goals",
            "`training.reached`: expected at most training.goals",
            Box::new(|m| m.training.reached = m.training.goals + 1),
        ),
        (
            "another method",
            "`training.method`: expected \"gdmi\"",
            Box::new(|m| m.training.method = "direct".into()),
        ),
        (
            "another learner",
            "does not fit specs/arm2.yaml: the learner",
            Box::new(|m| m.fingerprint.learner.push('!')),
        ),
        (
            "another fingerprint hash",
            "the fingerprint hash",
            Box::new(|m| m.fingerprint.hash = "0000000000000000".into()),
        ),
    ];
    for (name, says, change) in goal {
        cases.push(refused(name, Kind::Goal, forged(&t.arm, change), says));
    }
    // Another spec's model; each kind of model given where the other is read.
    cases.push(refused(
        "the arm's model to diagnose",
        Kind::Diagnosis,
        t.arm.clone(),
        "does not fit",
    ));
    cases.push(refused(
        "a diagnoser to solve another spec",
        Kind::Goal,
        t.tank.clone(),
        "does not fit",
    ));
    cases.push(refused(
        "a diagnoser to solve goals",
        Kind::EvaluateOnTank,
        t.tank.clone(),
        "a diagnosis model; run it with `gdmi diagnose",
    ));
    let goal_model = forged(&t.tank, |m| m.diagnosis = None);
    cases.push(refused(
        "a goal model to diagnose",
        Kind::Diagnosis,
        goal_model,
        "a model for solving goals, not a diagnosis model",
    ));
    check(cases, "domain", 38);
}

/// The file without its checksum entry (the last one).
fn without_checksum(bytes: &[u8]) -> Vec<u8> {
    let at = find(bytes, ",\n  \"checksum\"");
    [&bytes[..at], b"\n}"].concat()
}

#[test]
fn broken_foreign_and_malformed_files_are_refused_and_layout_is_no_change() {
    let t = trained();
    let (arm, tank) = (&t.arm, &t.tank);
    let g = Kind::Goal;
    let dk = Kind::Diagnosis;
    let not_a_model = "not a gdmi model file";
    let reads = "; this gdmi reads `gdmi-model` version 2";
    let half = |b: &Vec<u8>| b[..b.len() / 2].to_vec();
    let first_param = |b: &[u8]| {
        let at = find(b, "\"params\": [\n") + "\"params\": [\n".len();
        let text = String::from_utf8(b[at..].to_vec()).unwrap();
        let end = text.find([',', '\n']).unwrap();
        text[..end].trim().to_string()
    };
    let (ap, tp) = (first_param(arm), first_param(tank));
    let mut cases = vec![
        refused("cut in half", g, half(arm), not_a_model),
        refused("a diagnoser cut in half", dk, half(tank), not_a_model),
        refused(
            "the last byte cut off",
            g,
            arm[..arm.len() - 1].to_vec(),
            not_a_model,
        ),
        refused("one byte left", g, arm[..1].to_vec(), not_a_model),
        refused(
            "the checksum left out",
            g,
            without_checksum(arm),
            "no `checksum` field",
        ),
        refused(
            "a diagnoser's checksum left out",
            dk,
            without_checksum(tank),
            "no `checksum` field",
        ),
        refused("empty", g, vec![], "an empty file, not a gdmi model file"),
        refused(
            "white space only",
            dk,
            b"\n  \t\n".to_vec(),
            "an empty file",
        ),
        refused("not JSON", g, b"hello, model\n".to_vec(), not_a_model),
        refused("a spec given as the model", g, read(ARM), not_a_model),
        refused(
            "a JSON array",
            g,
            b"[1, 2, 3]\n".to_vec(),
            "1:1: not a gdmi model file: expected a JSON object",
        ),
        refused("JSON null", dk, b"null".to_vec(), "expected a JSON object"),
        refused(
            "a JSON string",
            g,
            b"  \"gdmi-model\"".to_vec(),
            "1:3: not a gdmi model file: expected a JSON object",
        ),
        refused(
            "an empty object",
            g,
            b"{}".to_vec(),
            &format!("a JSON file without a `format` field{reads}"),
        ),
        refused(
            "another format",
            g,
            replaced(arm, "\"gdmi-model\"", "\"gdmi-modle\""),
            &format!("a file of format \"gdmi-modle\"{reads}"),
        ),
        refused(
            "a format that is a number",
            dk,
            replaced(tank, "\"gdmi-model\"", "7"),
            "a file of format 7",
        ),
        refused(
            "version 1, as gdmi wrote it",
            g,
            replaced(&without_checksum(arm), "\"version\": 2", "\"version\": 1"),
            "a `gdmi-model` file of version 1, written before model files had a checksum",
        ),
        refused(
            "a diagnoser of version 1",
            dk,
            replaced(&without_checksum(tank), "\"version\": 2", "\"version\": 1"),
            "train the model again",
        ),
        refused(
            "version 3",
            g,
            replaced(arm, "\"version\": 2", "\"version\": 3"),
            &format!("a `gdmi-model` file of version 3{reads}"),
        ),
        refused(
            "version as text",
            g,
            replaced(arm, "\"version\": 2", "\"version\": \"2\""),
            "of version \"2\"",
        ),
        refused(
            "version 2.0",
            dk,
            replaced(tank, "\"version\": 2", "\"version\": 2.0"),
            "of version 2.0",
        ),
        refused(
            "version -2",
            g,
            replaced(arm, "\"version\": 2", "\"version\": -2"),
            "of version -2",
        ),
        refused(
            "no version",
            g,
            replaced(arm, "\"version\": 2,", ""),
            "without a `version` field",
        ),
        refused(
            "1e400 as a parameter",
            g,
            replaced(arm, &ap, "1e400"),
            "number out of range",
        ),
        refused(
            "-1e400 as a diagnoser's parameter",
            dk,
            replaced(tank, &tp, "-1e400"),
            "number out of range",
        ),
        refused(
            "1e400 as the threshold",
            dk,
            replaced(tank, "\"threshold\": ", "\"threshold\": 1e400, \"x\": "),
            "number out of range",
        ),
        refused(
            "a seed of 31 digits",
            g,
            replaced(
                arm,
                "\"seed\": ",
                "\"seed\": 1000000000000000000000000000000, \"x\": ",
            ),
            not_a_model,
        ),
        refused(
            "a negative count",
            g,
            replaced(arm, "\"plant_calls\": ", "\"plant_calls\": -5, \"x\": "),
            "invalid value: integer `-5`",
        ),
        refused(
            "a parameter as text",
            g,
            replaced(arm, &ap, &format!("\"{ap}\"")),
            "invalid type: string",
        ),
        refused(
            "NaN as a parameter",
            g,
            replaced(arm, &ap, "NaN"),
            not_a_model,
        ),
        refused(
            "Infinity as a scale",
            dk,
            replaced(tank, "\"input_scale\": [", "\"input_scale\": [Infinity, "),
            not_a_model,
        ),
        refused(
            "params twice",
            g,
            replaced(arm, "{", "{\n  \"params\": [],"),
            "duplicate field `params`",
        ),
        refused(
            "format twice",
            g,
            replaced(arm, "{", "{\n  \"format\": \"gdmi-model\","),
            "duplicate field `format`",
        ),
        refused(
            "the fingerprint's hash twice",
            g,
            replaced(arm, "\"hash\": ", "\"hash\": \"0\", \"hash\": "),
            "duplicate field `hash`",
        ),
        refused(
            "a diagnoser's threshold twice",
            dk,
            replaced(
                tank,
                "\"threshold\": ",
                "\"threshold\": 1.0, \"threshold\": ",
            ),
            "duplicate field `threshold`",
        ),
        refused(
            "an unknown key",
            g,
            replaced(arm, "{", "{\n  \"comment\": \"edited\","),
            "unknown field `comment`",
        ),
        refused(
            "an unknown key in the net",
            dk,
            replaced(tank, "\"inputs\": ", "\"bias\": 0, \"inputs\": "),
            "unknown field `bias`",
        ),
        refused(
            "an unknown key in the noise",
            dk,
            replaced(tank, "\"std\": ", "\"mean\": [], \"std\": "),
            "unknown field `mean`",
        ),
        refused(
            "an unknown key in the training",
            g,
            replaced(arm, "\"goals\": ", "\"goal_list\": [], \"goals\": "),
            "unknown field `goal_list`",
        ),
        refused(
            "a checksum in capitals",
            g,
            replaced(arm, "\"sha256:", "\"SHA256:"),
            "`checksum`: expected `sha256:` and 64 lowercase hexadecimal digits",
        ),
        refused(
            "a checksum cut short",
            dk,
            replaced(tank, "\"sha256:", "\"sha256:0\", \"x\": \""),
            "not a gdmi model file: unknown field `x`",
        ),
        refused(
            "a checksum of null",
            g,
            replaced(arm, "\"checksum\": \"", "\"checksum\": null, \"y\": \""),
            "unknown field `y`",
        ),
        refused(
            "another model's checksum",
            dk,
            {
                let sum = &arm[find(arm, "\"sha256:")..][..73];
                let own = &tank[find(tank, "\"sha256:")..][..73];
                replaced(
                    tank,
                    std::str::from_utf8(own).unwrap(),
                    std::str::from_utf8(sum).unwrap(),
                )
            },
            "checksum mismatch",
        ),
        refused(
            "a parameter nested 100 000 deep",
            g,
            replaced(
                arm,
                &ap,
                &format!("{}{}", "[".repeat(100_000), "]".repeat(100_000)),
            ),
            "invalid type: sequence, expected f64",
        ),
        refused(
            "an unknown key nested 100 000 deep",
            g,
            replaced(
                arm,
                "{",
                &format!(
                    "{{\"deep\": {}{},",
                    "[".repeat(100_000),
                    "]".repeat(100_000)
                ),
            ),
            "unknown field `deep`",
        ),
        refused(
            "unbalanced nesting",
            g,
            replaced(
                arm,
                "\"params\": [",
                &format!("\"params\": [{}", "[".repeat(300)),
            ),
            not_a_model,
        ),
        refused(
            "a byte that is not UTF-8",
            g,
            {
                let mut b = arm.clone();
                let at = find(&b, "\"arm2\"") + 1;
                b[at] = 0xFF;
                b
            },
            "not a gdmi model file: not UTF-8 text",
        ),
        refused(
            "a NUL byte first",
            dk,
            [b"\0".as_slice(), tank].concat(),
            not_a_model,
        ),
        refused(
            "UTF-16",
            g,
            {
                let mut b = vec![0xFF, 0xFE];
                b.extend(arm.iter().flat_map(|&c| [c, 0]));
                b
            },
            "1:1: not a gdmi model file: not UTF-8 text",
        ),
        refused(
            "two byte order marks",
            g,
            [b"\xEF\xBB\xBF\xEF\xBB\xBF".as_slice(), arm].concat(),
            not_a_model,
        ),
        refused(
            "trailing text",
            g,
            [arm.as_slice(), b"\n-- edited\n"].concat(),
            "trailing characters",
        ),
        refused(
            "the file twice",
            dk,
            [tank.as_slice(), tank].concat(),
            "trailing characters",
        ),
    ];
    // Layout is no change of content.
    let bom = |b: &Vec<u8>| [b"\xEF\xBB\xBF".as_slice(), b].concat();
    cases.push(accepted("a byte order mark", g, bom(arm)));
    cases.push(accepted(
        "a diagnoser with a byte order mark",
        dk,
        bom(tank),
    ));
    let crlf = |b: &Vec<u8>| {
        String::from_utf8(b.clone())
            .unwrap()
            .replace('\n', "\r\n")
            .into_bytes()
    };
    cases.push(accepted("CRLF line ends", g, crlf(arm)));
    let compact =
        |b: &Vec<u8>| serde_json::to_vec(&serde_json::from_slice::<Value>(b).unwrap()).unwrap();
    cases.push(accepted("compact, keys sorted", dk, compact(tank)));
    check(cases, "file", 50);
}
