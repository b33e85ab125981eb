//! End-to-end: amortized training, model files, and starting goals from a model.

mod common;

use common::{gdmi, json, json_ok};
use serde_json::Value;

#[test]
fn a_trained_model_makes_goals_cheaper_and_is_refused_by_another_spec() {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("arm2.model.json");
    let plot = dir.path().join("curve.svg");
    let m = model.to_str().unwrap();
    let out = gdmi(&[
        "train",
        "specs/arm2.yaml",
        "--calls",
        "1500",
        "--out",
        m,
        "--plot",
        plot.to_str().unwrap(),
        "--format",
        "json",
    ]);
    let t = json_ok(&out);
    assert!(t["plant_calls"].as_u64().unwrap() <= 1500);
    assert!(t["goals"].as_u64().unwrap() > 10);
    assert!(t["curve"].as_array().unwrap().len() >= 2);
    let file: Value = serde_json::from_str(&std::fs::read_to_string(&model).unwrap()).unwrap();
    assert_eq!(file["format"], "gdmi-model");
    assert_eq!(file["version"], 2);
    assert!(file["checksum"].as_str().unwrap().starts_with("sha256:"));
    assert_eq!(file["training"]["plant_calls"], t["plant_calls"]);
    assert!(std::fs::read_to_string(&plot)
        .unwrap()
        .contains("<polyline"));

    let eval = |extra: &[&str]| {
        let mut args = vec![
            "evaluate",
            "specs/arm2.yaml",
            "--goals",
            "40",
            "--seed",
            "5",
            "--format",
            "json",
        ];
        args.extend_from_slice(extra);
        json(&gdmi(&args))
    };
    let warm = eval(&["--model", m]);
    let cold = eval(&["--method", "gdmi"]);
    assert_eq!(warm["method"], "gdmi");
    assert_eq!(warm["success_rate"], 1.0);
    assert!(
        warm["plant_calls"]["median"].as_f64().unwrap()
            < cold["plant_calls"]["median"].as_f64().unwrap(),
        "model {} vs fresh {}",
        warm["plant_calls"],
        cold["plant_calls"]
    );

    let solved = json(&gdmi(&[
        "solve",
        "specs/arm2.yaml",
        "--model",
        m,
        "--format",
        "json",
    ]));
    assert!(solved["results"]
        .as_array()
        .unwrap()
        .iter()
        .all(|r| r["reached"] == true));

    // Another arm: refused, saying what differs.
    let out = gdmi(&["evaluate", "specs/arm3.yaml", "--goals", "5", "--model", m]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("does not fit") && err.contains("the plant"),
        "{err}"
    );
}

#[test]
fn a_corrupt_model_is_an_error_not_a_panic() {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("bad.json");
    std::fs::write(&model, "{\"format\": \"gdmi-model\", \"params\": [1, 2").unwrap();
    let out = gdmi(&[
        "solve",
        "specs/arm2.yaml",
        "--model",
        model.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("not a gdmi model file"));
}

#[test]
fn a_dataset_of_simulated_scenarios_is_refused_for_a_spec_without_diagnosis() {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("never.json");
    let dataset = dir.path().join("part.jsonl");
    std::fs::write(&dataset, "").unwrap();
    let out = gdmi(&[
        "train",
        "specs/arm2.yaml",
        "--out",
        model.to_str().unwrap(),
        "--dataset",
        dataset.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("has no `diagnosis:` block"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!model.exists(), "no model was trained");
}
