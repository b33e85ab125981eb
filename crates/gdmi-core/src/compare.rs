//! Running one method on a list of goals the way `gdmi compare` does: its training phase
//! once (its plant calls counted apart), then every goal in parallel from a copy of the
//! trained learner — or, for methods without training, from a fresh learner exactly as
//! [`crate::evaluate`] does. Results never depend on the number of threads.

use crate::evaluate::fresh_net;
use crate::method::{GoalOutcome, GoalResult, Method, SolveContext, TrainContext, TrainingReport};
use crate::plant::PlantError;
use crate::problem::Problem;
use crate::rng::stream;
use crate::trace::NoObserver;
use rayon::prelude::*;

/// The stream of a run's seed that training draws from (the same for every method, so
/// `direct` and `indirect` learn from the same samples).
pub const TRAINING_STREAM: u64 = u64::MAX - 1;

/// One method's results on a goal list.
pub struct MethodRun {
    /// `None` when the method has no training phase.
    pub training: Option<TrainingReport>,
    /// One result per goal, in the order of the goals.
    pub results: Vec<GoalResult>,
}

impl MethodRun {
    /// Plant calls spent on training (0 without a training phase).
    pub fn training_calls(&self) -> usize {
        self.training.map_or(0, |t| t.plant_calls)
    }
}

/// Trains `method` with at most `training_calls` plant calls, then solves every goal in
/// parallel on the current rayon pool with at most `max_calls` calls each. `done` is
/// called once per finished goal. Fails only when the plant cannot be built for training.
pub fn train_and_solve(
    problem: &Problem,
    method: &mut dyn Method,
    goals: &[Vec<f64>],
    seed: u64,
    training_calls: usize,
    max_calls: usize,
    done: &(dyn Fn() + Sync),
) -> Result<MethodRun, PlantError> {
    let mut plant = problem.plant.build()?;
    let mut projector = problem.projector.clone();
    let mut rng = stream(seed, TRAINING_STREAM);
    let mut net = fresh_net(problem, &mut rng);
    let training = method.train(&mut TrainContext {
        problem,
        plant: plant.as_mut(),
        net: net.as_mut(),
        projector: &mut projector,
        rng: &mut rng,
        observer: &mut NoObserver,
        budget: training_calls,
    });
    // Learners are `Send` but not `Sync`: goals copy the trained weights, not the net.
    let trained = training.is_some().then(|| net.params());
    let method: &dyn Method = method;
    let results = goals
        .par_iter()
        .enumerate()
        .map_init(
            || (problem.plant.build(), problem.projector.clone()),
            |(plant, projector), (i, goal)| {
                let result = match plant {
                    Ok(plant) => {
                        plant.reset();
                        let mut rng = stream(seed, i as u64);
                        let mut net = fresh_net(problem, &mut rng);
                        if let Some(params) = &trained {
                            net.set_params(params);
                        }
                        method.solve(
                            &mut SolveContext {
                                problem,
                                plant: plant.as_mut(),
                                net: net.as_mut(),
                                projector,
                                rng: &mut rng,
                                observer: &mut NoObserver,
                                max_calls,
                            },
                            goal,
                        )
                    }
                    Err(e) => GoalResult {
                        goal: goal.clone(),
                        outcome: GoalOutcome::PlantFailed {
                            message: format!("could not build the plant: {e}"),
                        },
                        plant_calls: 0,
                        error: f64::NAN,
                        action: vec![],
                        reached_outcome: vec![],
                        perturbations: 0,
                        jolts: 0,
                    },
                };
                done();
                result
            },
        )
        .collect();
    Ok(MethodRun { training, results })
}
