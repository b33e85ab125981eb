//! Amortized GDMI: one learner trained on a stream of goals (the seed's on-line learning,
//! across goals), so that later goals start from a learner that already knows the plant.

use crate::gdmi::{Gdmi, GdmiRun, Memory};
use crate::learner::InverseModel;
use crate::methods::{
    at_least_one, at_most, non_negative, positive, SettingsError, Validate, MAX_STEPS,
    MAX_TRAINING_CALLS,
};
use crate::plant::Plant;
use crate::problem::Problem;
use crate::projector::Projector;
use crate::rng::Rng;
use crate::run::{drive, CountedPlant, Run, Setup, Solver};
use crate::sampler::GoalSampler;
use crate::stats::quantile;
use crate::trace::{CallRecord, Observer};
use serde::Serialize;

/// How a training run went: its cost and its learning curve.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct TrainingRun {
    /// Plant calls made, every one (goal sampling, probes and steps alike).
    pub plant_calls: usize,
    /// Training goals attempted.
    pub goals: usize,
    /// Training goals reached within the per-goal cap.
    pub reached: usize,
    /// Plant calls that failed (their pairs are not learned from).
    pub plant_failures: usize,
    /// Random actions the projector could not make feasible (never executed).
    pub projection_failures: usize,
    /// The learning curve: (training calls so far, median one-call error over the last
    /// `window` goals). A one-call error is the distance to its goal of the learner's
    /// first proposal for it — measured on the training goals themselves, at no extra cost.
    pub curve: Vec<(usize, f64)>,
}

/// Settings of an amortized training run.
#[derive(Debug, Clone, PartialEq, Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainingSettings {
    /// Total plant-call budget.
    pub calls: usize,
    /// Plant calls allowed per training goal.
    pub calls_per_goal: usize,
    /// Training steps on replayed pairs after every call.
    pub replay_steps: usize,
    /// Goals per point of the learning curve.
    pub window: usize,
    /// The learner's step size while training.
    pub learning_rate: f64,
    /// Restarts of a training goal begin at the learner's proposal plus noise of this
    /// size, so that the pairs learned from stay on the learner's branch of the inverse.
    pub restart_noise: f64,
    /// Calls without substantial progress before a training goal restarts.
    pub patience: usize,
    /// Start every training goal from the home posture plus noise of this size (network
    /// units), as `gdmi`'s `home` does, instead of the learner's proposal: on a
    /// redundant plant the pairs then come from postures near home, one branch of the
    /// inverse, which the learner can fit. Solving still starts from the proposal.
    /// `None` leaves the training goals to the method's own `home`.
    pub home: Option<f64>,
}

impl Default for TrainingSettings {
    fn default() -> Self {
        TrainingSettings {
            calls: 10_000,
            calls_per_goal: 40,
            replay_steps: 64,
            window: 50,
            learning_rate: 0.01,
            restart_noise: 0.2,
            patience: 30,
            home: None,
        }
    }
}

impl Validate for TrainingSettings {
    fn validate(&self) -> Result<(), SettingsError> {
        at_least_one("train.calls_per_goal", self.calls_per_goal)?;
        at_most("train.calls", self.calls, MAX_TRAINING_CALLS)?;
        at_most(
            "train.calls_per_goal",
            self.calls_per_goal,
            MAX_TRAINING_CALLS,
        )?;
        at_most("train.replay_steps", self.replay_steps, MAX_STEPS)?;
        at_least_one("train.window", self.window)?;
        positive("train.learning_rate", self.learning_rate)?;
        if let Some(noise) = self.home {
            non_negative("train.home", noise)?;
        }
        non_negative("train.restart_noise", self.restart_noise)
    }
}

/// Counts the calls of a training goal and notes the first call's error, passing each
/// call on to the training's observer.
struct FirstCall<'o> {
    first_error: Option<f64>,
    calls: usize,
    observer: &'o mut dyn Observer,
}

impl Observer for FirstCall<'_> {
    fn on_call(&mut self, r: &CallRecord<'_>) {
        if self.calls == 0 {
            self.first_error = Some(r.error);
        }
        self.calls += 1;
        self.observer.on_call(r);
    }
}

/// Trains `net` on goals drawn from `sampler` until `settings.calls` plant calls are spent.
#[allow(clippy::too_many_arguments)]
pub fn train(
    gdmi: &Gdmi,
    problem: &Problem,
    sampler: &GoalSampler,
    plant: &mut dyn Plant,
    projector: &mut Projector,
    net: &mut dyn InverseModel,
    rng: &mut Rng,
    settings: &TrainingSettings,
    observer: &mut dyn Observer,
    progress: &mut dyn FnMut(usize),
) -> TrainingRun {
    let mut run = TrainingRun::default();
    let mut memory = Memory::with_capacity(settings.calls.max(1));
    let mut trainer = gdmi.clone();
    trainer.settings.replay_steps = settings.replay_steps;
    trainer.settings.learning_rate = settings.learning_rate;
    trainer.settings.restart_noise = Some(settings.restart_noise);
    trainer.settings.patience = settings.patience;
    // Training tries learner steps from its first goal on, fresh learner or not.
    trainer.settings.learned_steps.get_or_insert(true);
    if settings.home.is_some() {
        trainer.settings.home = settings.home;
    }
    let mut window: Vec<f64> = Vec::with_capacity(settings.window);
    // Rounds that made no plant call: bounded, so that training always ends.
    let mut idle = 0usize;
    let mut outcome = vec![0.0; problem.goal_dim()];
    while run.plant_calls < settings.calls {
        if crate::status::interrupted() {
            break; // Ctrl-C or SIGTERM: the caller writes nothing
        }
        // A goal: drawn in goal space, or (for the `actions` sampler) the outcome of a
        // random action — a plant call, counted, and a pair to learn from.
        let goal = match sampler {
            GoalSampler::Actions => {
                let Ok(action) = crate::sampler::feasible_action(problem, projector, rng) else {
                    // Not executed: nothing infeasible reaches the plant.
                    run.projection_failures += 1;
                    idle += 1;
                    if idle >= settings.calls.max(1) {
                        break; // projections keep failing: nothing can be learned
                    }
                    continue;
                };
                plant.reset();
                let mut counted = CountedPlant::new(&mut *plant, &mut *observer);
                let executed = counted.execute(
                    crate::trace::CallKind::Probe,
                    &[],
                    &action,
                    &mut outcome,
                    |_| f64::NAN,
                );
                run.plant_calls += counted.calls();
                match executed {
                    Err(crate::PlantError::Interrupted) => break,
                    Err(_) => {
                        run.plant_failures += 1;
                        continue;
                    }
                    Ok(_) => {}
                }
                // The sample is itself a true inverse pair: learn from it.
                let mut goal_code = vec![0.0; problem.goal_codec.width()];
                problem.goal_codec.encode(&outcome, &mut goal_code);
                let mut action_code = vec![0.0; problem.actions.width()];
                problem.actions.encode(&action, &mut action_code);
                let input = problem.learner_input(&goal_code, &*plant);
                memory.push(&input, &action_code, rng);
                net.train(&input, &action_code, trainer.settings.learning_rate);
                // The goal to practise on: this outcome, with one-sided components at
                // their declared bounds.
                problem.goal_at(&outcome).0
            }
            other => match other.sample(problem, 1, rng) {
                Ok(mut g) => g.remove(0),
                Err(_) => break,
            },
        };
        if run.plant_calls >= settings.calls {
            break;
        }
        let mut watch = FirstCall {
            first_error: None,
            calls: 0,
            observer: &mut *observer,
        };
        let cap = settings
            .calls_per_goal
            .min(settings.calls - run.plant_calls);
        let result = {
            let setup = Setup {
                problem,
                plant: &mut *plant,
                net: &mut *net,
                projector: &mut *projector,
                rng: &mut *rng,
                observer: &mut watch,
                max_calls: cap,
            };
            let mut goal_run = Run::new(setup, &goal);
            let mut solver = GdmiRun::new(&trainer.settings, &mut goal_run, &mut memory);
            drive(goal_run, &mut solver)
        };
        run.plant_calls += result.plant_calls;
        if result.plant_calls == 0 {
            idle += 1;
            if idle >= settings.calls.max(1) {
                break; // goals end before any call (failed projections)
            }
        }
        run.goals += 1;
        run.reached += usize::from(result.reached());
        if matches!(result.outcome, crate::GoalOutcome::PlantFailed { .. }) {
            run.plant_failures += 1;
        }
        if let Some(e) = watch.first_error.filter(|e| e.is_finite()) {
            window.push(e);
        }
        if window.len() >= settings.window {
            window.sort_by(f64::total_cmp);
            run.curve.push((run.plant_calls, quantile(&window, 0.5)));
            window.clear();
        }
        progress(run.plant_calls.min(settings.calls));
    }
    run
}

/// `gdmi-amortized`: the `gdmi` method behind a training phase — amortized training on
/// goals drawn from `sampler` — so that `gdmi compare` measures it like the baselines.
#[derive(Debug, Clone)]
pub struct GdmiAmortized {
    pub gdmi: Gdmi,
    pub sampler: GoalSampler,
    pub settings: TrainingSettings,
}

impl crate::Method for GdmiAmortized {
    fn name(&self) -> &str {
        "gdmi-amortized"
    }

    fn train(&mut self, ctx: &mut crate::TrainContext<'_>) -> Option<crate::TrainingReport> {
        let settings = TrainingSettings {
            calls: ctx.budget,
            ..self.settings.clone()
        };
        let run = train(
            &self.gdmi,
            ctx.problem,
            &self.sampler,
            ctx.plant,
            ctx.projector,
            ctx.net,
            ctx.rng,
            &settings,
            &mut *ctx.observer,
            &mut |_| {},
        );
        Some(crate::TrainingReport {
            plant_calls: run.plant_calls,
            plant_failures: run.plant_failures,
            projection_failures: run.projection_failures,
        })
    }

    fn start<'m>(&'m self, run: &mut Run<'_>) -> Box<dyn Solver + 'm> {
        self.gdmi.start(run)
    }
}

/// A whole training run as `gdmi train` makes it: a plant, a projector and a fresh
/// learner, all from the training stream of `seed` (the stream `gdmi compare` trains
/// `gdmi-amortized` from). Returns the run and the trained learner's parameters.
pub fn train_from_seed(
    gdmi: &Gdmi,
    problem: &Problem,
    sampler: &GoalSampler,
    seed: u64,
    settings: &TrainingSettings,
    progress: &mut dyn FnMut(usize),
) -> Result<(TrainingRun, Vec<f64>), crate::PlantError> {
    let mut plant = problem.plant.build()?;
    let mut projector = problem.projector.clone();
    let mut rng = crate::rng::stream(seed, crate::compare::TRAINING_STREAM);
    let mut net = crate::evaluate::fresh_net(problem, &mut rng);
    let run = train(
        gdmi,
        problem,
        sampler,
        plant.as_mut(),
        &mut projector,
        net.as_mut(),
        &mut rng,
        settings,
        &mut crate::trace::NoObserver,
        progress,
    );
    Ok((run, net.params()))
}
