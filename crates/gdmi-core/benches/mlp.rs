//! One SGD step of the default learner at the arm3 size (2 → 30 → 3).

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use gdmi_core::{Activation, InverseModel, Mlp, MlpConfig};
use rand::SeedableRng;

fn training_step(c: &mut Criterion) {
    let config = MlpConfig {
        inputs: 2,
        outputs: 3,
        output_activation: Activation::Tanh,
        ..MlpConfig::tanh(vec![30])
    };
    let mut net = Mlp::new(&config, &mut gdmi_core::rng::Rng::seed_from_u64(1));
    let (x, t) = ([0.3, -0.4], [0.1, 0.2, -0.3]);
    c.bench_function("mlp_train_step_2_30_3", |b| {
        b.iter(|| net.train(black_box(&x), black_box(&t), 0.01))
    });
    let mut y = [0.0; 3];
    c.bench_function("mlp_predict_2_30_3", |b| {
        b.iter(|| net.predict(black_box(&x), &mut y))
    });
}

criterion_group!(benches, training_step);
criterion_main!(benches);
