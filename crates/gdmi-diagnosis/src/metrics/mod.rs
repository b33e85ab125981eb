//! `evaluate --scenarios`: how well a diagnoser does on sampled fault scenarios with
//! noisy symptoms — detection, isolation, magnitudes, cost and latency.

use super::diagnose::{Diagnoser, Diagnosis};
use super::scenario::{self, fraction, Scenario};
use super::simulate::Simulator;
use gdmi_core::encoding::Component;
use gdmi_core::problem::Problem;
use gdmi_core::rng::stream;
use gdmi_core::stats::quantile;
use rayon::prelude::*;
use serde::Serialize;
use std::time::Instant;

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

/// One scenario of an evaluation and what its diagnosis found (the rows of
/// `gdmi evaluate --scenario-csv`, columns in this order). The diagnosis's fields are
/// `None` when the scenario's symptoms could not be simulated, the top candidate's when
/// there is none.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ScenarioRecord {
    /// The scenario's index (its stream of the seed).
    pub scenario: usize,
    /// The true fault set: cause names joined by `+`, empty for the healthy machine.
    pub faults: String,
    pub detected: Option<bool>,
    /// The top candidate's fault set, as `faults`.
    pub top: Option<String>,
    pub top_weight: Option<f64>,
    /// The top candidate's χ² residual.
    pub top_residual: Option<f64>,
    /// The weight the diagnosis gives the true fault set.
    pub true_weight: Option<f64>,
    pub plant_calls: Option<usize>,
    /// Wall time of the diagnosis.
    pub latency_ms: Option<f64>,
    /// The top candidate's magnitude error: RMSE over the causes, % of their ranges.
    pub error_pct: Option<f64>,
    /// Each cause's true value and the top candidate's (physical units).
    #[serde(flatten)]
    pub causes: CauseValues,
}

/// Causes by name: the true value and the top candidate's, serialized as the entries
/// `name` and `name_top`.
#[derive(Debug, Clone, PartialEq)]
pub struct CauseValues(pub Vec<(String, f64, Option<f64>)>);

impl Serialize for CauseValues {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let mut m = s.serialize_map(Some(2 * self.0.len()))?;
        for (name, value, top) in &self.0 {
            m.serialize_entry(name, value)?;
            m.serialize_entry(&format!("{name}_top"), top)?;
        }
        m.end()
    }
}

/// The [`ScenarioRecord`]s of `runs` (scenario `i` is `runs[i]`) on the causes `causes`.
pub fn scenario_records(causes: &[Component], runs: &[ScenarioRun]) -> Vec<ScenarioRecord> {
    let names = |set: &[usize]| {
        let names: Vec<&str> = set.iter().map(|&i| causes[i].name.as_str()).collect();
        names.join("+")
    };
    let rmse = |e: Vec<f64>| {
        let sq: f64 = e.iter().map(|e| e * e).sum();
        100.0 * (sq / causes.len() as f64).sqrt()
    };
    let record = |(i, (s, run)): (usize, &ScenarioRun)| {
        let d = run.as_ref().map(|(d, _)| d);
        let top = d.and_then(|d| d.candidates.first());
        let values = causes.iter().zip(&s.causes).enumerate();
        ScenarioRecord {
            scenario: i,
            faults: names(&s.faulty),
            detected: d.map(|d| d.detected),
            top: d.map(|_| top.map_or(String::new(), |t| names(&t.faulty))),
            top_weight: top.map(|t| t.weight),
            top_residual: top.map(|t| t.residual),
            true_weight: d.map(|d| true_set_weight(s, d)),
            plant_calls: d.map(|d| d.plant_calls),
            latency_ms: run.as_ref().map(|(_, ms)| *ms),
            error_pct: d.and_then(|d| top_error(causes, s, d)).map(rmse),
            causes: CauseValues(
                values
                    .map(|(k, (c, v))| (c.name.clone(), *v, top.map(|t| t.causes[k])))
                    .collect(),
            ),
        }
    };
    runs.iter().enumerate().map(record).collect()
}

/// Diagnoses `n` sampled scenarios of `seed` (scenario `i` from `stream(seed, i)`, in
/// parallel on the current rayon pool: results do not depend on the number of threads,
/// latencies aside). Each scenario's true symptoms are one plant call (not counted as a
/// diagnosis call), then noise from the model's noise model; with `refine_calls > 0` each
/// diagnosis may spend that many plant calls refining.
pub fn evaluate_scenarios(
    problem: &Problem,
    diagnoser: &Diagnoser,
    n: usize,
    seed: u64,
    refine_calls: usize,
    done: &(dyn Fn() + Sync),
) -> ScenarioMetrics {
    let runs = run_scenarios(problem, diagnoser, n, seed, refine_calls, done);
    summarise(problem, diagnoser, &runs)
}

/// One sampled scenario and what the diagnoser made of it, with the diagnosis's wall
/// time [ms]; no diagnosis when the scenario's symptoms could not be simulated.
pub type ScenarioRun = (Scenario, Option<(Diagnosis, f64)>);

/// The scenarios of [`evaluate_scenarios`] one by one, in order, before they are summed
/// up ([`summarise`]).
pub fn run_scenarios(
    problem: &Problem,
    diagnoser: &Diagnoser,
    n: usize,
    seed: u64,
    refine_calls: usize,
    done: &(dyn Fn() + Sync),
) -> Vec<ScenarioRun> {
    let causes = problem.actions.components();
    (0..n)
        .into_par_iter()
        .map_init(
            || {
                let diag = diagnoser.clone().constrained(problem.projector.clone());
                (Simulator::new(problem).ok(), diag)
            },
            |(sim, diag), i| {
                let mut rng = stream(seed, i as u64);
                let Some(sim) = sim.as_mut() else {
                    return (Scenario::sample(causes, &mut rng), None);
                };
                // A scenario that cannot be drawn feasible is a failed sample.
                let s = match Scenario::sample_feasible(causes, sim.projector(), &mut rng) {
                    Ok(s) => s,
                    Err(_) => {
                        done();
                        let healthy = scenario::nominal(causes);
                        let s = Scenario {
                            causes: healthy,
                            faulty: vec![],
                        };
                        return (s, None);
                    }
                };
                let mut calls = 0;
                let Ok(mut y) = sim.run(&s.causes, &mut calls) else {
                    done();
                    return (s, None);
                };
                diag.model().noise.perturb(&mut y, &mut rng);
                let start = Instant::now();
                let d = if refine_calls > 0 {
                    diag.diagnose(&y, Some((sim, refine_calls)))
                } else {
                    diag.diagnose(&y, None)
                };
                let ms = start.elapsed().as_secs_f64() * 1e3;
                done();
                (s, Some((d, ms)))
            },
        )
        .collect()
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
    let mut group_of: Vec<usize> = (0..nc).collect();
    for g in &model.groups {
        for &i in g {
            group_of[i] = g[0];
        }
    }
    let grouped = |s: &[usize]| {
        let mut g: Vec<usize> = s.iter().map(|&i| group_of[i]).collect();
        g.sort_unstable();
        g
    };
    let mut by_count = [0usize; 4];
    let (mut faulty, mut detected, mut healthy, mut alarms) = (0, 0, 0, 0);
    let (mut singles, mut top1, mut top1g) = (0, 0, 0);
    let (mut doubles, mut top3, mut top3g) = (0, 0, 0);
    let mut true_weight = 0.0;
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
        true_weight += true_set_weight(s, d);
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

/// The top candidate's error on each cause of scenario `s` (signed range fractions,
/// the unit of `rmse_pct`); `None` when the diagnosis has no candidate.
pub fn top_error(causes: &[Component], s: &Scenario, d: &Diagnosis) -> Option<Vec<f64>> {
    let top = d.candidates.first()?;
    Some(
        causes
            .iter()
            .enumerate()
            .map(|(i, c)| fraction(c, top.causes[i]) - fraction(c, s.causes[i]))
            .collect(),
    )
}

/// The weight diagnosis `d` gives the true fault set of `s` (0 when it is not a
/// candidate).
pub fn true_set_weight(s: &Scenario, d: &Diagnosis) -> f64 {
    d.candidates
        .iter()
        .find(|c| c.faulty == s.faulty)
        .map_or(0.0, |c| c.weight)
}

/// Scores the ambiguity groups of `d` as groups: `e` (the top candidate's error, signed
/// range fractions) loses its component along each direction the symptoms cannot see —
/// the difference between the top candidate and another candidate that fits as well (χ²
/// within 1) and differs from it only by causes of one reported group. What is left is
/// the error in the observable combination (on the three-tank, `leak2 − 0.6·clog20`).
pub fn observable_error(causes: &[Component], d: &Diagnosis, e: &mut [f64]) {
    let Some(top) = d.candidates.first() else {
        return;
    };
    let frac =
        |v: &[f64]| -> Vec<f64> { causes.iter().zip(v).map(|(c, &x)| fraction(c, x)).collect() };
    let at = frac(&top.causes);
    for g in &d.ambiguity_groups {
        let alike = d.candidates.iter().skip(1).find(|c| {
            c.residual <= top.residual + 1.0
                && c.faulty
                    .iter()
                    .filter(|i| !top.faulty.contains(i))
                    .chain(top.faulty.iter().filter(|i| !c.faulty.contains(i)))
                    .all(|i| g.contains(i))
        });
        let Some(other) = alike else { continue };
        let dir: Vec<f64> = frac(&other.causes)
            .iter()
            .zip(&at)
            .map(|(a, b)| a - b)
            .collect();
        let norm2: f64 = dir.iter().map(|x| x * x).sum();
        if norm2 < 1e-12 {
            continue;
        }
        let along: f64 = e.iter().zip(&dir).map(|(a, b)| a * b).sum::<f64>() / norm2;
        for (e, d) in e.iter_mut().zip(&dir) {
            *e -= along * d;
        }
    }
}
