//! A method solves one goal on a plant, counting its plant calls. GDMI and every baseline
//! stand behind this one face, so that comparisons count identically.

use crate::learner::InverseModel;
use crate::plant::{check_finite, Plant, PlantError};
use crate::problem::Problem;
use crate::projector::Projector;
use crate::rng::Rng;
use crate::trace::{CallKind, CallRecord, Observer};
use serde::Serialize;

/// How a goal's run ended.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum GoalOutcome {
    /// An outcome within tolerance of the goal in every component.
    Reached,
    /// The plant-call cap was spent without reaching the goal.
    Exhausted,
    /// The plant failed on the last call; the message says why.
    PlantFailed { message: String },
    /// An action could not be put into the feasible set (the projection's solver did
    /// not solve); the message says why. Nothing infeasible was executed.
    ProjectionFailed { message: String },
}

impl From<crate::projector::ProjectionError> for GoalOutcome {
    fn from(e: crate::projector::ProjectionError) -> Self {
        GoalOutcome::ProjectionFailed {
            message: e.to_string(),
        }
    }
}

/// The result of one goal's run: the best action found and what it cost.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GoalResult {
    pub goal: Vec<f64>,
    pub outcome: GoalOutcome,
    /// Plant calls spent on this goal (every call, failed ones included).
    pub plant_calls: usize,
    /// Distance to the goal of the best outcome reached.
    pub error: f64,
    /// The action that gave the best outcome (physical units).
    pub action: Vec<f64>,
    /// The best outcome reached (physical units).
    pub reached_outcome: Vec<f64>,
    pub perturbations: usize,
    pub jolts: usize,
}

impl GoalResult {
    pub fn reached(&self) -> bool {
        self.outcome == GoalOutcome::Reached
    }
}

/// What a method works with for one goal: the problem, a plant, the learner it starts
/// from (fresh, or carried over from earlier goals), a generator, and an observer.
pub struct SolveContext<'a> {
    pub problem: &'a Problem,
    pub plant: &'a mut dyn Plant,
    pub net: &'a mut dyn InverseModel,
    /// This worker's projector (projections may keep solver state between calls).
    pub projector: &'a mut Projector,
    pub rng: &'a mut Rng,
    pub observer: &'a mut dyn Observer,
    /// The most plant calls this goal may use.
    pub max_calls: usize,
}

impl SolveContext<'_> {
    /// One counted plant call, the same for every method: increments `calls`, executes
    /// `action`, refuses a non-finite outcome, and reports the call to the observer.
    /// Returns the outcome's distance to `goal`, or why the call failed (still a call).
    pub fn call(
        &mut self,
        calls: &mut usize,
        kind: CallKind,
        goal: &[f64],
        action: &[f64],
        outcome: &mut [f64],
    ) -> Result<f64, PlantError> {
        let problem = self.problem;
        counted_call(
            &mut *self.plant,
            &mut *self.observer,
            calls,
            kind,
            goal,
            action,
            outcome,
            |o| problem.error(goal, o),
        )
    }
}

/// The one counted plant call of gdmi, shared by goals' runs ([`SolveContext::call`]) and
/// training phases (a sample of a random action, with no goal): increments `calls`,
/// executes `action`, refuses a non-finite outcome, and reports the call to the
/// observer with `error` of the outcome (NaN when the call failed). Returns that error,
/// or why the call failed (still a call).
#[allow(clippy::too_many_arguments)]
pub fn counted_call(
    plant: &mut dyn Plant,
    observer: &mut dyn Observer,
    calls: &mut usize,
    kind: CallKind,
    goal: &[f64],
    action: &[f64],
    outcome: &mut [f64],
    error: impl FnOnce(&[f64]) -> f64,
) -> Result<f64, PlantError> {
    *calls += 1;
    let executed = plant
        .execute(action, outcome)
        .and_then(|()| check_finite(outcome));
    let error = match &executed {
        Ok(()) => error(outcome),
        Err(_) => f64::NAN,
    };
    observer.on_call(&CallRecord {
        call: *calls,
        kind,
        goal,
        action,
        outcome: executed.is_ok().then_some(&*outcome),
        error,
    });
    executed.map(|()| error)
}

/// What a method's training phase works with: the problem, one plant, the learner to
/// train (per-goal runs start from a copy of it), a generator, an observer of the phase's
/// plant calls, and the most plant calls it may make.
pub struct TrainContext<'a> {
    pub problem: &'a Problem,
    pub plant: &'a mut dyn Plant,
    pub net: &'a mut dyn InverseModel,
    pub projector: &'a mut Projector,
    pub rng: &'a mut Rng,
    pub observer: &'a mut dyn Observer,
    /// The most plant calls training may use.
    pub budget: usize,
}

/// What a training phase cost, counted apart from any goal's calls.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct TrainingReport {
    /// Plant calls made (every call, failed ones included).
    pub plant_calls: usize,
    /// Calls whose outcome was unusable (skipped as training samples).
    pub plant_failures: usize,
    /// Random actions the projector could not make feasible: skipped, never executed, so
    /// neither calls nor plant failures.
    pub projection_failures: usize,
}

/// A way of finding an action for a goal.
pub trait Method: Send + Sync {
    /// The name users select it by (`gdmi-paper`, `direct`, ...).
    fn name(&self) -> &str;

    /// Learns about the plant before any goal (the baselines' sampling phase), leaving
    /// the trained learner in `ctx.net` and anything else it learned in `self`. Returns
    /// `None` for methods without such a phase (`gdmi-paper`, `dls`): their goals each
    /// start from a fresh learner.
    fn train(&mut self, _ctx: &mut TrainContext<'_>) -> Option<TrainingReport> {
        None
    }

    /// Solves `goal` (physical units), spending at most `ctx.max_calls` plant calls.
    fn solve(&self, ctx: &mut SolveContext<'_>, goal: &[f64]) -> GoalResult;
}
