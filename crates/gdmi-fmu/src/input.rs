//! Input signals from a CSV file, applied the way FMPy's `Input` class applies them, so
//! that a measured input profile drives a rollout as it drives FMPy's.
//!
//! The file: a header `"time","u1",...` and one row per time stamp (FMPy's `read_csv`;
//! every literal a number, Booleans as 0 and 1). Time stamps do not decrease; a time
//! stamp written twice is an event: the row before it holds up to the event, the row
//! after it from the event on.
//!
//! - Continuous inputs (`Real`/`Float32`/`Float64` whose variability is neither
//!   `discrete` nor `tunable`) are interpolated linearly between time stamps; at an
//!   event the value after it is taken when a step starts there.
//! - Discrete inputs (every other type, and discrete or tunable reals) hold the value
//!   of the last time stamp at or before the time (zero-order hold).
//! - Before the first time stamp the first row holds, after the last the last row.
//! - A Float32 input's table is rounded to 32 bits first, as FMPy's is.
//!
//! An input the file does not name keeps its start value (and a warning says so); a
//! column that names no input or tunable parameter of the FMU is an error.

use crate::description::Description;
use crate::value::ValueKind;

/// Python's `math.isclose` with its default relative tolerance (FMPy's loop uses it).
pub(crate) fn isclose(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-9 * a.abs().max(b.abs())
}

/// One input the file drives.
#[derive(Debug, Clone, PartialEq)]
pub struct Signal {
    pub name: String,
    pub kind: ValueKind,
    pub vr: u32,
    pub continuous: bool,
    /// One value per time stamp.
    pub values: Vec<f64>,
}

/// The signals of an input file, checked against an FMU.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Input {
    pub time: Vec<f64>,
    pub signals: Vec<Signal>,
    /// The instants of events: repeated time stamps and changes of discrete signals.
    pub(crate) events: Vec<f64>,
    /// Inputs of the FMU the file does not drive.
    pub missing: Vec<String>,
}

/// Why an input file cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("line {line}: {message}")]
pub struct InputError {
    pub line: usize,
    pub message: String,
}

impl Input {
    /// Reads an input file's text for the FMU `d`.
    pub fn parse(text: &str, d: &Description) -> Result<Self, InputError> {
        let err = |line: usize, message: String| InputError { line, message };
        // A byte-order mark (a spreadsheet's export) is no part of the first name.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty());
        let Some((_, header)) = lines.next() else {
            return Err(err(
                1,
                "the file is empty; expected a header \"time\",...".into(),
            ));
        };
        if !header.contains(',') && header.contains(';') {
            return Err(err(
                1,
                "the fields are separated by `;`: FMPy's input files are comma-separated (decimals with a point)".into(),
            ));
        }
        let names: Vec<String> = header
            .split(',')
            .map(|n| n.trim().trim_matches('"').to_string())
            .collect();
        if names.first().map(String::as_str) != Some("time") {
            return Err(err(
                1,
                format!(
                    "the first column is `{}`; FMPy's input files start with `time`",
                    names.first().map(String::as_str).unwrap_or_default()
                ),
            ));
        }
        let mut signals = vec![];
        for name in &names[1..] {
            let Some(v) = d.variable(name) else {
                let closest = d.closest_names(name, 3).join(", ");
                return Err(err(
                    1,
                    format!("the FMU has no variable `{name}`; the closest names are {closest}"),
                ));
            };
            if v.causality != "input" && v.variability != "tunable" {
                return Err(err(
                    1,
                    format!(
                        "`{name}` has causality `{}` and variability `{}`: an input file drives inputs and tunable parameters",
                        v.causality, v.variability
                    ),
                ));
            }
            let Some(kind) = v.kind.filter(|k| k.is_numeric()) else {
                return Err(err(
                    1,
                    format!(
                        "`{name}` is of type {}; input files hold numbers",
                        v.type_name
                    ),
                ));
            };
            if !v.dimensions.is_empty() {
                return Err(err(
                    1,
                    format!("`{name}` is an array variable; gdmi's input files drive scalars"),
                ));
            }
            signals.push(Signal {
                name: name.clone(),
                kind,
                vr: v.value_reference,
                continuous: kind.is_float()
                    && !matches!(v.variability.as_str(), "discrete" | "tunable"),
                values: vec![],
            });
        }
        let mut time = vec![];
        for (i, line) in lines {
            let cells: Vec<&str> = line.split(',').collect();
            if cells.len() != names.len() {
                return Err(err(
                    i + 1,
                    format!(
                        "{} values, but the header names {} columns",
                        cells.len(),
                        names.len()
                    ),
                ));
            }
            let mut row = Vec::with_capacity(cells.len());
            for (c, cell) in cells.iter().enumerate() {
                let x: f64 = cell.trim().parse().map_err(|_| {
                    err(
                        i + 1,
                        format!("`{}` in column `{}` is not a number", cell.trim(), names[c]),
                    )
                })?;
                if !x.is_finite() {
                    return Err(err(
                        i + 1,
                        format!("`{}` in column `{}` is not finite", cell.trim(), names[c]),
                    ));
                }
                row.push(x);
            }
            if time.last().is_some_and(|&t| row[0] < t) {
                return Err(err(
                    i + 1,
                    format!("time {} comes before the time above it", row[0]),
                ));
            }
            for (s, &x) in signals.iter_mut().zip(&row[1..]) {
                let x = match s.kind {
                    ValueKind::Float32 => f64::from(x as f32),
                    ValueKind::Boolean => f64::from(u8::from(x != 0.0)),
                    _ => x,
                };
                if let Err(e) = s.kind.check_settable(x) {
                    return Err(err(i + 1, format!("column `{}`: {e}", s.name)));
                }
                s.values.push(x);
            }
            time.push(row[0]);
        }
        if time.is_empty() {
            return Err(err(2, "the file has a header but no rows".into()));
        }
        let missing = d
            .variables
            .iter()
            .filter(|v| v.causality == "input" && !names.contains(&v.name))
            .map(|v| v.name.clone())
            .collect();
        let mut events: Vec<f64> = vec![];
        if time.len() >= 2 {
            for w in time.windows(2) {
                if w[0] == w[1] {
                    events.push(w[0]);
                }
            }
            for s in signals.iter().filter(|s| !s.continuous) {
                let v = d.variable(&s.name).expect("checked above");
                if matches!(v.variability.as_str(), "discrete" | "tunable") {
                    for (w, &t) in s.values.windows(2).zip(&time[1..]) {
                        if w[1] != w[0] {
                            events.push(t);
                        }
                    }
                }
            }
        }
        events.sort_by(f64::total_cmp);
        events.dedup();
        Ok(Input {
            time,
            signals,
            events,
            missing,
        })
    }

    /// The first event after `time` (not at it), if any.
    pub fn next_event(&self, time: f64) -> Option<f64> {
        self.events
            .iter()
            .copied()
            .find(|&t| t > time && !isclose(t, time))
    }

    /// The value of signal `s` at `time` (FMPy's `Input.interpolate`); `after_event`
    /// takes the value after an event at `time`.
    pub fn value(&self, s: &Signal, time: f64, after_event: bool) -> f64 {
        let t = &self.time;
        let v = &s.values;
        if t.len() < 2 {
            return v[0];
        }
        // The first index whose time is not below `time` (NumPy's searchsorted, left).
        let i0 = t.partition_point(|&x| x < time);
        if i0 == 0 {
            return v[0];
        }
        if i0 == t.len() {
            return v[t.len() - 1];
        }
        if !s.continuous {
            let mut i = i0 - 1;
            if after_event {
                while i + 1 < t.len() && (t[i + 1] < time || isclose(time, t[i + 1])) {
                    i += 1;
                }
            }
            return v[i];
        }
        if isclose(time, t[i0]) && i0 < t.len() - 1 && isclose(t[i0], t[i0 + 1]) {
            let mut i = i0;
            if after_event {
                while i < t.len() - 1 && isclose(t[i], t[i + 1]) {
                    i += 1;
                }
            }
            return v[i];
        }
        let (a, b) = (i0 - 1, i0);
        let w0 = (t[b] - time) / (t[b] - t[a]);
        let w1 = 1.0 - w0;
        let x = w0 * v[a] + w1 * v[b];
        if s.kind == ValueKind::Float32 {
            f64::from(x as f32)
        } else {
            x
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fmu() -> Description {
        Description::parse(
            r#"<fmiModelDescription fmiVersion="2.0" modelName="m" guid="g">
  <CoSimulation modelIdentifier="m"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="1" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="1" causality="input" variability="discrete"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="b" valueReference="2" causality="input" variability="discrete"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="w" valueReference="3" causality="input"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="4" causality="output"><Real/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#,
        )
        .unwrap()
    }

    #[test]
    fn reals_interpolate_discrete_hold_and_repeated_stamps_are_events() {
        let text = "\"time\",\"u\",\"n\",\"b\"\n0,0,1,0\n1,10,2,1\n1,20,2,1\n2,30,5,0\n";
        let input = Input::parse(text, &fmu()).unwrap();
        let (u, n, b) = (&input.signals[0], &input.signals[1], &input.signals[2]);
        assert!(u.continuous && !n.continuous && !b.continuous);
        assert_eq!(
            input.value(u, -1.0, false),
            0.0,
            "the first row holds before"
        );
        assert_eq!(input.value(u, 0.5, false), 5.0);
        assert_eq!(input.value(u, 1.0, false), 10.0, "before the event");
        assert_eq!(input.value(u, 1.0, true), 20.0, "after the event");
        assert_eq!(input.value(u, 1.5, true), 25.0);
        assert_eq!(input.value(u, 9.0, true), 30.0, "the last row holds after");
        assert_eq!(input.value(n, 0.5, true), 1.0);
        assert_eq!(input.value(n, 1.0, false), 1.0, "held up to the stamp");
        assert_eq!(input.value(n, 1.0, true), 2.0);
        assert_eq!(input.value(n, 1.99, true), 2.0);
        assert_eq!(input.value(b, 2.0, true), 0.0);
        assert_eq!(input.next_event(0.0), Some(1.0));
        assert_eq!(input.next_event(1.0), Some(2.0), "n and b change at 2");
        assert_eq!(input.next_event(2.0), None);
        assert_eq!(input.missing, vec!["w".to_string()]);
    }

    #[test]
    fn bad_files_name_the_line_and_the_column() {
        let d = fmu();
        let e = Input::parse("\"time\",\"v\"\n0,1\n", &d).unwrap_err();
        assert!(
            e.message.contains("no variable `v`") && e.message.contains('u'),
            "{e}"
        );
        let e = Input::parse("\"time\",\"y\"\n0,1\n", &d).unwrap_err();
        assert!(e.message.contains("drives inputs"), "{e}");
        let e = Input::parse("\"time\",\"u\"\n0,1\n1,x\n", &d).unwrap_err();
        assert_eq!(e.line, 3);
        assert!(e.message.contains("`x` in column `u`"), "{e}");
        let e = Input::parse("\"time\",\"n\"\n0,1.5\n", &d).unwrap_err();
        assert!(e.message.contains("not a whole number"), "{e}");
        let e = Input::parse("\"time\",\"u\"\n1,1\n0,1\n", &d).unwrap_err();
        assert!(e.message.contains("comes before"), "{e}");
        let e = Input::parse("\"u\",\"time\"\n1,1\n", &d).unwrap_err();
        assert!(e.message.contains("start with `time`"), "{e}");
        let e = Input::parse("time;u\n0;1,5\n", &d).unwrap_err();
        assert!(e.message.contains("separated by `;`"), "{e}");
        // A spreadsheet's byte-order mark is read past.
        let bom = Input::parse("\u{feff}\"time\",\"u\"\n0,1\n", &d).unwrap();
        assert_eq!(bom.value(&bom.signals[0], 0.0, true), 1.0);
        assert!(Input::parse("\"time\",\"u\"\n", &d).is_err());
    }
}
