//! gdmi-fmu-export: turns a plain Rust model into an FMI co-simulation FMU.
//!
//! A model declares its variables (all real-valued) and how it initialises and steps;
//! this crate writes its `modelDescription.xml` (FMI 2.0 or 3.0) and exports the C API
//! of the standard by hand ([`export_fmi2!`], [`export_fmi3!`]), checking every call
//! against the variables' causality and the instance's mode, so that a wrong call is an
//! error status with a log message, never undefined behaviour or a panic across C.

pub mod description;
#[doc(hidden)]
pub mod ffi;
pub mod fmi2;
pub mod fmi3;
mod slave;

pub use slave::{Mode, RangeError, Slave, Status};

use std::path::Path;

/// What a variable is to its importer (FMI's `causality`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// The independent variable, time (value reference 0 in every model here).
    Independent,
    /// Set before initialisation; fixed afterwards (or tunable, see `Variability`).
    Parameter,
    /// Set by the importer at any communication point.
    Input,
    /// Computed by the model.
    Output,
}

impl Causality {
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Independent => "independent",
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
    }
}

/// How a variable may change over time (FMI's `variability`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Variability {
    Fixed,
    Tunable,
    Continuous,
}

impl Variability {
    pub fn as_str(self) -> &'static str {
        match self {
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Continuous => "continuous",
        }
    }
}

/// One real-valued variable. Its value reference is its index in the model's table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variable {
    pub name: &'static str,
    pub causality: Causality,
    pub variability: Variability,
    /// The start value: required for parameters and inputs, absent for outputs and time.
    pub start: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// Empty when the variable has no unit.
    pub unit: &'static str,
    pub description: &'static str,
}

impl Variable {
    /// The independent variable `time` [s].
    pub const fn time() -> Self {
        Variable {
            name: "time",
            causality: Causality::Independent,
            variability: Variability::Continuous,
            start: None,
            min: None,
            max: None,
            unit: "s",
            description: "simulation time",
        }
    }

    /// A fixed parameter with a start value.
    pub const fn parameter(
        name: &'static str,
        start: f64,
        unit: &'static str,
        description: &'static str,
    ) -> Self {
        Variable {
            name,
            causality: Causality::Parameter,
            variability: Variability::Fixed,
            start: Some(start),
            min: None,
            max: None,
            unit,
            description,
        }
    }

    /// A fault magnitude: a fixed parameter in [0, 1], 0 by default.
    pub const fn fault(name: &'static str, description: &'static str) -> Self {
        Variable {
            min: Some(0.0),
            max: Some(1.0),
            ..Variable::parameter(name, 0.0, "", description)
        }
    }

    /// A continuous input with a start value and a range.
    pub const fn input(
        name: &'static str,
        start: f64,
        range: (f64, f64),
        unit: &'static str,
        description: &'static str,
    ) -> Self {
        Variable {
            name,
            causality: Causality::Input,
            variability: Variability::Continuous,
            start: Some(start),
            min: Some(range.0),
            max: Some(range.1),
            unit,
            description,
        }
    }

    /// A continuous output, calculated by the model.
    pub const fn output(name: &'static str, unit: &'static str, description: &'static str) -> Self {
        Variable {
            name,
            causality: Causality::Output,
            variability: Variability::Continuous,
            start: None,
            min: None,
            max: None,
            unit,
            description,
        }
    }
}

/// The default experiment written into the model description.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Experiment {
    pub start: f64,
    pub stop: f64,
    pub step: f64,
}

/// Everything the model description says about a model besides its variables.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelInfo {
    pub model_name: &'static str,
    /// A C identifier: the shared library is `binaries/<platform>/<identifier>.so`.
    pub model_identifier: &'static str,
    pub description: &'static str,
    pub experiment: Experiment,
    pub variables: &'static [Variable],
}

impl ModelInfo {
    /// The model `identifier` (its name too), described as `description`, with its
    /// default experiment and its variables by value reference.
    pub const fn new(
        identifier: &'static str,
        description: &'static str,
        experiment: Experiment,
        variables: &'static [Variable],
    ) -> Self {
        ModelInfo {
            model_name: identifier,
            model_identifier: identifier,
            description,
            experiment,
            variables,
        }
    }

    /// The GUID (FMI 2.0) or instantiation token (FMI 3.0): a hash of everything the
    /// model description declares, in GUID form, so it changes whenever they do.
    pub fn token(&self) -> String {
        let mut text = format!(
            "{}|{}|{:?}",
            self.model_name, self.model_identifier, self.experiment
        );
        for v in self.variables {
            text.push_str(&format!("|{v:?}"));
        }
        let (a, b) = (
            fnv1a(&text, 0xcbf2_9ce4_8422_2325),
            fnv1a(&text, 0x84222325_cbf29ce4),
        );
        format!(
            "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
            a >> 32,
            (a >> 16) & 0xffff,
            a & 0xffff,
            b >> 48,
            b & 0xffff_ffff_ffff
        )
    }

    /// The value reference of the variable called `name`.
    pub fn vr(&self, name: &str) -> Option<usize> {
        self.variables.iter().position(|v| v.name == name)
    }

    /// Every variable's start value, by value reference (0 for those without one): the
    /// values a fresh instance holds.
    pub fn start_values(&self) -> Vec<f64> {
        self.variables
            .iter()
            .map(|v| v.start.unwrap_or(0.0))
            .collect()
    }
}

fn fnv1a(text: &str, seed: u64) -> u64 {
    text.bytes().fold(seed, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// Ways a model's FMU misbehaves on purpose, as FMUs exported by other tools do, so that
/// importers can be tested against them. None by default.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Quirks {
    /// Values set while instantiated but before the experiment is set up
    /// (`fmi2SetupExperiment`; FMI 3.0: `fmi3EnterInitializationMode`) are thrown away
    /// when it is: parameters and inputs go back to their start values (as a 20-sim 4.6
    /// export does). Values set afterwards are kept.
    pub discard_before_setup: bool,
    /// A reset returns OK and lets the importer set up and initialise again, but the model
    /// is stuck from then on: initialisation and steps return OK without computing
    /// anything, so the outputs keep the values the run before the reset ended with and
    /// time stays at the start time.
    pub lying_reset: bool,
    /// Prints `Instantiating a system with N unknowns.` (N: the variables in the table)
    /// to the process's stdout on instantiation and `step at t=<t>` on every step, as a C
    /// FMU printing with `printf` would.
    pub prints_stdout: bool,
}

/// Why a model could not be made, initialised or stepped: the message the FMU logs
/// with its error status.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelError(pub String);

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ModelError {}

/// Models whose own checks say what is wrong in words.
impl From<String> for ModelError {
    fn from(message: String) -> Self {
        ModelError(message)
    }
}

/// A model an FMU can wrap: the physics behind the variable table.
///
/// `values` holds every variable by value reference; the slave has already written the
/// parameters and inputs into it, and the model writes the outputs.
pub trait Model: Sized + 'static {
    fn info() -> &'static ModelInfo;
    /// A fresh model; `resources` is the FMU's unpacked `resources/` folder as the
    /// importer gave it (FMI 3.0) or as the path of the URI it gave (FMI 2.0), ending
    /// with a separator, or `None`.
    fn new(resources: Option<&str>) -> Result<Self, ModelError>;
    /// Takes the parameters and start inputs at the end of initialisation and computes
    /// the outputs at the start time. It must build the model's whole state from
    /// `values`: a reset keeps the model and initialises it again.
    fn initialize(&mut self, values: &mut [f64], start_time: f64) -> Result<(), ModelError>;
    /// Advances from `t` by `h` with the inputs of `values` held, then writes the outputs.
    fn step(&mut self, values: &mut [f64], t: f64, h: f64) -> Result<(), ModelError>;
    /// How this instance misbehaves on purpose (asked once, after [`Model::new`]).
    fn quirks(&self) -> Quirks {
        Quirks::default()
    }
    /// The value of the integer variable with value reference `vr`, for a model whose
    /// (hand-written) model description declares integer variables: FMI 2.0's
    /// `fmi2GetInteger` answers with it. Value references are per type in FMI 2.0, so
    /// `vr` may also name a real variable. `None` (the default): no such variable.
    fn integer(&self, vr: u32) -> Option<i32> {
        let _ = vr;
        None
    }
}

/// Reads a file of the FMU's resources. `resources` is used as the standard says, the
/// folder's path with its trailing separator, followed by the file name.
pub fn read_resource(resources: Option<&str>, file: &str) -> Result<String, ModelError> {
    let Some(dir) = resources else {
        return Err(ModelError(format!(
            "no resources folder was given, so `{file}` cannot be read"
        )));
    };
    let path = format!("{dir}{file}");
    std::fs::read_to_string(Path::new(&path))
        .map_err(|e| ModelError(format!("cannot read `{path}`: {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    static VARS: [Variable; 3] = [
        Variable::time(),
        Variable::input("u", 1.0, (0.0, 2.0), "V", "voltage"),
        Variable::output("y", "A", "current"),
    ];

    fn info() -> ModelInfo {
        ModelInfo::new(
            "m",
            "",
            Experiment {
                start: 0.0,
                stop: 1.0,
                step: 0.1,
            },
            &VARS,
        )
    }

    #[test]
    fn the_token_is_a_guid_that_follows_the_declarations() {
        let t = info().token();
        assert_eq!(t.len(), 38);
        assert!(t.starts_with('{') && t.ends_with('}'));
        assert_eq!(t.matches('-').count(), 4);
        assert_eq!(t, info().token());
        let mut other = info();
        other.experiment.stop = 2.0;
        assert_ne!(t, other.token());
        assert_eq!(info().vr("y"), Some(2));
        assert_eq!(info().vr("z"), None);
    }

    #[test]
    fn resources_are_read_by_concatenation() {
        let dir = std::env::temp_dir().join(format!("gdmi-res-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(dir.join("t.csv"), "1,2").unwrap();
        let with_slash = format!("{}/", dir.display());
        assert_eq!(read_resource(Some(&with_slash), "t.csv").unwrap(), "1,2");
        let without = dir.display().to_string();
        let e = read_resource(Some(&without), "t.csv").unwrap_err();
        assert!(e.0.contains("cannot read"), "{e}");
        assert!(read_resource(None, "t.csv").is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
