//! Which variables a run records, in FMPy's order, and the trace written as FMPy's CSV.

use super::Trace;
use crate::description::{Description, Dimension, FmiVersion, VariableInfo};
use crate::import::Fmu;
use crate::value::{format_g, python_float, ValueKind};

/// Why variables cannot be recorded.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RecordError {
    #[error("the FMU has no variable `{name}`; the closest names are {}", .closest.join(", "))]
    Unknown { name: String, closest: Vec<String> },
    #[error(
        "`{name}` is of type {type_name}, which FMPy does not record (numbers and Booleans are)"
    )]
    NotRecordable { name: String, type_name: String },
    #[error("`{name}` is an array whose size is held by value reference {vr}, which no variable of the FMU has")]
    NoSize { name: String, vr: u32 },
    #[error("nothing would be recorded: {0}")]
    Nothing(String),
}

/// One recorded column.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    pub name: String,
    pub kind: ValueKind,
    /// Values per row: 1 for a scalar, the product of an array's dimensions.
    pub width: usize,
}

/// Variables read at each communication point, in FMPy's column order: grouped by type
/// (FMI 2.0: Real, Integer with Enumeration, Boolean; FMI 3.0: Float32, Float64, Int8,
/// UInt8, ..., Int64 with Enumeration, UInt64, Boolean), in the model's order within a
/// type. `time` is never a column of its own.
#[derive(Debug, Clone, PartialEq)]
pub struct Recording {
    pub columns: Vec<Column>,
    /// One getter call per type: its kind, value references and the columns it fills.
    pub(crate) groups: Vec<(ValueKind, Vec<u32>, Vec<usize>)>,
}

/// The number of values of variable `v`: the product of its dimensions, each fixed or
/// held by a structural parameter's start value.
pub fn width(d: &Description, v: &VariableInfo) -> Result<usize, RecordError> {
    let mut n = 1usize;
    for dim in &v.dimensions {
        let size = match *dim {
            Dimension::Fixed(k) => k,
            Dimension::Variable(vr) => d
                .variables
                .iter()
                .find(|p| p.value_reference == vr)
                .and_then(|p| p.start.as_deref())
                .and_then(|s| s.trim().parse::<usize>().ok())
                .ok_or_else(|| RecordError::NoSize {
                    name: v.name.clone(),
                    vr,
                })?,
        };
        n = n.saturating_mul(size);
    }
    Ok(n)
}

impl Recording {
    /// FMPy's default outputs: every variable of causality `output`; when there are
    /// none, the first five continuous states (the derivatives' state variables), else
    /// the first five variables of the model (FMPy's rule for local variables compares
    /// the variability with `local`, which never holds, so it never applies; nor here).
    pub fn default_names(d: &Description) -> Vec<String> {
        let outputs: Vec<String> = d
            .variables
            .iter()
            .filter(|v| v.causality == "output")
            .map(|v| v.name.clone())
            .collect();
        if !outputs.is_empty() {
            return outputs;
        }
        let states: Vec<String> = d
            .derivatives
            .iter()
            .filter_map(|&i| {
                let der = &d.variables[i];
                let state = der.derivative?;
                match d.fmi_version {
                    FmiVersion::V2 => d.variables.get((state as usize).checked_sub(1)?),
                    FmiVersion::V3 => d.variables.iter().find(|v| v.value_reference == state),
                }
                .map(|v| v.name.clone())
            })
            .take(5)
            .collect();
        if !states.is_empty() {
            return states;
        }
        d.variables.iter().take(5).map(|v| v.name.clone()).collect()
    }

    /// The variables called `names` (FMPy's default outputs when `None`), as FMPy's
    /// recorder orders them. A variable FMPy cannot record (String, Binary, Clock) is
    /// an error when named, and left out of the defaults, as FMPy leaves it out.
    pub fn new(d: &Description, names: Option<&[String]>) -> Result<Self, RecordError> {
        let fmi2 = d.fmi_version == FmiVersion::V2;
        let defaults;
        let wanted: &[String] = match names {
            Some(n) => {
                for name in n {
                    let Some(v) = d.variable(name) else {
                        return Err(RecordError::Unknown {
                            name: name.clone(),
                            closest: d.suggestions(name),
                        });
                    };
                    if v.kind.and_then(|k| k.record_order(fmi2)).is_none() && name != "time" {
                        return Err(RecordError::NotRecordable {
                            name: name.clone(),
                            type_name: v.type_name.clone(),
                        });
                    }
                }
                n
            }
            None => {
                defaults = Self::default_names(d);
                &defaults
            }
        };
        let mut chosen: Vec<(usize, usize, Column, u32)> = vec![];
        for (i, v) in d.variables.iter().enumerate() {
            if v.name == "time" || !wanted.contains(&v.name) {
                continue;
            }
            // The first variable of a name is the one FMPy's lookup by name finds.
            if d.index_of(&v.name) != Some(i) {
                continue;
            }
            let Some(kind) = v.kind else { continue };
            let Some(order) = kind.record_order(fmi2) else {
                continue;
            };
            chosen.push((
                order,
                i,
                Column {
                    name: v.name.clone(),
                    kind,
                    width: width(d, v)?,
                },
                v.value_reference,
            ));
        }
        chosen.sort_by_key(|c| (c.0, c.1));
        let mut groups: Vec<(ValueKind, Vec<u32>, Vec<usize>)> = vec![];
        let mut columns = vec![];
        for (order, _, col, vr) in chosen {
            let kind = col.kind.recorded_as(fmi2);
            match groups.last_mut() {
                Some(g) if g.0.record_order(fmi2) == Some(order) => {
                    g.1.push(vr);
                    g.2.push(columns.len());
                }
                _ => groups.push((kind, vec![vr], vec![columns.len()])),
            }
            columns.push(col);
        }
        Ok(Recording { columns, groups })
    }

    /// Exactly the given real variables by value reference, in this order (the plants'
    /// outcomes).
    pub fn reals(d: &Description, vrs: &[u32]) -> Self {
        let columns = vrs
            .iter()
            .map(|vr| Column {
                name: d
                    .variables
                    .iter()
                    .find(|v| v.value_reference == *vr && v.is_real())
                    .map_or_else(|| format!("#{vr}"), |v| v.name.clone()),
                kind: ValueKind::Float64,
                width: 1,
            })
            .collect();
        Recording {
            columns,
            groups: if vrs.is_empty() {
                vec![]
            } else {
                vec![(ValueKind::Float64, vrs.to_vec(), (0..vrs.len()).collect())]
            },
        }
    }

    /// The numbers recorded at each communication point: `time` and every value of
    /// every column (saturating: an array's size is the FMU's to declare).
    pub fn per_row(&self) -> usize {
        self.columns
            .iter()
            .fold(1usize, |n, c| n.saturating_add(c.width))
    }

    /// The named columns, in order.
    pub fn names(&self) -> Vec<&str> {
        self.columns.iter().map(|c| c.name.as_str()).collect()
    }

    /// A getter this recording calls that the FMU's library lacks, if any.
    pub fn missing_getter(&self, fmu: &Fmu) -> Option<&'static str> {
        self.groups
            .iter()
            .filter_map(|g| crate::binary::accessor(fmu.description.fmi_version, g.0, true))
            .find(|f| !fmu.has_function(f))
    }
}

/// A trace as FMPy's `write_csv` writes it: a quoted header `"time","<name>",...`, then
/// one row per communication point; scalars as NumPy's `str` writes them, arrays as
/// their elements in `%.16g` separated by spaces.
pub fn to_csv(trace: &Trace, columns: &[Column]) -> String {
    let mut out = String::from("\"time\"");
    for c in columns {
        out.push_str(&format!(",\"{}\"", c.name));
    }
    out.push('\n');
    for (i, t) in trace.time.iter().enumerate() {
        out.push_str(&python_float(*t));
        for (c, col) in trace.columns.iter().zip(columns) {
            out.push(',');
            let values = &col_values(c, col.width, i);
            if col.width == 1 {
                out.push_str(&col.kind.csv_scalar(values[0]));
            } else {
                let cells: Vec<String> = values.iter().map(|&x| format_g(x, 16)).collect();
                out.push_str(&cells.join(" "));
            }
        }
        out.push('\n');
    }
    out
}

fn col_values(c: &[f64], width: usize, row: usize) -> &[f64] {
    &c[row * width..(row + 1) * width]
}
