//! Vendors' FMUs end to end through the `gdmi` binary: an FMU that prints to stdout, a
//! lying reset reported by `check`, a missing FMI function refused by `check`, output
//! variables by name, Integer and Boolean actions.

mod common;

use common::{csv_rows, gdmi, json_ok, reference, stderr, text};
use std::path::{Path, PathBuf};

fn quirky() -> &'static gdmi_fmu_pack::QuirkyFmus {
    gdmi_fmu_pack::quirky_for_tests().expect("the quirky FMUs build")
}

/// A spec on the quirky FMU at `fmu`: the decay rate `k` for x(2 s).
fn decay_spec(dir: &Path, fmu: &Path, extra: &str) -> String {
    let spec = dir.join("decay.yaml");
    std::fs::write(
        &spec,
        format!(
            "plant:\n  kind: fmu\n  path: {}\n{extra}actions:\n  - {{name: k, range: [0.1, 3]}}\ngoal:\n  - {{name: x, range: [0, 1], tolerance: 0.001}}\nsolver: {{max_calls: 60}}\n",
            fmu.display()
        ),
    )
    .unwrap();
    spec.display().to_string()
}

#[test]
fn what_an_fmu_prints_to_stdout_never_reaches_gdmis_csv_or_json() {
    let fmu = quirky().prints_stdout.display().to_string();
    let out = gdmi(&["fmu", "simulate", &fmu]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let csv = text(&out.stdout);
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("\"time\",\"x\""));
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            l.split(',')
                .map(|c| c.parse().unwrap_or_else(|_| panic!("not CSV: {l}")))
                .collect()
        })
        .collect();
    assert_eq!(rows.len(), 21);
    assert!(
        stderr(&out).contains("Instantiating a system with 4 unknowns.")
            && stderr(&out).contains("step at t=0.1"),
        "the FMU's own text goes to stderr: {}",
        stderr(&out)
    );
    let dir = tempfile::tempdir().unwrap();
    let spec = decay_spec(dir.path(), &quirky().prints_stdout, "");
    let trace = dir.path().join("trace.csv");
    let out = gdmi(&[
        "solve",
        &spec,
        "--goal",
        "0.5",
        "--format",
        "json",
        "--seed",
        "1",
        "--trace",
        trace.to_str().unwrap(),
    ]);
    let v = json_ok(&out);
    // Out of process (the default), what the FMU printed during a rollout is that
    // call's log in the trace: each rollout's steps, once.
    let rows = csv_rows(&std::fs::read_to_string(&trace).unwrap());
    let log = rows[0].iter().position(|h| h == "log").unwrap();
    assert_eq!(
        rows.len() - 1,
        v["results"][0]["plant_calls"].as_u64().unwrap() as usize
    );
    for row in &rows[1..] {
        assert_eq!(
            row[log].matches("step at t=0.1\n").count(),
            1,
            "{:?}",
            row[log]
        );
    }
    assert_eq!(v["results"][0]["reached"], true, "{v}");
    let k = v["results"][0]["action"]["k"].as_f64().unwrap();
    assert!(
        (2.0f64.ln() / 2.0 - k).abs() < 0.01,
        "x0 = 1: k = ln 2 / 2, found {k}"
    );
}

#[test]
fn check_says_when_a_reset_lies_and_refuses_a_library_without_its_functions() {
    let dir = tempfile::tempdir().unwrap();
    let spec = decay_spec(dir.path(), &quirky().lying_reset, "");
    let out = gdmi(&["check", &spec]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let said = text(&out.stdout);
    assert!(
        said.contains("reset: fresh (fmi2Reset returned OK, but the run after it differed"),
        "{said}"
    );
    let spec = decay_spec(dir.path(), &quirky().clean, "");
    let said = text(&gdmi(&["check", &spec]).stdout);
    assert!(said.contains("reset: reuse (checked"), "{said}");
    let spec = decay_spec(dir.path(), &quirky().clean, "  reset: fresh\n");
    let said = text(&gdmi(&["check", &spec]).stdout);
    assert!(said.contains("reset: fresh (as the spec asks"), "{said}");
    let spec = decay_spec(dir.path(), &quirky().clean, "  reset: always\n");
    let out = gdmi(&["check", &spec]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("plant.reset"), "{}", stderr(&out));
    let spec = decay_spec(dir.path(), &quirky().missing_function, "");
    let out = gdmi(&["check", &spec]);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    assert!(
        e.contains("decay.yaml:3:")
            && e.contains("plant.path")
            && e.contains("lacks FMI 3.0 functions"),
        "{e}"
    );
    for command in ["info", "simulate"] {
        let out = gdmi(&[
            "fmu",
            command,
            &quirky().missing_function.display().to_string(),
        ]);
        assert_eq!(out.status.code(), Some(2), "fmu {command}");
        assert!(stderr(&out).contains("fmi3InstantiateCoSimulation"));
        assert!(!stderr(&out).contains("panicked"));
    }
}

#[test]
fn output_variables_are_chosen_by_name_and_an_unknown_or_empty_choice_is_refused() {
    let fmu = quirky().vendor.display().to_string();
    let out = gdmi(&["fmu", "simulate", &fmu, "--output-variables", "steps,a@b"]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let csv = text(&out.stdout);
    assert!(csv.starts_with("\"time\",\"a@b\",\"steps\"\n"), "{csv}");
    assert!(csv.ends_with(",20\n"), "the Integer as an integer: {csv}");
    let out = gdmi(&["fmu", "simulate", &fmu, "--output-variables", "stpes"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("no variable `stpes`; the closest names are steps"),
        "{}",
        stderr(&out)
    );
    let out = gdmi(&["fmu", "simulate", &fmu, "--output-variables", "time"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("nothing would be recorded"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn integer_and_boolean_actions_are_rounded_before_they_are_set() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = reference("fmi2/Feedthrough.fmu");
    let write = |actions: &str| {
        let spec = dir.path().join("feed.yaml");
        std::fs::write(
            &spec,
            format!(
                "plant:\n  kind: fmu\n  path: {}\n  stop_time: 0.1\n  step: 0.1\n{actions}goal:\n  - {{name: Int32_output, range: [-10, 10], tolerance: 0.5}}\n  - {{name: Boolean_output, range: [0, 1], tolerance: 0.5}}\nsolver: {{max_calls: 50}}\n",
                fmu.display()
            ),
        )
        .unwrap();
        spec.display().to_string()
    };
    let spec = write("actions:\n  - {name: Int32_input, range: [-10, 10], encoding: integer}\n  - {name: Boolean_input, range: [0, 1], encoding: boolean}\n");
    // Finite differences probe a rounded action by at least one whole step, so every
    // method that measures the plant sees it move: a probe of a fraction of a step
    // measured nothing, and a fresh start reached the goal only by luck.
    // `gdmi` probing along random directions lengthens a rounded action's part of
    // each probe likewise (it reached the goal from 5 and 3 of 20 seeds with 1 and 2
    // directions before).
    for method in [
        &["gdmi"][..],
        &["gdmi", "--set", "directions=1"],
        &["gdmi", "--set", "directions=2"],
        &["dls"],
        &["lm"],
    ] {
        for seed in ["1", "2", "3", "4", "5"] {
            let mut args = vec![
                "solve", &spec, "--goal", "7,1", "--format", "json", "--seed", seed, "--method",
            ];
            args.extend_from_slice(method);
            let v = json_ok(&gdmi(&args));
            let r = &v["results"][0];
            assert_eq!(r["reached"], true, "{method:?}, seed {seed}: {v}");
            assert_eq!(r["outcome"]["Int32_output"], 7.0, "{v}");
            assert_eq!(r["outcome"]["Boolean_output"], 1.0, "{v}");
            let n = r["action"]["Int32_input"].as_f64().unwrap();
            assert!((n - 7.0).abs() <= 0.5, "rounds to 7: {n}");
            assert!(r["action"]["Boolean_input"].as_f64().unwrap() >= 0.5);
        }
    }
    let spec = write("actions:\n  - {name: Int32_input, range: [-10, 10]}\n  - {name: Boolean_input, range: [0, 1], encoding: boolean}\n");
    let out = gdmi(&["check", &spec]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("actions[0].name")
            && stderr(&out).contains("declare the action `encoding: integer`"),
        "{}",
        stderr(&out)
    );
    let spec = write("actions:\n  - {name: Int32_input, range: [-10, 10], encoding: boolean}\n  - {name: Boolean_input, range: [0, 1], encoding: boolean}\n");
    let out = gdmi(&["check", &spec]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        stderr(&out).contains("a boolean encoding takes a range within [0, 1]"),
        "{}",
        stderr(&out)
    );
}

/// A copy of the clean quirky FMU whose model description has `from` replaced by `to`.
fn with_description(dir: &Path, name: &str, from: &str, to: &str) -> PathBuf {
    let out = dir.join(name);
    gdmi_fmu_pack::repacked(&quirky().clean, &out, |entry, bytes| {
        if entry != "modelDescription.xml" {
            return Some((entry.to_string(), bytes));
        }
        let text = String::from_utf8(bytes).unwrap();
        assert!(text.contains(from), "{text}");
        Some((entry.to_string(), text.replace(from, to).into_bytes()))
    })
    .unwrap();
    out
}

#[test]
fn a_last_shorter_step_only_when_the_fmu_can_handle_variable_steps() {
    let dir = tempfile::tempdir().unwrap();
    let last_time = |fmu: &Path| {
        let out = gdmi(&[
            "fmu",
            "simulate",
            &fmu.display().to_string(),
            "--stop-time",
            "0.25",
            "--output-interval",
            "0.1",
        ]);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        let csv = text(&out.stdout);
        let last = csv.lines().last().unwrap().to_string();
        last.split(',').next().unwrap().to_string()
    };
    assert_eq!(
        last_time(&quirky().clean),
        "0.25",
        "it declares the capability"
    );
    let fixed = with_description(
        dir.path(),
        "fixed.fmu",
        "canHandleVariableCommunicationStepSize=\"true\"",
        "canHandleVariableCommunicationStepSize=\"false\"",
    );
    assert_eq!(
        last_time(&fixed),
        "0.2",
        "FMPy ends at the last regular point"
    );
}

#[test]
fn a_spec_input_file_drives_the_fmu_and_a_bad_one_is_refused_at_its_field() {
    let dir = tempfile::tempdir().unwrap();
    let fmu = reference("fmi2/Feedthrough.fmu");
    std::fs::write(
        dir.path().join("ramp.csv"),
        "\"time\",\"Float64_continuous_input\"\n0,0\n1,2\n",
    )
    .unwrap();
    let spec = dir.path().join("feed.yaml");
    let write = |input: &str| {
        std::fs::write(
            &spec,
            format!(
                "plant:\n  kind: fmu\n  path: {}\n  stop_time: 0.5\n  step: 0.1\n  input_file: {input}\n  outcomes:\n    ramp: {{variable: Float64_continuous_output, feature: final}}\nactions:\n  - {{name: Float64_discrete_input, range: [-10, 10]}}\ngoal:\n  - {{name: Float64_discrete_output, range: [-10, 10], tolerance: 0.01}}\n  - {{name: ramp, range: [-5, 5], tolerance: 0.01}}\nsolver: {{max_calls: 50}}\n",
                fmu.display()
            ),
        )
        .unwrap();
        spec.display().to_string()
    };
    let s = write("ramp.csv");
    let out = gdmi(&[
        "solve", &s, "--goal", "4,0.8", "--format", "json", "--seed", "1",
    ]);
    let v = json_ok(&out);
    let r = &v["results"][0];
    assert_eq!(r["reached"], true, "{v}");
    let ramp = r["outcome"]["ramp"].as_f64().unwrap();
    assert!(
        (ramp - 0.8).abs() < 1e-9,
        "the input at the last step's start, 0.4 s: {ramp}"
    );
    std::fs::write(
        dir.path().join("bad.csv"),
        "\"time\",\"Float64_continuous_inptu\"\n0,0\n",
    )
    .unwrap();
    let s = write("bad.csv");
    let out = gdmi(&["check", &s]);
    assert_eq!(out.status.code(), Some(2));
    let e = stderr(&out);
    assert!(
        e.contains("plant.input_file")
            && e.contains("bad.csv:line 1")
            && e.contains("closest names are Float64_continuous_input"),
        "{e}"
    );
}
