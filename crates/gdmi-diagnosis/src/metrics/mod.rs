//! `evaluate --scenarios`: how well a diagnoser does on sampled fault scenarios with
//! noisy symptoms — detection, isolation, magnitudes, cost and latency.

mod bands;
mod records;
mod run;
mod scores;

pub use bands::{by_band, BandMetrics};
pub use records::{scenario_records, CauseValues, ScenarioRecord};
pub use run::{
    evaluate_scenarios, run_observed, run_scenario_items, run_scenarios, Prior, ScenarioRun,
};
pub use scores::{observable_error, top_error, true_set_weight};

use super::diagnose::Diagnoser;
use gdmi_core::problem::Problem;
use gdmi_core::stats::quantile;
use serde::Serialize;

/// The weight below which the log score counts a true fault set as given this weight
/// (a diagnosis that rules the truth out costs ln 1e-6 ≈ −13.8, not −∞).
pub const LOG_WEIGHT_FLOOR: f64 = 1e-6;

/// Median and tail of a figure over the diagnoses.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    pub median: f64,
    pub p99: f64,
}

/// Diagnosis latency [ms], the wall time of `diagnose` alone.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Latency {
    pub p50: f64,
    pub p99: f64,
}

/// True single cause (rows; `nominal` first) against the top candidate's most probable
/// cause (columns; `nominal` when the top candidate is the healthy machine).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Confusion {
    pub labels: Vec<String>,
    pub counts: Vec<Vec<usize>>,
}

/// The figures `gdmi evaluate --scenarios` reports. Rates are fractions in [0, 1].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScenarioMetrics {
    pub scenarios: usize,
    /// Scenarios by number of faults: 0, 1, 2, 3.
    pub by_fault_count: [usize; 4],
    /// Scenarios whose true symptoms could not be simulated (left out of every figure).
    pub plant_failures: usize,
    /// Faulty scenarios reported as detected.
    pub detection_rate: f64,
    /// Healthy scenarios reported as detected.
    pub false_alarm_rate: f64,
    /// Single faults whose top candidate is exactly the true cause.
    pub top1_single: f64,
    /// ... or a single cause of the true cause's ambiguity group.
    pub top1_single_group: f64,
    /// Double faults whose true pair is among the top three candidates.
    pub top3_double: f64,
    /// ... up to exchanging causes within their ambiguity groups.
    pub top3_double_group: f64,
    /// Mean weight the diagnoses give the true fault set (0 when it is not a candidate).
    pub true_weight_mean: f64,
    /// Mean natural log of that weight (floored at [`LOG_WEIGHT_FLOOR`]): the log score,
    /// a proper scoring rule — unlike the mean weight, which a diagnoser raises by
    /// piling its weight on its favourite, this one is best for the honest posterior.
    pub true_log_weight_mean: f64,
    /// RMSE of the top candidate's cause values over all scenarios, % of each cause's
    /// range, by cause name, and over all causes (`overall`).
    pub rmse_pct: Vec<(String, f64)>,
    pub rmse_pct_overall: f64,
    /// The overall RMSE among scenarios of 0, 1, 2 and 3 faults.
    pub rmse_pct_by_fault_count: [f64; 4],
    /// A separate figure, not the RMSE above: the same RMSE with each ambiguity group the
    /// diagnosis reports scored as a group — only the error in the combination the
    /// symptoms show is counted ([`observable_error`]). On the three-tank, the
    /// `{leak2, clog20}` pair, of which only `leak2 − 0.6·clog20` shows.
    pub rmse_pct_grouped_overall: f64,
    pub rmse_pct_grouped_by_fault_count: [f64; 4],
    /// Plant calls of the training that made the diagnoser.
    pub training_calls: usize,
    pub plant_calls_per_diagnosis: Spread,
    pub latency_ms: Latency,
    pub confusion: Confusion,
    /// The model's ambiguity groups, by cause name.
    pub ambiguity_groups: Vec<Vec<String>>,
}

/// Each cause's ambiguity group, named by its first cause (a cause in none is its own).
pub(crate) fn group_of(model: &crate::DiagnosisModel, causes: usize) -> Vec<usize> {
    let mut group_of: Vec<usize> = (0..causes).collect();
    for g in &model.groups {
        for &i in g {
            group_of[i] = g[0];
        }
    }
    group_of
}

/// A fault set up to exchanging causes within their ambiguity groups.
pub(crate) fn grouped(group_of: &[usize], set: &[usize]) -> Vec<usize> {
    let mut g: Vec<usize> = set.iter().map(|&i| group_of[i]).collect();
    g.sort_unstable();
    g
}

/// The figures of [`evaluate_scenarios`] over the scenarios `runs` ([`run_scenarios`]).
pub fn summarise(
    problem: &Problem,
    diagnoser: &Diagnoser,
    runs: &[ScenarioRun],
) -> ScenarioMetrics {
    let causes = problem.actions.components();
    let nc = causes.len();
    let model = diagnoser.model();
    let group_of = group_of(model, nc);
    let grouped = |s: &[usize]| grouped(&group_of, s);
    let mut by_count = [0usize; 4];
    let (mut faulty, mut detected, mut healthy, mut alarms) = (0, 0, 0, 0);
    let (mut singles, mut top1, mut top1g) = (0, 0, 0);
    let (mut doubles, mut top3, mut top3g) = (0, 0, 0);
    let mut true_weight = 0.0;
    let mut true_log_weight = 0.0;
    let mut sq = vec![0.0; nc];
    let mut sq_by_count = [0.0; 4];
    let mut sq_grouped_by_count = [0.0; 4];
    let mut diagnosed_by_count = [0usize; 4];
    let mut calls = vec![];
    let mut latency = vec![];
    let mut counts = vec![vec![0usize; nc + 1]; nc + 1];
    let mut failures = 0;
    let mut diagnosed = 0;
    for (s, run) in runs {
        by_count[s.faulty.len().min(3)] += 1;
        let Some((d, ms)) = run else {
            failures += 1;
            continue;
        };
        diagnosed += 1;
        diagnosed_by_count[s.faulty.len().min(3)] += 1;
        calls.push(d.plant_calls as f64);
        latency.push(*ms);
        if s.faulty.is_empty() {
            healthy += 1;
            alarms += usize::from(d.detected);
        } else {
            faulty += 1;
            detected += usize::from(d.detected);
        }
        let sets: Vec<&[usize]> = d.candidates.iter().map(|c| c.faulty.as_slice()).collect();
        let w = true_set_weight(s, d);
        true_weight += w;
        true_log_weight += w.max(LOG_WEIGHT_FLOOR).ln();
        match s.faulty.len() {
            1 => {
                singles += 1;
                let top = sets.first().copied().unwrap_or(&[]);
                top1 += usize::from(top == s.faulty.as_slice());
                top1g += usize::from(top.len() == 1 && group_of[top[0]] == group_of[s.faulty[0]]);
            }
            2 => {
                doubles += 1;
                top3 += usize::from(sets.iter().take(3).any(|t| *t == s.faulty.as_slice()));
                let want = grouped(&s.faulty);
                top3g += usize::from(sets.iter().take(3).any(|t| grouped(t) == want));
            }
            _ => {}
        }
        if s.faulty.len() <= 1 {
            let row = s.faulty.first().map_or(0, |&i| i + 1);
            let col = d.top_cause().map_or(0, |i| i + 1);
            counts[row][col] += 1;
        }
        if let Some(mut e) = top_error(causes, s, d) {
            for (i, e) in e.iter().enumerate() {
                sq[i] += e * e;
                sq_by_count[s.faulty.len().min(3)] += e * e;
            }
            observable_error(causes, d, &mut e);
            sq_grouped_by_count[s.faulty.len().min(3)] += e.iter().map(|e| e * e).sum::<f64>();
        }
    }
    let rate = |a: usize, b: usize| {
        if b == 0 {
            f64::NAN
        } else {
            a as f64 / b as f64
        }
    };
    let rmse: Vec<(String, f64)> = causes
        .iter()
        .zip(&sq)
        .map(|(c, s)| (c.name.clone(), 100.0 * (s / diagnosed.max(1) as f64).sqrt()))
        .collect();
    let overall = 100.0 * (sq.iter().sum::<f64>() / (diagnosed.max(1) * nc) as f64).sqrt();
    calls.sort_by(f64::total_cmp);
    latency.sort_by(f64::total_cmp);
    let mut labels = vec!["nominal".to_string()];
    labels.extend(causes.iter().map(|c| c.name.clone()));
    ScenarioMetrics {
        scenarios: runs.len(),
        by_fault_count: by_count,
        plant_failures: failures,
        detection_rate: rate(detected, faulty),
        false_alarm_rate: rate(alarms, healthy),
        top1_single: rate(top1, singles),
        top1_single_group: rate(top1g, singles),
        top3_double: rate(top3, doubles),
        top3_double_group: rate(top3g, doubles),
        true_weight_mean: if diagnosed == 0 {
            f64::NAN
        } else {
            true_weight / diagnosed as f64
        },
        true_log_weight_mean: if diagnosed == 0 {
            f64::NAN
        } else {
            true_log_weight / diagnosed as f64
        },
        rmse_pct: rmse,
        rmse_pct_overall: overall,
        rmse_pct_by_fault_count: std::array::from_fn(|k| {
            100.0 * (sq_by_count[k] / (diagnosed_by_count[k].max(1) * nc) as f64).sqrt()
        }),
        rmse_pct_grouped_overall: 100.0
            * (sq_grouped_by_count.iter().sum::<f64>() / (diagnosed.max(1) * nc) as f64).sqrt(),
        rmse_pct_grouped_by_fault_count: std::array::from_fn(|k| {
            100.0 * (sq_grouped_by_count[k] / (diagnosed_by_count[k].max(1) * nc) as f64).sqrt()
        }),
        training_calls: model.training_calls,
        plant_calls_per_diagnosis: Spread {
            median: quantile(&calls, 0.5),
            p99: quantile(&calls, 0.99),
        },
        latency_ms: Latency {
            p50: quantile(&latency, 0.5),
            p99: quantile(&latency, 0.99),
        },
        confusion: Confusion { labels, counts },
        ambiguity_groups: model
            .groups
            .iter()
            .map(|g| g.iter().map(|&i| causes[i].name.clone()).collect())
            .collect(),
    }
}
