//! End-to-end: the diagnosis specs (built-in three-tank and DC-motor plants, and the
//! project's FMUs declared with the same faults and symptoms) check, and goal-directed
//! evaluation — diagnosis as inversion: the sampled goals are the symptoms of sampled
//! faults — gives the same results on the built-in plant and on the FMU.

mod common;

use common::{gdmi_with_fmus as gdmi, text, timeless};
use serde_json::Value;

const SPECS: [(&str, &str); 2] = [
    (
        "specs/three_tank_diagnosis.yaml",
        "specs/three_tank_diagnosis_fmu.yaml",
    ),
    (
        "specs/dc_motor_diagnosis.yaml",
        "specs/dc_motor_diagnosis_fmu.yaml",
    ),
];

fn evaluate(spec: &str, jobs: &str) -> Value {
    let out = gdmi(&[
        "evaluate",
        spec,
        "--goals",
        "3",
        "--max-calls",
        "40",
        "--jobs",
        jobs,
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(0), "{spec}: {}", text(&out.stderr));
    timeless(&out)
}

#[test]
fn the_diagnosis_specs_check() {
    for (builtin, fmu) in SPECS {
        let out = gdmi(&["check", builtin]);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        assert!(
            text(&out.stdout).contains("faults,"),
            "{}",
            text(&out.stdout)
        );
        let out = gdmi(&["check", fmu]);
        assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
        assert!(text(&out.stdout).contains("FMU "), "{}", text(&out.stdout));
    }
}

#[test]
fn diagnosis_as_inversion_runs_the_same_on_the_built_in_plant_and_the_fmu() {
    for (builtin, fmu) in SPECS {
        let b = evaluate(builtin, "1");
        assert_eq!(b["plant_failures"], 0, "{b}");
        assert!(b["success_rate"].as_f64().unwrap() > 0.0, "{b}");
        assert_eq!(
            b,
            evaluate(builtin, "2"),
            "{builtin}: --jobs changed the results"
        );
        assert_eq!(b, evaluate(fmu, "2"), "{builtin} and {fmu} differ");
    }
}
