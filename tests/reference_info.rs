//! What gdmi says about the Reference FMUs without simulating them: `gdmi fmu info`
//! reports what `fmpy info` does, and the two FMUs gdmi cannot run (Clocks, Roberts'
//! default experiment) are refused with the reason, by `gdmi fmu simulate` and by
//! `gdmi check` on their specs (`tests/reference/`).
//!
//! FMPy must be installed, as for `tests/fmpy.rs`: `GDMI_FMPY_PYTHON` names its Python,
//! else `.venv-fmpy/bin/python`. Without it this test fails: it is never skipped.
//! FMPy is never run on Clocks or Roberts (it hangs on Roberts' default experiment);
//! it only reads their model descriptions.

mod common;

use common::reference::{gdmi, spec, SIMULATED};
use common::{fmpy_python, reference, text};
use serde_json::Value;
use std::process::Command;

/// FMPy's `fmu_info` of each FMU, as a JSON object by path.
const FMPY_INFO: &str = r#"
import sys, json
from fmpy.util import fmu_info
print(json.dumps({f: fmu_info(f) for f in sys.argv[1:]}))
"#;

/// The `Model Info` block's `  Key   value` lines.
fn model_info(text: &str) -> Vec<(String, String)> {
    text.split("Model Info")
        .nth(1)
        .unwrap_or_else(|| panic!("no Model Info in\n{text}"))
        .lines()
        .skip_while(|l| l.trim().is_empty())
        .take_while(|l| l.starts_with("  "))
        .map(|l| {
            let l = l.trim_start();
            let (k, v) = l.split_at(l.find("  ").unwrap_or(l.len()));
            (k.to_string(), v.trim().to_string())
        })
        .collect()
}

const INFO_FIELDS: [&str; 7] = [
    "FMI Version",
    "FMI Type",
    "Model Name",
    "Continuous States",
    "Event Indicators",
    "Variables",
    "Generation Tool",
];

/// Asserts `gdmi fmu info` and `fmpy info` agree on [`INFO_FIELDS`] for each FMU.
fn info_agrees(fmus: &[&str]) {
    let paths: Vec<String> = fmus
        .iter()
        .map(|f| reference(f).display().to_string())
        .collect();
    let out = Command::new(fmpy_python())
        .args(["-c", FMPY_INFO])
        .args(&paths)
        .output()
        .expect("python runs");
    assert!(out.status.success(), "FMPy: {}", text(&out.stderr));
    let theirs: Value = serde_json::from_slice(&out.stdout).unwrap();
    let mut wrong = vec![];
    for (f, p) in fmus.iter().zip(&paths) {
        let run = gdmi(&["fmu", "info", p]);
        assert_eq!(
            run.status.code(),
            Some(0),
            "gdmi fmu info {f}: {}",
            text(&run.stderr)
        );
        let ours = model_info(&text(&run.stdout));
        let fmpy = model_info(theirs[p].as_str().unwrap());
        for field in INFO_FIELDS {
            let get = |info: &[(String, String)]| {
                info.iter()
                    .find(|(k, _)| k == field)
                    .map(|(_, v)| v.clone())
                    .unwrap_or_else(|| panic!("{f}: no `{field}` in {info:?}"))
            };
            let (a, b) = (get(&ours), get(&fmpy));
            if a != b {
                wrong.push(format!("{f} {field}: gdmi `{a}`, fmpy `{b}`"));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "gdmi fmu info and fmpy info disagree:\n{}",
        wrong.join("\n")
    );
}

#[test]
fn fmu_info_agrees_with_fmpy_info() {
    let mut all = SIMULATED.to_vec();
    all.push("fmi3/Roberts.fmu");
    info_agrees(&all);
}

#[test]
fn fmu_info_reads_the_scheduled_execution_fmu_clocks_as_fmpy_info_does() {
    info_agrees(&["fmi3/Clocks.fmu"]);
}

#[test]
fn clocks_and_roberts_are_refused_with_the_reason() {
    let clocks = reference("fmi3/Clocks.fmu");
    let roberts = reference("fmi3/Roberts.fmu");
    let run = gdmi(&["fmu", "simulate", clocks.to_str().unwrap()]);
    let err = text(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "Clocks: {err}");
    assert!(
        err.contains("scheduled execution") && err.contains("co-simulation"),
        "Clocks: {err}"
    );
    let run = gdmi(&["fmu", "simulate", roberts.to_str().unwrap()]);
    let err = text(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "Roberts: {err}");
    assert!(
        err.contains("would not end") && err.contains("shorter stop time"),
        "Roberts: {err}"
    );
    // A stop time it can reach runs.
    let run = gdmi(&[
        "fmu",
        "simulate",
        roberts.to_str().unwrap(),
        "--stop-time",
        "1",
        "--output-interval",
        "0.1",
    ]);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    let csv = text(&run.stdout);
    assert_eq!(csv.lines().next(), Some("\"time\",\"y1\",\"y2\",\"y3\""));
    // From 1e-5 s: 1e-5, 0.10001, ..., 0.90001, then a last, shorter step to 1.
    assert_eq!(csv.lines().count(), 1 + 11, "{csv}");
    assert!(csv.lines().last().unwrap().starts_with("1.0,"), "{csv}");

    // The same through specs: tests/reference/clocks.yaml and roberts.yaml, and Roberts
    // with a stop time still too long (written to a scratch folder, with the FMU's
    // absolute path).
    for (name, field, why) in [
        ("clocks.yaml", "plant.path", "scheduled execution"),
        ("roberts.yaml", "plant.path", "would not end"),
    ] {
        let run = gdmi(&["check", spec(name).to_str().unwrap()]);
        let err = text(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(field) && err.contains(why), "{name}: {err}");
    }
    let dir = tempfile::tempdir().unwrap();
    let long = dir.path().join("roberts_long.yaml");
    let body = std::fs::read_to_string(spec("roberts.yaml"))
        .unwrap()
        .replace(
            "path: ../../../shared/fmus/reference/fmi3/Roberts.fmu",
            &format!("path: '{}'\n  stop_time: 1e7", roberts.display()),
        );
    assert!(body.contains("stop_time: 1e7"));
    std::fs::write(&long, body).unwrap();
    let run = gdmi(&["check", long.to_str().unwrap()]);
    let err = text(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "stop_time 1e7: {err}");
    assert!(
        err.contains("plant.stop_time") && err.contains("would not end"),
        "stop_time 1e7: {err}"
    );
}
