//! A simulator that is not an FMU, in plain Python: `specs/projectile.yaml` runs
//! `examples/plants/projectile/projectile.py` over the plant protocol, one worker per job.

mod common;

use common::{csv_rows, fault_plant_spec, gdmi, json, json_ok, spec, stderr, text};

#[test]
fn check_starts_the_python_plant_and_reads_its_hello() {
    let out = gdmi(&["check", &spec("projectile.yaml")]);
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
    let said = text(&out.stdout);
    assert!(said.contains("ok — projectile with drag (command `python3 ../examples/plants/projectile/projectile.py`)"), "{said}");
}

#[test]
fn the_python_plant_is_inverted_end_to_end_and_jobs_do_not_change_results() {
    let run = |jobs: &str| {
        let out = gdmi(&[
            "evaluate",
            &spec("projectile.yaml"),
            "--goals",
            "12",
            "--format",
            "json",
            "--jobs",
            jobs,
        ]);
        let mut v = json_ok(&out);
        v.as_object_mut().unwrap().remove("wall_seconds");
        v
    };
    let one = run("1");
    assert!(one["success_rate"].as_f64().unwrap() >= 0.9, "{one}");
    assert_eq!(one["plant_failures"], 0);
    assert_eq!(run("2"), one, "results do not depend on --jobs");
    // The solved actions really give their outcomes: solve the spec's own goals.
    let out = gdmi(&["solve", &spec("projectile.yaml"), "--format", "json"]);
    let v = json_ok(&out);
    for r in v["results"].as_array().unwrap() {
        assert_eq!(r["status"], "reached", "{r}");
    }
}

#[test]
fn a_spec_whose_names_differ_from_the_hello_is_refused_at_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("specs/projectile.yaml")).unwrap();
    let text = text.replace(
        "../examples/plants/projectile/projectile.py",
        &root
            .join("examples/plants/projectile/projectile.py")
            .display()
            .to_string(),
    );
    let text = text.replace("apex", "height");
    let path = dir.path().join("p.yaml");
    std::fs::write(&path, &text).unwrap();
    let line = text.lines().position(|l| l.contains("command:")).unwrap() + 1;
    for cmd in ["check", "evaluate"] {
        let out = gdmi(&[cmd, path.to_str().unwrap()]);
        assert_eq!(out.status.code(), Some(2), "{cmd}");
        let e = stderr(&out);
        assert!(e.contains(&format!("p.yaml:{line}:12: plant.command: the worker's outcomes are [range, apex], the spec's are [range, height]")), "{e}");
    }
}

/// What a worker prints on stdout and stderr while it serves a call is that call's log:
/// the trace has it beside the call, and a crash's row has the crash and the last words.
#[test]
fn each_call_keeps_what_the_plant_printed_during_it_in_the_trace() {
    let dir = tempfile::tempdir().unwrap();
    let flags = ["--noise", "--fault", "segfault", "--on", "5"];
    let spec = fault_plant_spec(
        dir.path(),
        &[&flags[..], &["--log-line", "about to crash"]].concat(),
    );
    let trace = dir.path().join("trace.csv");
    let out = gdmi(&[
        "solve",
        spec.to_str().unwrap(),
        "--goal",
        "0.3,0.1",
        "--goal",
        "-0.2,0.4",
        "--format",
        "json",
        "--trace",
        trace.to_str().unwrap(),
    ]);
    let report = json(&out);
    let calls: u64 = report["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["plant_calls"].as_u64().unwrap())
        .sum();
    let rows = csv_rows(&std::fs::read_to_string(&trace).unwrap());
    let header = &rows[0];
    assert_eq!(header[header.len() - 2..], ["failure", "log"], "{header:?}");
    let (failure, log) = (header.len() - 2, header.len() - 1);
    assert_eq!(rows.len() as u64 - 1, calls, "one row per plant call");
    assert!(calls > 6, "the run went on past the crash: {calls} calls");
    // Request ids count a worker's calls: 1 to 5 for the first worker, which crashed on
    // its 5th, then 1, 2, … for its replacement.
    for (i, row) in rows[1..].iter().enumerate() {
        let id = if i < 5 { i + 1 } else { i - 4 };
        let said = &row[log];
        for stream in ["stdout", "stderr"] {
            let line = format!("fault-plant noise on {stream} before reply {id}");
            assert_eq!(said.matches(&line).count(), 1, "call {}: {said:?}", i + 1);
        }
        assert_eq!(
            said.matches("before reply").count(),
            2,
            "call {} has only its own lines: {said:?}",
            i + 1
        );
        if i == 4 {
            assert!(row[failure].contains("SIGSEGV"), "{:?}", row[failure]);
            assert!(said.ends_with("about to crash"), "{said:?}");
        } else {
            assert_eq!(row[failure], "", "call {}", i + 1);
            assert!(!said.contains("about to crash"), "call {}: {said:?}", i + 1);
        }
    }
}
