//! `kind: three-tank`: the built-in three-tank diagnosis plant (faults in, symptoms out).

use super::machine::{Machine, RawMachine};
use super::{Bound, Components, Kind};
use crate::load::{Checker, R};
use gdmi_core::script_plant::FaultMachine as _;
use gdmi_three_tank::diagnosis as tank;
use serde::Deserialize;

/// `plant:` of `kind: three-tank`.
#[derive(Deserialize)]
#[serde(transparent)]
pub(crate) struct RawThreeTank(RawMachine);

impl Kind for RawThreeTank {
    fn bind(self, c: &Checker, parts: &Components) -> R<Bound> {
        let machine = Machine {
            kind: "three-tank",
            faults: &tank::FAULTS,
            parameters: &tank::PARAMETERS,
            inputs: &tank::INPUTS,
            signals: &tank::SIGNALS,
            script: tank::Tank::default_script(),
            symptoms: tank::Tank::default_symptoms(),
        };
        c.machine::<tank::Tank>(&self.0, machine, parts)
    }
}
