//! The experiments on a small two-link arm written here (gdmi-core knows no plant crate).

use super::*;
use crate::encoding::Component;
use crate::method::{GoalOutcome, GoalResult};
use crate::mlp::{Activation, MlpConfig};
use crate::problem::GoalComponent;
use crate::trace::{CallKind, CallRecord, Observer};
use crate::{GdmiPaper, Method};
use std::sync::Arc;

/// A two-link planar arm (links 1.0 and 0.7), joint angles in, (x, y) out.
#[derive(Clone)]
struct TwoLink;
impl Plant for TwoLink {
    fn action_dim(&self) -> usize {
        2
    }
    fn outcome_dim(&self) -> usize {
        2
    }
    fn execute(&mut self, a: &[f64], o: &mut [f64]) -> Result<(), PlantError> {
        o[0] = a[0].cos() + 0.7 * (a[0] + a[1]).cos();
        o[1] = a[0].sin() + 0.7 * (a[0] + a[1]).sin();
        Ok(())
    }
}
impl PlantFactory for TwoLink {
    fn describe(&self) -> String {
        "two-link arm".into()
    }
    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(TwoLink))
    }
}

fn problem() -> Problem {
    let actions = vec![
        Component::linear("q1", "rad", -3.0, 3.0),
        Component::linear("q2", "rad", -3.0, 3.0),
    ];
    let goal = ["x", "y"]
        .iter()
        .map(|n| GoalComponent::target(Component::linear(n, "", -1.7, 1.7), 0.03))
        .collect();
    let learner = MlpConfig {
        inputs: 0,
        outputs: 0,
        hidden: vec![10],
        hidden_activation: Activation::Tanh,
        output_activation: Activation::Linear,
        init_scale: 1.0,
    };
    Problem::new(Arc::new(TwoLink), actions, goal, learner, false, 0)
}

fn settings(trials: usize) -> ExperimentSettings {
    ExperimentSettings {
        trials,
        seed: 5,
        max_calls: 600,
        stall_window: 100,
    }
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
}

#[test]
fn aba_walks_three_legs_per_hidden_size_and_ignores_the_pool_size() {
    let p = problem();
    let goals = AbaGoals::Fixed {
        a: vec![1.2, 0.6],
        b: vec![-0.4, 1.1],
    };
    let run = |threads| {
        pool(threads).install(|| {
            aba(
                &p,
                &GdmiPaper::default(),
                &[4, 12],
                &goals,
                &settings(24),
                &|| {},
            )
        })
    };
    let one = run(1);
    assert_eq!(one, run(2), "results depend on the pool size");
    assert_eq!(one.trials, 24);
    assert_eq!(
        one.hidden.iter().map(|h| h.hidden).collect::<Vec<_>>(),
        [4, 12]
    );
    for h in &one.hidden {
        let names: Vec<&str> = h.legs.iter().map(|l| l.leg).collect();
        assert_eq!(names, LEG_NAMES);
        for l in &h.legs {
            let s = &l.summary;
            assert_eq!(s.trials, 24);
            assert!((0.0..=1.0).contains(&s.success_rate));
            assert_eq!(s.cut_off, s.limit_cycles + s.spirals);
            let reached = (s.success_rate * 24.0).round() as usize;
            assert_eq!(
                reached + s.cut_off + s.plant_failures,
                24,
                "every leg is reached, cut off or failed"
            );
        }
        // The seed's loop reaches most goals of this easy arm.
        assert!(
            h.legs.iter().all(|l| l.summary.success_rate >= 0.7),
            "{h:?}"
        );
    }
}

#[test]
fn gdmi_carrying_its_weights_returns_to_a_cheaper_than_it_first_reached_it() {
    let p = problem();
    let goals = AbaGoals::Fixed {
        a: vec![1.2, 0.6],
        b: vec![-0.4, 1.1],
    };
    let r = aba(
        &p,
        &crate::Gdmi::default(),
        &[12],
        &goals,
        &settings(60),
        &|| {},
    );
    let legs = &r.hidden[0].legs;
    assert!(
        legs[2].summary.mean_calls_all < 0.75 * legs[0].summary.mean_calls_all,
        "A again {} vs A {}",
        legs[2].summary.mean_calls_all,
        legs[0].summary.mean_calls_all
    );
}

#[test]
fn a_jammed_component_is_held_from_the_call_after_the_jam() {
    let mut inner = TwoLink;
    let mut jam = Jammed::new(&mut inner, 1, Some(0.5), 2);
    let mut o = [0.0; 2];
    let mut at = |jam: &mut Jammed, q2: f64| {
        jam.execute(&[0.3, q2], &mut o).unwrap();
        o
    };
    let free = at(&mut jam, -1.0);
    assert_ne!(free, at(&mut jam, 0.5 + 0.9), "still free on call 2");
    let held = at(&mut jam, -1.0);
    let mut reference = [0.0; 2];
    TwoLink.execute(&[0.3, 0.5], &mut reference).unwrap();
    assert_eq!(held, reference, "call 3 sees the jammed value");
    jam.reset();
    assert_eq!(at(&mut jam, -1.0), free, "reset undoes the jam");
    // Jammed where it is: at the angle of the last free call.
    let mut inner = TwoLink;
    let mut jam = Jammed::new(&mut inner, 1, None, 2);
    at(&mut jam, -1.0);
    assert_eq!(jam.value(), None);
    at(&mut jam, 0.5);
    assert_eq!(jam.value(), Some(0.5));
    assert_eq!(at(&mut jam, -1.0), reference);
    jam.reset();
    assert_eq!(jam.value(), None, "reset forgets where it jammed");
}

#[test]
fn frozen_runs_match_the_control_until_the_jam_and_still_reach_reachable_goals() {
    let p = problem();
    let s = settings(30);
    let fault = |at, angle| Fault {
        component: 1,
        at,
        angle,
        reachable: None,
    };
    let halfway = fault(FreezeAt::Halfway, JamAngle::Reaching);
    let m = GdmiPaper::default();
    let r = pool(2)
        .install(|| frozen(&p, &m, &halfway, &s, &|| {}))
        .unwrap();
    let again = pool(1)
        .install(|| frozen(&p, &m, &halfway, &s, &|| {}))
        .unwrap();
    assert_eq!(r, again);
    assert_eq!(r.runs.len(), 30);
    for t in &r.runs {
        assert_eq!(t.jam_after, (t.control.plant_calls / 2).max(1));
        if !t.affected() {
            assert_eq!(t.control, t.frozen, "no jam, no difference");
        }
    }
    assert!(r.affected > 20, "{}", r.affected);
    assert!(r.frozen.success_rate >= 0.7, "{:?}", r.frozen);
    // Jammed too late to matter: the runs are the control's.
    let late = frozen(
        &p,
        &m,
        &fault(FreezeAt::Call(10_000), JamAngle::Reaching),
        &s,
        &|| {},
    )
    .unwrap();
    assert_eq!(late.affected, 0);
    assert_eq!(late.control, late.frozen);
    assert_eq!(late.control, r.control, "the same goals and learners");
    // Jammed where it is: the value is that of the last free call (call 3 of the
    // control, replayed here with a plant that records its actions), and goals the test
    // calls unreachable are left out.
    let here = fault(FreezeAt::Call(3), JamAngle::WhereItIs);
    let w = frozen(&p, &m, &here, &s, &|| {}).unwrap();
    assert_eq!(w.unreachable, 0);
    let mut checked = 0;
    for (i, t) in w.runs.iter().enumerate().filter(|(_, t)| t.affected()) {
        let mut plant = Recording::default();
        let mut learner = super::trial::Trial::new(&p, s.seed, i, s.max_calls);
        let mut watch = super::leg::Watch::default();
        learner.solve(&m, &mut plant, &mut watch, &t.goal);
        assert_eq!(plant.actions.len(), t.control.plant_calls);
        assert_eq!(
            t.jam_value.to_bits(),
            plant.actions[2][1].to_bits(),
            "trial {i}"
        );
        checked += 1;
    }
    assert!(checked > 10, "{checked}");
    let none: Reachable = &|_, _| false;
    let out = Fault {
        reachable: Some(none),
        ..here
    };
    let w = frozen(&p, &m, &out, &s, &|| {}).unwrap();
    assert_eq!(
        w.unreachable,
        w.runs.iter().filter(|t| t.affected()).count()
    );
    assert_eq!(w.frozen.trials, 30 - w.unreachable);
}

#[test]
fn the_sweep_solves_the_same_goals_in_every_cell() {
    let p = problem();
    let goals = vec![
        vec![1.2, 0.6],
        vec![-0.4, 1.1],
        vec![0.2, -1.3],
        vec![1.5, 0.0],
    ];
    let cell = |hidden, rule, lr| SweepCell {
        hidden,
        rule,
        learning_rate: lr,
        method: Box::new(GdmiPaper {
            settings: crate::PaperSettings {
                learning_rate: lr,
                ..Default::default()
            },
        }) as Box<dyn Method>,
    };
    let cells = [
        cell(4, RateRule::Fixed, 0.2),
        cell(16, RateRule::Fixed, 0.2),
        cell(16, RateRule::Scaled, 0.05),
    ];
    let s = settings(goals.len());
    let r = pool(2).install(|| hidden_sweep(&p, &cells, &goals, &s, &|| {}));
    assert_eq!(
        r,
        pool(1).install(|| hidden_sweep(&p, &cells, &goals, &s, &|| {}))
    );
    assert_eq!(r.cells.len(), 3);
    assert_eq!(r.cells[2].rate, RateRule::Scaled);
    assert!(r.cells.iter().all(|c| c.summary.trials == 4));
    assert_ne!(r.cells[1], r.cells[2], "the rate matters");
}

#[test]
fn a_cut_off_leg_is_a_limit_cycle_when_it_stopped_improving() {
    let record = |errors: &[f64]| {
        let mut w = Watch::default();
        for (i, &e) in errors.iter().enumerate() {
            w.on_call(&CallRecord {
                call: i + 1,
                kind: CallKind::Proposed,
                goal: &[0.0],
                action: &[0.0],
                outcome: Some(&[0.0]),
                error: e,
            });
        }
        let result = GoalResult {
            goal: vec![0.0],
            outcome: GoalOutcome::Exhausted,
            plant_calls: errors.len(),
            error: 0.0,
            action: vec![],
            reached_outcome: vec![],
            extras: crate::method::Extras(vec![("jolts", 1)]),
        };
        LegRecord::of(&result, &w, 10)
    };
    // Better and better, very slowly: a spiral.
    let spiral: Vec<f64> = (0..50).map(|i| 1.0 - 0.001 * i as f64).collect();
    let s = record(&spiral);
    assert_eq!(s.cut_off, Some(CutOff::Spiral));
    assert_eq!(s.longest_stall, 0);
    assert_eq!(s.first_error, 1.0);
    // Round and round between two errors after an early best: a limit cycle.
    let cycle: Vec<f64> = [0.1]
        .into_iter()
        .chain((0..40).map(|i| if i % 2 == 0 { 0.3 } else { 0.4 }))
        .collect();
    let c = record(&cycle);
    assert_eq!(c.cut_off, Some(CutOff::LimitCycle));
    assert_eq!(c.longest_stall, 40);
    assert!(c.stalled(10) && !s.stalled(10));
    let summary = LegSummary::of(&[&s, &c], 10);
    assert_eq!(
        (summary.cut_off, summary.limit_cycles, summary.spirals),
        (2, 1, 1)
    );
    assert_eq!(summary.jolted, 2);
    assert_eq!(summary.success_rate, 0.0);
    assert!(summary.mean_calls.is_nan(), "no leg reached");
    assert_eq!(summary.mean_calls_all, 45.5);
}

/// [`TwoLink`] that keeps every action it was given.
#[derive(Default)]
struct Recording {
    actions: Vec<Vec<f64>>,
}
impl Plant for Recording {
    fn action_dim(&self) -> usize {
        2
    }
    fn outcome_dim(&self) -> usize {
        2
    }
    fn execute(&mut self, a: &[f64], o: &mut [f64]) -> Result<(), PlantError> {
        self.actions.push(a.to_vec());
        TwoLink.execute(a, o)
    }
}

/// [`TwoLink`] that fails wherever q1 > 2 (a twelfth of the action box).
#[derive(Clone)]
struct FailsBeyond;
impl Plant for FailsBeyond {
    fn action_dim(&self) -> usize {
        2
    }
    fn outcome_dim(&self) -> usize {
        2
    }
    fn execute(&mut self, a: &[f64], o: &mut [f64]) -> Result<(), PlantError> {
        if a[0] > 2.0 {
            return Err(PlantError::Failed("q1 beyond 2".into()));
        }
        TwoLink.execute(a, o)
    }
}
impl PlantFactory for FailsBeyond {
    fn describe(&self) -> String {
        "two-link arm failing beyond q1 = 2".into()
    }
    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(FailsBeyond))
    }
}

fn halfway_reaching() -> Fault<'static> {
    Fault {
        component: 1,
        at: FreezeAt::Halfway,
        angle: JamAngle::Reaching,
        reachable: None,
    }
}

#[test]
fn frozen_goals_are_redrawn_when_the_plant_fails_on_them() {
    let mut p = problem();
    p.plant = Arc::new(FailsBeyond);
    let r = frozen(
        &p,
        &GdmiPaper::default(),
        &halfway_reaching(),
        &settings(40),
        &|| {},
    )
    .expect("a failing draw is drawn again, not the end of the experiment");
    assert_eq!(r.runs.len(), 40);
    // Every goal is the outcome of an action the plant took.
    let draws = super::frozen::draw(&p, 40, &mut crate::rng::stream(5, u64::MAX)).unwrap();
    assert!(draws.iter().all(|(a, _)| a[0] <= 2.0));
    assert_eq!(
        draws.iter().map(|d| d.1.clone()).collect::<Vec<_>>(),
        r.runs.iter().map(|t| t.goal.clone()).collect::<Vec<_>>()
    );
}

#[test]
fn frozen_goals_keep_one_sided_bounds() {
    // y ≥ 0.4: the goal's y is the bound, and every drawn configuration meets it.
    let mut p = problem();
    p.goal[1].kind = crate::GoalKind::Min(0.4);
    p.goal[1].tolerance = 0.0;
    let draws = super::frozen::draw(&p, 200, &mut crate::rng::stream(5, u64::MAX)).unwrap();
    for (a, g) in &draws {
        let mut o = [0.0; 2];
        TwoLink.execute(a, &mut o).unwrap();
        assert_eq!(g[1], 0.4);
        assert!(o[1] >= 0.4, "{a:?} → {o:?}");
        assert_eq!(g[0], o[0]);
    }
}

#[test]
fn a_control_that_reaches_at_once_is_not_affected_by_a_halfway_jam() {
    // A tolerance wider than the workspace: every control reaches at its first call, so
    // a halfway jam (after ⌊1/2⌋ = 0 calls, once) would strike a run that had ended.
    let mut p = problem();
    for g in &mut p.goal {
        g.tolerance = 10.0;
    }
    let r = frozen(
        &p,
        &GdmiPaper::default(),
        &halfway_reaching(),
        &settings(20),
        &|| {},
    )
    .unwrap();
    assert!(r.runs.iter().all(|t| t.control.plant_calls == 1));
    assert_eq!(r.affected, 0);
    for t in &r.runs {
        assert_eq!(t.jam_after, 1);
        assert_eq!(t.control, t.frozen, "no jam, no difference");
    }
}
