//! The `gdmi` method on a small nonlinear plant whose inverse is known.

use super::*;
use crate::encoding::{Component, Encoding};
use crate::evaluate::solve_fresh;
use crate::problem::Problem;
use crate::rng::stream;
use crate::test_support::{two_link_problem, TwoLink};
use crate::trace::Trace;
use crate::GoalOutcome;

fn problem(encoding: Encoding) -> Problem {
    let actions = ["q1", "q2"]
        .iter()
        .map(|n| Component::joint(n, encoding))
        .collect();
    two_link_problem(actions, "m", 0.017, 20)
}

fn goals(n: usize, seed: u64) -> Vec<Vec<f64>> {
    crate::GoalSampler::Disk {
        center: [0.0, 0.0],
        r_min: 0.35,
        r_max: 1.65,
    }
    .sample(&problem(Encoding::Linear), n, &mut stream(seed, 0))
    .unwrap()
}

#[test]
fn every_reachable_goal_is_reached_in_few_calls_from_a_fresh_net() {
    for encoding in [Encoding::Linear, Encoding::Angle, Encoding::Sincos] {
        let p = problem(encoding);
        let results = crate::evaluate(&p, &Gdmi::default(), &goals(60, 3), 1, 2000, None, &|| {});
        let summary = crate::EvaluationSummary::of(&results);
        assert_eq!(summary.success_rate, 1.0, "{encoding:?}");
        assert!(
            summary.plant_calls.median <= 25.0,
            "{encoding:?}: {:?}",
            summary.plant_calls
        );
        for r in &results {
            assert!(
                p.reached(&r.goal, &r.reached_outcome),
                "the reported outcome reaches the goal"
            );
        }
    }
}

#[test]
fn every_call_is_observed_counted_and_feasible() {
    let p = problem(Encoding::Linear);
    let goal = [-1.2, 0.3];
    let mut plant = TwoLink::default();
    let mut trace = Trace::default();
    let r = solve_fresh(
        &Gdmi::default(),
        &p,
        &mut plant,
        &mut stream(4, 0),
        &mut trace,
        300,
        &goal,
    );
    assert!(r.reached());
    assert_eq!(plant.calls, r.plant_calls);
    assert_eq!(trace.rows.len(), r.plant_calls);
    assert!(trace
        .rows
        .iter()
        .enumerate()
        .all(|(i, row)| row.call == i + 1));
    assert!(trace
        .rows
        .iter()
        .all(|row| p.projector.contains(&row.action, 1e-12)));
    assert_eq!(trace.rows.last().unwrap().action, r.action);
}

#[test]
fn an_unreachable_goal_spends_its_cap_and_reports_the_nearest_outcome() {
    let p = problem(Encoding::Sincos);
    let results = crate::evaluate(
        &p,
        &Gdmi::default(),
        &[vec![3.0, 0.0]],
        2,
        120,
        None,
        &|| {},
    );
    let r = &results[0];
    assert_eq!(r.outcome, GoalOutcome::Exhausted);
    assert_eq!(r.plant_calls, 120);
    // The nearest reachable point is the stretched arm at (1.7, 0): error 1.3.
    assert!(r.error < 1.35 && r.error >= 1.3 - 1e-9, "{}", r.error);
}

#[test]
fn amortized_training_teaches_the_net_and_later_goals_get_cheap() {
    let p = problem(Encoding::Sincos);
    let sampler = crate::GoalSampler::Disk {
        center: [0.0, 0.0],
        r_min: 0.35,
        r_max: 1.65,
    };
    let mut plant = TwoLink::default();
    let mut projector = p.projector.clone();
    let mut rng = stream(9, 0);
    let mut net = crate::evaluate::fresh_net(&p, &mut rng);
    let fresh = net.params();
    let settings = crate::amortized::TrainingSettings {
        calls: 3000,
        ..Default::default()
    };
    let run = crate::amortized::train(
        &Gdmi::default(),
        &p,
        &sampler,
        &mut plant,
        &mut projector,
        net.as_mut(),
        &mut rng,
        &settings,
        &mut crate::trace::NoObserver,
        &mut |_| {},
    );
    assert_eq!(
        run.plant_calls, plant.calls,
        "every training call is counted"
    );
    assert!(run.plant_calls <= 3000);
    let (first, last) = (run.curve[0].1, run.curve[run.curve.len() - 1].1);
    assert!(last < 0.75 * first, "one-call error {first} -> {last}");
    let test = goals(60, 11);
    let cold = crate::EvaluationSummary::of(&crate::evaluate(
        &p,
        &Gdmi::default(),
        &test,
        1,
        500,
        Some(&fresh),
        &|| {},
    ));
    let warm = crate::EvaluationSummary::of(&crate::evaluate(
        &p,
        &Gdmi::default(),
        &test,
        1,
        500,
        Some(&net.params()),
        &|| {},
    ));
    assert_eq!(warm.success_rate, 1.0);
    assert!(
        warm.plant_calls.median * 2.0 <= cold.plant_calls.median,
        "trained {:?} vs fresh {:?}",
        warm.plant_calls,
        cold.plant_calls
    );
}

/// The kinds of the first calls (at most `n`) of each of `goals` runs of one goal, one
/// learner across them with `keep`, from `start`'s parameters when given.
fn first_kinds(
    learned_steps: Option<bool>,
    keep: bool,
    start: Option<&[f64]>,
    n: usize,
    goals: usize,
) -> Vec<Vec<crate::trace::CallKind>> {
    let p = problem(Encoding::Linear);
    let mut gdmi = Gdmi::default();
    gdmi.settings.learned_steps = learned_steps;
    let goals = vec![vec![-1.2, 0.3]; goals];
    let mut traces = vec![Trace::default(); goals.len()];
    crate::evaluate::solve_sequence(&p, &gdmi, &goals, 6, n, keep, start, &mut traces);
    let kinds = |t: &Trace| t.rows.iter().map(|r| r.kind).take(2).collect();
    traces.iter().map(kinds).collect()
}

#[test]
fn learner_steps_are_tried_first_only_when_the_learner_comes_trained() {
    use crate::trace::CallKind::{Probe, Proposed};
    // A fresh net: its proposal, then finite differences; the same net on the next
    // goal, trained by the first: its correction steps come first.
    let fresh = first_kinds(None, true, None, 3, 2);
    assert_eq!(fresh, [[Proposed, Probe], [Proposed, Proposed]]);
    // Given parameters (a model file's) counts as trained.
    let p = problem(Encoding::Linear);
    let params = crate::evaluate::fresh_net(&p, &mut stream(5, 0)).params();
    assert_eq!(
        first_kinds(None, false, Some(&params), 3, 1),
        [[Proposed; 2]]
    );
    // Set explicitly, the setting holds whatever the learner knows.
    assert_eq!(first_kinds(Some(true), false, None, 3, 1), [[Proposed; 2]]);
    let never = first_kinds(Some(false), true, None, 3, 2);
    assert_eq!(never, [[Proposed, Probe], [Proposed, Probe]]);
}
