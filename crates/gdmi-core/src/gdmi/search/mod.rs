//! One goal's run of `gdmi`: attempts, each a local search from a start (the learner's
//! proposal, or a restart point), with learner-correction steps while they pay their
//! way and secant steps after. Steps are taken in search coordinates
//! ([`crate::numerics::to_search`]); the learner works in its own codes.
//!
//! Here: the run's state and the attempt loop (begin, iterate, call, restart);
//! [`steps`] computes where each step goes.

mod steps;

use super::{GdmiSettings, Memory};
use crate::method::Extras;
use crate::numerics::{broyden, direction_probe, from_search};
use crate::run::{Ended, Run, Solver};
use crate::trace::CallKind;
use nalgebra::{DMatrix, DVector};
use rand::Rng as _;
use std::borrow::BorrowMut;
use steps::{net_inverse_jacobian, project_code, search_of_code};

/// The state of one goal's search; `M` is the replay memory, the run's own or one
/// shared across goals while training.
pub struct GdmiRun<'s, M> {
    settings: &'s GdmiSettings,
    memory: M,
    /// enc(G), one-sided components aimed a little inside their bound.
    goal_code: Vec<f64>,
    /// The best point of the current attempt (steps start from it), search coordinates.
    best_code: Vec<f64>,
    best_outcome_code: Vec<f64>,
    attempt_error: f64,
    /// The error and call of the attempt's last substantial improvement.
    anchor: (f64, usize),
    secant_steps: usize,
    restarts: usize,
    /// Whether the first attempt tries learner-correction steps.
    learned_first: bool,
    /// The start of the next attempt, when one is due.
    pending: Option<(Vec<f64>, CallKind)>,
    attempt: Attempt,
}

/// What an attempt has learned about the plant near its best point.
#[derive(Default)]
struct Attempt {
    /// The last executed point and its outcome code.
    here: (Vec<f64>, Vec<f64>),
    trust: f64,
    /// Learner-correction steps still in use.
    learned: bool,
    /// The secant model of the plant and the learner's inverse Jacobian.
    jacobian: Option<DMatrix<f64>>,
    inverse: Option<DMatrix<f64>>,
    /// Secant steps since the last finite differences.
    age: usize,
}

impl<'s, M: BorrowMut<Memory>> GdmiRun<'s, M> {
    /// The run of `run`'s goal; its first step executes the learner's proposal (or,
    /// with `home`, the home posture jittered).
    pub fn new(settings: &'s GdmiSettings, run: &mut Run<'_>, memory: M) -> Self {
        let problem = run.problem;
        let goal_code = problem.aim_code(run.goal());
        let proposal = match settings.home {
            Some(noise) => steps::jittered(run, vec![0.0; problem.action_dim()], noise),
            None => {
                let mut net_out = vec![0.0; problem.actions.width()];
                run.net
                    .predict(&run.learner_input(&goal_code), &mut net_out);
                search_of_code(problem, &net_out)
            }
        };
        GdmiRun {
            settings,
            memory,
            goal_code,
            best_code: vec![0.0; problem.action_dim()],
            best_outcome_code: vec![0.0; problem.goal_codec.width()],
            attempt_error: f64::INFINITY,
            anchor: (f64::INFINITY, 0),
            secant_steps: 0,
            restarts: 0,
            learned_first: settings.learned_steps.unwrap_or(run.net.trained()),
            pending: Some((proposal, CallKind::Proposed)),
            attempt: Attempt::default(),
        }
    }

    /// Starts an attempt at `start`: one call.
    fn begin(&mut self, run: &mut Run<'_>, start: &[f64], kind: CallKind) -> Result<(), Ended> {
        self.attempt_error = f64::INFINITY;
        self.anchor = (f64::INFINITY, run.calls());
        let here = self.call(run, start, kind)?;
        self.attempt = Attempt {
            here,
            trust: self.settings.trust,
            // Learner corrections only on the first attempt: on a restart the learner
            // would lead back to the basin that was just left.
            learned: self.learned_first && self.restarts == 0,
            jacobian: None,
            inverse: None,
            age: 0,
        };
        Ok(())
    }

    /// Schedules a restart.
    fn restart(&mut self, run: &mut Run<'_>) {
        self.restarts += 1;
        let start = self.restart_code(run);
        self.pending = Some((start, CallKind::Restart));
    }

    /// One step of the attempt from its best point.
    fn iterate(&mut self, run: &mut Run<'_>) -> Result<(), Ended> {
        let s = self.settings;
        let problem = run.problem;
        let wa = problem.action_dim();
        if run.calls() - self.anchor.1 >= s.patience + wa {
            self.restart(run);
            return Ok(());
        }
        let base_code = self.best_code.clone();
        let measured = self.best_outcome_code.clone();
        // Bounds already met drop out of the residual (only active ones steer).
        let (base_outcome, active) =
            problem.settle(run.goal(), &self.goal_code, &self.best_outcome_code);
        let residual: Vec<f64> = self
            .goal_code
            .iter()
            .zip(&base_outcome)
            .map(|(g, o)| g - o)
            .collect();
        let learned = self.attempt.learned;
        let step = if let (true, Some(b)) = (learned, self.attempt.inverse.as_ref()) {
            // The learner's inverse Jacobian, corrected by every observed step.
            (b * DVector::from_column_slice(&residual))
                .iter()
                .copied()
                .collect()
        } else if learned {
            self.correction(run, &base_code, &base_outcome)
        } else if s.directions > 0 {
            // The model along the step's own direction and random ones, measured at
            // the best point before each step: k calls instead of one per component.
            if self.attempt.jacobian.is_none() {
                self.attempt.jacobian = Some(DMatrix::zeros(measured.len(), wa));
            }
            let towards = self.secant(run, &base_code, &residual, &active)?;
            for direction in steps::directions(run, &towards, s.directions) {
                let step: Vec<f64> = direction.iter().map(|d| s.probe * d).collect();
                let probe = direction_probe(&base_code, &step, run.problem.actions.components());
                let (code, outcome_code) = self.call(run, &probe, CallKind::Probe)?;
                let j = self.attempt.jacobian.as_mut().expect("set above");
                broyden(j, &base_code, &measured, &code, &outcome_code);
            }
            self.secant(run, &base_code, &residual, &active)?
        } else {
            if self.attempt.jacobian.is_none() {
                self.attempt.jacobian = Some(self.differences(run, &base_code, &measured)?);
                self.attempt.age = 0;
                // Probing is an investment, not a lack of progress.
                self.anchor.1 = run.calls();
                if self.best_code != base_code {
                    return Ok(()); // a probe improved: step from there
                }
            }
            self.secant(run, &base_code, &residual, &active)?
        };
        let norm = step.iter().map(|x| x * x).sum::<f64>().sqrt();
        let trust = self.attempt.trust;
        let scale = if norm > trust { trust / norm } else { 1.0 };
        let target: Vec<f64> = base_code
            .iter()
            .zip(&step)
            .map(|(c, d)| c + scale * d)
            .collect();
        let before = self.attempt_error;
        let kind = if learned {
            CallKind::Proposed
        } else {
            self.secant_steps += 1; // counted as it is made
            CallKind::Step
        };
        let (code, outcome_code) = self.call(run, &target, kind)?;
        let a = &mut self.attempt;
        // Broyden: the secant model learns from every executed step.
        if let Some(j) = a.jacobian.as_mut() {
            broyden(j, &a.here.0, &a.here.1, &code, &outcome_code);
            a.age += 1;
        }
        if learned {
            // The learner's local inverse, read off the net at no plant cost, then
            // corrected by Broyden's inverse rule with each observed step.
            let state = run.learner_input(&[]);
            let b = a.inverse.get_or_insert_with(|| {
                net_inverse_jacobian(problem, run.net, &outcome_code, &state, &code)
            });
            broyden(b, &a.here.1, &a.here.0, &outcome_code, &code);
        }
        a.here = (code, outcome_code);
        if learned && self.attempt_error >= s.learned_cut * before {
            // The learner's steps must pay their way (a good learner cuts the error by
            // far more); otherwise the secant model takes over.
            a.learned = false;
            a.trust = s.trust;
        } else if self.attempt_error < before {
            a.trust = (a.trust * 2.0).min(s.max_trust);
        } else if s.directions == 0 && a.age > wa {
            // An old secant model misleads: measure the Jacobian afresh.
            a.jacobian = None;
        } else {
            a.trust *= 0.5;
        }
        if a.trust < s.min_trust {
            self.restart(run);
        }
        Ok(())
    }

    /// Executes the action at `code` (projected first), trains the learner on it in
    /// hindsight, and updates the attempt's best point. Returns the executed point and
    /// its outcome code; `Err` when the run ended (after learning from a last call).
    fn call(
        &mut self,
        run: &mut Run<'_>,
        code: &[f64],
        kind: CallKind,
    ) -> Result<(Vec<f64>, Vec<f64>), Ended> {
        let problem = run.problem;
        let at = project_code(run, code)?;
        let action = from_search(problem.actions.components(), &at);
        let mut code = vec![0.0; problem.actions.width()];
        problem.actions.encode(&action, &mut code);
        let error = run.execute(kind, &action)?;
        let mut outcome_code = vec![0.0; problem.goal_codec.width()];
        problem.goal_codec.encode(run.outcome(), &mut outcome_code);
        // Hindsight: A would have been right had the goal been G′.
        let input = run.learner_input(&outcome_code);
        let rate = self.settings.learning_rate;
        let memory = self.memory.borrow_mut();
        memory.push(&input, &code, run.rng);
        run.net.train(&input, &code, rate);
        for _ in 0..self.settings.replay_steps {
            let i = run.rng.gen_range(0..memory.len());
            run.net.train(&memory.inputs[i], &memory.targets[i], rate);
        }
        if error < self.attempt_error {
            self.attempt_error = error;
            self.best_code.clone_from(&at);
            self.best_outcome_code.clone_from(&outcome_code);
            if error < self.settings.progress * self.anchor.0 {
                self.anchor = (error, run.calls());
            }
        }
        if run.is_over() {
            return Err(Ended);
        }
        Ok((at, outcome_code))
    }
}

impl<M: BorrowMut<Memory>> Solver for GdmiRun<'_, M> {
    fn step(&mut self, run: &mut Run<'_>) -> Result<(), Ended> {
        match self.pending.take() {
            Some((start, kind)) => self.begin(run, &start, kind),
            None => self.iterate(run),
        }
    }

    fn extras(&self) -> Extras {
        Extras(vec![
            ("secant_steps", self.secant_steps),
            ("restarts", self.restarts),
        ])
    }
}
