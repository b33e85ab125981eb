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
use crate::test_support::{two_link_problem, TwoLink};
use std::sync::Arc;

fn problem() -> Problem {
    let actions = vec![
        Component::linear("q1", "rad", -3.0, 3.0),
        Component::linear("q2", "rad", -3.0, 3.0),
    ];
    two_link_problem(actions, "", 0.03, 10)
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
