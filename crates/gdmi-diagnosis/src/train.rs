//! Amortized training of a diagnoser on simulated fault scenarios — the GDMI idea applied
//! to diagnosis: the faults that were simulated would be the right answer if their
//! symptoms had been observed. Every pair is learned under fresh measurement noise, so
//! the net learns to read noisy symptoms.

use super::noise::NoiseModel;
use super::scenario::{self, Scenario, FAULT_COUNT_PRIOR};
use super::simulate::Simulator;
use gdmi_core::learner::InverseModel;
use gdmi_core::mlp::{Activation, Mlp, MlpConfig};
use gdmi_core::problem::Problem;
use gdmi_core::rng::{stream, Rng};
use gdmi_plant::PlantError;
use rand::seq::SliceRandom;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The most fault hypotheses (classes) a diagnoser's net tells apart.
const MAX_CLASSES: usize = 2000;

/// Stream of the training scenarios of a seed (scenario `i` uses `stream(seed ^ SALT, i)`),
/// apart from the evaluation's scenarios, which use `stream(seed, i)`.
const TRAINING_SALT: u64 = 0xD1A6_0000_7EA1_0001;

/// How a diagnoser is trained and how it reports.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DiagnosisSettings {
    /// Simulated fault scenarios to learn from (plant calls; the healthy machine and the
    /// sensitivity probes add `1 + 3·causes` more).
    pub scenarios: usize,
    /// Passes over the scenarios, each under a fresh draw of the noise.
    pub epochs: usize,
    /// Pairs per Adam step.
    pub batch: usize,
    /// Adam's step size.
    pub learning_rate: f64,
    /// Hidden layers of the diagnoser's net.
    pub hidden: Vec<usize>,
    /// Probability that healthy symptoms are reported as a detected fault.
    pub false_alarm: f64,
    /// Candidates reported per diagnosis.
    pub candidates: usize,
    /// Two causes form an ambiguity group when, at half their range, the symptoms of one
    /// lie within this many noise standard deviations of those of the other at some
    /// magnitude.
    pub ambiguity: f64,
}

impl Default for DiagnosisSettings {
    fn default() -> Self {
        DiagnosisSettings {
            scenarios: 9_000,
            epochs: 60,
            batch: 32,
            learning_rate: 1e-3,
            hidden: vec![64, 64],
            false_alarm: 0.01,
            candidates: 5,
            ambiguity: 3.0,
        }
    }
}

/// The training budget [plant calls] when the user gives none (`gdmi diagnose` and
/// `gdmi evaluate --scenarios` without a model).
pub const DEFAULT_TRAINING_CALLS: usize = 10_000;

/// A training budget that leaves no plant call for a fault scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("a budget of {calls} plant calls leaves no fault scenario to train on: the healthy machine and the sensitivity probes take {overhead}")]
pub struct BudgetTooSmall {
    pub calls: usize,
    pub overhead: usize,
}

impl DiagnosisSettings {
    /// Plant calls training spends besides the scenarios on a machine of `causes`
    /// causes: the healthy machine and three sensitivity probes per cause.
    pub fn overhead(causes: usize) -> usize {
        1 + 3 * causes
    }

    /// These settings with no more scenarios than a budget of `calls` plant calls pays
    /// for on a machine of `causes` causes.
    pub fn within_budget(&self, calls: usize, causes: usize) -> Result<Self, BudgetTooSmall> {
        let overhead = Self::overhead(causes);
        if calls <= overhead {
            return Err(BudgetTooSmall { calls, overhead });
        }
        Ok(DiagnosisSettings {
            scenarios: self.scenarios.min(calls - overhead),
            ..self.clone()
        })
    }
}

/// A trained diagnoser: everything `diagnose` needs besides the plant, saved in model
/// files. Causes are the problem's action components, symptoms its goal components.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DiagnosisModel {
    pub net: MlpConfig,
    pub params: Vec<f64>,
    /// Inputs are `(symptom − input_mean) / input_scale`.
    pub input_mean: Vec<f64>,
    pub input_scale: Vec<f64>,
    /// The healthy machine's symptoms (noise-free).
    pub nominal: Vec<f64>,
    pub noise: NoiseModel,
    /// The net tells apart the healthy machine and every set of up to this many faults
    /// ([`scenario::hypotheses`]).
    pub max_faults: usize,
    /// χ² threshold of the detection test.
    pub threshold: f64,
    /// Causes the symptoms cannot tell apart (groups of two or more, by cause index).
    pub groups: Vec<Vec<usize>>,
    pub settings: DiagnosisSettings,
    /// Plant calls training made (scenarios, the healthy machine, sensitivity probes).
    pub training_calls: usize,
    /// Scenarios whose simulation failed (not learned from).
    pub plant_failures: usize,
    pub seed: u64,
}

/// A simulated scenario: the causes and their noise-free symptoms.
type Simulated = (Scenario, Vec<f64>);

/// Simulates the training scenarios of `seed` and trains a diagnoser on them. Fails only
/// when no plant can be built or the healthy machine cannot be simulated.
pub fn train_diagnoser(
    problem: &Problem,
    noise: &NoiseModel,
    settings: &DiagnosisSettings,
    seed: u64,
) -> Result<DiagnosisModel, PlantError> {
    let causes = problem.actions.components();
    let n = causes.len();
    let d = problem.goal_dim();
    let mut sim = Simulator::new(problem)?;
    let mut calls = 0;
    let healthy = scenario::nominal(causes);
    let nominal = sim.run(&healthy, &mut calls)?;

    // Sensitivities: each cause alone at a quarter, half and all of its range.
    let mut probes = vec![vec![None; 3]; n];
    for (i, c) in causes.iter().enumerate() {
        let h = healthy[i];
        let end = if c.hi > h { c.hi } else { c.lo };
        for (k, m) in [0.25, 0.5, 1.0].into_iter().enumerate() {
            let mut x = healthy.clone();
            x[i] = h + m * (end - h);
            probes[i][k] = sim.run(&x, &mut calls).ok();
        }
    }
    let groups = ambiguity_groups(&nominal, &probes, noise, settings.ambiguity);

    // The scenarios, simulated in parallel; scenario i from its own stream, so the data
    // set does not depend on the number of threads.
    let simulated: Vec<(usize, Option<Simulated>)> = (0..settings.scenarios)
        .into_par_iter()
        .map_init(
            || Simulator::new(problem).ok(),
            |sim, i| {
                let mut rng = stream(seed ^ TRAINING_SALT, i as u64);
                let mut c = 0;
                let sim = sim.as_mut();
                let y = sim.and_then(|sim| {
                    let s = Scenario::sample_feasible(causes, sim.projector(), &mut rng).ok()?;
                    let y = sim.run(&s.causes, &mut c).ok()?;
                    Some((s, y))
                });
                (c, y)
            },
        )
        .collect();
    calls += simulated.iter().map(|(c, _)| c).sum::<usize>();
    let plant_failures = simulated.iter().filter(|(_, s)| s.is_none()).count();
    let data: Vec<Simulated> = simulated.into_iter().filter_map(|(_, s)| s).collect();

    // Inputs standardised over the noisy training symptoms.
    let mut mean = vec![0.0; d];
    let mut var = vec![0.0; d];
    for (_, y) in &data {
        for j in 0..d {
            mean[j] += y[j];
        }
    }
    let count = data.len().max(1) as f64;
    mean.iter_mut().for_each(|m| *m /= count);
    for (_, y) in &data {
        for j in 0..d {
            var[j] += (y[j] - mean[j]).powi(2);
        }
    }
    let scale: Vec<f64> = (0..d)
        .map(|j| (var[j] / count + noise.std[j].powi(2)).sqrt().max(1e-12))
        .collect();

    let max_faults = scenario::max_faults_within(n, MAX_CLASSES);
    let classes = scenario::hypotheses(n, max_faults);
    let config = MlpConfig {
        inputs: d,
        outputs: n + classes.len(),
        hidden: settings.hidden.clone(),
        hidden_activation: Activation::Tanh,
        output_activation: Activation::Linear,
        init_scale: 1.0,
    };
    let mut rng = stream(seed ^ TRAINING_SALT, u64::MAX);
    let mut net = Mlp::new(&config, &mut rng);
    let targets: Vec<(Vec<f64>, usize)> = data
        .iter()
        .map(|(s, _)| target(causes, &classes, s))
        .collect();
    fit(
        &mut net,
        &data,
        &targets,
        noise,
        (&mean, &scale),
        settings,
        &mut rng,
    );
    Ok(DiagnosisModel {
        net: config,
        params: net.params(),
        input_mean: mean,
        input_scale: scale,
        nominal,
        noise: noise.clone(),
        max_faults,
        threshold: NoiseModel::threshold(d, settings.false_alarm),
        groups,
        settings: settings.clone(),
        training_calls: calls,
        plant_failures,
        seed,
    })
}

/// What the net learns for a scenario: each cause's signed fraction of its range
/// (regression outputs), and the scenario's fault set among `classes` (a softmax over
/// the class outputs). A scenario with more faults than the classes hold (none with the
/// default mix) is learned as its first `max_faults` faults.
fn target(
    causes: &[gdmi_core::Component],
    classes: &[Vec<usize>],
    s: &Scenario,
) -> (Vec<f64>, usize) {
    let t: Vec<f64> = causes
        .iter()
        .zip(&s.causes)
        .map(|(c, &v)| scenario::fraction(c, v))
        .collect();
    let k = classes.last().map_or(0, Vec::len);
    let set = &s.faulty[..s.faulty.len().min(k)];
    let class = classes.iter().position(|c| c == set).unwrap_or(0);
    (t, class)
}

/// Softmax of `logits`, in place.
pub(crate) fn softmax(logits: &mut [f64]) {
    let top = logits.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let mut total = 0.0;
    for l in logits.iter_mut() {
        *l = (*l - top).exp();
        total += *l;
    }
    logits.iter_mut().for_each(|l| *l /= total);
}

/// Minibatch Adam on noise-augmented pairs: squared error on the magnitudes, cross-entropy
/// on the fault set. (The net's loss is ½‖out − target‖²; a target of `out − (p − y)` on
/// the class outputs makes its gradient there `p − y`, cross-entropy's.)
fn fit(
    net: &mut Mlp,
    data: &[(Scenario, Vec<f64>)],
    targets: &[(Vec<f64>, usize)],
    noise: &NoiseModel,
    (mean, scale): (&[f64], &[f64]),
    settings: &DiagnosisSettings,
    rng: &mut Rng,
) {
    if data.is_empty() {
        return;
    }
    let (b1, b2, eps): (f64, f64, f64) = (0.9, 0.999, 1e-8);
    let mut params = net.params();
    let mut m = vec![0.0; params.len()];
    let mut v = vec![0.0; params.len()];
    let mut grad = vec![0.0; params.len()];
    let mut order: Vec<usize> = (0..data.len()).collect();
    let mut input = vec![0.0; mean.len()];
    let n = targets.first().map_or(0, |t| t.0.len());
    let mut out = vec![0.0; net.config().outputs];
    let mut want = vec![0.0; out.len()];
    let mut t: i32 = 0;
    let batch = settings.batch.max(1);
    for epoch in 0..settings.epochs {
        order.shuffle(rng);
        // The step size decays over the last third of the epochs.
        let decay = if 3 * epoch >= 2 * settings.epochs {
            0.1_f64.powf((3.0 * epoch as f64 / settings.epochs as f64) - 2.0)
        } else {
            1.0
        };
        let lr = settings.learning_rate * decay;
        for chunk in order.chunks(batch) {
            grad.iter_mut().for_each(|g| *g = 0.0);
            for &k in chunk {
                let mut y = data[k].1.clone();
                noise.perturb(&mut y, rng);
                for j in 0..y.len() {
                    input[j] = (y[j] - mean[j]) / scale[j];
                }
                net.predict(&input, &mut out);
                let (t, class) = &targets[k];
                want[..n].copy_from_slice(t);
                let mut p = out[n..].to_vec();
                softmax(&mut p);
                for (c, w) in want[n..].iter_mut().enumerate() {
                    let y = if c == *class { 1.0 } else { 0.0 };
                    *w = out[n + c] - (p[c] - y);
                }
                let g = net.gradient(&input, &want);
                grad.iter_mut().zip(&g).for_each(|(a, b)| *a += b);
            }
            t += 1;
            let inv = 1.0 / chunk.len() as f64;
            let (c1, c2) = (1.0 - b1.powi(t), 1.0 - b2.powi(t));
            for i in 0..params.len() {
                let g = grad[i] * inv;
                m[i] = b1 * m[i] + (1.0 - b1) * g;
                v[i] = b2 * v[i] + (1.0 - b2) * g * g;
                params[i] -= lr * (m[i] / c1) / ((v[i] / c2).sqrt() + eps);
            }
            net.set_params(&params);
        }
    }
}

/// Groups of causes whose symptoms the noise blurs into each other: `i` and `j` are
/// linked when the symptoms of each at half its range lie within `within` noise
/// standard deviations of the other's symptom curve (healthy, then a quarter, half and
/// all of its range, joined by segments). Linked causes are grouped transitively.
fn ambiguity_groups(
    nominal: &[f64],
    probes: &[Vec<Option<Vec<f64>>>],
    noise: &NoiseModel,
    within: f64,
) -> Vec<Vec<usize>> {
    let n = probes.len();
    let scaled = |y: &[f64]| -> Vec<f64> {
        y.iter()
            .zip(nominal)
            .zip(&noise.std)
            .map(|((a, b), s)| (a - b) / s)
            .collect()
    };
    let curve = |i: usize| -> Option<Vec<Vec<f64>>> {
        let mut pts = vec![vec![0.0; nominal.len()]];
        for p in &probes[i] {
            pts.push(scaled(p.as_ref()?));
        }
        Some(pts)
    };
    let curves: Vec<Option<Vec<Vec<f64>>>> = (0..n).map(curve).collect();
    let close = |i: usize, j: usize| -> bool {
        let (Some(a), Some(b)) = (&curves[i], &curves[j]) else {
            return false;
        };
        distance_to_polyline(&a[2], b) < within && distance_to_polyline(&b[2], a) < within
    };
    let mut group: Vec<usize> = (0..n).collect();
    for i in 0..n {
        for j in i + 1..n {
            if close(i, j) {
                let (gi, gj) = (group[i], group[j]);
                group.iter_mut().filter(|g| **g == gj).for_each(|g| *g = gi);
            }
        }
    }
    let mut groups: Vec<Vec<usize>> = vec![];
    for i in 0..n {
        let members: Vec<usize> = (0..n).filter(|&k| group[k] == i).collect();
        if members.len() > 1 {
            groups.push(members);
        }
    }
    groups
}

fn distance_to_polyline(p: &[f64], line: &[Vec<f64>]) -> f64 {
    line.windows(2)
        .map(|w| {
            let (a, b) = (&w[0], &w[1]);
            let ab: f64 = a.iter().zip(b).map(|(x, y)| (y - x).powi(2)).sum();
            let t = if ab > 0.0 {
                let ap: f64 = a
                    .iter()
                    .zip(b)
                    .zip(p)
                    .map(|((x, y), z)| (z - x) * (y - x))
                    .sum();
                (ap / ab).clamp(0.0, 1.0)
            } else {
                0.0
            };
            a.iter()
                .zip(b)
                .zip(p)
                .map(|((x, y), z)| (z - (x + t * (y - x))).powi(2))
                .sum::<f64>()
                .sqrt()
        })
        .fold(f64::INFINITY, f64::min)
}

/// The prior of a hypothesis with `k` faulty causes out of `n`: the scenario mix's
/// probability of `k` faults, shared evenly among the `C(n, k)` sets of that size.
pub(crate) fn log_prior(k: usize, n: usize) -> f64 {
    let p = FAULT_COUNT_PRIOR.get(k).copied().unwrap_or(1e-3);
    let mut ln_choose = 0.0;
    for i in 0..k.min(n) {
        ln_choose += ((n - i) as f64).ln() - ((i + 1) as f64).ln();
    }
    p.ln() - ln_choose
}
