//! A joint that freezes mid-run (the seed's 4.3): on goals still reachable with the joint
//! stuck, does the learner treat the changed plant as a new problem and solve it?
//!
//! Trial `i` draws a random action a* (uniform over the action box) and takes its outcome
//! as the goal G, and a*'s component K as the angle the joint jams at: G is reachable
//! with the joint stuck by construction (a* reaches it). Two runs then start from the
//! same learner and the same random stream: a control on the intact plant, and a run on
//! which component K jams after C calls. Until the jam both runs are identical, call for
//! call, so their difference is the fault's alone.

use super::fault::Jammed;
use super::leg::{LegRecord, LegSummary, Watch};
use super::{par_jobs, ExperimentSettings};
use crate::evaluate::fresh_net;
use crate::method::{Method, SolveContext};
use crate::plant::{check_finite, Plant, PlantError};
use crate::problem::Problem;
use crate::rng::{stream, Rng};
use crate::stats::mean_std;
use rand::Rng as _;
use serde::Serialize;

/// When the joint jams.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FreezeAt {
    /// After this many plant calls of the run (0: jammed from the start).
    Call(usize),
    /// Halfway through each trial's control run: after ⌊n/2⌋ calls, where n is the
    /// plant calls the control spent; so the fault strikes mid-run on every goal that
    /// takes the control at least two calls.
    Halfway,
}

/// One trial.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrozenTrial {
    pub goal: Vec<f64>,
    /// The value the component jams at (a*'s), and after how many calls.
    pub jam_value: f64,
    pub jam_after: usize,
    pub control: LegRecord,
    pub frozen: LegRecord,
}

impl FrozenTrial {
    /// Whether the jam happened before the run ended (runs identical until then).
    pub fn affected(&self) -> bool {
        self.control.plant_calls > self.jam_after
    }
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrozenReport {
    pub trials: usize,
    pub component: usize,
    pub at: FreezeAt,
    /// Every trial: the control, and the run with the jam.
    pub control: LegSummary,
    pub frozen: LegSummary,
    /// Trials on which the jam struck before the goal was reached, and both runs over
    /// just those.
    pub affected: usize,
    pub affected_control: LegSummary,
    pub affected_frozen: LegSummary,
    /// Over affected trials where both runs reached: mean and standard deviation of the
    /// extra plant calls the jam cost (frozen − control).
    pub extra_calls_mean: f64,
    pub extra_calls_std: f64,
    #[serde(skip)]
    pub runs: Vec<FrozenTrial>,
}

/// Runs the experiment on action component `component`. Fails only when the plant fails
/// while the goals are drawn.
pub fn frozen(
    problem: &Problem,
    method: &dyn Method,
    component: usize,
    at: FreezeAt,
    settings: &ExperimentSettings,
    done: &(dyn Fn() + Sync),
) -> Result<FrozenReport, PlantError> {
    let draws = draw(
        problem,
        settings.trials,
        &mut stream(settings.seed, u64::MAX),
    )?;
    let window = settings.stall_window;
    let run_one = |trial: usize, plant: &mut dyn Plant, jam: Option<(f64, usize)>| {
        let goal = &draws[trial].1;
        let mut rng = stream(settings.seed, trial as u64);
        let mut net = fresh_net(problem, &mut rng);
        let mut projector = problem.projector.clone();
        let mut watch = Watch::default();
        plant.reset();
        let mut jammed;
        let plant: &mut dyn Plant = match jam {
            Some((value, after)) => {
                jammed = Jammed::new(plant, component, value, after);
                &mut jammed
            }
            None => plant,
        };
        let mut ctx = SolveContext {
            problem,
            plant,
            net: net.as_mut(),
            projector: &mut projector,
            rng: &mut rng,
            observer: &mut watch,
            max_calls: settings.max_calls,
        };
        let result = method.solve(&mut ctx, goal);
        LegRecord::of(&result, &watch, window)
    };
    let run = |trial: usize, plant: &mut dyn Plant| -> Option<FrozenTrial> {
        let (action, goal) = &draws[trial];
        let control = run_one(trial, plant, None);
        let jam_after = match at {
            FreezeAt::Call(c) => c,
            FreezeAt::Halfway => control.plant_calls / 2,
        };
        let frozen = run_one(trial, plant, Some((action[component], jam_after)));
        Some(FrozenTrial {
            goal: goal.clone(),
            jam_value: action[component],
            jam_after,
            control,
            frozen,
        })
    };
    let failed = |_: usize, _: &PlantError| None;
    let runs: Vec<FrozenTrial> =
        par_jobs(problem.plant.as_ref(), settings.trials, &run, &failed, done)
            .into_iter()
            .collect::<Option<_>>()
            .ok_or_else(|| PlantError::Failed("could not build the plant".into()))?;

    let summary = |pick: &dyn Fn(&FrozenTrial) -> Option<&LegRecord>| {
        let legs: Vec<&LegRecord> = runs.iter().filter_map(pick).collect();
        LegSummary::of(&legs, window)
    };
    let extra: Vec<f64> = runs
        .iter()
        .filter(|t| t.affected() && t.control.reached && t.frozen.reached)
        .map(|t| t.frozen.plant_calls as f64 - t.control.plant_calls as f64)
        .collect();
    let (extra_calls_mean, extra_calls_std) = mean_std(&extra);
    Ok(FrozenReport {
        trials: settings.trials,
        component,
        at,
        control: summary(&|t| Some(&t.control)),
        frozen: summary(&|t| Some(&t.frozen)),
        affected: runs.iter().filter(|t| t.affected()).count(),
        affected_control: summary(&|t| t.affected().then_some(&t.control)),
        affected_frozen: summary(&|t| t.affected().then_some(&t.frozen)),
        extra_calls_mean,
        extra_calls_std,
        runs,
    })
}

/// A random action and its outcome.
type Draw = (Vec<f64>, Vec<f64>);

/// `n` random actions, uniform over the action box, and their outcomes.
fn draw(problem: &Problem, n: usize, rng: &mut Rng) -> Result<Vec<Draw>, PlantError> {
    let mut plant = problem.plant.build()?;
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        let action: Vec<f64> = problem
            .actions
            .components()
            .iter()
            .map(|c| rng.gen_range(c.lo..=c.hi))
            .collect();
        let mut outcome = vec![0.0; problem.goal_dim()];
        plant.reset();
        plant.execute(&action, &mut outcome)?;
        check_finite(&outcome)?;
        out.push((action, outcome));
    }
    Ok(out)
}
