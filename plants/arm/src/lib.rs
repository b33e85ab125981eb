//! The built-in N-link planar arm: joint angles in, end-effector position out.
//!
//! Joint `i` turns link `i` relative to link `i − 1` (the first relative to the x axis);
//! angles are in radians, lengths in the user's unit. A joint can be frozen at an angle
//! from the start, or freeze at run time after a given number of plant calls (the seed's
//! 4.3 experiment: the plant changes under the learner's feet).

mod arm;
mod config;
mod obstacles;
mod reach;

pub use arm::{wrap_angle, Arm};
pub use config::{ArmConfig, ArmOutput, RuntimeFreeze};
pub use obstacles::{clearance, segment_distance, Obstacle};

use gdmi_plant::{Plant, PlantError, PlantFactory};

/// Builds arms from one configuration.
#[derive(Debug, Clone)]
pub struct ArmFactory {
    pub config: ArmConfig,
}

impl PlantFactory for ArmFactory {
    fn describe(&self) -> String {
        format!("planar arm with {} links", self.config.links.len())
    }

    fn fingerprint(&self) -> String {
        let c = &self.config;
        format!(
            "arm links {:?} base {:?} limits {:?} frozen {:?} freeze {:?} outputs {:?}{}",
            c.links,
            c.base,
            c.limits,
            c.frozen,
            c.runtime_freeze,
            c.outputs,
            // Arms without obstacles keep the fingerprint they had before obstacles.
            if c.obstacles.is_empty() {
                String::new()
            } else {
                format!(" obstacles {:?}", c.obstacles)
            }
        )
    }

    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(Arm::new(self.config.clone())))
    }
}
