//! A→B→A (the seed's 4.2): goals A, B, then A again, one learner throughout — what
//! reaching A does for B, and how much of A is forgotten on the way.

use super::leg::{LegRecord, LegSummary, Watch};
use super::trial::Trial;
use super::{par_grid, with_hidden, ExperimentSettings, JobStore};
use crate::method::Method;
use crate::problem::Problem;
use crate::sampler::{GoalSampler, SampleError};
use serde::Serialize;

/// The legs, in order.
pub const LEG_NAMES: [&str; 3] = ["A", "B", "A again"];

/// Where A and B come from.
#[derive(Debug, Clone, PartialEq)]
pub enum AbaGoals {
    /// The same A and B for every trial (the seed's setting: trials differ in the
    /// learner's initial weights and the random choices of the run).
    Fixed { a: Vec<f64>, b: Vec<f64> },
    /// Trial `i` walks `pairs[i]` (A, B).
    PerTrial(Vec<(Vec<f64>, Vec<f64>)>),
}

impl AbaGoals {
    /// A fresh (A, B) for every trial, drawn from `sampler` on the goals' stream.
    pub fn random(
        sampler: &GoalSampler,
        problem: &Problem,
        settings: &ExperimentSettings,
    ) -> Result<Self, SampleError> {
        let g = sampler.sample(problem, 2 * settings.trials, &mut settings.goal_rng())?;
        Ok(AbaGoals::PerTrial(
            g.chunks(2).map(|p| (p[0].clone(), p[1].clone())).collect(),
        ))
    }

    fn of_trial(&self, trial: usize) -> (&[f64], &[f64]) {
        match self {
            AbaGoals::Fixed { a, b } => (a, b),
            AbaGoals::PerTrial(pairs) => (&pairs[trial].0, &pairs[trial].1),
        }
    }
}

/// One leg of one hidden size.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AbaLeg {
    pub leg: &'static str,
    #[serde(flatten)]
    pub summary: LegSummary,
}

/// One hidden size.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AbaHidden {
    pub hidden: usize,
    pub legs: Vec<AbaLeg>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AbaReport {
    pub trials: usize,
    pub hidden: Vec<AbaHidden>,
}

/// Runs `settings.trials` A→B→A trials for each hidden size. Trial `i` draws the
/// learner's initial weights and every random choice from `stream(seed, i)` — the same
/// stream for every hidden size. A leg that is cut off hands its learner on as it is: the
/// next leg starts from the weights it left. Job `cell · trials + trial` is trial `trial`
/// of hidden size `hidden[cell]`; `store` says which run here (a shard's report sums
/// up the trials it has).
pub fn aba(
    problem: &Problem,
    method: &dyn Method,
    hidden: &[usize],
    goals: &AbaGoals,
    settings: &ExperimentSettings,
    done: &(dyn Fn() + Sync),
    store: &dyn JobStore,
) -> AbaReport {
    let problems: Vec<Problem> = hidden.iter().map(|&h| with_hidden(problem, h)).collect();
    let trials = settings.trials;
    let window = settings.stall_window;
    let run = |cell: usize, trial: usize, plant: &mut dyn crate::Plant| -> Vec<LegRecord> {
        let problem = &problems[cell];
        let (a, b) = goals.of_trial(trial);
        let mut learner = Trial::new(problem, settings.seed, trial, settings.max_calls);
        [a, b, a]
            .iter()
            .map(|goal| {
                let mut watch = Watch::default();
                let result = learner.solve(method, &mut *plant, &mut watch, goal);
                LegRecord::of(&result, &watch, window)
            })
            .collect()
    };
    let failed = |_: &crate::PlantError| vec![LegRecord::plant_failed(); 3];
    let records = par_grid(
        problem.plant.as_ref(),
        hidden.len(),
        trials,
        &run,
        &failed,
        done,
        store,
    );
    let hidden = hidden
        .iter()
        .zip(&records)
        .map(|(&h, rows)| {
            let legs = LEG_NAMES
                .iter()
                .enumerate()
                .map(|(leg, &name)| {
                    let legs: Vec<&LegRecord> = rows.iter().flatten().map(|r| &r[leg]).collect();
                    AbaLeg {
                        leg: name,
                        summary: LegSummary::of(&legs, window),
                    }
                })
                .collect();
            AbaHidden { hidden: h, legs }
        })
        .collect();
    AbaReport { trials, hidden }
}
