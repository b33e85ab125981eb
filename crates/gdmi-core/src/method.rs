//! A method solves goals on a plant through the executor ([`crate::run`]), which counts
//! its plant calls. GDMI and every baseline stand behind this one face, so that
//! comparisons count identically.

use crate::learner::InverseModel;
use crate::plant::Plant;
use crate::problem::Problem;
use crate::projector::Projector;
use crate::rng::Rng;
use crate::run::{CountedPlant, Run, Solver};
use crate::trace::Observer;
use serde::{Deserialize, Serialize};

/// How a goal's run ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum GoalOutcome {
    /// An outcome within tolerance of the goal in every component.
    Reached,
    /// The plant-call cap was spent without reaching the goal.
    Exhausted,
    /// The plant failed on the last call; the message says why.
    PlantFailed { message: String },
    /// An action could not be put into the feasible set (the projection's solver did
    /// not solve); the message says why. Nothing infeasible was executed.
    ProjectionFailed { message: String },
    /// The process was asked to stop (Ctrl-C) before the goal was reached: the result
    /// is the best so far of the calls that ran.
    Interrupted,
}

impl From<crate::projector::ProjectionError> for GoalOutcome {
    fn from(e: crate::projector::ProjectionError) -> Self {
        GoalOutcome::ProjectionFailed {
            message: e.to_string(),
        }
    }
}

/// The result of one goal's run: the best action found and what it cost.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct GoalResult {
    pub goal: Vec<f64>,
    pub outcome: GoalOutcome,
    /// Plant calls spent on this goal (every call, failed ones included).
    pub plant_calls: usize,
    /// Distance to the goal of the best outcome reached.
    pub error: f64,
    /// The action that gave the best outcome (physical units).
    pub action: Vec<f64>,
    /// The best outcome reached (physical units).
    pub reached_outcome: Vec<f64>,
    /// The method's own counters (the seed loop's perturbations and jolts, gdmi's secant
    /// steps and restarts, ...), each under its own name.
    pub extras: Extras,
}

/// A method's own counters for one goal, by name, in the order the method lists them.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Extras(pub Vec<(&'static str, usize)>);

impl Extras {
    /// The counter called `name` (0 when the method has none of that name).
    pub fn get(&self, name: &str) -> usize {
        self.0
            .iter()
            .find(|(n, _)| *n == name)
            .map_or(0, |(_, v)| *v)
    }
}

impl Serialize for Extras {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

impl GoalResult {
    pub fn reached(&self) -> bool {
        self.outcome == GoalOutcome::Reached
    }
}

/// What a method's training phase works with: the problem, one plant, the learner to
/// train (per-goal runs start from a copy of it), a generator, an observer of the phase's
/// plant calls, and the most plant calls it may make.
pub struct TrainContext<'a> {
    pub problem: &'a Problem,
    /// The plant and the phase's observer: reached through [`TrainContext::counted`]
    /// (every call counted) or, inside core, through goal runs of the executor.
    pub(crate) plant: &'a mut dyn Plant,
    pub(crate) observer: &'a mut dyn Observer,
    pub net: &'a mut dyn InverseModel,
    pub projector: &'a mut Projector,
    pub rng: &'a mut Rng,
    /// The most plant calls training may use.
    pub budget: usize,
}

impl<'a> TrainContext<'a> {
    pub fn new(
        problem: &'a Problem,
        plant: &'a mut dyn Plant,
        net: &'a mut dyn InverseModel,
        projector: &'a mut Projector,
        rng: &'a mut Rng,
        observer: &'a mut dyn Observer,
        budget: usize,
    ) -> Self {
        TrainContext {
            problem,
            plant,
            observer,
            net,
            projector,
            rng,
            budget,
        }
    }

    /// The plant behind a fresh counter, and the learner, projector and generator
    /// beside it.
    pub fn split(
        &mut self,
    ) -> (
        CountedPlant<'_>,
        &mut dyn InverseModel,
        &mut Projector,
        &mut Rng,
    ) {
        (
            CountedPlant::new(&mut *self.plant, &mut *self.observer),
            &mut *self.net,
            &mut *self.projector,
            &mut *self.rng,
        )
    }
}

/// What a training phase cost, counted apart from any goal's calls.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct TrainingReport {
    /// Plant calls made (every call, failed ones included).
    pub plant_calls: usize,
    /// Calls whose outcome was unusable (skipped as training samples).
    pub plant_failures: usize,
    /// Random actions the projector could not make feasible: skipped, never executed, so
    /// neither calls nor plant failures.
    pub projection_failures: usize,
}

/// A way of finding an action for a goal.
pub trait Method: Send + Sync {
    /// The name users select it by (`gdmi-paper`, `direct`, ...).
    fn name(&self) -> &str;

    /// Learns about the plant before any goal (the baselines' sampling phase), leaving
    /// the trained learner in `ctx.net` and anything else it learned in `self`. Returns
    /// `None` for methods without such a phase (`gdmi-paper`, `dls`): their goals each
    /// start from a fresh learner.
    fn train(&mut self, _ctx: &mut TrainContext<'_>) -> Option<TrainingReport> {
        None
    }

    /// The method's state for one goal's run; [`crate::run::drive`] steps it.
    fn start<'m>(&'m self, run: &mut Run<'_>) -> Box<dyn Solver + 'm>;
}
