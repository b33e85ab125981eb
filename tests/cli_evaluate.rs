//! End-to-end: `gdmi evaluate` and `gdmi compare` on the shipped arm specs — results
//! independent of the number of jobs, the figures an evaluation reports, and every
//! method running with the state presented to the learner.

mod common;

use common::{evaluate_on_jobs, gdmi, json, json_ok, spec};

#[test]
fn evaluate_does_not_depend_on_the_number_of_jobs() {
    let run = |jobs: &str| {
        evaluate_on_jobs(
            gdmi,
            &[&spec("arm3.yaml"), "--goals", "24", "--seed", "7"],
            jobs,
        )
    };
    let one = run("1");
    assert_eq!(one, run("2"));
    assert_eq!(one["goals"], 24);
    assert_eq!(one["seed"], 7);
    let other_seed = json(&gdmi(&[
        "evaluate",
        &spec("arm3.yaml"),
        "--goals",
        "24",
        "--seed",
        "8",
        "--format",
        "json",
    ]));
    assert_ne!(one["plant_calls"], other_seed["plant_calls"]);
}

#[test]
fn evaluate_arm3_reaches_most_goals() {
    let out = gdmi(&[
        "evaluate",
        &spec("arm3.yaml"),
        "--goals",
        "100",
        "--format",
        "json",
    ]);
    let v = json(&out);
    for key in [
        "method",
        "goals",
        "seed",
        "success_rate",
        "plant_calls",
        "error",
        "extras",
        "wall_seconds",
    ] {
        assert!(v.get(key).is_some(), "missing {key}");
    }
    for key in ["median", "p90", "max", "mean"] {
        assert!(v["plant_calls"][key].is_number(), "plant_calls.{key}");
    }
    // Measured 0.89–0.91 over seeds; the literal loop is far from "almost always".
    let rate = v["success_rate"].as_f64().unwrap();
    assert!((0.75..=1.0).contains(&rate), "success rate {rate}");
    let median = v["plant_calls"]["median"].as_f64().unwrap();
    assert!(median > 1.0 && median < 2000.0, "median calls {median}");
    // The spec's method is gdmi: its own counters, and none of the seed loop's.
    assert!(v["extras"]["secant_steps"]["mean"].as_f64().unwrap() > 0.0);
    assert!(v["extras"]["restarts"]["mean"].is_number());
    assert!(v["extras"].get("perturbations").is_none());
    let within: Vec<f64> = ["1", "3", "10", "25", "50"]
        .iter()
        .map(|k| v["reached_within"][k].as_f64().unwrap())
        .collect();
    assert!(within.windows(2).all(|w| w[0] <= w[1]), "{within:?}");
    assert!(within[4] <= rate);
    let (front, behind) = (&v["sides"]["front"], &v["sides"]["behind"]);
    assert_eq!(
        front["goals"].as_u64().unwrap() + behind["goals"].as_u64().unwrap(),
        100
    );
    assert!(front["goals"].as_u64().unwrap() > 30 && behind["goals"].as_u64().unwrap() > 30);
}
#[test]
fn every_method_runs_with_the_state_presented_to_the_learner() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string("specs/arm2.yaml").unwrap().replace(
        "learner:\n  hidden: [30]",
        "learner:\n  hidden: [30]\n  state_input: true",
    );
    assert!(text.contains("state_input: true"));
    let spec = dir.path().join("arm2-state.yaml");
    std::fs::write(&spec, text).unwrap();
    let out = gdmi(&[
        "compare",
        spec.to_str().unwrap(),
        "--goals",
        "4",
        "--training-calls",
        "300",
        "--methods",
        "gdmi-paper,direct,indirect,dls,gdmi,gdmi-amortized",
        "--max-calls",
        "300",
        "--format",
        "json",
    ]);
    let v = json_ok(&out);
    let methods = v["methods"].as_array().unwrap();
    assert_eq!(methods.len(), 6);
    for m in methods {
        if ["dls", "gdmi"].contains(&m["method"].as_str().unwrap()) {
            assert_eq!(m["success_rate"], 1.0, "{m}");
        }
    }
}

/// `evaluate --csv` writes one row per goal, as `compare --csv` does, and the rows say
/// what the JSON says of each goal.
#[test]
fn evaluate_writes_one_csv_row_per_goal() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("goals.csv");
    let v = json_ok(&gdmi(&[
        "evaluate",
        &spec("arm2.yaml"),
        "--goals",
        "5",
        "--seed",
        "3",
        "--csv",
        csv.to_str().unwrap(),
        "--format",
        "json",
    ]));
    let text = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines[0], "method,goal,x,y,reached,plant_calls,error");
    assert_eq!(lines.len(), 6, "{text}");
    let results = v["results"].as_array().unwrap();
    for (line, r) in lines[1..].iter().zip(results) {
        let cells: Vec<&str> = line.split(',').collect();
        assert_eq!(cells[0], v["method"].as_str().unwrap());
        assert_eq!(cells[5], r["plant_calls"].to_string(), "{line} vs {r}");
    }
}

/// The text reports say what `error` is: its unit, and that a goal is reached when every
/// coordinate is within its own tolerance, so that a reached goal's error may be up to
/// the tolerances' Euclidean norm (here 0.03 and 0.04: 0.05), above either tolerance;
/// and what an arm's `front` and `behind` are.
#[test]
fn text_reports_say_what_error_is_and_how_it_relates_to_the_tolerances() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(spec("arm2.yaml")).unwrap();
    let edited = text
        .replacen(
            "range: [-1.7, 1.7], tolerance: 0.017}",
            "range: [-1.7, 1.7], tolerance: 0.03}",
            1,
        )
        .replacen(
            "range: [-1.7, 1.7], tolerance: 0.017}",
            "range: [-1.7, 1.7], tolerance: 0.04}",
            1,
        );
    assert_ne!(edited, text);
    let path = dir.path().join("arm2.yaml");
    std::fs::write(&path, edited).unwrap();
    let path = path.to_str().unwrap();
    let note = "(reached: every coordinate within its tolerance, x ±0.03 m, y ±0.04 m; \
                so a reached goal's error can be up to 0.0500 m)";
    let evaluate = ["evaluate", path, "--goals", "60", "--method", "gdmi"];
    let out = gdmi(&evaluate);
    let report = common::text(&out.stdout);
    assert!(report.contains(note), "{report}");
    assert!(
        report.contains("(error: the Euclidean distance from goal to outcome, in m)"),
        "{report}"
    );
    let line = report
        .lines()
        .find(|l| l.starts_with("error "))
        .expect("an error line");
    assert!(line.contains(" m, p90 ") && line.ends_with(" m"), "{line}");
    assert!(
        report.contains("(front: goals with x ≥ 0, at or right of the base; behind: x < 0"),
        "{report}"
    );
    // What the note says holds: every reached goal's error is within the norm, and
    // some are above the smaller tolerance.
    let mut args = evaluate.to_vec();
    args.extend(["--format", "json"]);
    let v = json_ok(&gdmi(&args));
    let errors: Vec<f64> = v["results"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["reached"] == true)
        .map(|r| r["error"].as_f64().unwrap())
        .collect();
    assert!(errors.len() > 30, "{} reached", errors.len());
    assert!(errors.iter().all(|&e| e <= 0.05 + 1e-12), "{errors:?}");
    assert!(errors.iter().any(|&e| e > 0.03), "{errors:?}");
    for command in [
        vec!["compare", path, "--goals", "5", "--methods", "gdmi,dls"],
        vec!["solve", path],
    ] {
        let report = common::text(&gdmi(&command).stdout);
        assert!(report.contains(note), "{command:?}:\n{report}");
        assert!(
            report.contains("error p50 (m)")
                || report.lines().any(|l| l.starts_with("  error ")
                    && l.split(',').next().is_some_and(|e| e.ends_with(" m"))),
            "{command:?}: no unit on the errors:\n{report}"
        );
    }
}
