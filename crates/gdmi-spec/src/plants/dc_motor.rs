//! `kind: dc-motor`: the built-in DC-motor diagnosis plant (faults in, symptoms out).

use super::machine::{Machine, RawMachine};
use super::{Bound, Components, Kind};
use crate::load::{Checker, R};
use gdmi_core::script_plant::FaultMachine as _;
use gdmi_dc_motor::diagnosis as motor;
use serde::Deserialize;

/// `plant:` of `kind: dc-motor`.
#[derive(Deserialize)]
#[serde(transparent)]
pub(crate) struct RawDcMotor(RawMachine);

impl Kind for RawDcMotor {
    fn bind(self, c: &Checker, parts: &Components) -> R<Bound> {
        let machine = Machine {
            kind: "dc-motor",
            faults: &motor::FAULTS,
            parameters: &motor::PARAMETERS,
            inputs: &motor::INPUTS,
            signals: &motor::SIGNALS,
            script: motor::Motor::default_script(),
            symptoms: motor::Motor::default_symptoms(),
        };
        c.machine::<motor::Motor>(&self.0, machine, parts)
    }
}
