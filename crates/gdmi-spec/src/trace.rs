//! Measured traces for `gdmi diagnose --trace`: a run of the machine as a CSV file in
//! FMPy's layout (`"time","y1","y2",...`, one row per recorded time), read into the
//! spec's symptoms with the spec's own feature definitions.
//!
//! The trace must be recorded on the spec's time grid — from its start to its stop
//! time, one row every communication step — since the symptoms' noise is declared for
//! that sampling and the windows for that run. A logger's jitter of up to
//! [`GRID_JITTER`] of a step is accepted; the features read the trace at its own times.
//! Columns the symptoms do not read are ignored (they may hold anything: an FMU's
//! Boolean output as `True`/`False`, a text column). Errors name the file, the line and
//! column, and what was expected.

use crate::error::SpecError;
use crate::plants::TraceReading;
use crate::Spec;
use std::path::Path;

/// How far a row's time may lie from the grid's, as a fraction of the communication
/// step.
pub const GRID_JITTER: f64 = 0.01;

/// The spec's symptoms read off the trace in `path`, in the order of its goal
/// components.
pub fn read_trace(path: &Path, spec: &Spec) -> Result<Vec<f64>, SpecError> {
    let err = |position: Option<(usize, usize)>, field: &str, message: String| SpecError {
        file: path.to_path_buf(),
        position,
        field: field.to_string(),
        message,
    };
    let Some(reading) = spec.plant.trace_reading() else {
        return Err(err(
            None,
            "",
            format!(
                "{} reads its symptoms off no recorded run (its plant computes them whole): give the symptoms themselves with --symptoms",
                spec.path.display()
            ),
        ));
    };
    let text = crate::yaml::read_file(path, "trace").map_err(|(at, m)| err(at, "", m))?;
    let table = Table::parse(&text).map_err(|(at, m)| err(Some(at), "", m))?;
    let symptoms = table
        .symptoms(&reading)
        .map_err(|(at, m)| err(Some(at), "", m))?;
    for ((v, g), (signal, _)) in symptoms
        .iter()
        .zip(&spec.problem.goal)
        .zip(&reading.symptoms)
    {
        let name = &g.component.name;
        if !v.is_finite() {
            return Err(err(
                None,
                name,
                format!("symptom `{name}` of signal `{signal}` is {v}: not a number to diagnose"),
            ));
        }
        crate::symptoms::plausible(*v, &g.component)
            .map_err(|m| err(None, name, format!("symptom `{name}` (of `{signal}`): {m}")))?;
    }
    Ok(symptoms)
}

/// A trace's columns: the header's names, and per row its line and values.
#[derive(Debug)]
struct Table {
    names: Vec<String>,
    /// Where each name stands, `(line, column)`.
    places: Vec<(usize, usize)>,
    /// `(line, cells)`, the first the time (a number: checked when read); the others read
    /// only where a symptom reads their column (an FMU's Boolean or String output beside
    /// them is no error).
    rows: Vec<(usize, Vec<Cell>)>,
}

type Place = (usize, usize);
/// A cell: its number, or where it is and why it is none.
type Cell = Result<f64, (Place, String)>;

impl Table {
    fn parse(text: &str) -> Result<Table, (Place, String)> {
        // A byte-order mark (a spreadsheet's export) is no part of the first name.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l))
            .filter(|(_, l)| !l.trim().is_empty());
        let Some((head_line, header)) = lines.next() else {
            return Err((
                (1, 1),
                "the file is empty; expected a header \"time\",\"<signal>\",... and a row per recorded time (FMPy's CSV layout)".into(),
            ));
        };
        if !header.contains(',') && (header.contains(';') || header.contains('\t')) {
            return Err((
                (head_line, 1),
                "the fields are separated by `;` or tabs: a trace is comma-separated (FMPy's CSV layout, decimals with a point)".into(),
            ));
        }
        let fields = split(header);
        let names: Vec<String> = fields.iter().map(|(_, f)| unquote(f)).collect();
        let places: Vec<Place> = fields.iter().map(|&(c, _)| (head_line, c)).collect();
        if names[0] != "time" {
            return Err((
                places[0],
                format!(
                    "the first column is `{}`; a trace starts with `time` (FMPy's CSV layout)",
                    names[0]
                ),
            ));
        }
        let mut rows = vec![];
        for (line, l) in lines {
            let fields = split(l);
            if fields.len() != names.len() {
                return Err((
                    (line, 1),
                    format!(
                        "{} fields in a row under a header of {} columns",
                        fields.len(),
                        names.len()
                    ),
                ));
            }
            let cells: Vec<Cell> = fields
                .iter()
                .zip(&names)
                .map(|((col, f), name)| {
                    let s = unquote(f);
                    match s.parse::<f64>() {
                        Ok(v) if v.is_finite() => Ok(v),
                        _ => Err((
                            (line, *col),
                            format!("`{name}`: expected a finite number, found `{s}`"),
                        )),
                    }
                })
                .collect();
            cells[0].clone()?;
            rows.push((line, cells));
        }
        Ok(Table {
            names,
            places,
            rows,
        })
    }

    /// The symptoms `reading` reads off this trace, once its columns are found and its
    /// times checked against the reading's grid.
    fn symptoms(&self, reading: &TraceReading) -> Result<Vec<f64>, (Place, String)> {
        let time: Vec<f64> = self
            .rows
            .iter()
            .map(|(_, v)| v[0].clone())
            .collect::<Result<_, _>>()?;
        let mut columns: Vec<(&str, Vec<f64>)> = vec![];
        for (signal, _) in &reading.symptoms {
            if columns.iter().any(|(n, _)| n == signal) {
                continue;
            }
            let found: Vec<usize> = (1..self.names.len())
                .filter(|&i| self.names[i] == *signal)
                .collect();
            match found.as_slice() {
                [i] => {
                    let column = self.rows.iter().map(|(_, v)| v[*i].clone());
                    columns.push((signal, column.collect::<Result<_, _>>()?));
                }
                [] => {
                    let mut wanted: Vec<&str> = vec![];
                    for (s, _) in &reading.symptoms {
                        if !wanted.contains(&s.as_str()) {
                            wanted.push(s);
                        }
                    }
                    return Err((
                        (self.places[0].0, 1),
                        format!(
                            "no column `{signal}`; the symptoms read {}, the trace has {}",
                            wanted.join(", "),
                            self.names[1..].join(", ")
                        ),
                    ));
                }
                [_, second, ..] => {
                    return Err((
                        self.places[*second],
                        format!("the column `{signal}` is given twice"),
                    ))
                }
            }
        }
        self.check_grid(&time, reading)?;
        Ok(reading
            .symptoms
            .iter()
            .map(|(signal, feature)| {
                let x = &columns
                    .iter()
                    .find(|(n, _)| n == signal)
                    .expect("read above")
                    .1;
                feature.of(&time, x)
            })
            .collect())
    }

    /// Every row at its grid time (within [`GRID_JITTER`] of a step), and a row for each
    /// of the grid's times.
    fn check_grid(&self, time: &[f64], r: &TraceReading) -> Result<(), (Place, String)> {
        let grid = r.times(self.rows.len() + 1);
        let steps = if grid.len() > self.rows.len() {
            // At least one more than the trace has: how many is for the message alone.
            (((r.stop - r.start) / r.step) * (1.0 - 1e-9)).ceil() as usize
        } else {
            grid.len() - 1
        };
        let say = format!(
            "the spec's run is recorded every {} s from {} to {} s ({} rows)",
            r.step,
            r.start,
            r.stop,
            steps + 1
        );
        let jitter = GRID_JITTER * r.step;
        for (i, ((line, _), &t)) in self.rows.iter().zip(time).enumerate() {
            if i >= grid.len() {
                return Err((
                    (*line, 1),
                    format!("time {t} s is past the run's end: {say}"),
                ));
            }
            if (t - grid[i]).abs() > jitter {
                return Err((
                    (*line, 1),
                    format!(
                        "time {t} s where the grid has {} s: {say}; a row's time may differ from the grid's by {}% of a step",
                        grid[i],
                        GRID_JITTER * 100.0
                    ),
                ));
            }
        }
        if self.rows.len() < grid.len() {
            let (line, last) = self
                .rows
                .last()
                .map_or((self.places[0].0, "no row".to_string()), |(l, _)| {
                    (*l, format!("{} s", time[time.len() - 1]))
                });
            return Err(((line, 1), format!("the trace ends at {last}: {say}")));
        }
        Ok(())
    }
}

/// A CSV line's fields with the 1-based column each starts at; commas within double
/// quotes are part of the field.
pub(crate) fn split(line: &str) -> Vec<(usize, &str)> {
    let mut out = vec![];
    let (mut start, mut col, mut quoted) = (0, 1, false);
    let mut start_col = 1;
    for (i, c) in line.char_indices() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => {
                out.push((start_col, &line[start..i]));
                start = i + 1;
                start_col = col + 1;
            }
            _ => {}
        }
        col += 1;
    }
    out.push((start_col, &line[start..]));
    out
}

/// A field without its blanks and surrounding double quotes (`""` inside is one `"`).
pub(crate) fn unquote(field: &str) -> String {
    let f = field.trim();
    match f.strip_prefix('"').and_then(|f| f.strip_suffix('"')) {
        Some(inner) => inner.replace("\"\"", "\""),
        None => f.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gdmi_core::features::{Feature, Window};

    fn reading() -> TraceReading {
        TraceReading {
            start: 0.0,
            stop: 2.0,
            step: 0.5,
            symptoms: vec![
                ("y".into(), Feature::Final),
                (
                    "x".into(),
                    Feature::Mean(Window {
                        from: Some(0.0),
                        to: Some(1.0),
                    }),
                ),
                ("y".into(), Feature::At(0.25)),
            ],
        }
    }

    fn symptoms(text: &str) -> Result<Vec<f64>, (Place, String)> {
        Table::parse(text)?.symptoms(&reading())
    }

    #[test]
    fn features_are_read_off_the_named_columns_at_the_traces_own_times() {
        let text =
            "\"time\",\"x\",\"other\",\"y\"\n0,0,9,1\n0.5,1,9,3\n1.0,2,9,5\n1.5,3,9,7\n2,4,9,9\n";
        assert_eq!(symptoms(text).unwrap(), vec![9.0, 1.0, 2.0]);
        // A logger's jitter within 1 % of a step is accepted, and read at its times.
        let text = "time,x,y\n0,0,1\n0.504,1,3\n1.0,2,5\n1.5,3,7\n2,4,9\n";
        assert!(symptoms(text).is_ok());
    }

    #[test]
    fn a_trace_off_the_grid_or_short_of_it_says_where() {
        let (at, m) = symptoms("time,x,y\n0,0,1\n0.6,1,3\n").unwrap_err();
        assert_eq!(at, (3, 1));
        assert!(
            m.contains("time 0.6 s where the grid has 0.5 s")
                && m.contains("every 0.5 s from 0 to 2 s (5 rows)"),
            "{m}"
        );
        let (at, m) = symptoms("time,x,y\n0,0,1\n0.5,1,3\n").unwrap_err();
        assert_eq!(at, (3, 1));
        assert!(m.contains("the trace ends at 0.5 s"), "{m}");
        let long = "time,x,y\n0,0,1\n0.5,1,3\n1,2,5\n1.5,3,7\n2,4,9\n2.5,5,11\n";
        let (at, m) = symptoms(long).unwrap_err();
        assert_eq!(at, (7, 1));
        assert!(m.contains("past the run's end"), "{m}");
    }

    #[test]
    fn bad_cells_and_columns_are_named_by_line_and_column() {
        let (at, m) = symptoms("time,x,y\n0,0,1\n0.5,abc,3\n").unwrap_err();
        assert_eq!(at, (3, 5));
        assert!(
            m.contains("`x`: expected a finite number, found `abc`"),
            "{m}"
        );
        let (at, m) = symptoms("time,x,y\n0,0,nan\n").unwrap_err();
        assert_eq!(at, (2, 5));
        assert!(m.contains("found `nan`"), "{m}");
        // A column no symptom reads may hold anything.
        let text = "time,x,mode,y\n0,0,on,1\n0.5,1,off,3\n1,2,True,5\n1.5,3,,7\n2,4,x,9\n";
        assert_eq!(symptoms(text).unwrap(), vec![9.0, 1.0, 2.0]);
        let (at, m) = symptoms("time,x,y\nzero,0,1\n").unwrap_err();
        assert_eq!(at, (2, 1));
        assert!(
            m.contains("`time`: expected a finite number, found `zero`"),
            "{m}"
        );
        let (_, m) = symptoms("time,x,z\n0,0,1\n").unwrap_err();
        assert!(
            m.contains("no column `y`") && m.contains("the trace has x, z"),
            "{m}"
        );
        let (at, m) = symptoms("time,x,y,y\n0,0,1,1\n").unwrap_err();
        assert_eq!(at, (1, 10));
        assert!(m.contains("`y` is given twice"), "{m}");
        let (at, m) = symptoms("t,x,y\n").unwrap_err();
        assert_eq!(at, (1, 1));
        assert!(m.contains("starts with `time`"), "{m}");
        let (_, m) = symptoms("time;x;y\n0;0;1\n").unwrap_err();
        assert!(m.contains("separated by `;`"), "{m}");
        let (at, m) = symptoms("time,x,y\n0,0\n").unwrap_err();
        assert_eq!(at, (2, 1));
        assert!(m.contains("2 fields in a row under a header of 3"), "{m}");
        assert!(symptoms("").unwrap_err().1.contains("the file is empty"));
    }

    #[test]
    fn quoted_fields_keep_their_commas() {
        assert_eq!(
            split("a,\"b,c\",d"),
            vec![(1, "a"), (3, "\"b,c\""), (9, "d")]
        );
        assert_eq!(unquote(" \"say \"\"hi\"\"\" "), "say \"hi\"");
    }
}
