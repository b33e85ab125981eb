//! The seed's experiments (section 4), each one function: A→B→A against hidden units
//! ([`aba()`]), a joint that jams mid-run ([`frozen()`]), and success and plant calls
//! against hidden units at a fixed and at a width-scaled learning rate ([`hidden_sweep`]).
//!
//! Every trial runs on its own stream of the seed (`rng::stream(seed, trial)`) and
//! resets its plant first, so results are identical whatever the size of the rayon pool.
//! A method is any [`Method`]; the experiments are about methods that learn as they go
//! (`gdmi-paper`, `gdmi`), whose learner is the problem's network.

mod aba;
mod fault;
mod frozen;
mod hidden;
mod leg;
mod trial;

pub use aba::{aba, AbaGoals, AbaHidden, AbaLeg, AbaReport, LEG_NAMES};
pub use fault::Jammed;
pub use frozen::{frozen, Fault, FreezeAt, FrozenReport, FrozenTrial, JamAngle, Reachable};
pub use hidden::{hidden_sweep, RateRule, SweepCell, SweepReport, SweepRow};
pub use leg::{CutOff, LegRecord, LegSummary, Watch};

use crate::plant::{Plant, PlantError, PlantFactory};
use crate::problem::Problem;
use crate::rng::{stream, Rng};
use rayon::prelude::*;

/// What every experiment takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ExperimentSettings {
    /// Trials per cell (per hidden size, per learning-rate rule, ...).
    pub trials: usize,
    pub seed: u64,
    /// The most plant calls one goal (one leg) may use; a leg that spends them all is
    /// cut off.
    pub max_calls: usize,
    /// A cut-off leg that made no better error in its last `stall_window` calls is a
    /// limit cycle, one still improving a spiral; a leg with a stretch of this many calls
    /// without a better error has stalled.
    pub stall_window: usize,
}

impl ExperimentSettings {
    /// The stream random goals are drawn from: `stream(seed, u64::MAX)`, apart from every
    /// trial's `stream(seed, trial)`.
    pub fn goal_rng(&self) -> Rng {
        stream(self.seed, u64::MAX)
    }
}

/// `problem` with one hidden layer of `hidden` units (the seed's net has one).
pub fn with_hidden(problem: &Problem, hidden: usize) -> Problem {
    let mut p = problem.clone();
    p.learner.hidden = vec![hidden];
    p
}

/// Runs `jobs` jobs in parallel on the current rayon pool, each on a plant of `factory`
/// (one per worker, reset before every job); `failed` stands in for a job whose plant
/// could not be built. Results come back in job order.
fn par_jobs<R: Send>(
    factory: &dyn PlantFactory,
    jobs: usize,
    run: &(dyn Fn(usize, &mut dyn Plant) -> R + Sync),
    failed: &(dyn Fn(usize, &PlantError) -> R + Sync),
    done: &(dyn Fn() + Sync),
) -> Vec<R> {
    (0..jobs)
        .into_par_iter()
        .map_init(
            || factory.build(),
            |plant, job| {
                let r = match plant {
                    Ok(plant) => {
                        plant.reset();
                        run(job, plant.as_mut())
                    }
                    Err(e) => failed(job, e),
                };
                done();
                r
            },
        )
        .collect()
}

/// [`par_jobs`] over a grid of `cells` × `trials` jobs: `run(cell, trial, plant)`, the
/// results back as one row of `trials` per cell.
fn par_grid<R: Send>(
    factory: &dyn PlantFactory,
    cells: usize,
    trials: usize,
    run: &(dyn Fn(usize, usize, &mut dyn Plant) -> R + Sync),
    failed: &(dyn Fn(&PlantError) -> R + Sync),
    done: &(dyn Fn() + Sync),
) -> Vec<Vec<R>> {
    let records = par_jobs(
        factory,
        cells * trials,
        &|job, plant| run(job / trials, job % trials, plant),
        &|_, e| failed(e),
        done,
    );
    let mut records = records.into_iter();
    (0..cells)
        .map(|_| records.by_ref().take(trials).collect())
        .collect()
}

#[cfg(test)]
mod tests;
