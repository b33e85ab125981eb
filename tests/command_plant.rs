//! A simulator that is not an FMU, in plain Python: `specs/projectile.yaml` runs
//! `examples/plants/projectile/projectile.py` over the plant protocol, one worker per job.

mod common;

use common::{gdmi, json_ok, spec, stderr, text};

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
