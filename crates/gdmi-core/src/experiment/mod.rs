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
use serde::de::DeserializeOwned;
use serde::Serialize;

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

/// Which of an experiment's jobs (trials, or cells × trials) this process runs, and the
/// records of those done before: a shard runs its own and a merge none, and a resumed
/// shard takes the records it already has. Records are JSON, as a results file keeps
/// them.
pub trait JobStore: Sync {
    /// Whether job `job` runs here (false: another shard's).
    fn runs(&self, job: usize) -> bool;
    /// The record of a job done before, if there is one.
    fn held(&self, job: usize) -> Option<serde_json::Value>;
    /// Called with each job's record as it finishes here.
    fn record(&self, job: usize, record: serde_json::Value);
    /// Called for a held record that does not read back as the experiment's: the job is
    /// then treated as not held (run if it runs here, else absent).
    fn unreadable(&self, job: usize, error: String);
}

/// Every job runs here, none held: the whole experiment in one process.
pub struct AllJobs;

impl JobStore for AllJobs {
    fn runs(&self, _job: usize) -> bool {
        true
    }

    fn held(&self, _job: usize) -> Option<serde_json::Value> {
        None
    }

    fn record(&self, _job: usize, _record: serde_json::Value) {}

    fn unreadable(&self, _job: usize, _error: String) {}
}

/// Runs `jobs` jobs in parallel on the current rayon pool, each on a plant of `factory`
/// (one per worker, built when it first runs a job, reset before every job); `failed`
/// stands in for a job whose plant could not be built. Results come back in job order:
/// `None` for a job `store` neither runs nor holds.
fn par_jobs<R: Send + Serialize + DeserializeOwned>(
    factory: &dyn PlantFactory,
    jobs: usize,
    run: &(dyn Fn(usize, &mut dyn Plant) -> R + Sync),
    failed: &(dyn Fn(usize, &PlantError) -> R + Sync),
    done: &(dyn Fn() + Sync),
    store: &dyn JobStore,
) -> Vec<Option<R>> {
    (0..jobs)
        .into_par_iter()
        .map_init(
            || None,
            |plant: &mut Option<Result<Box<dyn Plant>, PlantError>>, job| {
                if let Some(v) = store.held(job) {
                    match serde_json::from_value(v) {
                        Ok(r) => return Some(r),
                        Err(e) => store.unreadable(job, e.to_string()),
                    }
                }
                if !store.runs(job) {
                    return None;
                }
                let r = match plant.get_or_insert_with(|| factory.build()) {
                    Ok(plant) => {
                        plant.reset();
                        run(job, plant.as_mut())
                    }
                    Err(e) => failed(job, e),
                };
                if !crate::status::interrupted() {
                    if let Ok(v) = serde_json::to_value(&r) {
                        store.record(job, v);
                    }
                }
                done();
                Some(r)
            },
        )
        .collect()
}

/// [`par_jobs`] over a grid of `cells` × `trials` jobs (job `cell · trials + trial`):
/// `run(cell, trial, plant)`, the results back as one row of `trials` per cell.
fn par_grid<R: Send + Serialize + DeserializeOwned>(
    factory: &dyn PlantFactory,
    cells: usize,
    trials: usize,
    run: &(dyn Fn(usize, usize, &mut dyn Plant) -> R + Sync),
    failed: &(dyn Fn(&PlantError) -> R + Sync),
    done: &(dyn Fn() + Sync),
    store: &dyn JobStore,
) -> Vec<Vec<Option<R>>> {
    let records = par_jobs(
        factory,
        cells * trials,
        &|job, plant| run(job / trials, job % trials, plant),
        &|_, e| failed(e),
        done,
        store,
    );
    let mut records = records.into_iter();
    (0..cells)
        .map(|_| records.by_ref().take(trials).collect())
        .collect()
}

#[cfg(test)]
mod tests;
