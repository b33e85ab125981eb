//! The true faults of a folder of measured traces, for `gdmi evaluate --traces DIR`: a
//! CSV file (`faults.csv`) with a header `trace,<cause>,...` and one row per trace — its
//! file name, then the value of each cause named in the header (in the cause's unit, as
//! the spec's actions); a cause the header leaves out is healthy in every trace. Errors
//! name the file, the line and column, and what was expected.

use crate::error::SpecError;
use crate::trace::{split, unquote};
use crate::Spec;
use std::path::Path;

/// The name of the true-faults file in a folder of traces.
pub const FAULTS_FILE: &str = "faults.csv";

/// One traced run's true faults: the trace's file name, the line of its row, and every
/// cause's value in the order of the spec's actions.
#[derive(Debug, Clone, PartialEq)]
pub struct TracedFaults {
    pub trace: String,
    pub line: usize,
    pub causes: Vec<f64>,
}

/// The rows of the true-faults file `path` for `spec`'s causes.
pub fn read_faults(path: &Path, spec: &Spec) -> Result<Vec<TracedFaults>, SpecError> {
    let err = |position: Option<(usize, usize)>, message: String| SpecError {
        file: path.to_path_buf(),
        position,
        field: String::new(),
        message,
    };
    let causes = spec.problem.actions.components();
    let names: Vec<&str> = causes.iter().map(|c| c.name.as_str()).collect();
    let text = crate::yaml::read_file(path, "true-faults file").map_err(|(at, m)| err(at, m))?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l))
        .filter(|(_, l)| !l.trim().is_empty());
    let expected = format!(
        "a header `trace,<cause>,...` (causes: {}) and a row per trace: its file name and the causes' values",
        names.join(", ")
    );
    let Some((head, header)) = lines.next() else {
        return Err(err(
            Some((1, 1)),
            format!("the file is empty; expected {expected}"),
        ));
    };
    let fields = split(header);
    if unquote(fields[0].1) != "trace" {
        return Err(err(
            Some((head, 1)),
            format!(
                "the first column is `{}`; expected {expected}",
                unquote(fields[0].1)
            ),
        ));
    }
    let mut columns: Vec<usize> = vec![];
    for &(col, f) in &fields[1..] {
        let name = unquote(f);
        let Some(i) = names.iter().position(|n| *n == name) else {
            return Err(err(
                Some((head, col)),
                format!(
                    "`{name}` is not a cause of {}; expected one of {}",
                    spec.path.display(),
                    names.join(", ")
                ),
            ));
        };
        if columns.contains(&i) {
            return Err(err(Some((head, col)), format!("`{name}` is named twice")));
        }
        columns.push(i);
    }
    let healthy: Vec<f64> = gdmi_diagnosis::scenario::nominal(causes);
    let mut rows: Vec<TracedFaults> = vec![];
    let mut seen: std::collections::HashMap<String, usize> = Default::default();
    for (line, l) in lines {
        let fields = split(l);
        if fields.len() != columns.len() + 1 {
            return Err(err(
                Some((line, 1)),
                format!(
                    "{} fields in a row under a header of {} columns",
                    fields.len(),
                    columns.len() + 1
                ),
            ));
        }
        let trace = unquote(fields[0].1);
        if let Some(first) = seen.insert(trace.clone(), line) {
            return Err(err(
                Some((line, 1)),
                format!("`{trace}` has a row already (line {first})"),
            ));
        }
        let mut values = healthy.clone();
        for (&(col, f), &i) in fields[1..].iter().zip(&columns) {
            let c = &causes[i];
            let s = unquote(f);
            match s.parse::<f64>() {
                Ok(v) if v.is_finite() && v >= c.lo && v <= c.hi => values[i] = v,
                _ => {
                    return Err(err(
                        Some((line, col)),
                        format!(
                            "`{}`: expected a value in its range [{}, {}], found `{s}`",
                            c.name, c.lo, c.hi
                        ),
                    ))
                }
            }
        }
        rows.push(TracedFaults {
            trace,
            line,
            causes: values,
        });
    }
    Ok(rows)
}
