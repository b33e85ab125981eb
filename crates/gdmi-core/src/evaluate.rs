//! Running a method on many goals: in order with one learner (`solve`), or in parallel,
//! each from a fresh learner (`evaluate`). Results never depend on the number of threads:
//! goal `i` draws from its own stream of the run's seed.

use crate::learner::InverseModel;
use crate::method::{Extras, GoalOutcome, GoalResult, Method};
use crate::mlp::Mlp;
use crate::plant::Plant;
use crate::problem::Problem;
use crate::rng::{stream, Rng};
use crate::run::{solve, Setup};
use crate::stats::Distribution;
use crate::trace::Observer;
use rayon::prelude::*;
use serde::Serialize;

/// A fresh learner for `problem`, initialised from `rng`.
pub fn fresh_net(problem: &Problem, rng: &mut Rng) -> Box<dyn InverseModel> {
    Box::new(Mlp::new(&problem.learner, rng))
}

/// The learner a goal starts from: trained parameters when given, else fresh from `rng`.
/// (A fresh net is drawn either way, so that `rng` is in the same state after.)
pub fn start_net(problem: &Problem, rng: &mut Rng, start: Option<&[f64]>) -> Box<dyn InverseModel> {
    let mut net = fresh_net(problem, rng);
    if let Some(params) = start {
        net.set_params(params);
    }
    net
}

/// Solves `goal` with `method` on `plant` from a fresh learner drawn from `rng`, with a
/// projector of its own and `observer` seeing every call: one goal's run on a plant the
/// caller holds (a test counting the plant's own calls, say).
pub fn solve_fresh(
    method: &dyn Method,
    problem: &Problem,
    plant: &mut dyn Plant,
    rng: &mut Rng,
    observer: &mut dyn Observer,
    max_calls: usize,
    goal: &[f64],
) -> GoalResult {
    let mut net = fresh_net(problem, rng);
    let mut projector = problem.projector.clone();
    let setup = Setup {
        problem,
        plant,
        net: net.as_mut(),
        projector: &mut projector,
        rng,
        observer,
        max_calls,
    };
    solve(method, setup, goal)
}

/// Solves `goals` in order on one plant. With `keep_weights` one learner walks all the
/// goals (the seed's A→B→A setting); otherwise each goal starts from a fresh learner.
/// `observers[i]` sees the calls of goal `i` (one observer per goal). With `start`,
/// learners start from those parameters (a trained model) instead of fresh ones.
#[allow(clippy::too_many_arguments)]
pub fn solve_sequence<O: Observer>(
    problem: &Problem,
    method: &dyn Method,
    goals: &[Vec<f64>],
    seed: u64,
    max_calls: usize,
    keep_weights: bool,
    start: Option<&[f64]>,
    observers: &mut [O],
) -> Vec<GoalResult> {
    assert_eq!(observers.len(), goals.len(), "one observer per goal");
    let mut plant = match problem.plant.build() {
        Ok(p) => p,
        Err(e) => return goals.iter().map(|g| unbuilt(g, &e.to_string())).collect(),
    };
    let mut projector = problem.projector.clone();
    let mut rng = stream(seed, 0);
    let mut net = start_net(problem, &mut rng, start);
    let mut results = Vec::with_capacity(goals.len());
    for (i, goal) in goals.iter().enumerate() {
        if !keep_weights && i > 0 {
            // A fresh start for the plant too: a runtime freeze or a state S must not
            // carry over from the goal before.
            plant.reset();
            rng = stream(seed, i as u64);
            net = start_net(problem, &mut rng, start);
        }
        let setup = Setup {
            problem,
            plant: plant.as_mut(),
            net: net.as_mut(),
            projector: &mut projector,
            rng: &mut rng,
            observer: &mut observers[i],
            max_calls,
        };
        results.push(solve(method, setup, goal));
    }
    results
}

/// Solves every goal from a fresh learner (or from `start`, a trained model's
/// parameters), in parallel on the current rayon pool. Each worker builds its own plant
/// once and resets it between goals. `done` is called once per finished goal.
pub fn evaluate(
    problem: &Problem,
    method: &dyn Method,
    goals: &[Vec<f64>],
    seed: u64,
    max_calls: usize,
    start: Option<&[f64]>,
    done: &(dyn Fn() + Sync),
) -> Vec<GoalResult> {
    let items: Vec<usize> = (0..goals.len()).collect();
    evaluate_items(
        problem,
        method,
        goals,
        &items,
        seed,
        max_calls,
        start,
        &|_, _| done(),
    )
}

/// [`evaluate`] on the goals `items` (indices into `goals`) only, each exactly as the
/// whole run solves it (goal `i` draws from its own stream of `seed`): one result per
/// item, in the order of `items`. `done` is called with each finished goal's index and
/// result, on the thread that solved it.
#[allow(clippy::too_many_arguments)]
pub fn evaluate_items(
    problem: &Problem,
    method: &dyn Method,
    goals: &[Vec<f64>],
    items: &[usize],
    seed: u64,
    max_calls: usize,
    start: Option<&[f64]>,
    done: &(dyn Fn(usize, &GoalResult) + Sync),
) -> Vec<GoalResult> {
    items
        .par_iter()
        .map_init(
            || (problem.plant.build(), problem.projector.clone()),
            |(plant, projector), &i| {
                let goal = &goals[i];
                let result = match plant {
                    Ok(plant) => solve_one(
                        problem,
                        method,
                        plant.as_mut(),
                        projector,
                        goal,
                        seed,
                        i,
                        max_calls,
                        start,
                    ),
                    Err(e) => unbuilt(goal, &e.to_string()),
                };
                done(i, &result);
                result
            },
        )
        .collect()
}

#[allow(clippy::too_many_arguments)]
fn solve_one(
    problem: &Problem,
    method: &dyn Method,
    plant: &mut dyn Plant,
    projector: &mut crate::Projector,
    goal: &[f64],
    seed: u64,
    index: usize,
    max_calls: usize,
    start: Option<&[f64]>,
) -> GoalResult {
    plant.reset();
    let mut rng = stream(seed, index as u64);
    let mut net = start_net(problem, &mut rng, start);
    let setup = Setup {
        problem,
        plant,
        net: net.as_mut(),
        projector,
        rng: &mut rng,
        observer: &mut crate::trace::NoObserver,
        max_calls,
    };
    solve(method, setup, goal)
}

fn unbuilt(goal: &[f64], message: &str) -> GoalResult {
    GoalResult {
        goal: goal.to_vec(),
        outcome: GoalOutcome::PlantFailed {
            message: format!("could not build the plant: {message}"),
        },
        plant_calls: 0,
        error: f64::NAN,
        action: vec![],
        reached_outcome: vec![],
        extras: Extras::default(),
    }
}

/// The summary `gdmi evaluate` reports.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EvaluationSummary {
    pub goals: usize,
    pub success_rate: f64,
    /// Over all goals, reached or not (an unreached goal costs its whole cap).
    pub plant_calls: Distribution,
    /// Best distance to the goal, over all goals.
    pub error: Distribution,
    /// The mean over all goals of each of the method's own counters, by name.
    pub extras_mean: Vec<(&'static str, f64)>,
    pub plant_failures: usize,
}

impl EvaluationSummary {
    pub fn of(results: &[GoalResult]) -> Self {
        let n = results.len().max(1) as f64;
        EvaluationSummary {
            goals: results.len(),
            success_rate: results.iter().filter(|r| r.reached()).count() as f64 / n,
            plant_calls: Distribution::of(results.iter().map(|r| r.plant_calls as f64)),
            error: Distribution::of(results.iter().map(|r| r.error)),
            extras_mean: extras_mean(results),
            plant_failures: results
                .iter()
                .filter(|r| matches!(r.outcome, GoalOutcome::PlantFailed { .. }))
                .count(),
        }
    }
}

/// The mean over `results` of each counter any of them reports, in the order first seen
/// (a result without a counter counts 0 for it).
fn extras_mean(results: &[GoalResult]) -> Vec<(&'static str, f64)> {
    let mut names: Vec<&'static str> = vec![];
    for r in results {
        for (name, _) in &r.extras.0 {
            if !names.contains(name) {
                names.push(name);
            }
        }
    }
    let n = results.len().max(1) as f64;
    names
        .into_iter()
        .map(|name| {
            let total: usize = results.iter().map(|r| r.extras.get(name)).sum();
            (name, total as f64 / n)
        })
        .collect()
}
