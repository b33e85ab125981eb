//! One plant per worker, run on a cause vector through the counted plant call. Every
//! cause vector is projected onto the problem's feasible set (the cause ranges and any
//! constraint rows, such as a fault budget) before it reaches the plant.

use crate::learner::InverseModel;
use crate::mlp::Mlp;
use crate::plant::{Plant, PlantError};
use crate::problem::Problem;
use crate::projector::Projector;
use crate::rng::Rng;
use crate::run::CountedPlant;
use crate::trace::{CallKind, NoObserver, Observer};

/// What a diagnosis works with: the problem, a plant, a projector (and, unused by the
/// fit, a learner and a generator).
pub struct SolveContext<'a> {
    pub problem: &'a Problem,
    pub plant: &'a mut dyn Plant,
    pub net: &'a mut dyn InverseModel,
    pub projector: &'a mut Projector,
    pub rng: &'a mut Rng,
    pub observer: &'a mut dyn Observer,
    pub max_calls: usize,
}

impl SolveContext<'_> {
    /// One counted plant call (added to `calls`), reported to the observer.
    pub fn call(
        &mut self,
        calls: &mut usize,
        kind: CallKind,
        goal: &[f64],
        action: &[f64],
        outcome: &mut [f64],
    ) -> Result<f64, PlantError> {
        let problem = self.problem;
        let mut counted = CountedPlant::new(&mut *self.plant, &mut *self.observer);
        let r = counted.execute(kind, goal, action, outcome, |o| problem.error(goal, o));
        *calls += counted.calls();
        r
    }
}

/// A plant with what [`SolveContext::call`] needs beside it, so that every simulation of
/// a diagnosis is one counted plant call like any method's.
pub struct Simulator<'p> {
    problem: &'p Problem,
    plant: Box<dyn Plant>,
    net: Box<dyn InverseModel>,
    projector: Projector,
    rng: Rng,
    observer: NoObserver,
}

impl<'p> Simulator<'p> {
    pub fn new(problem: &'p Problem) -> Result<Self, PlantError> {
        let mut rng = crate::rng::stream(0, 0);
        Ok(Simulator {
            problem,
            plant: problem.plant.build()?,
            net: Box::new(Mlp::new(&problem.learner, &mut rng)),
            projector: problem.projector.clone(),
            rng,
            observer: NoObserver,
        })
    }

    /// A context over this simulator's plant, for at most `max_calls` calls.
    pub fn context(&mut self, max_calls: usize) -> SolveContext<'_> {
        SolveContext {
            problem: self.problem,
            plant: self.plant.as_mut(),
            net: self.net.as_mut(),
            projector: &mut self.projector,
            rng: &mut self.rng,
            observer: &mut self.observer,
            max_calls,
        }
    }

    /// The symptoms of the machine with cause values `causes` (physical units, projected
    /// onto the feasible set first): one counted call (added to `calls`) from the plant's
    /// initial condition.
    pub fn run(&mut self, causes: &[f64], calls: &mut usize) -> Result<Vec<f64>, PlantError> {
        simulate(&mut self.context(1), &mut causes.to_vec(), None, calls)
    }

    /// This worker's projector onto the feasible set.
    pub fn projector(&mut self) -> &mut Projector {
        &mut self.projector
    }
}

/// One counted plant call on `causes` from the plant's initial condition; `observed`
/// (when given) is the goal the call's error is measured against. `causes` is first
/// replaced by its projection onto the feasible set, so that every machine simulated is
/// feasible; a projection that fails is a failed call (no plant call is made).
pub fn simulate(
    ctx: &mut SolveContext<'_>,
    causes: &mut [f64],
    observed: Option<&[f64]>,
    calls: &mut usize,
) -> Result<Vec<f64>, PlantError> {
    ctx.projector
        .project(causes)
        .map_err(|e| PlantError::Failed(e.to_string()))?;
    let mut out = vec![0.0; ctx.problem.goal_dim()];
    let goal = observed.map_or_else(|| vec![0.0; out.len()], <[f64]>::to_vec);
    ctx.plant.reset();
    ctx.call(calls, CallKind::Probe, &goal, causes, &mut out)?;
    Ok(out)
}
