//! Amortized training of a diagnoser on simulated fault scenarios — the GDMI idea applied
//! to diagnosis: the faults that were simulated would be the right answer if their
//! symptoms had been observed. Every pair is learned under fresh measurement noise, so
//! the net learns to read noisy symptoms.

mod ambiguity;
mod check;
mod fit;
mod settings;

pub use check::InvalidField;
pub(crate) use fit::softmax;
pub use settings::{BudgetTooSmall, DiagnosisSettings, DEFAULT_TRAINING_CALLS};

use super::noise::NoiseModel;
use super::scenario::{self, Scenario, FAULT_COUNT_PRIOR};
use super::simulate::Simulator;
use ambiguity::ambiguity_groups;
use fit::fit;
use gdmi_core::learner::InverseModel;
use gdmi_core::mlp::{Activation, Mlp, MlpConfig};
use gdmi_core::problem::Problem;
use gdmi_core::rng::stream;
use gdmi_plant::PlantError;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// The most fault hypotheses (classes) a diagnoser's net tells apart.
const MAX_CLASSES: usize = 2000;

/// Stream of the training scenarios of a seed (scenario `i` uses `stream(seed ^ SALT, i)`),
/// apart from the evaluation's scenarios, which use `stream(seed, i)`.
const TRAINING_SALT: u64 = 0xD1A6_0000_7EA1_0001;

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

impl DiagnosisModel {
    /// Whether the diagnoser learned from enough of its scenarios to be worth keeping:
    /// at least half of them simulated. The scenarios a plant fails on are not a random
    /// share (a solver that fails on large leaks, say), so a diagnoser that learned from
    /// fewer would be blind to the faults it most needs to know.
    pub fn learned_enough(&self) -> bool {
        learned_enough(self.settings.scenarios, self.plant_failures)
    }
}

/// [`DiagnosisModel::learned_enough`] of `scenarios` of which `failures` failed.
pub(crate) fn learned_enough(scenarios: usize, failures: usize) -> bool {
    failures < scenarios && 2 * (scenarios - failures) >= scenarios
}

/// The most faults at once a diagnoser of `causes` causes tells apart (its classes are
/// every set of up to this many faults, 2000 classes at most).
pub fn max_faults(causes: usize) -> usize {
    scenario::max_faults_within(causes, MAX_CLASSES)
}

/// The net of a diagnoser of `causes` causes and `symptoms` symptoms trained with
/// `settings`: the symptoms in; a regression output per cause and a class output per
/// fault hypothesis out.
pub fn net_config(symptoms: usize, causes: usize, settings: &DiagnosisSettings) -> MlpConfig {
    MlpConfig {
        inputs: symptoms,
        outputs: causes + scenario::hypotheses(causes, max_faults(causes)).len(),
        hidden: settings.hidden.clone(),
        hidden_activation: Activation::Tanh,
        output_activation: Activation::Linear,
        init_scale: 1.0,
    }
}

/// Why no diagnoser could be trained.
#[derive(Debug, thiserror::Error)]
pub enum TrainError {
    /// No plant could be built (a missing FMU, a command that does not start).
    #[error("cannot build the plant: {0}")]
    Build(PlantError),
    /// The healthy machine's simulation failed: there is nothing to compare symptoms to.
    #[error("the plant failed on the healthy machine: {0}")]
    Healthy(PlantError),
}

/// A simulated scenario: the causes and their noise-free symptoms.
type Simulated = (Scenario, Vec<f64>);

/// Simulates the training scenarios of `seed` and trains a diagnoser on them. Fails only
/// when no plant can be built or the healthy machine cannot be simulated; scenarios whose
/// simulation failed are counted in `plant_failures` (see
/// [`DiagnosisModel::learned_enough`]).
pub fn train_diagnoser(
    problem: &Problem,
    noise: &NoiseModel,
    settings: &DiagnosisSettings,
    seed: u64,
) -> Result<DiagnosisModel, TrainError> {
    train_diagnoser_showing(problem, noise, settings, seed, &|_| {})
}

/// How far a diagnoser's training has come, for a progress bar.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrainProgress {
    /// One more training scenario simulated (of `settings.scenarios`).
    Simulated,
    /// This many epochs of fitting done (of `settings.epochs`).
    Epochs(usize),
}

/// [`train_diagnoser`], telling `progress` how far it has come (from several threads
/// while the scenarios are simulated). The model does not depend on it.
pub fn train_diagnoser_showing(
    problem: &Problem,
    noise: &NoiseModel,
    settings: &DiagnosisSettings,
    seed: u64,
    progress: &(dyn Fn(TrainProgress) + Sync),
) -> Result<DiagnosisModel, TrainError> {
    let base = baseline(problem, noise, settings)?;
    let items: Vec<usize> = (0..settings.scenarios).collect();
    let simulated = simulate_training(problem, seed, &items, &|_, _| {
        progress(TrainProgress::Simulated)
    });
    Ok(fit_on(
        problem, noise, settings, seed, base, simulated, progress,
    ))
}

/// [`train_diagnoser_showing`] on training scenarios simulated before
/// ([`simulate_training`], perhaps in shards on other machines): `simulated[i]` is
/// scenario `i` of `seed`, all `settings.scenarios` of them. The healthy machine and the
/// sensitivity probes are simulated here. The model is the one training would make
/// from scratch, bit for bit.
pub fn train_on_simulated(
    problem: &Problem,
    noise: &NoiseModel,
    settings: &DiagnosisSettings,
    seed: u64,
    simulated: Vec<SimulatedScenario>,
    progress: &(dyn Fn(TrainProgress) + Sync),
) -> Result<DiagnosisModel, TrainError> {
    assert_eq!(
        simulated.len(),
        settings.scenarios,
        "every training scenario"
    );
    let base = baseline(problem, noise, settings)?;
    Ok(fit_on(
        problem, noise, settings, seed, base, simulated, progress,
    ))
}

/// One training scenario as simulated: its plant calls, and the scenario with its
/// noise-free symptoms (`None` when it could not be drawn feasible or simulated).
#[derive(Debug, Clone, PartialEq)]
pub struct SimulatedScenario {
    pub calls: usize,
    pub simulated: Option<(Scenario, Vec<f64>)>,
}

/// Simulates the training scenarios `items` of `seed` in parallel on the current rayon
/// pool (scenario `i` from its own stream, so the data set does not depend on the
/// number of threads or on which are simulated together), in the order of `items`;
/// `done` is called with each finished one.
pub fn simulate_training(
    problem: &Problem,
    seed: u64,
    items: &[usize],
    done: &(dyn Fn(usize, &SimulatedScenario) + Sync),
) -> Vec<SimulatedScenario> {
    let causes = problem.actions.components();
    items
        .par_iter()
        .map_init(
            || Simulator::new(problem).ok(),
            |sim, &i| {
                let mut rng = stream(seed ^ TRAINING_SALT, i as u64);
                let mut calls = 0;
                let simulated = sim.as_mut().and_then(|sim| {
                    let s = Scenario::sample_feasible(causes, sim.projector(), &mut rng).ok()?;
                    let y = sim.run(&s.causes, &mut calls).ok()?;
                    Some((s, y))
                });
                let s = SimulatedScenario { calls, simulated };
                done(i, &s);
                s
            },
        )
        .collect()
}

/// What training simulates besides its scenarios: the healthy machine, and each cause
/// alone at a quarter, half and all of its range (for the ambiguity groups).
struct Baseline {
    calls: usize,
    nominal: Vec<f64>,
    groups: Vec<Vec<usize>>,
}

fn baseline(
    problem: &Problem,
    noise: &NoiseModel,
    settings: &DiagnosisSettings,
) -> Result<Baseline, TrainError> {
    let causes = problem.actions.components();
    let mut sim = Simulator::new(problem).map_err(TrainError::Build)?;
    let mut calls = 0;
    let healthy = scenario::nominal(causes);
    let nominal = sim.run(&healthy, &mut calls).map_err(TrainError::Healthy)?;
    let mut probes = vec![vec![None; 3]; causes.len()];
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
    Ok(Baseline {
        calls,
        nominal,
        groups,
    })
}

/// Fits the diagnoser's net to the simulated scenarios.
fn fit_on(
    problem: &Problem,
    noise: &NoiseModel,
    settings: &DiagnosisSettings,
    seed: u64,
    base: Baseline,
    simulated: Vec<SimulatedScenario>,
    progress: &(dyn Fn(TrainProgress) + Sync),
) -> DiagnosisModel {
    let causes = problem.actions.components();
    let n = causes.len();
    let d = problem.goal_dim();
    let calls = base.calls + simulated.iter().map(|s| s.calls).sum::<usize>();
    let plant_failures = simulated.iter().filter(|s| s.simulated.is_none()).count();
    let data: Vec<Simulated> = simulated.into_iter().filter_map(|s| s.simulated).collect();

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

    let max_faults = max_faults(n);
    let classes = scenario::hypotheses(n, max_faults);
    let config = net_config(d, n, settings);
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
        &|e| progress(TrainProgress::Epochs(e)),
    );
    DiagnosisModel {
        net: config,
        params: net.params(),
        input_mean: mean,
        input_scale: scale,
        nominal: base.nominal,
        noise: noise.clone(),
        max_faults,
        threshold: NoiseModel::threshold(d, settings.false_alarm),
        groups: base.groups,
        settings: settings.clone(),
        training_calls: calls,
        plant_failures,
        seed,
    }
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
