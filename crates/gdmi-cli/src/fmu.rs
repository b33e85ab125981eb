//! `gdmi fmu info` and `gdmi fmu simulate`: what `fmpy info` and `fmpy simulate` do, for
//! co-simulation FMUs, through gdmi's own FMU layer.

use crate::cli::{FmuInfoArgs, FmuSimulateArgs};
use crate::output::{emit, write_atomic};
use gdmi_fmu::{settable, to_csv, Experiment, Fmu, Runner};
use std::fmt::Write as _;
use std::process::ExitCode;
use std::sync::Arc;

fn open(path: &std::path::Path) -> Result<Fmu, ExitCode> {
    Fmu::open(path).map_err(|e| {
        eprintln!("error: {e}");
        ExitCode::from(2)
    })
}

pub fn info(args: FmuInfoArgs) -> anyhow::Result<ExitCode> {
    let fmu = match open(&args.fmu) {
        Ok(f) => f,
        Err(code) => return Ok(code),
    };
    let d = &fmu.description;
    let de = d.default_experiment;
    let opt = |x: Option<f64>| x.map_or("-".to_string(), |v| v.to_string());
    let mut out = String::new();
    macro_rules! say {
        ($($t:tt)*) => { let _ = writeln!(out, $($t)*); };
    }
    say!("Model Info\n");
    say!("  FMI Version        {}", d.fmi_version_text);
    say!("  Interfaces         {}", d.interfaces().join(", "));
    say!("  Model Name         {}", d.model_name);
    say!(
        "  Description        {}",
        d.description.as_deref().unwrap_or("-")
    );
    say!(
        "  Generation Tool    {}",
        d.generation_tool.as_deref().unwrap_or("-")
    );
    say!("  Token / GUID       {}", d.token);
    say!(
        "  Platforms          {}",
        listing(&fmu.unpacked_dir().join("binaries"))
    );
    say!(
        "  Resources          {}",
        listing(&fmu.unpacked_dir().join("resources"))
    );
    say!(
        "  Default Experiment start {}, stop {}, step {}, tolerance {}",
        opt(de.start),
        opt(de.stop),
        opt(de.step),
        opt(de.tolerance)
    );
    say!("\nVariables\n");
    let rows: Vec<[String; 7]> = d
        .variables
        .iter()
        .map(|v| {
            [
                v.name.clone(),
                v.value_reference.to_string(),
                v.causality.clone(),
                v.variability.clone(),
                v.type_name.clone(),
                v.start.clone().unwrap_or_default(),
                v.unit.clone().unwrap_or_default(),
            ]
        })
        .collect();
    let header = [
        "Name",
        "VR",
        "Causality",
        "Variability",
        "Type",
        "Start",
        "Unit",
    ];
    let mut width: Vec<usize> = header.iter().map(|h| h.len()).collect();
    for r in &rows {
        for (w, c) in width.iter_mut().zip(r) {
            *w = (*w).max(c.chars().count());
        }
    }
    let line = |cells: &[String]| {
        let text: Vec<String> = cells
            .iter()
            .zip(&width)
            .map(|(c, w)| format!("{c:<w$}"))
            .collect();
        format!("  {}\n", text.join("  ").trim_end())
    };
    out.push_str(&line(&header.map(String::from)));
    for r in &rows {
        out.push_str(&line(r));
    }
    emit(&out)?;
    Ok(ExitCode::SUCCESS)
}

/// The entries of a folder of the unpacked FMU, sorted, or `-`.
fn listing(dir: &std::path::Path) -> String {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|entries| {
            entries
                .flatten()
                .map(|e| e.file_name().to_string_lossy().into_owned())
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    if names.is_empty() {
        "-".into()
    } else {
        names.join(", ")
    }
}

pub fn simulate(args: FmuSimulateArgs) -> anyhow::Result<ExitCode> {
    let fmu = match open(&args.fmu) {
        Ok(f) => Arc::new(f),
        Err(code) => return Ok(code),
    };
    let d = &fmu.description;
    let bad = |message: String| {
        eprintln!("error: {message}");
        Ok(ExitCode::from(2))
    };
    let mut start_values = vec![];
    for sv in &args.start_values {
        let Some((name, value)) = sv.split_once('=') else {
            return bad(format!("--start-values `{sv}`: expected NAME=VALUE"));
        };
        let value = match value.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => v,
            _ => {
                return bad(format!(
                    "--start-values `{sv}`: `{value}` is not a finite number"
                ))
            }
        };
        match settable(d, name.trim()) {
            Ok(v) => start_values.push((v.value_reference, value)),
            Err(e) => return bad(format!("--start-values `{sv}`: {e}")),
        }
    }
    let experiment =
        match Experiment::with_defaults(d, args.start_time, args.stop_time, args.output_interval) {
            Ok(e) => e,
            Err(e) => return bad(e),
        };
    if let Err(w) = experiment.check_step(d) {
        eprintln!("warning: {w}");
    }
    let outputs: Vec<_> = d
        .variables
        .iter()
        .filter(|v| v.causality == "output" && v.is_real())
        .collect();
    let record: Vec<u32> = outputs.iter().map(|v| v.value_reference).collect();
    let names: Vec<&str> = outputs.iter().map(|v| v.name.as_str()).collect();
    let trace = match Runner::new(fmu.clone()).run(&experiment, &start_values, &record, None) {
        Ok(t) => t,
        Err(e) => {
            eprintln!(
                "error: the simulation of {} failed: {e}",
                args.fmu.display()
            );
            return Ok(ExitCode::from(1));
        }
    };
    let csv = to_csv(&trace, &names);
    match &args.output {
        Some(path) => write_atomic(path, csv.as_bytes())?,
        None => emit(&csv)?,
    }
    Ok(ExitCode::SUCCESS)
}
