//! gdmi-plant: what a plant is to gdmi, and nothing more.
//!
//! A [`Plant`] maps an action to an outcome and can only be run forward; a
//! [`PlantFactory`] builds one per worker. A physics crate needs only this crate to be a
//! plant: trace [`features`], scripted experiments ([`script`]) and machines with faults
//! as diagnosis plants ([`script_plant`]) live here too, so that the FMU built over the
//! same physics links none of gdmi-core's numerics. gdmi-core re-exports every module
//! under the same path (`gdmi_core::Plant`, `gdmi_core::features`, ...).

mod fault_machine;
pub mod features;
pub mod plant;
pub mod script;
pub mod script_plant;
pub mod status;

pub use plant::{Plant, PlantError, PlantFactory};
