//! What gdmi needs of a `modelDescription.xml`, read by us (not by the `fmi` crate,
//! whose strict parser refuses some valid files): version, names, interfaces, default
//! experiment and the variables.

mod encoding;
mod fmi_crate;
mod parse;

pub use encoding::decode;
pub use fmi_crate::{minimal_for_fmi_crate, reduced_for_fmi_crate};

use crate::value::ValueKind;
use std::fmt;

/// The FMI major version of an FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    V2,
    V3,
}

impl fmt::Display for FmiVersion {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            FmiVersion::V2 => "2.0",
            FmiVersion::V3 => "3.0",
        })
    }
}

/// The default experiment; each field only when the file gives it.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DefaultExperiment {
    pub start: Option<f64>,
    pub stop: Option<f64>,
    pub step: Option<f64>,
    pub tolerance: Option<f64>,
}

/// One model variable.
#[derive(Debug, Clone, PartialEq)]
pub struct VariableInfo {
    pub name: String,
    pub value_reference: u32,
    /// `parameter`, `calculatedParameter`, `input`, `output`, `local`, `independent`,
    /// `structuralParameter` (the standard's words).
    pub causality: String,
    /// `constant`, `fixed`, `tunable`, `discrete`, `continuous`.
    pub variability: String,
    pub initial: Option<String>,
    /// `Real`, `Integer`, ... (FMI 2.0) or `Float64`, `Int32`, ... (FMI 3.0).
    pub type_name: String,
    pub start: Option<String>,
    /// Declared bounds of a numeric variable.
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub unit: Option<String>,
    pub description: Option<String>,
    /// The kind of its values (`None` for a type element gdmi does not know).
    pub kind: Option<ValueKind>,
    /// FMI 3.0 array dimensions (empty for a scalar).
    pub dimensions: Vec<Dimension>,
    /// The state this variable is the derivative of: its value reference (FMI 3.0) or
    /// its 1-based index among the variables (FMI 2.0), as the file writes it.
    pub derivative: Option<u32>,
    /// The line of the file the variable is declared on, for messages.
    pub line: u32,
}

/// One dimension of an array variable: a fixed size, or the value reference of the
/// structural parameter that holds it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Dimension {
    Fixed(usize),
    Variable(u32),
}

impl VariableInfo {
    /// A real-valued variable of 64 bits.
    pub fn is_real(&self) -> bool {
        self.kind == Some(ValueKind::Float64)
    }

    /// A scalar number or Boolean: what specs can bind.
    pub fn is_numeric(&self) -> bool {
        self.kind.is_some_and(ValueKind::is_numeric)
    }

    /// `initial` as written, else the standard's default for its causality and
    /// variability (FMPy's table).
    pub fn initial(&self) -> Option<&str> {
        if let Some(i) = self.initial.as_deref() {
            return Some(i);
        }
        Some(match (self.variability.as_str(), self.causality.as_str()) {
            ("constant", "output" | "local") => "exact",
            ("fixed" | "tunable", "parameter" | "structuralParameter") => "exact",
            ("fixed" | "tunable", "calculatedParameter" | "local") => "calculated",
            ("discrete" | "continuous", "input") => "exact",
            ("discrete" | "continuous", "output" | "local") => "calculated",
            _ => return None,
        })
    }

    /// FMPy's `settable_in_instantiated`: a start value may be set before
    /// initialisation.
    pub fn settable_when_instantiated(&self) -> bool {
        self.causality == "input"
            || (self.variability != "constant"
                && matches!(self.initial(), Some("approx" | "exact")))
    }

    /// FMPy's `settable_in_initialization_mode`.
    pub fn settable_in_initialization(&self) -> bool {
        self.causality == "input"
            || (self.causality != "parameter" && self.variability == "tunable")
            || (self.variability != "constant" && self.initial() == Some("exact"))
    }

    /// The declared `[min, max]`, open ends infinite.
    pub fn bounds(&self) -> (f64, f64) {
        (
            self.min.unwrap_or(f64::NEG_INFINITY),
            self.max.unwrap_or(f64::INFINITY),
        )
    }
}

/// A model description, as far as gdmi reads it.
#[derive(Debug, Clone, PartialEq)]
pub struct Description {
    pub fmi_version: FmiVersion,
    /// The `fmiVersion` attribute as written (`2.0`, `3.0`, `3.0.1`, ...).
    pub fmi_version_text: String,
    pub model_name: String,
    pub description: Option<String>,
    pub generation_tool: Option<String>,
    /// The GUID (FMI 2.0) or the instantiation token (FMI 3.0).
    pub token: String,
    /// Model identifiers by interface, when offered.
    pub co_simulation: Option<String>,
    pub model_exchange: Option<String>,
    pub scheduled_execution: Option<String>,
    pub default_experiment: DefaultExperiment,
    /// FMI 3.0 co-simulation `fixedInternalStepSize`: the FMU's own step, when declared.
    pub fixed_internal_step: Option<f64>,
    /// Co-simulation `canHandleVariableCommunicationStepSize`: a last, shorter step to
    /// the stop time (and steps to input events) are allowed.
    pub variable_step: bool,
    /// `canBeInstantiatedOnlyOncePerProcess` (of the co-simulation interface).
    pub once_per_process: bool,
    pub generation_date: Option<String>,
    /// `numberOfEventIndicators` (FMI 2.0), or the `EventIndicator`s of the model
    /// structure (FMI 3.0).
    pub event_indicators: usize,
    /// The derivatives the model structure lists, as variable indices, in its order:
    /// their count is the number of continuous states.
    pub derivatives: Vec<usize>,
    pub variables: Vec<VariableInfo>,
    /// Rules of the standard the file breaks that gdmi can live with; said as warnings.
    pub warnings: Vec<String>,
}

/// Why a model description could not be read.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("modelDescription.xml: {0}")]
pub struct DescriptionError(pub String);

impl Description {
    /// The number of continuous states, as `fmpy info` counts them: the values of every
    /// derivative the model structure lists (an array derivative counts each element).
    pub fn continuous_states(&self) -> usize {
        self.derivatives
            .iter()
            .map(|&i| crate::simulate::width(self, &self.variables[i]).unwrap_or(1))
            .sum()
    }

    /// The index of the variable called `name`.
    pub fn index_of(&self, name: &str) -> Option<usize> {
        self.variables.iter().position(|v| v.name == name)
    }
    /// The variable called `name`.
    pub fn variable(&self, name: &str) -> Option<&VariableInfo> {
        self.variables.iter().find(|v| v.name == name)
    }

    /// The three names closest to `name`, for an error's "did you mean".
    pub fn suggestions(&self, name: &str) -> Vec<String> {
        self.closest_names(name, 3)
            .into_iter()
            .map(str::to_string)
            .collect()
    }

    /// The names closest to `name` (by edit distance), at most `n`, for "did you mean".
    pub fn closest_names(&self, name: &str, n: usize) -> Vec<&str> {
        let mut scored: Vec<(usize, &str)> = self
            .variables
            .iter()
            .map(|v| {
                (
                    edit_distance(&name.to_lowercase(), &v.name.to_lowercase()),
                    v.name.as_str(),
                )
            })
            .collect();
        scored.sort();
        scored.into_iter().take(n).map(|(_, s)| s).collect()
    }

    /// The interfaces offered, in the standard's words.
    pub fn interfaces(&self) -> Vec<&'static str> {
        let mut v = vec![];
        if self.co_simulation.is_some() {
            v.push("CoSimulation");
        }
        if self.model_exchange.is_some() {
            v.push("ModelExchange");
        }
        if self.scheduled_execution.is_some() {
            v.push("ScheduledExecution");
        }
        v
    }
}

/// Levenshtein distance, for suggestions.
fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != cb)).min(row[j] + 1).min(cur + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

#[cfg(test)]
#[path = "description_tests.rs"]
mod tests;
