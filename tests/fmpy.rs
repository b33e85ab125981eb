//! The project's FMUs checked against FMPy: the same runs give the same numbers (to
//! 1e-12) through `gdmi fmu simulate` and through FMPy's `simulate_fmu`, and FMPy's
//! `validate_fmu` finds no problem.
//!
//! FMPy must be installed: `.ci/run` makes a virtual environment with it and names its
//! Python in `GDMI_FMPY_PYTHON`; locally, `python3 -m venv .venv-fmpy &&
//! .venv-fmpy/bin/pip install fmpy` is found without the variable. Without FMPy
//! this test fails: it is never skipped.

mod common;

use common::fmpy_python;
use std::path::Path;
use std::process::Command;

/// FMPy simulates `fmu` with these settings and writes its CSV to `out`; prints the
/// problems `validate_fmu` finds, one per line, after a marker line.
const FMPY: &str = r#"
import sys, json
from fmpy import simulate_fmu
from fmpy.util import write_csv
from fmpy.validation import validate_fmu
fmu, out, settings = sys.argv[1], sys.argv[2], json.loads(sys.argv[3])
result = simulate_fmu(fmu, fmi_type='CoSimulation', **settings)
write_csv(out, result)
print('PROBLEMS')
for p in validate_fmu(fmu):
    print(p)
"#;

fn read_csv(path: &Path) -> (String, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_string();
    let rows = lines
        .map(|l| l.split(',').map(|c| c.parse::<f64>().unwrap()).collect())
        .collect();
    (header, rows)
}

struct Case {
    fmu: &'static str,
    /// (name, value) start values.
    start_values: &'static [(&'static str, f64)],
    start: Option<f64>,
    stop: Option<f64>,
    interval: Option<f64>,
}

const CASES: [Case; 4] = [
    Case {
        fmu: "three_tank.fmu",
        start_values: &[],
        start: None,
        stop: None,
        interval: None,
    },
    Case {
        fmu: "three_tank.fmu",
        start_values: &[
            ("Q1", 40.0),
            ("leak2", 0.3),
            ("clog13", 0.2),
            ("h3_0", 12.5),
        ],
        start: Some(10.0),
        stop: Some(440.0),
        interval: Some(7.0),
    },
    Case {
        fmu: "dc_motor.fmu",
        start_values: &[],
        start: None,
        stop: None,
        interval: None,
    },
    Case {
        fmu: "dc_motor.fmu",
        start_values: &[("U", 60.0), ("M_L", 1.2), ("f_R", 0.5), ("f_w_gain", 1.0)],
        start: None,
        stop: Some(0.75),
        interval: Some(0.0025),
    },
];

#[test]
fn gdmi_and_fmpy_simulate_the_project_fmus_alike_and_fmpy_validates_them() {
    let fmus = gdmi_fmu_pack::packed_for_tests().expect("the FMUs build");
    let dir = tempfile::tempdir().unwrap();
    let python = fmpy_python();
    for (k, case) in CASES.iter().enumerate() {
        let fmu = fmus.iter().find(|p| p.ends_with(case.fmu)).unwrap();
        let ours = dir.path().join(format!("gdmi{k}.csv"));
        let theirs = dir.path().join(format!("fmpy{k}.csv"));
        let mut args: Vec<String> = vec![
            "fmu".into(),
            "simulate".into(),
            fmu.display().to_string(),
            "--output".into(),
            ours.display().to_string(),
        ];
        let mut settings = serde_json::Map::new();
        if !case.start_values.is_empty() {
            args.push("--start-values".into());
            let mut sv = serde_json::Map::new();
            for (n, v) in case.start_values {
                args.push(format!("{n}={v}"));
                sv.insert(n.to_string(), (*v).into());
            }
            settings.insert("start_values".into(), sv.into());
        }
        for (flag, key, v) in [
            ("--start-time", "start_time", case.start),
            ("--stop-time", "stop_time", case.stop),
            ("--output-interval", "output_interval", case.interval),
        ] {
            if let Some(v) = v {
                args.extend([flag.to_string(), v.to_string()]);
                settings.insert(key.into(), v.into());
            }
        }
        let out = Command::new(env!("CARGO_BIN_EXE_gdmi"))
            .args(&args)
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "gdmi {args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let out = Command::new(&python)
            .args(["-c", FMPY])
            .arg(fmu)
            .arg(&theirs)
            .arg(serde_json::Value::Object(settings.clone()).to_string())
            .output()
            .expect("python runs");
        let stdout = String::from_utf8_lossy(&out.stdout);
        assert!(
            out.status.success(),
            "FMPy on {} {settings:?}:\n{stdout}\n{}",
            case.fmu,
            String::from_utf8_lossy(&out.stderr)
        );
        let problems: Vec<&str> = stdout
            .split_once("PROBLEMS\n")
            .map(|(_, p)| p.lines().collect())
            .unwrap_or_else(|| vec!["no validation output"]);
        assert!(
            problems.is_empty(),
            "validate_fmu({}): {problems:?}",
            case.fmu
        );
        let (h1, a) = read_csv(&ours);
        let (h2, b) = read_csv(&theirs);
        assert_eq!(h1, h2, "{}: same columns", case.fmu);
        assert_eq!(a.len(), b.len(), "{}: same rows", case.fmu);
        assert!(a.len() > 50, "{}: a real run", case.fmu);
        for (i, (ra, rb)) in a.iter().zip(&b).enumerate() {
            for (j, (x, y)) in ra.iter().zip(rb).enumerate() {
                assert!(
                    (x - y).abs() <= 1e-12 * x.abs().max(1.0),
                    "{} {settings:?}: row {i} column {j}: gdmi {x} vs FMPy {y}",
                    case.fmu
                );
            }
        }
    }
}
