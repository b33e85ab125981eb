//! Success and plant calls against hidden units (the seed's 4.1–4.2 trend, measured on
//! many goals): each cell is a hidden-layer width with a learning rate, every cell solves
//! the same random goals, each from a fresh learner.

use super::leg::{LegRecord, LegSummary, Watch};
use super::trial::Trial;
use super::{par_grid, with_hidden, ExperimentSettings, JobStore};
use crate::method::Method;
use crate::plant::{Plant, PlantError};
use crate::problem::Problem;
use serde::Serialize;

/// How a cell's learning rate was chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RateRule {
    /// The method's own rate, whatever the width.
    Fixed,
    /// The method's rate times `reference / hidden`: a wider layer sums more hidden
    /// units into each output, so one SGD step moves the output more; scaling the rate
    /// by the inverse width keeps that step about the same size.
    Scaled,
}

impl RateRule {
    /// The learning rate of a layer of `hidden` units under this rule, from the method's
    /// `rate` and the width `reference` it was set for.
    pub fn learning_rate(self, rate: f64, reference: usize, hidden: usize) -> f64 {
        match self {
            RateRule::Fixed => rate,
            RateRule::Scaled => rate * reference as f64 / hidden as f64,
        }
    }
}

/// One cell of the sweep: a width, a rate, and the method configured with that rate.
pub struct SweepCell {
    pub hidden: usize,
    pub rule: RateRule,
    pub learning_rate: f64,
    pub method: Box<dyn Method>,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepRow {
    pub hidden: usize,
    pub rate: RateRule,
    pub learning_rate: f64,
    #[serde(flatten)]
    pub summary: LegSummary,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SweepReport {
    pub trials: usize,
    pub cells: Vec<SweepRow>,
}

/// Solves `goals` (one per trial; `settings.trials` is their number) in every cell. Goal
/// `i` starts from a learner drawn from `stream(seed, i)` in every cell.
pub fn hidden_sweep(
    problem: &Problem,
    cells: &[SweepCell],
    goals: &[Vec<f64>],
    settings: &ExperimentSettings,
    done: &(dyn Fn() + Sync),
    store: &dyn JobStore,
) -> SweepReport {
    let trials = goals.len();
    let window = settings.stall_window;
    let problems: Vec<Problem> = cells
        .iter()
        .map(|c| with_hidden(problem, c.hidden))
        .collect();
    let run = |cell: usize, trial: usize, plant: &mut dyn Plant| -> LegRecord {
        let problem = &problems[cell];
        let mut learner = Trial::new(problem, settings.seed, trial, settings.max_calls);
        let mut watch = Watch::default();
        let result = learner.solve(
            cells[cell].method.as_ref(),
            plant,
            &mut watch,
            &goals[trial],
        );
        LegRecord::of(&result, &watch, window)
    };
    let failed = |_: &PlantError| LegRecord::plant_failed();
    let records = par_grid(
        problem.plant.as_ref(),
        cells.len(),
        trials,
        &run,
        &failed,
        done,
        store,
    );
    let cells = cells
        .iter()
        .zip(&records)
        .map(|(c, rows)| {
            let legs: Vec<&LegRecord> = rows.iter().flatten().collect();
            SweepRow {
                hidden: c.hidden,
                rate: c.rule,
                learning_rate: c.learning_rate,
                summary: LegSummary::of(&legs, window),
            }
        })
        .collect();
    SweepReport { trials, cells }
}
