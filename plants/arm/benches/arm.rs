//! One arm execution, and one iteration of `gdmi-paper` and of `gdmi` on arm3 (joints
//! coded sin/cos, 30 hidden units); `gdmi`'s on arm50 too (fifty links of 0.048, as
//! specs/arm50.yaml, with its settings: from the home posture, the secant model measured
//! along 3 directions, 2 replay steps per call), whose cost per call must stay ≤ 20 µs.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use gdmi_arm::{Arm, ArmConfig, ArmFactory};
use gdmi_core::gdmi_paper::PaperRun;
use gdmi_core::{
    Activation, Component, Encoding, GoalComponent, MlpConfig, NoObserver, PaperSettings, Plant,
    Problem, Run, Setup, Solver,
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
            encoding: Encoding::Sincos, // as specs/arm3.yaml codes its joints
            healthy: None,
            ..Component::linear(&format!("q{i}"), "rad", -PI, PI)
        })
        .collect();
    let goal = ["x", "y"]
        .iter()
        .map(|n| GoalComponent::target(Component::linear(n, "m", -2.4, 2.4), 0.024))
        .collect();
    let learner = MlpConfig {
        inputs: 0,
        outputs: 0,
        hidden: vec![30],
        hidden_activation: Activation::Tanh,
        output_activation: Activation::Tanh,
        init_scale: 1.0,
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

fn paper_iteration(c: &mut Criterion) {
    let problem = arm3_problem();
    let settings = PaperSettings::default();
    let mut plant = problem.plant.build().expect("arm");
    let mut projector = problem.projector.clone();
    let mut rng = gdmi_core::rng::stream(1, 0);
    let mut goal_rng = gdmi_core::rng::stream(2, 0);
    c.bench_function("gdmi_paper_iteration_arm3_h30", |b| {
        b.iter_custom(|iters| {
            let mut elapsed = Duration::ZERO;
            let mut done = 0;
            while done < iters {
                let r = goal_rng.gen_range(0.3..2.3);
                let phi = goal_rng.gen_range(-PI..PI);
                let goal = [r * phi.cos(), r * phi.sin()];
                let mut net = gdmi_core::evaluate::fresh_net(&problem, &mut rng);
                let setup = Setup {
                    problem: &problem,
                    plant: plant.as_mut(),
                    net: net.as_mut(),
                    projector: &mut projector,
                    rng: &mut rng,
                    observer: &mut NoObserver,
                    max_calls: usize::MAX,
                };
                let mut run = Run::new(setup, &goal);
                let mut paper = PaperRun::new(&settings, &mut run);
                let start = Instant::now();
                while done < iters {
                    done += 1;
                    if paper.step(&mut run).is_err() || run.is_over() {
                        break;
                    }
                }
                elapsed += start.elapsed();
            }
            elapsed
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
    let mut plant = problem.plant.build().expect("arm");
    let mut projector = problem.projector.clone();
    let mut rng = gdmi_core::rng::stream(3, 0);
    let mut goal_rng = gdmi_core::rng::stream(4, 0);
    c.bench_function(name, |b| {
        b.iter_custom(|iters| {
            let mut elapsed = Duration::ZERO;
            let mut done = 0;
            while done < iters {
                let r = goal_rng.gen_range(0.3..2.3);
                let phi = goal_rng.gen_range(-PI..PI);
                let goal = [r * phi.cos(), r * phi.sin()];
                let mut net = gdmi_core::evaluate::fresh_net(&problem, &mut rng);
                let setup = Setup {
                    problem: &problem,
                    plant: plant.as_mut(),
                    net: net.as_mut(),
                    projector: &mut projector,
                    rng: &mut rng,
                    observer: &mut NoObserver,
                    max_calls: (iters - done) as usize,
                };
                let start = Instant::now();
                let result = gdmi_core::run::solve(&method, setup, &goal);
                elapsed += start.elapsed();
                done += result.plant_calls as u64;
            }
            elapsed
        })
    });
}

criterion_group!(benches, arm_execute, paper_iteration, gdmi_iteration);
criterion_main!(benches);
