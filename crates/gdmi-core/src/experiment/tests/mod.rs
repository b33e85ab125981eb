//! The experiments on a small two-link arm written here (gdmi-core knows no plant crate):
//! the arm, its problem and the settings every experiment's tests share, one file of
//! tests per experiment module.

mod aba;
mod fault;
mod frozen;
mod hidden;
mod leg;

use super::*;
use crate::encoding::Component;
use crate::mlp::{Activation, MlpConfig};
use crate::problem::GoalComponent;
use std::sync::Arc;

/// A two-link planar arm (links 1.0 and 0.7), joint angles in, (x, y) out.
#[derive(Clone)]
struct TwoLink;
impl Plant for TwoLink {
    fn action_dim(&self) -> usize {
        2
    }
    fn outcome_dim(&self) -> usize {
        2
    }
    fn execute(&mut self, a: &[f64], o: &mut [f64]) -> Result<(), PlantError> {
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
        Ok(Box::new(TwoLink))
    }
}

fn problem() -> Problem {
    let actions = vec![
        Component::linear("q1", "rad", -3.0, 3.0),
        Component::linear("q2", "rad", -3.0, 3.0),
    ];
    let goal = ["x", "y"]
        .iter()
        .map(|n| GoalComponent::target(Component::linear(n, "", -1.7, 1.7), 0.03))
        .collect();
    let learner = MlpConfig {
        inputs: 0,
        outputs: 0,
        hidden: vec![10],
        hidden_activation: Activation::Tanh,
        output_activation: Activation::Linear,
        init_scale: 1.0,
    };
    Problem::new(Arc::new(TwoLink), actions, goal, learner, false, 0)
}

fn settings(trials: usize) -> ExperimentSettings {
    ExperimentSettings {
        trials,
        seed: 5,
        max_calls: 600,
        stall_window: 100,
    }
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}
