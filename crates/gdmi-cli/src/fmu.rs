//! `gdmi fmu info` and `gdmi fmu simulate`: what `fmpy info` and `fmpy simulate` do, for
//! co-simulation FMUs, through gdmi's own FMU layer.

use crate::cli::{FmuInfoArgs, FmuSimulateArgs};
use crate::output::{emit, write_atomic};
use gdmi_fmu::{
    to_csv, Experiment, ExperimentError, Fmu, Input, Recording, ResetPolicy, Runner, Setup,
    StartValue,
};
use std::fmt::Write as _;
use std::process::ExitCode;
use std::sync::Arc;

fn open(path: &std::path::Path) -> Result<Fmu, ExitCode> {
    Fmu::open(path).map_err(|e| {
        eprintln!("error: {e}{}", gdmi_spec::missing_fmu_hint(path));
        ExitCode::from(2)
    })
}

pub fn info(args: FmuInfoArgs) -> anyhow::Result<ExitCode> {
    let unpacked = match gdmi_fmu::Unpacked::new(&args.fmu) {
        Ok(u) => u,
        Err(e) => {
            eprintln!("error: {e}{}", gdmi_spec::missing_fmu_hint(&args.fmu));
            return Ok(ExitCode::from(2));
        }
    };
    // A co-simulation FMU is opened for real, from the folder just unpacked: its library
    // loaded and checked (exit 2 when that fails); another FMU is described from its
    // model description alone.
    let description = unpacked.description.clone();
    // The same folder whether the FMU is loaded from it (which then owns it) or not.
    let dir = unpacked.dir().to_path_buf();
    let (fmu, _unpacked) = if description.co_simulation.is_some() {
        match Fmu::load(&args.fmu, unpacked) {
            Ok(f) => (Some(f), None),
            Err(e) => {
                eprintln!("error: {e}");
                return Ok(ExitCode::from(2));
            }
        }
    } else {
        (None, Some(unpacked))
    };
    let d = &description;
    let dir = dir.as_path();
    let de = d.default_experiment;
    let mut out = String::new();
    macro_rules! say {
        ($($t:tt)*) => { let _ = writeln!(out, $($t)*); };
    }
    let sources = dir.join("sources");
    let mut platforms: Vec<String> = vec![];
    if sources.is_dir() {
        platforms.push("c-code".into());
    }
    platforms.extend(
        listing(&dir.join("binaries"))
            .split(", ")
            .filter(|p| *p != "-")
            .map(|p| fmpy_platform(p).to_string()),
    );
    // FMPy's wording, which names model exchange and co-simulation only.
    let fmi_type: Vec<&str> = [
        (d.model_exchange.is_some(), "Model Exchange"),
        (d.co_simulation.is_some(), "Co-Simulation"),
    ]
    .iter()
    .filter(|(has, _)| *has)
    .map(|(_, n)| *n)
    .collect();
    say!("Model Info\n");
    say!("  FMI Version        {}", d.fmi_version_text);
    say!("  FMI Type           {}", fmi_type.join(", "));
    say!("  Model Name         {}", d.model_name);
    say!(
        "  Description        {}",
        d.description.as_deref().unwrap_or("-")
    );
    say!("  Platforms          {}", platforms.join(", "));
    say!("  Continuous States  {}", d.continuous_states());
    say!("  Event Indicators   {}", d.event_indicators);
    say!("  Variables          {}", d.variables.len());
    say!(
        "  Generation Tool    {}",
        d.generation_tool.as_deref().unwrap_or("-")
    );
    say!(
        "  Generation Date    {}",
        d.generation_date.as_deref().unwrap_or("-")
    );
    say!("  Interfaces         {}", d.interfaces().join(", "));
    say!("  Token / GUID       {}", d.token);
    match &fmu {
        Some(fmu) => {
            say!(
                "  Binary             {} ({})",
                fmu.binary.relative.display(),
                if fmu.binary.missing.is_empty() {
                    "every FMI function gdmi may call is there".to_string()
                } else {
                    format!(
                        "lacks {}",
                        fmu.binary
                            .missing
                            .iter()
                            .copied()
                            .collect::<Vec<_>>()
                            .join(", ")
                    )
                }
            );
        }
        None => {
            say!("  Binary             - (no co-simulation interface: gdmi cannot run it)");
        }
    }
    say!("  Resources          {}", listing(&dir.join("resources")));
    say!("\nDefault Experiment\n");
    for (label, x) in [
        ("Start Time", de.start),
        ("Stop Time", de.stop),
        ("Step Size", de.step),
        ("Tolerance", de.tolerance),
    ] {
        if let Some(x) = x {
            say!("  {label:<18} {x}");
        }
    }
    if let Some(h) = d.fixed_internal_step {
        say!("  {:<18} {h}", "Fixed Step Size");
    }
    for w in &d.warnings {
        say!("\nwarning: modelDescription.xml {w}");
    }
    say!("\nVariables\n");
    let rows: Vec<[String; 9]> = d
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
                v.min.map_or_else(String::new, |m| m.to_string()),
                v.max.map_or_else(String::new, |m| m.to_string()),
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
        "Min",
        "Max",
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

/// FMPy's name of a platform folder (FMI 3.0's `x86_64-linux` is its `linux64`).
fn fmpy_platform(folder: &str) -> &str {
    match folder {
        "x86_64-linux" => "linux64",
        "x86-linux" => "linux32",
        "x86_64-windows" => "win64",
        "x86-windows" => "win32",
        "x86_64-darwin" => "darwin64",
        other => other,
    }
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
    for w in &d.warnings {
        eprintln!("warning: {}: modelDescription.xml {w}", args.fmu.display());
    }
    let mut start_values = vec![];
    for sv in &args.start_values {
        let Some((name, value)) = sv.split_once('=') else {
            return bad(format!("--start-values `{sv}`: expected NAME=VALUE"));
        };
        match StartValue::parse(d, name.trim(), value.trim()) {
            Ok(v) => start_values.push(v),
            Err(e) => return bad(format!("--start-values `{sv}`: {e}")),
        }
    }
    // Each error of the run's times at the flag that caused it, or at the FMU when its
    // default experiment did.
    let fmu_name = args.fmu.display().to_string();
    let flag_or_fmu = |given: &[(bool, &str)]| {
        given
            .iter()
            .find(|(g, _)| *g)
            .map_or(fmu_name.clone(), |(_, flag)| flag.to_string())
    };
    let interval = (args.output_interval.is_some(), "--output-interval");
    let stop = (args.stop_time.is_some(), "--stop-time");
    let start = (args.start_time.is_some(), "--start-time");
    let experiment =
        match Experiment::with_defaults(d, args.start_time, args.stop_time, args.output_interval) {
            Ok(e) => e,
            Err(e @ (ExperimentError::Times { .. } | ExperimentError::FarTimes { .. })) => {
                return bad(format!("{}: {e}", flag_or_fmu(&[stop, start])))
            }
            Err(e @ ExperimentError::DeclaredStep { .. }) => {
                return bad(format!("{fmu_name}: {e} with --output-interval"))
            }
            Err(e) => return bad(format!("{}: {e}", flag_or_fmu(&[interval]))),
        };
    if let Err(w) = experiment.check_step(d) {
        eprintln!("warning: {w}");
    }
    if let Err(e) = experiment.check_effort(d) {
        return bad(format!("{}: {e}", flag_or_fmu(&[stop])));
    }
    let recording = match Recording::new(d, args.output_variables.as_deref()) {
        Ok(r) => r,
        Err(e) => return bad(format!("--output-variables: {e}")),
    };
    // Before any step: a run too large to hold or to wait for.
    if let Err(e) = experiment.check_size(recording.per_row()) {
        return bad(format!("{}: {e}", flag_or_fmu(&[interval, stop])));
    }
    if recording.columns.is_empty() {
        return bad(format!(
            "{}: nothing would be recorded: the FMU declares no output, no continuous state, and none of its first variables is a number FMPy records; name variables with --output-variables",
            args.fmu.display()
        ));
    }
    if let Some(f) = recording.missing_getter(&fmu) {
        return bad(format!(
            "{}: the library has no {f}, which the recorded variables need",
            args.fmu.display()
        ));
    }
    let input = match &args.input_file {
        None => None,
        Some(path) => {
            let text = match std::fs::read_to_string(path) {
                Ok(t) => t,
                Err(e) => return bad(format!("{}: cannot read: {e}", path.display())),
            };
            match Input::parse(&text, d) {
                Ok(i) => {
                    for m in &i.missing {
                        eprintln!(
                            "warning: {}: no column for input `{m}`; it keeps its start value",
                            path.display()
                        );
                    }
                    Some(i)
                }
                Err(e) => return bad(format!("{}:{e}", path.display())),
            }
        }
    };
    if !args.in_process {
        // Everything is checked: the run itself goes to a child process, which links to
        // the folder this process unpacked the FMU in.
        return crate::fmu_isolated::simulate(&args, &fmu);
    }
    let mut runner = Runner::with_policy(fmu.clone(), ResetPolicy::Fresh);
    let trace = match runner.run_setup(&Setup {
        experiment: &experiment,
        start_values: &start_values,
        schedules: &[],
        input: input.as_ref(),
        recording: &recording,
        limit: args.timeout.map(std::time::Duration::from_secs_f64),
    }) {
        Ok(t) => t,
        Err(e) => {
            eprintln!(
                "error: the simulation of {} failed: {e}",
                args.fmu.display()
            );
            return Ok(ExitCode::from(1));
        }
    };
    let csv = to_csv(&trace, &recording.columns);
    match args.result_file.as_ref().or(args.output.as_ref()) {
        Some(path) => write_atomic(path, csv.as_bytes())?,
        None => emit(&csv)?,
    }
    Ok(ExitCode::SUCCESS)
}
