//! Measured traces on the command line: the files `--trace` names (files, or folders of
//! them), and a folder of traces with their true faults for `evaluate --traces`.

use crate::resolve::AsIs;
use gdmi_diagnosis::Scenario;
use std::path::{Path, PathBuf};

/// The trace files `given` names: files as given, folders as the `.csv` files in them
/// but `faults.csv` (the true faults of `evaluate --traces`), sorted by name. A folder
/// without one is bad input.
pub(crate) fn files(given: &[PathBuf]) -> anyhow::Result<Vec<PathBuf>> {
    let mut out = vec![];
    for path in given {
        if !path.is_dir() {
            out.push(path.clone());
            continue;
        }
        let unreadable =
            |e: std::io::Error| AsIs(format!("{}: cannot read the folder: {e}", path.display()));
        let mut inside: Vec<_> = std::fs::read_dir(path)
            .map_err(unreadable)?
            .map(|e| e.map(|e| e.path()).map_err(unreadable))
            .collect::<Result<Vec<_>, _>>()?
            .into_iter()
            .filter(|p| {
                p.is_file()
                    && p.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv"))
                    && p.file_name().is_some_and(|n| {
                        !n.to_string_lossy()
                            .eq_ignore_ascii_case(gdmi_spec::FAULTS_FILE)
                    })
            })
            .collect();
        if inside.is_empty() {
            return Err(AsIs(format!(
                "{}: the folder holds no trace (no `.csv` file)",
                path.display()
            ))
            .into());
        }
        inside.sort();
        out.extend(inside);
    }
    Ok(out)
}

/// What an evaluation diagnoses.
pub enum Source<'a> {
    /// This many scenarios sampled from the prior of `--prior`.
    Sampled(usize),
    /// The traces in this folder, with their true faults (`faults.csv`).
    Traces(&'a Path),
}

/// The traces in `dir` read into symptoms, each with its true faults, in file order.
pub(crate) fn with_faults(
    spec: &gdmi_spec::Spec,
    dir: &Path,
) -> anyhow::Result<Vec<(Scenario, Vec<f64>)>> {
    if !dir.is_dir() {
        return Err(AsIs(format!(
            "{}: not a folder; --traces reads a folder of traces (`.csv` files) and their true faults (`{}` in it)",
            dir.display(),
            gdmi_spec::FAULTS_FILE
        ))
        .into());
    }
    let truth = dir.join(gdmi_spec::FAULTS_FILE);
    if !truth.is_file() {
        return Err(AsIs(format!(
            "{}: no such file; a folder of traces to evaluate holds the true faults of each trace there: a header `trace,<cause>,...` and a row per trace (its file name, the causes' values; a cause left out is healthy)",
            truth.display()
        ))
        .into());
    }
    let rows = gdmi_spec::read_faults(&truth, spec).map_err(|e| AsIs(e.to_string()))?;
    let files = files(&[dir.to_path_buf()])?;
    let name = |p: &Path| p.file_name().map(|n| n.to_string_lossy().into_owned());
    let present: std::collections::HashSet<String> = files.iter().filter_map(|f| name(f)).collect();
    if let Some(r) = rows.iter().find(|r| !present.contains(&r.trace)) {
        return Err(AsIs(format!(
            "{}:{}:1: no trace `{}` in {}",
            truth.display(),
            r.line,
            r.trace,
            dir.display()
        ))
        .into());
    }
    let by_name: std::collections::HashMap<&str, &gdmi_spec::TracedFaults> =
        rows.iter().map(|r| (r.trace.as_str(), r)).collect();
    let causes = spec.problem.actions.components();
    let mut cases = vec![];
    for f in &files {
        let Some(row) = name(f).and_then(|n| by_name.get(n.as_str()).copied()) else {
            return Err(AsIs(format!(
                "{}: the trace has no row in {} (its true faults)",
                f.display(),
                truth.display()
            ))
            .into());
        };
        let y = gdmi_spec::read_trace(f, spec).map_err(|e| AsIs(e.to_string()))?;
        let faulty = causes
            .iter()
            .zip(&row.causes)
            .enumerate()
            .filter(|(_, (c, &v))| v != gdmi_diagnosis::scenario::healthy(c))
            .map(|(i, _)| i)
            .collect();
        cases.push((
            Scenario {
                causes: row.causes.clone(),
                faulty,
            },
            y,
        ));
    }
    Ok(cases)
}
