//! The methods GDMI is compared against, behind the same [`Method`](crate::Method) face
//! and counting plant calls the same way:
//!
//! - [`Direct`] — direct inverse modeling (the seed's 3.1): learn outcome → action from
//!   random samples, then one call per goal;
//! - [`Indirect`] — indirect inverse modeling with a distal teacher (the seed's 3.2): a
//!   forward model learned from random samples carries goal-space errors back to the
//!   inverse net, before and during each goal's run;
//! - [`Dls`] — damped least squares on a finite-difference Jacobian, a classical
//!   black-box solver that learns nothing between goals.

mod direct;
mod dls;
mod indirect;

pub use direct::{Direct, DirectSettings};
pub use dls::{Dls, DlsSettings};
pub use indirect::{Indirect, IndirectSettings};

use crate::learner::InverseModel;
use crate::method::{
    counted_call, GoalOutcome, GoalResult, SolveContext, TrainContext, TrainingReport,
};
use crate::plant::Plant;
use crate::problem::Problem;
use crate::trace::CallKind;
use rand::seq::SliceRandom;

/// The bookkeeping of one goal's run shared by the baselines: every plant call counted,
/// reported to the observer, and checked against the goal; the best outcome kept.
struct Tally {
    goal: Vec<f64>,
    calls: usize,
    outcome: Vec<f64>,
    best_error: f64,
    best_action: Vec<f64>,
    best_outcome: Vec<f64>,
}

impl Tally {
    fn new(problem: &Problem, goal: &[f64]) -> Self {
        Tally {
            goal: goal.to_vec(),
            calls: 0,
            outcome: vec![0.0; problem.goal_dim()],
            best_error: f64::INFINITY,
            best_action: vec![f64::NAN; problem.action_dim()],
            best_outcome: vec![f64::NAN; problem.goal_dim()],
        }
    }

    /// One plant call on the feasible `action`. Returns how the run ends when this call
    /// ends it: the goal reached, the plant failed, or the cap spent. Otherwise the
    /// outcome is in [`Tally::outcome`].
    fn call(
        &mut self,
        ctx: &mut SolveContext<'_>,
        action: &[f64],
        kind: CallKind,
    ) -> Option<GoalOutcome> {
        let error = match ctx.call(&mut self.calls, kind, &self.goal, action, &mut self.outcome) {
            Ok(error) => error,
            Err(e) => {
                return Some(GoalOutcome::PlantFailed {
                    message: e.to_string(),
                })
            }
        };
        let reached = ctx.problem.reached(&self.goal, &self.outcome);
        if reached || error < self.best_error {
            self.best_error = error;
            self.best_action.copy_from_slice(action);
            self.best_outcome.copy_from_slice(&self.outcome);
        }
        if reached {
            Some(GoalOutcome::Reached)
        } else if self.calls >= ctx.max_calls {
            Some(GoalOutcome::Exhausted)
        } else {
            None
        }
    }

    /// The outcome of the last successful call.
    fn outcome(&self) -> &[f64] {
        &self.outcome
    }

    fn finish(self, outcome: GoalOutcome, jolts: usize) -> GoalResult {
        GoalResult {
            goal: self.goal,
            outcome,
            plant_calls: self.calls,
            error: self.best_error,
            action: self.best_action,
            reached_outcome: self.best_outcome,
            perturbations: 0,
            jolts,
        }
    }
}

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
    let state_dim = state_width(problem, ctx.plant);
    let mut samples = Samples {
        actions: Vec::with_capacity(ctx.budget),
        outcomes: Vec::with_capacity(ctx.budget),
        states: Vec::with_capacity(ctx.budget),
    };
    let mut report = TrainingReport::default();
    let mut outcome = vec![0.0; problem.goal_dim()];
    let mut state = vec![0.0; state_dim];
    for _ in 0..ctx.budget {
        let Ok(action) = crate::sampler::feasible_action(problem, ctx.projector, ctx.rng) else {
            // Not executed: nothing infeasible reaches the plant.
            report.projection_failures += 1;
            continue;
        };
        ctx.plant.state(&mut state);
        let executed = counted_call(
            &mut *ctx.plant,
            &mut *ctx.observer,
            &mut report.plant_calls,
            CallKind::Probe,
            &[],
            &action,
            &mut outcome,
            |_| f64::NAN,
        );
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
    (samples, report)
}

/// Width of the state S the learners see beside their input (0 without a state input).
fn state_width(problem: &Problem, plant: &dyn Plant) -> usize {
    if problem.state_input {
        plant.state_dim()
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
