//! A run killed halfway and resumed; the shard number taken from Slurm, Kubernetes or
//! GDMI_SHARD and checked.

use super::*;

/// A command plant that takes 3 ms per call, so that a run lasts long enough to be
/// killed halfway, and counts its calls in `dir/events` (a fault that never fires).
fn slow_spec(dir: &Path) -> PathBuf {
    common::fault_plant_spec(
        dir,
        &["--busy", "3000", "--fault", "error", "--from", "1000000"],
    )
}

#[test]
fn a_run_killed_halfway_and_resumed_does_no_goal_twice_and_gives_the_same_result() {
    let dir = tempfile::tempdir().unwrap();
    let spec = slow_spec(dir.path());
    let spec = spec.to_str().unwrap();
    let base = ["evaluate", spec, "--goals", "60", "--jobs", "1"];
    let whole = json_ok(&run(&with(&base, &["--format", "json"]), false));
    let results = dir.path().join("results.jsonl");
    let r = results.to_str().unwrap();
    let args = with(&base, &["--results", r, "--format", "json"]);
    let mut child = Command::new(env!("CARGO_BIN_EXE_gdmi"))
        .args(&args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let goal_lines = || {
        std::fs::read_to_string(&results)
            .map(|t| t.matches("\"line\":\"goal\"").count())
            .unwrap_or(0)
    };
    let end = std::time::Instant::now() + std::time::Duration::from_secs(120);
    while goal_lines() < 8 && std::time::Instant::now() < end {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    // While it runs, its file is its own: a second gdmi on it is refused.
    let second = run(&with(&args, &["--resume"]), false);
    assert_eq!(second.status.code(), Some(2), "{}", stderr(&second));
    assert!(
        stderr(&second).contains("another gdmi is writing"),
        "{}",
        stderr(&second)
    );
    child.kill().unwrap();
    child.wait().unwrap();
    let before = goal_lines();
    assert!(
        (8..60).contains(&before),
        "killed after {before} of 60 goals: the test needs a run cut halfway"
    );
    // Without --resume the file is refused, and kept.
    let refused = run(&with(&base, &["--results", r]), false);
    assert_eq!(refused.status.code(), Some(2), "{}", stderr(&refused));
    assert!(
        stderr(&refused).contains("--resume"),
        "{}",
        stderr(&refused)
    );
    // Resumed: the plant is called only for the goals the file lacks.
    let events = dir.path().join("events");
    let calls_before = std::fs::metadata(&events).unwrap().len();
    let done: Vec<usize> = items(&results);
    let resumed = json_ok(&run(&with(&args, &["--resume"]), false));
    assert_eq!(timeless(resumed), timeless(whole.clone()));
    let calls = |i: usize| whole["results"][i]["plant_calls"].as_u64().unwrap();
    let missing: u64 = (0..60).filter(|i| !done.contains(i)).map(calls).sum();
    let calls_after = std::fs::metadata(&events).unwrap().len();
    let resumed_calls = calls_after - calls_before;
    assert_eq!(
        resumed_calls, missing,
        "the resumed run called the plant for the missing goals only"
    );
    let mut all = items(&results);
    all.sort();
    assert_eq!(
        all,
        (0..60).collect::<Vec<_>>(),
        "each goal once in the file"
    );
    // Resumed once more: nothing left to do, the same report.
    let again = json_ok(&run(&with(&args, &["--resume"]), false));
    assert_eq!(std::fs::metadata(&events).unwrap().len(), calls_after);
    assert_eq!(timeless(again), timeless(whole));
}

fn shard_from_env(vars: &[(&str, &str)]) -> Output {
    let dir = tempfile::tempdir().unwrap();
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_gdmi"));
    for v in [
        "GDMI_SHARD_INDEX",
        "SLURM_ARRAY_TASK_ID",
        "SLURM_ARRAY_TASK_MIN",
        "JOB_COMPLETION_INDEX",
    ] {
        cmd.env_remove(v);
    }
    cmd.envs(vars.iter().copied())
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args([
            "evaluate",
            "specs/arm3.yaml",
            "--goals",
            "8",
            "--format",
            "json",
        ])
        .args(["--shard", "auto/4", "--results"])
        .arg(dir.path().join("r.jsonl"))
        .output()
        .unwrap()
}

#[test]
fn auto_shards_come_from_slurm_kubernetes_or_gdmi_and_are_checked() {
    let index = |vars: &[(&str, &str)]| json_ok(&shard_from_env(vars))["shard"]["index"].clone();
    assert_eq!(index(&[("SLURM_ARRAY_TASK_ID", "2")]), 2);
    // --array=1-4: task 1 is shard 0.
    assert_eq!(
        index(&[("SLURM_ARRAY_TASK_ID", "4"), ("SLURM_ARRAY_TASK_MIN", "1")]),
        3
    );
    assert_eq!(index(&[("JOB_COMPLETION_INDEX", "1")]), 1);
    assert_eq!(
        index(&[("GDMI_SHARD_INDEX", "0"), ("SLURM_ARRAY_TASK_ID", "3")]),
        0
    );
    for (vars, says) in [
        (vec![], "none of GDMI_SHARD_INDEX"),
        (vec![("SLURM_ARRAY_TASK_ID", "4")], "not a shard of 4"),
        (vec![("JOB_COMPLETION_INDEX", "x")], "not a whole number"),
    ] {
        let out = shard_from_env(&vars);
        assert_eq!(out.status.code(), Some(2), "{vars:?}");
        assert!(stderr(&out).contains(says), "{vars:?}: {}", stderr(&out));
    }
    for bad in ["4/4", "1", "a/3", "0/0"] {
        let out = gdmi(&[
            "evaluate",
            "specs/arm3.yaml",
            "--shard",
            bad,
            "--results",
            "/tmp/x",
        ]);
        assert_eq!(out.status.code(), Some(2), "{bad}");
        assert!(stderr(&out).contains("--shard"), "{bad}: {}", stderr(&out));
    }
}
