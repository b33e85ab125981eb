//! End-to-end: a cause whose healthy value is not 0 (`healthy:`), a pump efficiency of 1
//! that a fault lowers, on a linear machine: healthy is where the spec says, faults are
//! found below it, and the machine at its healthy value raises no alarm.

mod common;

use common::diagnosis::{diagnose, train};
use common::{gdmi, json_ok, stderr};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// Symptoms y = M x + b of the causes (efficiency, leak, bias).
const M: [[f64; 3]; 4] = [
    [2.0, -1.0, 0.0],
    [1.0, 0.5, 1.0],
    [0.5, 2.0, -0.5],
    [-1.0, 0.0, 1.5],
];
const B: [f64; 4] = [0.5, -0.2, 0.1, 0.3];

fn spec(dir: &Path, healthy: &str) -> PathBuf {
    let rows: Vec<String> = M.iter().map(|r| format!("    - {r:?}\n")).collect();
    let text = format!(
        "plant:\n  kind: linear\n  matrix:\n{}  offset: {B:?}\n\
         actions:\n  - {{name: efficiency, range: [0.5, 1]{healthy}}}\n  - {{name: leak, range: [0, 0.5]}}\n  - {{name: bias, range: [-1, 1]}}\n\
         goal:\n{}\
         diagnosis: {{scenarios: 600, epochs: 30, hidden: [24], refine_calls: 40}}\n",
        rows.concat(),
        (1..=4)
            .map(|k| format!("  - {{name: y{k}, range: [-6, 6], tolerance: 0.01, noise: 0.01}}\n"))
            .collect::<String>(),
    );
    let path = dir.join(format!("eff{}.yaml", healthy.len()));
    std::fs::write(&path, text).unwrap();
    path
}

/// The symptoms of the machine with causes `x`, as a symptom file.
fn symptoms(dir: &Path, name: &str, x: [f64; 3]) -> PathBuf {
    let mut t = String::new();
    for (k, row) in M.iter().enumerate() {
        let y: f64 = B[k] + row.iter().zip(&x).map(|(a, b)| a * b).sum::<f64>();
        t += &format!("y{}: {y}\n", k + 1);
    }
    let path = dir.join(name);
    std::fs::write(&path, t).unwrap();
    path
}

fn diagnosis_of(spec: &Path, symptoms: &Path) -> Value {
    let out = gdmi(&[
        "diagnose",
        spec.to_str().unwrap(),
        "--symptoms",
        symptoms.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    json_ok(&out)
}

#[test]
fn a_cause_that_is_healthy_at_the_top_of_its_range_is_diagnosed_below_it() {
    let dir = tempfile::tempdir().unwrap();
    let declared = spec(dir.path(), ", healthy: 1");
    let sound = symptoms(dir.path(), "sound.yaml", [1.0, 0.0, 0.0]);
    let worn = symptoms(dir.path(), "worn.yaml", [0.8, 0.0, 0.0]);

    // The machine at its healthy values raises no alarm.
    let v = diagnosis_of(&declared, &sound);
    assert_eq!(v["detected"], false, "{v:#}");
    // An efficiency of 0.8 is a fault of the efficiency alone, of its size.
    let v = diagnosis_of(&declared, &worn);
    assert_eq!(v["detected"], true, "{v:#}");
    let top = v["candidates"][0]["causes"].as_object().unwrap();
    assert_eq!(top.keys().collect::<Vec<_>>(), vec!["efficiency"], "{v:#}");
    assert!(
        (top["efficiency"].as_f64().unwrap() - 0.8).abs() < 0.01,
        "{v:#}"
    );
    assert_eq!(v["fits"], true, "{v:#}");

    // Without `healthy:`, healthy is the range's end nearest 0 (0.5): the sound machine
    // is then a large efficiency "fault" — what a declared healthy value prevents.
    let undeclared = spec(dir.path(), "");
    let v = diagnosis_of(&undeclared, &sound);
    assert_eq!(v["detected"], true, "{v:#}");
    let top = v["candidates"][0]["causes"].as_object().unwrap();
    assert!(top.contains_key("efficiency"), "{v:#}");
}

#[test]
fn a_healthy_value_outside_the_range_or_outside_a_diagnosis_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let check = |path: &Path, needles: &[&str]| {
        let out = gdmi(&["check", path.to_str().unwrap()]);
        let e = stderr(&out);
        assert_eq!(out.status.code(), Some(2), "{e}");
        for n in needles {
            assert!(e.contains(n), "`{n}` not in: {e}");
        }
    };
    let outside = spec(dir.path(), ", healthy: 1.5");
    check(
        &outside,
        &[
            "actions[0].healthy",
            "within the cause's range [0.5, 1], found 1.5",
        ],
    );
    // Not a diagnosis spec: nothing would read it.
    let text = std::fs::read_to_string(spec(dir.path(), ", healthy: 1")).unwrap();
    let at = text.find("diagnosis:").unwrap();
    let plain = dir.path().join("plain.yaml");
    std::fs::write(&plain, &text[..at]).unwrap();
    check(
        &plain,
        &["actions[0].healthy", "read by diagnosis specs only"],
    );
    // A built-in machine's faults are magnitudes, healthy at 0.
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let tank = std::fs::read_to_string(root.join("specs/three_tank_diagnosis.yaml")).unwrap();
    let tank = tank.replacen(
        "{name: leak1, range: [0, 0.5]}",
        "{name: leak1, range: [0, 0.5], healthy: 0.1}",
        1,
    );
    let path = dir.path().join("tank.yaml");
    std::fs::write(&path, tank).unwrap();
    check(&path, &["actions[0].healthy", "0 is healthy"]);
}

#[test]
fn a_diagnoser_is_refused_on_a_spec_that_moved_a_healthy_value() {
    let dir = tempfile::tempdir().unwrap();
    let declared = spec(dir.path(), ", healthy: 1");
    let model = dir.path().join("eff.model.json");
    let out = train(&declared, &model, &[]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let moved = spec(dir.path(), ", healthy: 0.9");
    let sound = symptoms(dir.path(), "sound.yaml", [1.0, 0.0, 0.0]);
    let out = diagnose(&moved, &model, &["--symptoms", sound.to_str().unwrap()]);
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{e}");
    assert!(e.contains("healthy 1") && e.contains("healthy 0.9"), "{e}");
    // Declaring the value the default rule gives (0.5, the end nearest 0) is no change:
    // a model trained without the declaration is taken.
    let plain = spec(dir.path(), "");
    let model = dir.path().join("plain.model.json");
    let out = train(&plain, &model, &[]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let same = spec(dir.path(), ", healthy: 0.5");
    let out = diagnose(&same, &model, &["--symptoms", sound.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}
