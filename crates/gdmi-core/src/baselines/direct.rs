//! `direct`: direct inverse modeling (the seed's section 3.1). Execute random actions,
//! then train the net on the reversed pairs, outcome → action; a goal then costs the one
//! plant call that checks the net's answer.
//!
//! Its known failure: where many actions reach one outcome (a redundant arm), the net
//! learns their average, and the average of several solutions is usually none of them.
//! Untrained, it executes what a fresh net says; `gdmi solve`, `evaluate` and
//! `compare` always run its training phase first (`--training-calls`).

use super::{fit, join, sample_plant, state_width};
use crate::method::{Method, TrainContext, TrainingReport};
use crate::methods::{at_least_one, at_most, positive, SettingsError, Validate, MAX_EPOCHS};
use crate::run::{Ended, Run, Solver};
use crate::trace::CallKind;
use serde::{Deserialize, Serialize};

/// How the reversed pairs are learned.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DirectSettings {
    /// Passes of SGD over the samples.
    pub epochs: usize,
    pub learning_rate: f64,
}

impl Default for DirectSettings {
    fn default() -> Self {
        DirectSettings {
            epochs: 60,
            learning_rate: 0.02,
        }
    }
}

impl Validate for DirectSettings {
    fn validate(&self) -> Result<(), SettingsError> {
        at_least_one("epochs", self.epochs)?;
        at_most("epochs", self.epochs, MAX_EPOCHS)?;
        positive("learning_rate", self.learning_rate)
    }
}

/// The `direct` method.
#[derive(Debug, Clone, Default)]
pub struct Direct {
    pub settings: DirectSettings,
}

impl Method for Direct {
    fn name(&self) -> &str {
        "direct"
    }

    fn train(&mut self, ctx: &mut TrainContext<'_>) -> Option<TrainingReport> {
        let (samples, report) = sample_plant(ctx);
        let inputs: Vec<Vec<f64>> = samples
            .outcomes
            .iter()
            .zip(&samples.states)
            .map(|(g, s)| {
                let mut input = vec![0.0; g.len() + s.len()];
                join(&mut input, g, s);
                input
            })
            .collect();
        fit(
            ctx.net,
            &inputs,
            &samples.actions,
            self.settings.epochs,
            self.settings.learning_rate,
            ctx.rng,
        );
        Some(report)
    }

    fn start<'m>(&'m self, _run: &mut Run<'_>) -> Box<dyn Solver + 'm> {
        Box::new(DirectRun)
    }
}

/// One goal: A = project(net(G, S)), executed once.
struct DirectRun;

impl Solver for DirectRun {
    fn step(&mut self, run: &mut Run<'_>) -> Result<(), Ended> {
        let problem = run.problem;
        let goal_code = problem.aim_code(run.goal());
        let mut state = vec![0.0; state_width(problem, run.state_dim())];
        run.state(&mut state);
        let mut input = vec![0.0; run.net.input_dim()];
        join(&mut input, &goal_code, &state);
        let mut code = vec![0.0; problem.actions.width()];
        run.net.predict(&input, &mut code);
        let mut action = vec![0.0; problem.action_dim()];
        problem.actions.decode(&code, &mut action);
        run.project(&mut action)?;
        run.execute(CallKind::Proposed, &action)?;
        // One call is all it has.
        Err(run.give_up())
    }
}
