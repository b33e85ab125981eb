//! One trial's learner: its stream of the seed, a fresh network and its own projector,
//! carried from leg to leg (a method that learns as it goes keeps what it learnt).

use super::leg::Watch;
use crate::evaluate::fresh_net;
use crate::learner::InverseModel;
use crate::method::{GoalResult, Method};
use crate::plant::Plant;
use crate::problem::Problem;
use crate::projector::Projector;
use crate::rng::{stream, Rng};
use crate::run::{solve, Setup};

/// The state of trial `trial` of an experiment on `problem`.
pub(super) struct Trial<'a> {
    problem: &'a Problem,
    rng: Rng,
    net: Box<dyn InverseModel>,
    projector: Projector,
    max_calls: usize,
}

impl<'a> Trial<'a> {
    /// Trial `trial` from `seed`: its stream, then a fresh network drawn from it.
    pub fn new(problem: &'a Problem, seed: u64, trial: usize, max_calls: usize) -> Self {
        let mut rng = stream(seed, trial as u64);
        let net = fresh_net(problem, &mut rng);
        Trial {
            problem,
            rng,
            net,
            projector: problem.projector.clone(),
            max_calls,
        }
    }

    /// Solves one goal (one leg) with `method` on `plant`, reporting its calls to `watch`.
    pub fn solve(
        &mut self,
        method: &dyn Method,
        plant: &mut dyn Plant,
        watch: &mut Watch,
        goal: &[f64],
    ) -> GoalResult {
        let setup = Setup {
            problem: self.problem,
            plant,
            net: self.net.as_mut(),
            projector: &mut self.projector,
            rng: &mut self.rng,
            observer: watch,
            max_calls: self.max_calls,
        };
        solve(method, setup, goal)
    }
}
