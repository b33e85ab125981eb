//! What a machine with faults brings to a diagnosis plant: its faults, constants and
//! initial state, how a script runs it ([`FaultMachine`]), and why a parameter cannot be
//! set ([`ParameterError`]). Re-exported from [`crate::script_plant`].

use crate::script::{Recording, Script, Symptom};
use std::fmt::Debug;
use thiserror::Error;

/// Why a machine's constant or initial state cannot be set.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ParameterError {
    /// The machine has no parameter of that name.
    #[error("the {machine} plant has no parameter `{name}`; expected one of {}", .expected.join(", "))]
    Unknown {
        /// The machine's name ([`FaultMachine::NAME`]).
        machine: &'static str,
        name: String,
        expected: &'static [&'static str],
    },
    /// A value the parameter cannot take; `expected` says what it can ("above 0").
    #[error("`{name}` must be {expected}, found {value}")]
    OutOfRange {
        name: String,
        expected: String,
        value: f64,
    },
}

/// A simulated machine that faults can be set on and a script can drive.
pub trait FaultMachine: 'static {
    /// The machine's constants.
    type Params: Debug + Clone + PartialEq + Default + Send + Sync;
    /// The state at the start of an experiment (by default the machine's own).
    type Initial: Debug + Clone + PartialEq + Default + Send + Sync;
    /// The fault magnitudes (all 0 by default: the healthy machine).
    type Faults: Default + Clone + PartialEq + Send;
    /// The name in fingerprints ("dc-motor").
    const NAME: &'static str;
    /// The machine in descriptions ("DC motor").
    const DESCRIPTION: &'static str;
    /// The faults by name, in the order of [`FaultMachine::set_fault`].
    const FAULTS: &'static [&'static str];
    /// The number of signals a run records.
    const SIGNALS: usize;
    /// The default experiment.
    fn default_script() -> Script;
    /// The default symptoms, each defined on the default experiment.
    fn default_symptoms() -> Vec<Symptom>;
    /// Sets a constant or the initial state by its name (as the FMU's parameter of that
    /// name would be set).
    fn set_parameter(
        params: &mut Self::Params,
        initial: &mut Self::Initial,
        name: &str,
        value: f64,
    ) -> Result<(), ParameterError>;
    /// Sets fault `index` of [`FaultMachine::FAULTS`] to `value`.
    fn set_fault(faults: &mut Self::Faults, index: usize, value: f64);
    /// Runs `script` on the machine with `faults` from `initial`, recording its signals.
    fn record(
        params: &Self::Params,
        initial: &Self::Initial,
        faults: Self::Faults,
        script: &Script,
        rec: &mut Recording,
    );
    /// `faults` with every sensor fault cleared: what acts on the machine itself. Two
    /// fault sets with the same dynamics record the same signals but for what
    /// [`FaultMachine::sense`] adds, so a plant runs the machine again only when the
    /// dynamics change. The default: no fault is a sensor's.
    fn dynamics(faults: &Self::Faults) -> Self::Faults {
        faults.clone()
    }
    /// Adds the sensor faults of `faults` to `rec`, recorded with
    /// [`FaultMachine::dynamics`] of them: afterwards `rec` holds, to the bit, what
    /// [`FaultMachine::record`] with `faults` records.
    fn sense(_params: &Self::Params, _faults: &Self::Faults, _rec: &mut Recording) {}
}
