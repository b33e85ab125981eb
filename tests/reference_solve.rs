//! Parameter recovery on the Reference FMUs: `gdmi solve` finds VanDerPol's `mu`,
//! Dahlquist's `k` and BouncingBall's `e` from a trace `gdmi fmu simulate` wrote with
//! the true value (specs in `tests/reference/`).

mod common;

use common::csv::{read_csv, Csv};
use common::reference::{gdmi, spec};
use common::{reference, text};
use serde_json::{json, Value};

/// The truth's trace through `gdmi fmu simulate`.
fn truth(fmu: &str, start_value: &str, stop: f64, step: f64) -> Csv {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("truth.csv");
    let f = reference(fmu);
    let (stop, step) = (stop.to_string(), step.to_string());
    let run = gdmi(&[
        "fmu",
        "simulate",
        f.to_str().unwrap(),
        "--start-values",
        start_value,
        "--stop-time",
        &stop,
        "--output-interval",
        &step,
        "--output",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    read_csv(&out)
}

/// The trace's value at `time`, linear between points.
fn at(t: &[f64], x: &[f64], time: f64) -> f64 {
    let i = t.partition_point(|&s| s <= time).clamp(1, t.len() - 1);
    x[i - 1] + (x[i] - x[i - 1]) * (time - t[i - 1]) / (t[i] - t[i - 1])
}

/// Solves `goal` on the spec, asserts it was reached in at most `max_calls` plant
/// calls, and returns the action component `action`.
fn solve(spec_name: &str, goal: &[f64], action: &str, max_calls: u64) -> f64 {
    let s = spec(spec_name);
    let run = gdmi(&["check", s.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    let goal = goal
        .iter()
        .map(|g| g.to_string())
        .collect::<Vec<_>>()
        .join(",");
    let run = gdmi(&[
        "solve",
        s.to_str().unwrap(),
        "--goal",
        &goal,
        "--format",
        "json",
        "--seed",
        "1",
    ]);
    let out = text(&run.stdout);
    assert_eq!(
        run.status.code(),
        Some(0),
        "{spec_name} goal {goal}:\n{out}\n{}",
        text(&run.stderr)
    );
    let v: Value = serde_json::from_str(&out).unwrap();
    let r = &v["results"][0];
    assert_eq!(r["reached"], json!(true), "{spec_name}: {out}");
    let calls = r["plant_calls"].as_u64().unwrap();
    assert!(calls <= max_calls, "{spec_name}: {calls} plant calls");
    let found = r["action"][action].as_f64().unwrap();
    eprintln!("{spec_name}: goal {goal} reached in {calls} plant calls, {action} = {found}");
    found
}

#[test]
fn vanderpol_mu_is_recovered_from_its_trace() {
    let mu = 1.7;
    let trace = truth("fmi2/VanDerPol.fmu", &format!("mu={mu}"), 2.5, 0.1);
    let (t, x0) = trace.series("x0");
    let goal = [at(&t, &x0, 1.0), at(&t, &x0, 2.0)];
    let found = solve("vanderpol_mu.yaml", &goal, "mu", 60);
    assert!((found - mu).abs() < 0.02, "mu {found}, truth {mu}");
}

#[test]
fn dahlquist_k_is_recovered_from_its_trace() {
    let k = 2.0;
    let trace = truth("fmi3/Dahlquist.fmu", &format!("k={k}"), 2.0, 0.1);
    let (t, x) = trace.series("x");
    let goal = [at(&t, &x, 1.0)];
    // Explicit Euler at 0.1 s: x(1) = (1 - 0.1 k)^10.
    assert!((goal[0] - 0.8f64.powi(10)).abs() < 1e-12, "{goal:?}");
    let found = solve("dahlquist_k.yaml", &goal, "k", 40);
    assert!((found - k).abs() < 0.02, "k {found}, truth {k}");
}

#[test]
fn bouncing_ball_e_is_recovered_from_its_trace() {
    let e = 0.75;
    let trace = truth("fmi2/BouncingBall.fmu", &format!("e={e}"), 1.5, 0.01);
    let (t, h) = trace.series("h");
    let rebound = t
        .iter()
        .zip(&h)
        .filter(|(s, _)| **s > 0.5 && **s < 1.5)
        .map(|(_, h)| *h)
        .fold(f64::MIN, f64::max);
    // About e² m (from 1 m; the FMU's event handling adds a little).
    assert!((rebound - e * e).abs() < 0.02, "rebound {rebound}");
    let found = solve("bouncing_ball_e.yaml", &[rebound], "e", 40);
    assert!((found - e).abs() < 0.005, "e {found}, truth {e}");
}
