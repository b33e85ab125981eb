//! Running an evaluation's scenarios: sampling each fault scenario from its own stream,
//! simulating its noisy symptoms and timing the diagnosis, in parallel.

use super::{summarise, ScenarioMetrics};
use crate::diagnose::{Diagnoser, Diagnosis};
use crate::scenario::{self, Scenario};
use crate::simulate::Simulator;
use crate::threshold::DetectionLimits;
use gdmi_core::problem::Problem;
use gdmi_core::rng::stream;
use rayon::prelude::*;
use std::time::Instant;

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
    let runs = run_scenarios(problem, diagnoser, n, seed, refine_calls, Prior::Mix, done);
    summarise(problem, diagnoser, &runs)
}

/// One sampled scenario and what the diagnoser made of it, with the diagnosis's wall
/// time [ms]; no diagnosis when the scenario's symptoms could not be simulated.
pub type ScenarioRun = (Scenario, Option<(Diagnosis, f64)>);

/// Where an evaluation's fault scenarios come from.
#[derive(Debug, Clone, Copy)]
pub enum Prior<'a> {
    /// The training mix ([`Scenario::sample_feasible`]): sizes uniform in [5 %, 100 %].
    Mix,
    /// Sizes log-uniform from each cause's detection limit ([`crate::threshold`]).
    Threshold(&'a DetectionLimits),
}

/// Diagnoses observed symptoms whose true faults are known (measured traces of machines
/// with known faults: `cases[i]` is the scenario and its symptoms, noise included), in
/// parallel on the current rayon pool, in order, as [`run_scenarios`] does its sampled
/// ones: no noise is added, no plant call makes the symptoms.
pub fn run_observed(
    problem: &Problem,
    diagnoser: &Diagnoser,
    cases: &[(Scenario, Vec<f64>)],
    refine_calls: usize,
    done: &(dyn Fn() + Sync),
) -> Vec<ScenarioRun> {
    cases
        .par_iter()
        .map_init(
            || {
                let diag = diagnoser.clone().constrained(problem.projector.clone());
                (Simulator::new(problem).ok(), diag)
            },
            |(sim, diag), (s, y)| {
                let run = diagnose_timed(diag, y, sim.as_mut(), refine_calls);
                done();
                (s.clone(), run)
            },
        )
        .collect()
}

/// The diagnosis of `y` and its wall time [ms], refined on `sim` within `refine_calls`;
/// none when refinement is asked for and the plant cannot be built.
fn diagnose_timed(
    diag: &mut Diagnoser,
    y: &[f64],
    sim: Option<&mut Simulator<'_>>,
    refine_calls: usize,
) -> Option<(Diagnosis, f64)> {
    let start = Instant::now();
    let d = match (refine_calls, sim) {
        (0, _) => diag.diagnose(y, None),
        (_, Some(sim)) => diag.diagnose(y, Some((sim, refine_calls))),
        (_, None) => return None,
    };
    Some((d, start.elapsed().as_secs_f64() * 1e3))
}

/// The scenarios of [`evaluate_scenarios`] one by one, in order, before they are summed
/// up ([`summarise`]), drawn from `prior`.
pub fn run_scenarios(
    problem: &Problem,
    diagnoser: &Diagnoser,
    n: usize,
    seed: u64,
    refine_calls: usize,
    prior: Prior<'_>,
    done: &(dyn Fn() + Sync),
) -> Vec<ScenarioRun> {
    let items: Vec<usize> = (0..n).collect();
    let done = |_: usize, _: &ScenarioRun| done();
    run_scenario_items(problem, diagnoser, &items, seed, refine_calls, prior, &done)
}

/// [`run_scenarios`] of the scenarios `items` only (scenario `i` of the seed each, as the
/// whole run draws and diagnoses it), in the order of `items`; `done` is called with
/// each finished scenario's index and run.
pub fn run_scenario_items(
    problem: &Problem,
    diagnoser: &Diagnoser,
    items: &[usize],
    seed: u64,
    refine_calls: usize,
    prior: Prior<'_>,
    done: &(dyn Fn(usize, &ScenarioRun) + Sync),
) -> Vec<ScenarioRun> {
    let causes = problem.actions.components();
    items
        .par_iter()
        .map_init(
            || {
                let diag = diagnoser.clone().constrained(problem.projector.clone());
                (Simulator::new(problem).ok(), diag)
            },
            |(sim, diag), &i| {
                let run = scenario_run(causes, sim, diag, i, seed, refine_calls, prior);
                done(i, &run);
                run
            },
        )
        .collect()
}

/// Scenario `i` of `seed`, drawn from `prior` and diagnosed (`sim`: the worker's plant,
/// `None` when it could not be built).
fn scenario_run(
    causes: &[gdmi_core::Component],
    sim: &mut Option<Simulator>,
    diag: &mut Diagnoser,
    i: usize,
    seed: u64,
    refine_calls: usize,
    prior: Prior<'_>,
) -> ScenarioRun {
    let mut rng = stream(seed, i as u64);
    let Some(sim) = sim.as_mut() else {
        return (Scenario::sample(causes, &mut rng), None);
    };
    // A scenario that cannot be drawn feasible is a failed sample.
    let drawn = match prior {
        Prior::Mix => Scenario::sample_feasible(causes, sim.projector(), &mut rng),
        Prior::Threshold(limits) => {
            Scenario::feasible_by(causes, sim.projector(), &mut rng, &|c, k, r| {
                limits.with_count(c, k, r)
            })
        }
    };
    let Ok(s) = drawn else {
        let healthy = scenario::nominal(causes);
        let s = Scenario {
            causes: healthy,
            faulty: vec![],
        };
        return (s, None);
    };
    let mut calls = 0;
    let Ok(mut y) = sim.run(&s.causes, &mut calls) else {
        return (s, None);
    };
    diag.model().noise.perturb(&mut y, &mut rng);
    let run = diagnose_timed(diag, &y, Some(sim), refine_calls);
    (s, run)
}
