//! `gdmi merge` refuses missing, duplicated, unfinished and foreign shards by name.

use super::*;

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
