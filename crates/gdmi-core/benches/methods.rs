//! The per-goal cost of each method (wall time of one goal's run, plant calls included)
//! on a three-link planar arm like `specs/arm3.yaml` (joints coded sin/cos), after the
//! method's training phase (2000 plant calls).
//! The plant is written here because gdmi-core knows no plant crate.

use criterion::{criterion_group, criterion_main, Criterion};
use gdmi_core::evaluate::fresh_net;
use gdmi_core::rng::stream;
use gdmi_core::{
    Component, Direct, Dls, GdmiPaper, GoalComponent, GoalSampler, Indirect, Method, MlpConfig,
    NoObserver, Plant, PlantError, PlantFactory, Problem, Setup, TrainContext,
};
use std::sync::Arc;

#[derive(Clone)]
struct Arm3;

impl Plant for Arm3 {
    fn action_dim(&self) -> usize {
        3
    }
    fn outcome_dim(&self) -> usize {
        2
    }
    fn execute(&mut self, a: &[f64], o: &mut [f64]) -> Result<(), PlantError> {
        let (mut x, mut y, mut phi) = (0.0, 0.0, 0.0);
        for (l, q) in [1.0, 0.8, 0.6].iter().zip(a) {
            phi += q;
            x += l * phi.cos();
            y += l * phi.sin();
        }
        o[0] = x;
        o[1] = y;
        Ok(())
    }
}

impl PlantFactory for Arm3 {
    fn describe(&self) -> String {
        "arm with 3 links".into()
    }
    fn build(&self) -> Result<Box<dyn Plant>, PlantError> {
        Ok(Box::new(Arm3))
    }
}

fn problem() -> Problem {
    let actions = ["q1", "q2", "q3"]
        .iter()
        .map(|n| Component::joint(n, gdmi_core::Encoding::Sincos)) // as specs/arm3.yaml
        .collect();
    let goal = ["x", "y"]
        .iter()
        .map(|n| GoalComponent::target(Component::linear(n, "m", -2.4, 2.4), 0.024))
        .collect();
    Problem::new(
        Arc::new(Arm3),
        actions,
        goal,
        MlpConfig::tanh(vec![30]),
        false,
        0,
    )
}

fn per_goal(c: &mut Criterion) {
    let problem = problem();
    let goals = GoalSampler::Actions
        .sample(&problem, 32, &mut stream(1, u64::MAX))
        .expect("the arm does not fail");
    let methods: Vec<Box<dyn Method>> = vec![
        Box::new(GdmiPaper::default()),
        Box::new(Direct::default()),
        Box::new(Indirect::default()),
        Box::new(Dls::default()),
        Box::new(gdmi_core::Gdmi::default()),
        Box::new(gdmi_core::amortized::GdmiAmortized {
            gdmi: gdmi_core::Gdmi::default(),
            sampler: GoalSampler::Actions,
            settings: Default::default(),
        }),
    ];
    let mut group = c.benchmark_group("per_goal_arm3");
    group.sample_size(10);
    for (mut method, name) in methods.into_iter().zip([
        "gdmi-paper",
        "direct",
        "indirect",
        "dls",
        "gdmi",
        "gdmi-amortized",
    ]) {
        let mut plant = Arm3;
        let mut projector = problem.projector.clone();
        let mut rng = stream(1, u64::MAX - 1);
        let mut net = fresh_net(&problem, &mut rng);
        let trained = method
            .train(&mut TrainContext::new(
                &problem,
                &mut plant,
                net.as_mut(),
                &mut projector,
                &mut rng,
                &mut NoObserver,
                2000,
            ))
            .map(|_| net.params());
        let mut i = 0;
        group.bench_function(name, |b| {
            b.iter(|| {
                i = (i + 1) % goals.len();
                let mut rng = stream(1, i as u64);
                let mut net = fresh_net(&problem, &mut rng);
                if let Some(p) = &trained {
                    net.set_params(p);
                }
                gdmi_core::run::solve(
                    method.as_ref(),
                    Setup {
                        problem: &problem,
                        plant: &mut plant,
                        net: net.as_mut(),
                        projector: &mut projector,
                        rng: &mut rng,
                        observer: &mut NoObserver,
                        max_calls: 2000,
                    },
                    &goals[i],
                )
            })
        });
    }
    group.finish();
}

criterion_group!(benches, per_goal);
criterion_main!(benches);
