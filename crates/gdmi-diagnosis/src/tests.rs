//! The diagnosis engine on a synthetic fault-symptom plant: five causes, six nonlinear
//! symptoms, one pair of causes (`clog`, `twin`) that act identically on every symptom.

use super::*;
use gdmi_core::encoding::Component;
use gdmi_core::mlp::MlpConfig;
use gdmi_core::problem::{GoalComponent, Problem};
use gdmi_plant::{Plant, PlantError, PlantFactory};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

/// Every cause vector the machines of one problem were run on.
pub(super) type Seen = Arc<Mutex<Vec<Vec<f64>>>>;

struct Machine {
    calls: Arc<AtomicUsize>,
    seen: Seen,
}

impl Plant for Machine {
    fn action_dim(&self) -> usize {
        5
    }
    fn outcome_dim(&self) -> usize {
        6
    }
    fn execute(&mut self, x: &[f64], y: &mut [f64]) -> Result<(), PlantError> {
        self.calls.fetch_add(1, Ordering::Relaxed);
        self.seen.lock().unwrap().push(x.to_vec());
        let (a, b, c, d, e) = (x[0], x[1], x[2], x[3], x[4]);
        if a > 0.995 {
            return Err(PlantError::Failed("the tank ran dry".into()));
        }
        y[0] = 10.0 - 4.0 * a + 2.0 * (d + e);
        y[1] = 5.0 + 1.5 * b + 0.5 * a;
        y[2] = 2.0 + 1.5 * (c - 1.0) + a * a;
        y[3] = 3.0 * (d + e) - a + 0.5 * c.sin();
        y[4] = 1.0 + (c - 1.0) * (1.0 + a) - 0.5 * b;
        y[5] = (0.5 * a).exp() + d + e;
        Ok(())
    }
}

struct Factory {
    calls: Arc<AtomicUsize>,
    seen: Seen,
}

impl PlantFactory for Factory {
    fn describe(&self) -> String {
        "synthetic machine".into()
    }
    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(Machine {
            calls: self.calls.clone(),
            seen: self.seen.clone(),
        }))
    }
}

pub(super) fn problem() -> (Problem, Arc<AtomicUsize>) {
    let (p, calls, _) = recorded_problem();
    (p, calls)
}

/// The synthetic problem, its call counter and the record of every cause vector run.
pub(super) fn recorded_problem() -> (Problem, Arc<AtomicUsize>, Seen) {
    let calls = Arc::new(AtomicUsize::new(0));
    let seen = Seen::default();
    let causes = vec![
        Component::linear("leak", "1", 0.0, 1.0),
        Component::linear("bias", "cm", -2.0, 2.0),
        Component::linear("R", "ohm", 1.0, 3.0),
        Component::linear("clog", "1", 0.0, 1.0),
        Component::linear("twin", "1", 0.0, 1.0),
    ];
    let symptoms = (0..6)
        .map(|j| GoalComponent::target(Component::linear(&format!("y{j}"), "1", -20.0, 20.0), 0.1))
        .collect();
    let learner = MlpConfig {
        inputs: 0,
        outputs: 0,
        hidden: vec![4],
        hidden_activation: gdmi_core::Activation::Tanh,
        output_activation: gdmi_core::Activation::Linear,
        init_scale: 1.0,
    };
    let p = Problem::new(
        Arc::new(Factory {
            calls: calls.clone(),
            seen: seen.clone(),
        }),
        causes,
        symptoms,
        learner,
        false,
        0,
    );
    (p, calls, seen)
}

pub(super) fn noise() -> NoiseModel {
    NoiseModel::independent(vec![0.03; 6])
}

pub(super) fn settings() -> DiagnosisSettings {
    DiagnosisSettings {
        scenarios: 1500,
        epochs: 20,
        hidden: vec![32],
        learning_rate: 3e-3,
        ..DiagnosisSettings::default()
    }
}

pub(super) fn trained() -> (Problem, Arc<AtomicUsize>, Diagnoser) {
    let (p, calls) = problem();
    let model = train_diagnoser(&p, &noise(), &settings(), 5).unwrap();
    let d = Diagnoser::new(model, p.actions.components().to_vec());
    (p, calls, d)
}

#[test]
fn training_counts_its_calls_and_finds_the_twin_causes() {
    let (p, calls) = problem();
    let model = train_diagnoser(&p, &noise(), &settings(), 5).unwrap();
    // The scenarios, the healthy machine, three probes per cause.
    assert_eq!(model.training_calls, 1500 + 1 + 15);
    assert_eq!(calls.load(Ordering::Relaxed), model.training_calls);
    assert_eq!(model.groups, vec![vec![3, 4]]);
    // Some scenarios have a leak above 0.995: failed calls, left out, no panic.
    assert!(model.plant_failures > 0 && model.plant_failures < 30);
    // Same seed, same model.
    let again = train_diagnoser(&p, &noise(), &settings(), 5).unwrap();
    assert_eq!(again.params, model.params);
}

#[test]
fn a_single_fault_is_detected_isolated_and_sized() {
    let (p, calls, mut d) = trained();
    let mut sim = simulate::Simulator::new(&p).unwrap();
    let mut n = 0;
    let truth = [0.0, 0.0, 2.2, 0.0, 0.0]; // R raised from 1 to 2.2 ohm
    let mut y = sim.run(&truth, &mut n).unwrap();
    noise().perturb(&mut y, &mut gdmi_core::rng::stream(1, 1));
    let plain = d.diagnose(&y, None);
    assert!(plain.detected);
    assert_eq!(plain.candidates[0].faulty, vec![2]);
    assert_eq!(plain.plant_calls, 0);
    let before = calls.load(Ordering::Relaxed);
    let refined = d.diagnose(&y, Some((&mut sim, 30)));
    let spent = calls.load(Ordering::Relaxed) - before;
    assert_eq!(refined.plant_calls, spent);
    assert!(spent <= 30, "{spent}");
    let top = &refined.candidates[0];
    assert_eq!(top.faulty, vec![2]);
    // The estimate's standard deviation under this noise is about 0.016 ohm.
    assert!((top.causes[2] - 2.2).abs() < 0.05, "{:?}", top.causes);
    assert!(top.residual < 20.0, "{}", top.residual);
    let total: f64 = refined.candidates.iter().map(|c| c.weight).sum();
    assert!((total - 1.0).abs() < 1e-9);
    assert!(refined.health[2] > 0.9, "{:?}", refined.health);
    assert!(refined.ambiguity_groups.is_empty());

    // The healthy machine is not reported as faulty.
    let mut y = sim.run(&[0.0, 0.0, 1.0, 0.0, 0.0], &mut n).unwrap();
    noise().perturb(&mut y, &mut gdmi_core::rng::stream(1, 2));
    assert!(!d.diagnose(&y, None).detected);
}

#[test]
fn twin_causes_are_reported_as_an_ambiguity_group() {
    let (p, _, mut d) = trained();
    let mut sim = simulate::Simulator::new(&p).unwrap();
    let mut n = 0;
    let mut y = sim.run(&[0.0, 0.0, 1.0, 0.6, 0.0], &mut n).unwrap();
    noise().perturb(&mut y, &mut gdmi_core::rng::stream(2, 0));
    let r = d.diagnose(&y, Some((&mut sim, 40)));
    let top = &r.candidates[0].faulty;
    assert!(top == &vec![3] || top == &vec![4], "{top:?}");
    assert_eq!(r.ambiguity_groups, vec![vec![3, 4]]);
}

#[test]
fn scenario_metrics_are_good_and_do_not_depend_on_the_thread_count() {
    let (p, _, d) = trained();
    let run = |threads: usize, refine: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| evaluate_scenarios(&p, &d, 300, 9, refine, &|| {}))
    };
    let one = run(1, 0);
    let two = run(2, 0);
    let strip = |m: &ScenarioMetrics| {
        let mut m = m.clone();
        m.latency_ms = metrics::Latency { p50: 0.0, p99: 0.0 };
        m
    };
    assert_eq!(strip(&one), strip(&two));
    assert_eq!(one.scenarios, 300);
    assert!(one.false_alarm_rate <= 0.1, "{}", one.false_alarm_rate);
    assert!(one.detection_rate > 0.85, "{}", one.detection_rate);
    assert!(one.top1_single_group > 0.8, "{}", one.top1_single_group);
    assert!(one.top1_single < one.top1_single_group);
    assert_eq!(one.plant_calls_per_diagnosis.median, 0.0);
    let refined = run(2, 40);
    assert!(refined.top1_single_group >= one.top1_single_group - 0.02);
    assert!(
        refined.top1_single_group > 0.97,
        "{}",
        refined.top1_single_group
    );
    assert!(
        refined.top3_double_group > 0.9,
        "{}",
        refined.top3_double_group
    );
    // The twins' magnitudes are ambiguous (only their sum shows); the others' estimates
    // improve on the plant.
    for i in 0..3 {
        assert!(
            refined.rmse_pct[i].1 < one.rmse_pct[i].1,
            "{:?}",
            refined.rmse_pct
        );
    }
    assert!(refined.plant_calls_per_diagnosis.median <= 40.0);
    let total: usize = one.confusion.counts.iter().flatten().sum();
    let healthy_or_single = one.by_fault_count[0] + one.by_fault_count[1];
    assert!(total <= healthy_or_single && total + one.plant_failures >= healthy_or_single);
}

#[test]
fn refinement_screens_its_way_from_a_wrong_favourite_to_the_true_pair() {
    // The machine has a leak and a raised resistance; refinement is started from the
    // bias alone, with the suspects in the worst order. The favourite converges to a
    // misfit; screening its neighbours (and then theirs) reaches {leak, R}.
    let (p, calls) = problem();
    let causes = p.actions.components().to_vec();
    let mut sim = simulate::Simulator::new(&p).unwrap();
    let mut n = 0;
    let truth = [0.5, 0.0, 2.2, 0.0, 0.0];
    let mut y = sim.run(&truth, &mut n).unwrap();
    let healthy = sim.run(&scenario::nominal(&causes), &mut n).unwrap();
    let noise = noise();
    noise.perturb(&mut y, &mut gdmi_core::rng::stream(3, 0));
    let mut fit = |budget: usize| {
        let before = calls.load(Ordering::Relaxed);
        let (scored, spent) = refine::refine(
            &mut sim,
            &causes,
            &noise,
            &y,
            &[vec![1]],
            &[0.0; 5],
            &[4, 3, 1, 0, 2],
            budget,
            crate::SMALLEST_FAULT,
            crate::noise::NoiseModel::threshold(y.len(), 1e-2),
            &healthy,
        );
        assert_eq!(spent, calls.load(Ordering::Relaxed) - before);
        assert!(spent <= budget, "{spent}");
        let sets = scored.iter().filter(|(_, c)| c.plant_calls > 0).count();
        let best = scored
            .into_iter()
            .max_by(|a, b| a.0.total_cmp(&b.0))
            .unwrap()
            .1;
        (best, spent, sets)
    };
    let (best, spent, sets) = fit(80);
    assert_eq!(best.faulty, vec![0, 2], "{best:?}");
    assert!((best.causes[0] - 0.5).abs() < 0.03, "{best:?}");
    assert!((best.causes[2] - 2.2).abs() < 0.05, "{best:?}");
    assert!(best.residual < 20.0, "{}", best.residual);
    // It stops once the pair explains the symptoms: not every call is spent.
    assert!(spent < 80, "{spent}");
    // Screened, not searched: the favourite, the neighbour the first screening predicted
    // best, then the pair from the second — three fault sets fitted in all (trying the
    // neighbours in order of suspicion instead fits more than ten); the fault sets
    // screened from the pair once it fits are reported at their predictions.
    assert_eq!(sets, 3);
}

#[test]
fn a_fit_along_a_direction_the_symptoms_cannot_see_ends_in_its_middle() {
    // clog and twin act alike: only their sum shows. Whatever the split of 0.6 between
    // them, and wherever the fit starts on the line, it ends in the middle of the segment
    // of the line within the fault bounds [0.05, 1]: 0.3 each, the posterior mean.
    let (p, calls) = problem();
    let causes = p.actions.components().to_vec();
    let mut sim = simulate::Simulator::new(&p).unwrap();
    let noise = noise();
    let healthy = sim.run(&scenario::nominal(&causes), &mut 0).unwrap();
    for (k, (clog, twin, start)) in [(0.55, 0.05, 0.5), (0.1, 0.5, 0.1), (0.3, 0.3, 0.45)]
        .into_iter()
        .enumerate()
    {
        let mut n = 0;
        let mut y = sim.run(&[0.0, 0.0, 1.0, clog, twin], &mut n).unwrap();
        noise.perturb(&mut y, &mut gdmi_core::rng::stream(4, k as u64));
        let before = calls.load(Ordering::Relaxed);
        let fractions = [0.0, 0.0, 0.0, start, 0.6 - start];
        let (scored, spent) = refine::refine(
            &mut sim,
            &causes,
            &noise,
            &y,
            &[vec![3, 4]],
            &fractions,
            &[3, 4, 0, 1, 2],
            40,
            crate::SMALLEST_FAULT,
            crate::noise::NoiseModel::threshold(y.len(), 1e-2),
            &healthy,
        );
        let (_, fit) = scored.iter().find(|(_, c)| c.faulty == vec![3, 4]).unwrap();
        let (c, t) = (fit.causes[3], fit.causes[4]);
        assert!((c + t - 0.6).abs() < 0.03, "{c} + {t}");
        assert!((c - t).abs() < 0.01, "{c}, {t}");
        assert!((c - 0.3).abs() < 0.02 && (t - 0.3).abs() < 0.02, "{c}, {t}");
        assert!(fit.residual < 20.0, "{}", fit.residual);
        assert!(spent <= 40);
        assert_eq!(spent, calls.load(Ordering::Relaxed) - before);
    }
}

#[test]
fn only_a_diagnoser_that_learned_from_half_its_scenarios_is_kept() {
    assert!(train::learned_enough(10, 0));
    assert!(train::learned_enough(10, 5));
    assert!(!train::learned_enough(10, 6));
    assert!(!train::learned_enough(1, 1));
    assert!(train::learned_enough(1, 0));
}

#[test]
fn training_reports_its_progress_and_the_model_does_not_depend_on_it() {
    let (p, _) = problem();
    let simulated = AtomicUsize::new(0);
    let epochs = std::sync::Mutex::new(vec![]);
    let progress = |e: crate::TrainProgress| match e {
        crate::TrainProgress::Simulated => {
            simulated.fetch_add(1, Ordering::Relaxed);
        }
        crate::TrainProgress::Epochs(n) => epochs.lock().unwrap().push(n),
    };
    let shown = crate::train_diagnoser_showing(&p, &noise(), &settings(), 5, &progress).unwrap();
    assert_eq!(simulated.load(Ordering::Relaxed), settings().scenarios);
    let expected: Vec<usize> = (1..=settings().epochs).collect();
    assert_eq!(*epochs.lock().unwrap(), expected);
    let quiet = train_diagnoser(&p, &noise(), &settings(), 5).unwrap();
    assert_eq!(shown.params, quiet.params);
}
