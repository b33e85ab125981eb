//! The frozen-joint experiment: runs match the control until the jam, the jam value is
//! that of the last free call, unreachable goals are left out, and goal draws survive a
//! failing plant and keep one-sided bounds.

use super::*;
use crate::GdmiPaper;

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
        .install(|| frozen(&p, &m, &halfway, &s, &|| {}, &AllJobs))
        .unwrap();
    let again = pool(1)
        .install(|| frozen(&p, &m, &halfway, &s, &|| {}, &AllJobs))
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
        &AllJobs,
    )
    .unwrap();
    assert_eq!(late.affected, 0);
    assert_eq!(late.control, late.frozen);
    assert_eq!(late.control, r.control, "the same goals and learners");
    // Jammed where it is: the value is that of the last free call (call 3 of the
    // control, replayed here with a plant that records its actions), and goals the test
    // calls unreachable are left out.
    let here = fault(FreezeAt::Call(3), JamAngle::WhereItIs);
    let w = frozen(&p, &m, &here, &s, &|| {}, &AllJobs).unwrap();
    assert_eq!(w.unreachable, 0);
    let mut checked = 0;
    for (i, t) in w.runs.iter().enumerate().filter(|(_, t)| t.affected()) {
        let mut plant = Recording::default();
        let mut learner = crate::experiment::trial::Trial::new(&p, s.seed, i, s.max_calls);
        let mut watch = crate::experiment::leg::Watch::default();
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
    let w = frozen(&p, &m, &out, &s, &|| {}, &AllJobs).unwrap();
    assert_eq!(
        w.unreachable,
        w.runs.iter().filter(|t| t.affected()).count()
    );
    assert_eq!(w.frozen.trials, 30 - w.unreachable);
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
        TwoLink::default().execute(a, o)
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
        TwoLink::default().execute(a, o)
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
        &AllJobs,
    )
    .expect("a failing draw is drawn again, not the end of the experiment");
    assert_eq!(r.runs.len(), 40);
    // Every goal is the outcome of an action the plant took.
    let draws =
        crate::experiment::frozen::draw(&p, 40, &mut crate::rng::stream(5, u64::MAX)).unwrap();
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
    let draws =
        crate::experiment::frozen::draw(&p, 200, &mut crate::rng::stream(5, u64::MAX)).unwrap();
    for (a, g) in &draws {
        let mut o = [0.0; 2];
        TwoLink::default().execute(a, &mut o).unwrap();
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
        &AllJobs,
    )
    .unwrap();
    assert!(r.runs.iter().all(|t| t.control.plant_calls == 1));
    assert_eq!(r.affected, 0);
    for t in &r.runs {
        assert_eq!(t.jam_after, 1);
        assert_eq!(t.control, t.frozen, "no jam, no difference");
    }
}
