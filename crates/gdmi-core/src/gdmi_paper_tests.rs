//! The loop's semantics, on small plants and scripted learners whose every move is known.

use super::*;
use crate::encoding::Component;
use crate::learner::InverseModel;
use crate::plant::PlantFactory;
use crate::problem::{GoalComponent, Problem};
use crate::rng::stream;
use crate::run::{solve as solve_with, Setup};
use crate::test_support::tanh_learner;
use crate::trace::{CallKind, Trace};
use crate::Projector;
use crate::{GoalOutcome, GoalResult, Plant, PlantError};
use std::sync::Arc;

/// outcome = M · action, optionally failing at a given call.
#[derive(Clone)]
struct LinearPlant {
    m: [[f64; 2]; 2],
    fail_at: Option<(usize, PlantError)>,
    nan_at: Option<usize>,
    calls: usize,
}

impl Plant for LinearPlant {
    fn action_dim(&self) -> usize {
        2
    }
    fn outcome_dim(&self) -> usize {
        2
    }
    fn execute(&mut self, a: &[f64], o: &mut [f64]) -> Result<(), PlantError> {
        self.calls += 1;
        if let Some((at, e)) = &self.fail_at {
            if *at == self.calls {
                return Err(e.clone());
            }
        }
        o[0] = self.m[0][0] * a[0] + self.m[0][1] * a[1];
        o[1] = self.m[1][0] * a[0] + self.m[1][1] * a[1];
        if self.nan_at == Some(self.calls) {
            o[1] = f64::NAN;
        }
        Ok(())
    }
}

struct Factory(LinearPlant);
impl PlantFactory for Factory {
    fn describe(&self) -> String {
        "linear".into()
    }
    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(self.0.clone()))
    }
}

fn plant() -> LinearPlant {
    LinearPlant {
        m: [[0.8, 0.3], [-0.2, 0.9]],
        fail_at: None,
        nan_at: None,
        calls: 0,
    }
}

fn problem(hidden: Vec<usize>) -> Problem {
    let actions = vec![
        Component::linear("a", "", -1.0, 1.0),
        Component::linear("b", "", -1.0, 1.0),
    ];
    let goal = ["x", "y"]
        .iter()
        .map(|n| GoalComponent::target(Component::linear(n, "", -1.5, 1.5), 0.01))
        .collect();
    let learner = tanh_learner(hidden);
    Problem::new(Arc::new(Factory(plant())), actions, goal, learner, false, 0)
}

/// A learner that always says the same thing and records what it was taught.
struct Scripted {
    output: Vec<f64>,
    last_input: Vec<f64>,
    taught: Vec<(Vec<f64>, Vec<f64>)>,
}

impl InverseModel for Scripted {
    fn input_dim(&self) -> usize {
        2
    }
    fn output_dim(&self) -> usize {
        2
    }
    fn predict(&mut self, input: &[f64], output: &mut [f64]) {
        self.last_input = input.to_vec();
        output.copy_from_slice(&self.output);
    }
    fn train_last(&mut self, target: &[f64], _lr: f64) -> f64 {
        self.taught.push((self.last_input.clone(), target.to_vec()));
        0.0
    }
    fn params(&self) -> Vec<f64> {
        vec![]
    }
    fn set_params(&mut self, _: &[f64]) {}
    fn trained(&self) -> bool {
        true
    }
    fn box_clone(&self) -> Box<dyn InverseModel> {
        unimplemented!()
    }
}

fn solve(
    problem: &Problem,
    settings: PaperSettings,
    plant: &mut dyn Plant,
    net: &mut dyn InverseModel,
    goal: &[f64],
    max_calls: usize,
) -> (GoalResult, Trace) {
    let mut trace = Trace::default();
    let mut projector: Projector = problem.projector.clone();
    let mut rng = stream(1, 0);
    let setup = Setup {
        problem,
        plant,
        net,
        projector: &mut projector,
        rng: &mut rng,
        observer: &mut trace,
        max_calls,
    };
    let r = solve_with(&GdmiPaper { settings }, setup, goal);
    (r, trace)
}

#[test]
fn the_executed_action_is_the_target_at_the_reached_outcome() {
    let p = problem(vec![]);
    let mut net = Scripted {
        output: vec![0.5, -0.25],
        last_input: vec![],
        taught: vec![],
    };
    let settings = PaperSettings {
        stuck: StuckThreshold {
            absolute: 0.0,
            relative: 0.0,
        },
        patience: 0,
        ..PaperSettings::default()
    };
    let mut pl = plant();
    let (r, trace) = solve(&p, settings, &mut pl, &mut net, &[1.0, 1.0], 3);
    assert_eq!(r.outcome, GoalOutcome::Exhausted);
    assert_eq!(r.plant_calls, 3);
    assert_eq!(trace.rows.len(), 3);
    // The first two calls are followed by a second pass and a training step (the third
    // ends the run): the input is enc(G') and the target enc(A).
    assert_eq!(net.taught.len(), 2);
    let row = &trace.rows[0];
    let outcome = row.outcome.as_ref().unwrap();
    let (input, target) = &net.taught[0];
    for k in 0..2 {
        assert!((input[k] - outcome[k] / 1.5).abs() < 1e-12);
        assert!((target[k] - row.action[k]).abs() < 1e-12);
    }
    assert!(trace.rows.iter().all(|r| r.kind == CallKind::Proposed));
}

#[test]
fn a_stuck_learner_is_perturbed_and_the_perturbation_is_not_trained_on() {
    // The learner proposes the same action whatever the goal, so after the first call
    // A' = A while G' misses G: the next action must be a perturbation A*.
    let p = problem(vec![]);
    let mut net = Scripted {
        output: vec![0.1, 0.1],
        last_input: vec![],
        taught: vec![],
    };
    let settings = PaperSettings {
        patience: 0,
        ..PaperSettings::default()
    };
    let mut pl = plant();
    let (r, trace) = solve(&p, settings, &mut pl, &mut net, &[1.0, 1.0], 9);
    let kinds: Vec<CallKind> = trace.rows.iter().map(|r| r.kind).collect();
    // proposed (stuck) → perturbed (A*' ≠ A*: trained) → proposed → ...
    for (i, k) in kinds.iter().enumerate() {
        let want = if i % 2 == 0 {
            CallKind::Proposed
        } else {
            CallKind::Perturbed
        };
        assert_eq!(*k, want, "call {}: {kinds:?}", i + 1);
    }
    assert_eq!(r.extras.get("perturbations"), 4);
    // Stuck iterations train nothing; the perturbed ones do.
    assert_eq!(net.taught.len(), 4);
    for (_, target) in &net.taught {
        assert!((target[0] - 0.1).abs() > 1e-9 || (target[1] - 0.1).abs() > 1e-9);
    }
    // Perturbed actions stay feasible.
    assert!(trace
        .rows
        .iter()
        .all(|r| p.projector.contains(&r.action, 0.0)));
}

#[test]
fn patience_jolts_a_run_that_stops_improving() {
    let p = problem(vec![4]);
    let mut rng = stream(3, 0);
    let mut net = crate::evaluate::fresh_net(&p, &mut rng);
    let settings = PaperSettings {
        patience: 5,
        ..PaperSettings::default()
    };
    let mut pl = plant();
    // Out of reach: the plant maps [-1, 1]² well inside ±1.2, so the error cannot vanish.
    let (r, trace) = solve(&p, settings, &mut pl, net.as_mut(), &[5.0, 5.0], 200);
    assert_eq!(r.outcome, GoalOutcome::Exhausted);
    let jolts = trace
        .rows
        .iter()
        .filter(|r| r.kind == CallKind::Jolt)
        .count();
    assert!(jolts > 0, "no jolt in 200 calls with patience 5");
    assert_eq!(jolts, r.extras.get("jolts"));
    assert_eq!(
        trace
            .rows
            .iter()
            .filter(|r| r.kind == CallKind::Perturbed)
            .count(),
        r.extras.get("perturbations")
    );
}

#[test]
fn a_reachable_goal_is_reached_and_the_run_stops_there() {
    let p = problem(vec![10]);
    let goal = [0.4, -0.3];
    let mut reached = 0;
    for seed in 0..20 {
        let mut rng = stream(seed, 0);
        let mut net = crate::evaluate::fresh_net(&p, &mut rng);
        let mut pl = plant();
        let (r, trace) = solve(
            &p,
            PaperSettings::default(),
            &mut pl,
            net.as_mut(),
            &goal,
            500,
        );
        assert_eq!(
            r.plant_calls,
            trace.rows.len(),
            "one plant call per iteration"
        );
        assert_eq!(pl.calls, r.plant_calls, "every plant call is counted");
        if r.reached() {
            reached += 1;
            let last = trace.rows.last().unwrap();
            assert_eq!(last.action, r.action);
            assert!(p.reached(&goal, last.outcome.as_ref().unwrap()));
            assert!(trace.rows[..trace.rows.len() - 1]
                .iter()
                .all(|row| !p.reached(&goal, row.outcome.as_ref().unwrap())));
        }
    }
    assert!(
        reached >= 15,
        "only {reached} of 20 seeds reached an easy linear goal"
    );
}

#[test]
fn a_failing_plant_ends_the_goal_with_its_reason() {
    let p = problem(vec![3]);
    let mut rng = stream(1, 0);
    let mut net = crate::evaluate::fresh_net(&p, &mut rng);
    let mut run = |pl: &mut LinearPlant| {
        let settings = PaperSettings::default();
        solve(&p, settings, pl, net.as_mut(), &[2.0, 2.0], 100)
    };
    let mut pl = plant();
    pl.fail_at = Some((3, PlantError::Failed("valve stuck".into())));
    let (r, trace) = run(&mut pl);
    assert_eq!(r.plant_calls, 3);
    match &r.outcome {
        GoalOutcome::PlantFailed { message } => assert!(message.contains("valve stuck")),
        other => panic!("{other:?}"),
    }
    assert!(trace.rows[2].outcome.is_none());

    let mut pl = plant();
    pl.nan_at = Some(2);
    let (r, _) = run(&mut pl);
    assert_eq!(r.plant_calls, 2);
    assert!(
        matches!(&r.outcome, GoalOutcome::PlantFailed { message } if message.contains("non-finite"))
    );
}
