//! The FMI project's Reference FMUs (`../shared/fmus/reference/`, beside the clone)
//! through gdmi, checked against FMPy: `gdmi fmu simulate` gives FMPy's CSV (same
//! header, rows and time column, values to 1e-12 relative) with default settings, start
//! values, other times, chosen output variables and input files; `gdmi fmu info` reports
//! what `fmpy info` does; the two FMUs gdmi cannot run (Clocks, Roberts' default
//! experiment) are refused with the reason; and `gdmi solve` recovers a parameter of
//! VanDerPol, Dahlquist and BouncingBall from a trace (specs in `tests/reference/`).
//!
//! FMPy must be installed, as for `tests/fmpy.rs`: `GDMI_FMPY_PYTHON` names its Python,
//! else `target/fmpy-venv/bin/python`. Without it this test fails: it is never skipped.
//! FMPy is never run on Clocks or Roberts (it hangs on Roberts' default experiment).

mod common;

use common::{fmpy_python, reference};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn spec(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/reference")
        .join(name)
}

fn gdmi(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gdmi"))
        .args(args)
        .output()
        .expect("gdmi runs")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The Reference FMUs FMPy can simulate (all but fmi3 Clocks and Roberts).
const SIMULATED: [&str; 13] = [
    "fmi2/BouncingBall.fmu",
    "fmi2/Dahlquist.fmu",
    "fmi2/Feedthrough.fmu",
    "fmi2/Resource.fmu",
    "fmi2/Stair.fmu",
    "fmi2/VanDerPol.fmu",
    "fmi3/BouncingBall.fmu",
    "fmi3/Dahlquist.fmu",
    "fmi3/Feedthrough.fmu",
    "fmi3/Resource.fmu",
    "fmi3/Stair.fmu",
    "fmi3/StateSpace.fmu",
    "fmi3/VanDerPol.fmu",
];

/// One run, given the same way to gdmi and to FMPy.
#[derive(Default)]
struct Run {
    fmu: &'static str,
    /// (name, value as text: numbers, `true`/`false`, arrays space-separated).
    start_values: &'static [(&'static str, &'static str)],
    start: Option<f64>,
    stop: Option<f64>,
    interval: Option<f64>,
    outputs: &'static [&'static str],
    /// An input file's text, in FMPy's CSV format.
    input: Option<String>,
}

impl Run {
    fn of(fmu: &'static str) -> Run {
        Run {
            fmu,
            ..Run::default()
        }
    }

    fn label(&self) -> String {
        let mut s = self.fmu.to_string();
        for (n, v) in self.start_values {
            s += &format!(" {n}={v}");
        }
        for (k, v) in [
            ("start", self.start),
            ("stop", self.stop),
            ("interval", self.interval),
        ] {
            if let Some(v) = v {
                s += &format!(" {k}={v}");
            }
        }
        if !self.outputs.is_empty() {
            s += &format!(" outputs={}", self.outputs.join(","));
        }
        if self.input.is_some() {
            s += " with an input file";
        }
        s
    }

    /// `gdmi fmu simulate`'s arguments, writing `out`, reading the input from `input`.
    fn gdmi_args(&self, out: &Path, input: &Path) -> Vec<String> {
        let mut a: Vec<String> = vec![
            "fmu".into(),
            "simulate".into(),
            reference(self.fmu).display().to_string(),
            "--output".into(),
            out.display().to_string(),
        ];
        if !self.start_values.is_empty() {
            a.push("--start-values".into());
            a.extend(self.start_values.iter().map(|(n, v)| format!("{n}={v}")));
        }
        for (flag, v) in [
            ("--start-time", self.start),
            ("--stop-time", self.stop),
            ("--output-interval", self.interval),
        ] {
            if let Some(v) = v {
                a.extend([flag.to_string(), v.to_string()]);
            }
        }
        if !self.outputs.is_empty() {
            a.extend(["--output-variables".into(), self.outputs.join(",")]);
        }
        if self.input.is_some() {
            a.extend(["--input-file".into(), input.display().to_string()]);
        }
        a
    }

    /// `simulate_fmu`'s keyword arguments (`input` is the file, read with `read_csv`).
    /// FMPy converts text start values by the variable's type, as gdmi does.
    fn fmpy_settings(&self, input: &Path) -> Value {
        let mut s = serde_json::Map::new();
        if !self.start_values.is_empty() {
            let sv: serde_json::Map<String, Value> = self
                .start_values
                .iter()
                .map(|(n, v)| (n.to_string(), json!(v)))
                .collect();
            s.insert("start_values".into(), sv.into());
        }
        for (key, v) in [
            ("start_time", self.start),
            ("stop_time", self.stop),
            ("output_interval", self.interval),
        ] {
            if let Some(v) = v {
                s.insert(key.into(), json!(v));
            }
        }
        if !self.outputs.is_empty() {
            s.insert("output".into(), json!(self.outputs));
        }
        if self.input.is_some() {
            s.insert("input".into(), json!(input.display().to_string()));
        }
        s.into()
    }
}

/// FMPy runs each job `[fmu, out, settings]` of the JSON list in argv[1] and writes its
/// CSV to `out`; a job that fails prints `FAILED out: error` and the rest go on.
const FMPY_SIMULATE: &str = r#"
import sys, json, traceback
from fmpy import simulate_fmu
from fmpy.util import write_csv, read_csv
for fmu, out, settings in json.loads(sys.argv[1]):
    try:
        if 'input' in settings:
            settings['input'] = read_csv(settings['input'])
        write_csv(out, simulate_fmu(fmu, fmi_type='CoSimulation', **settings))
    except Exception:
        print('FAILED', out, traceback.format_exc().replace('\n', ' | '))
"#;

/// A CSV cell: a Boolean, a whole number (compared exactly), or numbers (one, or an
/// array's space-separated values).
#[derive(Debug, PartialEq)]
enum Cell {
    Bool(bool),
    Int(i128),
    Floats(Vec<f64>),
}

fn cell(s: &str) -> Cell {
    match s {
        "True" => return Cell::Bool(true),
        "False" => return Cell::Bool(false),
        _ => {}
    }
    if let Ok(i) = s.parse::<i128>() {
        return Cell::Int(i);
    }
    Cell::Floats(
        s.split(' ')
            .map(|x| {
                x.parse::<f64>()
                    .unwrap_or_else(|_| panic!("`{s}` is not a CSV cell"))
            })
            .collect(),
    )
}

struct Csv {
    header: String,
    /// Each row's time cell as written, then its other cells.
    rows: Vec<(String, Vec<Cell>)>,
}

fn read_csv(path: &Path) -> Csv {
    let text = std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("{}: cannot read: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines.next().expect("a header").to_string();
    let rows = lines
        .map(|l| {
            let mut cells = l.split(',');
            let t = cells.next().unwrap().to_string();
            (t, cells.map(cell).collect())
        })
        .collect();
    Csv { header, rows }
}

impl Csv {
    fn column(&self, name: &str) -> usize {
        self.header
            .split(',')
            .position(|h| h.trim_matches('"') == name)
            .unwrap_or_else(|| panic!("no column {name} in {}", self.header))
    }

    /// The time column and the column `name` (a number per row).
    fn series(&self, name: &str) -> (Vec<f64>, Vec<f64>) {
        let j = self.column(name) - 1;
        self.rows
            .iter()
            .map(|(t, cells)| {
                let x = match &cells[j] {
                    Cell::Bool(b) => f64::from(u8::from(*b)),
                    Cell::Int(i) => *i as f64,
                    Cell::Floats(v) => v[0],
                };
                (t.parse::<f64>().unwrap(), x)
            })
            .unzip()
    }
}

/// |x - y| relative to the larger magnitude (0 when both are 0).
fn rel(x: f64, y: f64) -> f64 {
    if x == y {
        0.0
    } else {
        (x - y).abs() / x.abs().max(y.abs())
    }
}

/// Asserts gdmi's CSV `a` is FMPy's `b`: the same header, rows and time column, Booleans
/// and whole numbers equal, other numbers to 1e-12 relative. Returns the largest
/// relative difference and the number of rows.
fn assert_same(label: &str, a: &Csv, b: &Csv) -> (f64, usize) {
    assert_eq!(a.header, b.header, "{label}: header (gdmi, then FMPy)");
    assert_eq!(
        a.rows.len(),
        b.rows.len(),
        "{label}: number of rows (gdmi, then FMPy)"
    );
    let names: Vec<&str> = a.header.split(',').collect();
    let mut worst: f64 = 0.0;
    for (i, ((ta, ra), (tb, rb))) in a.rows.iter().zip(&b.rows).enumerate() {
        assert_eq!(ta, tb, "{label}: row {} time (gdmi, then FMPy)", i + 1);
        assert_eq!(ra.len(), rb.len(), "{label}: row {} width", i + 1);
        for (j, (x, y)) in ra.iter().zip(rb).enumerate() {
            let at = format!("{label}: row {} (t = {ta}) column {}", i + 1, names[j + 1]);
            match (x, y) {
                (Cell::Floats(x), Cell::Floats(y)) => {
                    assert_eq!(x.len(), y.len(), "{at}: array length");
                    for (p, q) in x.iter().zip(y) {
                        let d = rel(*p, *q);
                        assert!(d <= 1e-12, "{at}: gdmi {p:e} vs FMPy {q:e}");
                        worst = worst.max(d);
                    }
                }
                _ => assert_eq!(x, y, "{at} (gdmi, then FMPy)"),
            }
        }
    }
    (worst, a.rows.len())
}

/// Runs every case through gdmi and FMPy (one Python for them all), asserts each pair
/// agrees, and prints the largest relative difference per case; returns gdmi's CSVs.
fn agree(cases: &[Run]) -> Vec<Csv> {
    let dir = tempfile::tempdir().unwrap();
    let mut jobs = vec![];
    for (k, c) in cases.iter().enumerate() {
        let input = dir.path().join(format!("input{k}.csv"));
        if let Some(text) = &c.input {
            std::fs::write(&input, text).unwrap();
        }
        jobs.push(json!([
            reference(c.fmu).display().to_string(),
            dir.path()
                .join(format!("fmpy{k}.csv"))
                .display()
                .to_string(),
            c.fmpy_settings(&input)
        ]));
    }
    let out = Command::new(fmpy_python())
        .args(["-c", FMPY_SIMULATE])
        .arg(Value::Array(jobs).to_string())
        .output()
        .expect("python runs");
    let stdout = text(&out.stdout);
    assert!(
        out.status.success() && !stdout.contains("FAILED"),
        "FMPy:\n{stdout}\n{}",
        text(&out.stderr)
    );
    let mut ours = vec![];
    for (k, c) in cases.iter().enumerate() {
        let label = c.label();
        let mine = dir.path().join(format!("gdmi{k}.csv"));
        let args = c.gdmi_args(&mine, &dir.path().join(format!("input{k}.csv")));
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let run = gdmi(&args);
        assert_eq!(
            run.status.code(),
            Some(0),
            "gdmi {args:?}: {}",
            text(&run.stderr)
        );
        let (a, b) = (
            read_csv(&mine),
            read_csv(&dir.path().join(format!("fmpy{k}.csv"))),
        );
        let (worst, rows) = assert_same(&label, &a, &b);
        if !c.outputs.is_empty() {
            // Just the variables named (FMPy orders them by type, then as declared).
            assert_eq!(a.header.split(',').count(), 1 + c.outputs.len(), "{label}");
            for n in c.outputs {
                a.column(n);
            }
        }
        assert!(rows >= 2, "{label}: a real run ({rows} rows)");
        eprintln!("agreement {label}: {rows} rows, max relative difference {worst:e}");
        ours.push(a);
    }
    ours
}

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

/// FMPy's `fmu_info` of each FMU, as a JSON object by path.
const FMPY_INFO: &str = r#"
import sys, json
from fmpy.util import fmu_info
print(json.dumps({f: fmu_info(f) for f in sys.argv[1:]}))
"#;

/// The `Model Info` block's `  Key   value` lines.
fn model_info(text: &str) -> Vec<(String, String)> {
    text.split("Model Info")
        .nth(1)
        .unwrap_or_else(|| panic!("no Model Info in\n{text}"))
        .lines()
        .skip_while(|l| l.trim().is_empty())
        .take_while(|l| l.starts_with("  "))
        .map(|l| {
            let l = l.trim_start();
            let (k, v) = l.split_at(l.find("  ").unwrap_or(l.len()));
            (k.to_string(), v.trim().to_string())
        })
        .collect()
}

const INFO_FIELDS: [&str; 7] = [
    "FMI Version",
    "FMI Type",
    "Model Name",
    "Continuous States",
    "Event Indicators",
    "Variables",
    "Generation Tool",
];

/// Asserts `gdmi fmu info` and `fmpy info` agree on [`INFO_FIELDS`] for each FMU.
fn info_agrees(fmus: &[&str]) {
    let paths: Vec<String> = fmus
        .iter()
        .map(|f| reference(f).display().to_string())
        .collect();
    let out = Command::new(fmpy_python())
        .args(["-c", FMPY_INFO])
        .args(&paths)
        .output()
        .expect("python runs");
    assert!(out.status.success(), "FMPy: {}", text(&out.stderr));
    let theirs: Value = serde_json::from_slice(&out.stdout).unwrap();
    let mut wrong = vec![];
    for (f, p) in fmus.iter().zip(&paths) {
        let run = gdmi(&["fmu", "info", p]);
        assert_eq!(
            run.status.code(),
            Some(0),
            "gdmi fmu info {f}: {}",
            text(&run.stderr)
        );
        let ours = model_info(&text(&run.stdout));
        let fmpy = model_info(theirs[p].as_str().unwrap());
        for field in INFO_FIELDS {
            let get = |info: &[(String, String)]| {
                info.iter()
                    .find(|(k, _)| k == field)
                    .map(|(_, v)| v.clone())
                    .unwrap_or_else(|| panic!("{f}: no `{field}` in {info:?}"))
            };
            let (a, b) = (get(&ours), get(&fmpy));
            if a != b {
                wrong.push(format!("{f} {field}: gdmi `{a}`, fmpy `{b}`"));
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "gdmi fmu info and fmpy info disagree:\n{}",
        wrong.join("\n")
    );
}

#[test]
fn fmu_info_agrees_with_fmpy_info() {
    let mut all = SIMULATED.to_vec();
    all.push("fmi3/Roberts.fmu");
    info_agrees(&all);
}

#[test]
fn fmu_info_reads_the_scheduled_execution_fmu_clocks_as_fmpy_info_does() {
    info_agrees(&["fmi3/Clocks.fmu"]);
}

#[test]
fn clocks_and_roberts_are_refused_with_the_reason() {
    let clocks = reference("fmi3/Clocks.fmu");
    let roberts = reference("fmi3/Roberts.fmu");
    let run = gdmi(&["fmu", "simulate", clocks.to_str().unwrap()]);
    let err = text(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "Clocks: {err}");
    assert!(
        err.contains("scheduled execution") && err.contains("co-simulation"),
        "Clocks: {err}"
    );
    let run = gdmi(&["fmu", "simulate", roberts.to_str().unwrap()]);
    let err = text(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "Roberts: {err}");
    assert!(
        err.contains("would not end") && err.contains("shorter stop time"),
        "Roberts: {err}"
    );
    // A stop time it can reach runs.
    let run = gdmi(&[
        "fmu",
        "simulate",
        roberts.to_str().unwrap(),
        "--stop-time",
        "1",
        "--output-interval",
        "0.1",
    ]);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    let csv = text(&run.stdout);
    assert_eq!(csv.lines().next(), Some("\"time\",\"y1\",\"y2\",\"y3\""));
    // From 1e-5 s: 1e-5, 0.10001, ..., 0.90001, then a last, shorter step to 1.
    assert_eq!(csv.lines().count(), 1 + 11, "{csv}");
    assert!(csv.lines().last().unwrap().starts_with("1.0,"), "{csv}");

    // The same through specs: tests/reference/clocks.yaml and roberts.yaml, and Roberts
    // with a stop time still too long (written to a scratch folder, with the FMU's
    // absolute path).
    for (name, field, why) in [
        ("clocks.yaml", "plant.path", "scheduled execution"),
        ("roberts.yaml", "plant.path", "would not end"),
    ] {
        let run = gdmi(&["check", spec(name).to_str().unwrap()]);
        let err = text(&run.stderr);
        assert_eq!(run.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(field) && err.contains(why), "{name}: {err}");
    }
    let dir = tempfile::tempdir().unwrap();
    let long = dir.path().join("roberts_long.yaml");
    let body = std::fs::read_to_string(spec("roberts.yaml"))
        .unwrap()
        .replace(
            "path: ../../../shared/fmus/reference/fmi3/Roberts.fmu",
            &format!("path: '{}'\n  stop_time: 1e7", roberts.display()),
        );
    assert!(body.contains("stop_time: 1e7"));
    std::fs::write(&long, body).unwrap();
    let run = gdmi(&["check", long.to_str().unwrap()]);
    let err = text(&run.stderr);
    assert_eq!(run.status.code(), Some(2), "stop_time 1e7: {err}");
    assert!(
        err.contains("plant.stop_time") && err.contains("would not end"),
        "stop_time 1e7: {err}"
    );
}

/// The truth's trace through `gdmi fmu simulate`.
fn truth(fmu: &str, start_value: &str, stop: f64, step: f64) -> Csv {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("truth.csv");
    let f = reference(fmu);
    let (stop, step) = (stop.to_string(), step.to_string());
    let run = gdmi(&[
        "fmu",
        "simulate",
        f.to_str().unwrap(),
        "--start-values",
        start_value,
        "--stop-time",
        &stop,
        "--output-interval",
        &step,
        "--output",
        out.to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    read_csv(&out)
}

/// The trace's value at `time`, linear between points.
fn at(t: &[f64], x: &[f64], time: f64) -> f64 {
    let i = t.partition_point(|&s| s <= time).clamp(1, t.len() - 1);
    x[i - 1] + (x[i] - x[i - 1]) * (time - t[i - 1]) / (t[i] - t[i - 1])
}

/// Solves `goal` on the spec, asserts it was reached in at most `max_calls` plant
/// calls, and returns the action component `action`.
fn solve(spec_name: &str, goal: &[f64], action: &str, max_calls: u64) -> f64 {
    let s = spec(spec_name);
    let run = gdmi(&["check", s.to_str().unwrap()]);
    assert_eq!(run.status.code(), Some(0), "{}", text(&run.stderr));
    let goal = goal
        .iter()
        .map(|g| g.to_string())
        .collect::<Vec<_>>()
        .join(",");
    let run = gdmi(&[
        "solve",
        s.to_str().unwrap(),
        "--goal",
        &goal,
        "--format",
        "json",
        "--seed",
        "1",
    ]);
    let out = text(&run.stdout);
    assert_eq!(
        run.status.code(),
        Some(0),
        "{spec_name} goal {goal}:\n{out}\n{}",
        text(&run.stderr)
    );
    let v: Value = serde_json::from_str(&out).unwrap();
    let r = &v["results"][0];
    assert_eq!(r["reached"], json!(true), "{spec_name}: {out}");
    let calls = r["plant_calls"].as_u64().unwrap();
    assert!(calls <= max_calls, "{spec_name}: {calls} plant calls");
    let found = r["action"][action].as_f64().unwrap();
    eprintln!("{spec_name}: goal {goal} reached in {calls} plant calls, {action} = {found}");
    found
}

#[test]
fn vanderpol_mu_is_recovered_from_its_trace() {
    let mu = 1.7;
    let trace = truth("fmi2/VanDerPol.fmu", &format!("mu={mu}"), 2.5, 0.1);
    let (t, x0) = trace.series("x0");
    let goal = [at(&t, &x0, 1.0), at(&t, &x0, 2.0)];
    let found = solve("vanderpol_mu.yaml", &goal, "mu", 60);
    assert!((found - mu).abs() < 0.02, "mu {found}, truth {mu}");
}

#[test]
fn dahlquist_k_is_recovered_from_its_trace() {
    let k = 2.0;
    let trace = truth("fmi3/Dahlquist.fmu", &format!("k={k}"), 2.0, 0.1);
    let (t, x) = trace.series("x");
    let goal = [at(&t, &x, 1.0)];
    // Explicit Euler at 0.1 s: x(1) = (1 - 0.1 k)^10.
    assert!((goal[0] - 0.8f64.powi(10)).abs() < 1e-12, "{goal:?}");
    let found = solve("dahlquist_k.yaml", &goal, "k", 40);
    assert!((found - k).abs() < 0.02, "k {found}, truth {k}");
}

#[test]
fn bouncing_ball_e_is_recovered_from_its_trace() {
    let e = 0.75;
    let trace = truth("fmi2/BouncingBall.fmu", &format!("e={e}"), 1.5, 0.01);
    let (t, h) = trace.series("h");
    let rebound = t
        .iter()
        .zip(&h)
        .filter(|(s, _)| **s > 0.5 && **s < 1.5)
        .map(|(_, h)| *h)
        .fold(f64::MIN, f64::max);
    // About e² m (from 1 m; the FMU's event handling adds a little).
    assert!((rebound - e * e).abs() < 0.02, "rebound {rebound}");
    let found = solve("bouncing_ball_e.yaml", &[rebound], "e", 40);
    assert!((found - e).abs() < 0.005, "e {found}, truth {e}");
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
