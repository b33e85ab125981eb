//! One arm execution, and one iteration of `gdmi-paper` and of `gdmi` on arm3 (joints
//! coded sin/cos, 30 hidden units); `gdmi`'s on arm50 too (fifty links of 0.048, as
//! specs/arm50.yaml, with its settings: from the home posture, the secant model measured
//! along 3 directions, 2 replay steps per call, the posture pull, the fresh net's
//! correction steps tried first), whose cost per call must stay ≤ 20 µs.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use gdmi_arm::{Arm, ArmConfig, ArmFactory};
use gdmi_core::gdmi_paper::PaperRun;
use gdmi_core::{
    Activation, Component, Encoding, GoalComponent, MlpConfig, NoObserver, PaperSettings, Plant,
    Problem, Projector, Run, Setup, Solver,
};
use rand::Rng;
use std::f64::consts::PI;
use std::sync::Arc;
use std::time::{Duration, Instant};

fn arm3_problem() -> Problem {
    arm_problem(vec![1.0, 0.8, 0.6])
}

/// A planar arm of `links` reaching for x, y, its joints coded sin/cos, 30 hidden units.
fn arm_problem(links: Vec<f64>) -> Problem {
    let n = links.len();
    let config = ArmConfig::planar(links);
    let actions = (1..=n)
        .map(|i| Component {
            // The base free of the pull toward home, as specs/arm50.yaml declares (only
            // a run with `posture` reads it).
            posture_weight: if i == 1 { 0.0 } else { 1.0 },
            ..Component::joint(&format!("q{i}"), Encoding::Sincos) // as specs/arm3.yaml
        })
        .collect();
    let goal = ["x", "y"]
        .iter()
        .map(|n| GoalComponent::target(Component::linear(n, "m", -2.4, 2.4), 0.024))
        .collect();
    let learner = MlpConfig {
        output_activation: Activation::Tanh,
        ..MlpConfig::tanh(vec![30])
    };
    Problem::new(
        Arc::new(ArmFactory { config }),
        actions,
        goal,
        learner,
        false,
        3,
    )
}

fn arm_execute(c: &mut Criterion) {
    let mut arm = Arm::new(ArmConfig::planar(vec![1.0, 0.8, 0.6]));
    let mut out = [0.0; 2];
    let action = [0.3, -1.2, 2.0];
    c.bench_function("arm3_execute", |b| {
        b.iter(|| arm.execute(black_box(&action), &mut out))
    });
}

/// The arm's plant, projector and random streams, kept from run to run, for runs from
/// fresh nets on random goals.
struct FreshRuns {
    plant: Box<dyn Plant>,
    projector: Projector,
    rng: gdmi_core::rng::Rng,
    goal_rng: gdmi_core::rng::Rng,
}

impl FreshRuns {
    /// The streams are `seeds` (the nets' and the goals').
    fn new(problem: &Problem, (seed, goal_seed): (u64, u64)) -> Self {
        FreshRuns {
            plant: problem.plant.build().expect("arm"),
            projector: problem.projector.clone(),
            rng: gdmi_core::rng::stream(seed, 0),
            goal_rng: gdmi_core::rng::stream(goal_seed, 0),
        }
    }

    /// Times `iters` units of work (iterations or plant calls, as `run` counts them),
    /// run after run from a fresh net on a random goal within the arm's reach: `run` is
    /// given each run's setup (no cap on calls), its goal and the units still to do, and
    /// returns the time it took and the units it did.
    fn time(
        &mut self,
        problem: &Problem,
        iters: u64,
        mut run: impl FnMut(Setup, &[f64], u64) -> (Duration, u64),
    ) -> Duration {
        let mut elapsed = Duration::ZERO;
        let mut done = 0;
        while done < iters {
            let r = self.goal_rng.gen_range(0.3..2.3);
            let phi = self.goal_rng.gen_range(-PI..PI);
            let goal = [r * phi.cos(), r * phi.sin()];
            let mut net = gdmi_core::evaluate::fresh_net(problem, &mut self.rng);
            let setup = Setup {
                problem,
                plant: self.plant.as_mut(),
                net: net.as_mut(),
                projector: &mut self.projector,
                rng: &mut self.rng,
                observer: &mut NoObserver,
                max_calls: usize::MAX,
            };
            let (took, did) = run(setup, &goal, iters - done);
            elapsed += took;
            done += did;
        }
        elapsed
    }
}

fn paper_iteration(c: &mut Criterion) {
    let problem = arm3_problem();
    let settings = PaperSettings::default();
    let mut runs = FreshRuns::new(&problem, (1, 2));
    c.bench_function("gdmi_paper_iteration_arm3_h30", |b| {
        b.iter_custom(|iters| {
            runs.time(&problem, iters, |setup, goal, left| {
                let mut run = Run::new(setup, goal);
                let mut paper = PaperRun::new(&settings, &mut run);
                let start = Instant::now();
                let mut did = 0;
                while did < left {
                    did += 1;
                    if paper.step(&mut run).is_err() || run.is_over() {
                        break;
                    }
                }
                (start.elapsed(), did)
            })
        })
    });
}

/// The `gdmi` method's cost per plant call (its whole loop — replay training, secant
/// algebra, projections — divided by the calls it made), from fresh nets on random goals.
fn gdmi_iteration(c: &mut Criterion) {
    gdmi_per_call(
        c,
        "gdmi_iteration_arm3_h30",
        arm3_problem(),
        gdmi_core::Gdmi::default(),
    );
    let home = gdmi_core::Gdmi {
        settings: gdmi_core::GdmiSettings {
            home: Some(0.05),
            directions: 3,
            max_trust: 0.5,
            replay_steps: 2,
            posture: 0.2,
            learned_steps: Some(true),
            ..Default::default()
        },
    };
    gdmi_per_call(
        c,
        "gdmi_iteration_arm50_h30",
        arm_problem(vec![0.048; 50]),
        home,
    );
}

fn gdmi_per_call(c: &mut Criterion, name: &str, problem: Problem, method: gdmi_core::Gdmi) {
    let mut runs = FreshRuns::new(&problem, (3, 4));
    c.bench_function(name, |b| {
        b.iter_custom(|iters| {
            runs.time(&problem, iters, |setup, goal, left| {
                let setup = Setup {
                    max_calls: left as usize,
                    ..setup
                };
                let start = Instant::now();
                let result = gdmi_core::run::solve(&method, setup, goal);
                (start.elapsed(), result.plant_calls as u64)
            })
        })
    });
}

criterion_group!(benches, arm_execute, paper_iteration, gdmi_iteration);
criterion_main!(benches);
