//! A co-simulation run: start values, initialisation, communication steps from start to
//! stop, outputs recorded at every communication point — the way FMPy's `simulate_fmu`
//! does it, so that both give the same numbers on the same FMU.

mod experiment;
mod recording;
mod runner;
mod start_value;

pub use experiment::{
    Experiment, ExperimentError, MAX_INTERNAL_STEPS, MAX_STEPS, MAX_TIME, MAX_VALUES,
};
pub use recording::{to_csv, width, Column, RecordError, Recording};
pub use runner::{ResetPolicy, RunError, Runner, Schedule, Setup};
pub use start_value::{StartValue, StartValueError};

/// Recorded signals: `time` and one column per recorded variable (an array variable's
/// column holds its `width` values per row, one row after another).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trace {
    pub time: Vec<f64>,
    pub columns: Vec<Vec<f64>>,
}
