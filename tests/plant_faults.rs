//! A plant out of process that crashes, aborts, exits, hangs, garbles its replies or
//! dies at start — on call 1, on call N, on every call — never takes the run with it:
//! `evaluate` over 20 goals with `--jobs 2` reports every goal (failed ones as
//! `plant_failed`, with the reason), exits 3, and leaves no process or temporary file.

mod common;

use common::{fault_plant, fault_plant_spec as spec, json, nothing_left, stderr, Run};
use std::path::Path;
use std::process::Command;

fn evaluate(flags: &[&str]) -> Run {
    let dir = tempfile::tempdir().unwrap();
    let tmp = dir.path().join("tmp");
    std::fs::create_dir(&tmp).unwrap();
    let spec = spec(dir.path(), flags);
    let out = Command::new(env!("CARGO_BIN_EXE_gdmi"))
        .args(["evaluate", "--jobs", "2", "--format", "json"])
        .arg(&spec)
        .env("TMPDIR", &tmp)
        .output()
        .unwrap();
    let needle = dir.path().join("events").display().to_string();
    nothing_left(&format!("{flags:?}"), &out, &needle, &tmp)
}

fn statuses(run: &Run) -> Vec<(String, String)> {
    let results = run.out["results"].as_array().expect("per-goal results");
    results
        .iter()
        .map(|r| {
            (
                r["status"].as_str().unwrap().to_string(),
                r["message"].as_str().unwrap_or_default().to_string(),
            )
        })
        .collect()
}

/// Every goal reported; `failed` of them failed with `reason`; exit 3.
fn check(flags: &[&str], failed: impl Fn(usize) -> bool, reason: &str) {
    let run = evaluate(flags);
    let s = statuses(&run);
    assert_eq!(s.len(), 20, "{flags:?}: {}", run.stderr);
    assert_eq!(run.out["goals"], 20);
    let failures: Vec<&String> = s
        .iter()
        .filter(|(st, _)| st == "plant_failed")
        .map(|(_, m)| m)
        .collect();
    assert!(
        failed(failures.len()),
        "{flags:?}: {} failed goals\n{}",
        failures.len(),
        run.stderr
    );
    assert!(
        failures.iter().any(|m| m.contains(reason)),
        "{flags:?}: no failure says {reason:?}: {failures:?}"
    );
    assert_eq!(run.out["plant_failures"], failures.len());
    assert_eq!(run.code, Some(3), "{flags:?}: {}", run.stderr);
    // The other goals were solved as they are without faults.
    for (st, _) in s.iter().filter(|(st, _)| st != "plant_failed") {
        assert!(st == "reached" || st == "exhausted", "{st}");
    }
}

const CALL_FAULTS: [(&str, &str); 5] = [
    ("segfault", "killed by signal 11 (SIGSEGV"),
    ("abort", "killed by signal 6 (SIGABRT"),
    ("exit0", "exited with status 0"),
    ("hang", "no reply within 1 s"),
    ("garbage", "not a protocol reply"),
];

#[test]
fn a_fault_on_the_first_call_fails_one_goal() {
    for (mode, reason) in CALL_FAULTS {
        check(&["--fault", mode, "--on", "1"], |n| n == 1, reason);
    }
}

#[test]
fn a_fault_on_call_n_fails_one_goal_and_its_log_is_in_the_reason() {
    for (mode, reason) in CALL_FAULTS {
        check(&["--fault", mode, "--on", "30"], |n| n == 1, reason);
    }
    check(
        &[
            "--fault",
            "segfault",
            "--on",
            "30",
            "--log-line",
            "solver: matrix singular",
        ],
        |n| n == 1,
        "solver: matrix singular",
    );
}

#[test]
fn a_fault_on_every_call_fails_every_goal_and_the_plant_is_given_up() {
    for (mode, reason) in CALL_FAULTS {
        check(&["--fault", mode, "--from", "1"], |n| n == 20, reason);
        let run = evaluate(&["--fault", mode, "--from", "1"]);
        let given_up = statuses(&run)
            .iter()
            .filter(|(_, m)| m.contains("given up"))
            .count();
        assert!(given_up >= 15, "{mode}: {given_up} goals failed at once");
    }
}

#[test]
fn a_plant_that_dies_at_start() {
    // The first start is the check at load: the run goes on with a warning.
    let run = evaluate(&["--fault", "die-at-start", "--on", "1"]);
    assert!(
        run.stderr.contains("warning:") && run.stderr.contains("exited with status 3"),
        "{}",
        run.stderr
    );
    assert!(
        run.stderr.contains("cannot start: injected"),
        "{}",
        run.stderr
    );
    assert_eq!(
        statuses(&run)
            .iter()
            .filter(|(s, _)| s == "plant_failed")
            .count(),
        0
    );
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    // The second start is the second job's: its first goal fails.
    check(
        &["--fault", "die-at-start", "--on", "2"],
        |n| n == 1,
        "exited with status 3 before its hello",
    );
    check(
        &["--fault", "die-at-start", "--from", "1"],
        |n| n == 20,
        "given up",
    );
    check(
        &["--fault", "hang-at-start", "--from", "1"],
        |n| n == 20,
        "no hello within 2 s",
    );
}

#[test]
fn a_worker_that_serves_another_plant_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    let spec = spec(dir.path(), &["--fault", "bad-hello"]);
    let out = common::gdmi(&["check", spec.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    assert!(e.contains("faulty.yaml:3:12: plant.command: the worker's outcomes are [y1], the spec's are [y1, y2]"), "{e}");
}

#[test]
fn nan_wrong_length_and_error_replies_fail_their_goals_with_the_reason() {
    check(
        &["--fault", "nan", "--on", "30"],
        |n| n == 1,
        "non-finite outcome (NaN) in component 0",
    );
    check(
        &["--fault", "wrong-length", "--on", "30"],
        |n| n == 1,
        "replied 3 outcome components, the plant has 2",
    );
    check(
        &["--fault", "error", "--on", "30"],
        |n| n == 1,
        "injected error",
    );
}

#[test]
fn a_slow_start_within_the_startup_timeout_is_no_fault() {
    let run = evaluate(&["--fault", "slow-start", "--delay", "1"]);
    assert_eq!(run.code, Some(0), "{}", run.stderr);
    assert!(statuses(&run).iter().all(|(s, _)| s != "plant_failed"));
}

#[test]
fn a_crash_while_goals_are_drawn_from_the_plant_is_drawn_again() {
    // The default sampler draws goals as outcomes of random actions: plant calls.
    let dir = tempfile::tempdir().unwrap();
    let spec = spec(dir.path(), &["--fault", "segfault", "--on", "3"]);
    let text = std::fs::read_to_string(&spec)
        .unwrap()
        .replace("  sample: {kind: box}\n", "");
    std::fs::write(&spec, text).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_gdmi"))
        .args(["evaluate", "--jobs", "2", "--format", "json"])
        .arg(&spec)
        .output()
        .unwrap();
    let e = stderr(&out);
    assert!(e.contains("warning: the plant failed on 1 of the random actions drawn for goals; each was drawn again"), "{e}");
    assert_eq!(out.status.code(), Some(3), "{e}");
    let v = json(&out);
    let results = v["results"].as_array().unwrap();
    assert_eq!(results.len(), 20);
    assert!(results.iter().all(|r| r["status"] != "plant_failed"), "{v}");
    // A plant that fails on every draw: exit 3 with the reason, not "bad input".
    let every = spec_text_with(&spec, "--on", "--from");
    let out = Command::new(env!("CARGO_BIN_EXE_gdmi"))
        .args(["evaluate", "--format", "json"])
        .arg(&every)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(3), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("the plant failed on 20 random actions in a row"),
        "{}",
        stderr(&out)
    );
}

/// A copy of `spec` beside it with `from` replaced by `to`.
fn spec_text_with(spec: &Path, from: &str, to: &str) -> std::path::PathBuf {
    let copy = spec.with_file_name("changed.yaml");
    std::fs::write(
        &copy,
        std::fs::read_to_string(spec).unwrap().replace(from, to),
    )
    .unwrap();
    copy
}

#[test]
fn training_on_a_plant_that_always_fails_keeps_the_good_model() {
    let dir = tempfile::tempdir().unwrap();
    let spec = spec(dir.path(), &["--fault", "abort", "--from", "1"]);
    let model = dir.path().join("model.json");
    std::fs::write(&model, "a good model").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_gdmi"))
        .args(["train", "--calls", "30", "--out"])
        .arg(&model)
        .arg(&spec)
        .output()
        .unwrap();
    let e = stderr(&out);
    assert_eq!(out.status.code(), Some(3), "{e}");
    assert!(
        e.contains("training plant calls failed: nothing was learned, so"),
        "{e}"
    );
    assert_eq!(std::fs::read_to_string(&model).unwrap(), "a good model");
}

/// A diagnosis spec over the fault plant with `flags`: two causes, two symptoms, 30
/// training scenarios (40 plant calls with the healthy machine and the six probes).
fn diagnosis_spec(dir: &Path, flags: &[&str]) -> std::path::PathBuf {
    let mut command = vec![fault_plant().display().to_string()];
    command.extend(flags.iter().map(|s| s.to_string()));
    command.extend(["--count".into(), dir.join("events").display().to_string()]);
    let path = dir.join("faulty-diagnosis.yaml");
    std::fs::write(
        &path,
        format!(
            "plant:\n  kind: command\n  command: {}\n  timeout: 20\n  startup_timeout: 30\nactions:\n  - {{name: u1, range: [0, 1]}}\n  - {{name: u2, range: [0, 1]}}\ngoal:\n  - {{name: y1, range: [-2, 2], tolerance: 0.01, noise: 0.01}}\n  - {{name: y2, range: [-2, 2], tolerance: 0.01, noise: 0.01}}\ndiagnosis: {{scenarios: 30, epochs: 2, hidden: [4]}}\n",
            serde_json::to_string(&command).unwrap(),
        ),
    )
    .unwrap();
    path
}

/// `gdmi train` of a diagnoser on the fault plant with `flags`, over a good model file.
fn train_diagnoser(flags: &[&str]) -> (Option<i32>, String, Vec<u8>) {
    let dir = tempfile::tempdir().unwrap();
    let spec = diagnosis_spec(dir.path(), flags);
    let model = dir.path().join("model.json");
    std::fs::write(&model, "a good model").unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_gdmi"))
        .args(["train", "--out"])
        .arg(&model)
        .arg(&spec)
        .output()
        .unwrap();
    (
        out.status.code(),
        stderr(&out),
        std::fs::read(&model).unwrap(),
    )
}

#[test]
fn a_diagnoser_trained_on_a_plant_that_always_fails_is_not_written() {
    // Every call fails: the healthy machine's first.
    let (code, e, model) = train_diagnoser(&["--fault", "error", "--from", "1"]);
    assert_eq!(code, Some(3), "{e}");
    let first = e.lines().next().unwrap_or_default();
    assert!(
        first.contains("no diagnoser was trained, so")
            && first
                .contains("model.json was not written: the plant failed on the healthy machine"),
        "{e}"
    );
    assert_eq!(model, b"a good model");
    // The healthy machine and the probes simulate (7 calls), then every scenario fails.
    let (code, e, model) = train_diagnoser(&["--fault", "error", "--from", "8"]);
    assert_eq!(code, Some(3), "{e}");
    assert!(
        e.contains("was not written: 30 of the 30 training scenarios failed on the plant: too few were simulated"),
        "{e}"
    );
    assert_eq!(model, b"a good model");
    // 12 scenarios simulate, 18 fail: fewer than half learned, not written.
    let (code, e, model) = train_diagnoser(&["--fault", "error", "--from", "20"]);
    assert_eq!(code, Some(3), "{e}");
    assert!(e.contains("18 of the 30 training scenarios failed"), "{e}");
    assert_eq!(model, b"a good model");
}

#[test]
fn a_diagnoser_trained_despite_a_few_failed_scenarios_is_written_with_a_warning() {
    let (code, e, model) = train_diagnoser(&["--fault", "error", "--on", "12"]);
    // Written, warned of, and the failed call makes the exit 3.
    assert_eq!(code, Some(3), "{e}");
    assert!(
        e.contains("warning: 1 of the 30 training scenarios failed on the plant (not learned from"),
        "{e}"
    );
    let file: serde_json::Value = serde_json::from_slice(&model).unwrap();
    assert_eq!(file["format"], "gdmi-model");
    assert_eq!(file["diagnosis"]["plant_failures"], 1);
    // Healthy, the same plant trains a diagnoser with no warning.
    let (code, e, model) = train_diagnoser(&[]);
    assert_eq!(code, Some(0), "{e}");
    assert!(!e.contains("warning"), "{e}");
    assert_ne!(model, b"a good model");
}

/// A plant that fails every call leaves numbers that are none (the error of a goal that
/// never got an outcome, the medians of no goals): the text report says `—`, never
/// `NaN`.
#[test]
fn the_text_report_of_a_plant_that_always_fails_shows_no_nan() {
    let dir = tempfile::tempdir().unwrap();
    let spec = spec(dir.path(), &["--fault", "error", "--from", "1"]);
    for command in ["solve", "evaluate", "compare"] {
        let mut args = vec![command, spec.to_str().unwrap()];
        if command == "solve" {
            args.extend(["--goal", "0.1,0.2"]);
        } else {
            args.extend(["--goals", "2"]);
        }
        if command == "compare" {
            args.extend(["--methods", "dls"]);
        }
        let out = Command::new(env!("CARGO_BIN_EXE_gdmi"))
            .args(&args)
            .env("TMPDIR", dir.path())
            .output()
            .unwrap();
        assert_eq!(out.status.code(), Some(3), "{command}: {}", stderr(&out));
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(!text.contains("NaN"), "{command}:\n{text}");
        assert!(text.contains('—'), "{command}:\n{text}");
    }
}
