//! Shards of a diagnosis training, of a run with plant failures and of the experiments
//! merge to the whole run.

use super::*;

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
