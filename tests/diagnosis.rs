//! End-to-end: `gdmi train`, `gdmi diagnose` and `gdmi evaluate --scenarios` on the
//! built-in three-tank diagnosis spec, with a small training run so that the suite stays
//! fast (the shipped spec trains on 9000 scenarios).

mod common;

use common::diagnosis::{diagnose, train};
use common::{gdmi, json_ok, stderr, text, timeless};
use std::path::{Path, PathBuf};

/// The measured symptoms of the three-tank machine with a leak in tank 2.
const LEAK2: &str = "specs/symptoms/three_tank_leak2.yaml";

/// The small three-tank diagnoser, trained in `dir`: its spec and model.
fn trained(dir: &Path) -> (PathBuf, PathBuf) {
    let spec = common::diagnosis::small_tank_spec(dir);
    let model = dir.join("tank.model.json");
    let v = json_ok(&train(&spec, &model, &["--format", "json"]));
    // 400 scenarios, the healthy machine, three probes for each of the 11 causes.
    assert_eq!(v["plant_calls"], 400 + 1 + 33);
    (spec, model)
}

#[test]
fn a_leaking_tank_is_diagnosed_from_its_symptoms() {
    let dir = tempfile::tempdir().unwrap();
    let (spec, model) = trained(dir.path());
    let out = diagnose(
        &spec,
        &model,
        &[
            "--symptoms",
            LEAK2,
            "--refine-calls",
            "30",
            "--format",
            "json",
        ],
    );
    let v = json_ok(&out);
    assert_eq!(v["detected"], true);
    let candidates = v["candidates"].as_array().unwrap();
    let weights: f64 = candidates
        .iter()
        .map(|c| c["weight"].as_f64().unwrap())
        .sum();
    assert!((weights - 1.0).abs() < 1e-9, "{weights}");
    // The machine has leak2 = 0.2; refined on the plant, the top candidate finds it.
    let top = &candidates[0];
    let causes = top["causes"].as_object().unwrap();
    assert_eq!(causes.keys().collect::<Vec<_>>(), vec!["leak2"], "{v:#}");
    assert!(
        (causes["leak2"].as_f64().unwrap() - 0.2).abs() < 0.02,
        "{v:#}"
    );
    assert!(top["residual"].as_f64().unwrap() < 60.0, "{v:#}");
    assert!(v["health"]["leak2"].as_f64().unwrap() > 0.5);
    let calls = v["plant_calls"].as_u64().unwrap();
    assert!((1..=30).contains(&calls), "{calls}");
    assert!(v["ambiguity_groups"].is_array());
    // The leak explains the symptoms: the top candidate fits.
    assert_eq!(v["fits"], true, "{v:#}");
    assert!(top["residual"].as_f64().unwrap() <= v["fit_threshold"].as_f64().unwrap());

    let said_with = |extra: &[&str]| {
        let out = diagnose(&spec, &model, &[&["--symptoms", LEAK2], extra].concat());
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        text(&out.stdout)
    };
    // By default a diagnosis is refined on the plant.
    let said = said_with(&[]);
    assert!(said.contains("fault detected"), "{said}");
    assert!(!said.contains("plant calls       0\n"), "{said}");
    assert!(
        !said.contains("NO CANDIDATE FITS") && !said.contains("not refined"),
        "{said}"
    );
    // Without refinement: no plant call, still a ranked answer, and it says that
    // whether a candidate fits is unknown.
    let said = said_with(&["--refine-calls", "0"]);
    assert!(
        said.contains("fault detected") && said.contains("plant calls       0\n"),
        "{said}"
    );
    assert!(said.contains("(not refined on the plant"), "{said}");
}

/// Runs `gdmi args`, which must exit 2 with every one of `needles` in its message.
fn refused(args: &[&str], needles: &[&str]) {
    let out = gdmi(args);
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{e}");
    for n in needles {
        assert!(e.contains(n), "expected `{n}` in: {e}");
    }
}

#[test]
fn bad_symptom_files_and_wrong_models_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let (spec, model) = trained(dir.path());
    let (spec, model) = (spec.to_str().unwrap(), model.to_str().unwrap());
    let diagnose = |spec: &str, symptoms: &str, needles: &[&str]| {
        refused(
            &["diagnose", spec, "--model", model, "--symptoms", symptoms],
            needles,
        )
    };
    let bad = dir.path().join("bad.yaml");
    std::fs::write(&bad, "y1_empty: 0.1\ny9_empty: 0.2\n").unwrap();
    diagnose(
        spec,
        bad.to_str().unwrap(),
        &["bad.yaml:2:1", "`y9_empty` is not a symptom"],
    );
    let csv = dir.path().join("bad.csv");
    std::fs::write(&csv, "name,value\ny1_empty,abc\n").unwrap();
    diagnose(spec, csv.to_str().unwrap(), &["bad.csv:2:1"]);
    // The model of another spec, a spec that is not a diagnosis spec.
    diagnose(
        "specs/dc_motor_diagnosis.yaml",
        "specs/symptoms/dc_motor_bearing_and_speed_sensor.csv",
        &["does not fit"],
    );
    refused(
        &["evaluate", "specs/arm2.yaml", "--scenarios", "5"],
        &["not a diagnosis spec"],
    );
    refused(
        &["evaluate", spec, "--model", model, "--goals", "2"],
        &["a diagnosis model"],
    );
}

#[test]
fn scenario_evaluation_reports_the_figures_and_does_not_depend_on_jobs() {
    let dir = tempfile::tempdir().unwrap();
    let (spec, model) = trained(dir.path());
    let run = |jobs: &str, csv: &Path| {
        let rows = csv.with_extension("rows.csv");
        let out = gdmi(&[
            "evaluate",
            spec.to_str().unwrap(),
            "--model",
            model.to_str().unwrap(),
            "--scenarios",
            "60",
            "--seed",
            "3",
            "--jobs",
            jobs,
            "--csv",
            csv.to_str().unwrap(),
            "--scenario-csv",
            rows.to_str().unwrap(),
            "--format",
            "json",
        ]);
        let mut v = timeless(&out);
        v.as_object_mut().unwrap().remove("latency_ms");
        v
    };
    let (a, b) = (dir.path().join("a.csv"), dir.path().join("b.csv"));
    let one = run("1", &a);
    let two = run("2", &b);
    assert_eq!(one, two);
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());
    for k in [
        "detection_rate",
        "false_alarm_rate",
        "top1_single",
        "top1_single_group",
        "top3_double",
    ] {
        let x = one[k].as_f64().unwrap_or_else(|| panic!("{k}: {one:#}"));
        assert!((0.0..=1.0).contains(&x), "{k} = {x}");
    }
    // Even a small diagnoser detects most faults and isolates most single ones.
    assert!(one["detection_rate"].as_f64().unwrap() > 0.9, "{one:#}");
    assert!(one["top1_single_group"].as_f64().unwrap() > 0.6, "{one:#}");
    assert!(
        one["rmse_pct"]["overall"].as_f64().unwrap() < 25.0,
        "{one:#}"
    );
    assert!(one["rmse_pct"]["leak2"].is_number());
    assert_eq!(one["training_calls"], 434);
    // Refined by default (the spec gives no budget): at most 100 calls each.
    assert_eq!(one["refine_calls"], 100);
    let median = one["plant_calls_per_diagnosis"]["median"].as_f64().unwrap();
    assert!(median > 0.0 && median <= 100.0, "{median}");
    let csv = std::fs::read_to_string(&a).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(header.starts_with("true\\top,nominal,leak1,"), "{header}");
    assert_eq!(csv.lines().count(), 1 + 1 + 11);

    // One row per scenario, the same whatever --jobs (the wall time aside); their errors
    // make up the reported RMSE, their fault sets the counts by number of faults.
    let rows = |p: &Path| -> Vec<Vec<String>> {
        let text = std::fs::read_to_string(p.with_extension("rows.csv")).unwrap();
        text.lines()
            .map(|l| l.split(',').map(str::to_string).collect())
            .collect()
    };
    let (ra, rb) = (rows(&a), rows(&b));
    let col = |name: &str| ra[0].iter().position(|h| h == name).unwrap();
    let (latency, error, faults) = (col("latency_ms"), col("error_pct"), col("faults"));
    assert_eq!(ra.len(), 1 + 60);
    assert_eq!(ra[0].len(), 10 + 2 * 11);
    assert!(ra.iter().all(|r| r.len() == ra[0].len()));
    assert_eq!(&ra[0][10..12], ["leak1", "leak1_top"]);
    let strip = |r: &[Vec<String>]| -> Vec<Vec<String>> {
        r.iter()
            .map(|row| {
                let mut row = row.clone();
                row.remove(latency);
                row
            })
            .collect()
    };
    assert_eq!(strip(&ra), strip(&rb));
    let sq: f64 = ra[1..]
        .iter()
        .map(|r| r[error].parse::<f64>().unwrap().powi(2))
        .sum();
    let overall = one["rmse_pct"]["overall"].as_f64().unwrap();
    assert!(
        ((sq / 60.0).sqrt() - overall).abs() < 1e-9,
        "{sq} {overall}"
    );
    let mut by_count = [0u64; 4];
    for r in &ra[1..] {
        let n = if r[faults].is_empty() {
            0
        } else {
            r[faults].split('+').count()
        };
        by_count[n] += 1;
    }
    let want: Vec<u64> = one["by_fault_count"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .collect();
    assert_eq!(by_count.to_vec(), want);
}

/// A cold motor (winding resistance 1.35 Ω against 1.52 Ω) is a machine no declared
/// fault makes: the resistance fault only rises. Its diagnosis says that nothing fits,
/// first, instead of offering the best misfit as the answer.
#[test]
fn a_cold_motor_that_no_declared_fault_explains_is_said_not_to_fit() {
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let shipped = std::fs::read_to_string(root.join("specs/dc_motor_diagnosis.yaml")).unwrap();
    let small = common::diagnosis::with_settings(&shipped, common::diagnosis::SMALL);
    let spec = dir.path().join("motor.yaml");
    std::fs::write(&spec, &small).unwrap();
    // The symptoms of the healthy but cold motor, from the same simulator.
    let cold = small.replacen(
        "  kind: dc-motor\n",
        "  kind: dc-motor\n  set: {R: 1.35}\n",
        1,
    );
    let cold = gdmi_spec::load_str(&dir.path().join("cold.yaml"), &cold).unwrap();
    let mut plant = cold.problem.plant.build().unwrap();
    let mut y = vec![0.0; plant.outcome_dim()];
    plant
        .execute(&vec![0.0; plant.action_dim()], &mut y)
        .unwrap();
    let names: Vec<String> = cold
        .problem
        .goal
        .iter()
        .map(|g| g.component.name.clone())
        .collect();
    let symptoms: serde_json::Map<String, serde_json::Value> = names
        .iter()
        .zip(&y)
        .map(|(n, v)| (n.clone(), serde_json::json!(v)))
        .collect();
    let file = dir.path().join("cold.json");
    std::fs::write(&file, serde_json::to_string(&symptoms).unwrap()).unwrap();
    let model = dir.path().join("motor.model.json");
    let out = train(&spec, &model, &[]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let diagnose_as = |format: &str| {
        let symptoms = file.to_str().unwrap();
        diagnose(&spec, &model, &["--symptoms", symptoms, "--format", format])
    };
    let v = json_ok(&diagnose_as("json"));
    assert_eq!(v["detected"], true, "{v:#}");
    assert_eq!(v["fits"], false, "{v:#}");
    let best = v["candidates"][0]["residual"].as_f64().unwrap();
    assert!(best > v["fit_threshold"].as_f64().unwrap(), "{v:#}");
    let out = diagnose_as("text");
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let said = text(&out.stdout);
    let second = said.lines().nth(1).unwrap_or_default();
    assert!(
        second.starts_with("NO CANDIDATE FITS: the best has χ² "),
        "{said}"
    );
}
