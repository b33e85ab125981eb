//! A start value given as text, checked against the model description.

use super::recording::{width, RecordError};
use crate::description::Description;
use crate::value::{NotSettable, ValueKind};

/// A start value: the variable (by index in the model description) and its values (one,
/// or an array's).
#[derive(Debug, Clone, PartialEq)]
pub struct StartValue {
    pub variable: usize,
    pub values: Vec<f64>,
}

impl StartValue {
    /// A start value given as text, as FMPy's `apply_start_values` takes one: any
    /// variable that may be set when instantiated or in initialization mode; Booleans
    /// as `true`/`false` (or 1/0), arrays as their values separated by spaces.
    pub fn parse(d: &Description, name: &str, text: &str) -> Result<Self, StartValueError> {
        let Some(index) = d.index_of(name) else {
            return Err(StartValueError::Unknown {
                name: name.to_string(),
                closest: d.suggestions(name),
            });
        };
        let v = &d.variables[index];
        let Some(kind) = v.kind.filter(|k| k.is_numeric()) else {
            return Err(StartValueError::NotNumeric {
                name: name.to_string(),
                type_name: v.type_name.clone(),
            });
        };
        if !(v.settable_when_instantiated() || v.settable_in_initialization()) {
            return Err(StartValueError::NotSettable {
                name: name.to_string(),
                causality: v.causality.clone(),
                variability: v.variability.clone(),
                initial: v.initial().unwrap_or("none").to_string(),
            });
        }
        let values = text
            .split_whitespace()
            .map(|t| {
                let x = match (kind, t.to_ascii_lowercase().as_str()) {
                    (ValueKind::Boolean, "true") => 1.0,
                    (ValueKind::Boolean, "false") => 0.0,
                    _ => t
                        .parse::<f64>()
                        .map_err(|_| StartValueError::NotANumber(t.to_string()))?,
                };
                kind.check_settable(x)
                    .map(|()| x)
                    .map_err(StartValueError::from)
            })
            .collect::<Result<Vec<f64>, StartValueError>>()?;
        // A value the model description's bounds exclude is refused here, as bad input,
        // rather than by the FMU half-way into initialisation.
        if let Some(&x) = values
            .iter()
            .find(|&&x| v.min.is_some_and(|lo| x < lo) || v.max.is_some_and(|hi| x > hi))
        {
            let bound = |b: Option<f64>, none: &str| b.map_or(none.to_string(), |b| b.to_string());
            return Err(StartValueError::OutOfRange {
                name: name.to_string(),
                value: x,
                min: bound(v.min, "-inf"),
                max: bound(v.max, "inf"),
            });
        }
        let width = width(d, v)?;
        if values.len() != width {
            return Err(StartValueError::Count {
                name: name.to_string(),
                width,
                found: values.len(),
            });
        }
        Ok(StartValue {
            variable: index,
            values,
        })
    }
}

/// Why a start value given as text cannot be set.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum StartValueError {
    #[error("the FMU has no variable `{name}`; the closest names are {}", .closest.join(", "))]
    Unknown { name: String, closest: Vec<String> },
    #[error("{value} is outside the range of `{name}`, [{min}, {max}] (its min and max in modelDescription.xml)")]
    OutOfRange {
        name: String,
        value: f64,
        min: String,
        max: String,
    },
    #[error("`{name}` is of type {type_name}; gdmi sets numbers and Booleans")]
    NotNumeric { name: String, type_name: String },
    #[error("`{name}` (causality `{causality}`, variability `{variability}`, initial `{initial}`) cannot be set, neither when instantiated nor in initialization mode")]
    NotSettable {
        name: String,
        causality: String,
        variability: String,
        initial: String,
    },
    #[error("`{0}` is not a number")]
    NotANumber(String),
    #[error("{0}")]
    Value(#[from] NotSettable),
    #[error("{0}")]
    Size(#[from] RecordError),
    #[error("`{name}` takes {width} value{}, found {found}", plural(.width))]
    Count {
        name: String,
        width: usize,
        found: usize,
    },
}

fn plural(n: &usize) -> &'static str {
    if *n == 1 {
        ""
    } else {
        "s"
    }
}
