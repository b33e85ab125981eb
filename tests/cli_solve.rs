//! End-to-end: `gdmi solve` on the shipped arm and linear specs — goals reached with the
//! closed-form elbow, an unreachable goal exiting 1, the trace and plot matching the
//! arm call by call, and each method's own counters and settings.

mod common;

use common::{gdmi, json, spec, stderr};
use serde_json::Value;
use std::path::Path;

/// End-effector position of a planar arm at base (0, 0).
fn forward(links: &[f64], q: &[f64]) -> (f64, f64) {
    let (mut x, mut y, mut phi) = (0.0, 0.0, 0.0);
    for (l, a) in links.iter().zip(q) {
        phi += a;
        x += l * phi.cos();
        y += l * phi.sin();
    }
    (x, y)
}

/// `gdmi solve` on arm3 for the goals (1.0, -1.2) and (-0.5, 0.4), with `extra`
/// arguments and its trace written to `trace`: the results and the trace's text.
fn solve_two_goals(extra: &[&str], trace: &Path) -> (Vec<Value>, String) {
    let arm3 = spec("arm3.yaml");
    let mut args = vec!["solve", &arm3, "--goal", "1.0,-1.2", "--goal", "-0.5,0.4"];
    args.extend_from_slice(extra);
    args.extend(["--trace", trace.to_str().unwrap(), "--format", "json"]);
    let v = json(&gdmi(&args));
    let results = v["results"].as_array().unwrap().clone();
    (results, std::fs::read_to_string(trace).unwrap())
}

#[test]
fn solve_arm2_reaches_its_goals_with_a_closed_form_elbow() {
    let out = gdmi(&[
        "solve",
        &spec("arm2.yaml"),
        "--method",
        "gdmi-paper",
        "--format",
        "json",
    ]);
    let v = json(&out);
    assert_eq!(out.status.code(), Some(0), "{v}");
    assert_eq!(v["method"], "gdmi-paper");
    assert_eq!(v["seed"], 1);
    let results = v["results"].as_array().unwrap();
    assert_eq!(results.len(), 2);
    for r in results {
        for key in [
            "goal",
            "reached",
            "plant_calls",
            "error",
            "action",
            "outcome",
            "extras",
        ] {
            assert!(r.get(key).is_some(), "missing {key} in {r}");
        }
        // The seed loop's own counters, under their own names.
        for key in ["perturbations", "jolts"] {
            assert!(r["extras"][key].is_u64(), "missing extras.{key} in {r}");
        }
        assert_eq!(r["reached"], true);
        let (gx, gy) = (
            r["goal"]["x"].as_f64().unwrap(),
            r["goal"]["y"].as_f64().unwrap(),
        );
        let q = [
            r["action"]["q1"].as_f64().unwrap(),
            r["action"]["q2"].as_f64().unwrap(),
        ];
        // The reported outcome is what the arm does with the reported action...
        let (x, y) = forward(&[1.0, 0.7], &q);
        assert!((x - r["outcome"]["x"].as_f64().unwrap()).abs() < 1e-9);
        assert!((y - r["outcome"]["y"].as_f64().unwrap()).abs() < 1e-9);
        assert!((x - gx).abs() <= 0.017 && (y - gy).abs() <= 0.017);
        // ...and its elbow is one of the two closed-form solutions.
        let c2 = (gx * gx + gy * gy - 1.0 - 0.49) / (2.0 * 0.7);
        let elbow = c2.acos();
        let off = (q[1].abs() - elbow).abs();
        assert!(off < 0.08, "elbow {} vs closed form ±{elbow}", q[1]);
    }
}

#[test]
fn an_unreachable_goal_is_reported_not_reached_with_exit_1() {
    let out = gdmi(&[
        "solve",
        &spec("arm3.yaml"),
        "--goal",
        "5,5",
        "--max-calls",
        "40",
        "--format",
        "json",
    ]);
    assert_eq!(out.status.code(), Some(1));
    let v = json(&out);
    let r = &v["results"][0];
    assert_eq!(r["reached"], false);
    assert_eq!(r["plant_calls"], 40);
    assert!(r["error"].as_f64().unwrap() > 3.0);
}

#[test]
fn the_trace_has_one_row_per_plant_call_and_matches_the_arm() {
    let dir = tempfile::tempdir().unwrap();
    let plot = dir.path().join("arm.svg");
    let (results, text) = solve_two_goals(
        &["--seed", "4", "--plot", plot.to_str().unwrap()],
        &dir.path().join("trace.csv"),
    );
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "call,kind,error,goal.x,goal.y,action.q1,action.q2,action.q3,outcome.x,outcome.y,failure,log"
    );
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let calls: u64 = results
        .iter()
        .map(|r| r["plant_calls"].as_u64().unwrap())
        .sum();
    assert_eq!(rows.len() as u64, calls);
    // Each kind of call a method counts is one of its own counters (arm3 runs gdmi: its
    // secant steps and restarts; the seed loop's perturbations and jolts are 0 here).
    for (kind, counter) in [
        ("perturbed", "perturbations"),
        ("jolt", "jolts"),
        ("step", "secant_steps"),
        ("restart", "restarts"),
    ] {
        let rows_of_kind = rows.iter().filter(|r| r[1] == kind).count() as u64;
        let counted: u64 = results
            .iter()
            .map(|r| r["extras"].get(counter).map_or(0, |v| v.as_u64().unwrap()))
            .sum();
        assert_eq!(
            rows_of_kind, counted,
            "{kind} calls against extras.{counter}"
        );
    }
    let mut expected_call = 0;
    for row in &rows {
        // The numbers, then `failure` and `log`: empty, the arm neither fails nor prints.
        assert_eq!(row[row.len() - 2..], ["", ""]);
        let n: Vec<f64> = row[3..row.len() - 2]
            .iter()
            .map(|c| c.parse().unwrap())
            .collect();
        let call: u64 = row[0].parse().unwrap();
        expected_call = if call == 1 { 1 } else { expected_call + 1 };
        assert_eq!(call, expected_call, "calls count up within a goal");
        assert!(["proposed", "perturbed", "jolt", "probe", "step", "restart"].contains(&row[1]));
        assert!(
            n[2..5].iter().all(|q| q.abs() <= std::f64::consts::PI),
            "action in range"
        );
        let (x, y) = forward(&[1.0, 0.8, 0.6], &n[2..5]);
        assert!((x - n[5]).abs() < 1e-9 && (y - n[6]).abs() < 1e-9);
        let err: f64 = row[2].parse().unwrap();
        assert!((err - ((x - n[0]).powi(2) + (y - n[1]).powi(2)).sqrt()).abs() < 1e-9);
    }
    let svg = std::fs::read_to_string(&plot).unwrap();
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    // One faint polyline per tried configuration, and a panel title and a legend of
    // its lines per goal.
    assert_eq!(
        svg.matches(r#"stroke-opacity="0.15""#).count() as u64,
        calls
    );
    assert_eq!(svg.matches("<text").count(), 4);
    assert_eq!(svg.matches("grey: every arm tried").count(), 2);
}
#[test]
fn a_linear_plant_is_checked_and_its_goals_are_solved() {
    let out = gdmi(&["check", &spec("linear.yaml")]);
    let stdout = common::text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{}", common::stderr(&out));
    assert!(
        stdout.contains(
            "ok — linear plant y = Mx + b, M 2×3 (3 actions, 2 goal components, 3 goals)"
        ),
        "{stdout}"
    );

    let out = gdmi(&["solve", &spec("linear.yaml"), "--format", "json"]);
    let v = json(&out);
    assert_eq!(out.status.code(), Some(0), "{v}");
    let results = v["results"].as_array().unwrap();
    assert_eq!(results.len(), 3);
    let (m, b) = ([[1.0, 0.5, -0.3], [0.2, -1.0, 0.8]], [0.1, -0.2]);
    for r in results {
        assert_eq!(r["reached"], true, "{r}");
        let calls = r["plant_calls"].as_u64().unwrap();
        assert!((1..=500).contains(&calls), "{calls} plant calls: {r}");
        let u: Vec<f64> = ["u1", "u2", "u3"]
            .iter()
            .map(|n| r["action"][n].as_f64().unwrap())
            .collect();
        assert!(u.iter().all(|x| (-1.0..=1.0).contains(x)), "{u:?}");
        for (i, y) in ["y1", "y2"].iter().enumerate() {
            // The reported outcome is M u + b of the reported action, within tolerance.
            let want: f64 = m[i].iter().zip(&u).map(|(a, x)| a * x).sum::<f64>() + b[i];
            let outcome = r["outcome"][y].as_f64().unwrap();
            assert!((outcome - want).abs() < 1e-9, "{y}: {outcome} vs {want}");
            assert!(
                (outcome - r["goal"][y].as_f64().unwrap()).abs() <= 0.01,
                "{r}"
            );
        }
    }
}

#[test]
fn each_method_reports_its_own_counters_and_takes_only_its_own_settings() {
    let dir = tempfile::tempdir().unwrap();
    // gdmi counts secant steps and restarts, each a kind of call in the trace.
    let (results, text) = solve_two_goals(
        &["--method", "gdmi", "--set", "learned_steps=false"],
        &dir.path().join("trace.csv"),
    );
    let sum = |key: &str| -> u64 {
        results
            .iter()
            .map(|r| r["extras"][key].as_u64().unwrap())
            .sum()
    };
    let kinds: Vec<&str> = text
        .lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).unwrap())
        .collect();
    let count = |kind: &str| kinds.iter().filter(|k| **k == kind).count() as u64;
    assert!(
        sum("secant_steps") > 0,
        "learned steps off: every step is a secant step"
    );
    assert_eq!(count("step"), sum("secant_steps"));
    assert_eq!(count("restart"), sum("restarts"));
    assert_eq!(
        count("perturbed") + count("jolt"),
        0,
        "gdmi has no seed-loop perturbations"
    );
    assert!(results
        .iter()
        .all(|r| r["extras"].get("perturbations").is_none()));
    // A setting of another method, or a value the method cannot take: exit 2, named.
    for (set, says) in [
        ("jolt=0.5", "has no setting `jolt`"),
        ("trust=-1", "greater than 0"),
    ] {
        let out = gdmi(&[
            "solve",
            &spec("arm3.yaml"),
            "--method",
            "gdmi",
            "--set",
            set,
        ]);
        assert_eq!(out.status.code(), Some(2), "{set}");
        assert!(stderr(&out).contains(says), "{set}: {}", stderr(&out));
    }
}
