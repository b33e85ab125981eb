//! The FMI project's Reference FMUs (`../shared/fmus/reference/`, beside the clone)
//! through `gdmi fmu simulate`, checked against FMPy: the same CSV (same header, rows
//! and time column, values to 1e-12 relative) with default settings, with start values,
//! at other times and with chosen output variables.
//!
//! FMPy must be installed, as for `tests/fmpy.rs`: `GDMI_FMPY_PYTHON` names its Python,
//! else `.venv-fmpy/bin/python`. Without it this test fails: it is never skipped.

mod common;

use common::csv::read_csv;
use common::reference::{agree, gdmi, Run, SIMULATED};

#[test]
fn default_runs_agree_with_fmpy() {
    let cases: Vec<Run> = SIMULATED.iter().map(|f| Run::of(f)).collect();
    let csvs = agree(&cases);
    // FMPy's default output intervals (from the default experiment's step size, else
    // its own rule), and Stair ending itself at t = 9.
    for (f, csv) in SIMULATED.iter().zip(&csvs) {
        let want = match *f {
            "fmi2/VanDerPol.fmu" | "fmi3/VanDerPol.fmu" => 1001,
            "fmi2/Dahlquist.fmu" | "fmi3/Dahlquist.fmu" => 101,
            "fmi2/BouncingBall.fmu" => 301,
            "fmi3/StateSpace.fmu" => 11,
            "fmi2/Stair.fmu" | "fmi3/Stair.fmu" => 46,
            _ => continue,
        };
        assert_eq!(csv.rows.len(), want, "{f}: rows");
    }
    let stair = &csvs[SIMULATED
        .iter()
        .position(|f| *f == "fmi2/Stair.fmu")
        .unwrap()];
    assert_eq!(
        stair.rows.last().unwrap().0,
        "9.0",
        "Stair stops itself at 9 s"
    );
}

const FT2_PARAMETERS: &[(&str, &str)] = &[
    ("Float64_fixed_parameter", "1.5"),
    ("Float64_tunable_parameter", "-2.25"),
    ("Float64_continuous_input", "3.125"),
    ("Float64_discrete_input", "-0.75"),
    ("Int32_input", "-123456"),
    ("Boolean_input", "true"),
    ("Enumeration_input", "2"),
];

const FT3_PARAMETERS: &[(&str, &str)] = &[
    ("Float64_tunable_parameter", "0.5"),
    ("Float32_continuous_input", "0.1"),
    ("Float32_discrete_input", "-1e-3"),
    ("Float64_continuous_input", "-2.5"),
    ("Int8_input", "-100"),
    ("UInt8_input", "200"),
    ("Int16_input", "-30000"),
    ("UInt16_input", "60000"),
    ("Int32_input", "-2000000000"),
    ("UInt32_input", "4000000000"),
    ("Int64_input", "-4000000000000"),
    ("UInt64_input", "8000000000000"),
    ("Boolean_input", "True"),
    ("Enumeration_input", "2"),
];

#[test]
fn runs_with_start_values_agree_with_fmpy() {
    let with = |fmu, start_values| Run {
        fmu,
        start_values,
        ..Run::default()
    };
    let cases = vec![
        with("fmi2/VanDerPol.fmu", &[("mu", "1.5")]),
        with(
            "fmi3/VanDerPol.fmu",
            &[("mu", "1.5"), ("x0", "1"), ("x1", "-0.5")],
        ),
        with("fmi2/Dahlquist.fmu", &[("k", "2")]),
        with("fmi3/Dahlquist.fmu", &[("k", "2"), ("x", "3")]),
        with("fmi2/BouncingBall.fmu", &[("e", "0.5")]),
        with(
            "fmi3/BouncingBall.fmu",
            &[("e", "0.5"), ("g", "-3.71"), ("h", "2")],
        ),
        with("fmi2/Feedthrough.fmu", FT2_PARAMETERS),
        with("fmi3/Feedthrough.fmu", FT3_PARAMETERS),
        with(
            "fmi3/StateSpace.fmu",
            &[
                ("x0", "0.5 -1 2"),
                ("u", "3 0 -1"),
                ("A", "-1 0 0 0 -0.5 0 0 0 -2"),
            ],
        ),
    ];
    let ours = agree(&cases);
    // Each start value took effect: the run differs from the default run.
    let defaults: Vec<Run> = cases.iter().map(|c| Run::of(c.fmu)).collect();
    let dir = tempfile::tempdir().unwrap();
    for (k, (c, with)) in defaults.iter().zip(&ours).enumerate() {
        let out = dir.path().join(format!("default{k}.csv"));
        let args = c.gdmi_args(&out, &out);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        assert_eq!(gdmi(&args).status.code(), Some(0), "{args:?}");
        let plain = read_csv(&out);
        assert!(
            plain.rows.len() != with.rows.len()
                || plain.rows.iter().zip(&with.rows).any(|(a, b)| a.1 != b.1),
            "{}: the start values changed nothing",
            cases[k].label()
        );
    }
}

#[test]
fn runs_with_other_times_agree_with_fmpy() {
    let times = |fmu, start, stop, interval| Run {
        fmu,
        start,
        stop: Some(stop),
        interval,
        ..Run::default()
    };
    agree(&[
        times("fmi2/VanDerPol.fmu", None, 7.5, Some(0.05)),
        times("fmi3/VanDerPol.fmu", Some(1.0), 4.0, Some(0.03)),
        times("fmi2/Dahlquist.fmu", Some(0.5), 3.0, Some(0.25)),
        times("fmi3/Dahlquist.fmu", None, 3.0, Some(0.3)),
        times("fmi2/BouncingBall.fmu", None, 2.0, Some(0.004)),
        times("fmi3/BouncingBall.fmu", None, 1.0, Some(0.005)),
        times("fmi2/Feedthrough.fmu", None, 1.0, Some(0.07)),
        times("fmi3/Feedthrough.fmu", None, 5.0, None),
        times("fmi2/Resource.fmu", None, 3.0, Some(0.25)),
        times("fmi3/Resource.fmu", None, 3.0, Some(0.5)),
        times("fmi2/Stair.fmu", None, 12.0, Some(0.3)),
        times("fmi3/Stair.fmu", None, 5.0, Some(0.4)),
        times("fmi3/StateSpace.fmu", None, 4.0, Some(0.25)),
        times("fmi2/VanDerPol.fmu", None, 3.0, None),
    ]);
}

#[test]
fn chosen_output_variables_agree_with_fmpy() {
    let pick = |fmu, outputs, start_values| Run {
        fmu,
        outputs,
        start_values,
        stop: Some(1.0),
        interval: Some(0.1),
        ..Run::default()
    };
    let ours = agree(&[
        pick(
            "fmi2/Feedthrough.fmu",
            &[
                "Boolean_output",
                "Int32_output",
                "Float64_discrete_output",
                "Enumeration_output",
                "Int32_input",
                "Float64_tunable_parameter",
            ],
            FT2_PARAMETERS,
        ),
        pick(
            "fmi3/Feedthrough.fmu",
            &[
                "UInt64_output",
                "Int8_output",
                "Float32_continuous_output",
                "Boolean_output",
                "Enumeration_output",
                "UInt16_input",
                "Float64_continuous_output",
            ],
            FT3_PARAMETERS,
        ),
        pick("fmi2/Stair.fmu", &["counter"], &[]),
        pick("fmi3/Stair.fmu", &["counter"], &[]),
        pick("fmi2/BouncingBall.fmu", &["der(v)", "v", "e", "h"], &[]),
        pick("fmi3/BouncingBall.fmu", &["h_ft", "der(h)", "g"], &[]),
        pick("fmi3/StateSpace.fmu", &["x", "y", "der(x)"], &[]),
        pick("fmi2/VanDerPol.fmu", &["der(x1)", "mu"], &[]),
    ]);
    // The values set are the values read back.
    let (_, i) = ours[0].series("Int32_output");
    assert!(i.iter().all(|&x| x == -123456.0), "{i:?}");
    let (_, u) = ours[1].series("UInt16_input");
    assert!(u.iter().all(|&x| x == 60000.0), "{u:?}");
}
