//! `gdmi-paper`: the seed's loop (section 3), literally, with the two remedies the seed
//! names — perturbation when the net is stuck, and a patience jolt.
//!
//! ```text
//! A = project(net(G, S))
//! loop:
//!     G' = plant(A)                  # the only plant call of an iteration
//!     if reached(G', G): done
//!     A' = net(G', S)                # second pass, not executed
//!     if |A - A'| < stuck:           # "A = A' but G != G'"
//!         A = project(A + noise)     # A*, executed next
//!         continue
//!     train net at (G', S) toward A  # A is the target
//!     if no better error for `patience` calls: A = project(net(G, S) + jolt noise)
//!     else: A = project(net(G, S))
//! ```
//! Distances between actions, the stuck threshold, perturbations and jolts are all in
//! network units, so one setting suits actions of any physical scale.

use crate::method::{GoalOutcome, GoalResult, Method, SolveContext};
use crate::plant::{Plant, PlantError};
use crate::problem::Problem;
use crate::trace::CallKind;
use rand_distr::{Distribution as _, StandardNormal};
use serde::{Deserialize, Serialize};

/// When the learner counts as stuck: `|A − A′| < absolute + relative · e`, where `e` is
/// the distance from G′ to G in network units (a larger miss tolerates less agreement).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct StuckThreshold {
    pub absolute: f64,
    pub relative: f64,
}

/// The settings of the seed's loop. Checked once by whoever builds them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperSettings {
    /// SGD step size of the one training step per iteration.
    pub learning_rate: f64,
    pub stuck: StuckThreshold,
    /// Standard deviation of the perturbation A → A*, per network unit.
    pub perturbation: f64,
    /// Calls without a better error before a jolt; 0 turns jolts off.
    pub patience: usize,
    /// Standard deviation of a jolt, per network unit.
    pub jolt: f64,
}

impl Default for PaperSettings {
    fn default() -> Self {
        PaperSettings {
            learning_rate: 0.2,
            stuck: StuckThreshold {
                absolute: 1e-3,
                relative: 0.3,
            },
            perturbation: 0.5,
            patience: 100,
            jolt: 0.5,
        }
    }
}

/// The `gdmi-paper` method.
#[derive(Debug, Clone, Default)]
pub struct GdmiPaper {
    pub settings: PaperSettings,
}

impl Method for GdmiPaper {
    fn name(&self) -> &str {
        "gdmi-paper"
    }

    fn solve(&self, ctx: &mut SolveContext<'_>, goal: &[f64]) -> GoalResult {
        let mut run = PaperRun::new(ctx, goal);
        loop {
            if let Some(outcome) = run.step(&self.settings, ctx) {
                return run.finish(outcome);
            }
        }
    }
}

/// One goal's run of the loop, as a state machine: [`PaperRun::step`] makes exactly one
/// plant call. Every buffer is allocated here, once.
pub struct PaperRun<'p> {
    problem: &'p Problem,
    goal: Vec<f64>,
    /// enc(G), and the learner's input buffer [code ‖ S].
    goal_code: Vec<f64>,
    /// What the learner is asked for: `goal_code`, with bounds already met held where
    /// the last outcome put them.
    ask_code: Vec<f64>,
    input: Vec<f64>,
    /// The action to execute next, physical and coded; where it came from.
    action: Vec<f64>,
    action_code: Vec<f64>,
    kind: CallKind,
    outcome: Vec<f64>,
    outcome_code: Vec<f64>,
    second_pass: Vec<f64>,
    calls: usize,
    perturbations: usize,
    jolts: usize,
    best_error: f64,
    best_call: usize,
    best_action: Vec<f64>,
    best_outcome: Vec<f64>,
    /// Set when the next action could not be projected: the run ends with it.
    unprojected: Option<crate::projector::ProjectionError>,
}

impl<'p> PaperRun<'p> {
    /// Sets up the run and makes the first proposal A = project(net(G, S)).
    pub fn new(ctx: &mut SolveContext<'p>, goal: &[f64]) -> Self {
        let problem = ctx.problem;
        // One-sided components are asked for a little inside their bound.
        let goal_code = problem.aim_code(goal);
        let mut run = PaperRun {
            problem,
            goal: goal.to_vec(),
            ask_code: goal_code.clone(),
            goal_code,
            input: vec![0.0; ctx.net.input_dim()],
            action: vec![0.0; problem.action_dim()],
            action_code: vec![0.0; problem.actions.width()],
            kind: CallKind::Proposed,
            outcome: vec![0.0; problem.goal_dim()],
            outcome_code: vec![0.0; problem.goal_codec.width()],
            second_pass: vec![0.0; problem.actions.width()],
            calls: 0,
            perturbations: 0,
            jolts: 0,
            best_error: f64::INFINITY,
            best_call: 0,
            best_action: vec![f64::NAN; problem.action_dim()],
            best_outcome: vec![f64::NAN; problem.goal_dim()],
            unprojected: None,
        };
        run.propose(ctx, None);
        run
    }

    /// Plant calls made so far.
    pub fn calls(&self) -> usize {
        self.calls
    }

    /// One iteration: execute the pending action, learn from its outcome, and choose the
    /// next action. Returns how the run ended, if it did.
    pub fn step(
        &mut self,
        settings: &PaperSettings,
        ctx: &mut SolveContext<'_>,
    ) -> Option<GoalOutcome> {
        let problem = self.problem;
        if let Some(e) = self.unprojected.take() {
            return Some(e.into());
        }
        let error = match ctx.call(
            &mut self.calls,
            self.kind,
            &self.goal,
            &self.action,
            &mut self.outcome,
        ) {
            Ok(error) => error,
            Err(e) => return Some(failed(e)),
        };
        if error < self.best_error {
            self.best_error = error;
            self.best_call = self.calls;
            self.best_action.copy_from_slice(&self.action);
            self.best_outcome.copy_from_slice(&self.outcome);
        }
        if problem.reached(&self.goal, &self.outcome) {
            self.best_action.copy_from_slice(&self.action);
            self.best_outcome.copy_from_slice(&self.outcome);
            self.best_error = error;
            return Some(GoalOutcome::Reached);
        }
        if self.calls >= ctx.max_calls {
            return Some(GoalOutcome::Exhausted);
        }

        // Second pass: what the net would do for the outcome it actually reached.
        problem
            .goal_codec
            .encode(&self.outcome, &mut self.outcome_code);
        fill_input(
            &mut self.input,
            &self.outcome_code,
            ctx.plant,
            problem.state_input,
        );
        ctx.net.predict(&self.input, &mut self.second_pass);
        problem.actions.encode(&self.action, &mut self.action_code);
        let disagreement = distance(&self.action_code, &self.second_pass);
        let (settled, _) = problem.settle(&self.goal, &self.goal_code, &self.outcome_code);
        let miss = distance(&settled, &self.goal_code);
        self.ask_code = problem.keep_met(&self.goal, &self.goal_code, &self.outcome_code);
        if disagreement < settings.stuck.absolute + settings.stuck.relative * miss {
            // A = A′ but G ≠ G′: nothing to learn; perturb A to A* and try that.
            self.perturbations += 1;
            self.kind = CallKind::Perturbed;
            let code = std::mem::take(&mut self.action_code);
            self.set_action_from_code(code, settings.perturbation, ctx);
            return None;
        }
        // A would have been right had the goal been G′.
        ctx.net
            .train_last(&self.action_code, settings.learning_rate);
        if settings.patience > 0 && self.calls - self.best_call >= settings.patience {
            self.jolts += 1;
            self.best_call = self.calls;
            self.propose(ctx, Some(settings.jolt));
        } else {
            self.propose(ctx, None);
        }
        None
    }

    /// The result, once `step` has returned an outcome.
    pub fn finish(self, outcome: GoalOutcome) -> GoalResult {
        GoalResult {
            goal: self.goal,
            outcome,
            plant_calls: self.calls,
            error: self.best_error,
            action: self.best_action,
            reached_outcome: self.best_outcome,
            perturbations: self.perturbations,
            jolts: self.jolts,
        }
    }

    /// A = project(net(G, S)), optionally jolted by noise of the given size.
    fn propose(&mut self, ctx: &mut SolveContext<'_>, jolt: Option<f64>) {
        fill_input(
            &mut self.input,
            &self.ask_code,
            ctx.plant,
            self.problem.state_input,
        );
        let mut code = std::mem::take(&mut self.action_code);
        ctx.net.predict(&self.input, &mut code);
        match jolt {
            Some(size) => {
                self.kind = CallKind::Jolt;
                self.set_action_from_code(code, size, ctx);
            }
            None => {
                self.kind = CallKind::Proposed;
                self.problem.actions.decode(&code, &mut self.action);
                self.unprojected = ctx.projector.project(&mut self.action).err();
                self.action_code = code;
            }
        }
    }

    /// A = project(decode(code + N(0, size²))).
    fn set_action_from_code(&mut self, mut code: Vec<f64>, size: f64, ctx: &mut SolveContext<'_>) {
        for c in &mut code {
            let n: f64 = StandardNormal.sample(ctx.rng);
            *c += size * n;
        }
        self.problem.actions.decode(&code, &mut self.action);
        self.unprojected = ctx.projector.project(&mut self.action).err();
        self.action_code = code;
    }
}

fn failed(e: PlantError) -> GoalOutcome {
    GoalOutcome::PlantFailed {
        message: e.to_string(),
    }
}

/// The learner's input: a goal code, then the plant's state when the problem asks for it.
fn fill_input(input: &mut [f64], code: &[f64], plant: &mut dyn Plant, state: bool) {
    let n = code.len();
    input[..n].copy_from_slice(code);
    if state {
        plant.state(&mut input[n..]);
    }
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

#[cfg(test)]
#[path = "gdmi_paper_tests.rs"]
mod tests;
