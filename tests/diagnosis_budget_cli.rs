//! End-to-end: the fault-budget diagnosis spec checks, and a small trained diagnoser
//! evaluated on budgeted scenarios reports its figures (the separate groups-as-groups RMSE
//! included).

mod common;

use common::{gdmi, json_ok, stderr};

const SPEC: &str = "specs/three_tank_diagnosis_budget.yaml";

#[test]
fn the_budget_spec_checks_trains_and_evaluates() {
    let out = gdmi(&["check", SPEC]);
    assert!(out.status.success(), "{}", stderr(&out));
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("m.json");
    let model = model.to_str().unwrap();
    let out = gdmi(&["train", SPEC, "--out", model, "--calls", "150"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let out = gdmi(&[
        "evaluate",
        SPEC,
        "--model",
        model,
        "--scenarios",
        "12",
        "--seed",
        "3",
        "--refine-calls",
        "10",
        "--format",
        "json",
    ]);
    let v = json_ok(&out);
    assert_eq!(v["scenarios"], 12);
    assert_eq!(v["plant_failures"], 0);
    let plain = v["rmse_pct"]["overall"].as_f64().unwrap();
    let grouped = v["rmse_pct_ambiguity_groups_as_groups"]["overall"]
        .as_f64()
        .unwrap();
    // Scoring a group by its observable combination only removes error.
    assert!(grouped <= plain + 1e-9, "{grouped} vs {plain}");
}
