//! Where evaluation goals come from.

use crate::plant::{check_finite, PlantError};
use crate::problem::Problem;
use crate::rng::Rng;
use rand::Rng as _;
use serde::{Deserialize, Serialize};

/// How to draw random reachable goals.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum GoalSampler {
    /// The outcomes of uniformly random actions: reachable by construction, distributed
    /// as the plant maps the action box (the default). These calls are not charged to
    /// any method.
    Actions,
    /// Uniform by area over an annulus `r_min ≤ |g − center| ≤ r_max` of a 2-D goal.
    Disk {
        center: [f64; 2],
        r_min: f64,
        r_max: f64,
    },
    /// Uniform over the goal components' ranges (not necessarily reachable).
    Box,
}

impl GoalSampler {
    /// Draws `n` goals from `rng`, in physical units.
    pub fn sample(
        &self,
        problem: &Problem,
        n: usize,
        rng: &mut Rng,
    ) -> Result<Vec<Vec<f64>>, PlantError> {
        match self {
            GoalSampler::Actions => {
                let mut plant = problem.plant.build()?;
                let mut goals = Vec::with_capacity(n);
                let mut outcome = vec![0.0; problem.goal_dim()];
                while goals.len() < n {
                    let action: Vec<f64> = problem
                        .actions
                        .components()
                        .iter()
                        .map(|c| rng.gen_range(c.lo..=c.hi))
                        .collect();
                    plant.reset();
                    plant.execute(&action, &mut outcome)?;
                    check_finite(&outcome)?;
                    goals.push(outcome.clone());
                }
                Ok(goals)
            }
            GoalSampler::Disk {
                center,
                r_min,
                r_max,
            } => Ok((0..n)
                .map(|_| {
                    let u: f64 = rng.gen();
                    let r = (r_min * r_min + u * (r_max * r_max - r_min * r_min)).sqrt();
                    let phi = rng.gen_range(-std::f64::consts::PI..std::f64::consts::PI);
                    vec![center[0] + r * phi.cos(), center[1] + r * phi.sin()]
                })
                .collect()),
            GoalSampler::Box => Ok((0..n)
                .map(|_| {
                    problem
                        .goal
                        .iter()
                        .map(|g| rng.gen_range(g.component.lo..=g.component.hi))
                        .collect()
                })
                .collect()),
        }
    }
}
