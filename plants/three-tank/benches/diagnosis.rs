//! One diagnosis plant call of the three-tank machine: the default 3200 s experiment
//! (3200 RK4 steps of 1 s, 321 recorded points) and its 27 symptoms.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use gdmi_plant::PlantFactory;
use gdmi_three_tank::diagnosis::Diagnosis;

fn simulation(c: &mut Criterion) {
    let d = Diagnosis::every();
    let mut plant = d.build().expect("a plant");
    let action = [0.1, 0.2, 0.0, 0.3, 0.0, 0.0, 0.0, 0.25, 0.5, 0.0, 0.0];
    let mut out = vec![0.0; d.symptoms.len()];
    c.bench_function(
        "three-tank diagnosis simulation (11 faults, 27 symptoms)",
        |b| b.iter(|| plant.execute(black_box(&action), &mut out).expect("runs")),
    );
}

criterion_group!(benches, simulation);
criterion_main!(benches);
