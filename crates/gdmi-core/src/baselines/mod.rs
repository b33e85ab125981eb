//! The methods GDMI is compared against, behind the same [`Method`](crate::Method) face
//! and counting plant calls the same way:
//!
//! - [`Direct`] — direct inverse modeling (the seed's 3.1): learn outcome → action from
//!   random samples, then one call per goal;
//! - [`Indirect`] — indirect inverse modeling with a distal teacher (the seed's 3.2): a
//!   forward model learned from random samples carries goal-space errors back to the
//!   inverse net, before and during each goal's run;
//! - [`Dls`] — damped least squares on a finite-difference Jacobian, a classical
//!   black-box solver that learns nothing between goals;
//! - [`Lm`] — Levenberg–Marquardt as MINPACK implements it (SciPy's
//!   `least_squares(method="lm")`), the strongest of the kind.

mod direct;
mod dls;
mod indirect;
mod lm;
#[cfg(test)]
mod lm_tests;

pub use direct::{Direct, DirectSettings};
pub use dls::{Dls, DlsSettings};
pub use indirect::{Indirect, IndirectSettings};
pub use lm::{Lm, LmSettings};

use crate::learner::InverseModel;
use crate::method::{TrainContext, TrainingReport};
use crate::problem::Problem;
use crate::trace::CallKind;
use rand::seq::SliceRandom;

/// The training samples of a learned baseline, in network units.
struct Samples {
    /// Coded actions executed.
    actions: Vec<Vec<f64>>,
    /// Coded outcomes they produced.
    outcomes: Vec<Vec<f64>>,
    /// The plant's state S before each call (empty when the problem has no state input).
    states: Vec<Vec<f64>>,
}

/// Executes `ctx.budget` uniformly random feasible actions (box draws that break a
/// constraint are drawn again, as the goal sampler does, so samples do not pile up on the
/// boundary), each a counted plant call reported as a probe; failed calls are counted and
/// skipped, and so are failed projections (apart: they make no call).
fn sample_plant(ctx: &mut TrainContext<'_>) -> (Samples, TrainingReport) {
    let problem = ctx.problem;
    let budget = ctx.budget;
    let (mut plant, _, projector, rng) = ctx.split();
    let state_dim = state_width(problem, plant.state_dim());
    let mut samples = Samples {
        actions: Vec::with_capacity(budget),
        outcomes: Vec::with_capacity(budget),
        states: Vec::with_capacity(budget),
    };
    let mut report = TrainingReport::default();
    let mut outcome = vec![0.0; problem.goal_dim()];
    let mut state = vec![0.0; state_dim];
    for _ in 0..budget {
        let Ok(action) = crate::sampler::feasible_action(problem, projector, rng) else {
            // Not executed: nothing infeasible reaches the plant.
            report.projection_failures += 1;
            continue;
        };
        plant.state(&mut state);
        let executed = plant.execute(CallKind::Probe, &[], &action, &mut outcome, |_| f64::NAN);
        if executed.is_err() {
            report.plant_failures += 1;
            continue;
        }
        let mut a = vec![0.0; problem.actions.width()];
        problem.actions.encode(&action, &mut a);
        let mut g = vec![0.0; problem.goal_codec.width()];
        problem.goal_codec.encode(&outcome, &mut g);
        samples.actions.push(a);
        samples.outcomes.push(g);
        samples.states.push(state.clone());
    }
    report.plant_calls = plant.calls();
    (samples, report)
}

/// Width of the state S the learners see beside their input (0 without a state input),
/// for a plant whose state is `state_dim` wide.
fn state_width(problem: &Problem, state_dim: usize) -> usize {
    if problem.state_input {
        state_dim
    } else {
        0
    }
}

/// `[code ‖ state]` into `input`.
fn join(input: &mut [f64], code: &[f64], state: &[f64]) {
    input[..code.len()].copy_from_slice(code);
    input[code.len()..].copy_from_slice(state);
}

/// Plain SGD over shuffled pairs for `epochs` passes; `inputs[i]` → `targets[i]`.
fn fit(
    net: &mut dyn InverseModel,
    inputs: &[Vec<f64>],
    targets: &[Vec<f64>],
    epochs: usize,
    learning_rate: f64,
    rng: &mut crate::rng::Rng,
) {
    let mut order: Vec<usize> = (0..inputs.len()).collect();
    for _ in 0..epochs {
        order.shuffle(rng);
        for &i in &order {
            net.train(&inputs[i], &targets[i], learning_rate);
        }
    }
}

/// The goal's tolerance expressed in network units: the smallest code change that one
/// tolerance in every goal component makes (for stopping model-only iterations).
fn code_tolerance(problem: &Problem, goal: &[f64]) -> f64 {
    let w = problem.goal_codec.width();
    let (mut at, mut moved) = (vec![0.0; w], vec![0.0; w]);
    problem.goal_codec.encode(goal, &mut at);
    let shifted: Vec<f64> = goal
        .iter()
        .zip(&problem.goal)
        .map(|(g, c)| g + c.tolerance)
        .collect();
    problem.goal_codec.encode(&shifted, &mut moved);
    at.iter()
        .zip(&moved)
        .map(|(a, b)| (a - b).abs())
        .filter(|d| *d > 0.0)
        .fold(f64::INFINITY, f64::min)
}

#[cfg(test)]
mod tests;
