//! End-to-end: sharded runs (`--shard I/N --results FILE`), resumed runs and `gdmi merge`
//! give the whole run's report, bit for bit but for wall times.

mod common;

use common::{gdmi, gdmi_with_fmus, json_ok, stderr, text};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

/// A report without its wall times (`wall_seconds`, at the top or per method), which
/// differ run to run.
fn timeless(mut v: Value) -> Value {
    if let Some(o) = v.as_object_mut() {
        o.remove("wall_seconds");
    }
    if let Some(methods) = v["methods"].as_array_mut() {
        for m in methods {
            m.as_object_mut().unwrap().remove("wall_seconds");
        }
    }
    v
}

/// The text report without its wall-time line or column.
fn timeless_text(out: &Output) -> String {
    assert_eq!(out.status.code(), Some(0), "{}", stderr(out));
    text(&out.stdout)
        .lines()
        .filter(|l| !l.starts_with("wall time"))
        .map(|l| {
            // compare's table ends each row with its wall seconds.
            let cells: Vec<&str> = l.split_whitespace().collect();
            match cells.last() {
                Some(c) if c.parse::<f64>().is_ok() && l.contains('%') => {
                    cells[..cells.len() - 1].join(" ")
                }
                _ => cells.join(" "),
            }
        })
        .collect::<Vec<_>>()
        .join("\n")
}

fn with<S: AsRef<str>>(base: &[S], more: &[&str]) -> Vec<String> {
    base.iter()
        .map(|s| s.as_ref())
        .chain(more.iter().copied())
        .map(str::to_string)
        .collect()
}

fn run(args: &[String], fmus: bool) -> Output {
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    if fmus {
        gdmi_with_fmus(&args)
    } else {
        gdmi(&args)
    }
}

/// Runs `base` as shard i of `files.len()` into `files[i]`, for every i, expecting each
/// to exit `code`.
fn run_shards(base: &[&str], files: &[PathBuf], code: i32, more: &[&str]) {
    let n = files.len();
    for (i, f) in files.iter().enumerate() {
        let shard = format!("{i}/{n}");
        let mut flags = vec!["--shard", &shard, "--results", f.to_str().unwrap()];
        flags.extend(more);
        let out = run(&with(base, &flags), false);
        assert_eq!(out.status.code(), Some(code), "{}", stderr(&out));
    }
}

/// `gdmi merge` of `files`, with `flags` first.
fn merge(files: &[impl AsRef<Path>], flags: &[&str]) -> Output {
    let mut args = vec!["merge"];
    args.extend(flags);
    args.extend(files.iter().map(|f| f.as_ref().to_str().unwrap()));
    gdmi(&args)
}

/// Runs `base` whole and as `n` shards, merges the shards' files and checks the merged
/// report (JSON and text, and the --csv) against the whole run's; returns the files.
fn shards_merge_to_the_whole(base: &[&str], n: usize, fmus: bool, dir: &Path) -> Vec<PathBuf> {
    let whole_csv = dir.join("whole.csv");
    let whole = run(
        &with(
            base,
            &["--format", "json", "--csv", whole_csv.to_str().unwrap()],
        ),
        fmus,
    );
    let whole_text = timeless_text(&run(&with(base, &[]), fmus));
    let files: Vec<PathBuf> = (0..n)
        .map(|i| dir.join(format!("part-{i}.jsonl")))
        .collect();
    // The shards in an order of their own, on other --jobs: neither may matter.
    for i in (0..n).rev() {
        let shard = format!("{i}/{n}");
        let jobs = (1 + i % 2).to_string();
        let out = run(
            &with(
                base,
                &[
                    "--shard",
                    &shard,
                    "--results",
                    files[i].to_str().unwrap(),
                    "--jobs",
                    &jobs,
                    "--format",
                    "json",
                ],
            ),
            fmus,
        );
        let v = json_ok(&out);
        assert_eq!(v["shard"]["index"], i, "{v}");
    }
    let names: Vec<&str> = files.iter().map(|f| f.to_str().unwrap()).collect();
    let merged_csv = dir.join("merged.csv");
    let mut merge = vec!["merge", "--format", "json"];
    merge.extend(["--csv", merged_csv.to_str().unwrap()]);
    merge.extend(&names);
    let merged = json_ok(&gdmi(&merge));
    assert_eq!(timeless(merged), timeless(json_ok(&whole)));
    let mut merge_text = vec!["merge"];
    merge_text.extend(&names);
    assert_eq!(timeless_text(&gdmi(&merge_text)), whole_text);
    assert_eq!(
        std::fs::read(&merged_csv).unwrap(),
        std::fs::read(&whole_csv).unwrap()
    );
    files
}

#[test]
fn four_shards_of_evaluate_merge_to_the_whole_run() {
    let dir = tempfile::tempdir().unwrap();
    let base = [
        "evaluate",
        "specs/arm3.yaml",
        "--goals",
        "23",
        "--seed",
        "5",
    ];
    let files = shards_merge_to_the_whole(&base, 4, false, dir.path());
    // Shard i holds exactly the goals i mod 4 = i, once each.
    for (i, f) in files.iter().enumerate() {
        let mut sorted = items(f);
        sorted.sort();
        let expected: Vec<usize> = (i..23).step_by(4).collect();
        assert_eq!(sorted, expected, "{}", f.display());
    }
}

#[test]
fn shards_of_compare_with_a_trained_method_merge_to_the_whole_run() {
    let dir = tempfile::tempdir().unwrap();
    let base = [
        "compare",
        "specs/arm3.yaml",
        "--goals",
        "13",
        "--methods",
        "gdmi,direct,lm",
        "--training-calls",
        "300",
        "--max-calls",
        "200",
    ];
    shards_merge_to_the_whole(&base, 4, false, dir.path());
}

#[test]
fn shards_of_an_fmu_evaluation_merge_to_the_whole_run() {
    let dir = tempfile::tempdir().unwrap();
    let base = [
        "evaluate",
        "specs/three_tank_levels.yaml",
        "--goals",
        "8",
        "--max-calls",
        "60",
    ];
    shards_merge_to_the_whole(&base, 4, true, dir.path());
}

/// A command plant that takes 3 ms per call, so that a run lasts long enough to be
/// killed halfway, and counts its calls in `dir/events` (a fault that never fires).
fn slow_spec(dir: &Path) -> PathBuf {
    common::fault_plant_spec(
        dir,
        &["--busy", "3000", "--fault", "error", "--from", "1000000"],
    )
}

/// The goals a results file holds.
fn items(path: &Path) -> Vec<usize> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter_map(|l| serde_json::from_str::<Value>(l).ok())
        .filter(|l| l["line"] == "goal")
        .map(|l| l["item"].as_u64().unwrap() as usize)
        .collect()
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

fn merge_fails(files: &[&Path]) -> String {
    let out = merge(files, &[]);
    assert_eq!(out.status.code(), Some(2), "{}", text(&out.stdout));
    stderr(&out)
}

#[test]
fn merge_refuses_missing_duplicated_unfinished_and_foreign_shards_by_name() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    let shard = |i: usize, seed: &str, name: &str| {
        let f = d.join(name);
        let out = gdmi(&[
            "evaluate",
            "specs/arm3.yaml",
            "--goals",
            "9",
            "--seed",
            seed,
            "--shard",
            &format!("{i}/3"),
            "--results",
            f.to_str().unwrap(),
        ]);
        assert_eq!(out.status.code(), Some(0), "{}", stderr(&out));
        f
    };
    let (a, b, c) = (shard(0, "4", "a"), shard(1, "4", "b"), shard(2, "4", "c"));
    let foreign = shard(2, "5", "other-seed");
    let e = merge_fails(&[&a, &b]);
    assert!(e.contains("shard 2/3") && e.contains("missing"), "{e}");
    let e = merge_fails(&[&a, &b, &b, &c]);
    assert!(e.contains("shard 1/3 twice") && e.contains("/b"), "{e}");
    let e = merge_fails(&[&a, &b, &foreign]);
    assert!(
        e.contains("other-seed") && e.contains("seed `5` against `4`"),
        "{e}"
    );
    // A shard killed before its end: its missing goals are named.
    let text = std::fs::read_to_string(&c).unwrap();
    let cut = d.join("cut");
    let lines: Vec<&str> = text.lines().collect();
    // The end line and the last goal line go (goals finish in any order on two threads).
    let last: Value = serde_json::from_str(lines[lines.len() - 2]).unwrap();
    assert_eq!(last["line"], "goal");
    std::fs::write(
        &cut,
        lines[..lines.len() - 2].join("\n") + "\n{\"line\":\"go",
    )
    .unwrap();
    let e = merge_fails(&[&a, &b, &cut]);
    let missing = format!("1 item is missing, item {} of gdmi", last["item"]);
    assert!(
        e.contains("/cut") && e.contains("not finished") && e.contains(&missing),
        "{e}"
    );
    // A line that is not one of a results file, in the middle: named by line.
    std::fs::write(
        &cut,
        text.replacen("\"line\":\"goal\"", "\"line\":\"gaol\"", 1),
    )
    .unwrap();
    let e = merge_fails(&[&a, &b, &cut]);
    assert!(e.contains("/cut:3:"), "{e}");
    // A spec that changed since the shards ran.
    let copy = d.join("arm3.yaml");
    std::fs::copy("specs/arm3.yaml", &copy).unwrap();
    let with_copy = || merge(&[&a, &b, &c], &["--spec", copy.to_str().unwrap()]);
    let out = with_copy();
    assert_eq!(
        out.status.code(),
        Some(0),
        "the same spec elsewhere is fine"
    );
    let edited = std::fs::read_to_string(&copy).unwrap() + "\n# edited\n";
    std::fs::write(&copy, edited).unwrap();
    let out = with_copy();
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("not the spec the shards ran"));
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

/// The report without what a diagnosis evaluation measures in wall time.
fn timeless_diagnosis(mut v: Value) -> Value {
    let o = v.as_object_mut().unwrap();
    o.remove("wall_seconds");
    o.remove("latency_ms");
    v
}

/// The rows of a --scenario-csv without its latency column.
fn without_latency(path: &Path) -> Vec<Vec<String>> {
    let rows = common::csv_rows(&std::fs::read_to_string(path).unwrap());
    let at = rows[0].iter().position(|c| c == "latency_ms").unwrap();
    rows.into_iter()
        .map(|mut r| {
            r.remove(at);
            r
        })
        .collect()
}

#[test]
fn a_diagnoser_trained_on_simulated_shards_is_the_one_training_makes_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    // The shipped three-tank diagnosis with a small diagnoser (400 scenarios).
    let spec = common::diagnosis::small_tank_spec(d);
    let spec = spec.to_str().unwrap();
    let train = |more: &[&str], out: &Path| {
        let mut args = vec!["train", spec, "--seed", "2", "--out"];
        args.push(out.to_str().unwrap());
        args.extend(more);
        let run = gdmi(&args);
        assert_eq!(run.status.code(), Some(0), "{}", stderr(&run));
    };
    let whole = d.join("whole.json");
    train(&[], &whole);
    let model: Value = serde_json::from_slice(&std::fs::read(&whole).unwrap()).unwrap();
    let scenarios = model["diagnosis"]["settings"]["scenarios"].clone();
    assert_eq!(scenarios, 400);
    let parts: Vec<PathBuf> = (0..4).map(|i| d.join(format!("sim-{i}.jsonl"))).collect();
    for (i, part) in parts.iter().enumerate() {
        let shard = format!("{i}/4");
        let args = ["simulate", spec, "--seed", "2", "--shard", &shard, "--out"];
        let mut args = args.to_vec();
        args.push(part.to_str().unwrap());
        let v = json_ok(&gdmi(&[&args[..], &["--format", "json"]].concat()));
        assert_eq!(v["of_scenarios"], scenarios, "{v}");
    }
    let sharded = d.join("sharded.json");
    let mut dataset = vec!["--dataset"];
    dataset.extend(parts.iter().map(|p| p.to_str().unwrap()));
    train(&dataset, &sharded);
    assert_eq!(
        std::fs::read(&sharded).unwrap(),
        std::fs::read(&whole).unwrap(),
        "the same model file"
    );
    // Another seed, or a shard left out, is refused.
    let refused = |args: &[&str], says: &str| {
        let never = d.join("never.json");
        let mut all = vec!["train", spec, "--out", never.to_str().unwrap()];
        all.extend(args);
        let run = gdmi(&all);
        assert_eq!(run.status.code(), Some(2), "{args:?}");
        assert!(stderr(&run).contains(says), "{}", stderr(&run));
        assert!(!never.exists());
    };
    let mut other_seed = vec!["--seed", "3"];
    other_seed.extend(&dataset);
    refused(&other_seed, "give gdmi train the seed and --calls");
    refused(
        &[
            "--seed",
            "2",
            "--dataset",
            dataset[1],
            dataset[2],
            dataset[3],
        ],
        "shard 3/4",
    );

    // The model's scenarios, evaluated in shards, merge to the whole evaluation.
    for prior in ["mix", "threshold"] {
        let base = [
            "evaluate",
            spec,
            "--scenarios",
            "30",
            "--model",
            whole.to_str().unwrap(),
            "--prior",
            prior,
            "--refine-calls",
            "20",
        ];
        let csv = d.join(format!("whole-{prior}.csv"));
        let all = json_ok(&run(
            &with(
                &base,
                &["--format", "json", "--scenario-csv", csv.to_str().unwrap()],
            ),
            false,
        ));
        let files: Vec<PathBuf> = (0..4)
            .map(|i| d.join(format!("ev-{prior}-{i}.jsonl")))
            .collect();
        run_shards(&base, &files, 0, &[]);
        let merged_csv = d.join(format!("merged-{prior}.csv"));
        let merged = json_ok(&merge(
            &files,
            &[
                "--format",
                "json",
                "--scenario-csv",
                merged_csv.to_str().unwrap(),
            ],
        ));
        assert_eq!(
            timeless_diagnosis(merged),
            timeless_diagnosis(all),
            "{prior}"
        );
        assert_eq!(
            without_latency(&merged_csv),
            without_latency(&csv),
            "{prior}"
        );
    }
}

#[test]
fn plant_failures_in_shards_exit_3_on_merge_as_in_the_whole_run() {
    let dir = tempfile::tempdir().unwrap();
    // A plant that fails on every call: every goal is plant_failed, in any shard.
    let spec = common::fault_plant_spec(dir.path(), &["--fault", "error", "--from", "1"]);
    let base = ["evaluate", spec.to_str().unwrap(), "--goals", "6"];
    let whole = run(&with(&base, &["--format", "json"]), false);
    assert_eq!(whole.status.code(), Some(3), "{}", stderr(&whole));
    let files: Vec<PathBuf> = (0..2)
        .map(|i| dir.path().join(format!("p{i}.jsonl")))
        .collect();
    run_shards(&base, &files, 3, &[]);
    let merged = merge(&files, &["--format", "json"]);
    assert_eq!(merged.status.code(), Some(3), "{}", stderr(&merged));
    assert_eq!(
        timeless(common::json(&merged)),
        timeless(common::json(&whole))
    );
    assert_eq!(common::json(&merged)["plant_failures"], 6);
}

#[test]
fn shards_of_each_experiment_merge_to_the_whole_experiment() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    for (name, more) in [
        ("aba", vec!["--hidden", "5,15"]),
        ("hidden", vec!["--hidden", "5,15"]),
        ("frozen", vec!["--joint", "q2"]),
    ] {
        let mut base = vec!["experiment", name, "specs/arm3.yaml", "--trials", "10"];
        base.extend(more);
        let plot = d.join(format!("{name}-whole.svg"));
        let whole = run(
            &with(
                &base,
                &["--format", "json", "--plot", plot.to_str().unwrap()],
            ),
            false,
        );
        let whole = json_ok(&whole);
        let files: Vec<PathBuf> = (0..3)
            .map(|i| d.join(format!("{name}-{i}.jsonl")))
            .collect();
        run_shards(&base, &files, 0, &[]);
        // A shard resumed once it is done runs nothing again and keeps its file.
        let before = std::fs::read(&files[1]).unwrap();
        run_shards(&base, &files, 0, &["--resume"]);
        let after = std::fs::read(&files[1]).unwrap();
        assert!(
            after.starts_with(&before),
            "{name}: the file was appended to, not cut"
        );
        assert_eq!(
            text(&after[before.len()..])
                .matches("\"line\":\"job\"")
                .count(),
            0,
            "{name}: no job twice"
        );
        let merged_plot = d.join(format!("{name}-merged.svg"));
        let merged = json_ok(&merge(
            &files,
            &["--format", "json", "--plot", merged_plot.to_str().unwrap()],
        ));
        assert_eq!(merged, whole, "{name}");
        // A record that does not read back would leave its trial out: the merge fails.
        let text = std::fs::read_to_string(&files[0]).unwrap();
        let spoilt = with_a_spoilt_record(&text);
        let bad = d.join(format!("{name}-bad.jsonl"));
        std::fs::write(&bad, spoilt).unwrap();
        let out = merge(&[bad, files[1].clone(), files[2].clone()], &[]);
        assert_eq!(out.status.code(), Some(2), "{name}");
        assert!(
            stderr(&out).contains("does not read back"),
            "{}",
            stderr(&out)
        );
        assert_eq!(
            std::fs::read(&merged_plot).unwrap(),
            std::fs::read(&plot).unwrap(),
            "{name}: the same figure"
        );
    }
}

/// `text` (a results file) with its first job's record replaced by one of another shape.
fn with_a_spoilt_record(text: &str) -> String {
    let mut done = false;
    text.lines()
        .map(|l| {
            let mut v: Value = serde_json::from_str(l).unwrap();
            if !done && v["line"] == "job" {
                v["record"] = serde_json::json!({"not": "a trial"});
                done = true;
            }
            serde_json::to_string(&v).unwrap() + "\n"
        })
        .collect()
}
