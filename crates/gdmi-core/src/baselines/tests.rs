//! The baselines on small plants whose answers are known.

use super::*;
use crate::compare::train_and_solve;
use crate::encoding::Component;
use crate::evaluate::fresh_net;
use crate::method::Method;
use crate::plant::PlantFactory;
use crate::problem::GoalComponent;
use crate::rng::stream;
use crate::run::{solve as solve_with, Setup};
use crate::test_support::tanh_learner;
use crate::trace::{CallKind, Trace};
use crate::{GoalOutcome, GoalResult, Plant, PlantError, TrainContext, TrainingReport};
use std::sync::Arc;

/// Small plants: `Linear` is outcome = M·action (one answer per goal); `Square` is
/// outcome = (a², b) (two answers per goal, ±a: the averaging trap of direct inverse
/// modeling). `fail_every` makes every k-th call fail.
#[derive(Clone, Copy)]
pub(super) enum Shape {
    Linear,
    Square,
}

#[derive(Clone)]
pub(super) struct Small {
    shape: Shape,
    fail_every: Option<usize>,
    calls: usize,
}

impl Plant for Small {
    fn action_dim(&self) -> usize {
        2
    }
    fn outcome_dim(&self) -> usize {
        2
    }
    // `is_multiple_of` is newer (1.87) than the workspace's rust-version (1.80).
    #[allow(clippy::manual_is_multiple_of)]
    fn execute(&mut self, a: &[f64], o: &mut [f64]) -> Result<(), PlantError> {
        self.calls += 1;
        if self.fail_every.is_some_and(|k| self.calls % k == 0) {
            return Err(PlantError::Failed("scripted failure".into()));
        }
        match self.shape {
            Shape::Linear => {
                o[0] = 0.8 * a[0] + 0.3 * a[1];
                o[1] = -0.2 * a[0] + 0.9 * a[1];
            }
            Shape::Square => {
                o[0] = a[0] * a[0];
                o[1] = a[1];
            }
        }
        Ok(())
    }
}

impl PlantFactory for Small {
    fn describe(&self) -> String {
        "small".into()
    }
    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(self.clone()))
    }
}

pub(super) fn small(shape: Shape) -> Small {
    Small {
        shape,
        fail_every: None,
        calls: 0,
    }
}

pub(super) fn problem(plant: Small, tolerance: f64) -> Problem {
    let actions = vec![
        Component::linear("a", "", -1.0, 1.0),
        Component::linear("b", "", -1.0, 1.0),
    ];
    let goal = ["x", "y"]
        .iter()
        .map(|n| GoalComponent::target(Component::linear(n, "", -1.2, 1.2), tolerance))
        .collect();
    let learner = tanh_learner(vec![12]);
    Problem::new(Arc::new(plant), actions, goal, learner, false, 0)
}

/// Trains `method` (unless `budget` is `None`) with `budget` calls, then solves each of
/// `goals` from a copy of the trained net; returns the training report and, per goal,
/// the result and its trace.
fn run_all(
    problem: &Problem,
    method: &mut dyn Method,
    budget: Option<usize>,
    goals: &[[f64; 2]],
    max_calls: usize,
) -> (Option<TrainingReport>, Vec<(GoalResult, Trace)>) {
    let mut plant = problem.plant.build().unwrap();
    let mut projector = problem.projector.clone();
    let mut rng = stream(3, 0);
    let mut net = fresh_net(problem, &mut rng);
    let mut training_trace = Trace::default();
    let report = budget.and_then(|budget| {
        method.train(&mut TrainContext::new(
            problem,
            plant.as_mut(),
            net.as_mut(),
            &mut projector,
            &mut rng,
            &mut training_trace,
            budget,
        ))
    });
    if let Some(r) = report {
        assert_eq!(training_trace.rows.len(), r.plant_calls);
        assert!(training_trace
            .rows
            .iter()
            .all(|c| c.kind == CallKind::Probe));
    }
    let runs = goals
        .iter()
        .map(|goal| {
            let mut net = net.box_clone();
            let mut trace = Trace::default();
            let result = solve_with(
                &*method,
                Setup {
                    problem,
                    plant: plant.as_mut(),
                    net: net.as_mut(),
                    projector: &mut projector,
                    rng: &mut rng,
                    observer: &mut trace,
                    max_calls,
                },
                goal,
            );
            // Every call is reported once, numbered from 1, and none beyond the cap.
            assert_eq!(trace.rows.len(), result.plant_calls);
            assert!(result.plant_calls <= max_calls);
            for (i, row) in trace.rows.iter().enumerate() {
                assert_eq!(row.call, i + 1);
            }
            (result, trace)
        })
        .collect();
    (report, runs)
}

/// [`run_all`] for one goal.
pub(super) fn run(
    problem: &Problem,
    method: &mut dyn Method,
    budget: Option<usize>,
    goal: &[f64],
    max_calls: usize,
) -> (Option<TrainingReport>, GoalResult, Trace) {
    let (report, mut runs) = run_all(problem, method, budget, &[[goal[0], goal[1]]], max_calls);
    let (result, trace) = runs.remove(0);
    (report, result, trace)
}

pub(super) const GOALS: [[f64; 2]; 4] = [[0.5, 0.4], [-0.3, 0.6], [0.7, -0.5], [0.2, 0.1]];
const SQUARE_GOALS: [[f64; 2]; 4] = [[0.64, 0.3], [0.36, -0.5], [0.81, 0.0], [0.49, 0.7]];

#[test]
fn dls_solves_a_linear_plant_in_a_few_calls_and_reports_its_probes() {
    let p = problem(small(Shape::Linear), 1e-3);
    for goal in GOALS {
        let (report, r, trace) = run(&p, &mut Dls::default(), Some(0), &goal, 100);
        assert!(report.is_none());
        assert!(r.reached(), "{goal:?}: {r:?}");
        assert!(r.plant_calls <= 12, "{goal:?}: {} calls", r.plant_calls);
        // n = 2 probes per Jacobian, one proposal per step: starts with a proposal,
        // then two probes.
        let kinds: Vec<CallKind> = trace.rows.iter().map(|c| c.kind).collect();
        assert_eq!(kinds[0], CallKind::Proposed);
        assert_eq!(&kinds[1..3], &[CallKind::Probe, CallKind::Probe]);
        assert_eq!(trace.rows.last().map(|c| c.kind), Some(CallKind::Proposed));
        // The reported action does what the result says.
        let mut o = [0.0; 2];
        small(Shape::Linear).execute(&r.action, &mut o).unwrap();
        assert_eq!(o.to_vec(), r.reached_outcome);
    }
}

#[test]
fn dls_stops_at_the_cap_on_an_unreachable_goal_and_restarts() {
    let p = problem(small(Shape::Square), 1e-3);
    // x = a² ≥ 0 cannot be negative: the best is a = 0, and DLS stalls there.
    let (_, r, trace) = run(&p, &mut Dls::default(), Some(0), &[-0.5, 0.2], 60);
    assert_eq!(r.outcome, GoalOutcome::Exhausted);
    assert_eq!(r.plant_calls, 60);
    assert_eq!(trace.rows.len(), 60);
    assert!(r.extras.get("restarts") >= 1, "no restart in 60 calls");
    assert!((r.error - 0.5).abs() < 0.01, "{}", r.error);
}

#[test]
fn dls_stops_at_the_first_plant_failure() {
    let mut plant = small(Shape::Linear);
    plant.fail_every = Some(3);
    let p = problem(plant, 1e-6);
    let (_, r, trace) = run(&p, &mut Dls::default(), Some(0), &[0.5, 0.4], 100);
    assert!(matches!(r.outcome, GoalOutcome::PlantFailed { .. }));
    assert_eq!(r.plant_calls, 3);
    assert!(trace.rows[2].outcome.is_none());
}

#[test]
fn direct_learns_a_one_to_one_plant_and_spends_one_call_per_goal() {
    let p = problem(small(Shape::Linear), 0.05);
    let (report, runs) = run_all(&p, &mut Direct::default(), Some(400), &GOALS, 10);
    assert_eq!(
        report,
        Some(TrainingReport {
            plant_calls: 400,
            plant_failures: 0,
            projection_failures: 0
        })
    );
    for (goal, (r, _)) in GOALS.iter().zip(&runs) {
        assert_eq!(r.plant_calls, 1);
        assert!(r.reached(), "{goal:?}: error {}", r.error);
    }
}

#[test]
fn direct_averages_two_answers_into_none() {
    // Both a and −a reach x = a²: the reversed pairs teach the average, a ≈ 0.
    let p = problem(small(Shape::Square), 0.05);
    let (_, runs) = run_all(&p, &mut Direct::default(), Some(400), &SQUARE_GOALS, 10);
    for (goal, (r, _)) in SQUARE_GOALS.iter().zip(&runs) {
        assert!(!r.reached(), "{goal:?}");
        assert!(r.action[0].abs() < 0.35, "a = {}", r.action[0]);
        assert!(r.error > 0.2, "{goal:?}: error {}", r.error);
    }
}

#[test]
fn indirect_picks_one_answer_where_direct_averages() {
    let p = problem(small(Shape::Square), 0.02);
    let (report, runs) = run_all(&p, &mut Indirect::default(), Some(400), &SQUARE_GOALS, 50);
    assert_eq!(report.map(|t| t.plant_calls), Some(400));
    for (goal, (r, trace)) in SQUARE_GOALS.iter().zip(&runs) {
        assert!(r.reached(), "{goal:?}: {r:?}");
        assert!(r.plant_calls <= 10, "{goal:?}: {} calls", r.plant_calls);
        assert!(trace.rows.iter().all(|c| c.kind == CallKind::Proposed));
        assert!((r.action[0].abs() - goal[0].sqrt()).abs() < 0.05);
    }
}

#[test]
fn indirect_without_training_keeps_to_its_cap() {
    // Untrained, the forward model starts from random weights and learns only from the
    // goal's own calls: the run is counted like any other, up to the cap.
    let p = problem(small(Shape::Linear), 1e-4);
    let (report, r, trace) = run(&p, &mut Indirect::default(), None, &[0.5, 0.4], 30);
    assert!(report.is_none());
    assert_eq!(trace.rows.len(), r.plant_calls);
    assert!(r.plant_calls <= 30);
}

#[test]
fn failed_training_calls_are_counted_and_skipped() {
    let mut plant = small(Shape::Linear);
    plant.fail_every = Some(4);
    let p = problem(plant, 0.05);
    let (report, _, _) = run(&p, &mut Direct::default(), Some(200), &[0.5, 0.4], 1);
    assert_eq!(
        report,
        Some(TrainingReport {
            plant_calls: 200,
            plant_failures: 50,
            projection_failures: 0
        })
    );
}

#[test]
fn compared_runs_do_not_depend_on_the_number_of_threads() {
    let p = problem(small(Shape::Square), 0.02);
    let goals: Vec<Vec<f64>> = SQUARE_GOALS.iter().map(|g| g.to_vec()).collect();
    let methods: [fn() -> Box<dyn Method>; 3] = [
        || Box::new(Dls::default()),
        || Box::new(Direct::default()),
        || Box::new(Indirect::default()),
    ];
    for make in methods {
        let results: Vec<Vec<GoalResult>> = [1, 3]
            .iter()
            .map(|&threads| {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads)
                    .build()
                    .unwrap();
                let mut method = make();
                pool.install(|| train_and_solve(&p, method.as_mut(), &goals, 5, 300, 40, &|| {}))
                    .unwrap()
                    .results
            })
            .collect();
        assert_eq!(results[0], results[1]);
    }
}

/// Trains `Direct` for `budget` calls on the linear plant with `projector`, returning
/// the report and the probes' actions.
fn train_with(projector: crate::Projector, budget: usize) -> (TrainingReport, Vec<Vec<f64>>) {
    let mut p = problem(small(Shape::Linear), 0.05);
    p.projector = projector;
    let mut plant = p.plant.build().unwrap();
    let mut projector = p.projector.clone();
    let mut rng = stream(3, 0);
    let mut net = fresh_net(&p, &mut rng);
    let mut trace = Trace::default();
    let report = Direct::default()
        .train(&mut TrainContext::new(
            &p,
            plant.as_mut(),
            net.as_mut(),
            &mut projector,
            &mut rng,
            &mut trace,
            budget,
        ))
        .unwrap();
    (report, trace.rows.into_iter().map(|r| r.action).collect())
}

#[test]
fn failed_projections_are_counted_apart_from_plant_failures() {
    use crate::LinearConstraint;
    // a + b ≥ 3 on [−1, 1]²: empty (the loader refuses it; a projector need not), so
    // every projection fails and nothing reaches the plant.
    let empty = crate::Projector::new(
        vec![-1.0; 2],
        vec![1.0; 2],
        vec![LinearConstraint::at_least(vec![1.0, 1.0], 3.0)],
    );
    let (report, actions) = train_with(empty, 40);
    assert_eq!(
        report,
        TrainingReport {
            plant_calls: 0,
            plant_failures: 0,
            projection_failures: 40
        }
    );
    assert!(actions.is_empty());
}

#[test]
fn training_samples_are_uniform_over_the_feasible_set_not_piled_on_its_edge() {
    use crate::LinearConstraint;
    // a + b ≤ 0 on [−1, 1]²: half the box. Projected box draws put half the samples on
    // the line a + b = 0; redrawn ones put (almost) none there, and a quarter of them in
    // the triangle a + b ≤ −1 (area ½ of the feasible 2).
    let half = crate::Projector::new(
        vec![-1.0; 2],
        vec![1.0; 2],
        vec![LinearConstraint::at_most(vec![1.0, 1.0], 0.0)],
    );
    let (report, actions) = train_with(half, 400);
    assert_eq!(report.plant_calls, 400);
    assert!(actions.iter().all(|a| a[0] + a[1] <= 1e-7));
    let on_edge = actions
        .iter()
        .filter(|a| (a[0] + a[1]).abs() < 1e-6)
        .count();
    assert!(on_edge <= 2, "{on_edge} of 400 on the edge");
    let deep = actions.iter().filter(|a| a[0] + a[1] <= -1.0).count() as f64 / 400.0;
    assert!((deep - 0.25).abs() < 0.07, "{deep}");
}
