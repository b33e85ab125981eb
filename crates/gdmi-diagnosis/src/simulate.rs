//! One plant per worker, run on a cause vector through gdmi-core's counted plant
//! ([`CountedPlant`]). Every cause vector is projected onto the problem's feasible set
//! (the cause ranges and any constraint rows, such as a fault budget) before it reaches
//! the plant.

use gdmi_core::problem::Problem;
use gdmi_core::projector::Projector;
use gdmi_core::run::CountedPlant;
use gdmi_core::trace::{CallKind, NoObserver};
use gdmi_plant::{Plant, PlantError};

/// A plant and this worker's projector onto the feasible set: every simulation of a
/// diagnosis is one counted plant call, as every method's is.
pub struct Simulator<'p> {
    problem: &'p Problem,
    plant: Box<dyn Plant>,
    projector: Projector,
}

impl<'p> Simulator<'p> {
    pub fn new(problem: &'p Problem) -> Result<Self, PlantError> {
        Ok(Simulator {
            problem,
            plant: problem.plant.build()?,
            projector: problem.projector.clone(),
        })
    }

    /// The symptoms of the machine with cause values `causes` (physical units, projected
    /// onto the feasible set first): one counted call (added to `calls`) from the plant's
    /// initial condition.
    pub fn run(&mut self, causes: &[f64], calls: &mut usize) -> Result<Vec<f64>, PlantError> {
        self.simulate(&mut causes.to_vec(), None, calls)
    }

    /// One counted plant call on `causes` from the plant's initial condition; `observed`
    /// (when given) is the goal the call's error is measured against. `causes` is first
    /// replaced by its projection onto the feasible set, so that every machine simulated
    /// is feasible; a projection that fails is a failed call (no plant call is made).
    pub fn simulate(
        &mut self,
        causes: &mut [f64],
        observed: Option<&[f64]>,
        calls: &mut usize,
    ) -> Result<Vec<f64>, PlantError> {
        self.projector
            .project(causes)
            .map_err(|e| PlantError::Failed(e.to_string()))?;
        let mut out = vec![0.0; self.problem.goal_dim()];
        let goal = observed.map_or_else(|| vec![0.0; out.len()], <[f64]>::to_vec);
        let problem = self.problem;
        self.plant.reset();
        let mut observer = NoObserver;
        let mut counted = CountedPlant::new(self.plant.as_mut(), &mut observer);
        let executed = counted.execute(CallKind::Probe, &goal, causes, &mut out, |o| {
            problem.error(&goal, o)
        });
        *calls += counted.calls();
        executed?;
        Ok(out)
    }

    /// Whether the machine with cause values `causes` is feasible as it is.
    pub fn feasible(&self, causes: &[f64]) -> bool {
        self.projector.contains(causes, 0.0)
    }

    /// This worker's projector onto the feasible set.
    pub fn projector(&mut self) -> &mut Projector {
        &mut self.projector
    }
}
