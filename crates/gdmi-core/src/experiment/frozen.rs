//! A joint that freezes mid-run (the seed's 4.3): on goals still reachable with the joint
//! stuck, does the learner treat the changed plant as a new problem and solve it?
//!
//! Trial `i` draws a random feasible action a* (as [`crate::GoalSampler::Actions`] does:
//! uniform over the feasible set, one-sided goal components at their declared bounds,
//! draws that miss a bound or that the plant fails on drawn again) and takes its outcome
//! as the goal G. Two runs then start from the same learner and the same random stream: a
//! control on the intact plant, and a run on which component K jams after C calls. Until
//! the jam both runs are identical, call for call, so their difference is the fault's
//! alone. The joint jams either at a*'s angle ([`JamAngle::Reaching`]: G is reachable
//! with the joint stuck by construction) or where it is at the jam
//! ([`JamAngle::WhereItIs`]: trials whose goal that angle puts out of reach, by the
//! caller's test, are counted apart and left out of the summaries).

use super::fault::Jammed;
use super::leg::{LegRecord, LegSummary, Watch};
use super::trial::Trial;
use super::{par_jobs, ExperimentSettings, JobStore};
use crate::method::Method;
use crate::plant::{check_finite, Plant, PlantError};
use crate::problem::Problem;
use crate::rng::Rng;
use crate::stats::mean_std;
use serde::{Deserialize, Serialize};

/// When the joint jams.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FreezeAt {
    /// After this many plant calls of the run (0: jammed from the start).
    Call(usize),
    /// Halfway through each trial's control run: after ⌊n/2⌋ calls, where n is the
    /// plant calls the control spent, and never before the first; so the fault strikes
    /// mid-run on every goal that takes the control at least two calls, and a goal the
    /// control reached in one call is not affected.
    Halfway,
}

/// At which angle the joint jams.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum JamAngle {
    /// At the angle of the configuration a* the goal was drawn from: the goal stays
    /// reachable, but the jam also puts the joint where one solution has it.
    Reaching,
    /// Where the joint is when it jams (the angle of call C): a fault that knows nothing
    /// of the goal.
    WhereItIs,
}

/// Whether `goal` is reachable with the jammed component held at `value`.
pub type Reachable<'a> = &'a (dyn Fn(&[f64], f64) -> bool + Sync);

/// The fault to inject.
#[derive(Clone, Copy)]
pub struct Fault<'a> {
    pub component: usize,
    pub at: FreezeAt,
    pub angle: JamAngle,
    /// For [`JamAngle::WhereItIs`]: the test of which goals the jam leaves reachable
    /// (`None`: every one counts).
    pub reachable: Option<Reachable<'a>>,
}

/// One trial.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FrozenTrial {
    pub goal: Vec<f64>,
    /// The value the component jammed at (NaN when it was to jam where it was and the run
    /// ended first), and after how many calls.
    #[serde(deserialize_with = "super::leg::nan_when_null")]
    pub jam_value: f64,
    pub jam_after: usize,
    /// Whether the goal was reachable with the component at `jam_value`.
    pub reachable: bool,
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
    pub angle: JamAngle,
    /// Trials whose goal the jam put out of reach: left out of everything below.
    pub unreachable: usize,
    /// The control, and the run with the jam, over the trials whose goal stayed reachable.
    pub control: LegSummary,
    pub frozen: LegSummary,
    /// Of those, the trials on which the jam struck before the goal was reached, and both
    /// runs over just them.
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

/// Runs the experiment. Fails only when the goals cannot be drawn (the plant fails on
/// nearly every draw, or the bounds are almost never met), or the plant cannot be built.
/// Job `trial` is a trial; `store` says which run here (a shard's report sums up the
/// trials it has).
pub fn frozen(
    problem: &Problem,
    method: &dyn Method,
    fault: &Fault<'_>,
    settings: &ExperimentSettings,
    done: &(dyn Fn() + Sync),
    store: &dyn JobStore,
) -> Result<FrozenReport, PlantError> {
    let draws = draw(problem, settings.trials, &mut settings.goal_rng())?;
    let window = settings.stall_window;
    let k = fault.component;
    // One run of trial `trial`; with a jam (value, after), also the value it jammed at.
    let run_one = |trial: usize, plant: &mut dyn Plant, jam: Option<(Option<f64>, usize)>| {
        let goal = &draws[trial].1;
        let mut learner = Trial::new(problem, settings.seed, trial, settings.max_calls);
        let mut watch = Watch::default();
        plant.reset();
        let mut solve = |plant: &mut dyn Plant| learner.solve(method, plant, &mut watch, goal);
        let (result, value) = match jam {
            Some((value, after)) => {
                let mut jammed = Jammed::new(plant, k, value, after);
                let result = solve(&mut jammed);
                (result, jammed.value().unwrap_or(f64::NAN))
            }
            None => (solve(plant), f64::NAN),
        };
        (LegRecord::of(&result, &watch, window), value)
    };
    let run = |trial: usize, plant: &mut dyn Plant| -> Option<FrozenTrial> {
        let (action, goal) = &draws[trial];
        let (control, _) = run_one(trial, plant, None);
        let jam_after = match fault.at {
            FreezeAt::Call(c) => c,
            FreezeAt::Halfway => (control.plant_calls / 2).max(1),
        };
        let given = match fault.angle {
            JamAngle::Reaching => Some(action[k]),
            JamAngle::WhereItIs => None,
        };
        let (frozen, jam_value) = run_one(trial, plant, Some((given, jam_after)));
        // A jam that struck after the run had ended leaves every goal as it was.
        let struck = control.plant_calls > jam_after && jam_value.is_finite();
        let reachable = match (fault.angle, fault.reachable) {
            (JamAngle::WhereItIs, Some(test)) if struck => test(goal, jam_value),
            _ => true,
        };
        Some(FrozenTrial {
            goal: goal.clone(),
            jam_value,
            jam_after,
            reachable,
            control,
            frozen,
        })
    };
    let failed = |_: usize, _: &PlantError| None;
    let runs: Vec<FrozenTrial> = par_jobs(
        problem.plant.as_ref(),
        settings.trials,
        &run,
        &failed,
        done,
        store,
    )
    .into_iter()
    .flatten()
    .collect::<Option<_>>()
    .ok_or_else(|| PlantError::Failed("could not build the plant".into()))?;

    let counted = |t: &&FrozenTrial| t.reachable;
    let summary = |pick: &dyn Fn(&FrozenTrial) -> Option<&LegRecord>| {
        let legs: Vec<&LegRecord> = runs.iter().filter(counted).filter_map(pick).collect();
        LegSummary::of(&legs, window)
    };
    let extra: Vec<f64> = runs
        .iter()
        .filter(counted)
        .filter(|t| t.affected() && t.control.reached && t.frozen.reached)
        .map(|t| t.frozen.plant_calls as f64 - t.control.plant_calls as f64)
        .collect();
    let (extra_calls_mean, extra_calls_std) = mean_std(&extra);
    Ok(FrozenReport {
        trials: settings.trials,
        component: k,
        at: fault.at,
        angle: fault.angle,
        unreachable: runs.iter().filter(|t| !t.reachable).count(),
        control: summary(&|t| Some(&t.control)),
        frozen: summary(&|t| Some(&t.frozen)),
        affected: runs.iter().filter(counted).filter(|t| t.affected()).count(),
        affected_control: summary(&|t| t.affected().then_some(&t.control)),
        affected_frozen: summary(&|t| t.affected().then_some(&t.frozen)),
        extra_calls_mean,
        extra_calls_std,
        runs,
    })
}

/// A random action and its outcome.
type Draw = (Vec<f64>, Vec<f64>);

/// `n` random feasible actions and their outcomes as goals, one-sided components at
/// their bounds. A draw the plant fails on, or whose outcome misses a bound, is drawn
/// again, up to `1000·(n + 1)` times in all.
pub(super) fn draw(problem: &Problem, n: usize, rng: &mut Rng) -> Result<Vec<Draw>, PlantError> {
    let mut plant = problem.plant.build()?;
    let mut projector = problem.projector.clone();
    let mut out = Vec::with_capacity(n);
    let (mut misses, mut last) = (0usize, String::from("bounds missed"));
    while out.len() < n {
        if misses > 1000 * (n + 1) {
            return Err(PlantError::Failed(format!(
                "drew {} of {n} goals: {misses} random feasible actions failed or missed \
                 the goal's bounds (last: {last})",
                out.len()
            )));
        }
        let action = crate::sampler::feasible_action(problem, &mut projector, rng)
            .map_err(|e| PlantError::Failed(e.to_string()))?;
        let mut outcome = vec![0.0; problem.goal_dim()];
        plant.reset();
        if let Err(e) = plant
            .execute(&action, &mut outcome)
            .and_then(|()| check_finite(&outcome))
        {
            misses += 1;
            last = e.to_string();
            continue;
        }
        let (goal, met) = problem.goal_at(&outcome);
        if met {
            out.push((action, goal));
        } else {
            misses += 1;
        }
    }
    Ok(out)
}
