//! Every action that reaches the plant is feasible: whole traces of every method —
//! proposals, perturbations, jolts, probes, line searches and training samples — on a
//! problem whose linear constraints cut deep into the action box.

mod common;

use common::tanh_learner;
use gdmi_core::amortized::{GdmiAmortized, TrainingSettings};
use gdmi_core::evaluate::{fresh_net, solve_sequence};
use gdmi_core::rng::stream;
use gdmi_core::{
    Component, Direct, Dls, Encoding, Gdmi, GdmiPaper, GoalComponent, GoalKind, GoalOutcome,
    GoalSampler, Indirect, LinearConstraint, Method, Plant, PlantError, PlantFactory, Problem,
    Trace, TrainContext, TrainingReport,
};
use std::sync::Arc;

/// A three-link planar arm (links 1, 0.8, 0.6), with the height of its elbow as a third
/// outcome for a one-sided goal.
#[derive(Clone, Default)]
struct Arm3;

impl Plant for Arm3 {
    fn action_dim(&self) -> usize {
        3
    }
    fn outcome_dim(&self) -> usize {
        3
    }
    fn execute(&mut self, a: &[f64], o: &mut [f64]) -> Result<(), PlantError> {
        let (p1, p2, p3) = (a[0], a[0] + a[1], a[0] + a[1] + a[2]);
        o[0] = p1.cos() + 0.8 * p2.cos() + 0.6 * p3.cos();
        o[1] = p1.sin() + 0.8 * p2.sin() + 0.6 * p3.sin();
        o[2] = p1.sin() + 0.8 * p2.sin();
        Ok(())
    }
}

impl PlantFactory for Arm3 {
    fn describe(&self) -> String {
        "three-link arm".into()
    }
    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(Arm3))
    }
}

fn problem(encoding: Encoding) -> Problem {
    let actions = ["q1", "q2", "q3"]
        .iter()
        .map(|n| Component::joint(n, encoding))
        .collect();
    let mut goal: Vec<GoalComponent> = ["x", "y"]
        .iter()
        .map(|n| GoalComponent::target(Component::linear(n, "m", -2.4, 2.4), 0.024))
        .collect();
    goal.push(GoalComponent {
        kind: GoalKind::Min(0.0),
        ..GoalComponent::target(Component::linear("elbow_y", "m", -1.8, 1.8), 0.0)
    });
    let learner = tanh_learner(vec![20]);
    Problem::new(Arc::new(Arm3), actions, goal, learner, false, 0).constrained(vec![
        // The joints' total turn at most 1 rad, the last two bend together by at most
        // 1.5 rad either way, and the first joint in the upper half turn.
        LinearConstraint::at_most(vec![1.0, 1.0, 1.0], 1.0),
        LinearConstraint {
            coefficients: vec![0.0, 1.0, 1.0],
            min: Some(-1.5),
            max: Some(1.5),
        },
        LinearConstraint::at_least(vec![1.0, 0.0, 0.0], 0.0),
    ])
}

fn methods() -> Vec<Box<dyn Method>> {
    vec![
        Box::new(GdmiPaper::default()),
        Box::new(Gdmi::default()),
        Box::new(GdmiAmortized {
            gdmi: Gdmi::default(),
            sampler: GoalSampler::Actions,
            settings: TrainingSettings::default(),
        }),
        Box::new(Direct::default()),
        Box::new(Indirect::default()),
        Box::new(Dls::default()),
    ]
}

/// Runs `method`'s training phase with at most `budget` plant calls, traced: its report,
/// the trained learner's parameters (`None` without a training phase) and its calls.
fn train_traced(
    p: &Problem,
    method: &mut dyn Method,
    budget: usize,
) -> (Option<TrainingReport>, Option<Vec<f64>>, Trace) {
    let mut plant = p.plant.build().unwrap();
    let mut projector = p.projector.clone();
    let mut rng = stream(5, 0);
    let mut net = fresh_net(p, &mut rng);
    let mut training = Trace::default();
    let report = method.train(&mut TrainContext::new(
        p,
        plant.as_mut(),
        net.as_mut(),
        &mut projector,
        &mut rng,
        &mut training,
        budget,
    ));
    let trained = report.is_some().then(|| net.params());
    (report, trained, training)
}

/// The feasible set's slack for the interior-point solutions of the QP.
const TOL: f64 = 1e-6;

/// Checks every call of `trace`; returns how many executed actions lie on a constraint
/// (where only the QP, not the clamp, could have put them).
fn assert_feasible(p: &Problem, method: &str, what: &str, trace: &Trace) -> usize {
    let on_a_row = |a: &[f64]| {
        p.projector.constraints().iter().any(|c| {
            let v = c.value(a);
            [c.min, c.max]
                .iter()
                .flatten()
                .any(|b| (v - b).abs() < 1e-6)
        })
    };
    let mut on_rows = 0;
    for row in &trace.rows {
        on_rows += usize::from(on_a_row(&row.action));
        assert!(
            p.projector.contains(&row.action, TOL),
            "{method} {what}: call {} ({:?}) executed the infeasible action {:?}",
            row.call,
            row.kind,
            row.action
        );
    }
    on_rows
}

#[test]
fn no_method_ever_executes_an_infeasible_action() {
    for encoding in [Encoding::Sincos, Encoding::Linear] {
        let p = problem(encoding);
        let goals = GoalSampler::Actions
            .sample(&p, 6, &mut stream(3, 0))
            .expect("the arm samples");
        for mut method in methods() {
            let name = method.name().to_string();
            // The training phase, traced.
            let (report, trained, training) = train_traced(&p, method.as_mut(), 300);
            let mut on_rows = assert_feasible(&p, &name, "training", &training);
            if let Some(report) = report {
                assert_eq!(report.plant_calls, training.rows.len(), "{name}");
            }
            // Every goal's run, traced.
            let mut traces = vec![Trace::default(); goals.len()];
            let results = solve_sequence(
                &p,
                method.as_ref(),
                &goals,
                7,
                300,
                false,
                trained.as_deref(),
                &mut traces,
            );
            for (r, t) in results.iter().zip(&traces) {
                assert!(
                    !matches!(r.outcome, GoalOutcome::ProjectionFailed { .. }),
                    "{name}: {:?}",
                    r.outcome
                );
                on_rows += assert_feasible(&p, &name, "solving", t);
                if r.action.iter().all(|a| a.is_finite()) {
                    assert!(p.projector.contains(&r.action, TOL), "{name}");
                }
            }
            // The constraints bind: some calls had to be projected, not just clamped.
            assert!(
                on_rows > 0,
                "{name} ({encoding:?}): no call on a constraint"
            );
        }
    }
}

#[test]
fn sampled_goals_meet_their_bounds_and_come_from_feasible_actions() {
    let p = problem(Encoding::Sincos);
    let goals = GoalSampler::Actions
        .sample(&p, 200, &mut stream(4, 0))
        .unwrap();
    assert_eq!(goals.len(), 200);
    // The one-sided component carries its declared bound, not the sampled outcome.
    assert!(goals.iter().all(|g| g[2] == 0.0));
    // Reachable under the constraints: gdmi reaches most of them.
    let results = gdmi_core::evaluate(&p, &Gdmi::default(), &goals[..40], 1, 300, None, &|| {});
    let reached = results.iter().filter(|r| r.reached()).count();
    assert!(reached >= 30, "{reached} of 40");
    for r in results.iter().filter(|r| r.reached()) {
        assert!(r.reached_outcome[2] >= 0.0);
        assert!(p.projector.contains(&r.action, TOL));
    }
}

#[test]
fn a_projection_that_does_not_solve_ends_the_goal_without_a_plant_call() {
    // An empty feasible set, built by hand past the spec's check: every QP is infeasible.
    let p = problem(Encoding::Linear).constrained(vec![
        LinearConstraint::at_least(vec![1.0, 0.0, 0.0], 2.0),
        LinearConstraint::at_most(vec![1.0, 0.0, 0.0], 1.0),
    ]);
    let goal = vec![vec![1.0, 1.0, 0.0]];
    for mut method in methods() {
        let name = method.name().to_string();
        let (report, _, training) = train_traced(&p, method.as_mut(), 50);
        assert!(
            training.rows.is_empty(),
            "{name} executed {:?}",
            training.rows[0].action
        );
        if let Some(report) = report {
            assert_eq!(report.plant_calls, 0, "{name}");
        }
        let mut traces = vec![Trace::default()];
        let r = solve_sequence(&p, method.as_ref(), &goal, 1, 100, false, None, &mut traces);
        assert!(
            matches!(&r[0].outcome, GoalOutcome::ProjectionFailed { message }
                if message.contains("PrimalInfeasible")),
            "{name}: {:?}",
            r[0].outcome
        );
        assert_eq!(r[0].plant_calls, 0, "{name}");
        assert!(traces[0].rows.is_empty(), "{name}");
    }
}
