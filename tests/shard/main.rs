//! End-to-end: sharded runs (`--shard I/N --results FILE`), resumed runs and `gdmi merge`
//! give the whole run's report, bit for bit but for wall times.

#[path = "../common/mod.rs"]
mod common;

use common::{gdmi, gdmi_with_fmus, json_ok, stderr, text};
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

mod merge_refusals;
mod resume;
mod runs;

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
