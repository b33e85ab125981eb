//! `gdmi-paper`: the seed's loop (section 3), literally, with the two remedies the seed
//! names — perturbation when the net is stuck, and a patience jolt.
//!
//! ```text
//! A = project(net(G, S))
//! loop:
//!     G' = plant(A)                  # the only plant call of an iteration
//!     if reached(G', G): done
//!     A' = net(G', S)                # second pass, not executed
//!     if |A - A'| < stuck:           # "A = A' but G != G'"
//!         A = project(A + noise)     # A*, executed next
//!         continue
//!     train net at (G', S) toward A  # A is the target
//!     if no better error for `patience` calls: A = project(net(G, S) + jolt noise)
//!     else: A = project(net(G, S))
//! ```
//! Distances between actions, the stuck threshold, perturbations and jolts are all in
//! network units, so one setting suits actions of any physical scale.

use crate::method::{Extras, Method};
use crate::methods::{non_negative, positive, SettingsError, Validate};
use crate::run::{Ended, Run, Solver};
use crate::trace::CallKind;
use rand_distr::{Distribution as _, StandardNormal};
use serde::{Deserialize, Serialize};

/// When the learner counts as stuck: `|A − A′| < absolute + relative · e`, where `e` is
/// the distance from G′ to G in network units (a larger miss tolerates less agreement).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct StuckThreshold {
    pub absolute: f64,
    pub relative: f64,
}

/// The settings of the seed's loop. Checked once by whoever builds them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PaperSettings {
    /// SGD step size of the one training step per iteration.
    pub learning_rate: f64,
    pub stuck: StuckThreshold,
    /// Standard deviation of the perturbation A → A*, per network unit.
    pub perturbation: f64,
    /// Calls without a better error before a jolt; 0 turns jolts off.
    pub patience: usize,
    /// Standard deviation of a jolt, per network unit.
    pub jolt: f64,
}

impl Default for PaperSettings {
    fn default() -> Self {
        PaperSettings {
            learning_rate: 0.2,
            stuck: StuckThreshold {
                absolute: 1e-3,
                relative: 0.3,
            },
            perturbation: 0.5,
            patience: 100,
            jolt: 0.5,
        }
    }
}

impl Validate for PaperSettings {
    fn validate(&self) -> Result<(), SettingsError> {
        positive("learning_rate", self.learning_rate)?;
        non_negative("stuck.absolute", self.stuck.absolute)?;
        non_negative("stuck.relative", self.stuck.relative)?;
        positive("perturbation", self.perturbation)?;
        positive("jolt", self.jolt)
    }
}

/// The `gdmi-paper` method.
#[derive(Debug, Clone, Default)]
pub struct GdmiPaper {
    pub settings: PaperSettings,
}

impl Method for GdmiPaper {
    fn name(&self) -> &str {
        "gdmi-paper"
    }

    fn start<'m>(&'m self, run: &mut Run<'_>) -> Box<dyn Solver + 'm> {
        Box::new(PaperRun::new(&self.settings, run))
    }
}

/// One goal's run of the loop: [`Solver::step`] makes exactly one plant call. Every
/// buffer is allocated here, once.
pub struct PaperRun<'s> {
    settings: &'s PaperSettings,
    /// enc(G), and the learner's input buffer [code ‖ S].
    goal_code: Vec<f64>,
    /// What the learner is asked for: `goal_code`, with bounds already met held where
    /// the last outcome put them.
    ask_code: Vec<f64>,
    input: Vec<f64>,
    /// The action to execute next, physical and coded; where it came from.
    action: Vec<f64>,
    action_code: Vec<f64>,
    kind: CallKind,
    outcome_code: Vec<f64>,
    second_pass: Vec<f64>,
    perturbations: usize,
    jolts: usize,
    best_error: f64,
    best_call: usize,
}

impl<'s> PaperRun<'s> {
    /// Sets up the run and makes the first proposal A = project(net(G, S)).
    pub fn new(settings: &'s PaperSettings, run: &mut Run<'_>) -> Self {
        let problem = run.problem;
        // One-sided components are asked for a little inside their bound.
        let goal_code = problem.aim_code(run.goal());
        let mut paper = PaperRun {
            settings,
            ask_code: goal_code.clone(),
            goal_code,
            input: vec![0.0; run.net.input_dim()],
            action: vec![0.0; problem.action_dim()],
            action_code: vec![0.0; problem.actions.width()],
            kind: CallKind::Proposed,
            outcome_code: vec![0.0; problem.goal_codec.width()],
            second_pass: vec![0.0; problem.actions.width()],
            perturbations: 0,
            jolts: 0,
            best_error: f64::INFINITY,
            best_call: 0,
        };
        // A proposal that cannot be projected ends the run before any call.
        let _ = paper.propose(run, None);
        paper
    }

    /// A = project(net(G, S)), optionally jolted by noise of the given size.
    fn propose(&mut self, run: &mut Run<'_>, jolt: Option<f64>) -> Result<(), Ended> {
        fill_input(&mut self.input, &self.ask_code, run);
        let mut code = std::mem::take(&mut self.action_code);
        run.net.predict(&self.input, &mut code);
        match jolt {
            Some(size) => {
                self.kind = CallKind::Jolt;
                self.set_action_from_code(code, size, run)
            }
            None => {
                self.kind = CallKind::Proposed;
                run.problem.actions.decode(&code, &mut self.action);
                self.action_code = code;
                run.project(&mut self.action)
            }
        }
    }

    /// A = project(decode(code + N(0, size²))).
    fn set_action_from_code(
        &mut self,
        mut code: Vec<f64>,
        size: f64,
        run: &mut Run<'_>,
    ) -> Result<(), Ended> {
        for c in &mut code {
            let n: f64 = StandardNormal.sample(&mut *run.rng);
            *c += size * n;
        }
        run.problem.actions.decode(&code, &mut self.action);
        self.action_code = code;
        run.project(&mut self.action)
    }
}

impl Solver for PaperRun<'_> {
    /// One iteration: execute the pending action, learn from its outcome, and choose the
    /// next action.
    fn step(&mut self, run: &mut Run<'_>) -> Result<(), Ended> {
        let settings = self.settings;
        let problem = run.problem;
        let error = run.execute(self.kind, &self.action)?;
        if error < self.best_error {
            self.best_error = error;
            self.best_call = run.calls();
        }
        if run.is_over() {
            return Err(Ended);
        }

        // Second pass: what the net would do for the outcome it actually reached.
        problem
            .goal_codec
            .encode(run.outcome(), &mut self.outcome_code);
        fill_input(&mut self.input, &self.outcome_code, run);
        run.net.predict(&self.input, &mut self.second_pass);
        problem.actions.encode(&self.action, &mut self.action_code);
        let disagreement = distance(&self.action_code, &self.second_pass);
        let goal = run.goal();
        let (settled, _) = problem.settle(goal, &self.goal_code, &self.outcome_code);
        let miss = distance(&settled, &self.goal_code);
        self.ask_code = problem.keep_met(goal, &self.goal_code, &self.outcome_code);
        if disagreement < settings.stuck.absolute + settings.stuck.relative * miss {
            // A = A′ but G ≠ G′: nothing to learn; perturb A to A* and try that.
            self.perturbations += 1;
            self.kind = CallKind::Perturbed;
            let code = std::mem::take(&mut self.action_code);
            return self.set_action_from_code(code, settings.perturbation, run);
        }
        // A would have been right had the goal been G′.
        run.net
            .train_last(&self.action_code, settings.learning_rate);
        if settings.patience > 0 && run.calls() - self.best_call >= settings.patience {
            self.jolts += 1;
            self.best_call = run.calls();
            self.propose(run, Some(settings.jolt))
        } else {
            self.propose(run, None)
        }
    }

    fn extras(&self) -> Extras {
        Extras(vec![
            ("perturbations", self.perturbations),
            ("jolts", self.jolts),
        ])
    }
}

/// The learner's input: a goal code, then the plant's state when the problem asks for it.
fn fill_input(input: &mut [f64], code: &[f64], run: &Run<'_>) {
    let n = code.len();
    input[..n].copy_from_slice(code);
    if run.problem.state_input {
        run.state(&mut input[n..]);
    }
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

#[cfg(test)]
#[path = "gdmi_paper_tests.rs"]
mod tests;
