//! FMUs run in a worker process by default: a segfault, abort, exit or hang inside
//! `fmi2DoStep` is a failed plant call, the worker is replaced with a fresh instance,
//! and the run goes on; and results are bit for bit those of the FMU in gdmi's own
//! process, whatever --jobs is.

mod common;

use common::{nothing_left, processes_with, stderr, Run};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::Command;

fn quirky() -> &'static gdmi_fmu_pack::QuirkyFmus {
    gdmi_fmu_pack::quirky_for_tests().expect("the quirky FMUs build")
}

/// The decay rate `k` of the quirky FMU for x(2 s); goals from random actions.
fn decay_spec(dir: &Path, extra: &str) -> PathBuf {
    let spec = dir.join("decay.yaml");
    std::fs::write(
        &spec,
        format!(
            "plant:\n  kind: fmu\n  path: {}\n  timeout: 1\n{extra}actions:\n  - {{name: k, range: [0.1, 3]}}\ngoal:\n  - {{name: x, range: [0, 1], tolerance: 0.0001}}\nsolver: {{method: dls, max_calls: 30, seed: 2}}\nevaluation: {{goals: 20, sample: {{kind: box}}}}\n",
            quirky().clean.display()
        ),
    )
    .unwrap();
    spec
}

/// `evaluate --jobs 2` with the quirky FMU's fault `env`; no worker and no temporary
/// file may outlive it.
fn evaluate_with_fault(env: &[(&str, &str)]) -> Run {
    let dir = tempfile::tempdir().unwrap();
    let tmp = dir.path().join("tmp");
    std::fs::create_dir(&tmp).unwrap();
    // No reset check: the rollouts are the goals' alone, numbered as they run.
    let spec = decay_spec(dir.path(), "  reset: fresh\n");
    let out = Command::new(env!("CARGO_BIN_EXE_gdmi"))
        .args(["evaluate", "--jobs", "2", "--format", "json"])
        .arg(&spec)
        .env("TMPDIR", &tmp)
        .env("GDMI_QUIRKY_FAULT_COUNT", dir.path().join("rollouts"))
        .envs(env.iter().copied())
        .output()
        .unwrap();
    nothing_left(&format!("{env:?}"), &out, &spec.display().to_string(), &tmp)
}

fn failures(run: &Run) -> Vec<String> {
    let results = run.out["results"].as_array().expect("per-goal results");
    assert_eq!(results.len(), 20, "{}", run.stderr);
    results
        .iter()
        .filter(|r| r["status"] == "plant_failed")
        .map(|r| r["message"].as_str().unwrap().to_string())
        .collect()
}

const FAULTS: [(&str, &str); 4] = [
    ("segfault", "was killed by signal 11 (SIGSEGV"),
    ("abort", "was killed by signal 6 (SIGABRT"),
    ("exit0", "exited with status 0"),
    ("hang", "no reply within 1 s"),
];

#[test]
fn a_crash_or_hang_inside_do_step_fails_one_goal_and_the_run_goes_on() {
    for (mode, reason) in FAULTS {
        let run =
            evaluate_with_fault(&[("GDMI_QUIRKY_FAULT", mode), ("GDMI_QUIRKY_FAULT_ON", "40")]);
        let f = failures(&run);
        assert_eq!(f.len(), 1, "{mode}: {f:?}\n{}", run.stderr);
        assert!(f[0].contains(reason), "{mode}: {}", f[0]);
        assert!(
            f[0].contains("quirky: "),
            "the FMU's own output is in the reason: {}",
            f[0]
        );
        assert_eq!(run.code, Some(3), "{mode}: {}", run.stderr);
    }
}

#[test]
fn an_fmu_that_crashes_on_every_rollout_fails_every_goal_quickly() {
    for (mode, reason) in [FAULTS[0], FAULTS[3]] {
        let t = std::time::Instant::now();
        let run =
            evaluate_with_fault(&[("GDMI_QUIRKY_FAULT", mode), ("GDMI_QUIRKY_FAULT_FROM", "1")]);
        let f = failures(&run);
        assert_eq!(f.len(), 20, "{mode}");
        assert!(
            f.iter()
                .all(|m| m.contains("given up") || m.contains(reason)),
            "{mode}: {f:?}"
        );
        // Two jobs: a few workers may fail at once before the plant is given up.
        assert!(
            f.iter().filter(|m| m.contains("given up")).count() >= 14,
            "{mode}: {f:?}"
        );
        assert!(
            run.stderr.contains("gdmi: 20 plant calls failed"),
            "{}",
            run.stderr
        );
        assert_eq!(run.code, Some(3));
        // Hangs: three workers, about 2 s each (timeout 1 s and its grace).
        assert!(t.elapsed().as_secs() < 60, "{mode}: {:?}", t.elapsed());
    }
}

/// `evaluate --format json` without its wall times.
fn results(spec: &Path, jobs: &str, goals: &str) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_gdmi"))
        .args([
            "evaluate", "--format", "json", "--goals", goals, "--jobs", jobs,
        ])
        .arg(spec)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    let mut v = common::json_ok(&out);
    v.as_object_mut().unwrap().remove("wall_seconds");
    v
}

/// `spec` with `isolation: none` under `plant:`, written into `dir` (its FMU path made
/// absolute).
fn in_process(spec: &Path, dir: &Path) -> PathBuf {
    let text = format!("\n{}", std::fs::read_to_string(spec).unwrap());
    let text = text.replacen("\nplant:\n", "\nplant:\n  isolation: none\n", 1);
    assert!(text.contains("isolation: none"), "{}", spec.display());
    let folder = spec.parent().unwrap();
    let text: String = text
        .lines()
        .map(|l| match l.strip_prefix("  path: ") {
            Some(rel) => format!(
                "  path: {}\n",
                folder.join(rel.split('#').next().unwrap().trim()).display()
            ),
            None => format!("{l}\n"),
        })
        .collect();
    let copy = dir.join(format!(
        "in-process-{}",
        spec.file_name().unwrap().to_string_lossy()
    ));
    std::fs::write(&copy, text).unwrap();
    copy
}

#[test]
fn isolated_results_are_bit_identical_to_in_process_ones() {
    gdmi_fmu_pack::packed_for_tests().expect("the FMUs build");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = tempfile::tempdir().unwrap();
    let specs = [
        decay_spec(dir.path(), ""),
        root.join("specs/three_tank_levels.yaml"),
        root.join("specs/dc_motor_speed.yaml"),
        root.join("tests/reference/vanderpol_mu.yaml"),
        root.join("tests/reference/dahlquist_k.yaml"),
        root.join("tests/reference/bouncing_ball_e.yaml"),
    ];
    let copies = tempfile::tempdir().unwrap();
    for spec in &specs {
        let plain = in_process(spec, copies.path());
        let reference = results(&plain, "1", "8");
        for jobs in ["1", "2"] {
            assert_eq!(
                results(spec, jobs, "8"),
                reference,
                "{} with --jobs {jobs}",
                spec.display()
            );
        }
    }
}

#[test]
fn ctrl_c_reports_what_finished_ends_the_workers_and_leaves_no_unpacked_fmu() {
    let dir = tempfile::tempdir().unwrap();
    let tmp = dir.path().join("tmp");
    std::fs::create_dir(&tmp).unwrap();
    let spec = decay_spec(dir.path(), "");
    let spec_text = std::fs::read_to_string(&spec)
        .unwrap()
        .replace("timeout: 1", "timeout: 600");
    std::fs::write(&spec, spec_text).unwrap();
    // Rollout 30 hangs for good: the run waits there until it is interrupted.
    let child = Command::new(env!("CARGO_BIN_EXE_gdmi"))
        .args(["evaluate", "--jobs", "2", "--format", "json"])
        .arg(&spec)
        .env("TMPDIR", &tmp)
        .env("GDMI_QUIRKY_FAULT", "hang")
        .env("GDMI_QUIRKY_FAULT_ON", "30")
        .env("GDMI_QUIRKY_FAULT_COUNT", dir.path().join("rollouts"))
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let rollouts = dir.path().join("rollouts");
    let t = std::time::Instant::now();
    while std::fs::metadata(&rollouts).map_or(0, |m| m.len()) < 30 {
        assert!(
            t.elapsed().as_secs() < 60,
            "the run never reached rollout 30"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    std::thread::sleep(std::time::Duration::from_millis(300));
    // SAFETY: a signal to the child we started.
    unsafe { libc::kill(child.id() as i32, libc::SIGINT) };
    let out = child.wait_with_output().unwrap();
    let run = nothing_left("Ctrl-C", &out, &spec.display().to_string(), &tmp);
    assert_eq!(run.code, Some(130), "{}", run.stderr);
    let v = run.out;
    let results = v["results"].as_array().unwrap();
    assert_eq!(results.len(), 20);
    let finished = results
        .iter()
        .filter(|r| r["status"] == "reached" || r["status"] == "exhausted")
        .count();
    assert!(
        finished >= 1,
        "goals finished before Ctrl-C are reported as such"
    );
    let interrupted = results
        .iter()
        .filter(|r| r["status"] == "interrupted")
        .count();
    assert!(
        interrupted >= 1,
        "the others say they were interrupted: {v}"
    );
    assert_eq!(finished + interrupted, 20, "{v}");
}

#[test]
fn fmu_simulate_runs_the_fmu_in_a_child_and_reports_its_crash_or_hang() {
    let fmu = quirky().clean.display().to_string();
    let run = |extra: &[&str], fault: Option<&str>| {
        let mut c = Command::new(env!("CARGO_BIN_EXE_gdmi"));
        c.args(["fmu", "simulate", &fmu]).args(extra);
        if let Some(f) = fault {
            c.env("GDMI_QUIRKY_FAULT", f);
        }
        c.output().unwrap()
    };
    let isolated = run(&[], None);
    let inside = run(&["--in-process"], None);
    assert_eq!(isolated.status.code(), Some(0), "{}", stderr(&isolated));
    assert_eq!(isolated.stdout, inside.stdout);
    assert!(isolated.stdout.starts_with(b"\"time\",\"x\"\n"));

    let exited = run(&[], Some("exit0"));
    assert_eq!(
        exited.status.code(),
        Some(1),
        "an exit(0) inside the FMU is no success"
    );
    assert!(
        stderr(&exited).contains("exited with status 0 before the run finished"),
        "{}",
        stderr(&exited)
    );
    assert!(exited.stdout.is_empty());

    let crashed = run(&[], Some("segfault"));
    assert_eq!(crashed.status.code(), Some(1));
    let e = stderr(&crashed);
    assert!(
        e.contains("the process that ran the FMU was killed by signal 11 (SIGSEGV"),
        "{e}"
    );
    assert!(
        e.contains("quirky: Segfault in fmi2DoStep"),
        "the FMU's own words stay: {e}"
    );
    assert!(crashed.stdout.is_empty());

    let t = std::time::Instant::now();
    let hung = run(&["--timeout", "1"], Some("hang"));
    assert_eq!(hung.status.code(), Some(1));
    assert!(
        stderr(&hung).contains("did not finish within 1 s (--timeout)"),
        "{}",
        stderr(&hung)
    );
    assert!(t.elapsed().as_secs() < 20);
    assert!(
        processes_with(&fmu).is_empty(),
        "{:?}",
        processes_with(&fmu)
    );
    let bad = run(&["--timeout", "0"], None);
    assert_eq!(bad.status.code(), Some(2));
}

/// A library whose initialisers crash, abort or exit while it loads: gdmi tries it in a
/// process of its own first, so `check`, `evaluate` (isolated or not), `fmu info` and
/// `fmu simulate` each say so and exit 2, instead of dying with it (or, for `exit(0)`,
/// ending silently with status 0).
#[test]
fn a_library_that_crashes_while_it_loads_is_reported_not_suffered() {
    let dir = tempfile::tempdir().unwrap();
    let isolated = decay_spec(dir.path(), "");
    let none_dir = dir.path().join("none");
    std::fs::create_dir(&none_dir).unwrap();
    let in_process = decay_spec(&none_dir, "  isolation: none\n");
    let fmu = quirky().clean.display().to_string();
    for (mode, how) in [
        ("segfault", "was killed by signal 11 (SIGSEGV)"),
        ("abort", "was killed by signal 6 (SIGABRT)"),
        ("exit0", "exited with status 0 before it finished loading"),
    ] {
        let runs: [Vec<String>; 5] = [
            vec!["check".into(), isolated.display().to_string()],
            vec![
                "evaluate".into(),
                isolated.display().to_string(),
                "--goals".into(),
                "2".into(),
            ],
            vec![
                "evaluate".into(),
                in_process.display().to_string(),
                "--goals".into(),
                "2".into(),
            ],
            vec!["fmu".into(), "info".into(), fmu.clone()],
            vec![
                "fmu".into(),
                "simulate".into(),
                fmu.clone(),
                "--in-process".into(),
            ],
        ];
        for args in runs {
            let out = Command::new(env!("CARGO_BIN_EXE_gdmi"))
                .args(&args)
                .env("GDMI_QUIRKY_FAULT_ON_LOAD", mode)
                .env("TMPDIR", dir.path())
                .output()
                .unwrap();
            let e = stderr(&out);
            let first = e.lines().next().unwrap_or_default();
            assert_eq!(out.status.code(), Some(2), "{mode} {args:?}: {e}");
            assert!(
                first.contains(&format!(
                    "loading the library {how} in a process of its own"
                )),
                "{mode} {args:?}: {e}"
            );
            assert!(
                first.contains("quirky: ") && first.contains("in the library's constructor"),
                "{mode} {args:?}: the library's own words are missing: {e}"
            );
        }
    }
    // Unarmed, the same FMU loads and runs.
    let out = Command::new(env!("CARGO_BIN_EXE_gdmi"))
        .args(["check"])
        .arg(&isolated)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
}
