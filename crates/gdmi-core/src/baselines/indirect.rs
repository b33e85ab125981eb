//! `indirect`: indirect inverse modeling with a distal teacher (the seed's section 3.2,
//! after Jordan & Rumelhart). A forward model `f(A) ≈ G` is learned from random samples;
//! the inverse net is then trained through the frozen forward model, by sending the
//! goal-space error `G − f(net(G))` back through `f` to the net's action outputs.
//!
//! Per goal (the online phase): execute `A = net(G)`; the real error `G − G′` drives the
//! same teacher, with the forward model's output shifted to agree with the plant at A
//! (`f(a) + G′ − f(A)`), for a few model-only steps before the next plant call. The
//! forward model also takes one SGD step on each real pair (A, G′). Every call counts.

use super::{code_tolerance, fit, join, sample_plant, state_width};
use crate::learner::InverseModel;
use crate::method::{Method, TrainContext, TrainingReport};
use crate::methods::{at_most, positive, SettingsError, Validate, MAX_EPOCHS, MAX_STEPS};
use crate::mlp::{Mlp, MlpConfig};
use crate::problem::Problem;
use crate::run::{Ended, Run, Solver};
use crate::trace::CallKind;
use rand::seq::SliceRandom;
use serde::{Deserialize, Serialize};

/// The two training phases and the online phase.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct IndirectSettings {
    /// SGD passes over the samples for the forward model.
    pub forward_epochs: usize,
    pub forward_learning_rate: f64,
    /// Distal-teacher passes over the sampled outcomes (as goals) for the inverse net.
    pub inverse_epochs: usize,
    pub inverse_learning_rate: f64,
    /// Per goal: the teacher's step size and its model-only steps per plant call.
    pub online_learning_rate: f64,
    pub inner_steps: usize,
    /// Per goal: SGD steps of the forward model on each real (A, G′) pair.
    pub online_forward_steps: usize,
}

impl Default for IndirectSettings {
    fn default() -> Self {
        IndirectSettings {
            forward_epochs: 60,
            forward_learning_rate: 0.02,
            inverse_epochs: 30,
            inverse_learning_rate: 0.02,
            online_learning_rate: 0.02,
            inner_steps: 100,
            online_forward_steps: 1,
        }
    }
}

impl Validate for IndirectSettings {
    fn validate(&self) -> Result<(), SettingsError> {
        at_most("forward_epochs", self.forward_epochs, MAX_EPOCHS)?;
        at_most("inverse_epochs", self.inverse_epochs, MAX_EPOCHS)?;
        at_most("inner_steps", self.inner_steps, MAX_STEPS)?;
        at_most("online_forward_steps", self.online_forward_steps, MAX_STEPS)?;
        positive("forward_learning_rate", self.forward_learning_rate)?;
        positive("inverse_learning_rate", self.inverse_learning_rate)?;
        positive("online_learning_rate", self.online_learning_rate)
    }
}

/// The `indirect` method; after [`Method::train`] it holds the learned forward model.
/// Untrained, each goal starts from a fresh forward model that learns only from the
/// goal's own calls, which seldom suffices: `gdmi solve`, `evaluate` and `compare`
/// always run its training phase first (`--training-calls`).
#[derive(Clone, Default)]
pub struct Indirect {
    pub settings: IndirectSettings,
    forward: Option<Mlp>,
}

impl Indirect {
    /// The method with `settings`, untrained.
    pub fn new(settings: IndirectSettings) -> Self {
        Indirect {
            settings,
            forward: None,
        }
    }
}

/// The forward model's shape: `[action code ‖ S] → goal code`, with the learner's
/// hidden layers and activations.
fn forward_config(problem: &Problem, state_dim: usize) -> MlpConfig {
    MlpConfig {
        inputs: problem.actions.width() + state_dim,
        outputs: problem.goal_codec.width(),
        ..problem.learner.clone()
    }
}

/// The distal teacher: buffers for one step through a forward model.
struct Teacher {
    action: Vec<f64>,
    forward_input: Vec<f64>,
    predicted: Vec<f64>,
    error: Vec<f64>,
    gradient: Vec<f64>,
}

impl Teacher {
    fn new(forward: &Mlp, action_width: usize) -> Self {
        use crate::learner::InverseModel as _;
        Teacher {
            action: vec![0.0; action_width],
            forward_input: vec![0.0; forward.input_dim()],
            predicted: vec![0.0; forward.output_dim()],
            error: vec![0.0; forward.output_dim()],
            gradient: vec![0.0; forward.input_dim()],
        }
    }

    /// One step of the inverse net at `input` toward goal code `goal`, through
    /// `forward(a ‖ state) + bias`. The net's output is clamped into the code box before
    /// the model sees it, and the target pulls it back inside. Returns the model's
    /// goal-space error (network units) before the step.
    #[allow(clippy::too_many_arguments)]
    fn step(
        &mut self,
        codec: &crate::Codec,
        inverse: &mut dyn InverseModel,
        forward: &mut Mlp,
        input: &[f64],
        state: &[f64],
        goal: &[f64],
        bias: &[f64],
        learning_rate: f64,
    ) -> f64 {
        inverse.predict(input, &mut self.action);
        codec.canonical(&mut self.action);
        join(&mut self.forward_input, &self.action, state);
        forward.predict(&self.forward_input, &mut self.predicted);
        for ((e, (g, y)), b) in self
            .error
            .iter_mut()
            .zip(goal.iter().zip(&self.predicted))
            .zip(bias)
        {
            *e = g - y - b;
        }
        forward.input_gradient(&self.forward_input, &self.error, &mut self.gradient);
        for (a, g) in self.action.iter_mut().zip(&self.gradient) {
            *a += g;
        }
        inverse.train_last(&self.action, learning_rate);
        self.error.iter().map(|e| e * e).sum::<f64>().sqrt()
    }
}

impl Method for Indirect {
    fn name(&self) -> &str {
        "indirect"
    }

    fn train(&mut self, ctx: &mut TrainContext<'_>) -> Option<TrainingReport> {
        let s = &self.settings;
        let problem = ctx.problem;
        let (samples, report) = sample_plant(ctx);
        let state_dim = state_width(problem, ctx.plant.state_dim());
        let mut forward = Mlp::new(&forward_config(problem, state_dim), ctx.rng);
        let forward_inputs: Vec<Vec<f64>> = samples
            .actions
            .iter()
            .zip(&samples.states)
            .map(|(a, st)| {
                let mut x = vec![0.0; a.len() + st.len()];
                join(&mut x, a, st);
                x
            })
            .collect();
        fit(
            &mut forward,
            &forward_inputs,
            &samples.outcomes,
            s.forward_epochs,
            s.forward_learning_rate,
            ctx.rng,
        );
        // The inverse net, through the frozen forward model, on the sampled outcomes.
        let mut teacher = Teacher::new(&forward, problem.actions.width());
        let no_bias = vec![0.0; problem.goal_codec.width()];
        let mut input = vec![0.0; ctx.net.input_dim()];
        let mut order: Vec<usize> = (0..samples.outcomes.len()).collect();
        for _ in 0..s.inverse_epochs {
            order.shuffle(ctx.rng);
            for &i in &order {
                join(&mut input, &samples.outcomes[i], &samples.states[i]);
                teacher.step(
                    &problem.actions,
                    ctx.net,
                    &mut forward,
                    &input,
                    &samples.states[i],
                    &samples.outcomes[i],
                    &no_bias,
                    s.inverse_learning_rate,
                );
            }
        }
        self.forward = Some(forward);
        Some(report)
    }

    fn start<'m>(&'m self, run: &mut Run<'_>) -> Box<dyn Solver + 'm> {
        let problem = run.problem;
        let state_dim = if problem.state_input {
            run.state_dim()
        } else {
            0
        };
        let forward = match &self.forward {
            Some(f) => f.clone(),
            None => Mlp::new(&forward_config(problem, state_dim), run.rng),
        };
        let teacher = Teacher::new(&forward, problem.actions.width());
        let wg = problem.goal_codec.width();
        Box::new(IndirectRun {
            settings: &self.settings,
            goal_code: problem.aim_code(run.goal()),
            enough: 0.5 * code_tolerance(problem, run.goal()),
            state: vec![0.0; state_dim],
            input: vec![0.0; run.net.input_dim()],
            code: vec![0.0; problem.actions.width()],
            action: vec![0.0; problem.action_dim()],
            executed: vec![0.0; forward.config().inputs],
            predicted: vec![0.0; wg],
            reached_code: vec![0.0; wg],
            bias: vec![0.0; wg],
            forward,
            teacher,
        })
    }
}

/// One goal's online phase: its own copy of the forward model and the teacher's buffers.
struct IndirectRun<'s> {
    settings: &'s IndirectSettings,
    forward: Mlp,
    teacher: Teacher,
    goal_code: Vec<f64>,
    /// The model's error (network units) that counts as the goal reached.
    enough: f64,
    state: Vec<f64>,
    input: Vec<f64>,
    code: Vec<f64>,
    action: Vec<f64>,
    executed: Vec<f64>,
    predicted: Vec<f64>,
    reached_code: Vec<f64>,
    bias: Vec<f64>,
}

impl Solver for IndirectRun<'_> {
    /// Execute `A = net(G)`, learn from its outcome, then model-only teacher steps.
    fn step(&mut self, run: &mut Run<'_>) -> Result<(), Ended> {
        let s = self.settings;
        let problem = run.problem;
        run.state(&mut self.state);
        join(&mut self.input, &self.goal_code, &self.state);
        run.net.predict(&self.input, &mut self.code);
        problem.actions.canonical(&mut self.code);
        problem.actions.decode(&self.code, &mut self.action);
        run.project(&mut self.action)?;
        problem.actions.encode(&self.action, &mut self.code);
        join(&mut self.executed, &self.code, &self.state);
        run.execute(CallKind::Proposed, &self.action)?;
        if run.is_over() {
            return Err(Ended);
        }
        problem
            .goal_codec
            .encode(run.outcome(), &mut self.reached_code);
        for _ in 0..s.online_forward_steps {
            self.forward
                .train(&self.executed, &self.reached_code, s.forward_learning_rate);
        }
        // The model, shifted to agree with the plant at the executed action.
        self.forward.predict(&self.executed, &mut self.predicted);
        for ((b, g), y) in self
            .bias
            .iter_mut()
            .zip(&self.reached_code)
            .zip(&self.predicted)
        {
            *b = g - y;
        }
        let mut last = f64::INFINITY;
        for _ in 0..s.inner_steps {
            let error = self.teacher.step(
                &problem.actions,
                run.net,
                &mut self.forward,
                &self.input,
                &self.state,
                &self.goal_code,
                &self.bias,
                s.online_learning_rate,
            );
            // Done when the model says the goal is reached, or when the model's error
            // has stopped falling (pinned at a bound of the action box).
            if error < self.enough || error > (1.0 - 1e-6) * last {
                break;
            }
            last = error;
        }
        Ok(())
    }
}
