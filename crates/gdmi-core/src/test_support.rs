//! What several of gdmi-core's unit tests share: a small two-link arm written out here
//! (core's tests need no plant crate), its problem and the learner their problems use.

use crate::encoding::Component;
use crate::mlp::MlpConfig;
use crate::plant::PlantFactory;
use crate::problem::{GoalComponent, Problem};
use crate::{Plant, PlantError};
use std::sync::Arc;

/// A two-link planar arm (links 1.0 and 0.7), joint angles in, (x, y) out, counting its
/// own executions.
#[derive(Clone, Default)]
pub(crate) struct TwoLink {
    pub(crate) calls: usize,
}

impl Plant for TwoLink {
    fn action_dim(&self) -> usize {
        2
    }
    fn outcome_dim(&self) -> usize {
        2
    }
    fn execute(&mut self, a: &[f64], o: &mut [f64]) -> Result<(), PlantError> {
        self.calls += 1;
        o[0] = a[0].cos() + 0.7 * (a[0] + a[1]).cos();
        o[1] = a[0].sin() + 0.7 * (a[0] + a[1]).sin();
        Ok(())
    }
}

impl PlantFactory for TwoLink {
    fn describe(&self) -> String {
        "two-link arm".into()
    }
    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(TwoLink::default()))
    }
}

/// A tanh network with `hidden` hidden layers and a linear output (its sizes set by the
/// problem).
pub(crate) fn tanh_learner(hidden: Vec<usize>) -> MlpConfig {
    MlpConfig::tanh(hidden)
}

/// A problem on [`TwoLink`]: `actions`, the goal (x, y) over the arm's reach (±1.7, in
/// `unit`) within `tolerance`, and a tanh learner with `hidden` hidden units.
pub(crate) fn two_link_problem(
    actions: Vec<Component>,
    unit: &str,
    tolerance: f64,
    hidden: usize,
) -> Problem {
    let goal = ["x", "y"]
        .iter()
        .map(|n| GoalComponent::target(Component::linear(n, unit, -1.7, 1.7), tolerance))
        .collect();
    Problem::new(
        Arc::new(TwoLink::default()),
        actions,
        goal,
        tanh_learner(vec![hidden]),
        false,
        0,
    )
}
