//! Latency of one diagnosis after training, without refinement (no plant call): the
//! trained net's reading of the symptoms, the ranked candidates, health and detection.
//! On the shipped diagnosis specs' shapes (the three-tank: 27 symptoms, 11 causes, 232
//! fault sets; the DC motor: 18 symptoms, 9 causes, 130 fault sets), trained briefly —
//! the latency depends on the net's shape, not on how well it was trained.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use gdmi_diagnosis::{
    simulate::Simulator, train_diagnoser, Diagnoser, DiagnosisSettings, Scenario,
};
use std::path::Path;

fn bench(c: &mut Criterion) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../specs");
    for name in ["three_tank_diagnosis", "dc_motor_diagnosis"] {
        let spec = gdmi_spec::load(&root.join(format!("{name}.yaml"))).expect("the spec loads");
        let d = spec.diagnosis.as_ref().expect("a diagnosis spec");
        let settings = DiagnosisSettings {
            scenarios: 300,
            epochs: 2,
            ..d.settings.clone()
        };
        let model = train_diagnoser(&spec.problem, &d.noise, &settings, 1).expect("training");
        let mut diagnoser = Diagnoser::new(model, spec.problem.actions.components().to_vec());
        // A few noisy fault scenarios to diagnose in turn.
        let mut sim = Simulator::new(&spec.problem).expect("a plant");
        let mut rng = gdmi_core::rng::stream(5, 0);
        let symptoms: Vec<Vec<f64>> = (0..16)
            .map(|_| {
                let s = Scenario::sample(spec.problem.actions.components(), &mut rng);
                let mut calls = 0;
                let mut y = sim.run(&s.causes, &mut calls).expect("a simulation");
                d.noise.perturb(&mut y, &mut rng);
                y
            })
            .collect();
        let mut k = 0;
        c.bench_function(&format!("diagnose {name} (no refinement)"), |b| {
            b.iter(|| {
                k = (k + 1) % symptoms.len();
                black_box(diagnoser.diagnose(black_box(&symptoms[k]), None))
            })
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
