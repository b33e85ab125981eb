//! One goal's run inside an experiment (a "leg"), as the experiments count it: reached
//! or cut off, plant calls, jolts, and whether it stalled on the way.

use crate::method::{GoalOutcome, GoalResult};
use crate::stats::{mean_std, Distribution};
use crate::trace::{CallRecord, Observer};
use serde::{Deserialize, Deserializer, Serialize};

/// Why a leg was cut off before reaching its goal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CutOff {
    /// The call cap was spent and no call of the last `stall_window` found a better
    /// error: the run was going round, not closing in.
    LimitCycle,
    /// The call cap was spent while the error was still improving in the last
    /// `stall_window` calls: a long spiral towards the goal.
    Spiral,
    /// The run failed: the plant failed (an error, a non-finite outcome, a time limit)
    /// or an action could not be put into the feasible set.
    PlantFailed,
    /// The process was asked to stop (Ctrl-C) during the leg.
    Interrupted,
}

/// Watches a leg's calls: the best error so far, when it was found, and the longest
/// stretch of calls without a better one.
#[derive(Debug, Clone)]
pub struct Watch {
    first: f64,
    best: f64,
    last_best_call: usize,
    longest_stall: usize,
    calls: usize,
}

impl Default for Watch {
    fn default() -> Self {
        Watch {
            first: f64::NAN,
            best: f64::INFINITY,
            last_best_call: 0,
            longest_stall: 0,
            calls: 0,
        }
    }
}

impl Observer for Watch {
    fn on_call(&mut self, r: &CallRecord<'_>) {
        self.calls = r.call;
        if r.call == 1 {
            self.first = r.error;
        }
        if r.error < self.best {
            self.best = r.error;
            self.last_best_call = r.call;
        } else {
            self.longest_stall = self.longest_stall.max(r.call - self.last_best_call);
        }
    }
}

/// What one leg did.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LegRecord {
    pub reached: bool,
    pub plant_calls: usize,
    /// The run's answers to a lack of progress: the seed loop's jolts, gdmi's restarts.
    pub jolts: usize,
    /// The seed loop's perturbations A → A* (0 for methods without them).
    pub perturbations: usize,
    /// The longest stretch of calls without a better error.
    pub longest_stall: usize,
    /// How far the leg's first call landed from its goal (NaN when it failed): on a
    /// return to A, what the learner forgot on the way. (JSON writes NaN as `null`.)
    #[serde(deserialize_with = "nan_when_null")]
    pub first_error: f64,
    pub cut_off: Option<CutOff>,
}

/// A number JSON wrote as `null` (a NaN) read back as NaN.
pub(super) fn nan_when_null<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

impl LegRecord {
    /// The record of a leg that ended in `result`, watched by `watch`.
    pub fn of(result: &GoalResult, watch: &Watch, stall_window: usize) -> Self {
        let cut_off = match result.outcome {
            GoalOutcome::Reached => None,
            GoalOutcome::PlantFailed { .. } | GoalOutcome::ProjectionFailed { .. } => {
                Some(CutOff::PlantFailed)
            }
            GoalOutcome::Interrupted => Some(CutOff::Interrupted),
            GoalOutcome::Exhausted => {
                if watch.calls - watch.last_best_call >= stall_window {
                    Some(CutOff::LimitCycle)
                } else {
                    Some(CutOff::Spiral)
                }
            }
        };
        LegRecord {
            reached: result.reached(),
            plant_calls: result.plant_calls,
            jolts: result.extras.get("jolts") + result.extras.get("restarts"),
            perturbations: result.extras.get("perturbations"),
            longest_stall: watch.longest_stall,
            first_error: watch.first,
            cut_off,
        }
    }

    /// The record of a leg that never ran: its plant could not be built.
    pub fn plant_failed() -> Self {
        LegRecord {
            reached: false,
            plant_calls: 0,
            jolts: 0,
            perturbations: 0,
            longest_stall: 0,
            first_error: f64::NAN,
            cut_off: Some(CutOff::PlantFailed),
        }
    }

    /// Whether the leg had a stretch of `stall_window` calls without a better error.
    pub fn stalled(&self, stall_window: usize) -> bool {
        self.longest_stall >= stall_window
    }
}

/// A set of legs (one cell of an experiment) summarised.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LegSummary {
    pub trials: usize,
    pub success_rate: f64,
    /// Mean and sample standard deviation of the plant calls of the legs that reached
    /// their goal (the seed left interrupted runs out of its figure 7).
    pub mean_calls: f64,
    pub std_calls: f64,
    pub median_calls: f64,
    /// The same over every leg, a cut-off leg counting the calls it made (the cap).
    pub mean_calls_all: f64,
    pub std_calls_all: f64,
    /// Legs cut off by the call cap: limit cycles + spirals (failed legs are counted
    /// apart, in `plant_failures`).
    pub cut_off: usize,
    pub limit_cycles: usize,
    pub spirals: usize,
    /// Legs that failed: the plant failed, or an action could not be made feasible.
    pub plant_failures: usize,
    /// Legs that needed at least one jolt, and the mean jolts per leg.
    pub jolted: usize,
    pub jolts_mean: f64,
    /// Legs with a stretch of `stall_window` calls without a better error.
    pub stalled: usize,
    /// Plant calls of the stalled legs that still reached their goal: the long spirals.
    pub spiral_calls: Distribution,
    /// Distance from the goal of each leg's first call.
    pub first_error: Distribution,
}

impl LegSummary {
    pub fn of(legs: &[&LegRecord], stall_window: usize) -> Self {
        let n = legs.len();
        let calls = |f: &dyn Fn(&LegRecord) -> bool| -> Vec<f64> {
            legs.iter()
                .filter(|l| f(l))
                .map(|l| l.plant_calls as f64)
                .collect()
        };
        let reached = calls(&|l| l.reached);
        let all = calls(&|_| true);
        let (mean_calls, std_calls) = mean_std(&reached);
        let (mean_calls_all, std_calls_all) = mean_std(&all);
        let count = |c: CutOff| legs.iter().filter(|l| l.cut_off == Some(c)).count();
        LegSummary {
            trials: n,
            success_rate: reached.len() as f64 / n.max(1) as f64,
            mean_calls,
            std_calls,
            median_calls: Distribution::of(reached.iter().copied()).median,
            mean_calls_all,
            std_calls_all,
            cut_off: count(CutOff::LimitCycle) + count(CutOff::Spiral),
            limit_cycles: count(CutOff::LimitCycle),
            spirals: count(CutOff::Spiral),
            plant_failures: count(CutOff::PlantFailed),
            jolted: legs.iter().filter(|l| l.jolts > 0).count(),
            jolts_mean: legs.iter().map(|l| l.jolts as f64).sum::<f64>() / n.max(1) as f64,
            stalled: legs.iter().filter(|l| l.stalled(stall_window)).count(),
            spiral_calls: Distribution::of(calls(&|l| l.reached && l.stalled(stall_window))),
            first_error: Distribution::of(legs.iter().map(|l| l.first_error)),
        }
    }
}
