//! Running the FMI project's Reference FMUs through gdmi and FMPy alike: the specs under
//! `tests/reference/`, the FMUs FMPy can simulate, one [`Run`] given the same way to
//! both, and [`agree`], which runs a batch of them and asserts the CSVs are the same.

use super::csv::{assert_same, read_csv, Csv};
use super::{fmpy_python, reference, text};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

pub fn spec(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/reference")
        .join(name)
}

pub fn gdmi(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_gdmi"))
        .args(args)
        .output()
        .expect("gdmi runs")
}

/// The Reference FMUs FMPy can simulate (all but fmi3 Clocks and Roberts).
pub const SIMULATED: [&str; 13] = [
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
pub struct Run {
    pub fmu: &'static str,
    /// (name, value as text: numbers, `true`/`false`, arrays space-separated).
    pub start_values: &'static [(&'static str, &'static str)],
    pub start: Option<f64>,
    pub stop: Option<f64>,
    pub interval: Option<f64>,
    pub outputs: &'static [&'static str],
    /// An input file's text, in FMPy's CSV format.
    pub input: Option<String>,
}

impl Run {
    pub fn of(fmu: &'static str) -> Run {
        Run {
            fmu,
            ..Run::default()
        }
    }

    pub fn label(&self) -> String {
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
    pub fn gdmi_args(&self, out: &Path, input: &Path) -> Vec<String> {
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
    pub fn fmpy_settings(&self, input: &Path) -> Value {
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
pub const FMPY_SIMULATE: &str = r#"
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
/// Runs every case through gdmi and FMPy (one Python for them all), asserts each pair
/// agrees, and prints the largest relative difference per case; returns gdmi's CSVs.
pub fn agree(cases: &[Run]) -> Vec<Csv> {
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
