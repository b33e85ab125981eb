//! The arm plant itself: forward kinematics from joint angles (clamped, or frozen) to
//! the outputs its configuration names, and the runtime freeze that changes it mid-run.

use gdmi_plant::{Plant, PlantError};

use crate::{clearance, ArmConfig, ArmOutput};

/// The arm plant.
#[derive(Debug, Clone)]
pub struct Arm {
    config: ArmConfig,
    /// The angles of the last executed configuration (the arm's present state).
    angles: Vec<f64>,
    /// Frozen joints now, including any runtime freeze that has happened.
    frozen: Vec<Option<f64>>,
    calls: usize,
}

impl Arm {
    pub fn new(config: ArmConfig) -> Self {
        let angles = config
            .frozen
            .iter()
            .map(|f| f.unwrap_or(0.0))
            .collect::<Vec<_>>();
        Arm {
            frozen: config.frozen.clone(),
            angles,
            config,
            calls: 0,
        }
    }

    pub fn config(&self) -> &ArmConfig {
        &self.config
    }

    /// The angles the arm actually takes for a commanded action: frozen joints keep their
    /// angle, the others are clamped to their limits.
    fn effective_angle(&self, i: usize, commanded: f64) -> f64 {
        match self.frozen[i] {
            Some(angle) => angle,
            None => {
                let (lo, hi) = self.config.limits[i];
                commanded.clamp(lo, hi)
            }
        }
    }

    /// The base, every joint and the end effector, for drawing the arm.
    pub fn joint_positions(&self, action: &[f64]) -> Vec<[f64; 2]> {
        let mut points = vec![self.config.base];
        let (mut x, mut y, mut phi) = (self.config.base[0], self.config.base[1], 0.0);
        for (i, &l) in self.config.links.iter().enumerate() {
            phi += self.effective_angle(i, action[i]);
            x += l * phi.cos();
            y += l * phi.sin();
            points.push([x, y]);
        }
        points
    }
}

impl Plant for Arm {
    fn action_dim(&self) -> usize {
        self.config.links.len()
    }

    fn outcome_dim(&self) -> usize {
        self.config.outputs.len()
    }

    fn execute(&mut self, action: &[f64], outcome: &mut [f64]) -> Result<(), PlantError> {
        if action.len() != self.config.links.len() || outcome.len() != self.config.outputs.len() {
            return Err(PlantError::Failed(format!(
                "the arm takes {} joint angles and gives {} outcomes, got {} and {}",
                self.config.links.len(),
                self.config.outputs.len(),
                action.len(),
                outcome.len()
            )));
        }
        let (mut x, mut y, mut phi) = (self.config.base[0], self.config.base[1], 0.0);
        let mut points = Vec::with_capacity(self.config.links.len() + 1);
        points.push([x, y]);
        for (i, &l) in self.config.links.iter().enumerate() {
            let theta = self.effective_angle(i, action[i]);
            self.angles[i] = theta;
            phi += theta;
            let (s, c) = phi.sin_cos();
            x += l * c;
            y += l * s;
            points.push([x, y]);
        }
        for (o, kind) in outcome.iter_mut().zip(&self.config.outputs) {
            *o = match *kind {
                ArmOutput::X => x,
                ArmOutput::Y => y,
                ArmOutput::Orientation => wrap_angle(phi),
                ArmOutput::JointX(j) => points[j.min(points.len() - 1)][0],
                ArmOutput::JointY(j) => points[j.min(points.len() - 1)][1],
                ArmOutput::Clearance => clearance(&points, &self.config.obstacles),
            };
        }
        self.calls += 1;
        if let Some(f) = self.config.runtime_freeze {
            if self.calls == f.after_calls {
                self.frozen[f.joint] = Some(self.angles[f.joint]);
            }
        }
        Ok(())
    }

    fn state_dim(&self) -> usize {
        self.config.links.len()
    }

    /// The present joint angles, divided by π.
    fn state(&self, state: &mut [f64]) {
        for (s, a) in state.iter_mut().zip(&self.angles) {
            *s = a / std::f64::consts::PI;
        }
    }

    fn reset(&mut self) {
        *self = Arm::new(self.config.clone());
    }
}

/// Wraps an angle into (−π, π].
pub fn wrap_angle(a: f64) -> f64 {
    use std::f64::consts::{PI, TAU};
    let w = (a + PI).rem_euclid(TAU) - PI;
    if w <= -PI {
        w + TAU
    } else {
        w
    }
}

#[cfg(test)]
#[path = "arm_tests.rs"]
mod tests;
