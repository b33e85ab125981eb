//! A method written outside gdmi-core, in one file, behind the executor: random search.
//! It never sees the plant or the counter, yet its calls are counted, capped, observed and
//! its best point reported exactly as the project's own methods' are.

mod common;

use common::tanh_learner;
use gdmi_core::evaluate::solve_fresh;
use gdmi_core::method::Extras;
use gdmi_core::rng::stream;
use gdmi_core::run::{Ended, Run, Solver};
use gdmi_core::trace::{CallKind, Trace};
use gdmi_core::{
    Component, GoalComponent, GoalOutcome, Method, Plant, PlantError, PlantFactory, Problem,
};
use rand::Rng as _;
use std::sync::Arc;

/// `y = M x` with a fixed 2×2 matrix, counting its own executions.
#[derive(Clone, Default)]
struct Linear {
    executed: usize,
}

impl Plant for Linear {
    fn action_dim(&self) -> usize {
        2
    }
    fn outcome_dim(&self) -> usize {
        2
    }
    fn execute(&mut self, a: &[f64], o: &mut [f64]) -> Result<(), PlantError> {
        self.executed += 1;
        o[0] = 2.0 * a[0] + 0.5 * a[1];
        o[1] = -a[0] + a[1];
        Ok(())
    }
}

impl PlantFactory for Linear {
    fn describe(&self) -> String {
        "y = Mx".into()
    }
    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(Linear::default()))
    }
}

/// Random search: uniformly random actions, one call per step.
struct RandomSearch;

struct RandomRun {
    draws: usize,
}

impl Method for RandomSearch {
    fn name(&self) -> &str {
        "random-search"
    }
    fn start<'m>(&'m self, _run: &mut Run<'_>) -> Box<dyn Solver + 'm> {
        Box::new(RandomRun { draws: 0 })
    }
}

impl Solver for RandomRun {
    fn step(&mut self, run: &mut Run<'_>) -> Result<(), Ended> {
        let action: Vec<f64> = run
            .problem
            .actions
            .components()
            .iter()
            .map(|c| run.rng.gen_range(c.lo..=c.hi))
            .collect();
        self.draws += 1;
        run.execute(CallKind::Proposed, &action).map(|_| ())
    }
    fn extras(&self) -> Extras {
        Extras(vec![("draws", self.draws)])
    }
}

fn problem(tolerance: f64) -> Problem {
    let actions = ["a", "b"]
        .iter()
        .map(|n| Component::linear(n, "", -1.0, 1.0))
        .collect();
    let goal = ["y0", "y1"]
        .iter()
        .map(|n| GoalComponent::target(Component::linear(n, "", -3.0, 3.0), tolerance))
        .collect();
    let learner = tanh_learner(vec![4]);
    Problem::new(
        Arc::new(Linear::default()),
        actions,
        goal,
        learner,
        false,
        0,
    )
}

fn run_once(tolerance: f64, max_calls: usize, seed: u64) -> (gdmi_core::GoalResult, Trace, usize) {
    let p = problem(tolerance);
    let mut plant = Linear::default();
    let mut trace = Trace::default();
    let goal = [1.25, 0.0]; // M (0.5, 0.5)
    let result = solve_fresh(
        &RandomSearch,
        &p,
        &mut plant,
        &mut stream(seed, 0),
        &mut trace,
        max_calls,
        &goal,
    );
    (result, trace, plant.executed)
}

#[test]
fn a_method_outside_core_is_counted_capped_and_observed_by_the_executor() {
    // A tolerance random search cannot meet in 50 draws: the cap ends the run.
    let (r, trace, executed) = run_once(1e-6, 50, 1);
    assert_eq!(r.outcome, GoalOutcome::Exhausted);
    assert_eq!((r.plant_calls, executed, trace.rows.len()), (50, 50, 50));
    assert_eq!(r.extras.get("draws"), 50);
    // The reported best is the best call seen.
    let best = trace
        .rows
        .iter()
        .map(|row| row.error)
        .fold(f64::INFINITY, f64::min);
    assert_eq!(r.error, best);
    let row = trace.rows.iter().find(|row| row.error == best).unwrap();
    assert_eq!(r.action, row.action);
}

#[test]
fn a_call_that_reaches_the_goal_ends_the_run() {
    // A loose tolerance: reached well within the cap, and not one call after.
    let mut calls = vec![];
    for seed in 0..20 {
        let (r, trace, executed) = run_once(0.5, 10_000, seed);
        assert_eq!(r.outcome, GoalOutcome::Reached);
        assert_eq!(r.plant_calls, executed);
        assert!(trace.rows.last().unwrap().error == r.error);
        calls.push(r.plant_calls);
    }
    calls.sort_unstable();
    // About 1 in 10 draws lands within ±0.5 of both components here.
    assert!(calls[10] < 40, "{calls:?}");
}
