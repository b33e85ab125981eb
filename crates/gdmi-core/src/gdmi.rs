//! `gdmi`: goal-directed model inversion that a user would choose — beyond the seed.
//!
//! It keeps the seed's core idea — every executed action A with outcome G′ is a true
//! inverse sample, "right had the goal been G′" — and adds what the seed's loop lacks:
//!
//! * **hindsight replay**: the learner trains on every (G′ → A) pair seen, not just the
//!   last one, for several steps per plant call (compute is cheap, calls are not);
//! * **the GDMI step as a correction**: the next action is `A + net(G) − net(G′)` — the
//!   difference the learner believes the goal difference needs — rather than `net(G)`,
//!   so a learner that is right only up to an offset still lands on the goal;
//! * **a secant model when the learner is not yet good**: a local linear model of the
//!   plant, started from finite differences and updated by Broyden's rule from every
//!   call, gives damped least-squares steps (the seed notes the learner need not be a
//!   network); a trust region accepts steps that improve and shrinks on those that do not;
//! * **restarts** when a run stalls (a local minimum, a singular configuration).
//!
//! All steps are taken in network units, where every component's range is [-1, 1].

use crate::method::{GoalOutcome, GoalResult, Method, SolveContext};

use crate::rng::Rng;
use crate::trace::CallKind;
use nalgebra::{DMatrix, DVector};
use rand::Rng as _;
use serde::{Deserialize, Serialize};

/// Settings of the `gdmi` method.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GdmiSettings {
    /// SGD step size of the learner's training steps.
    pub learning_rate: f64,
    /// Training steps on replayed pairs after every plant call.
    pub replay_steps: usize,
    /// Try learner-correction steps first (pays off once the learner has been trained).
    pub learned_steps: bool,
    /// Initial trust radius of a step, network units.
    pub trust: f64,
    /// Finite-difference step of the secant model's first Jacobian, network units.
    pub probe: f64,
    /// Levenberg–Marquardt damping of the secant step.
    pub damping: f64,
    /// Restart after this many calls (plus one per action component) without a
    /// substantial improvement.
    pub patience: usize,
    /// Restart from the learner's proposal plus noise of this size (network units)
    /// rather than from a uniformly random action; `None` restarts at random.
    pub restart_noise: Option<f64>,
}

impl Default for GdmiSettings {
    fn default() -> Self {
        GdmiSettings {
            learning_rate: 0.05,
            replay_steps: 4,
            learned_steps: true,
            trust: 0.5,
            probe: 0.02,
            damping: 1e-3,
            patience: 10,
            restart_noise: None,
        }
    }
}

/// The `gdmi` method.
#[derive(Debug, Clone, Default)]
pub struct Gdmi {
    pub settings: GdmiSettings,
}

/// Pairs the learner has seen: network input (goal code) → target (action code).
#[derive(Debug, Clone, Default)]
pub struct Memory {
    pub inputs: Vec<Vec<f64>>,
    pub targets: Vec<Vec<f64>>,
    /// The most pairs kept; older ones are overwritten at random.
    pub capacity: usize,
}

impl Memory {
    pub fn with_capacity(capacity: usize) -> Self {
        Memory {
            inputs: vec![],
            targets: vec![],
            capacity,
        }
    }

    /// Stores a pair; once full, it replaces one chosen at random.
    pub fn push(&mut self, input: &[f64], target: &[f64], rng: &mut Rng) {
        if self.inputs.len() < self.capacity.max(1) {
            self.inputs.push(input.to_vec());
            self.targets.push(target.to_vec());
        } else {
            let i = rng.gen_range(0..self.inputs.len());
            self.inputs[i] = input.to_vec();
            self.targets[i] = target.to_vec();
        }
    }

    pub fn len(&self) -> usize {
        self.inputs.len()
    }

    pub fn is_empty(&self) -> bool {
        self.inputs.is_empty()
    }
}

impl Method for Gdmi {
    fn name(&self) -> &str {
        "gdmi"
    }

    fn solve(&self, ctx: &mut SolveContext<'_>, goal: &[f64]) -> GoalResult {
        let mut memory = Memory::with_capacity(4096);
        self.solve_with_memory(ctx, goal, &mut memory)
    }
}

/// Where the search stands for one goal.
struct Search {
    goal: Vec<f64>,
    calls: usize,
    /// The best point of the current attempt (steps start from it), coded.
    best_code: Vec<f64>,
    best_outcome_code: Vec<f64>,
    attempt_error: f64,
    /// The best of all attempts: what the result reports.
    best_error: f64,
    best_action: Vec<f64>,
    best_outcome: Vec<f64>,
    /// The error and call of the attempt's last substantial improvement.
    anchor: (f64, usize),
    perturbations: usize,
    jolts: usize,
}

/// The result of one plant call.
enum Call {
    Done(GoalOutcome),
    Outcome {
        code: Vec<f64>,
        outcome_code: Vec<f64>,
        error: f64,
    },
}

impl Gdmi {
    /// Solves `goal`, training the learner on every pair through `memory` (a fresh one
    /// per goal, or one shared across goals while training).
    pub fn solve_with_memory(
        &self,
        ctx: &mut SolveContext<'_>,
        goal: &[f64],
        memory: &mut Memory,
    ) -> GoalResult {
        let s = &self.settings;
        let problem = ctx.problem;
        // Steps are taken in search coordinates (one per action component, its range
        // mapped onto [-1, 1], turns unwrapped); the learner works in its own codes.
        let (wa, wc, wg) = (
            problem.action_dim(),
            problem.actions.width(),
            problem.goal_codec.width(),
        );
        // One-sided components are aimed a little inside their bound.
        let goal_code = problem.aim_code(goal);
        let mut search = Search {
            goal: goal.to_vec(),
            calls: 0,
            best_code: vec![0.0; wa],
            best_outcome_code: vec![0.0; wg],
            attempt_error: f64::INFINITY,
            best_error: f64::INFINITY,
            best_action: vec![f64::NAN; problem.action_dim()],
            best_outcome: vec![f64::NAN; problem.goal_dim()],
            anchor: (f64::INFINITY, 0),
            perturbations: 0,
            jolts: 0,
        };
        let mut net_out = vec![0.0; wc];
        ctx.net.predict(
            &problem.learner_input(&goal_code, &*ctx.plant),
            &mut net_out,
        );
        let mut proposal = search_of_code(problem, &net_out);

        let mut start_kind = CallKind::Proposed;
        'restart: loop {
            search.attempt_error = f64::INFINITY;
            search.anchor = (f64::INFINITY, search.calls);
            // Start: the learner's proposal (or a random action on a restart).
            let (code, outcome_code, _) =
                match self.call(ctx, &mut search, &proposal, start_kind, memory) {
                    Call::Done(outcome) => return finish(search, outcome),
                    Call::Outcome {
                        code,
                        outcome_code,
                        error,
                    } => (code, outcome_code, error),
                };
            let mut here = (code, outcome_code);
            let mut trust = s.trust;
            // Learner corrections only on the first attempt: on a restart the learner
            // would lead back to the basin that was just left.
            let mut learned = s.learned_steps && search.jolts == 0;
            let mut jacobian: Option<DMatrix<f64>> = None;
            let mut inverse: Option<DMatrix<f64>> = None;
            // Secant steps since the last finite differences.
            let mut age = 0usize;
            loop {
                if search.calls - search.anchor.1 >= s.patience + wa {
                    search.jolts += 1;
                    start_kind = CallKind::Jolt;
                    proposal = self.restart_code(ctx, &goal_code);
                    continue 'restart;
                }
                let base_code = search.best_code.clone();
                let measured = search.best_outcome_code.clone();
                // Bounds already met drop out of the residual (only active ones steer).
                let (base_outcome, active) =
                    problem.settle(goal, &goal_code, &search.best_outcome_code);
                let residual: Vec<f64> = goal_code
                    .iter()
                    .zip(&base_outcome)
                    .map(|(g, o)| g - o)
                    .collect();
                let step = if let (true, Some(b)) = (learned, inverse.as_ref()) {
                    // The learner's inverse Jacobian, corrected by every observed step.
                    (b * DVector::from_column_slice(&residual))
                        .iter()
                        .copied()
                        .collect()
                } else if learned {
                    // The GDMI correction: A + net(G) − net(G′), in the learner's codes.
                    let mut at_goal = vec![0.0; wc];
                    let mut at_outcome = vec![0.0; wc];
                    ctx.net.predict(
                        &problem.learner_input(&goal_code, &*ctx.plant),
                        &mut at_goal,
                    );
                    ctx.net.predict(
                        &problem.learner_input(&base_outcome, &*ctx.plant),
                        &mut at_outcome,
                    );
                    let mut action = action_of_search(problem, &base_code);
                    let mut code = vec![0.0; wc];
                    problem.actions.encode(&action, &mut code);
                    for ((c, g), o) in code.iter_mut().zip(&at_goal).zip(&at_outcome) {
                        *c += g - o;
                    }
                    problem.actions.decode(&code, &mut action);
                    let target = search_of(problem, &action, Some(&base_code));
                    target
                        .iter()
                        .zip(&base_code)
                        .map(|(t, b)| t - b)
                        .collect::<Vec<_>>()
                } else {
                    if jacobian.is_none() {
                        // Finite differences around the best point: one call per unit.
                        let mut j = DMatrix::zeros(wg, wa);
                        for k in 0..wa {
                            let mut probe = base_code.clone();
                            let h = if probe[k] + s.probe > 1.0 {
                                -s.probe
                            } else {
                                s.probe
                            };
                            probe[k] += h;
                            match self.call(ctx, &mut search, &probe, CallKind::Probe, memory) {
                                Call::Done(outcome) => return finish(search, outcome),
                                Call::Outcome {
                                    code, outcome_code, ..
                                } => {
                                    let dk = code[k] - base_code[k];
                                    if dk.abs() > 1e-12 {
                                        for i in 0..wg {
                                            j[(i, k)] = (outcome_code[i] - measured[i]) / dk;
                                        }
                                    }
                                }
                            }
                        }
                        jacobian = Some(j);
                        age = 0;
                        // Probing is an investment, not a lack of progress.
                        search.anchor.1 = search.calls;
                        if search.best_code != base_code {
                            continue; // a probe improved: step from there
                        }
                    }
                    // Units held at a bound by the feasible set cannot follow the step:
                    // solve again without them (one active-set pass).
                    let mut j = jacobian.clone().expect("set above");
                    for (i, _) in active.iter().enumerate().filter(|(_, a)| !**a) {
                        j.row_mut(i).fill(0.0);
                    }
                    let mut step = secant_step(&j, &residual, s.damping);
                    for _ in 0..2 {
                        let trial: Vec<f64> =
                            base_code.iter().zip(&step).map(|(c, d)| c + d).collect();
                        let fed = match project_code(problem, ctx.projector, &trial) {
                            Ok(fed) => fed,
                            Err(e) => return finish(search, e.into()),
                        };
                        let blocked: Vec<usize> = (0..wa)
                            .filter(|&k| {
                                (fed[k] - trial[k]).abs() > 1e-9
                                    && (fed[k] - base_code[k]).abs() < 1e-9
                            })
                            .collect();
                        if blocked.is_empty() {
                            break;
                        }
                        for &k in &blocked {
                            j.column_mut(k).fill(0.0);
                        }
                        step = secant_step(&j, &residual, s.damping);
                    }
                    step
                };
                let norm = step.iter().map(|x| x * x).sum::<f64>().sqrt();
                let scale = if norm > trust { trust / norm } else { 1.0 };
                let target: Vec<f64> = base_code
                    .iter()
                    .zip(&step)
                    .map(|(c, d)| c + scale * d)
                    .collect();
                let before = search.attempt_error;
                let kind = if learned {
                    CallKind::Proposed
                } else {
                    CallKind::Perturbed
                };
                if !learned {
                    search.perturbations += 1; // a secant step, counted as it is made
                }
                let (code, outcome_code) = match self.call(ctx, &mut search, &target, kind, memory)
                {
                    Call::Done(outcome) => return finish(search, outcome),
                    Call::Outcome {
                        code, outcome_code, ..
                    } => (code, outcome_code),
                };
                // Broyden: the secant model learns from every executed step.
                if let Some(j) = jacobian.as_mut() {
                    broyden(j, &here.0, &here.1, &code, &outcome_code);
                    age += 1;
                }
                if learned {
                    // The learner's local inverse, read off the net at no plant cost, then
                    // corrected by Broyden's inverse rule with each observed step.
                    let state = problem.learner_input(&[], &*ctx.plant);
                    let b = inverse.get_or_insert_with(|| {
                        net_inverse_jacobian(problem, ctx.net, &outcome_code, &state, &code)
                    });
                    broyden(b, &here.1, &here.0, &outcome_code, &code);
                }
                here = (code, outcome_code);
                if learned && search.attempt_error >= 0.7 * before {
                    // The learner's steps must pay their way (a good learner cuts the
                    // error by far more); otherwise the secant model takes over.
                    learned = false;
                    trust = s.trust;
                } else if search.attempt_error < before {
                    trust = (trust * 2.0).min(2.0);
                } else if age > wa {
                    // An old secant model misleads: measure the Jacobian afresh.
                    jacobian = None;
                } else {
                    trust *= 0.5;
                }
                if trust < 1e-6 {
                    search.jolts += 1;
                    start_kind = CallKind::Jolt;
                    proposal = self.restart_code(ctx, &goal_code);
                    continue 'restart;
                }
            }
        }
    }

    /// Where a restart begins: a random action, or the learner's proposal jittered.
    fn restart_code(&self, ctx: &mut SolveContext<'_>, goal_code: &[f64]) -> Vec<f64> {
        match self.settings.restart_noise {
            None => random_code(ctx.problem, ctx.rng),
            Some(size) => {
                let mut code = vec![0.0; ctx.problem.actions.width()];
                let input = ctx.problem.learner_input(goal_code, &*ctx.plant);
                ctx.net.predict(&input, &mut code);
                let mut at = search_of_code(ctx.problem, &code);
                for c in &mut at {
                    let n: f64 = rand_distr::Distribution::sample(
                        &rand_distr::StandardNormal,
                        &mut *ctx.rng,
                    );
                    *c += size * n;
                }
                at
            }
        }
    }

    /// Executes the action coded by `code` (projected first), records it, trains the
    /// learner on it in hindsight, and updates the best point.
    fn call(
        &self,
        ctx: &mut SolveContext<'_>,
        search: &mut Search,
        code: &[f64],
        kind: CallKind,
        memory: &mut Memory,
    ) -> Call {
        let problem = ctx.problem;
        let at = match project_code(problem, ctx.projector, code) {
            Ok(at) => at,
            Err(e) => return Call::Done(e.into()),
        };
        let action = action_of_search(problem, &at);
        let mut code = vec![0.0; problem.actions.width()];
        problem.actions.encode(&action, &mut code);
        let mut outcome = vec![0.0; problem.goal_dim()];
        let error = match ctx.call(&mut search.calls, kind, &search.goal, &action, &mut outcome) {
            Ok(error) => error,
            Err(e) => {
                return Call::Done(GoalOutcome::PlantFailed {
                    message: e.to_string(),
                })
            }
        };
        let mut outcome_code = vec![0.0; problem.goal_codec.width()];
        problem.goal_codec.encode(&outcome, &mut outcome_code);
        // Hindsight: A would have been right had the goal been G′.
        let input = problem.learner_input(&outcome_code, &*ctx.plant);
        memory.push(&input, &code, ctx.rng);
        ctx.net.train(&input, &code, self.settings.learning_rate);
        for _ in 0..self.settings.replay_steps {
            let i = ctx.rng.gen_range(0..memory.len());
            ctx.net.train(
                &memory.inputs[i],
                &memory.targets[i],
                self.settings.learning_rate,
            );
        }
        let reached = problem.reached(&search.goal, &outcome);
        if error < search.attempt_error {
            search.attempt_error = error;
            search.best_code.clone_from(&at);
            search.best_outcome_code.clone_from(&outcome_code);
            if error < 0.7 * search.anchor.0 {
                search.anchor = (error, search.calls);
            }
        }
        if error < search.best_error || reached {
            search.best_error = error;
            search.best_action.clone_from(&action);
            search.best_outcome.clone_from(&outcome);
        }
        if reached {
            return Call::Done(GoalOutcome::Reached);
        }
        if search.calls >= ctx.max_calls {
            return Call::Done(GoalOutcome::Exhausted);
        }
        Call::Outcome {
            code: at,
            outcome_code,
            error,
        }
    }
}

fn finish(search: Search, outcome: GoalOutcome) -> GoalResult {
    GoalResult {
        goal: search.goal,
        outcome,
        plant_calls: search.calls,
        error: search.best_error,
        action: search.best_action,
        reached_outcome: search.best_outcome,
        perturbations: search.perturbations,
        jolts: search.jolts,
    }
}

/// An action in search coordinates: each component's range mapped onto [-1, 1]; angles
/// (`angle` and `sincos` codes) unwrapped next to `near` so that a step across the end
/// of the range continues the turn.
fn search_of(problem: &crate::Problem, action: &[f64], near: Option<&[f64]>) -> Vec<f64> {
    problem
        .actions
        .components()
        .iter()
        .zip(action)
        .enumerate()
        .map(|(i, (c, &x))| {
            let u = 2.0 * (x - c.lo) / c.span() - 1.0;
            match (c.period(), near) {
                (Some(period), Some(near)) if near[i].is_finite() => {
                    // One period in search units (the range maps onto a width of 2).
                    let period = 2.0 * period / c.span();
                    u + period * ((near[i] - u) / period).round()
                }
                _ => u,
            }
        })
        .collect()
}

/// The action at search coordinates `at` (not yet projected).
fn action_of_search(problem: &crate::Problem, at: &[f64]) -> Vec<f64> {
    problem
        .actions
        .components()
        .iter()
        .zip(at)
        .map(|(c, &u)| {
            let x = c.lo + (u + 1.0) * 0.5 * c.span();
            match c.period() {
                Some(period) => c.lo + (x - c.lo).rem_euclid(period),
                None => x,
            }
        })
        .collect()
}

/// ∂(search coordinates of net(g ‖ state)) / ∂g at the goal code `g`, by central
/// differences of the learner (no plant calls); `near` unwraps angles.
fn net_inverse_jacobian(
    problem: &crate::Problem,
    net: &mut dyn crate::InverseModel,
    g: &[f64],
    state: &[f64],
    near: &[f64],
) -> DMatrix<f64> {
    let h = 1e-4;
    let mut b = DMatrix::zeros(near.len(), g.len());
    let mut out = vec![0.0; net.output_dim()];
    let mut at = |gg: &[f64], net: &mut dyn crate::InverseModel| {
        let input: Vec<f64> = gg.iter().chain(state).copied().collect();
        net.predict(&input, &mut out);
        let mut action = vec![0.0; problem.action_dim()];
        problem.actions.decode(&out, &mut action);
        search_of(problem, &action, Some(near))
    };
    for j in 0..g.len() {
        let mut up = g.to_vec();
        up[j] += h;
        let mut down = g.to_vec();
        down[j] -= h;
        let (a, z) = (at(&up, net), at(&down, net));
        for i in 0..near.len() {
            b[(i, j)] = (a[i] - z[i]) / (2.0 * h);
        }
    }
    b
}

/// Search coordinates of the action the learner's output `code` stands for.
fn search_of_code(problem: &crate::Problem, code: &[f64]) -> Vec<f64> {
    let mut action = vec![0.0; problem.action_dim()];
    problem.actions.decode(code, &mut action);
    search_of(problem, &action, None)
}

/// The feasible point nearest to `at`, in search coordinates next to `at`.
fn project_code(
    problem: &crate::Problem,
    projector: &mut crate::Projector,
    at: &[f64],
) -> Result<Vec<f64>, crate::projector::ProjectionError> {
    let mut action = action_of_search(problem, at);
    projector.project(&mut action)?;
    Ok(search_of(problem, &action, Some(at)))
}

/// A uniformly random action, in search coordinates.
fn random_code(problem: &crate::Problem, rng: &mut Rng) -> Vec<f64> {
    let action: Vec<f64> = problem
        .actions
        .components()
        .iter()
        .map(|c| rng.gen_range(c.lo..=c.hi))
        .collect();
    search_of(problem, &action, None)
}

/// The damped least-squares step `Jᵀ (J Jᵀ + λ I)⁻¹ r`: the smallest action change that
/// the linear model says removes the residual `r`.
fn secant_step(j: &DMatrix<f64>, residual: &[f64], damping: f64) -> Vec<f64> {
    let r = DVector::from_column_slice(residual);
    let m = j.nrows();
    let jjt = j * j.transpose();
    let scale = jjt.trace().abs().max(1e-12) / m as f64;
    let a = jjt + DMatrix::identity(m, m) * (damping * scale);
    match a.cholesky() {
        Some(ch) => (j.transpose() * ch.solve(&r)).iter().copied().collect(),
        None => (j.transpose() * r).iter().copied().collect(),
    }
}

/// Broyden's rank-one update of the forward Jacobian from the step `a0 → a1` that moved
/// the outcome `g0 → g1`.
fn broyden(j: &mut DMatrix<f64>, a0: &[f64], g0: &[f64], a1: &[f64], g1: &[f64]) {
    let s = DVector::from_iterator(a0.len(), a1.iter().zip(a0).map(|(x, y)| x - y));
    let ss = s.dot(&s);
    if ss < 1e-16 {
        return;
    }
    let y = DVector::from_iterator(g0.len(), g1.iter().zip(g0).map(|(x, y)| x - y));
    let r = y - &*j * &s;
    *j += r * s.transpose() / ss;
}

#[cfg(test)]
#[path = "gdmi_tests.rs"]
mod tests;
