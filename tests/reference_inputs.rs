//! The Reference FMUs driven by FMPy input files through `gdmi fmu simulate`, checked
//! against FMPy: Feedthrough's inputs ramping, jumping at a repeated time stamp and
//! changing off the output grid give FMPy's CSV, and an input value the FMU refuses
//! fails the run as it fails FMPy's.
//!
//! FMPy must be installed, as for `tests/fmpy.rs`: `GDMI_FMPY_PYTHON` names its Python,
//! else `.venv-fmpy/bin/python`. Without it this test fails: it is never skipped.

mod common;

use common::reference::{agree, gdmi, Run, FMPY_SIMULATE};
use common::{fmpy_python, reference, text};
use serde_json::json;
use std::process::Command;

/// An input file for Feedthrough: continuous inputs ramp and jump at a repeated time
/// stamp (0.35 s), discrete inputs of several types change there, at 1.27 s, and at
/// 1.6 s (off the 0.1 s output grid: FMPy steps to them, as Feedthrough can take
/// variable communication steps).
fn feedthrough_input(fmi3: bool) -> String {
    let mut header = vec!["time", "Float64_continuous_input", "Float64_discrete_input"];
    header.extend(["Int32_input", "Boolean_input", "Enumeration_input"]);
    let mut rows: Vec<Vec<&str>> = vec![
        vec!["0", "0", "0.5", "1", "0", "1"],
        vec!["0.35", "1.5", "0.5", "1", "0", "1"],
        vec!["0.35", "-1", "2.5", "-3", "1", "2"],
        vec!["0.8", "0.25", "2.5", "-3", "1", "2"],
        vec!["1.27", "3", "-4.25", "7", "0", "1"],
        vec!["1.6", "-2", "-4.25", "8", "1", "2"],
        vec!["2", "1", "-4.25", "8", "1", "2"],
    ];
    if fmi3 {
        header.extend([
            "Float32_continuous_input",
            "Float32_discrete_input",
            "Int8_input",
            "UInt16_input",
            "Int64_input",
            "UInt64_input",
        ]);
        let more = [
            ["0.1", "0.2", "-5", "10", "-1000000", "0"],
            ["0.7", "0.2", "-5", "10", "-1000000", "0"],
            ["-0.3", "1.3", "6", "65535", "123456789012", "7"],
            ["0.4", "1.3", "6", "65535", "123456789012", "7"],
            ["0.4", "-2.1", "-128", "0", "-42", "9000000000"],
            ["1.1", "-2.1", "127", "0", "-42", "9000000000"],
            ["1.7", "-2.1", "127", "0", "-42", "9000000000"],
        ];
        for (r, m) in rows.iter_mut().zip(more) {
            r.extend(m);
        }
    }
    let mut s = header
        .iter()
        .map(|h| format!("\"{h}\""))
        .collect::<Vec<_>>()
        .join(",");
    s.push('\n');
    for r in rows {
        s += &r.join(",");
        s.push('\n');
    }
    s
}

#[test]
fn input_files_agree_with_fmpy() {
    let driven = |fmu, fmi3, outputs| Run {
        fmu,
        interval: Some(0.1),
        input: Some(feedthrough_input(fmi3)),
        outputs,
        ..Run::default()
    };
    let ours = agree(&[
        driven("fmi2/Feedthrough.fmu", false, &[]),
        driven("fmi3/Feedthrough.fmu", true, &[]),
        driven(
            "fmi3/Feedthrough.fmu",
            true,
            &["Int64_output", "UInt16_output", "Float32_discrete_output"],
        ),
    ]);
    for csv in &ours[..2] {
        let (t, x) = csv.series("Float64_continuous_output");
        // The input events are communication points (the time stamp 0.35 twice: before
        // and after the jump) and the ramp is followed between them, each step taking
        // the input at its start (the row at 0.2 s shows the input at 0.1 s).
        for e in ["0.35", "1.27", "1.6"] {
            assert!(csv.rows.iter().any(|(s, _)| s == e), "no row at {e} s");
        }
        let at = |time: f64| x[t.iter().position(|&s| s == time).unwrap()];
        assert!((at(0.2) - 1.5 * 0.1 / 0.35).abs() < 1e-12, "{}", at(0.2));
        let (_, i) = csv.series("Int32_output");
        for v in [1.0, -3.0, 7.0, 8.0] {
            assert!(i.contains(&v), "Int32_output never {v}: {i:?}");
        }
        let (_, b) = csv.series("Boolean_output");
        assert!(b.contains(&0.0) && b.contains(&1.0), "{b:?}");
    }
    let (_, u) = ours[2].series("Int64_output");
    assert!(u.contains(&123456789012.0) && u.contains(&-42.0), "{u:?}");
}

#[test]
fn an_input_value_the_fmu_refuses_fails_the_run_as_in_fmpy() {
    // Feedthrough's Enumeration_input takes 1 or 2; the file sets 3 at 0.5 s.
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("input.csv");
    std::fs::write(
        &input,
        "\"time\",\"Enumeration_input\",\"Int32_input\"\n0,1,0\n0.5,3,4\n1,3,4\n",
    )
    .unwrap();
    for fmu in ["fmi2/Feedthrough.fmu", "fmi3/Feedthrough.fmu"] {
        let f = reference(fmu);
        let run = gdmi(&[
            "fmu",
            "simulate",
            f.to_str().unwrap(),
            "--input-file",
            input.to_str().unwrap(),
        ]);
        let err = text(&run.stderr);
        assert_eq!(run.status.code(), Some(1), "{fmu}: {err}");
        assert!(
            err.contains("failed") && err.contains("3 is not a legal value for Enumeration_input"),
            "{fmu}: {err}"
        );
        let job = json!([[
            f.display().to_string(),
            dir.path().join("fmpy.csv").display().to_string(),
            {"input": input.display().to_string()}
        ]]);
        let out = Command::new(fmpy_python())
            .args(["-c", FMPY_SIMULATE])
            .arg(job.to_string())
            .output()
            .expect("python runs");
        let stdout = text(&out.stdout);
        assert!(
            stdout.contains("FAILED") && stdout.contains("status 3 (error)"),
            "FMPy on {fmu}: {stdout}"
        );
    }
}
