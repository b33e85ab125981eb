//! Files of observed symptoms for `gdmi diagnose`: named components in YAML, JSON or CSV.
//!
//! - YAML or JSON: one mapping, `{h1: 26.1, h2: 14.9, ...}` (JSON is read as YAML).
//! - CSV: a header row of names and one row of values, or one `name,value` row per
//!   symptom (an optional `name,value` header first).
//!
//! Every goal component of the spec must be given once, and nothing else; errors name
//! the file, the line and column, and what was expected.

use crate::error::{FieldPath, SpecError};
use crate::Spec;
use std::collections::BTreeMap;
use std::path::Path;

/// The symptoms in `path`, in the order of the spec's goal components.
pub fn read_symptoms(path: &Path, spec: &Spec) -> Result<Vec<f64>, SpecError> {
    let err = |position: Option<(usize, usize)>, field: &str, message: String| SpecError {
        file: path.to_path_buf(),
        position,
        field: field.to_string(),
        message,
    };
    let text = crate::yaml::read_file(path, "symptoms").map_err(|(at, m)| err(at, "", m))?;
    // A byte-order mark (spreadsheets write one) is no part of the first name.
    let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
    let names = spec.goal_names();
    let csv = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("csv"));
    // name -> (value, place)
    let mut given: Given = vec![];
    if csv {
        given = read_csv(text).map_err(|(line, m)| err(Some((line, 1)), "", m))?;
    } else {
        let (map, locator): (BTreeMap<String, f64>, crate::yaml::Locator) =
            crate::yaml::read(path, text)?;
        for (k, v) in map {
            let at = locator.key_position(&FieldPath::root().key(&k));
            given.push((k, v, at));
        }
    }
    for (i, (k, v, at)) in given.iter().enumerate() {
        if !names.contains(&k.as_str()) {
            return Err(err(
                *at,
                k,
                format!(
                    "`{k}` is not a symptom of this spec; expected {}",
                    names.join(", ")
                ),
            ));
        }
        if given[..i].iter().any(|g| g.0 == *k) {
            return Err(err(*at, k, format!("the symptom `{k}` is given twice")));
        }
        if !v.is_finite() {
            return Err(err(*at, k, format!("expected a finite number, found {v}")));
        }
        let i = names.iter().position(|n| n == k).unwrap_or_default();
        plausible(*v, &spec.problem.goal[i].component).map_err(|m| err(*at, k, m.0))?;
    }
    names
        .iter()
        .map(|n| {
            given
                .iter()
                .find(|g| g.0 == *n)
                .map(|g| g.1)
                .ok_or_else(|| {
                    err(
                        None,
                        n,
                        format!(
                            "missing symptom `{n}`; the spec's symptoms are {}",
                            names.join(", ")
                        ),
                    )
                })
        })
        .collect()
}

type Given = Vec<(String, f64, Option<(usize, usize)>)>;

/// How many widths of its range a symptom may lie outside the range and still be read
/// as a measurement of the machine.
pub const FAR_OUTSIDE: f64 = 1000.0;

/// Why a symptom's value cannot be diagnosed: what is wrong with it.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub(crate) struct Implausible(pub String);

impl From<Implausible> for String {
    fn from(e: Implausible) -> String {
        e.0
    }
}

/// `Err` when `value` lies more than [`FAR_OUTSIDE`] widths of the range from the
/// symptom's range: no sensor of this machine reads that, and the diagnoser's numbers
/// would overflow on it.
pub(crate) fn plausible(value: f64, c: &gdmi_core::Component) -> Result<(), Implausible> {
    let width = (c.hi - c.lo).abs().max(f64::MIN_POSITIVE);
    let off = if value < c.lo {
        c.lo - value
    } else if value > c.hi {
        value - c.hi
    } else {
        0.0
    };
    if off / width <= FAR_OUTSIDE {
        return Ok(());
    }
    Err(Implausible(format!(
        "{value} is far outside the symptom's range [{}, {}] (more than {FAR_OUTSIDE} times its width away): not a reading of this machine",
        c.lo, c.hi
    )))
}

/// Reads either CSV layout; an error is `(line, message)`.
fn read_csv(text: &str) -> Result<Given, (usize, String)> {
    let rows: Vec<(usize, Vec<String>)> = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| (i + 1, split(l)))
        .collect();
    let number = |line: usize, s: &str| -> Result<f64, (usize, String)> {
        s.parse::<f64>()
            .map_err(|_| (line, format!("expected a number, found `{s}`")))
    };
    let Some((first_line, first)) = rows.first() else {
        return Err((
            1,
            "the file is empty; expected symptom names and values".into(),
        ));
    };
    if first.len() == 1 && first[0].contains(';') {
        return Err((
            *first_line,
            "the fields are separated by `;`: gdmi reads comma-separated values (`name,value`, decimals with a point)".into(),
        ));
    }
    if let Some((line, r)) = rows
        .iter()
        .find(|(_, r)| r.len() == 1 && r[0].contains('\t'))
    {
        return Err((
            *line,
            format!(
                "the fields are separated by tabs: gdmi reads comma-separated values (found `{}`)",
                r[0].replace('\t', "\\t")
            ),
        ));
    }
    let header_pair = first
        .iter()
        .map(|f| f.to_lowercase())
        .eq(["name".to_string(), "value".to_string()]);
    // `name,value` rows when the header says so or the first row ends in a number.
    let pairs = header_pair || (first.len() == 2 && first[1].parse::<f64>().is_ok());
    if pairs {
        // One `name,value` row per symptom.
        let body = if header_pair { &rows[1..] } else { &rows[..] };
        return body
            .iter()
            .map(|(line, r)| match r.as_slice() {
                [name, value] => Ok((name.clone(), number(*line, value)?, Some((*line, 1)))),
                _ => Err((
                    *line,
                    format!("expected `name,value`, found {} fields", r.len()),
                )),
            })
            .collect();
    }
    // A header of names, then one row of values.
    if rows.len() != 2 {
        return Err((
            rows.get(2).map_or(*first_line, |r| r.0),
            format!(
                "expected a header row of symptom names and one row of values, found {} rows",
                rows.len()
            ),
        ));
    }
    let (line, values) = &rows[1];
    if values.len() != first.len() {
        return Err((
            *line,
            format!("{} values for {} names", values.len(), first.len()),
        ));
    }
    first
        .iter()
        .zip(values)
        .map(|(n, v)| Ok((n.clone(), number(*line, v)?, Some((*line, 1)))))
        .collect()
}

/// The fields of a CSV line (double quotes around a field are removed).
fn split(line: &str) -> Vec<String> {
    line.split(',')
        .map(|f| f.trim().trim_matches('"').to_string())
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const SPEC: &str = "plant: {kind: arm, links: [1.0, 0.5]}\nactions:\n  - {name: q1, range: [-pi, pi]}\n  - {name: q2, range: [-pi, pi]}\ngoal:\n  - {name: x, range: [-1.5, 1.5], tolerance: 0.01, noise: 0.01}\n  - {name: y, range: [-1.5, 1.5], tolerance: 0.01, noise: 0.01}\ndiagnosis: {scenarios: 10}\n";

    fn read(name: &str, text: &str) -> Result<Vec<f64>, SpecError> {
        let dir = tempfile::tempdir().unwrap();
        let spec = crate::load_str(&dir.path().join("s.yaml"), SPEC).unwrap();
        let path = dir.path().join(name);
        std::fs::write(&path, text).unwrap();
        read_symptoms(&path, &spec)
    }

    #[test]
    fn every_layout_reads_the_same_symptoms() {
        for (name, text) in [
            ("a.yaml", "y: 0.25\nx: 1.5\n"),
            ("a.json", "{\"x\": 1.5, \"y\": 0.25}"),
            ("a.csv", "x,y\n1.5,0.25\n"),
            ("b.csv", "name,value\ny,0.25\nx,1.5\n"),
            ("c.csv", "x,1.5\ny,0.25\n"),
        ] {
            assert_eq!(read(name, text).unwrap(), vec![1.5, 0.25], "{name}");
        }
    }

    #[test]
    fn bad_symptom_files_say_where_and_what() {
        let e = read("a.yaml", "x: 1.5\nz: 2\n").unwrap_err().to_string();
        assert!(
            e.contains("a.yaml:2:1") && e.contains("`z` is not a symptom") && e.contains("x, y"),
            "{e}"
        );
        let e = read("a.yaml", "x: 1.5\n").unwrap_err().to_string();
        assert!(e.contains("missing symptom `y`"), "{e}");
        let e = read("a.csv", "x,y\n1.5,abc\n").unwrap_err().to_string();
        assert!(
            e.contains("a.csv:2:1") && e.contains("expected a number, found `abc`"),
            "{e}"
        );
        let e = read("a.csv", "x,y\n1,2\n3,4\n").unwrap_err().to_string();
        assert!(
            e.contains("a.csv:3:1") && e.contains("one row of values"),
            "{e}"
        );
        let e = read("a.yaml", "x: [1\n").unwrap_err().to_string();
        assert!(e.contains("a.yaml:"), "{e}");
        let e = read("a.csv", "x,.nan\ny,1\n").unwrap_err().to_string();
        assert!(
            e.contains("finite") || e.contains("expected a number"),
            "{e}"
        );
    }
}
