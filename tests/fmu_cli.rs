//! End-to-end: `gdmi fmu info`, `gdmi fmu simulate`, and the FMU specs under `specs/`.

mod common;

use common::{evaluate_on_jobs, gdmi_with_fmus as gdmi, text};
use serde_json::Value;

const TANK: &str = "target/fmus/three_tank.fmu";
const MOTOR: &str = "target/fmus/dc_motor.fmu";

#[test]
fn fmu_info_shows_the_model_and_its_variables() {
    let out = gdmi(&["fmu", "info", MOTOR]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let s = text(&out.stdout);
    for want in [
        "FMI Version        3.0",
        "Interfaces         CoSimulation",
        "Model Name         dc_motor",
        "Generation Tool    gdmi-fmu-export",
        "Start Time         0",
        "Stop Time          1",
        "Step Size          0.001",
        "Platforms          linux64",
        "Resources          load_profile.csv",
    ] {
        assert!(s.contains(want), "missing `{want}` in\n{s}");
    }
    let row = s
        .lines()
        .find(|l| l.trim_start().starts_with("U "))
        .unwrap();
    let cells: Vec<&str> = row.split_whitespace().collect();
    // The voltage's declared bounds are shown beside its start value.
    assert_eq!(
        cells,
        [
            "U",
            "1",
            "input",
            "continuous",
            "Float64",
            "24.0",
            "-100",
            "100",
            "V"
        ]
    );
    let header = s
        .lines()
        .find(|l| l.trim_start().starts_with("Name "))
        .unwrap();
    let columns: Vec<&str> = header.split_whitespace().collect();
    assert_eq!(
        columns.join(" "),
        "Name VR Causality Variability Type Start Min Max Unit"
    );
    let out = gdmi(&["fmu", "info", "no/such.fmu"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("cannot open"));
}

#[test]
fn fmu_simulate_refuses_bad_start_values_and_reports_fmu_failures() {
    let out = gdmi(&["fmu", "simulate", TANK, "--start-values", "Q3=1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        text(&out.stderr).contains("closest names are Q1, Q2"),
        "{}",
        text(&out.stderr)
    );
    let out = gdmi(&["fmu", "simulate", TANK, "--start-values", "y1=1"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(text(&out.stderr).contains("cannot be set"));
    let out = gdmi(&["fmu", "simulate", TANK, "--start-values", "Q1=fast"]);
    assert_eq!(out.status.code(), Some(2));
    let out = gdmi(&["fmu", "simulate", TANK, "--stop-time", "-5"]);
    assert_eq!(out.status.code(), Some(2));
    // A fault magnitude of 2 is past the variable's declared max: bad input, refused
    // before the FMU is run, with the range it has.
    let out = gdmi(&["fmu", "simulate", MOTOR, "--start-values", "f_R=2"]);
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(
        err.contains("--start-values `f_R=2`: 2 is outside the range of `f_R`, [0, 1]"),
        "{err}"
    );
}

#[test]
fn fmu_simulate_writes_fmpy_csv_rows_at_every_interval() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("out.csv");
    let out = gdmi(&[
        "fmu",
        "simulate",
        TANK,
        "--start-values",
        "Q1=40",
        "Q2=0",
        "--stop-time",
        "95",
        "--output-interval",
        "10",
        "--output",
        csv.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    let s = std::fs::read_to_string(&csv).unwrap();
    let lines: Vec<&str> = s.lines().collect();
    assert_eq!(lines[0], r#""time","y1","y2","y3","h1","h2","h3""#);
    let times: Vec<&str> = lines[1..]
        .iter()
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(
        times,
        ["0.0", "10.0", "20.0", "30.0", "40.0", "50.0", "60.0", "70.0", "80.0", "90.0", "95.0"]
    );
    // Tank 1 fills from pump 1 alone: its level rises at every row.
    let h1: Vec<f64> = lines[1..]
        .iter()
        .map(|l| l.split(',').nth(4).unwrap().parse().unwrap())
        .collect();
    assert!(h1.windows(2).all(|w| w[1] > w[0]), "{h1:?}");
}

#[test]
fn the_fmu_specs_check_and_solve() {
    for spec in ["specs/three_tank_levels.yaml", "specs/dc_motor_speed.yaml"] {
        let out = gdmi(&["check", spec]);
        assert_eq!(out.status.code(), Some(0), "{spec}: {}", text(&out.stderr));
        assert!(text(&out.stdout).contains("FMU "), "{}", text(&out.stdout));
    }
    let out = gdmi(&["solve", "specs/dc_motor_speed.yaml", "--format", "json"]);
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(out.status.code(), Some(0), "{v}");
    for r in v["results"].as_array().unwrap() {
        assert_eq!(r["reached"], true, "{r}");
        let (w, i) = (
            r["outcome"]["w_idle"].as_f64().unwrap(),
            r["outcome"]["I_load"].as_f64().unwrap(),
        );
        assert!((w - r["goal"]["w_idle"].as_f64().unwrap()).abs() <= 0.5);
        assert!((i - r["goal"]["I_load"].as_f64().unwrap()).abs() <= 0.02);
    }
}

#[test]
fn evaluate_on_an_fmu_spec_does_not_depend_on_the_jobs() {
    let run = |jobs: &str| {
        let args = [
            "specs/three_tank_levels.yaml",
            "--goals",
            "4",
            "--max-calls",
            "60",
        ];
        evaluate_on_jobs(gdmi, &args, jobs)
    };
    let one = run("1");
    assert_eq!(one["plant_failures"], 0);
    assert_eq!(one, run("3"));
}

/// In a folder where the project's FMUs were not built, `fmu info` and `fmu simulate`
/// say how to build them, as `gdmi check` does for a spec; another missing FMU is only
/// missing.
#[test]
fn a_missing_project_fmu_says_how_to_build_it() {
    let dir = tempfile::tempdir().unwrap();
    let run = |args: &[&str]| {
        std::process::Command::new(env!("CARGO_BIN_EXE_gdmi"))
            .current_dir(dir.path())
            .args(args)
            .output()
            .unwrap()
    };
    let hint =
        "it is one of this project's FMUs: build it with `cargo run --release -p gdmi-fmu-pack`";
    for args in [
        &["fmu", "info", MOTOR][..],
        &["fmu", "info", TANK][..],
        &["fmu", "simulate", TANK][..],
    ] {
        let out = run(args);
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = text(&out.stderr);
        assert!(
            err.contains("cannot open") && err.contains(hint),
            "{args:?}: {err}"
        );
    }
    let out = run(&["fmu", "info", "target/fmus/vendor.fmu"]);
    assert_eq!(out.status.code(), Some(2));
    let err = text(&out.stderr);
    assert!(
        err.contains("cannot open") && !err.contains("gdmi-fmu-pack"),
        "{err}"
    );
}
