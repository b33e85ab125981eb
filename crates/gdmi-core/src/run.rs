//! The executor (argmin's `Executor`): it owns the counted plant — the only way a method
//! reaches a plant — the plant-call cap, the best point, termination, the observers and
//! the [`GoalResult`]. A method only implements [`Solver::step`].
//!
//! ```text
//! run = Run::new(setup, goal)            # observer.on_start
//! solver = method.start(&mut run)
//! while !run.is_over(): solver.step(&mut run)   # each step makes counted calls
//! result = run.finish(solver.extras())   # observer.on_finish
//! ```
//! A call that reaches the goal, spends the cap or fails ends the run: the solver may
//! still look at that call's outcome (to learn from it), but its next call is refused.

use crate::learner::InverseModel;
use crate::method::{Extras, GoalOutcome, GoalResult, Method};
use crate::plant::{check_finite, Plant, PlantError};
use crate::problem::Problem;
use crate::projector::Projector;
use crate::rng::Rng;
use crate::trace::{CallKind, CallRecord, Observer};

/// A plant behind its counter: every call counted and reported to the observer, a
/// non-finite outcome refused. The count can be read, never written.
pub struct CountedPlant<'a> {
    plant: &'a mut dyn Plant,
    observer: &'a mut dyn Observer,
    calls: usize,
}

impl<'a> CountedPlant<'a> {
    pub fn new(plant: &'a mut dyn Plant, observer: &'a mut dyn Observer) -> Self {
        CountedPlant {
            plant,
            observer,
            calls: 0,
        }
    }

    /// Plant calls made so far, failed ones included.
    pub fn calls(&self) -> usize {
        self.calls
    }

    /// The plant, to read its dimensions and present state (it cannot be executed).
    pub fn view(&self) -> &dyn Plant {
        &*self.plant
    }

    /// The present state S of the plant.
    pub fn state(&self, state: &mut [f64]) {
        self.plant.state(state)
    }

    /// Width of the plant's state S (0 without one).
    pub fn state_dim(&self) -> usize {
        self.plant.state_dim()
    }

    /// One counted call: executes `action`, refuses a non-finite outcome, and reports
    /// the call to the observer with `error` of the outcome (NaN when the call failed;
    /// `goal` is empty for calls that serve no goal). Returns that error, or why the
    /// call failed (still a call).
    pub fn execute(
        &mut self,
        kind: CallKind,
        goal: &[f64],
        action: &[f64],
        outcome: &mut [f64],
        error: impl FnOnce(&[f64]) -> f64,
    ) -> Result<f64, PlantError> {
        if crate::status::interrupted() {
            return Err(PlantError::Interrupted);
        }
        self.calls += 1;
        let executed = self
            .plant
            .execute(action, outcome)
            .and_then(|()| check_finite(outcome));
        let error = match &executed {
            Ok(()) => error(outcome),
            Err(PlantError::Interrupted) => {
                // Stopped while the plant ran: no outcome, not a call.
                self.calls -= 1;
                return Err(PlantError::Interrupted);
            }
            Err(_) => {
                crate::status::note_failed_call();
                f64::NAN
            }
        };
        let log = self.plant.take_log();
        self.observer.on_call(&CallRecord {
            call: self.calls,
            kind,
            goal,
            action,
            outcome: executed.is_ok().then_some(&*outcome),
            error,
            failure: executed.as_ref().err(),
            log: log.as_deref(),
        });
        executed.map(|()| error)
    }
}

/// What one goal's run works with: the problem, a plant, the learner it starts from
/// (fresh, or carried over from earlier goals), this worker's projector, a generator, an
/// observer, and the most plant calls the goal may use.
pub struct Setup<'a> {
    pub problem: &'a Problem,
    pub plant: &'a mut dyn Plant,
    pub net: &'a mut dyn InverseModel,
    pub projector: &'a mut Projector,
    pub rng: &'a mut Rng,
    pub observer: &'a mut dyn Observer,
    pub max_calls: usize,
}

/// The run is over; how it ended is the executor's to report. Solvers return it with
/// `?` from the call that ended the run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Ended;

/// One goal's run as a solver sees it. The learner, the projector and the generator are
/// the solver's to use; the plant, the counter, the cap and the best point are not.
pub struct Run<'a> {
    pub problem: &'a Problem,
    pub net: &'a mut dyn InverseModel,
    pub rng: &'a mut Rng,
    projector: &'a mut Projector,
    plant: CountedPlant<'a>,
    goal: Vec<f64>,
    max_calls: usize,
    outcome: Vec<f64>,
    best_error: f64,
    best_action: Vec<f64>,
    best_outcome: Vec<f64>,
    ended: Option<GoalOutcome>,
}

impl<'a> Run<'a> {
    /// Starts the run of `goal` (physical units) and tells the observer.
    pub fn new(setup: Setup<'a>, goal: &[f64]) -> Self {
        let problem = setup.problem;
        setup.observer.on_start(goal);
        Run {
            problem,
            net: setup.net,
            rng: setup.rng,
            projector: setup.projector,
            plant: CountedPlant::new(setup.plant, setup.observer),
            goal: goal.to_vec(),
            max_calls: setup.max_calls,
            outcome: vec![0.0; problem.goal_dim()],
            best_error: f64::INFINITY,
            best_action: vec![f64::NAN; problem.action_dim()],
            best_outcome: vec![f64::NAN; problem.goal_dim()],
            ended: None,
        }
    }

    /// The goal, physical units.
    pub fn goal(&self) -> &[f64] {
        &self.goal
    }

    /// Plant calls made so far.
    pub fn calls(&self) -> usize {
        self.plant.calls()
    }

    /// Whether the run has ended (its next call would be refused).
    pub fn is_over(&self) -> bool {
        self.ended.is_some()
    }

    /// The learner's input for `code`: the code, then the plant's state S when the
    /// problem asks for it.
    pub fn learner_input(&self, code: &[f64]) -> Vec<f64> {
        self.problem.learner_input(code, self.plant.view())
    }

    /// The present state S of the plant, into `state`.
    pub fn state(&self, state: &mut [f64]) {
        self.plant.state(state)
    }

    /// Width of the plant's state S (0 without one).
    pub fn state_dim(&self) -> usize {
        self.plant.state_dim()
    }

    /// Puts `action` into the feasible set; a projection that fails ends the run
    /// (nothing infeasible is executed).
    pub fn project(&mut self, action: &mut [f64]) -> Result<(), Ended> {
        if self.ended.is_some() {
            return Err(Ended);
        }
        self.projector.project(action).map_err(|e| {
            self.ended = Some(e.into());
            Ended
        })
    }

    /// One counted plant call on the feasible `action`. Returns the outcome's distance
    /// to the goal (the outcome is then in [`Run::outcome`]); when this call reached
    /// the goal or spent the cap the run is over, though the solver may still learn
    /// from it. A failed call ends the run at once.
    pub fn execute(&mut self, kind: CallKind, action: &[f64]) -> Result<f64, Ended> {
        if self.ended.is_some() {
            return Err(Ended);
        }
        let problem = self.problem;
        let goal = &self.goal;
        let executed = self
            .plant
            .execute(kind, goal, action, &mut self.outcome, |o| {
                problem.error(goal, o)
            });
        let error = match executed {
            Ok(error) => error,
            Err(PlantError::Interrupted) => {
                self.ended = Some(GoalOutcome::Interrupted);
                return Err(Ended);
            }
            Err(e) => {
                self.ended = Some(GoalOutcome::PlantFailed {
                    message: e.to_string(),
                });
                return Err(Ended);
            }
        };
        let reached = problem.reached(&self.goal, &self.outcome);
        if reached || error < self.best_error {
            self.best_error = error;
            self.best_action.copy_from_slice(action);
            self.best_outcome.copy_from_slice(&self.outcome);
        }
        if reached {
            self.ended = Some(GoalOutcome::Reached);
        } else if self.plant.calls() >= self.max_calls {
            self.ended = Some(GoalOutcome::Exhausted);
        }
        Ok(error)
    }

    /// The outcome of the last successful call, physical units.
    pub fn outcome(&self) -> &[f64] {
        &self.outcome
    }

    /// The last outcome's residual from the goal in tolerances, component by component
    /// (within ±1 on every component when the goal is reached).
    pub fn scaled_residual(&self) -> Vec<f64> {
        self.outcome
            .iter()
            .zip(&self.goal)
            .zip(&self.problem.goal)
            .map(|((&o, &g), c)| c.scaled_residual(g, o))
            .collect()
    }

    /// Ends the run before the cap: the solver has nothing more to try.
    pub fn give_up(&mut self) -> Ended {
        self.ended.get_or_insert(GoalOutcome::Exhausted);
        Ended
    }

    /// The result, with the solver's own counters, told to the observer.
    pub fn finish(self, extras: Extras) -> GoalResult {
        let result = GoalResult {
            goal: self.goal,
            outcome: self.ended.unwrap_or(GoalOutcome::Exhausted),
            plant_calls: self.plant.calls,
            error: self.best_error,
            action: self.best_action,
            reached_outcome: self.best_outcome,
            extras,
        };
        self.plant.observer.on_finish(&result);
        result
    }
}

/// A method's state for one goal: [`Solver::step`] makes one iteration's calls.
pub trait Solver {
    /// One iteration. Returns `Err(Ended)` from the call that ended the run; returning
    /// `Ok` on a run that is over ends it too.
    fn step(&mut self, run: &mut Run<'_>) -> Result<(), Ended>;

    /// The method's own counters for this goal, each under its own name.
    fn extras(&self) -> Extras {
        Extras::default()
    }
}

/// Steps `solver` until the run is over, and returns the result.
pub fn drive(mut run: Run<'_>, solver: &mut dyn Solver) -> GoalResult {
    while !run.is_over() {
        if solver.step(&mut run).is_err() {
            break;
        }
    }
    let extras = solver.extras();
    run.finish(extras)
}

/// Solves `goal` (physical units) with `method`, spending at most `setup.max_calls`
/// plant calls.
pub fn solve(method: &dyn Method, setup: Setup<'_>, goal: &[f64]) -> GoalResult {
    let mut run = Run::new(setup, goal);
    let mut solver = method.start(&mut run);
    drive(run, solver.as_mut())
}
