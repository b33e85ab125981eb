//! Running one method on a list of goals the way `gdmi compare` does: its training phase
//! once (its plant calls counted apart), then every goal in parallel from a copy of the
//! trained learner — or, for methods without training, from a fresh learner exactly as
//! [`crate::evaluate`] does. Results never depend on the number of threads.

use crate::evaluate::fresh_net;
use crate::method::{GoalResult, Method, TrainContext, TrainingReport};
use crate::plant::PlantError;
use crate::problem::Problem;
use crate::rng::stream;
use crate::trace::NoObserver;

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

/// Runs `method`'s training phase with at most `training_calls` plant calls, from the
/// training stream of `seed`. Returns its report and the trained learner's parameters
/// (both `None` for methods without a training phase, whose goals start fresh).
/// Fails only when the plant cannot be built for training.
pub fn train_method(
    problem: &Problem,
    method: &mut dyn Method,
    seed: u64,
    training_calls: usize,
) -> Result<(Option<TrainingReport>, Option<Vec<f64>>), PlantError> {
    let mut plant = problem.plant.build()?;
    let mut projector = problem.projector.clone();
    let mut rng = stream(seed, TRAINING_STREAM);
    let mut net = fresh_net(problem, &mut rng);
    let training = method.train(&mut TrainContext::new(
        problem,
        plant.as_mut(),
        net.as_mut(),
        &mut projector,
        &mut rng,
        &mut NoObserver,
        training_calls,
    ));
    // Learners are `Send` but not `Sync`: goals copy the trained weights, not the net.
    let trained = training.is_some().then(|| net.params());
    Ok((training, trained))
}

/// Trains `method` with at most `training_calls` plant calls, then solves every goal in
/// parallel on the current rayon pool with at most `max_calls` calls each, each from a
/// copy of the trained learner (or a fresh one, exactly as [`crate::evaluate`] does).
/// `done` is called once per finished goal.
pub fn train_and_solve(
    problem: &Problem,
    method: &mut dyn Method,
    goals: &[Vec<f64>],
    seed: u64,
    training_calls: usize,
    max_calls: usize,
    done: &(dyn Fn() + Sync),
) -> Result<MethodRun, PlantError> {
    let (training, trained) = train_method(problem, method, seed, training_calls)?;
    let results = crate::evaluate(
        problem,
        method,
        goals,
        seed,
        max_calls,
        trained.as_deref(),
        done,
    );
    Ok(MethodRun { training, results })
}
